// Strict reading of JSON configuration objects: every value is checked, every unknown key is an error,
// and every error names the JSON pointer of the offending value.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace fsidoe::io {

// "<path>: <message>", e.g. "/coupling/omega0: expected a number in (0, 1]".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& path, const std::string& message)
      : std::runtime_error(path + ": " + message), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// JSON text that does not parse: where (line and column from 1; for a number that overflows, also the
// JSON pointer of its value, "" for a syntax error) and what is wrong.
class JsonTextError : public std::runtime_error {
 public:
  JsonTextError(std::size_t line, std::size_t column, std::string path, const std::string& message);
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }
  const std::string& path() const { return path_; }

 private:
  std::size_t line_, column_;
  std::string path_;
};

// Parses JSON text; throws JsonTextError. A number beyond the range of a double (1e999, which the
// grammar allows and nlohmann refuses) is such an error too, at the path of its value.
nlohmann::json parse_json_text(const std::string& text);

// JSON pointer of `key` inside the object at `path` (RFC 6901 escaping).
std::string child_path(const std::string& path, const std::string& key);

class JsonObjectReader {
 public:
  // Throws ConfigError unless `value` is an object.
  JsonObjectReader(const nlohmann::json& value, std::string path);

  const std::string& path() const { return path_; }
  bool has(const std::string& key) const { return object_.contains(key); }

  // A number satisfying `valid` (described as e.g. "a number in (0, 1]"); `fallback` when absent,
  // required (an error when absent) when the fallback is empty.
  double number(const std::string& key, std::optional<double> fallback,
                const std::function<bool(double)>& valid, const std::string& description);
  int integer(const std::string& key, std::optional<int> fallback, int min, int max);
  bool boolean(const std::string& key, std::optional<bool> fallback);
  std::string string(const std::string& key, std::optional<std::string> fallback);
  std::string choice(const std::string& key, std::optional<std::string> fallback,
                     const std::vector<std::string>& choices);
  // The object at `key` (an empty one when absent and optional).
  JsonObjectReader object(const std::string& key, bool required);
  // The raw value at `key`, marked as read.
  const nlohmann::json& raw(const std::string& key);

  // Throws for the first key that no accessor read.
  void reject_unknown_keys() const;

 private:
  const nlohmann::json* find(const std::string& key, bool required, const std::string& expected);

  const nlohmann::json& object_;
  std::string path_;
  std::set<std::string> read_;
};

}  // namespace fsidoe::io

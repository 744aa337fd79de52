#include "solver/io/json_reader.hpp"

#include <cmath>

namespace fsidoe::io {
namespace {

const nlohmann::json& empty_object() {
  static const nlohmann::json empty = nlohmann::json::object();
  return empty;
}

}  // namespace

std::string child_path(const std::string& path, const std::string& key) {
  std::string escaped;
  for (char c : key) {
    if (c == '~')
      escaped += "~0";
    else if (c == '/')
      escaped += "~1";
    else
      escaped += c;
  }
  return path + "/" + escaped;
}

JsonObjectReader::JsonObjectReader(const nlohmann::json& value, std::string path)
    : object_(value), path_(std::move(path)) {
  if (!value.is_object()) throw ConfigError(path_.empty() ? "/" : path_, "expected an object");
}

const nlohmann::json* JsonObjectReader::find(const std::string& key, bool required,
                                             const std::string& expected) {
  read_.insert(key);
  const auto it = object_.find(key);
  if (it == object_.end()) {
    if (required) throw ConfigError(child_path(path_, key), "missing (expected " + expected + ")");
    return nullptr;
  }
  return &*it;
}

double JsonObjectReader::number(const std::string& key, std::optional<double> fallback,
                                const std::function<bool(double)>& valid, const std::string& description) {
  const nlohmann::json* value = find(key, !fallback, description);
  if (!value) return *fallback;
  if (!value->is_number() || !std::isfinite(value->get<double>()) || !valid(value->get<double>()))
    throw ConfigError(child_path(path_, key), "expected " + description);
  return value->get<double>();
}

int JsonObjectReader::integer(const std::string& key, std::optional<int> fallback, int min, int max) {
  const std::string description = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  const nlohmann::json* value = find(key, !fallback, description);
  if (!value) return *fallback;
  // 40.0 is accepted as 40 (JSON has one number type); 40.5 is not.
  if (!value->is_number() || std::floor(value->get<double>()) != value->get<double>() ||
      value->get<double>() < min || value->get<double>() > max)
    throw ConfigError(child_path(path_, key), "expected " + description);
  return static_cast<int>(value->get<double>());
}

bool JsonObjectReader::boolean(const std::string& key, std::optional<bool> fallback) {
  const nlohmann::json* value = find(key, !fallback, "true or false");
  if (!value) return *fallback;
  if (!value->is_boolean()) throw ConfigError(child_path(path_, key), "expected true or false");
  return value->get<bool>();
}

std::string JsonObjectReader::string(const std::string& key, std::optional<std::string> fallback) {
  const nlohmann::json* value = find(key, !fallback, "a non-empty string");
  if (!value) return *fallback;
  if (!value->is_string() || value->get<std::string>().empty())
    throw ConfigError(child_path(path_, key), "expected a non-empty string");
  return value->get<std::string>();
}

std::string JsonObjectReader::choice(const std::string& key, std::optional<std::string> fallback,
                                     const std::vector<std::string>& choices) {
  std::string description = "one of";
  for (std::size_t i = 0; i < choices.size(); ++i) description += (i ? ", \"" : " \"") + choices[i] + "\"";
  const nlohmann::json* value = find(key, !fallback, description);
  if (!value) return *fallback;
  if (value->is_string())
    for (const auto& c : choices)
      if (value->get<std::string>() == c) return c;
  throw ConfigError(child_path(path_, key), "expected " + description);
}

JsonObjectReader JsonObjectReader::object(const std::string& key, bool required) {
  const nlohmann::json* value = find(key, required, "an object");
  return JsonObjectReader(value ? *value : empty_object(), child_path(path_, key));
}

const nlohmann::json& JsonObjectReader::raw(const std::string& key) { return *find(key, true, "a value"); }

void JsonObjectReader::reject_unknown_keys() const {
  for (const auto& item : object_.items())
    if (!read_.count(item.key())) throw ConfigError(child_path(path_, item.key()), "unknown key");
}

}  // namespace fsidoe::io

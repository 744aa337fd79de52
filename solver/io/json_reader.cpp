#include "solver/io/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace fsidoe::io {
namespace {

const nlohmann::json& empty_object() {
  static const nlohmann::json empty = nlohmann::json::object();
  return empty;
}

// Follows a SAX parse to know the JSON pointer of the value being read when the parser gives up.
class PathTracker {
 public:
  using json = nlohmann::json;

  bool null() { return value(); }
  bool boolean(bool) { return value(); }
  bool number_integer(json::number_integer_t) { return value(); }
  bool number_unsigned(json::number_unsigned_t) { return value(); }
  bool number_float(json::number_float_t, const json::string_t&) { return value(); }
  bool string(json::string_t&) { return value(); }
  bool binary(json::binary_t&) { return value(); }
  bool start_object(std::size_t) {
    enter();
    levels_.push_back({true, "", -1});
    return true;
  }
  bool key(json::string_t& key) {
    levels_.back().key = key;
    return true;
  }
  bool end_object() { return leave(); }
  bool start_array(std::size_t) {
    enter();
    levels_.push_back({false, "", -1});
    return true;
  }
  bool end_array() { return leave(); }
  bool parse_error(std::size_t position, const std::string& token, const nlohmann::json::exception& e) {
    // A syntax error at the character where the parser stopped, a number that overflows at its first digit.
    const bool overflow = dynamic_cast<const nlohmann::json::out_of_range*>(&e) != nullptr;
    offset_ = position == 0 ? 0 : position - (overflow ? std::min(token.size(), position) : 1);
    message_ = e.what();
    // The number is the next element of an array; a syntax error is at no value.
    if (overflow) {
      enter();
      path_ = current_path();
    }
    return false;
  }

  std::size_t offset() const { return offset_; }
  const std::string& message() const { return message_; }
  const std::string& path() const { return path_; }

 private:
  struct Level {
    bool object;
    std::string key;
    long index;
  };
  // Arrays count their elements as they start.
  void enter() {
    if (!levels_.empty() && !levels_.back().object) ++levels_.back().index;
  }
  bool value() {
    enter();
    return true;
  }
  bool leave() {
    levels_.pop_back();
    return true;
  }
  std::string current_path() const {
    std::string path;
    for (const auto& level : levels_)
      path = child_path(path, level.object ? level.key : std::to_string(std::max(level.index, 0L)));
    return path;
  }

  std::vector<Level> levels_;
  std::size_t offset_ = 0;
  std::string message_, path_;
};

// nlohmann's messages start with "[json.exception.parse_error.101] parse error at line 1, column 2: ";
// the line and column are given separately.
std::string plain_message(const std::string& what) {
  const auto colon = what.find(": ");
  if (what.rfind("[json.exception.parse_error", 0) == 0 && colon != std::string::npos)
    return what.substr(colon + 2);
  const auto bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

}  // namespace

JsonTextError::JsonTextError(std::size_t line, std::size_t column, std::string path,
                             const std::string& message)
    : std::runtime_error(message), line_(line), column_(column), path_(std::move(path)) {}

nlohmann::json parse_json_text(const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    // Parse again to learn where: the DOM parser's exceptions name no JSON path.
  }
  PathTracker tracker;
  nlohmann::json::sax_parse(text, &tracker);
  const std::size_t offset = std::min(tracker.offset(), text.size());
  const std::size_t line =
      1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + offset, '\n'));
  const std::size_t line_start = text.rfind('\n', offset == 0 ? 0 : offset - 1);
  const std::size_t column = offset - (line_start == std::string::npos ? 0 : line_start + 1) + 1;
  throw JsonTextError(line, column, tracker.path(), plain_message(tracker.message()));
}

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

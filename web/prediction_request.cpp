#include "web/prediction_request.hpp"

#include <optional>
#include <string>

#include "web/api.hpp"

namespace fsidoe::web {
namespace {

using nlohmann::json;

class Reader : public json::json_sax_t {
 public:
  Reader(const std::vector<campaign::Variable>& variables, std::size_t max_points)
      : variables_(variables), max_points_(max_points) {
    for (const auto& v : variables) expected_ += (expected_.empty() ? "" : ", ") + v.name;
    slots_.resize(variables.size());
  }

  bool null() override { return scalar(Kind::other, 0); }
  bool boolean(bool) override { return scalar(Kind::other, 0); }
  bool number_integer(number_integer_t value) override {
    return scalar(Kind::number, static_cast<double>(value));
  }
  bool number_unsigned(number_unsigned_t value) override {
    return scalar(Kind::number, static_cast<double>(value));
  }
  bool number_float(number_float_t value, const string_t&) override { return scalar(Kind::number, value); }
  bool string(string_t&) override { return scalar(Kind::other, 0); }
  bool binary(binary_t&) override { return scalar(Kind::other, 0); }

  bool start_object(std::size_t) override { return open(true); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& key) override {
    if (stack_.back() == Context::root) {
      key_is_points_ = key == "points";
      if (!key_is_points_ && (!unknown_member_ || key < *unknown_member_)) unknown_member_ = key;
    } else if (stack_.back() == Context::point) {
      variable_ = variables_.size();
      for (std::size_t j = 0; j < variables_.size(); ++j)
        if (variables_[j].name == key) variable_ = j;
      if (variable_ == variables_.size() && (!unknown_variable_ || key < *unknown_variable_))
        unknown_variable_ = key;
    }
    return true;
  }

  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) override {
    if (e.id == 406)  // a number beyond double
      throw ApiError(400, std::string("the body is not usable JSON: ") + e.what(), "/");
    throw ApiError(400, "the body is not JSON (at byte " + std::to_string(position) + ")", "/");
  }

  // After a complete parse: the first error by precedence, else the request.
  PredictionRequest finish() {
    if (!root_is_object_) throw ApiError(400, "expected an object {\"points\": [...]}", "/");
    if (unknown_member_) throw ApiError(400, "unknown member (expected \"points\")", "/" + *unknown_member_);
    if (!points_seen_) throw ApiError(400, "missing \"points\"", "/points");
    if (!points_is_array_ || count_ == 0 || count_ > max_points_)
      throw ApiError(400, "expected an array of 1 to " + std::to_string(max_points_) + " points", "/points");
    if (point_error_) throw *point_error_;
    PredictionRequest request;
    const auto n = static_cast<Eigen::Index>(variables_.size());
    request.X = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        rows_.data(), static_cast<Eigen::Index>(count_), n);
    request.extrapolation = std::move(extrapolation_);
    return request;
  }

 private:
  enum class Context { root, points, point, ignored };
  enum class Kind { missing, number, other };
  struct Slot {
    Kind kind = Kind::missing;
    double value = 0;
  };

  // Where a value now starts: at the top, as "points", as an element of it, as a point's variable.
  bool scalar(Kind kind, double value) {
    if (stack_.empty()) return true;  // a scalar body: not an object (finish says so)
    switch (stack_.back()) {
      case Context::root:
        if (key_is_points_) points_value(false);
        break;
      case Context::points:
        bad_point("expected an object with " + expected_, "");
        ++count_;
        break;
      case Context::point:
        if (variable_ < variables_.size()) slots_[variable_] = {kind, value};
        break;
      case Context::ignored:
        break;
    }
    return true;
  }

  bool open(bool object) {
    Context context = Context::ignored;
    if (stack_.empty()) {
      root_is_object_ = object;
      context = object ? Context::root : Context::ignored;
    } else if (stack_.back() == Context::root && key_is_points_) {
      points_value(!object);
      if (!object) context = Context::points;
    } else if (stack_.back() == Context::points) {
      if (object) {
        context = Context::point;
        for (auto& slot : slots_) slot = {};
        unknown_variable_.reset();
      } else {
        bad_point("expected an object with " + expected_, "");
        ++count_;
      }
    } else if (stack_.back() == Context::point && variable_ < variables_.size()) {
      slots_[variable_] = {Kind::other, 0};  // an object or array where a number belongs
    }
    stack_.push_back(context);
    return true;
  }

  bool close() {
    const Context closed = stack_.back();
    stack_.pop_back();
    if (closed == Context::point) {
      end_point();
      ++count_;
    }
    return true;
  }

  // "points" again: the last one counts, as in a json object.
  void points_value(bool is_array) {
    points_seen_ = true;
    points_is_array_ = is_array;
    count_ = 0;
    rows_.clear();
    extrapolation_ = json::array();
    point_error_.reset();
  }

  void bad_point(const std::string& message, const std::string& member) {
    if (!point_error_) point_error_ = ApiError(400, message, "/points/" + std::to_string(count_) + member);
  }

  void end_point() {
    if (unknown_variable_)
      return bad_point("unknown variable (expected " + expected_ + ")", "/" + *unknown_variable_);
    json outside = json::array();
    for (std::size_t j = 0; j < variables_.size(); ++j) {
      const auto& v = variables_[j];
      const Slot& slot = slots_[j];
      if (slot.kind == Kind::missing) return bad_point("missing variable", "/" + v.name);
      if (slot.kind == Kind::other) return bad_point("expected a number", "/" + v.name);
      if (v.scale == campaign::Scale::log && !(slot.value > 0))
        return bad_point("must be > 0 (the variable is log-scaled)", "/" + v.name);
      if (slot.value < v.min || slot.value > v.max) outside.push_back(v.name);
    }
    if (point_error_ || count_ >= max_points_) return;  // the answer is an error: keep nothing more
    for (std::size_t j = 0; j < variables_.size(); ++j)
      rows_.push_back(variables_[j].to_scaled(slots_[j].value));
    if (!outside.empty()) extrapolation_.push_back({{"point", count_}, {"variables", outside}});
  }

  const std::vector<campaign::Variable>& variables_;
  const std::size_t max_points_;
  std::string expected_;
  std::vector<Context> stack_;
  bool root_is_object_ = false, key_is_points_ = false, points_seen_ = false, points_is_array_ = false;
  std::optional<std::string> unknown_member_, unknown_variable_;
  std::size_t count_ = 0, variable_ = 0;
  std::vector<Slot> slots_;
  std::vector<double> rows_;  // row-major
  json extrapolation_ = json::array();
  std::optional<ApiError> point_error_;
};

}  // namespace

PredictionRequest read_prediction_request(const std::string& body,
                                          const std::vector<campaign::Variable>& variables,
                                          std::size_t max_points) {
  Reader reader(variables, max_points);
  json::sax_parse(body, &reader);
  return reader.finish();
}

}  // namespace fsidoe::web

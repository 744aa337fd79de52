// The map from the campaign's scaled design space (log10 or linear per variable) onto the unit cube.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace fsidoe::surrogates {

/// Per-input affine map u = (x - lower) / (upper - lower) taking [lower, upper] onto [0, 1].
/// Points outside the box map outside [0, 1] (extrapolation is allowed, not clamped).
class UnitBox {
 public:
  /// Throws std::invalid_argument unless both bounds have the same size >= 1, are finite and
  /// lower < upper for every input.
  UnitBox(Eigen::VectorXd lower, Eigen::VectorXd upper);

  /// The tightest box around the rows of X; throws if an input is constant over the rows.
  static UnitBox bounding(const Eigen::MatrixXd& X);

  Eigen::Index dim() const { return lower_.size(); }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

  /// Rows of X (points in the scaled space) mapped onto the unit cube.
  Eigen::MatrixXd to_unit(const Eigen::MatrixXd& X) const;
  /// Rows of U (unit-cube points) mapped back into the scaled space.
  Eigen::MatrixXd from_unit(const Eigen::MatrixXd& U) const;

  nlohmann::json to_json() const;
  static UnitBox from_json(const nlohmann::json& j);

 private:
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
};

}  // namespace fsidoe::surrogates

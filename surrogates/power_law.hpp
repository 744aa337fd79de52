// Scaling-law fits y = a x^b by ordinary least squares in log10 space, for the scaling plots
// (<C_T>/(Pi1 St) against gamma_thrust, <N_FSI> against gamma_FSI) and a-priori estimates.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace fsidoe::surrogates {

struct PowerLaw {
  double coefficient = 0.0;  ///< a
  double exponent = 0.0;     ///< b
  double r_squared = 0.0;    ///< of log10 y; 1 when every log10 y is the same (the fit is then exact)
  Eigen::Index points = 0;   ///< pairs used
  Eigen::Index skipped = 0;  ///< pairs dropped: x or y not positive, or not finite

  double operator()(double x) const;
  nlohmann::json to_json() const;
  static PowerLaw from_json(const nlohmann::json& j);
};

/// Fits log10 y = log10 a + b log10 x over the pairs with x > 0 and y > 0 (finite). Throws
/// std::invalid_argument when the sizes differ, fewer than 2 pairs remain, or every remaining x is equal.
PowerLaw fit_power_law(const Eigen::VectorXd& x, const Eigen::VectorXd& y);

/// <C_T>/(Pi1 St) = a gamma_thrust^b (published: a = 10^2.26, b = 1.28).
PowerLaw fit_thrust_law(const Eigen::VectorXd& gamma_thrust, const Eigen::VectorXd& thrust,
                        const Eigen::VectorXd& pi1, const Eigen::VectorXd& st);

/// <N_FSI> = a gamma_FSI^b.
PowerLaw fit_coupling_law(const Eigen::VectorXd& gamma_fsi, const Eigen::VectorXd& n_fsi);

}  // namespace fsidoe::surrogates

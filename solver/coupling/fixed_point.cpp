#include "solver/coupling/fixed_point.hpp"

#include <cmath>

namespace fsidoe::coupling {

StepIterations iterate_step(
    Acceleration& acceleration, const ConvergenceMeasure& convergence, int max_iterations, Eigen::VectorXd& x,
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& fixed_point_operator) {
  StepIterations result;
  while (result.iterations < max_iterations) {
    const Eigen::VectorXd x_tilde = fixed_point_operator(x);
    ++result.iterations;
    result.residual = (x_tilde - x).norm();
    if (!std::isfinite(result.residual)) return result;
    if (convergence.converged(x, x_tilde)) {
      result.converged = true;
      acceleration.iterations_converged();
      return result;
    }
    x = acceleration.perform_acceleration(x, x_tilde);
  }
  return result;
}

}  // namespace fsidoe::coupling

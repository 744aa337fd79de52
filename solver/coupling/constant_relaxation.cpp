#include "solver/coupling/constant_relaxation.hpp"

#include <stdexcept>

namespace fsidoe::coupling {

ConstantRelaxation::ConstantRelaxation(double omega) : omega_(omega) {
  if (!(omega > 0 && omega <= 1)) throw std::invalid_argument("relaxation factor must be in (0, 1]");
}

Eigen::VectorXd ConstantRelaxation::perform_acceleration(const Eigen::VectorXd& x,
                                                         const Eigen::VectorXd& x_tilde) {
  return x + omega_ * (x_tilde - x);
}

}  // namespace fsidoe::coupling

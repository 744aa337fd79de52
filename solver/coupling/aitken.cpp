#include "solver/coupling/aitken.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "solver/io/binary_io.hpp"

namespace fsidoe::coupling {

Aitken::Aitken(double omega0) : omega0_(omega0), omega_(omega0) {
  if (!(omega0 > 0 && omega0 <= 1)) throw std::invalid_argument("omega0 must be in (0, 1]");
}

void Aitken::initialize(Eigen::Index size) {
  previous_residual_ = Eigen::VectorXd::Zero(size);
  iteration_ = 0;
}

Eigen::VectorXd Aitken::perform_acceleration(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde) {
  const Eigen::VectorXd residual = x_tilde - x;
  if (iteration_ == 0) {
    omega_ = last_step_omega_ == 0 ? omega0_ : std::min(std::abs(last_step_omega_), omega0_);
  } else {
    const Eigen::VectorXd change = residual - previous_residual_;
    const double change_squared = change.squaredNorm();
    // An unchanged residual carries no curvature information: keep ω.
    if (change_squared > 0) omega_ = -omega_ * previous_residual_.dot(change) / change_squared;
  }
  previous_residual_ = residual;
  ++iteration_;
  return x + omega_ * residual;
}

void Aitken::iterations_converged() {
  last_step_omega_ = omega_;
  iteration_ = 0;
}

void Aitken::save(std::ostream& out) const {
  io::binary::write(out, last_step_omega_);
  io::binary::write(out, omega_);
}

void Aitken::load(std::istream& in) {
  io::binary::read(in, last_step_omega_);
  io::binary::read(in, omega_);
  iteration_ = 0;
}

}  // namespace fsidoe::coupling

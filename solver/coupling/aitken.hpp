// Dynamic Aitken Δ² relaxation (Irons & Tuck 1969; Küttler & Wall, Comput. Mech. 43, 2008):
// ω_{i+1} = −ω_i r_iᵀ(r_{i+1} − r_i) / ‖r_{i+1} − r_i‖², x ← x + ω r. The first ω of a time step is the
// previous step's last one, capped by ω0 in magnitude (ω0 itself on the first step).
#pragma once

#include "solver/coupling/acceleration.hpp"

namespace fsidoe::coupling {

class Aitken final : public Acceleration {
 public:
  explicit Aitken(double omega0);

  void initialize(Eigen::Index size) override;
  Eigen::VectorXd perform_acceleration(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde) override;
  void iterations_converged() override;

  std::string name() const override { return "aitken"; }
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  double omega() const { return omega_; }

 private:
  double omega0_;
  double omega_;
  double last_step_omega_ = 0;  // 0: no step has converged yet
  int iteration_ = 0;           // within the current step
  Eigen::VectorXd previous_residual_;
};

}  // namespace fsidoe::coupling

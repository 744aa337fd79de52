// Constant under-relaxation: x ← x + ω r.
#pragma once

#include "solver/coupling/acceleration.hpp"

namespace fsidoe::coupling {

class ConstantRelaxation final : public Acceleration {
 public:
  explicit ConstantRelaxation(double omega);

  void initialize(Eigen::Index) override {}
  Eigen::VectorXd perform_acceleration(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde) override;
  void iterations_converged() override {}

  std::string name() const override { return "constant"; }
  void save(std::ostream&) const override {}
  void load(std::istream&) override {}

 private:
  double omega_;
};

}  // namespace fsidoe::coupling

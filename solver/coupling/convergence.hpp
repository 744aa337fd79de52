// Convergence measures of the coupling residual r = x̃ − x.
#pragma once

#include <Eigen/Dense>
#include <memory>

namespace fsidoe::coupling {

class ConvergenceMeasure {
 public:
  virtual ~ConvergenceMeasure() = default;
  virtual bool converged(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde) const = 0;
};

// ‖r‖₂ < tolerance (the reference study's criterion).
class AbsoluteConvergence final : public ConvergenceMeasure {
 public:
  explicit AbsoluteConvergence(double tolerance) : tolerance_(tolerance) {}
  bool converged(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde) const override {
    return (x_tilde - x).norm() < tolerance_;
  }

 private:
  double tolerance_;
};

// ‖r‖₂ < tolerance · ‖x̃‖₂.
class RelativeConvergence final : public ConvergenceMeasure {
 public:
  explicit RelativeConvergence(double tolerance) : tolerance_(tolerance) {}
  bool converged(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde) const override {
    return (x_tilde - x).norm() < tolerance_ * x_tilde.norm();
  }

 private:
  double tolerance_;
};

}  // namespace fsidoe::coupling

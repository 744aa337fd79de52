// Interface quasi-Newton with an approximation of the inverse Jacobian from a least-squares model
// (IQN-ILS; Degroote, Bathe & Vierendeels, Comput. Struct. 87, 2009): with V the differences of the
// residuals and W those of the solver outputs x̃, x ← x̃ + W c where c minimizes ‖V c + r‖; the columns
// of the last `reuse` converged time steps are kept behind the current step's.
#pragma once

#include <deque>

#include "solver/coupling/acceleration.hpp"

namespace fsidoe::coupling {

class IqnIls final : public Acceleration {
 public:
  // omega0: relaxation of the very first iteration (before any difference exists);
  // filter_limit: QR filter of nearly dependent columns (see impl/filtered_qr.hpp).
  IqnIls(double omega0, int reuse, double filter_limit);

  void initialize(Eigen::Index size) override;
  Eigen::VectorXd perform_acceleration(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde) override;
  void iterations_converged() override;

  std::string name() const override { return "iqn-ils"; }
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  // Columns currently available to the least-squares model (this step's plus the reused ones).
  Eigen::Index columns() const;

 private:
  struct Differences {
    Eigen::MatrixXd V, W;  // newest column first
  };

  double omega0_;
  int reuse_;
  double filter_limit_;
  Eigen::Index size_ = 0;
  int iteration_ = 0;
  Eigen::VectorXd previous_residual_, previous_x_tilde_;
  Differences current_;
  std::deque<Differences> past_;  // newest step first
};

}  // namespace fsidoe::coupling

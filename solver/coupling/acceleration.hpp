// Acceleration of the fixed-point iteration x ← S(F(x)) of a partitioned time step, after preCICE's
// acceleration/ module: one object per coupling, three verbs per time step.
#pragma once

#include <Eigen/Dense>
#include <iosfwd>
#include <string>

namespace fsidoe::coupling {

class Acceleration {
 public:
  virtual ~Acceleration() = default;

  // Before the first step: the length of the coupled vector.
  virtual void initialize(Eigen::Index size) = 0;
  // One iteration: `x` went into the solvers, `x_tilde` came out (residual r = x̃ − x); returns the
  // next x.
  virtual Eigen::VectorXd perform_acceleration(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde) = 0;
  // The iterations of the time step converged: keep what later steps reuse, start the next step.
  virtual void iterations_converged() = 0;

  virtual std::string name() const = 0;
  virtual void save(std::ostream& out) const = 0;
  virtual void load(std::istream& in) = 0;
};

}  // namespace fsidoe::coupling

// The coupling iterations of one time step: x ← acceleration(x, S(F(x))) until converged.
#pragma once

#include <functional>

#include "solver/coupling/acceleration.hpp"
#include "solver/coupling/convergence.hpp"

namespace fsidoe::coupling {

struct StepIterations {
  int iterations = 0;   // evaluations of S∘F (the sub-iterations N_FSI of the step)
  double residual = 0;  // ‖x̃ − x‖₂ of the last one
  bool converged = false;
};

// `x` holds the predictor on entry and the accepted iterate (the one the solvers last saw) on exit.
// Calls acceleration.iterations_converged() when converged; throws nothing itself (a non-finite
// residual ends the iterations unconverged).
StepIterations iterate_step(
    Acceleration& acceleration, const ConvergenceMeasure& convergence, int max_iterations, Eigen::VectorXd& x,
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& fixed_point_operator);

}  // namespace fsidoe::coupling

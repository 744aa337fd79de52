// Modal analysis: the generalized eigenproblem K φ = ω² M φ about the reference configuration.
#pragma once

#include <Eigen/Dense>

#include "solver/structure/structural_model.hpp"

namespace fsidoe::structure {

struct Modes {
  Eigen::VectorXd omega;   // circular frequencies, ascending
  Eigen::MatrixXd shapes;  // mass-normalized mode shapes, one per column
};

// The `count` lowest modes (all when count ≤ 0) of the tangent at q = 0.
Modes modal_analysis(const StructuralModel& model, int count = 0);

}  // namespace fsidoe::structure

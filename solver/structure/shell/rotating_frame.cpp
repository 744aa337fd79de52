#include "solver/structure/shell/rotating_frame.hpp"

namespace fsidoe::structure::shell {

FrameInertia::FrameInertia(const LinearShell& shell) {
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  euler = shell.body_load([&](const Eigen::Vector3d& X) -> Eigen::Vector3d { return -axis.cross(X); });
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - axis * axis.transpose();
  centrifugal = shell.body_load([&](const Eigen::Vector3d& X) -> Eigen::Vector3d { return P * X; });
  const DofMap& map = shell.dof_map();
  softening = map.restrict_matrix(assemble_translation_operator(shell.mesh(), shell.material(), P));
  Eigen::Matrix3d cross;
  cross << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
  coupling = map.restrict_matrix(assemble_translation_operator(shell.mesh(), shell.material(), cross));
}

Eigen::VectorXd FrameInertia::load(const FrameMotion& frame) const {
  return frame.acceleration * euler + frame.rate * frame.rate * centrifugal;
}

SparseMatrix FrameInertia::stiffness(const FrameMotion& frame) const {
  // Both terms always summed, so that the sum keeps one sparsity pattern.
  return frame.acceleration * coupling - frame.rate * frame.rate * softening;
}

}  // namespace fsidoe::structure::shell

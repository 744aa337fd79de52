#include "solver/structure/shell/corotational_frame_shell.hpp"

#include <cmath>

namespace fsidoe::structure::shell {

Eigen::Matrix3d rotation_of_vector(const Eigen::Vector3d& psi) {
  const double angle = psi.norm();
  if (angle == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, psi / angle).toRotationMatrix();
}

Eigen::Matrix3d spin_map(const Eigen::Vector3d& psi) {
  Eigen::Matrix3d W;
  W << 0, -psi.z(), psi.y(), psi.z(), 0, -psi.x(), -psi.y(), psi.x(), 0;
  const double t2 = psi.squaredNorm(), t = std::sqrt(t2);
  // (1 − cos θ)/θ² as 2 sin²(θ/2)/θ² (no cancellation); (θ − sin θ)/θ³ by its series below 0.1 (to
  // round-off there), where the difference would cancel.
  const double half = 0.5 * t;
  const double a = t2 == 0 ? 0.5 : 0.5 * std::pow(std::sin(half) / half, 2);
  const double b =
      t < 0.1 ? 1.0 / 6 - t2 * (1.0 / 120 - t2 * (1.0 / 5040 - t2 / 362880)) : (t - std::sin(t)) / (t2 * t);
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

CorotationalFrameShell::CorotationalFrameShell(ShellMesh mesh, const ShellMaterial& material,
                                               const Constraints& constraints)
    : reference_(mesh, material, constraints),
      corotational_(std::move(mesh), material, constraints),
      inertia_(reference_) {
  set_frame({});
}

void CorotationalFrameShell::set_frame(const FrameMotion& frame) {
  if (revision_ > 0 && frame.rate == frame_.rate && frame.acceleration == frame_.acceleration) return;
  frame_stiffness_ = inertia_.stiffness(frame);
  frame_ = frame;
  ++revision_;
}

CorotationalState CorotationalFrameShell::state(const Eigen::VectorXd& q) const {
  const Eigen::VectorXd all = reference_.dof_map().expand(q);
  CorotationalState s = corotational_.reference();
  for (std::size_t n = 0; n < s.displacement.size(); ++n) {
    s.displacement[n] = all.segment<3>(dofs_per_node * n);
    s.rotation[n] = rotation_of_vector(all.segment<3>(dofs_per_node * n + 3));
  }
  return s;
}

std::vector<Eigen::Matrix3d> CorotationalFrameShell::spin_maps(const Eigen::VectorXd& q) const {
  const Eigen::VectorXd all = reference_.dof_map().expand(q);
  std::vector<Eigen::Matrix3d> maps(reference_.mesh().nodes.size());
  for (std::size_t n = 0; n < maps.size(); ++n) maps[n] = spin_map(all.segment<3>(dofs_per_node * n + 3));
  return maps;
}

Eigen::VectorXd CorotationalFrameShell::internal_force(const Eigen::VectorXd& q) const {
  return corotational_.internal_force(state(q), spin_maps(q)) + frame_stiffness_ * q;
}

SparseMatrix CorotationalFrameShell::tangent_stiffness(const Eigen::VectorXd& q) const {
  return corotational_.tangent_stiffness(state(q), spin_maps(q)) + frame_stiffness_;
}

double CorotationalFrameShell::strain_energy(const Eigen::VectorXd& q) const {
  return corotational_.strain_energy(state(q));
}

}  // namespace fsidoe::structure::shell

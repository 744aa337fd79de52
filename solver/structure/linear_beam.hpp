// Linear Euler–Bernoulli cantilever, Hermite cubic elements, consistent mass. Free DOFs per node
// (w, θ), nodes 1..N (node 0 is the clamp). The beam is inextensible: material points move in y only.
#pragma once

#include <array>

#include "solver/structure/structural_model.hpp"

namespace fsidoe::structure {

class LinearBeam final : public StructuralModel {
 public:
  explicit LinearBeam(const BeamSection& section);

  int dofs() const override { return 2 * section().elements; }
  bool linear() const override { return true; }
  const SparseMatrix& mass() const override { return mass_; }
  Eigen::VectorXd internal_force(const Eigen::VectorXd& q) const override { return stiffness_ * q; }
  SparseMatrix tangent_stiffness(const Eigen::VectorXd&) const override { return stiffness_; }
  double strain_energy(const Eigen::VectorXd& q) const override { return 0.5 * q.dot(stiffness_ * q); }
  Eigen::VectorXd rigid_translation_inertia() const override { return rigid_inertia_; }
  Eigen::VectorXd uniform_transverse_load(double q) const override;
  Eigen::Vector2d point_displacement(double X, const Eigen::VectorXd& q) const override;
  PointJacobian point_jacobian(double X, const Eigen::VectorXd& q) const override;

 private:
  // Global free DOFs (w1, θ1, w2, θ2) of element e; −1 where clamped.
  std::array<int, 4> element_dofs(int e) const;

  SparseMatrix mass_, stiffness_;
  Eigen::VectorXd rigid_inertia_;
};

}  // namespace fsidoe::structure

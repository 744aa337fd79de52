// Geometrically nonlinear 2D beam: co-rotational Euler–Bernoulli elements (Crisfield, "Non-linear
// Finite Element Analysis of Solids and Structures", vol. 1, ch. 7). Free DOFs per node (u, w, θ),
// nodes 1..N. Large rotations, small strains; the mass is the constant consistent mass of the
// reference configuration (Crisfield's simplification; the gyroscopic terms it drops are small for
// the slender plate).
#pragma once

#include <array>

#include "solver/structure/structural_model.hpp"

namespace fsidoe::structure {

class CorotationalBeam final : public StructuralModel {
 public:
  explicit CorotationalBeam(const BeamSection& section);

  int dofs() const override { return 3 * section().elements; }
  bool linear() const override { return false; }
  const SparseMatrix& mass() const override { return mass_; }
  Eigen::VectorXd internal_force(const Eigen::VectorXd& q) const override;
  SparseMatrix tangent_stiffness(const Eigen::VectorXd& q) const override;
  double strain_energy(const Eigen::VectorXd& q) const override;
  Eigen::VectorXd rigid_translation_inertia() const override { return rigid_inertia_; }
  Eigen::VectorXd uniform_transverse_load(double q) const override;
  Eigen::Vector2d point_displacement(double X, const Eigen::VectorXd& q) const override;
  PointJacobian point_jacobian(double X, const Eigen::VectorXd& q) const override;

 private:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  // The element's current chord and local (deformational) displacements.
  struct Kinematics {
    double x21, z21, length, c, s;
    double axial;           // u_l = l − L0
    double theta1, theta2;  // nodal rotations relative to the chord
    Vector6 r, z;           // δl = r·δq_e, δβ = z·δq_e / l
  };

  std::array<int, 6> element_dofs(int e) const;
  Vector6 element_values(int e, const Eigen::VectorXd& q) const;
  Kinematics kinematics(const Vector6& qe) const;

  double element_length() const { return section().length / section().elements; }

  SparseMatrix mass_;
  Eigen::VectorXd rigid_inertia_;
};

}  // namespace fsidoe::structure

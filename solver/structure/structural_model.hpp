// A discretized cantilever: its unknowns q are the free DOFs relative to a frame that moves with the
// clamp (a rigid translation in y, the plunge), so the clamp's motion enters only as the inertial load
// −(M r) ḧ with r the rigid translation (rigid_translation_inertia()).
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <vector>

#include "solver/structure/beam_section.hpp"

namespace fsidoe::structure {

using SparseMatrix = Eigen::SparseMatrix<double>;

// Derivative of a material point's displacement with respect to the DOFs of its element:
// d(displacement) = values · dq[dofs]; a dof of −1 is clamped (and contributes nothing).
struct PointJacobian {
  std::vector<int> dofs;
  Eigen::Matrix<double, 2, Eigen::Dynamic> values;
};

class StructuralModel {
 public:
  explicit StructuralModel(const BeamSection& section) : section_(section) {}
  virtual ~StructuralModel() = default;

  const BeamSection& section() const { return section_; }
  virtual int dofs() const = 0;
  virtual bool linear() const = 0;

  // Constant (consistent) mass matrix of the free DOFs.
  virtual const SparseMatrix& mass() const = 0;
  virtual Eigen::VectorXd internal_force(const Eigen::VectorXd& q) const = 0;
  virtual SparseMatrix tangent_stiffness(const Eigen::VectorXd& q) const = 0;
  virtual double strain_energy(const Eigen::VectorXd& q) const = 0;

  // (M_full r) restricted to the free DOFs, r = unit rigid translation in y of every node, clamp included.
  virtual Eigen::VectorXd rigid_translation_inertia() const = 0;
  // Consistent load of a uniform transverse (y) load q per length, in the reference configuration.
  virtual Eigen::VectorXd uniform_transverse_load(double q) const = 0;
  // Load vector of a force (fx, fy) at the tip.
  Eigen::VectorXd tip_load(const Eigen::Vector2d& force) const;

  // Displacement (x, y) of the material point at reference abscissa X ∈ [x_root, x_root + L],
  // and its Jacobian (for velocities, J q̇, and for conservative load transfer, Jᵀ F).
  virtual Eigen::Vector2d point_displacement(double X, const Eigen::VectorXd& q) const = 0;
  virtual PointJacobian point_jacobian(double X, const Eigen::VectorXd& q) const = 0;

 protected:
  // Element index and local coordinate ξ ∈ [0, 1] of reference abscissa X.
  std::pair<int, double> locate(double X) const;

 private:
  BeamSection section_;
};

}  // namespace fsidoe::structure

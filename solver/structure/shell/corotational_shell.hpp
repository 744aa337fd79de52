// Geometrically nonlinear statics of the flat shell by the element-independent co-rotational
// formulation (C. C. Rankin & B. Nour-Omid, Comput. Struct. 30, 1988; C. A. Felippa & B. Haugen, CMAME
// 194, 2005): each triangle's rigid motion is followed by a frame attached to its current corners (e1
// along corner 0 → 1, e3 the normal, origin the centroid); the deformational displacements and rotations
// relative to it, small, go through the linear element's stiffness. Large rotations, small strains.
//
// State: nodal displacements and nodal rotation matrices (reference triad → current). Increments are
// translations δu and spins ω (R ← exp([ω]×) R), so no rotation parameterization is singular however far
// a node turns. The deformational rotation θ̄ is that of R̄ = R_c R R_0ᵀ, from the axial vector of its
// skew part (sin θ̄ · axis) with a series for asin: good while an element's own rotations stay below
// ~20° (strains small). The internal force is the exact gradient of the energy,
// from forward automatic differentiation of the deformational DOFs d̄ (J = ∂d̄/∂(δu, ω)); the tangent
// is its Gauss–Newton part Jᵀ K̄ J (the terms in the element's forces times ∂²d̄ are left out: Newton then
// converges linearly, to the same, exact, equilibrium).
#pragma once

#include <vector>

#include "solver/structure/shell/linear_shell.hpp"

namespace fsidoe::structure::shell {

struct CorotationalState {
  std::vector<Eigen::Vector3d> displacement;
  std::vector<Eigen::Matrix3d> rotation;
};

struct CorotationalOptions {
  int load_steps = 20;
  double tolerance = 1e-10;  // on the increment, relative to 1 + the largest displacement
  int max_iterations = 200;  // per load step
};

class CorotationalShell {
 public:
  CorotationalShell(ShellMesh mesh, const ShellMaterial& material, const Constraints& constraints);

  int dofs() const { return dof_map_.free(); }
  const ShellMesh& mesh() const { return mesh_; }
  const DofMap& dof_map() const { return dof_map_; }
  CorotationalState reference() const;

  double strain_energy(const CorotationalState& state) const;
  // Conjugate to (δu, ω) over the free DOFs.
  Eigen::VectorXd internal_force(const CorotationalState& state) const;
  SparseMatrix tangent_stiffness(const CorotationalState& state) const;
  // The same, conjugate to (δu, δψ) of a model whose nodal rotations are parameters ψ with spins
  // ω_n = spin_maps[n] δψ_n (one 3 × 3 map per node of the mesh): Tᵀ f and Tᵀ K T.
  Eigen::VectorXd internal_force(const CorotationalState& state,
                                 const std::vector<Eigen::Matrix3d>& spin_maps) const;
  SparseMatrix tangent_stiffness(const CorotationalState& state,
                                 const std::vector<Eigen::Matrix3d>& spin_maps) const;
  // The state after the free-DOF increment (δu, ω).
  CorotationalState update(const CorotationalState& state, const Eigen::VectorXd& increment) const;

  // Equilibrium under `load` (free DOFs: forces, and moments about fixed global axes — conservative
  // while the rotations stay about one axis, as in the tests), in equal load steps from the reference.
  CorotationalState solve_static(const Eigen::VectorXd& load, const CorotationalOptions& options = {}) const;

 private:
  struct ElementResponse {
    double energy;
    Eigen::Matrix<double, 18, 1> force;
    Eigen::Matrix<double, 18, 18> stiffness;
  };
  ElementResponse element_response(int e, const CorotationalState& state) const;
  // Its force and stiffness with the rotation DOFs of its corners mapped by `spin_maps` (none: spins).
  ElementResponse mapped_response(int e, const CorotationalState& state,
                                  const std::vector<Eigen::Matrix3d>* spin_maps) const;
  Eigen::VectorXd assemble_force(const CorotationalState& state,
                                 const std::vector<Eigen::Matrix3d>* spin_maps) const;
  SparseMatrix assemble_tangent(const CorotationalState& state,
                                const std::vector<Eigen::Matrix3d>* spin_maps) const;
  void check_maps(const std::vector<Eigen::Matrix3d>& spin_maps) const;

  ShellMesh mesh_;
  DofMap dof_map_;
  std::vector<Eigen::Matrix<double, 18, 18>> local_stiffness_;
  std::vector<Eigen::Matrix3d> reference_frame_;
};

}  // namespace fsidoe::structure::shell

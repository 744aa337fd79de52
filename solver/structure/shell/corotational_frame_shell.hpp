// The co-rotational shell (solver/structure/shell/corotational_shell.hpp: Rankin & Nour-Omid; Felippa &
// Haugen) in the root's rotating frame (rotating_frame.hpp), as a DiscreteModel for the TimeIntegrator:
// large displacements and rotations relative to the frame, small strains.
//
// Free DOFs q = (u, ψ) per node: the translation relative to the frame and the rotation vector of the
// nodal rotation, R = exp([ψ]×) (additive, so the time scheme's updates apply as they are; the
// deformation relative to the frame stays well below the 180° where ψ is singular). The internal force
// is Tᵀ f of the co-rotational force f conjugate to the spins, with T(ψ) the map δψ → ω of
// δR = [ω]× R, so it is the exact gradient of the co-rotational strain energy in q; the tangent is
// Tᵀ K T of its Gauss–Newton tangent K (the derivatives of T and of the element frames, times the forces,
// left out: Newton converges linearly to the exact equilibrium).
//
// The mass is the constant consistent mass of the reference configuration (the co-rotational beam's
// simplification, after Crisfield: the kinetic energy's dependence on the rotations is left out). The
// frame's inertial loads, spin softening, Euler and Coriolis terms are the linear rotating-frame shell's
// (exactly linear in u), but there is no linear K_G: the centrifugal stiffening comes from the membrane
// tension turning with the elements, that is from the co-rotational membrane–bending coupling itself.
//   M a + 2φ̇ E v + Tᵀ f(q) + (φ̈ E − φ̇² S) q = f_ext + φ̈ f_Euler + φ̇² f_centrifugal.
#pragma once

#include <vector>

#include "solver/structure/shell/corotational_shell.hpp"
#include "solver/structure/shell/rotating_frame.hpp"

namespace fsidoe::structure::shell {

class CorotationalFrameShell final : public FrameShell {
 public:
  CorotationalFrameShell(ShellMesh mesh, const ShellMaterial& material, const Constraints& constraints);

  void set_frame(const FrameMotion& frame) override;
  const FrameMotion& frame() const override { return frame_; }
  Eigen::VectorXd inertial_load() const override { return inertia_.load(frame_); }
  const LinearShell& shell() const override { return reference_; }

  int dofs() const override { return reference_.dofs(); }
  bool linear() const override { return false; }
  const SparseMatrix& mass() const override { return reference_.mass(); }
  Eigen::VectorXd internal_force(const Eigen::VectorXd& q) const override;
  SparseMatrix tangent_stiffness(const Eigen::VectorXd& q) const override;
  // The co-rotational elastic energy (without the centrifugal potential).
  double strain_energy(const Eigen::VectorXd& q) const override;
  std::optional<SparseMatrix> damping() const override {
    return SparseMatrix(2 * frame_.rate * inertia_.coupling);
  }
  bool symmetric() const override { return frame_.rate == 0 && frame_.acceleration == 0; }
  std::uint64_t matrices_revision() const override { return revision_; }

  // The nodal displacements and rotation matrices of the free DOFs q.
  CorotationalState state(const Eigen::VectorXd& q) const;
  const CorotationalShell& corotational() const { return corotational_; }

 private:
  // T(ψ_n) of every node of q.
  std::vector<Eigen::Matrix3d> spin_maps(const Eigen::VectorXd& q) const;

  LinearShell reference_;
  CorotationalShell corotational_;
  FrameInertia inertia_;
  SparseMatrix frame_stiffness_;  // φ̈ E − φ̇² S of the current frame
  FrameMotion frame_;
  std::uint64_t revision_ = 0;
};

// exp([ψ]×) and the map T(ψ) of δψ to the spin ω of δR = [ω]× R (R = exp([ψ]×)):
//   T = I + (1 − cos θ)/θ² [ψ]× + (θ − sin θ)/θ³ [ψ]×²,  θ = |ψ|.
Eigen::Matrix3d rotation_of_vector(const Eigen::Vector3d& psi);
Eigen::Matrix3d spin_map(const Eigen::Vector3d& psi);

}  // namespace fsidoe::structure::shell

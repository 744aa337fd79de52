// The linear shell in the root's rotating frame (solver/structure/shell/rotating_frame.hpp: the frame's
// inertial terms). Displacements relative to the frame are small. The reference centrifugal load puts the
// membrane in tension: its resultants for a unit φ̇² give the geometric stiffness K_G (centrifugal
// stiffening), scaled by φ̇². The model is
//   M a + 2φ̇ E v + (K + φ̇² (K_G − S) + φ̈ E) q = f_ext + φ̈ f_Euler + φ̇² f_centrifugal;
// a TimeIntegrator refactors when φ̇, φ̈ change (matrices_revision()).
#pragma once

#include "solver/structure/shell/rotating_frame.hpp"

namespace fsidoe::structure::shell {

class RotatingFrameShell final : public FrameShell {
 public:
  RotatingFrameShell(ShellMesh mesh, const ShellMaterial& material, const Constraints& constraints);

  void set_frame(const FrameMotion& frame) override;
  const FrameMotion& frame() const override { return frame_; }
  Eigen::VectorXd inertial_load() const override { return inertia_.load(frame_); }
  const LinearShell& shell() const override { return shell_; }

  int dofs() const override { return shell_.dofs(); }
  bool linear() const override { return true; }
  const SparseMatrix& mass() const override { return shell_.mass(); }
  Eigen::VectorXd internal_force(const Eigen::VectorXd& q) const override { return tangent_ * q; }
  SparseMatrix tangent_stiffness(const Eigen::VectorXd&) const override { return tangent_; }
  // The elastic energy ½ qᵀ K q (without the centrifugal potential).
  double strain_energy(const Eigen::VectorXd& q) const override { return shell_.strain_energy(q); }
  std::optional<SparseMatrix> damping() const override {
    return SparseMatrix(2 * frame_.rate * inertia_.coupling);
  }
  bool symmetric() const override { return frame_.rate == 0 && frame_.acceleration == 0; }
  std::uint64_t matrices_revision() const override { return revision_; }

  // The parts, over the free DOFs: f_Euler and f_centrifugal for φ̈ = 1 and φ̇² = 1, K_G, S and E.
  const Eigen::VectorXd& euler_load_per_acceleration() const { return inertia_.euler; }
  const Eigen::VectorXd& centrifugal_load_per_rate_squared() const { return inertia_.centrifugal; }
  const SparseMatrix& geometric_stiffness_per_rate_squared() const { return geometric_; }
  const SparseMatrix& spin_softening_per_rate_squared() const { return inertia_.softening; }
  const SparseMatrix& rotation_coupling() const { return inertia_.coupling; }

 private:
  LinearShell shell_;
  FrameInertia inertia_;
  SparseMatrix geometric_, tangent_;
  FrameMotion frame_;
  std::uint64_t revision_ = 0;
};

}  // namespace fsidoe::structure::shell

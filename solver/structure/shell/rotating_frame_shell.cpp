#include "solver/structure/shell/rotating_frame_shell.hpp"

#include <Eigen/SparseCholesky>
#include <stdexcept>

namespace fsidoe::structure::shell {

RotatingFrameShell::RotatingFrameShell(ShellMesh mesh, const ShellMaterial& material,
                                       const Constraints& constraints)
    : shell_(std::move(mesh), material, constraints), inertia_(shell_) {
  // The membrane prestress of a unit φ̇²: the linear static response to the centrifugal load.
  Eigen::SimplicialLDLT<SparseMatrix> solver(shell_.stiffness());
  if (solver.info() != Eigen::Success || (solver.vectorD().array() <= 0).any())
    throw std::invalid_argument("rotating frame shell: the stiffness is singular (is the root clamped?)");
  const Eigen::VectorXd prestress = solver.solve(inertia_.centrifugal);
  // A singular K need not show in the pivots (round-off leaves them small but positive): the residual
  // of the solve shows it.
  if (!prestress.allFinite() ||
      (shell_.stiffness() * prestress - inertia_.centrifugal).norm() > 1e-8 * inertia_.centrifugal.norm())
    throw std::invalid_argument("rotating frame shell: the stiffness is singular (is the root clamped?)");
  const DofMap& map = shell_.dof_map();
  geometric_ =
      map.restrict_matrix(assemble_geometric_stiffness(shell_.mesh(), material, map.expand(prestress)));
  set_frame({});
}

void RotatingFrameShell::set_frame(const FrameMotion& frame) {
  if (revision_ > 0 && frame.rate == frame_.rate && frame.acceleration == frame_.acceleration) return;
  const double r2 = frame.rate * frame.rate;
  // Every term always summed, so that the tangent keeps one sparsity pattern.
  tangent_ =
      shell_.stiffness() + r2 * (geometric_ - inertia_.softening) + frame.acceleration * inertia_.coupling;
  frame_ = frame;
  ++revision_;
}

}  // namespace fsidoe::structure::shell

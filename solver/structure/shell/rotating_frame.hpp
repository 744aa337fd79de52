// What the shells in the frame of a root that rotates about the x axis (the root chord; y spanwise, z
// normal to the undeformed wing) by φ(t), Ω = φ̇ e_x, share: the frame's motion, its inertial terms over a
// shell's free DOFs and the interface through which the flapping wing drives either shell.
// The imposed rotation enters as the inertial loads of the frame (per unit mass, at X + u):
//   Euler        −Ω̇ × (X + u)              reference part: the main normal load of a flapping wing;
//   centrifugal  −Ω × (Ω × (X + u)) = φ̇² P (X + u),  P = I − e_x e_xᵀ;
//   Coriolis     −2 Ω × u̇,
// all exactly linear in u. With E = ∫ρh Nᵀ[e_x]×N dA (skew) and S = ∫ρh Nᵀ P N dA over the reference
// configuration they are  φ̈ f_Euler + φ̇² f_centrifugal − (φ̈ E − φ̇² S) q − 2φ̇ E v.
#pragma once

#include "solver/structure/shell/linear_shell.hpp"

namespace fsidoe::structure::shell {

struct FrameMotion {
  double rate = 0.0;          // φ̇
  double acceleration = 0.0;  // φ̈
};

// The frame's inertial terms over the free DOFs of `shell` (its consistent mass and shape functions).
struct FrameInertia {
  explicit FrameInertia(const LinearShell& shell);

  // φ̈ f_Euler + φ̇² f_centrifugal.
  Eigen::VectorXd load(const FrameMotion& frame) const;
  // (φ̈ E − φ̇² S): the inertial terms on the displacement, moved to the left-hand side.
  SparseMatrix stiffness(const FrameMotion& frame) const;

  Eigen::VectorXd euler;        // f_Euler for φ̈ = 1
  Eigen::VectorXd centrifugal;  // f_centrifugal for φ̇² = 1
  SparseMatrix softening;       // S
  SparseMatrix coupling;        // E
};

// A shell model in the rotating frame: its unknowns are displacements relative to the frame. set_frame()
// sets φ̇, φ̈ of the step to be solved (before TimeIntegrator::solve; and that of the start before
// initialize or load); the caller adds inertial_load() to the external load.
class FrameShell : public DiscreteModel {
 public:
  virtual void set_frame(const FrameMotion& frame) = 0;
  virtual const FrameMotion& frame() const = 0;
  // φ̈ f_Euler + φ̇² f_centrifugal over the free DOFs, for the current frame.
  virtual Eigen::VectorXd inertial_load() const = 0;
  // The linear shell of the reference configuration: mesh, DOF map (translations are the free DOFs of
  // global DOFs 6n … 6n + 2 in both models), mass; its modes are the wing's in vacuo.
  virtual const LinearShell& shell() const = 0;
};

}  // namespace fsidoe::structure::shell

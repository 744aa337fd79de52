// Time stepping of the incompressible Navier-Stokes equations on the staggered grid by the fractional-step
// projection of Kim & Moin (1985, J. Comput. Phys. 59) in its incremental-pressure form (van Kan 1986,
// SIAM J. Sci. Stat. Comput. 7): Adams-Bashforth 2 for convection (Euler on the first step; central or
// QUICK, see operators.hpp), Crank-Nicolson for diffusion; second order in time.
//
//   (u* - u^n)/dt = -(3/2 N(u^n) - 1/2 N(u^(n-1))) + nu/2 (L u* + L u^n) + nu b_wall - G p^(n-1/2)
//   D G phi = D u* / dt,    u^(n+1) = u* - dt G phi,    p^(n+1/2) = p^(n-1/2) + phi
//
// Two KSPs: the momentum system (I/dt - nu/2 L) under the prefix ns2d_velocity_ (CG + Jacobi by default:
// it is symmetric positive definite and well conditioned), the pressure Poisson equation under ns2d_
// (GMRES + BoomerAMG by default, the fastest measured; -ns2d_pc_type jacobi for the reference study's
// GMRES + Jacobi, -ns2d_pc_type gamg for PETSc's own algebraic multigrid). The
// Poisson matrix D G is singular (walls or periodic boundaries all round): its null space, the constants,
// is attached and removed from the right-hand side.
#pragma once

#include <string>

#include "solver/fluid/ns2d/operators/operators.hpp"

namespace fsidoe::ns2d {

class FractionalStep {
 public:
  // The grid must outlive the solver. Velocity and pressure start at zero. Central convection by
  // default: QUICK converges at order 2 on the carried Taylor-Green vortex but 1.5 on the one at rest
  // (see its test), not yet explained.
  FractionalStep(const StaggeredGrid& grid, double viscosity, double dt,
                 ConvectionScheme convection = ConvectionScheme::central);

  // The state, to be set before the first step: the velocity must be divergence-free and zero on the
  // pinned wall faces; the pressure is the one at t = -dt/2 (any constant may be added). A free stream
  // starts uniform (u = U on every u face, the outlet's included), any other flow at rest.
  Vec velocity() const { return velocity_; }
  Vec pressure() const { return pressure_; }

  void step();

  // The divergence of `velocity` into the pressure vector `result`: D u plus a free stream's inflow.
  void divergence(Vec velocity, Vec result) const;

  // Immersed boundary by direct forcing (Uhlmann 2005, J. Comput. Phys. 209): after the momentum
  // predictor, the force per unit density F = (U_b - E u*)/dt at the markers is spread, u* += dt H F,
  // before the projection, in three passes (multi-direct forcing). `segment` is the boundary length each
  // marker stands for (about h); its fluid volume is segment * h, h = sqrt(hx hy). A new call replaces the
  // markers (a moving body) and resets U_b to zero.
  void set_immersed_boundary(const Markers& markers, double segment);
  // The markers' velocities U_b, (u, v) per marker, to be set before a step; and the force F of the last
  // step on the fluid (the body feels -F marker_volume() from each marker, per unit density).
  Vec marker_velocity() const { return marker_velocity_; }
  Vec marker_force() const { return marker_force_; }
  double marker_volume() const { return marker_volume_; }

  // The state a step starts from (step count, velocity, pressure, last convection term), kept in memory
  // so that a step can be taken again from it with the markers moved: the sub-iterations of an implicitly
  // coupled FSI step each repeat the same fluid step.
  struct State {
    OwnedVec velocity, pressure, convected_before;
    int steps = 0;
  };
  // Copies the current state into `state` (its vectors are created on first use).
  void save(State& state) const;
  // Returns to a saved state; the immersed boundary and the markers' velocities stay as they are.
  void rewind(const State& state);

  // Checkpoint: the state a step needs (step count, velocity, pressure, last convection term) in one
  // PETSc binary file, vectors in the grid's natural ordering, so that a run restored on any number of
  // ranks continues where it stopped. restore() refuses a file of another grid, viscosity or dt. The
  // immersed boundary is not in the file: the caller sets it up again, as it does each step.
  void checkpoint(const std::string& path) const;
  void restore(const std::string& path);
  int steps() const { return steps_; }
  double time() const { return steps_ * dt_; }
  // Iterations of the last pressure solve.
  PetscInt poisson_iterations() const;
  // Totals over all steps so far of the pressure solves' iterations and wall time (this rank's clock).
  long poisson_iterations_total() const { return poisson_iterations_total_; }
  double poisson_seconds_total() const { return poisson_seconds_total_; }
  KSP poisson_solver() const { return poisson_ksp_; }

 private:
  const StaggeredGrid& grid_;
  double viscosity_, dt_;
  int steps_ = 0;
  long poisson_iterations_total_ = 0;
  double poisson_seconds_total_ = 0;
  OwnedMat gradient_, divergence_, laplacian_, convection_, poisson_, momentum_;
  // The outlet's convective condition: advance_outlet() puts u^(n+1) at the outlet faces of outlet_ (zero
  // elsewhere); set_outlet() copies them, times `scale`, into v's outlet faces.
  void advance_outlet();
  void set_outlet(Vec v, double scale) const;

  OwnedVec face_volumes_, cell_areas_, wall_terms_, inflow_terms_, outlet_, local_, velocity_, pressure_,
      increment_, convected_, convected_before_, rhs_, scratch_, poisson_rhs_;
  OwnedNullSpace constants_;
  OwnedMat interpolation_, spreading_;  // null without an immersed boundary
  OwnedVec marker_velocity_, marker_force_, marker_slip_;
  double marker_volume_ = 0;
  OwnedKSP velocity_ksp_, poisson_ksp_;
};

}  // namespace fsidoe::ns2d

// Unsteady vortex-lattice method with a free wake on a deforming surface (Katz & Plotkin, "Low-Speed
// Aerodynamics", 2nd ed., sec. 13.12–13.13). Lengths, times and the density in the caller's units
// (the cases use the mean chord, U_ref and ρ_f); forces then come in ρ L² V².
#pragma once

#include <mpi.h>

#include <Eigen/Dense>
#include <iosfwd>
#include <optional>

#include "solver/fluid/uvlm3d/biot_savart.hpp"
#include "solver/fluid/uvlm3d/lattice.hpp"

namespace fsidoe::fluid::uvlm {

// Lengths in the caller's unit: the default cores suit a unit (mean) chord and U_ref = 1.
struct UvlmOptions {
  double density = 1;
  Eigen::Vector3d free_stream = Eigen::Vector3d::Zero();  // zero in hover
  double bound_core = 1e-4;  // fixed core radius of the bound rings (a small fraction of a panel)
  double wake_core = 0.02;   // core radius r_0 of a wake segment when shed (the hover wing's: 0.1)
  // Least core of the lattice's segments where they move the wake (see Uvlm::advance).
  double convection_core = 0.06;
  double wake_viscosity = 1e-3;  // ν_eff of the core's growth, r_c² = r_0² + 4 α ν_eff age; 0: fixed
  int wake_rows = 0;             // wake rings kept (the oldest dropped beyond); 0: all
  // The oldest wake_fade_rows of the wake_rows rings fade out before they are dropped: their
  // circulation weighted by ½(1 + cos(π s)), s from 0 to 1 across them. Dropping a ring at full
  // strength jolts the flow near the wing when the wake stays there (hover): at 160 steps a cycle
  // the rigid wing's C_L jumped by ±1.5 from step to step once truncation began.
  int wake_fade_rows = 0;
  bool free_wake = true;  // false: the wake moves with the free stream only
  bool symmetry = true;   // the plane y = 0 mirrors the lattice (the other wing flaps symmetrically)
  // The leading-edge suction force; off by default: the thin sharp-edged plates of the hover
  // campaign separate at the leading edge (at Re ~ 10³ a leading-edge vortex forms there), and the
  // suction of attached flow would give a rigid flapping plate a thrust it does not have.
  bool leading_edge_suction = false;
};

struct PanelLoads {
  // Per panel (i·(span − 1) + j): the force (pressure jump times area along the normal, plus the
  // suction on the leading-edge row), applied at the panel's bound-vortex midpoint.
  Eigen::Matrix3Xd force;
  Eigen::Matrix3Xd point;
  Eigen::VectorXd pressure_jump;  // lower minus upper side (pushing along the ring's normal), in ρ V²
  Eigen::Vector3d total_force = Eigen::Vector3d::Zero();    // of this wing (the image not included)
  Eigen::Vector3d suction_force = Eigen::Vector3d::Zero();  // the part of total_force that is suction
};

// Cumulative wall time of the three parts of a step, in seconds.
struct UvlmTimings {
  double wake_biot_savart = 0;  // the wake's velocity at the surface (in solve)
  double bound_solve = 0;       // influence matrix, LU, loads
  double wake_convection = 0;   // the velocity of every wake point (in advance)
};

class Uvlm {
 public:
  // The surface grid has chord_points × span_points points (at least 2 × 2). Every rank of `comm`
  // holds the whole state and calls solve() and advance() together: the wake's Biot–Savart sums are
  // split over the ranks, each target's sum done on one rank in a fixed order, so any number of ranks
  // gives the same bits.
  Uvlm(int chord_points, int span_points, const UvlmOptions& options, MPI_Comm comm);

  // Loads on the surface at time() + dt (corner points and their velocities in the ground frame),
  // with the wake as it stands convected over dt and the ring shed now: no state changes, so a
  // coupling iteration may call it as often as it needs.
  PanelLoads solve(const SurfaceGrid& points, const SurfaceGrid& velocities, double dt);

  // Accepts the last solve(): the shed ring joins the wake, the wake's velocities are updated, time
  // advances.
  void advance();

  double time() const { return time_; }
  int steps() const { return steps_; }
  const UvlmTimings& timings() const { return timings_; }

  // The accepted state: bound ring circulations per panel; the wake's corner rows (row 0 on the
  // trailing edge's ring line, oldest last: wake_rings() + 1 rows of span points, none before the
  // first step) and its rings' circulations (ring k between rows k and k + 1, at k·(span − 1) + j).
  const Eigen::VectorXd& bound_circulation() const { return bound_gamma_; }
  int wake_rings() const { return static_cast<int>(wake_gamma_.size()) / (span_points_ - 1); }
  const Eigen::Matrix3Xd& wake_points() const { return wake_points_; }
  const Eigen::VectorXd& wake_circulation() const { return wake_gamma_; }

  // Whole state for checkpoint and restart (binary; a restored solver continues bit-identically).
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  struct PendingStep {
    double dt = 0;
    Eigen::VectorXd bound_gamma;
    Eigen::Matrix3Xd wake_points;  // the wake at the new time level, the shed ring's row first
    Eigen::VectorXd wake_gamma;
    Eigen::VectorXd wake_ages;  // per row
    Lattice lattice;
  };

  Segments wake_segments(const Eigen::Matrix3Xd& points, const Eigen::VectorXd& gamma,
                         const Eigen::VectorXd& ages) const;
  Segments bound_segments(const Lattice& lattice, const Eigen::VectorXd& gamma) const;
  // Velocity that `sources` induce at `targets`, the targets split over the ranks.
  Eigen::Matrix3Xd distributed_velocity(const Segments& sources, const Eigen::Matrix3Xd& targets) const;

  int chord_points_, span_points_;
  UvlmOptions options_;
  MPI_Comm comm_;
  double time_ = 0;
  int steps_ = 0;
  Eigen::VectorXd bound_gamma_, previous_gamma_;  // at time() and the level before
  double previous_dt_ = 0;                        // 0 until there is a level before
  // The wake at time(): rows of span points, row 0 the trailing edge's, with ages and velocities.
  Eigen::Matrix3Xd wake_points_, wake_velocity_;
  Eigen::VectorXd wake_gamma_, wake_ages_;
  std::optional<PendingStep> pending_;
  UvlmTimings timings_;
};

}  // namespace fsidoe::fluid::uvlm

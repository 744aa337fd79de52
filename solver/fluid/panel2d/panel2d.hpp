// Unsteady 2D lumped-vortex method on a deforming camber line with a free wake (Katz & Plotkin,
// "Low-Speed Aerodynamics", ch. 13). Units: chord c, free stream U (along +x), fluid density ρ_f.
#pragma once

#include <mpi.h>

#include <Eigen/Dense>
#include <iosfwd>
#include <optional>

#include "solver/fluid/panel2d/frozen_wake.hpp"

namespace fsidoe::fluid {

struct Panel2dOptions {
  int panels = 40;                   // panels on the camber line (the body has panels + 1 nodes)
  double core_radius = 0.0;          // wake vortex smoothing core in chords; 0: a fifth of a panel
  bool leading_edge_suction = true;  // the suction force of the flat-plate leading-edge singularity
  bool free_wake = true;             // false: wake vortices move with the free stream only
  bool skin_friction = true;         // laminar flat-plate drag offset 2·1.328/√Re on C_T
  double Re = 0.0;                   // needed when skin_friction is on
};

// The body at the new time level: nodes from leading to trailing edge, positions and velocities in
// the ground frame.
struct CamberLine {
  Eigen::VectorXd x, y;
  Eigen::VectorXd vx, vy;
};

struct Loads {
  // Force on each node per unit span, in ρ_f U² c: each panel's pressure load split equally to its end
  // nodes, the leading-edge suction on node 0 (friction is in C_T only).
  Eigen::VectorXd fx, fy;
  Eigen::VectorXd pressure_jump;  // per panel, lower minus upper side, in ½ ρ_f U²
  double thrust_coefficient = 0;  // C_T = −F_x / (½ ρ_f U² c), friction offset included when enabled
  double lift_coefficient = 0;    // C_L = F_y / (½ ρ_f U² c)
};

class Panel2d {
 public:
  // Every rank of `comm` holds the whole state; the free-wake update is split over the ranks.
  Panel2d(const Panel2dOptions& options, MPI_Comm comm);

  // Loads on `body` at time() + dt, with the wake as it stands: no state changes, so a coupling
  // iteration may call it as often as it needs.
  Loads solve(const CamberLine& body, double dt);

  // Accepts the last solve(): sheds the trailing-edge vortex, convects the wake over dt, advances time.
  void advance();

  double time() const;
  int wake_size() const;

  // Whole state for checkpoint and restart (binary; a restored solver continues bit-identically).
  void save(std::ostream& out) const;
  void load(std::istream& in);

  // The accepted state at time(): bound circulation per panel (clockwise positive, in U c) and the
  // wake vortices, oldest first (positions in c, circulations in U c).
  const Eigen::VectorXd& bound_circulation() const { return bound_gamma_; }
  const Eigen::VectorXd& wake_x() const { return wake_x_; }
  const Eigen::VectorXd& wake_y() const { return wake_y_; }
  const Eigen::VectorXd& wake_circulation() const { return wake_gamma_; }

 private:
  // What solve() found, kept until advance() accepts it.
  struct PendingStep {
    double dt = 0;
    Eigen::VectorXd body_x, body_y;                 // the body's nodes
    Eigen::VectorXd bound_x, bound_y, bound_gamma;  // bound vortices at the new time level
    double shed_x = 0, shed_y = 0, shed_gamma = 0;  // the vortex shed; the old wake is in frozen_
  };

  double core_radius() const;
  const FrozenWake& frozen_wake(double dt);
  void update_wake_velocities(const PendingStep& step);

  Panel2dOptions options_;
  MPI_Comm comm_;
  double time_ = 0;
  Eigen::VectorXd bound_gamma_;
  // The level before, for the second-order ∂Φ/∂t (previous_dt_ = 0 until there is one).
  Eigen::VectorXd previous_gamma_;
  double previous_dt_ = 0;
  Eigen::VectorXd wake_x_, wake_y_, wake_gamma_;
  // Velocity of each wake vortex at time(): solve() convects the wake with it over its dt.
  Eigen::VectorXd wake_u_, wake_v_;
  Eigen::VectorXd body_x_, body_y_;  // the body's nodes at time(), none before the first step
  std::optional<PendingStep> pending_;
  // The old wake as solve() sees it over a step of frozen_dt_ (derived from the state, built once a step).
  std::optional<FrozenWake> frozen_;
  double frozen_dt_ = 0;
};

}  // namespace fsidoe::fluid

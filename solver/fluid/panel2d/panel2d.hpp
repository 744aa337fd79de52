// Unsteady 2D lumped-vortex method on a deforming camber line with a free wake (Katz & Plotkin,
// "Low-Speed Aerodynamics", ch. 13). Units: chord c, free stream U (along +x), fluid density ρ_f.
#pragma once

#include <mpi.h>

#include <Eigen/Dense>
#include <iosfwd>

namespace fsidoe::fluid {

struct Panel2dOptions {
  int panels = 40;                   // panels on the camber line (the body has panels + 1 nodes)
  double core_radius = 0.0;          // wake vortex smoothing core in chords; 0 picks one from U·dt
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
  Eigen::VectorXd fx,
      fy;  // force on each node per unit span, in ρ_f U² c (panel loads split to their end nodes)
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

 private:
  // (implementation state: options, comm, bound and wake vortices, previous circulation, time)
};

}  // namespace fsidoe::fluid

// The wake over one time step, as it acts on the body while the coupling iterates: vortices far from
// a segment of the body through a local (Taylor) expansion about the segment's centre, the rest
// directly; those far from the whole body enter once, through an expansion shifted to each segment
// (a two-level form of Greengard & Rokhlin's fast multipole method, J. Comput. Phys. 73, 1987).
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace fsidoe::fluid {

// Add to (u, v) the velocity that vortices (clockwise circulation sg) induce at the targets, with a
// smoothing core of squared radius core2 (0: point vortices). Each target's sum runs over the sources
// in their order, whatever the number of targets, so any split of the targets gives the same bits.
// On the body: Krasny's blob tapered to a point vortex at 6 core radii, which the expansions need.
void add_induced_velocity(const double* sx, const double* sy, const double* sg, Eigen::Index sources,
                          const double* tx, const double* ty, Eigen::Index targets, double core2, double* u,
                          double* v);
// In the wake's own roll-up: Krasny's blob 1/(r² + δ²), cheaper where no expansion is needed.
void add_blob_velocity(const double* sx, const double* sy, const double* sg, Eigen::Index sources,
                       const double* tx, const double* ty, Eigen::Index targets, double core2, double* u,
                       double* v);

class FrozenWake {
 public:
  // Vortices at x, y (clockwise circulation gamma), pulling with a blob of squared core core2, on a
  // body close to the camber line with nodes body_x, body_y: within `margin` of it, the expansions hold.
  FrozenWake(Eigen::VectorXd x, Eigen::VectorXd y, Eigen::VectorXd gamma, double core2,
             const Eigen::VectorXd& body_x, const Eigen::VectorXd& body_y, double margin);

  // Adds the velocity at one point on each panel of the body (target i on panel i). A target outside
  // its segment's circle of convergence gets the direct sum.
  void add_velocity(const Eigen::VectorXd& px, const Eigen::VectorXd& py, double* u, double* v) const;

  const Eigen::VectorXd& x() const { return x_; }
  const Eigen::VectorXd& y() const { return y_; }
  const Eigen::VectorXd& gamma() const { return gamma_; }

 private:
  // Panels first_panel..end_panel−1 and what acts on them: the near vortices directly, the far ones
  // through u − iv = Σ_m a_m (z − centre)^m.
  struct Segment {
    Eigen::Index first_panel = 0, end_panel = 0;
    double centre_x = 0, centre_y = 0, radius = 0;
    Eigen::VectorXd near_x, near_y, near_gamma;
    bool expanded = false;
    Eigen::VectorXd a_re, a_im;
  };

  Eigen::VectorXd x_, y_, gamma_;
  double core2_;
  // The disc about the whole body inside which the expansion of the vortices far from it converges
  // (infinite when there is none).
  double body_centre_x_ = 0, body_centre_y_ = 0;
  double body_disc_radius_ = 0;
  std::vector<Segment> segments_;
};

}  // namespace fsidoe::fluid

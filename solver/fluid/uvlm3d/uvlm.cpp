// Unsteady vortex-lattice method with a free wake: Katz & Plotkin, "Low-Speed Aerodynamics" (2nd ed.,
// 2001), sec. 13.12–13.13; the leading-edge suction from the Kutta–Joukowski force of the bound
// vortices, as in solver/fluid/panel2d.
#include "solver/fluid/uvlm3d/uvlm.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "solver/fluid/rank_blocks.hpp"
#include "solver/io/binary_io.hpp"

namespace fsidoe::fluid::uvlm {
namespace {

using Eigen::Index;
using Eigen::Matrix3Xd;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr char kMagic[16] = {'f', 's', 'i', 'd', 'o', 'e', '.', 'u', 'v', 'l', 'm', '3', 'd', '.', '0', '2'};
constexpr double kPi = 3.14159265358979323846;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

using io::binary::write_matrix;
using io::binary::write_value;

void write_options(std::ostream& out, const UvlmOptions& o) {
  write_value(out, o.density);
  for (int k = 0; k < 3; ++k) write_value(out, o.free_stream(k));
  write_value(out, o.bound_core);
  write_value(out, o.wake_core);
  write_value(out, o.wake_viscosity);
  write_value(out, o.convection_core);
  write_value<std::int32_t>(out, o.wake_rows);
  write_value<std::int32_t>(out, o.wake_fade_rows);
  write_value<std::uint8_t>(out, o.free_wake);
  write_value<std::uint8_t>(out, o.symmetry);
  write_value<std::uint8_t>(out, o.leading_edge_suction);
}

bool same_options(io::binary::Reader& in, const UvlmOptions& o) {
  bool same = in.value<double>() == o.density;
  for (int k = 0; k < 3; ++k) same &= in.value<double>() == o.free_stream(k);
  same &= in.value<double>() == o.bound_core;
  same &= in.value<double>() == o.wake_core;
  same &= in.value<double>() == o.wake_viscosity;
  same &= in.value<double>() == o.convection_core;
  same &= in.value<std::int32_t>() == o.wake_rows;
  same &= in.value<std::int32_t>() == o.wake_fade_rows;
  same &= in.value<std::uint8_t>() == o.free_wake;
  same &= in.value<std::uint8_t>() == o.symmetry;
  same &= in.value<std::uint8_t>() == o.leading_edge_suction;
  return same;
}

// The velocity that `sources` induce at `targets` (all of them, on this rank only).
Matrix3Xd local_velocity(const Segments& sources, const Matrix3Xd& targets, bool mirror) {
  const Points p(targets);
  std::vector<double> u(p.size()), v(p.size()), w(p.size());
  add_induced_velocity(sources, p, 0, p.size(), mirror, u.data(), v.data(), w.data());
  Matrix3Xd out(3, targets.cols());
  for (Index t = 0; t < targets.cols(); ++t) out.col(t) << u[t], v[t], w[t];
  return out;
}

}  // namespace

Uvlm::Uvlm(int chord_points, int span_points, const UvlmOptions& options, MPI_Comm comm)
    : chord_points_(chord_points), span_points_(span_points), options_(options), comm_(comm) {
  if (chord_points < 2 || span_points < 2) {
    throw std::invalid_argument("UvlmOptions: the surface grid needs at least 2 x 2 points, got " +
                                std::to_string(chord_points) + " x " + std::to_string(span_points));
  }
  if (!(options.density > 0)) throw std::invalid_argument("UvlmOptions: density must be positive");
  if (!(options.bound_core > 0)) throw std::invalid_argument("UvlmOptions: bound_core must be positive");
  if (!(options.wake_core > 0)) throw std::invalid_argument("UvlmOptions: wake_core must be positive");
  if (!(options.convection_core >= 0))
    throw std::invalid_argument("UvlmOptions: convection_core must not be negative");
  if (!(options.wake_viscosity >= 0)) {
    throw std::invalid_argument("UvlmOptions: wake_viscosity must not be negative");
  }
  if (options.wake_rows < 0) throw std::invalid_argument("UvlmOptions: wake_rows must not be negative");
  if (options.wake_fade_rows < 0 || options.wake_fade_rows > options.wake_rows)
    throw std::invalid_argument("UvlmOptions: wake_fade_rows must be in [0, wake_rows]");
  if (!options.free_stream.allFinite())
    throw std::invalid_argument("UvlmOptions: free_stream must be finite");
  const int panels = (chord_points - 1) * (span_points - 1);
  bound_gamma_ = VectorXd::Zero(panels);
  previous_gamma_ = VectorXd::Zero(panels);
}

// Spanwise segments on every corner row and chordwise ones on every column, each carrying the net
// circulation of the rings on its two sides; a segment's core from the age of its row(s).
Segments Uvlm::wake_segments(const Matrix3Xd& points, const VectorXd& gamma, const VectorXd& ages) const {
  const int span = span_points_, strips = span - 1;
  const int rows = static_cast<int>(ages.size()), rings = rows - 1;
  Segments s;
  s.reserve(static_cast<std::size_t>(rows) * (2 * span));
  // Under symmetry the image ring j = −1 has ring 0's circulation, so the root's chordwise segments
  // carry none (see bound_segments).
  const int fade = options_.wake_fade_rows, full = options_.wake_rows - fade;
  auto ring = [&](int k, int j) {
    if (j < 0 && options_.symmetry) j = 0;
    if (k < 0 || k >= rings || j < 0 || j >= strips) return 0.0;
    if (fade == 0 || k < full) return gamma(k * strips + j);
    return 0.5 * (1 + std::cos(kPi * (k - full + 1) / (fade + 1))) * gamma(k * strips + j);
  };
  for (int k = 0; k < rows; ++k) {
    // Row 0 lies on the trailing-edge rings' last segments: with the bound core, the two cancel where
    // they should (a larger core there leaves a spurious vortex half a panel behind the last
    // collocation points: −18 % in C_L on a 16 × 32 lattice).
    const double core2 = k == 0 ? options_.bound_core * options_.bound_core
                                : grown_core2(options_.wake_core, options_.wake_viscosity, ages(k));
    for (int j = 0; j < strips; ++j) {
      s.add(points.col(k * span + j), points.col(k * span + j + 1), ring(k, j) - ring(k - 1, j), core2);
    }
  }
  for (int k = 0; k < rings; ++k) {
    const double core2 =
        grown_core2(options_.wake_core, options_.wake_viscosity, 0.5 * (ages(k) + ages(k + 1)));
    for (int j = 0; j < span; ++j) {
      s.add(points.col(k * span + j), points.col((k + 1) * span + j), ring(k, j - 1) - ring(k, j), core2);
    }
  }
  return s;
}

Segments Uvlm::bound_segments(const Lattice& l, const VectorXd& gamma) const {
  const double core2 = options_.bound_core * options_.bound_core;
  // Under symmetry the lattice and its image are one lattice across y = 0, the image ring j = −1 with
  // ring 0's circulation: the root's chordwise segments carry none. Left in, each would meet its image
  // (of opposite sense) a hair apart wherever the root leaves the plane — a deforming shell's root
  // moves by round-off or by its membrane strain — and their near-singular pair flung the wake corners
  // there by tens of chords a step.
  auto ring = [&](int i, int j) {
    if (j < 0 && options_.symmetry) j = 0;
    return (i < 0 || i >= l.chord_panels || j < 0 || j >= l.span_panels) ? 0.0 : gamma(l.panel(i, j));
  };
  Segments s;
  s.reserve(2 * static_cast<std::size_t>(l.corners.chord) * l.corners.span);
  for (int i = 0; i <= l.chord_panels; ++i) {
    for (int j = 0; j < l.span_panels; ++j) {
      s.add(l.corners.at(i, j), l.corners.at(i, j + 1), ring(i, j) - ring(i - 1, j), core2);
    }
  }
  for (int i = 0; i < l.chord_panels; ++i) {
    for (int j = 0; j <= l.span_panels; ++j) {
      s.add(l.corners.at(i, j), l.corners.at(i + 1, j), ring(i, j - 1) - ring(i, j), core2);
    }
  }
  return s;
}

// Rank r computes targets begin_r..begin_{r+1}−1 (contiguous blocks) over all sources in their order
// and MPI_Allgatherv assembles them: a target's sum is the same on any number of ranks.
Matrix3Xd Uvlm::distributed_velocity(const Segments& sources, const Matrix3Xd& targets) const {
  const Index n = targets.cols();
  const RankBlocks blocks = rank_blocks(comm_, n, 3);
  Matrix3Xd local =
      local_velocity(sources, targets.middleCols(blocks.begin(), blocks.size()), options_.symmetry);
  Matrix3Xd all(3, n);
  MPI_Allgatherv(local.data(), blocks.counts[blocks.rank], MPI_DOUBLE, all.data(), blocks.counts.data(),
                 blocks.offsets.data(), MPI_DOUBLE, comm_);
  return all;
}

PanelLoads Uvlm::solve(const SurfaceGrid& points, const SurfaceGrid& velocities, double dt) {
  for (const SurfaceGrid* g : {&points, &velocities}) {
    if (g->chord != chord_points_ || g->span != span_points_ ||
        g->points.cols() != chord_points_ * span_points_) {
      throw std::invalid_argument("Uvlm::solve: the surface grid must have " + std::to_string(chord_points_) +
                                  " x " + std::to_string(span_points_) + " points, got " +
                                  std::to_string(g->chord) + " x " + std::to_string(g->span));
    }
    if (!g->points.allFinite()) throw std::invalid_argument("Uvlm::solve: the surface grid is not finite");
  }
  if (!(dt > 0)) throw std::invalid_argument("Uvlm::solve: dt must be positive");

  PendingStep step;
  step.dt = dt;
  step.lattice = build_lattice(points, velocities);
  const Lattice& l = step.lattice;
  const int n = l.panels(), span = span_points_, strips = span - 1, te = chord_points_ - 1;
  const Vector3d u_inf = options_.free_stream;

  // The wake at the new time level: the old rows convected over dt (explicit Euler with their
  // velocities at time()), and a new row 0 on the trailing edge's ring line. Ring 0, between it and
  // row 1, is shed now. Row 1 is born halfway between the trailing edge's line and where the fluid on
  // the old one went: the vorticity shed over a step then lies at its mean age (row k at k − ½ steps'
  // travel), where on the old row alone (a full step) or on the trailing edge (none) it is a half step
  // off — an O(dt) error in the shed wake's place. Before the first step there is no old row: the
  // fluid at the trailing edge came from one step back along its velocity relative to the surface.
  Matrix3Xd old_rows;
  VectorXd old_ages;
  if (wake_ages_.size() == 0) {
    old_rows.resize(3, span);
    for (int j = 0; j < span; ++j) {
      old_rows.col(j) = l.corners.at(te, j) + dt * (u_inf - Vector3d(l.corner_velocities.at(te, j)));
    }
    old_ages = VectorXd::Constant(1, dt);
  } else {
    old_rows = wake_points_ + dt * wake_velocity_;
    old_ages = wake_ages_.array() + dt;
  }
  for (int j = 0; j < span; ++j) old_rows.col(j) = 0.5 * (old_rows.col(j) + l.corners.at(te, j));
  old_ages(0) *= 0.5;
  int rings = static_cast<int>(old_ages.size());
  if (options_.wake_rows > 0 && rings > options_.wake_rows) rings = options_.wake_rows;
  step.wake_points.resize(3, static_cast<Index>(rings + 1) * span);
  step.wake_ages.resize(rings + 1);
  step.wake_gamma.resize(static_cast<Index>(rings) * strips);
  for (int j = 0; j < span; ++j) step.wake_points.col(j) = l.corners.at(te, j);
  step.wake_points.rightCols(static_cast<Index>(rings) * span) =
      old_rows.leftCols(static_cast<Index>(rings) * span);
  step.wake_ages << 0.0, old_ages.head(rings);
  // Ring 0, shed now, is an unknown: the Kutta condition holds at the new time level (its circulation
  // is the trailing-edge rings' of this solve). It and the trailing-edge ring then form one ring, their
  // shared segment on the trailing edge carries nothing, and no vortex of strength ΔΓ per step sits on
  // the trailing edge to fling the youngest wake corners (as shedding last step's circulation did).
  step.wake_gamma.head(strips).setZero();
  step.wake_gamma.tail(static_cast<Index>(rings - 1) * strips) =
      wake_gamma_.head(static_cast<Index>(rings - 1) * strips);
  const Matrix3Xd first_rows = step.wake_points.leftCols(2 * span);
  const VectorXd first_ages = step.wake_ages.head(2);

  // The velocity of the older wake (rings 1 on) at the collocation points and the bound vortices' midpoints.
  auto start = std::chrono::steady_clock::now();
  Matrix3Xd targets(3, 2 * n);
  targets << l.collocation, l.bound_point;
  Matrix3Xd wake_velocity =
      distributed_velocity(wake_segments(step.wake_points, step.wake_gamma, step.wake_ages), targets);
  timings_.wake_biot_savart += seconds_since(start);

  start = std::chrono::steady_clock::now();
  // No flow through the collocation points relative to the surface: A Γ = −(U∞ + u_wake − v_surface)·n.
  const double core2 = options_.bound_core * options_.bound_core;
  const Points collocation(l.collocation);
  Eigen::MatrixXd a(n, n);
  std::vector<double> u(n), v(n), w(n);
  for (int i = 0; i < l.chord_panels; ++i) {
    for (int j = 0; j < l.span_panels; ++j) {
      Segments ring;
      const Vector3d c0 = l.corners.at(i, j), c1 = l.corners.at(i, j + 1), c2 = l.corners.at(i + 1, j + 1),
                     c3 = l.corners.at(i + 1, j);
      ring.add(c0, c1, 1, core2);
      ring.add(c1, c2, 1, core2);
      ring.add(c2, c3, 1, core2);
      if (j > 0 || !options_.symmetry) ring.add(c3, c0, 1, core2);  // the root side: see bound_segments
      std::fill(u.begin(), u.end(), 0.0);
      std::fill(v.begin(), v.end(), 0.0);
      std::fill(w.begin(), w.end(), 0.0);
      add_induced_velocity(ring, collocation, 0, n, options_.symmetry, u.data(), v.data(), w.data());
      if (i == l.chord_panels - 1) {  // with wake ring 0 of its strip (the same circulation)
        VectorXd unit = VectorXd::Zero(strips);
        unit(j) = 1;
        add_induced_velocity(wake_segments(first_rows, unit, first_ages), collocation, 0, n,
                             options_.symmetry, u.data(), v.data(), w.data());
      }
      const Index col = l.panel(i, j);
      for (int t = 0; t < n; ++t) {
        a(t, col) = u[t] * l.normal(0, t) + v[t] * l.normal(1, t) + w[t] * l.normal(2, t);
      }
    }
  }
  VectorXd rhs(n);
  for (int t = 0; t < n; ++t) {
    rhs(t) = -(u_inf + wake_velocity.col(t) - l.collocation_velocity.col(t)).dot(l.normal.col(t));
  }
  step.bound_gamma = a.partialPivLu().solve(rhs);
  const VectorXd& gamma = step.bound_gamma;
  if (!gamma.allFinite()) throw std::runtime_error("Uvlm::solve: the bound circulation is not finite");
  step.wake_gamma.head(strips) = gamma.segment(static_cast<Index>(te - 1) * strips, strips);
  wake_velocity.rightCols(n) += local_velocity(
      wake_segments(first_rows, step.wake_gamma.head(strips), first_ages), l.bound_point, options_.symmetry);

  // Pressure jump per panel (K&P eq. 13.37, sec. 13.12): Δp = ρ [(Q·τ_i) ∂Γ/∂τ_i + (Q·τ_j) ∂Γ/∂τ_j + ∂Φ/∂t],
  // Q the velocity of free stream and wake relative to the surface at the bound vortex. The chordwise
  // term is the Kutta–Joukowski force of the panel's spanwise bound segment; the spanwise one takes
  // half of each chordwise side segment (central differences; the root's image ring has the same
  // circulation, the tip has none beyond). Φ, the potential jump, is averaged over the panel:
  // ¼ Γ_{i−1,j} + ¾ Γ_ij, as ring i starts at the panel's quarter chord; ∂/∂t by the variable-step
  // BDF2 (BDF1 on the first step).
  const double h0 = previous_dt_, h1 = dt;
  const double c_new = h0 > 0 ? (2 * h1 + h0) / (h1 * (h1 + h0)) : 1 / h1;
  const double c_old = h0 > 0 ? -(h1 + h0) / (h1 * h0) : -1 / h1;
  const double c_older = h0 > 0 ? h1 / (h0 * (h1 + h0)) : 0;
  auto at = [&](const VectorXd& g, int i, int j) {
    if (i < 0 || i >= l.chord_panels || j >= l.span_panels) return 0.0;
    if (j < 0) return options_.symmetry ? g(l.panel(i, 0)) : 0.0;
    return g(l.panel(i, j));
  };
  auto jump = [&](const VectorXd& g, int i, int j) { return 0.25 * at(g, i - 1, j) + 0.75 * at(g, i, j); };
  PanelLoads loads;
  loads.force.resize(3, n);
  loads.point = l.bound_point;
  loads.pressure_jump.resize(n);
  for (int i = 0; i < l.chord_panels; ++i) {
    for (int j = 0; j < l.span_panels; ++j) {
      const Index p = l.panel(i, j);
      const Vector3d q = u_inf + wake_velocity.col(n + p) - l.bound_velocity.col(p);
      const double chordwise =
          q.dot(l.chordwise.col(p)) * (at(gamma, i, j) - at(gamma, i - 1, j)) * l.bound_length(p);
      const double spanwise =
          q.dot(l.spanwise.col(p)) * 0.5 * (at(gamma, i, j + 1) - at(gamma, i, j - 1)) * l.side_length(p);
      const double rate = c_new * jump(gamma, i, j) + c_old * jump(bound_gamma_, i, j) +
                          c_older * jump(previous_gamma_, i, j);
      const double dp = options_.density * ((chordwise + spanwise) / l.area(p) + rate);
      loads.pressure_jump(p) = dp;
      loads.force.col(p) = dp * l.area(p) * l.normal.col(p);
    }
  }
  if (options_.leading_edge_suction) {
    // Per strip, F_s = ρ Σ_i γ_ij V_n,ij l_ij towards the leading edge: the in-plane part of the bound
    // segments' Kutta–Joukowski force (γ the segment's circulation, V_n the flow's velocity normal to
    // the surface relative to it at the segment, bound rings included), applied on the first panel.
    const Matrix3Xd bound_velocity =
        local_velocity(bound_segments(l, gamma), l.bound_point, options_.symmetry);
    for (int j = 0; j < l.span_panels; ++j) {
      double suction = 0;
      for (int i = 0; i < l.chord_panels; ++i) {
        const Index p = l.panel(i, j);
        const Vector3d rel =
            u_inf + wake_velocity.col(n + p) + bound_velocity.col(p) - l.bound_velocity.col(p);
        suction += (at(gamma, i, j) - at(gamma, i - 1, j)) * rel.dot(l.normal.col(p)) * l.bound_length(p);
      }
      const Vector3d f = -options_.density * suction * l.chordwise.col(l.panel(0, j));
      loads.force.col(l.panel(0, j)) += f;
      loads.suction_force += f;
    }
  }
  loads.total_force = loads.force.rowwise().sum();
  timings_.bound_solve += seconds_since(start);
  if (!loads.force.allFinite()) throw std::runtime_error("Uvlm::solve: the loads are not finite");

  pending_ = std::move(step);
  return loads;
}

void Uvlm::advance() {
  if (!pending_) throw std::logic_error("Uvlm::advance: no solve() to accept");
  PendingStep& step = *pending_;
  const auto start = std::chrono::steady_clock::now();
  Matrix3Xd velocity = options_.free_stream.replicate(1, step.wake_points.cols());
  if (options_.free_wake) {
    // Force-free wake: every corner moves with the local velocity, bound rings (and images) included,
    // every segment with a core of at least convection_core: the lattice resolves nothing finer than
    // its panels, and a wake corner that came within the tiny bound core of a bound segment (the
    // hovering wing flaps back through its young wake) was flung by chords in a step. The floor holds
    // for the wake's row 0 too, so that it and the trailing-edge rings' last segments still cancel.
    Segments sources = bound_segments(step.lattice, step.bound_gamma);
    const Segments wake = wake_segments(step.wake_points, step.wake_gamma, step.wake_ages);
    for (std::size_t k = 0; k < wake.size(); ++k) {
      sources.ax.push_back(wake.ax[k]);
      sources.ay.push_back(wake.ay[k]);
      sources.az.push_back(wake.az[k]);
      sources.bx.push_back(wake.bx[k]);
      sources.by.push_back(wake.by[k]);
      sources.bz.push_back(wake.bz[k]);
      sources.gamma.push_back(wake.gamma[k]);
      sources.core2.push_back(wake.core2[k]);
    }
    const double floor2 = options_.convection_core * options_.convection_core;
    for (double& c : sources.core2) c = std::max(c, floor2);
    velocity += distributed_velocity(sources, step.wake_points);
  }
  timings_.wake_convection += seconds_since(start);
  wake_points_ = std::move(step.wake_points);
  wake_velocity_ = std::move(velocity);
  wake_gamma_ = std::move(step.wake_gamma);
  wake_ages_ = std::move(step.wake_ages);
  previous_gamma_ = std::move(bound_gamma_);
  bound_gamma_ = std::move(step.bound_gamma);
  previous_dt_ = step.dt;
  time_ += step.dt;
  ++steps_;
  pending_.reset();
}

void Uvlm::save(std::ostream& out) const {
  out.write(kMagic, sizeof kMagic);
  write_value<std::int32_t>(out, chord_points_);
  write_value<std::int32_t>(out, span_points_);
  write_options(out, options_);
  write_value(out, time_);
  write_value<std::int64_t>(out, steps_);
  write_value(out, previous_dt_);
  write_matrix(out, bound_gamma_);
  write_matrix(out, previous_gamma_);
  write_matrix(out, wake_points_);
  write_matrix(out, wake_velocity_);
  write_matrix(out, wake_gamma_);
  write_matrix(out, wake_ages_);
}

void Uvlm::load(std::istream& in) {
  char magic[sizeof kMagic];
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof kMagic) != 0) {
    throw std::runtime_error("Uvlm::load: not a uvlm3d checkpoint");
  }
  io::binary::Reader reader(in, "Uvlm::load");
  const auto chord = reader.value<std::int32_t>(), span = reader.value<std::int32_t>();
  if (chord != chord_points_ || span != span_points_ || !same_options(reader, options_)) {
    throw std::runtime_error("Uvlm::load: the checkpoint was written with other options");
  }
  const auto time = reader.value<double>();
  const auto steps = reader.value<std::int64_t>();
  const auto previous_dt = reader.value<double>();
  VectorXd bound = reader.matrix<VectorXd>(), previous = reader.matrix<VectorXd>();
  Matrix3Xd points = reader.matrix<Matrix3Xd>(), velocity = reader.matrix<Matrix3Xd>();
  VectorXd gamma = reader.matrix<VectorXd>(), ages = reader.matrix<VectorXd>();
  const Index rows = ages.size(), strips = span_points_ - 1;
  // A wake is there once a step has been taken: rows of span points, one ring fewer than rows.
  const bool wake_ok = rows == 0
                           ? points.cols() == 0 && gamma.size() == 0
                           : points.cols() == rows * span_points_ && gamma.size() == (rows - 1) * strips;
  if (bound.size() != bound_gamma_.size() || previous.size() != bound_gamma_.size() || !wake_ok ||
      velocity.cols() != points.cols() || steps < 0) {
    reader.corrupt();
  }
  time_ = time;
  steps_ = static_cast<int>(steps);
  previous_dt_ = previous_dt;
  bound_gamma_ = std::move(bound);
  previous_gamma_ = std::move(previous);
  wake_points_ = std::move(points);
  wake_velocity_ = std::move(velocity);
  wake_gamma_ = std::move(gamma);
  wake_ages_ = std::move(ages);
  pending_.reset();
}

}  // namespace fsidoe::fluid::uvlm

// Direct and expanded velocity of 2D vortices; the local expansions and their shift are a two-level
// form of the fast multipole method (Greengard & Rokhlin, J. Comput. Phys. 73, 1987).
#include "solver/fluid/panel2d/frozen_wake.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace fsidoe::fluid {
namespace {

using Eigen::ArrayXd;
using Eigen::Index;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;
// The blob tapers to a point vortex at kReach core radii (see add_induced_velocity).
constexpr double kReach = 6.0;
// Body segments with an expansion each: more shrink the near sets, but each costs a pass over the wake.
constexpr Index kSegments = 4;
// Far vortices are at least kSeparation radii from the centre of the disc (segment or whole body) whose
// targets they act on, so kTerms terms leave 1.5·3^−32 ≈ 1e-15 of their pull.
constexpr double kSeparation = 3.0;
constexpr int kTerms = 32;

// u − iv = Σ_m a_m ζ^m at ζ = z − centre by Horner's rule, the target loop innermost so that it vectorizes.
__attribute__((target_clones("avx2", "default"))) void add_local_expansion(
    const double* a_re, const double* a_im, double centre_x, double centre_y, const double* px,
    const double* py, Index targets, double* u, double* v) {
  constexpr Index kChunk = 16;
  for (Index begin = 0; begin < targets; begin += kChunk) {
    const Index size = std::min(kChunk, targets - begin);
    double zr[kChunk], zi[kChunk], wr[kChunk], wi[kChunk];
    for (Index t = 0; t < size; ++t) {
      zr[t] = px[begin + t] - centre_x;
      zi[t] = py[begin + t] - centre_y;
      wr[t] = a_re[kTerms - 1];
      wi[t] = a_im[kTerms - 1];
    }
    for (int m = kTerms - 2; m >= 0; --m) {
      for (Index t = 0; t < size; ++t) {
        const double re = wr[t] * zr[t] - wi[t] * zi[t] + a_re[m];
        wi[t] = wr[t] * zi[t] + wi[t] * zr[t] + a_im[m];
        wr[t] = re;
      }
    }
    for (Index t = 0; t < size; ++t) {
      u[begin + t] += wr[t];
      v[begin + t] -= wi[t];
    }
  }
}

}  // namespace

// Krasny's blob 1/(r² + δ²); tapered, δ² goes with (1 − r²/(6δ)²)³ to exactly a point vortex beyond 6δ
// (C² across), so that the far wake's expansions hold to round-off. The target loop is innermost so
// that it vectorizes without reordering any sum. It is bound by its division, so AVX2 clones (picked at
// run time where the CPU has it) double its speed; they compute the very same IEEE operations lane
// by lane, so the answer does not change.
template <bool tapered>
__attribute__((always_inline)) inline void induced_velocity(
    const double* sx, const double* sy, const double* sg, Index sources, const double* __restrict tx,
    const double* __restrict ty, Index targets, double core2, double* __restrict u, double* __restrict v) {
  const double inv_reach2 = core2 > 0 ? 1 / (kReach * kReach * core2) : 0.0;
  for (Index s = 0; s < sources; ++s) {
    const double xs = sx[s], ys = sy[s], g = sg[s] / (2 * kPi);
    for (Index t = 0; t < targets; ++t) {
      const double dx = tx[t] - xs, dy = ty[t] - ys, r2 = dx * dx + dy * dy;
      double smoothing = core2;
      if constexpr (tapered) {
        const double taper = std::max(1 - r2 * inv_reach2, 0.0);
        smoothing *= taper * taper * taper;
      }
      const double f = g / (r2 + smoothing);
      u[t] += f * dy;
      v[t] -= f * dx;
    }
  }
}

__attribute__((target_clones("avx2", "default"))) void add_induced_velocity(
    const double* sx, const double* sy, const double* sg, Index sources, const double* tx, const double* ty,
    Index targets, double core2, double* u, double* v) {
  induced_velocity<true>(sx, sy, sg, sources, tx, ty, targets, core2, u, v);
}

__attribute__((target_clones("avx2", "default"))) void add_blob_velocity(const double* sx, const double* sy,
                                                                         const double* sg, Index sources,
                                                                         const double* tx, const double* ty,
                                                                         Index targets, double core2,
                                                                         double* u, double* v) {
  induced_velocity<false>(sx, sy, sg, sources, tx, ty, targets, core2, u, v);
}

namespace {

// The disc about the centroid of body nodes first..first+count−1 that holds them, widened by margin.
struct Disc {
  double x = 0, y = 0, radius = 0;
};

Disc enclosing_disc(const VectorXd& body_x, const VectorXd& body_y, Index first, Index count, double margin) {
  Disc disc;
  disc.x = body_x.segment(first, count).mean();
  disc.y = body_y.segment(first, count).mean();
  const ArrayXd dx = body_x.segment(first, count).array() - disc.x;
  const ArrayXd dy = body_y.segment(first, count).array() - disc.y;
  disc.radius = (dx.square() + dy.square()).sqrt().maxCoeff() + margin;
  return disc;
}

bool holds(const Disc& disc, const ArrayXd& px, const ArrayXd& py) {
  return ((px - disc.x).square() + (py - disc.y).square()).maxCoeff() <= disc.radius * disc.radius;
}

// Adds the vortices `members` to the expansion about (cx, cy): 1/(ζ − ζ_k) = −Σ_m ζ^m / ζ_k^(m+1), so for
// clockwise Γ_k, u − iv = Σ_k (iΓ_k/2π)/(z − z_k) gives a_m = −(i/2π) Σ_k Γ_k q_k^(m+1), q_k = 1/ζ_k.
void add_to_expansion(const std::vector<Index>& members, const VectorXd& x, const VectorXd& y,
                      const VectorXd& gamma, double cx, double cy, VectorXd& a_re, VectorXd& a_im) {
  const Index count = static_cast<Index>(members.size());
  ArrayXd q_re(count), q_im(count), power_re(count), power_im(count), next(count);
  for (Index i = 0; i < count; ++i) {
    const Index k = members[i];
    const double zr = x(k) - cx, zi = y(k) - cy, r2 = zr * zr + zi * zi;
    q_re(i) = zr / r2;
    q_im(i) = -zi / r2;
    power_re(i) = gamma(k) * q_re(i);
    power_im(i) = gamma(k) * q_im(i);
  }
  for (int m = 0; m < kTerms; ++m) {
    a_re(m) += power_im.sum() / (2 * kPi);
    a_im(m) -= power_re.sum() / (2 * kPi);
    next = power_re * q_re - power_im * q_im;
    power_im = power_re * q_im + power_im * q_re;
    power_re.swap(next);
  }
}

// Re-expands Σ a_m (z − c)^m about c + d: the Taylor shift by repeated Horner steps, exact but for
// round-off (|d| is less than a third of the distance to the nearest vortex, so it stays tame).
void shift_expansion(VectorXd& a_re, VectorXd& a_im, double dx, double dy) {
  for (int i = 0; i < kTerms; ++i) {
    for (int k = kTerms - 2; k >= i; --k) {
      a_re(k) += dx * a_re(k + 1) - dy * a_im(k + 1);
      a_im(k) += dx * a_im(k + 1) + dy * a_re(k + 1);
    }
  }
}

}  // namespace

FrozenWake::FrozenWake(VectorXd x, VectorXd y, VectorXd gamma, double core2, const VectorXd& body_x,
                       const VectorXd& body_y, double margin)
    : x_(std::move(x)), y_(std::move(y)), gamma_(std::move(gamma)), core2_(core2) {
  const Index panels = body_x.size() - 1;
  if (panels < 1) return;
  const double reach = kReach * std::sqrt(core2_);
  // Far vortices: at least kSeparation radii from the disc's centre and out of the blobs' reach of any
  // target in it. Those far from the whole body act on every segment through one expansion about its
  // centre, shifted to the segments' centres; the rest are sorted per segment.
  const Disc body = enclosing_disc(body_x, body_y, 0, panels + 1, margin);
  const auto far_from = [&](const Disc& disc, Index k) {
    const double dx = x_(k) - disc.x, dy = y_(k) - disc.y;
    return dx * dx + dy * dy >= std::pow(std::max(kSeparation * disc.radius, disc.radius + reach), 2);
  };
  std::vector<Index> outer, inner;
  for (Index k = 0; k < x_.size(); ++k) (far_from(body, k) ? outer : inner).push_back(k);
  // An expansion pays only when more vortices than terms go into it.
  if (static_cast<int>(outer.size()) <= kTerms) {
    inner.insert(inner.end(), outer.begin(), outer.end());
    std::sort(inner.begin(), inner.end());
    outer.clear();
  }
  body_disc_radius_ = outer.empty() ? std::numeric_limits<double>::infinity() : body.radius;
  body_centre_x_ = body.x;
  body_centre_y_ = body.y;
  VectorXd outer_re = VectorXd::Zero(kTerms), outer_im = VectorXd::Zero(kTerms);
  add_to_expansion(outer, x_, y_, gamma_, body.x, body.y, outer_re, outer_im);

  const Index count = std::min(kSegments, panels);
  for (Index s = 0; s < count; ++s) {
    Segment seg;
    seg.first_panel = s * panels / count;
    seg.end_panel = (s + 1) * panels / count;
    const Disc disc =
        enclosing_disc(body_x, body_y, seg.first_panel, seg.end_panel - seg.first_panel + 1, margin);
    seg.centre_x = disc.x;
    seg.centre_y = disc.y;
    seg.radius = disc.radius;
    std::vector<Index> far, near;
    for (const Index k : inner) (far_from(disc, k) ? far : near).push_back(k);
    if (static_cast<int>(far.size()) <= kTerms) {
      near.insert(near.end(), far.begin(), far.end());
      std::sort(near.begin(), near.end());
      far.clear();
    }
    seg.near_x.resize(static_cast<Index>(near.size()));
    seg.near_y.resize(seg.near_x.size());
    seg.near_gamma.resize(seg.near_x.size());
    for (Index i = 0; i < seg.near_x.size(); ++i) {
      seg.near_x(i) = x_(near[i]);
      seg.near_y(i) = y_(near[i]);
      seg.near_gamma(i) = gamma_(near[i]);
    }
    seg.expanded = !outer.empty() || !far.empty();
    seg.a_re = outer_re;
    seg.a_im = outer_im;
    shift_expansion(seg.a_re, seg.a_im, disc.x - body.x, disc.y - body.y);
    add_to_expansion(far, x_, y_, gamma_, disc.x, disc.y, seg.a_re, seg.a_im);
    segments_.push_back(std::move(seg));
  }
}

void FrozenWake::add_velocity(const VectorXd& px, const VectorXd& py, double* u, double* v) const {
  const Disc body{body_centre_x_, body_centre_y_, body_disc_radius_};
  for (const Segment& seg : segments_) {
    const Index first = seg.first_panel, size = seg.end_panel - seg.first_panel;
    const ArrayXd tx = px.segment(first, size).array(), ty = py.segment(first, size).array();
    if (holds(Disc{seg.centre_x, seg.centre_y, seg.radius}, tx, ty) && holds(body, tx, ty)) {
      add_induced_velocity(seg.near_x.data(), seg.near_y.data(), seg.near_gamma.data(), seg.near_x.size(),
                           px.data() + first, py.data() + first, size, core2_, u + first, v + first);
      if (seg.expanded) {
        add_local_expansion(seg.a_re.data(), seg.a_im.data(), seg.centre_x, seg.centre_y, px.data() + first,
                            py.data() + first, size, u + first, v + first);
      }
    } else {
      add_induced_velocity(x_.data(), y_.data(), gamma_.data(), x_.size(), px.data() + first,
                           py.data() + first, size, core2_, u + first, v + first);
    }
  }
}

}  // namespace fsidoe::fluid

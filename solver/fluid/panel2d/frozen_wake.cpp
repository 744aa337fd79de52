// Direct and expanded velocity of 2D vortices; the local expansion is the one-level form of the fast
// multipole method (Greengard & Rokhlin, J. Comput. Phys. 73, 1987).
#include "fluid/panel2d/frozen_wake.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
// Far vortices are at least kSeparation segment radii from its centre, so kTerms terms leave
// 1.5·3^−32 ≈ 1e-15 of their pull.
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

FrozenWake::FrozenWake(VectorXd x, VectorXd y, VectorXd gamma, double core2, const VectorXd& body_x,
                       const VectorXd& body_y, double margin)
    : x_(std::move(x)), y_(std::move(y)), gamma_(std::move(gamma)), core2_(core2) {
  const Index panels = body_x.size() - 1, count = std::min(kSegments, panels);
  for (Index s = 0; s < count; ++s) {
    Segment seg;
    seg.first_panel = s * panels / count;
    seg.end_panel = (s + 1) * panels / count;
    const Index nodes = seg.end_panel - seg.first_panel + 1;
    seg.centre_x = body_x.segment(seg.first_panel, nodes).mean();
    seg.centre_y = body_y.segment(seg.first_panel, nodes).mean();
    const ArrayXd dx = body_x.segment(seg.first_panel, nodes).array() - seg.centre_x;
    const ArrayXd dy = body_y.segment(seg.first_panel, nodes).array() - seg.centre_y;
    seg.radius = (dx.square() + dy.square()).sqrt().maxCoeff() + margin;

    // The far vortices' 1/ζ_k (ζ_k = z_k − centre), beyond the blobs' reach of any target; the near
    // ones are kept for the direct sum, and so are all when too few are far to pay for an expansion.
    const ArrayXd r2 = (x_.array() - seg.centre_x).square() + (y_.array() - seg.centre_y).square();
    double far2 = std::pow(std::max(kSeparation * seg.radius, seg.radius + kReach * std::sqrt(core2_)), 2);
    if ((r2 >= far2).count() <= kTerms) far2 = std::numeric_limits<double>::infinity();
    std::vector<double> qr, qi, far_gamma, nx, ny, ng;
    for (Index k = 0; k < x_.size(); ++k) {
      const double zr = x_(k) - seg.centre_x, zi = y_(k) - seg.centre_y;
      if (r2(k) >= far2) {
        qr.push_back(zr / r2(k));
        qi.push_back(-zi / r2(k));
        far_gamma.push_back(gamma_(k));
      } else {
        nx.push_back(x_(k));
        ny.push_back(y_(k));
        ng.push_back(gamma_(k));
      }
    }
    seg.near_x = Eigen::Map<const VectorXd>(nx.data(), static_cast<Index>(nx.size()));
    seg.near_y = Eigen::Map<const VectorXd>(ny.data(), static_cast<Index>(ny.size()));
    seg.near_gamma = Eigen::Map<const VectorXd>(ng.data(), static_cast<Index>(ng.size()));

    // 1/(ζ − ζ_k) = −Σ_m ζ^m / ζ_k^(m+1), so for clockwise Γ_k, u − iv = Σ_k (iΓ_k/2π)/(z − z_k) gives
    // a_m = −(i/2π) Σ_k Γ_k q_k^(m+1), q_k = 1/ζ_k.
    const Index far = static_cast<Index>(qr.size());
    const Eigen::Map<const ArrayXd> q_re(qr.data(), far), q_im(qi.data(), far), g(far_gamma.data(), far);
    ArrayXd power_re = g * q_re, power_im = g * q_im, next(far);
    seg.a_re.resize(kTerms);
    seg.a_im.resize(kTerms);
    for (int m = 0; m < kTerms; ++m) {
      seg.a_re(m) = power_im.sum() / (2 * kPi);
      seg.a_im(m) = -power_re.sum() / (2 * kPi);
      next = power_re * q_re - power_im * q_im;
      power_im = power_re * q_im + power_im * q_re;
      power_re.swap(next);
    }
    segments_.push_back(std::move(seg));
  }
}

void FrozenWake::add_velocity(const VectorXd& px, const VectorXd& py, double* u, double* v) const {
  for (const Segment& seg : segments_) {
    const Index first = seg.first_panel, size = seg.end_panel - seg.first_panel;
    const ArrayXd dx = px.segment(first, size).array() - seg.centre_x;
    const ArrayXd dy = py.segment(first, size).array() - seg.centre_y;
    if ((dx.square() + dy.square()).maxCoeff() <= seg.radius * seg.radius) {
      add_induced_velocity(seg.near_x.data(), seg.near_y.data(), seg.near_gamma.data(), seg.near_x.size(),
                           px.data() + first, py.data() + first, size, core2_, u + first, v + first);
      add_local_expansion(seg.a_re.data(), seg.a_im.data(), seg.centre_x, seg.centre_y, px.data() + first,
                          py.data() + first, size, u + first, v + first);
    } else {
      add_induced_velocity(x_.data(), y_.data(), gamma_.data(), x_.size(), px.data() + first,
                           py.data() + first, size, core2_, u + first, v + first);
    }
  }
}

}  // namespace fsidoe::fluid

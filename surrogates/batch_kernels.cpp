// Every loop here runs over a block of query points held column by column, so that GCC vectorizes it
// (this file is compiled with -fno-trapping-math -fno-math-errno: without them the selects and sqrt
// below stay scalar). The bodies are always inlined into one baseline and one AVX2 function each:
// the AVX2 copies are separate symbols, so no AVX2 code can leak into the baseline path.
#include "surrogates/batch_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace fsidoe::surrogates::detail {

namespace {

#define FSIDOE_ALWAYS_INLINE inline __attribute__((always_inline))

// Queries per block: the block's inputs, one kernel column and the sums stay in L1.
constexpr Eigen::Index kBlock = 128;

// exp(x) for x <= 709: x = n ln2 + r with |r| <= ln2 / 2 (ln2 split in two so that n ln2_hi is exact),
// exp(r) by its Taylor polynomial to degree 12 (remainder < 2.5e-16 relative), 2^n built in the
// exponent bits. The round-to-nearest of x log2(e) comes from adding 1.5 * 2^52, which leaves n in the
// low mantissa bits: no float-to-integer conversion, which SSE2 lacks for 64-bit lanes.
FSIDOE_ALWAYS_INLINE double exp_upto_709(double x) {
  constexpr double kShifter = 0x1.8p52;
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 0.693145751953125;
  constexpr double kLn2Lo = 1.42860682030941723212e-6;
  const double xc = std::max(x, -708.0);  // keeps 2^n normal
  const double t = xc * kLog2e + kShifter;
  const double n = t - kShifter;
  const double r = (xc - n * kLn2Hi) - n * kLn2Lo;
  double p = 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  std::uint64_t bits;
  std::memcpy(&bits, &t, sizeof bits);
  bits = (bits << 52) + (std::uint64_t{1023} << 52);  // (n + 1023) in the exponent field
  double scale;
  std::memcpy(&scale, &bits, sizeof scale);
  const double value = p * scale;
  return x < -708.0 ? 0.0 : value;
}

// The arrays of one call, all column major: the m queries U (m x d), the n centres V (n x d), the
// weights w, for sums the coefficients c, and the output (m x n for blocks, m for sums).
struct Args {
  const double* U;
  Eigen::Index m;
  Eigen::Index d;
  const double* V;
  Eigen::Index n;
  const double* w;
  const double* c;
  double* out;
};

// out[i] = k(u_i, v_j) for the m queries of one block (U at the block's first row, column stride a.m).
template <KernelType T>
FSIDOE_ALWAYS_INLINE void kernel_column(const double* U, const Args& a, Eigen::Index m, Eigen::Index j,
                                        double* out) {
  if constexpr (T == KernelType::linear_spline) {
    for (Eigen::Index i = 0; i < m; ++i) out[i] = 1.0;
    for (Eigen::Index k = 0; k < a.d; ++k) {
      const double v = a.V[k * a.n + j];
      const double* u = U + k * a.m;
      for (Eigen::Index i = 0; i < m; ++i) {
        const double mn = std::min(u[i], v);
        out[i] *= 1.0 + u[i] * v + 0.5 * u[i] * v * mn - mn * mn * mn / 6.0;
      }
    }
  } else {
    for (Eigen::Index i = 0; i < m; ++i) out[i] = 0.0;
    for (Eigen::Index k = 0; k < a.d; ++k) {
      const double v = a.V[k * a.n + j];
      const double wk = T == KernelType::gaussian ? a.w[k] : 1.0;
      const double* u = U + k * a.m;
      for (Eigen::Index i = 0; i < m; ++i) {
        const double t = u[i] - v;
        out[i] += wk * (t * t);
      }
    }
    if constexpr (T == KernelType::gaussian) {
      for (Eigen::Index i = 0; i < m; ++i) out[i] = exp_upto_709(-out[i]);
    } else {
      const double w0 = a.w[0];
      for (Eigen::Index i = 0; i < m; ++i) out[i] = exp_upto_709(-w0 * std::sqrt(out[i]));
    }
  }
}

template <KernelType T>
FSIDOE_ALWAYS_INLINE void block_body(const Args& a) {
  for (Eigen::Index b = 0; b < a.m; b += kBlock) {
    const Eigen::Index m = std::min(kBlock, a.m - b);
    for (Eigen::Index j = 0; j < a.n; ++j) kernel_column<T>(a.U + b, a, m, j, a.out + j * a.m + b);
  }
}

template <KernelType T>
FSIDOE_ALWAYS_INLINE void sum_body(const Args& a) {
  double column[kBlock];
  double sum[kBlock];
  for (Eigen::Index b = 0; b < a.m; b += kBlock) {
    const Eigen::Index m = std::min(kBlock, a.m - b);
    for (Eigen::Index i = 0; i < m; ++i) sum[i] = 0.0;
    for (Eigen::Index j = 0; j < a.n; ++j) {
      kernel_column<T>(a.U + b, a, m, j, column);
      const double cj = a.c[j];
      for (Eigen::Index i = 0; i < m; ++i) sum[i] += cj * column[i];
    }
    std::copy(sum, sum + m, a.out + b);
  }
}

FSIDOE_ALWAYS_INLINE void exp_body(const Args& a) {
  for (Eigen::Index i = 0; i < a.m; ++i) a.out[i] = exp_upto_709(a.U[i]);
}

enum class Job { block, sum, exp };

FSIDOE_ALWAYS_INLINE void run(Job job, KernelType type, const Args& a) {
  if (job == Job::exp) return exp_body(a);
  switch (type) {
    case KernelType::linear_spline:
      return job == Job::sum ? sum_body<KernelType::linear_spline>(a)
                             : block_body<KernelType::linear_spline>(a);
    case KernelType::exponential:
      return job == Job::sum ? sum_body<KernelType::exponential>(a) : block_body<KernelType::exponential>(a);
    case KernelType::gaussian:
      return job == Job::sum ? sum_body<KernelType::gaussian>(a) : block_body<KernelType::gaussian>(a);
  }
}

void run_baseline(Job job, KernelType type, const Args& a) { run(job, type, a); }

#if defined(__x86_64__)
__attribute__((target("avx2,fma"))) void run_avx2(Job job, KernelType type, const Args& a) {
  run(job, type, a);
}
#endif

void dispatch(Isa isa, Job job, KernelType type, const Args& a) {
  if (isa == Isa::baseline) return run_baseline(job, type, a);
  if (best_isa() != Isa::avx2) throw std::invalid_argument("batch kernels: this CPU has no AVX2 and FMA");
#if defined(__x86_64__)
  run_avx2(job, type, a);
#endif
}

void check_shapes(const WeightedKernel& kernel, const Eigen::MatrixXd& U, const Eigen::MatrixXd& V) {
  if (U.cols() != V.cols())
    throw std::invalid_argument("batch kernels: queries have " + std::to_string(U.cols()) +
                                " inputs, the centres " + std::to_string(V.cols()));
  const Eigen::Index need = kernel.type == KernelType::gaussian      ? U.cols()
                            : kernel.type == KernelType::exponential ? 1
                                                                     : 0;
  if (kernel.w.size() < need)
    throw std::invalid_argument("batch kernels: " + kernel_name(kernel.type) + " needs " +
                                std::to_string(need) + " weights, got " + std::to_string(kernel.w.size()));
}

}  // namespace

Isa best_isa() {
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return Isa::avx2;
#endif
  return Isa::baseline;
}

WeightedKernel svr_kernel(KernelType type, double sigma, Eigen::Index d) {
  const double inv = 1.0 / (2.0 * sigma * sigma);
  switch (type) {
    case KernelType::linear_spline:
      return {type, Eigen::VectorXd()};
    case KernelType::exponential:
      return {type, Eigen::VectorXd::Constant(1, inv)};
    case KernelType::gaussian:
      break;
  }
  return {type, Eigen::VectorXd::Constant(d, inv)};
}

Eigen::MatrixXd kernel_block(const WeightedKernel& kernel, const Eigen::MatrixXd& U, const Eigen::MatrixXd& V,
                             Isa isa) {
  check_shapes(kernel, U, V);
  Eigen::MatrixXd K(U.rows(), V.rows());
  dispatch(isa, Job::block, kernel.type,
           {U.data(), U.rows(), U.cols(), V.data(), V.rows(), kernel.w.data(), nullptr, K.data()});
  return K;
}

Eigen::VectorXd kernel_sum(const WeightedKernel& kernel, const Eigen::MatrixXd& U, const Eigen::MatrixXd& V,
                           const Eigen::VectorXd& c, Isa isa) {
  check_shapes(kernel, U, V);
  if (c.size() != V.rows())
    throw std::invalid_argument("batch kernels: " + std::to_string(c.size()) + " coefficients for " +
                                std::to_string(V.rows()) + " centres");
  Eigen::VectorXd s(U.rows());
  dispatch(isa, Job::sum, kernel.type,
           {U.data(), U.rows(), U.cols(), V.data(), V.rows(), kernel.w.data(), c.data(), s.data()});
  return s;
}

Eigen::ArrayXd exp_array(const Eigen::ArrayXd& x, Isa isa) {
  Eigen::ArrayXd y(x.size());
  dispatch(isa, Job::exp, KernelType::gaussian,
           {x.data(), x.size(), 1, nullptr, 0, nullptr, nullptr, y.data()});
  return y;
}

}  // namespace fsidoe::surrogates::detail

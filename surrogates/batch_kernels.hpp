// Internal: the hot loop of every kernel member's prediction (KRG's correlations, the SVR kernels), for
// a batch of query points at once. The exponential is a Cody-Waite reduction with a degree-12 Taylor
// polynomial (Cephes-style), written as plain loops that the compiler vectorizes; each loop is compiled
// twice, for the x86-64 baseline (SSE2) and for AVX2, and the CPU picks one at run time (no -march).
#pragma once

#include <Eigen/Core>

#include "surrogates/kernels.hpp"

namespace fsidoe::surrogates::detail {

/// The instruction sets the batch loops are compiled for.
enum class Isa {
  baseline,  ///< x86-64 (SSE2): runs everywhere
  avx2,      ///< AVX2 (four doubles per instruction), where the CPU has it
};

/// The widest Isa this CPU runs.
Isa best_isa();

/// A kernel with per-input weights w on the unit-cube inputs:
///   gaussian:      k(u, v) = exp(-sum_k w_k (u_k - v_k)^2)     (KRG: w = theta; SVR: w_k = 1 / (2 sigma^2))
///   exponential:   k(u, v) = exp(-w_0 sqrt(sum_k (u_k - v_k)^2))  (w_0 = 1 / (2 sigma^2))
///   linear_spline: k(u, v) = prod_k (1 + u_k v_k + u_k v_k m_k / 2 - m_k^3 / 6), m_k = min(u_k, v_k); no w.
struct WeightedKernel {
  KernelType type = KernelType::gaussian;
  Eigen::VectorXd w;
};

/// The weights that make WeightedKernel equal to kernel_matrix(type, ., ., sigma) in d inputs.
WeightedKernel svr_kernel(KernelType type, double sigma, Eigen::Index d);

/// K_ij = k(row i of U, row j of V).
Eigen::MatrixXd kernel_block(const WeightedKernel& kernel, const Eigen::MatrixXd& U, const Eigen::MatrixXd& V,
                             Isa isa = best_isa());

/// s_i = sum_j c_j k(row i of U, row j of V), summed over j in order for every i: a point predicts the
/// same bits alone or in any batch. Never forms K.
Eigen::VectorXd kernel_sum(const WeightedKernel& kernel, const Eigen::MatrixXd& U, const Eigen::MatrixXd& V,
                           const Eigen::VectorXd& c, Isa isa = best_isa());

/// exp(x) elementwise for x <= 709 (the kernels' own exponential, for tests): within a few ulp of
/// std::exp, and 0 below -708 where std::exp is subnormal (< 3.3e-308).
Eigen::ArrayXd exp_array(const Eigen::ArrayXd& x, Isa isa = best_isa());

}  // namespace fsidoe::surrogates::detail

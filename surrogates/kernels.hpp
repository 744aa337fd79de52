// Kernels of the SVR members (Clarke, Griebsch & Simpson 2005, "Analysis of support vector regression
// for approximation of complex engineering analyses"), evaluated in batches by batch_kernels.hpp.
#pragma once

#include <Eigen/Core>
#include <string>

namespace fsidoe::surrogates {

enum class KernelType {
  linear_spline,  ///< prod_k (1 + u v + u v min(u, v) / 2 - min(u, v)^3 / 6), inputs in [0, 1]; no sigma
  exponential,    ///< exp(-|u - v| / (2 sigma^2))
  gaussian,       ///< exp(-|u - v|^2 / (2 sigma^2))
};

std::string kernel_name(KernelType type);

/// K_ij = k(row i of A, row j of B). sigma is ignored by the linear spline.
Eigen::MatrixXd kernel_matrix(KernelType type, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                              double sigma);

}  // namespace fsidoe::surrogates

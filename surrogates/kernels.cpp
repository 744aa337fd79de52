#include "surrogates/kernels.hpp"

namespace fsidoe::surrogates {

std::string kernel_name(KernelType type) {
  switch (type) {
    case KernelType::linear_spline:
      return "linear_spline";
    case KernelType::exponential:
      return "exponential";
    case KernelType::gaussian:
      return "gaussian";
  }
  return "";
}

Eigen::MatrixXd kernel_matrix(KernelType type, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                              double sigma) {
  // Column j of K is a contiguous vector over the rows of A: every loop below vectorizes.
  Eigen::MatrixXd K(A.rows(), B.rows());
  if (type == KernelType::linear_spline) {
    K.setOnes();
    for (Eigen::Index j = 0; j < B.rows(); ++j)
      for (Eigen::Index k = 0; k < A.cols(); ++k) {
        const auto u = A.col(k).array();
        const double v = B(j, k);
        const Eigen::ArrayXd m = u.min(v);
        K.col(j).array() *= 1.0 + u * v + 0.5 * u * v * m - m.cube() / 6.0;
      }
    return K;
  }
  K.setZero();
  for (Eigen::Index j = 0; j < B.rows(); ++j)
    for (Eigen::Index k = 0; k < A.cols(); ++k) K.col(j).array() += (A.col(k).array() - B(j, k)).square();
  const double inv = 1.0 / (2.0 * sigma * sigma);
  if (type == KernelType::exponential) return (-inv * K.array().sqrt()).exp();
  return (-inv * K.array()).exp();
}

}  // namespace fsidoe::surrogates

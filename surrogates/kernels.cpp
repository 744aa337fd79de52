#include "surrogates/kernels.hpp"

#include "surrogates/batch_kernels.hpp"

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
  return detail::kernel_block(detail::svr_kernel(type, sigma, A.cols()), A, B);
}

}  // namespace fsidoe::surrogates

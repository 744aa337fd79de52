#include "solver/structure/modal.hpp"

#include <Eigen/Eigenvalues>
#include <stdexcept>

namespace fsidoe::structure {

Modes modal_analysis(const StructuralModel& model, int count) {
  const int n = model.dofs();
  const Eigen::MatrixXd K(model.tangent_stiffness(Eigen::VectorXd::Zero(n)));
  const Eigen::MatrixXd M(model.mass());
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eigen(K, M);
  if (eigen.info() != Eigen::Success) throw std::runtime_error("modal analysis: eigensolver failed");
  const int m = count > 0 && count < n ? count : n;
  Modes modes;
  modes.omega = eigen.eigenvalues().head(m).cwiseMax(0.0).cwiseSqrt();
  modes.shapes = eigen.eigenvectors().leftCols(m);
  return modes;
}

}  // namespace fsidoe::structure

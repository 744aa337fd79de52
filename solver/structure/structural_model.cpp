#include "solver/structure/structural_model.hpp"

#include <algorithm>
#include <cmath>

namespace fsidoe::structure {

Eigen::VectorXd StructuralModel::tip_load(const Eigen::Vector2d& force) const {
  // The tip is the end (ξ = 1) of the last element, where the Jacobian picks the tip's own DOFs.
  const PointJacobian J = point_jacobian(section_.x_root + section_.length, Eigen::VectorXd::Zero(dofs()));
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs());
  for (std::size_t j = 0; j < J.dofs.size(); ++j)
    if (J.dofs[j] >= 0) f[J.dofs[j]] += J.values.col(j).dot(force);
  return f;
}

std::pair<int, double> StructuralModel::locate(double X) const {
  const double h = section_.length / section_.elements;
  const double s = (X - section_.x_root) / h;
  const int e = std::clamp(static_cast<int>(std::floor(s)), 0, section_.elements - 1);
  return {e, std::clamp(s - e, 0.0, 1.0)};
}

}  // namespace fsidoe::structure

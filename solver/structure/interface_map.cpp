#include "solver/structure/interface_map.hpp"

#include <stdexcept>

namespace fsidoe::structure {

InterfaceMap::InterfaceMap(const StructuralModel& model, std::vector<double> points)
    : model_(model), points_(std::move(points)) {
  const BeamSection& s = model.section();
  for (double X : points_)
    if (X < s.x_root - 1e-12 || X > s.x_root + s.length + 1e-12)
      throw std::invalid_argument("interface point outside the beam");
  if (!model.linear()) return;
  std::vector<Eigen::Triplet<double>> entries;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.dofs());
  for (int i = 0; i < this->points(); ++i) {
    const PointJacobian J = model.point_jacobian(points_[i], zero);
    for (std::size_t j = 0; j < J.dofs.size(); ++j)
      for (int row = 0; row < 2; ++row)
        if (J.dofs[j] >= 0 && J.values(row, j) != 0)
          entries.emplace_back(2 * i + row, J.dofs[j], J.values(row, j));
  }
  linear_map_.resize(2 * this->points(), model.dofs());
  linear_map_.setFromTriplets(entries.begin(), entries.end());
}

Eigen::VectorXd InterfaceMap::displacements(const Eigen::VectorXd& q) const {
  if (model_.linear()) return linear_map_ * q;
  Eigen::VectorXd d(2 * points());
  for (int i = 0; i < points(); ++i) d.segment<2>(2 * i) = model_.point_displacement(points_[i], q);
  return d;
}

Eigen::VectorXd InterfaceMap::velocities(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  if (model_.linear()) return linear_map_ * v;
  Eigen::VectorXd d = Eigen::VectorXd::Zero(2 * points());
  for (int i = 0; i < points(); ++i) {
    const PointJacobian J = model_.point_jacobian(points_[i], q);
    for (std::size_t j = 0; j < J.dofs.size(); ++j)
      if (J.dofs[j] >= 0) d.segment<2>(2 * i) += J.values.col(j) * v[J.dofs[j]];
  }
  return d;
}

Eigen::VectorXd InterfaceMap::load(const Eigen::VectorXd& q, const Eigen::VectorXd& forces) const {
  if (model_.linear()) return linear_map_.transpose() * forces;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(model_.dofs());
  for (int i = 0; i < points(); ++i) {
    const PointJacobian J = model_.point_jacobian(points_[i], q);
    const Eigen::Vector2d F = forces.segment<2>(2 * i);
    for (std::size_t j = 0; j < J.dofs.size(); ++j)
      if (J.dofs[j] >= 0) f[J.dofs[j]] += J.values.col(j).dot(F);
  }
  return f;
}

}  // namespace fsidoe::structure

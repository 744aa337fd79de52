#include "solver/structure/linear_beam.hpp"

#include "solver/structure/hermite.hpp"

namespace fsidoe::structure {

LinearBeam::LinearBeam(const BeamSection& section) : StructuralModel(section) {
  const int n = dofs();
  const double h = section.length / section.elements;
  const hermite::Matrix4 ke = hermite::bending_stiffness(section.bending_stiffness, h);
  const hermite::Matrix4 me = hermite::consistent_mass(section.mass_per_length, h);
  std::vector<Eigen::Triplet<double>> k_entries, m_entries;
  rigid_inertia_ = Eigen::VectorXd::Zero(n);
  // Rigid translation in y: unit w on both element nodes, zero rotations.
  const hermite::Vector4 rigid(1.0, 0.0, 1.0, 0.0);
  const hermite::Vector4 me_rigid = me * rigid;
  for (int e = 0; e < section.elements; ++e) {
    const auto d = element_dofs(e);
    for (int i = 0; i < 4; ++i) {
      if (d[i] < 0) continue;
      rigid_inertia_[d[i]] += me_rigid[i];
      for (int j = 0; j < 4; ++j) {
        if (d[j] < 0) continue;
        k_entries.emplace_back(d[i], d[j], ke(i, j));
        m_entries.emplace_back(d[i], d[j], me(i, j));
      }
    }
  }
  stiffness_.resize(n, n);
  mass_.resize(n, n);
  stiffness_.setFromTriplets(k_entries.begin(), k_entries.end());
  mass_.setFromTriplets(m_entries.begin(), m_entries.end());
}

std::array<int, 4> LinearBeam::element_dofs(int e) const {
  const int left = e == 0 ? -1 : 2 * (e - 1);
  const int right = 2 * e;
  return {left, left < 0 ? -1 : left + 1, right, right + 1};
}

Eigen::VectorXd LinearBeam::uniform_transverse_load(double q) const {
  const double h = section().length / section().elements;
  const hermite::Vector4 fe = hermite::uniform_load(q, h);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs());
  for (int e = 0; e < section().elements; ++e) {
    const auto d = element_dofs(e);
    for (int i = 0; i < 4; ++i)
      if (d[i] >= 0) f[d[i]] += fe[i];
  }
  return f;
}

Eigen::Vector2d LinearBeam::point_displacement(double X, const Eigen::VectorXd& q) const {
  const PointJacobian J = point_jacobian(X, q);
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  for (std::size_t j = 0; j < J.dofs.size(); ++j)
    if (J.dofs[j] >= 0) u += J.values.col(j) * q[J.dofs[j]];
  return u;
}

PointJacobian LinearBeam::point_jacobian(double X, const Eigen::VectorXd&) const {
  const auto [e, xi] = locate(X);
  const auto d = element_dofs(e);
  const hermite::Vector4 N = hermite::shape(xi, section().length / section().elements);
  PointJacobian J{std::vector<int>(d.begin(), d.end()), Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, 4)};
  J.values.row(1) = N.transpose();
  return J;
}

}  // namespace fsidoe::structure

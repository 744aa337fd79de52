#include "solver/structure/corotational_beam.hpp"

#include <cmath>

#include "solver/structure/hermite.hpp"

namespace fsidoe::structure {

CorotationalBeam::CorotationalBeam(const BeamSection& section) : StructuralModel(section) {
  const int n = dofs();
  const double h = element_length();
  const hermite::Matrix4 mb = hermite::consistent_mass(section.mass_per_length, h);
  const Eigen::Matrix2d ma = hermite::bar_mass(section.mass_per_length, h);
  Eigen::Matrix<double, 6, 6> me = Eigen::Matrix<double, 6, 6>::Zero();
  const int axial[2] = {0, 3}, bending[4] = {1, 2, 4, 5};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) me(axial[i], axial[j]) = ma(i, j);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) me(bending[i], bending[j]) = mb(i, j);
  Vector6 rigid;
  rigid << 0, 1, 0, 0, 1, 0;
  const Vector6 me_rigid = me * rigid;

  std::vector<Eigen::Triplet<double>> entries;
  rigid_inertia_ = Eigen::VectorXd::Zero(n);
  for (int e = 0; e < section.elements; ++e) {
    const auto d = element_dofs(e);
    for (int i = 0; i < 6; ++i) {
      if (d[i] < 0) continue;
      rigid_inertia_[d[i]] += me_rigid[i];
      // Every entry of the 6×6 block, zeros included, so that mass and tangent share one pattern.
      for (int j = 0; j < 6; ++j)
        if (d[j] >= 0) entries.emplace_back(d[i], d[j], me(i, j));
    }
  }
  mass_.resize(n, n);
  mass_.setFromTriplets(entries.begin(), entries.end());
}

std::array<int, 6> CorotationalBeam::element_dofs(int e) const {
  std::array<int, 6> d;
  for (int k = 0; k < 3; ++k) {
    d[k] = e == 0 ? -1 : 3 * (e - 1) + k;
    d[3 + k] = 3 * e + k;
  }
  return d;
}

CorotationalBeam::Vector6 CorotationalBeam::element_values(int e, const Eigen::VectorXd& q) const {
  const auto d = element_dofs(e);
  Vector6 qe;
  for (int k = 0; k < 6; ++k) qe[k] = d[k] < 0 ? 0.0 : q[d[k]];
  return qe;
}

CorotationalBeam::Kinematics CorotationalBeam::kinematics(const Vector6& qe) const {
  const double L0 = element_length();
  Kinematics k;
  k.x21 = L0 + qe[3] - qe[0];
  k.z21 = qe[4] - qe[1];
  k.length = std::hypot(k.x21, k.z21);
  k.c = k.x21 / k.length;
  k.s = k.z21 / k.length;
  // (l² − L0²)/(l + L0) instead of l − L0: no cancellation for tiny strains.
  k.axial = ((k.x21 * k.x21 + k.z21 * k.z21) - L0 * L0) / (k.length + L0);
  const double beta = std::atan2(k.s, k.c);  // rotation of the chord (reference chord along x)
  k.theta1 = qe[2] - beta;
  k.theta2 = qe[5] - beta;
  k.r << -k.c, -k.s, 0, k.c, k.s, 0;
  k.z << k.s, -k.c, 0, -k.s, k.c, 0;
  return k;
}

Eigen::VectorXd CorotationalBeam::internal_force(const Eigen::VectorXd& q) const {
  const double L0 = element_length(), EA = section().axial_stiffness, EI = section().bending_stiffness;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs());
  for (int e = 0; e < section().elements; ++e) {
    const Kinematics k = kinematics(element_values(e, q));
    const double N = EA / L0 * k.axial;
    const double M1 = EI / L0 * (4 * k.theta1 + 2 * k.theta2);
    const double M2 = EI / L0 * (2 * k.theta1 + 4 * k.theta2);
    // f = Bᵀ (N, M1, M2) with B rows r, e3 − z/l, e6 − z/l.
    Vector6 fe = N * k.r - (M1 + M2) / k.length * k.z;
    fe[2] += M1;
    fe[5] += M2;
    const auto d = element_dofs(e);
    for (int i = 0; i < 6; ++i)
      if (d[i] >= 0) f[d[i]] += fe[i];
  }
  return f;
}

SparseMatrix CorotationalBeam::tangent_stiffness(const Eigen::VectorXd& q) const {
  const double L0 = element_length(), EA = section().axial_stiffness, EI = section().bending_stiffness;
  std::vector<Eigen::Triplet<double>> entries;
  for (int e = 0; e < section().elements; ++e) {
    const Kinematics k = kinematics(element_values(e, q));
    const double N = EA / L0 * k.axial;
    const double M1 = EI / L0 * (4 * k.theta1 + 2 * k.theta2);
    const double M2 = EI / L0 * (2 * k.theta1 + 4 * k.theta2);
    Eigen::Matrix<double, 3, 6> B;
    B.row(0) = k.r.transpose();
    B.row(1) = -k.z.transpose() / k.length;
    B.row(2) = -k.z.transpose() / k.length;
    B(1, 2) += 1.0;
    B(2, 5) += 1.0;
    Eigen::Matrix3d Kl;
    Kl << EA / L0, 0, 0, 0, 4 * EI / L0, 2 * EI / L0, 0, 2 * EI / L0, 4 * EI / L0;
    // Material part plus the geometric parts of the axial force and of the end moments.
    const Eigen::Matrix<double, 6, 6> ke =
        B.transpose() * Kl * B + N / k.length * k.z * k.z.transpose() +
        (M1 + M2) / (k.length * k.length) * (k.r * k.z.transpose() + k.z * k.r.transpose());
    const auto d = element_dofs(e);
    for (int i = 0; i < 6; ++i) {
      if (d[i] < 0) continue;
      for (int j = 0; j < 6; ++j)
        if (d[j] >= 0) entries.emplace_back(d[i], d[j], ke(i, j));
    }
  }
  SparseMatrix K(dofs(), dofs());
  K.setFromTriplets(entries.begin(), entries.end());
  return K;
}

double CorotationalBeam::strain_energy(const Eigen::VectorXd& q) const {
  const double L0 = element_length(), EA = section().axial_stiffness, EI = section().bending_stiffness;
  double energy = 0;
  for (int e = 0; e < section().elements; ++e) {
    const Kinematics k = kinematics(element_values(e, q));
    energy += 0.5 * EA / L0 * k.axial * k.axial +
              2 * EI / L0 * (k.theta1 * k.theta1 + k.theta1 * k.theta2 + k.theta2 * k.theta2);
  }
  return energy;
}

Eigen::VectorXd CorotationalBeam::uniform_transverse_load(double q) const {
  const hermite::Vector4 fe = hermite::uniform_load(q, element_length());
  const int bending[4] = {1, 2, 4, 5};
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs());
  for (int e = 0; e < section().elements; ++e) {
    const auto d = element_dofs(e);
    for (int i = 0; i < 4; ++i)
      if (d[bending[i]] >= 0) f[d[bending[i]]] += fe[i];
  }
  return f;
}

// A point of the element: p = x1 + ξ d + g(ξ) d⊥, with d the current chord, d⊥ = (−d_z, d_x), and
// g = N2(ξ) θ1 + N4(ξ) θ2 the local Hermite deflection (unit-length shape functions) relative to the chord.
Eigen::Vector2d CorotationalBeam::point_displacement(double X, const Eigen::VectorXd& q) const {
  const auto [e, xi] = locate(X);
  const Vector6 qe = element_values(e, q);
  const Kinematics k = kinematics(qe);
  const hermite::Vector4 N = hermite::shape(xi, 1.0);
  const double g = N[1] * k.theta1 + N[3] * k.theta2;
  const double X1 = section().x_root + e * element_length();
  const Eigen::Vector2d p(X1 + qe[0] + xi * k.x21 - g * k.z21, qe[1] + xi * k.z21 + g * k.x21);
  return p - Eigen::Vector2d(X1 + xi * element_length(), 0.0);
}

PointJacobian CorotationalBeam::point_jacobian(double X, const Eigen::VectorXd& q) const {
  const auto [e, xi] = locate(X);
  const Kinematics k = kinematics(element_values(e, q));
  const hermite::Vector4 N = hermite::shape(xi, 1.0);
  const double g = N[1] * k.theta1 + N[3] * k.theta2;
  const Eigen::Vector2d perp(-k.z21, k.x21);
  // δg = N2 δθ1 + N4 δθ2 − (N2 + N4) z·δq / l.
  Vector6 dg = -(N[1] + N[3]) / k.length * k.z;
  dg[2] += N[1];
  dg[5] += N[3];
  Eigen::Matrix<double, 2, 6> J = perp * dg.transpose();
  J.col(0) += Eigen::Vector2d(1.0 - xi, -g);
  J.col(1) += Eigen::Vector2d(g, 1.0 - xi);
  J.col(3) += Eigen::Vector2d(xi, g);
  J.col(4) += Eigen::Vector2d(-g, xi);
  const auto d = element_dofs(e);
  return {std::vector<int>(d.begin(), d.end()), J};
}

}  // namespace fsidoe::structure

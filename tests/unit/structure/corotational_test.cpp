// Co-rotational beam: consistency with the linear beam, the elastica, and its Jacobians.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "solver/structure/corotational_beam.hpp"
#include "solver/structure/interface_map.hpp"
#include "solver/structure/linear_beam.hpp"
#include "solver/structure/static_solver.hpp"

namespace fsidoe::structure {
namespace {

BeamSection slender(int elements) {
  BeamSection s;
  s.length = 1.0;
  s.bending_stiffness = 1.0;
  s.axial_stiffness = 12.0 / (1e-3 * 1e-3);  // h/L = 1e-3: practically inextensible
  s.mass_per_length = 1.0;
  s.elements = elements;
  return s;
}

TEST(CorotationalBeam, MatchesTheLinearBeamAtSmallLoads) {
  const BeamSection s = slender(20);
  const LinearBeam linear(s);
  const CorotationalBeam corotational(s);
  const double P = 1e-4;  // P L² / EI
  const Eigen::VectorXd ul = solve_static(linear, linear.uniform_transverse_load(P));
  const Eigen::VectorXd uc = solve_static(corotational, corotational.uniform_transverse_load(P));
  for (double X : {0.25, 0.5, 0.77, 1.0}) {
    const double wl = linear.point_displacement(X, ul).y();
    EXPECT_NEAR(corotational.point_displacement(X, uc).y() / wl, 1.0, 1e-4) << "X = " << X;
  }
}

// Bisshopp & Drucker (Q. Appl. Math. 3, 1945): cantilever under a tip load of fixed direction,
// P L² / EI = 1: vertical tip deflection v = 0.30172 L, horizontal tip displacement u = 0.05643 L, tip
// angle 0.46135 rad (the elliptic-integral solution; 0.0566, an older rounding, is 3e-4 off).
TEST(CorotationalBeam, ReproducesTheElasticaUnderALargeTipLoad) {
  const BeamSection s = slender(20);
  const CorotationalBeam beam(s);
  const Eigen::VectorXd u = solve_static(beam, beam.tip_load({0.0, 1.0}));
  const Eigen::Vector2d tip = beam.point_displacement(1.0, u);
  // 20 elements are 2e-5 off on each (measured 0.30174, 0.05641, 0.46136): 1e-4, which the rounding
  // 0.0566 misses.
  EXPECT_NEAR(tip.y(), 0.30172, 1e-4);
  EXPECT_NEAR(-tip.x(), 0.05643, 1e-4);
  // The tip's slope from its last hundredth of length: the bending moment, hence the curvature, vanishes
  // at the loaded tip, so that chord is the tangent there to 1e-5.
  const double X = 0.99;
  const Eigen::Vector2d before = Eigen::Vector2d(X, 0) + beam.point_displacement(X, u);
  const Eigen::Vector2d end = Eigen::Vector2d(1, 0) + tip;
  const double angle = std::atan2(end.y() - before.y(), end.x() - before.x());
  std::printf("elastica, 20 elements: v/L %.5f (0.30172), u/L %.5f (0.05643), tip angle %.5f rad (0.46135)\n",
              tip.y(), -tip.x(), angle);
  EXPECT_NEAR(angle, 0.46135, 1e-4);
  // The linear beam overestimates it (L³ P / 3 EI = 0.333) and does not shorten.
  const LinearBeam linear(s);
  EXPECT_GT(linear.point_displacement(1.0, solve_static(linear, linear.tip_load({0.0, 1.0}))).y(), 0.33);
}

TEST(CorotationalBeam, PointJacobianMatchesFiniteDifferences) {
  const BeamSection s = slender(5);
  const CorotationalBeam beam(s);
  const Eigen::VectorXd u = solve_static(beam, beam.tip_load({0.0, 2.0}));
  for (double X : {0.1, 0.33, 0.5, 0.93}) {
    const PointJacobian J = beam.point_jacobian(X, u);
    for (std::size_t j = 0; j < J.dofs.size(); ++j) {
      if (J.dofs[j] < 0) continue;
      Eigen::VectorXd up = u, um = u;
      const double eps = 1e-6;
      up[J.dofs[j]] += eps;
      um[J.dofs[j]] -= eps;
      const Eigen::Vector2d fd =
          (beam.point_displacement(X, up) - beam.point_displacement(X, um)) / (2 * eps);
      EXPECT_NEAR((fd - J.values.col(j)).norm(), 0.0, 1e-8) << "X = " << X << ", dof " << J.dofs[j];
    }
  }
}

TEST(CorotationalBeam, TangentStiffnessMatchesFiniteDifferencesOfTheInternalForce) {
  const BeamSection s = slender(4);
  const CorotationalBeam beam(s);
  const Eigen::VectorXd u = solve_static(beam, beam.tip_load({-0.5, 2.0}));
  const Eigen::MatrixXd K(beam.tangent_stiffness(u));
  const double scale = K.cwiseAbs().maxCoeff();
  for (int j = 0; j < beam.dofs(); ++j) {
    Eigen::VectorXd up = u, um = u;
    const double eps = 1e-7;
    up[j] += eps;
    um[j] -= eps;
    const Eigen::VectorXd fd = (beam.internal_force(up) - beam.internal_force(um)) / (2 * eps);
    EXPECT_LT((fd - K.col(j)).cwiseAbs().maxCoeff() / scale, 1e-6) << "column " << j;
  }
}

}  // namespace
}  // namespace fsidoe::structure

namespace fsidoe::structure {
namespace {

TEST(InterfaceMap, LoadTransferConservesVirtualWork) {
  BeamSection s;
  s.x_root = 0.1;
  s.length = 0.9;
  s.axial_stiffness = 1e4;
  s.elements = 7;
  const CorotationalBeam beam(s);
  const Eigen::VectorXd q = solve_static(beam, beam.tip_load({0.0, 3.0}));
  std::vector<double> points;
  for (int i = 0; i <= 18; ++i) points.push_back(0.1 + 0.05 * i);
  const InterfaceMap map(beam, points);
  const Eigen::VectorXd forces = Eigen::VectorXd::LinSpaced(2 * map.points(), -1.0, 2.0);
  const Eigen::VectorXd dq = Eigen::VectorXd::LinSpaced(beam.dofs(), 0.3, -0.2);
  // Fᵀ (J δq) = (Jᵀ F)ᵀ δq, with J δq the velocities of the points for q̇ = δq.
  EXPECT_NEAR(forces.dot(map.velocities(q, dq)), map.load(q, forces).dot(dq), 1e-12);
  // A force at a node of the linear beam lands on that node's transverse DOF only.
  const LinearBeam linear(s);
  const InterfaceMap at_tip(linear, {1.0});
  EXPECT_EQ(at_tip.load(Eigen::VectorXd::Zero(linear.dofs()), Eigen::Vector2d(5.0, 2.0)),
            linear.tip_load({0.0, 2.0}));
}

}  // namespace
}  // namespace fsidoe::structure

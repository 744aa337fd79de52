// Linear Euler–Bernoulli beam: frequencies, static deflections, inertial load, interface mapping.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/structure/corotational_beam.hpp"
#include "solver/structure/linear_beam.hpp"
#include "solver/structure/modal.hpp"
#include "solver/structure/static_solver.hpp"

namespace fsidoe::structure {
namespace {

BeamSection section(int elements) {
  BeamSection s;
  s.x_root = 0.1;
  s.length = 0.9;
  s.mass_per_length = 0.011;
  s.bending_stiffness = 5.4;
  s.axial_stiffness = 5.4 * 12 / (1.41e-3 * 1.41e-3);
  s.elements = elements;
  return s;
}

TEST(LinearBeam, CantileverFrequenciesMatchTheRootsOfCosCosh) {
  const BeamSection s = section(20);
  const Modes modes = modal_analysis(LinearBeam(s), 3);
  const double roots[3] = {1.875104, 4.694091, 7.854757};
  for (int n = 0; n < 3; ++n) {
    const double exact =
        roots[n] * roots[n] * std::sqrt(s.bending_stiffness / (s.mass_per_length * std::pow(s.length, 4)));
    EXPECT_NEAR(modes.omega[n] / exact, 1.0, 0.005) << "mode " << n + 1;
  }
}

TEST(CorotationalBeam, LowestFrequenciesAreTheBendingOnesOfTheLinearBeam) {
  const BeamSection s = section(20);
  const Modes linear = modal_analysis(LinearBeam(s), 3);
  const Modes corotational = modal_analysis(CorotationalBeam(s), 3);
  for (int n = 0; n < 3; ++n) EXPECT_NEAR(corotational.omega[n] / linear.omega[n], 1.0, 1e-9);
}

TEST(LinearBeam, StaticTipDeflectionUnderUniformLoad) {
  const BeamSection s = section(10);
  const LinearBeam beam(s);
  const double q = 0.3;
  const Eigen::VectorXd u = solve_static(beam, beam.uniform_transverse_load(q));
  const double exact = q * std::pow(s.length, 4) / (8 * s.bending_stiffness);
  EXPECT_NEAR(beam.point_displacement(s.x_root + s.length, u).y() / exact, 1.0, 1e-3);
}

TEST(LinearBeam, StaticTipDeflectionUnderTipLoad) {
  const BeamSection s = section(10);
  const LinearBeam beam(s);
  const Eigen::VectorXd u = solve_static(beam, beam.tip_load({0.0, -0.7}));
  const double exact = -0.7 * std::pow(s.length, 3) / (3 * s.bending_stiffness);
  EXPECT_NEAR(beam.point_displacement(s.x_root + s.length, u).y() / exact, 1.0, 1e-3);
  EXPECT_EQ(beam.point_displacement(s.x_root + s.length, u).x(), 0.0);
}

TEST(LinearBeam, RigidTranslationInertiaIsTheMassOutsideTheClamp) {
  const BeamSection s = section(8);
  const LinearBeam beam(s);
  const Eigen::VectorXd r = beam.rigid_translation_inertia();
  double transverse = 0;
  for (int i = 0; i < beam.dofs(); i += 2) transverse += r[i];
  // The clamp node carries half an element's mass under a rigid translation (consistent mass).
  const double h = s.length / s.elements;
  EXPECT_NEAR(transverse, s.mass_per_length * (s.length - h / 2), 1e-14);
}

TEST(LinearBeam, PointDisplacementInterpolatesTheNodalValues) {
  const BeamSection s = section(4);
  const LinearBeam beam(s);
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(beam.dofs(), 0.1, 0.8);
  const double h = s.length / s.elements;
  EXPECT_DOUBLE_EQ(beam.point_displacement(s.x_root, q).y(), 0.0);
  EXPECT_NEAR(beam.point_displacement(s.x_root + 2 * h, q).y(), q[2], 1e-15);
  EXPECT_NEAR(beam.point_displacement(s.x_root + s.length, q).y(), q[beam.dofs() - 2], 1e-15);
}

}  // namespace
}  // namespace fsidoe::structure

// Time integration: energy conservation (average acceleration), dissipation (generalized-α) and
// second-order convergence against the exact semi-discrete modal solution.
#include "solver/structure/time_integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "solver/structure/corotational_beam.hpp"
#include "solver/structure/linear_beam.hpp"
#include "solver/structure/modal.hpp"
#include "solver/structure/static_solver.hpp"

namespace fsidoe::structure {
namespace {

BeamSection plate() {
  BeamSection s;
  s.length = 0.9;
  s.mass_per_length = 0.011;
  s.bending_stiffness = 5.4;
  s.elements = 10;
  return s;
}

double total_energy(const StructuralModel& model, const TimeIntegrator& integrator) {
  return integrator.kinetic_energy(integrator.state()) + model.strain_energy(integrator.state().q);
}

TEST(TimeIntegrator, AverageAccelerationConservesTheEnergyOfFreeVibration) {
  const LinearBeam beam(plate());
  const Modes modes = modal_analysis(beam, 2);
  TimeIntegrator integrator(beam, {}, 2 * M_PI / modes.omega[0] / 37.0);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(beam.dofs());
  integrator.initialize(0.0, 0.01 * (modes.shapes.col(0) + modes.shapes.col(1)), zero, zero);
  const double e0 = total_energy(beam, integrator);
  for (int n = 0; n < 2000; ++n) {
    integrator.solve(zero);
    integrator.advance();
  }
  EXPECT_NEAR(total_energy(beam, integrator) / e0, 1.0, 1e-10);
}

TEST(TimeIntegrator, GeneralizedAlphaDissipatesTheUnresolvedModesOnly) {
  const LinearBeam beam(plate());
  const Modes modes = modal_analysis(beam);
  const double dt = 2 * M_PI / modes.omega[0] / 200.0;  // mode 1 resolved; the last modes not at all
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(beam.dofs());
  auto energy_ratio = [&](int mode) {
    TimeIntegrator integrator(beam, {Scheme::generalized_alpha, 0.5}, dt);
    integrator.initialize(0.0, 0.01 * modes.shapes.col(mode), zero, zero);
    const double e0 = total_energy(beam, integrator);
    for (int n = 0; n < 200; ++n) {
      integrator.solve(zero);
      integrator.advance();
    }
    return total_energy(beam, integrator) / e0;
  };
  EXPECT_GT(energy_ratio(0), 0.999);
  EXPECT_LT(energy_ratio(static_cast<int>(modes.omega.size()) - 1), 1e-6);
}

// Error at t_end of the two-mode free vibration q = Σ φ_i c_i cos(ω_i t).
double error_at(const StructuralModel& model, const Modes& modes, const IntegratorOptions& options, int steps,
                double t_end) {
  const Eigen::VectorXd c = Eigen::Vector2d(0.01, 0.004);
  auto exact = [&](double t) {
    return Eigen::VectorXd(modes.shapes.leftCols(2) * Eigen::Vector2d(c[0] * std::cos(modes.omega[0] * t),
                                                                      c[1] * std::cos(modes.omega[1] * t)));
  };
  TimeIntegrator integrator(model, options, t_end / steps);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.dofs());
  integrator.initialize(0.0, exact(0.0), zero, zero);
  for (int n = 0; n < steps; ++n) {
    integrator.solve(zero);
    integrator.advance();
  }
  return (integrator.state().q - exact(t_end)).norm();
}

TEST(TimeIntegrator, BothSchemesAreSecondOrderInTime) {
  const LinearBeam beam(plate());
  const Modes modes = modal_analysis(beam, 2);
  const double t_end = 2 * M_PI / modes.omega[0];
  for (const IntegratorOptions& options :
       {IntegratorOptions{Scheme::newmark}, IntegratorOptions{Scheme::generalized_alpha, 0.8}}) {
    const double e1 = error_at(beam, modes, options, 800, t_end);
    const double e2 = error_at(beam, modes, options, 1600, t_end);
    const double e3 = error_at(beam, modes, options, 3200, t_end);
    EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.1);
    EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.1);
  }
}

// A slowly plunging clamp: the relative deflection is the static one under the inertial load −m ḧ,
// q L⁴ / (8 EI), amplified by the first mode's 1 / (1 − (ω/ω1)²) (the higher modes' share is negligible).
TEST(TimeIntegrator, SlowPlungeOfTheClampBendsThePlateQuasiStatically) {
  BeamSection s = plate();
  s.x_root = 0.1;
  const LinearBeam beam(s);
  const double omega1 = modal_analysis(beam, 1).omega[0], omega = 0.05 * omega1, h_a = 0.2;
  const int steps = 4000;
  const double dt = 2 * M_PI / omega / steps;
  TimeIntegrator integrator(beam, {}, dt);
  const Eigen::VectorXd rigid = beam.rigid_translation_inertia();
  auto hdd = [&](double t) { return -omega * omega * h_a * std::cos(omega * t); };
  // Start on the quasi-static solution, so that no free vibration is excited.
  const double static_tip = -s.mass_per_length * hdd(0.0) * std::pow(s.length, 4) / (8 * s.bending_stiffness);
  const Eigen::VectorXd q0 = solve_static(beam, beam.uniform_transverse_load(-s.mass_per_length * hdd(0.0)));
  integrator.initialize(0.0, q0 / (1 - 0.0025), Eigen::VectorXd::Zero(beam.dofs()), -rigid * hdd(0.0));
  double largest = 0;
  for (int n = 1; n <= steps; ++n) {
    integrator.solve(-rigid * hdd(n * dt));
    integrator.advance();
    largest =
        std::max(largest, std::abs(beam.point_displacement(s.x_root + s.length, integrator.state().q).y()));
  }
  EXPECT_NEAR(largest / (std::abs(static_tip) / (1 - 0.0025)), 1.0, 1e-4);
}

TEST(TimeIntegrator, NonlinearModelAtSmallAmplitudeFollowsTheLinearOne) {
  BeamSection s = plate();
  s.axial_stiffness = 5.4 * 12 / (1.41e-3 * 1.41e-3);
  const LinearBeam linear(s);
  const CorotationalBeam corotational(s);
  const double dt = 0.01;
  TimeIntegrator il(linear, {Scheme::generalized_alpha, 0.8}, dt),
      ic(corotational, {Scheme::generalized_alpha, 0.8}, dt);
  // The plunge's inertial load ḧ = −ω² h_a cos ωt drives both from rest.
  for (int n = 1; n <= 100; ++n) {
    const double hdd = -1e-4 * std::cos(3.0 * n * dt);
    il.solve(-linear.rigid_translation_inertia() * hdd);
    ic.solve(-corotational.rigid_translation_inertia() * hdd);
    il.advance();
    ic.advance();
  }
  const double wl = linear.point_displacement(s.length, il.state().q).y();
  const double wc = corotational.point_displacement(s.length, ic.state().q).y();
  EXPECT_GT(std::abs(wl), 1e-8);
  EXPECT_NEAR(wc / wl, 1.0, 1e-3);
}

TEST(TimeIntegrator, SaveAndLoadContinueBitIdentically) {
  const LinearBeam beam(plate());
  const Eigen::VectorXd f = beam.uniform_transverse_load(0.1);
  TimeIntegrator a(beam, {Scheme::generalized_alpha, 0.8}, 0.01);
  for (int n = 0; n < 10; ++n) {
    a.solve(f * std::sin(n * 0.3));
    a.advance();
  }
  std::stringstream buffer;
  a.save(buffer);
  TimeIntegrator b(beam, {Scheme::generalized_alpha, 0.8}, 0.01);
  b.load(buffer);
  for (int n = 10; n < 20; ++n) {
    a.solve(f * std::sin(n * 0.3));
    a.advance();
    b.solve(f * std::sin(n * 0.3));
    b.advance();
  }
  EXPECT_EQ(a.state().q, b.state().q);
  EXPECT_EQ(a.state().v, b.state().v);
}

}  // namespace
}  // namespace fsidoe::structure

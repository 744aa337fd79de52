// A plunging cantilever plate in a model fluid whose load is linear in the interface motion: an
// added-mass operator (a Gaussian kernel, SPD, total ≈ the flat plate's π/4 ρ c²) and a damping, both
// on the absolute transverse velocity, plus the plunge. It has the added-mass instability of the real
// problem (mass ratio ≈ 0.785 / (ρ* h_s* L) ≫ 1) in a form small enough for unit tests.
#pragma once

#include <cmath>
#include <memory>

#include "solver/coupling/acceleration.hpp"
#include "solver/coupling/convergence.hpp"
#include "solver/coupling/fixed_point.hpp"
#include "solver/structure/interface_map.hpp"
#include "solver/structure/linear_beam.hpp"
#include "solver/structure/time_integrator.hpp"

namespace fsidoe::coupling::testing {

class ModelFluid {
 public:
  ModelFluid(const std::vector<double>& points, double spacing)
      : v_old_(Eigen::VectorXd::Zero(points.size())) {
    const int n = static_cast<int>(points.size());
    const double width = 0.15;
    added_mass_.resize(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double d = points[i] - points[j];
        added_mass_(i, j) = std::exp(-d * d / (2 * width * width)) / (std::sqrt(2 * M_PI) * width);
      }
    added_mass_ *= (M_PI / 4) / added_mass_.sum();  // total π/4
    damping_ = M_PI * spacing;
  }

  // Transverse forces per point for absolute transverse velocities v at the new time.
  Eigen::VectorXd solve(const Eigen::VectorXd& v, double dt) const {
    return -added_mass_ * (v - v_old_) / dt - damping_ * v;
  }
  void advance(const Eigen::VectorXd& v) { v_old_ = v; }

 private:
  Eigen::MatrixXd added_mass_;
  double damping_;
  Eigen::VectorXd v_old_;
};

struct RunSummary {
  double mean_iterations = 0;
  bool converged = true;
  double residual_growth = 0;  // last residual / first residual of the first unconverged step
  Eigen::VectorXd tip_history;
};

// Plunge h = h_a cos(ω t) of a plate (mass ρ* h_s*, stiffness Π1) over `steps` steps of dt, coupled
// with `acceleration` on the interface vector [u_y; v_y] at the points.
inline RunSummary run_model_fsi(Acceleration& acceleration, double mass_per_length, double stiffness,
                                int steps, double dt, int max_iterations = 200, double tolerance = 1e-6) {
  structure::BeamSection s;
  s.x_root = 0.1;
  s.length = 0.9;
  s.mass_per_length = mass_per_length;
  s.bending_stiffness = stiffness;
  s.elements = 20;
  const structure::LinearBeam beam(s);
  std::vector<double> points;
  const int n = 37;
  for (int i = 0; i < n; ++i) points.push_back(0.1 + 0.9 * i / (n - 1));
  const structure::InterfaceMap map(beam, points);
  ModelFluid fluid(points, 0.9 / (n - 1));
  structure::TimeIntegrator integrator(beam, {}, dt);
  const double h_a = 0.194, omega = 2 * 4.05;  // the St 0.25 point: k = π St / h_a* = 4.05
  auto plunge_velocity = [&](double t) { return -omega * h_a * std::sin(omega * t); };
  auto plunge_acceleration = [&](double t) { return -omega * omega * h_a * std::cos(omega * t); };
  integrator.initialize(0.0, Eigen::VectorXd::Zero(beam.dofs()), Eigen::VectorXd::Zero(beam.dofs()),
                        -beam.rigid_translation_inertia() * plunge_acceleration(0.0));
  fluid.advance(Eigen::VectorXd::Constant(n, plunge_velocity(0.0)));

  auto transverse = [&](const Eigen::VectorXd& stacked) {
    return Eigen::VectorXd(stacked(Eigen::seq(1, Eigen::last, 2)));
  };
  auto interface = [&](const structure::StructuralState& st) {
    Eigen::VectorXd x(2 * n);
    x << transverse(map.displacements(st.q)), transverse(map.velocities(st.q, st.v));
    return x;
  };
  acceleration.initialize(2 * n);
  const AbsoluteConvergence convergence(tolerance);
  RunSummary summary;
  summary.tip_history.resize(steps);
  long total = 0;
  for (int step = 1; step <= steps; ++step) {
    const double t = step * dt;
    Eigen::VectorXd x = interface(integrator.state());
    double first_residual = -1;
    auto fixed_point = [&](const Eigen::VectorXd& xi) {
      const Eigen::VectorXd v_abs = xi.tail(n).array() + plunge_velocity(t);
      Eigen::VectorXd forces = Eigen::VectorXd::Zero(2 * n);
      forces(Eigen::seq(1, Eigen::last, 2)) = fluid.solve(v_abs, dt);
      const Eigen::VectorXd f =
          map.load(integrator.state().q, forces) - beam.rigid_translation_inertia() * plunge_acceleration(t);
      const Eigen::VectorXd x_tilde = interface(integrator.solve(f));
      if (first_residual < 0) first_residual = (x_tilde - xi).norm();
      return x_tilde;
    };
    const StepIterations it = iterate_step(acceleration, convergence, max_iterations, x, fixed_point);
    total += it.iterations;
    if (!it.converged) {
      summary.converged = false;
      summary.residual_growth = it.residual / first_residual;
      summary.mean_iterations = static_cast<double>(total) / step;
      return summary;
    }
    fluid.advance(x.tail(n).array() + plunge_velocity(t));
    integrator.advance();
    summary.tip_history[step - 1] = beam.point_displacement(1.0, integrator.state().q).y();
  }
  summary.mean_iterations = static_cast<double>(total) / steps;
  return summary;
}

}  // namespace fsidoe::coupling::testing

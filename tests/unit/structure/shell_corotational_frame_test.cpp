// The co-rotational shell in the rotating frame (CorotationalFrameShell): its force is the gradient of
// its energy in (u, ψ); at small amplitude a flapping wing's response is the linear rotating-frame
// shell's; Newmark keeps the energy of a large free vibration bounded; and the spinning frame stiffens it
// as the linear model's K_G does, without a K_G of its own.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>

#include "solver/structure/modal.hpp"
#include "solver/structure/shell/corotational_frame_shell.hpp"
#include "solver/structure/shell/rotating_frame_shell.hpp"
#include "solver/structure/static_solver.hpp"
#include "solver/structure/time_integrator.hpp"

namespace fsidoe::structure::shell {
namespace {

Constraints clamped_where(const ShellMesh& mesh, bool (*on_root)(const Eigen::Vector3d&)) {
  Constraints c(mesh.node_count());
  c.clamp(nodes_where(mesh, on_root));
  return c;
}

bool at_y0(const Eigen::Vector3d& p) { return p.y() < 1e-12; }
bool at_x0(const Eigen::Vector3d& p) { return p.x() < 1e-12; }

// The free index of a global DOF (fails the test where it is held).
int free_dof(const DofMap& map, int node, Dof dof) {
  const int f = map.free_index(dofs_per_node * node + static_cast<int>(dof));
  EXPECT_GE(f, 0);
  return f;
}

TEST(SpinMap, IsTheDerivativeOfTheRotationVectorsExponential) {
  for (const Eigen::Vector3d& psi : {Eigen::Vector3d(0.3, -1.1, 0.7), Eigen::Vector3d(0.02, 0.05, -0.04),
                                     Eigen::Vector3d(1e-9, 0, 2e-9)}) {
    const Eigen::Matrix3d R = rotation_of_vector(psi), T = spin_map(psi);
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6;
      const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(k);
      // δR Rᵀ = [ω]× with ω = T δψ (central differences).
      const Eigen::Matrix3d W =
          (rotation_of_vector(psi + d) - rotation_of_vector(psi - d)) / (2 * h) * R.transpose();
      const Eigen::Vector3d omega(W(2, 1), W(0, 2), W(1, 0));
      EXPECT_LT((omega - T.col(k)).norm(), 1e-9) << "ψ = " << psi.transpose() << ", column " << k;
    }
  }
}

// A cantilever strip along x, clamped at x = 0 (the co-rotational statics' test strip): ν = 0.
const ShellMaterial strip_material{1.2e4, 0.0, 0.01, 1.0};
const double strip_width = 0.05;

CorotationalFrameShell strip_along_x() {
  const ShellMesh mesh = rectangle_mesh(1.0, strip_width, 41, 2);
  return CorotationalFrameShell(mesh, strip_material, clamped_where(mesh, at_x0));
}

// The end moment M about y on the tip nodes, over the free DOFs.
Eigen::VectorXd end_moment(const CorotationalFrameShell& model, double M) {
  const ShellMesh& mesh = model.shell().mesh();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(model.dofs());
  for (const int n : nodes_where(mesh, [](const Eigen::Vector3d& p) { return p.x() > 1 - 1e-12; }))
    f[free_dof(model.shell().dof_map(), n, Dof::theta_y)] = 0.5 * M;
  return f;
}

double strip_bending_stiffness() {
  const double h = strip_material.thickness;
  return strip_material.youngs_modulus * h * h * h * strip_width / 12;
}

TEST(CorotationalFrameShell, ForceIsTheGradientOfTheEnergyInTheRotationVectors) {
  const CorotationalFrameShell model = strip_along_x();
  // Bent by 54° at the tip, then every DOF perturbed a little (rotation vectors about all three axes).
  Eigen::VectorXd q =
      solve_static(model, end_moment(model, 0.15 * 2 * M_PI * strip_bending_stiffness()), {4, 1e-10, 200});
  for (Eigen::Index k = 0; k < q.size(); ++k) q[k] += 1e-3 * std::sin(1.7 * k);
  const Eigen::VectorXd f = model.internal_force(q);
  const double h = 1e-6;
  double largest = 0, error = 0;
  for (Eigen::Index k = 0; k < q.size(); k += 7) {
    Eigen::VectorXd plus = q, minus = q;
    plus[k] += h;
    minus[k] -= h;
    const double derivative = (model.strain_energy(plus) - model.strain_energy(minus)) / (2 * h);
    largest = std::max(largest, std::abs(f[k]));
    error = std::max(error, std::abs(derivative - f[k]));
  }
  std::printf("∂U/∂q by central differences against Tᵀ f: largest force %.3e, largest difference %.2e\n",
              largest, error);
  EXPECT_GT(largest, 1e-4);
  EXPECT_LT(error, 1e-6 * largest);
}

TEST(CorotationalFrameShell, AtRestItsTangentIsTheLinearShellsStiffness) {
  const CorotationalFrameShell model = strip_along_x();
  const SparseMatrix difference =
      model.tangent_stiffness(Eigen::VectorXd::Zero(model.dofs())) - model.shell().stiffness();
  const double scale = Eigen::MatrixXd(model.shell().stiffness()).cwiseAbs().maxCoeff();
  EXPECT_LT(Eigen::MatrixXd(difference).cwiseAbs().maxCoeff(), 1e-10 * scale);
}

// A Zimmerman wing in the flapping case's units (c_m = 1, AR 7.65; Π1 1e3, ρ* 100, h_s* 0.0204, ν 0.3)
// clamped along its root chord.
struct Wing {
  ShellMesh mesh;
  ShellMaterial material;
  Constraints root;
};

Wing flapping_wing_in_vacuum() {
  const ZimmermanPlanform planform{7.65 / 2, 4 / M_PI};
  Wing w{zimmerman_mesh(planform, 5, 9), {}, Constraints(0)};
  const double h = 0.0204, nu = 0.3, Pi1 = 1e3;
  w.material = {12 * (1 - nu * nu) * Pi1 / (h * h * h), nu, h, 100.0};
  w.root = clamped_where(w.mesh, at_y0);
  return w;
}

// The tip's normal deflection over two strokes of φ = φ_a sin ωt (ω = ½ ω1) from rest in the frame,
// with generalized-α (the flapping wing's scheme).
std::vector<double> tip_history(FrameShell& model, double phi_a, double omega) {
  const int steps_per_cycle = 40, cycles = 2;
  const double dt = 2 * M_PI / omega / steps_per_cycle;
  const auto frame = [&](double t) {
    return FrameMotion{phi_a * omega * std::cos(omega * t), -phi_a * omega * omega * std::sin(omega * t)};
  };
  model.set_frame(frame(0));
  TimeIntegrator integrator(model, {Scheme::generalized_alpha, 0.8}, dt);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.dofs());
  integrator.initialize(0.0, zero, zero, model.inertial_load());
  const int tip = model.shell().mesh().node_count() - 1;
  std::vector<double> w;
  for (int n = 1; n <= cycles * steps_per_cycle; ++n) {
    model.set_frame(frame(n * dt));
    integrator.solve(model.inertial_load());
    integrator.advance();
    w.push_back(model.shell().node_displacement(tip, integrator.state().q).z());
  }
  return w;
}

TEST(CorotationalFrameShell, AtSmallAmplitudeAFlappingWingRespondsAsTheLinearRotatingFrameShell) {
  const Wing w = flapping_wing_in_vacuum();
  RotatingFrameShell linear(w.mesh, w.material, w.root);
  CorotationalFrameShell corotational(w.mesh, w.material, w.root);
  const double omega = 0.5 * modal_analysis(linear.shell(), 1).omega[0];
  const std::vector<double> a = tip_history(linear, 1e-5, omega), b = tip_history(corotational, 1e-5, omega);
  double largest = 0, difference = 0;
  for (std::size_t n = 0; n < a.size(); ++n) {
    largest = std::max(largest, std::abs(a[n]));
    difference = std::max(difference, std::abs(a[n] - b[n]));
  }
  std::printf(
      "flapping at φ_a 1e-5, ω = ω1/2: tip deflection up to %.3e (R %.3f), linear vs co-rotational "
      "differ by %.2e of it\n",
      largest, 7.65 / 2, difference / largest);
  EXPECT_GT(largest, 1e-6);
  EXPECT_LT(difference, 1e-4 * largest);
}

TEST(CorotationalFrameShell, NewmarkKeepsTheEnergyOfALargeFreeVibrationBounded) {
  CorotationalFrameShell model = strip_along_x();
  // Thrown from rest in its first mode's shape, the tip to swing by about half the length (released
  // from a static end-moment shape instead, it rings in stiff membrane modes that the average
  // acceleration rule, undamped, does not resolve, and Newton with the Gauss–Newton tangent stalls).
  const Modes modes = modal_analysis(model.shell(), 1);
  const double omega1 = modes.omega[0];
  const int tip = model.shell().mesh().node_count() - 1;
  const Eigen::VectorXd shape =
      modes.shapes.col(0) / std::abs(model.shell().node_displacement(tip, modes.shapes.col(0)).z());
  const int steps_per_period = 100, periods = 3;
  TimeIntegrator integrator(model, {Scheme::newmark}, 2 * M_PI / omega1 / steps_per_period);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.dofs());
  integrator.initialize(0.0, zero, 0.5 * omega1 * shape, zero);
  const auto energy = [&] {
    const StructuralState& s = integrator.state();
    return integrator.kinetic_energy(s) + model.strain_energy(s.q);
  };
  const double e0 = energy();
  double drift = 0, drift_last_period = 0, highest = 0, lowest = 0, largest_rotation = 0;
  for (int n = 0; n < steps_per_period * periods; ++n) {
    integrator.solve(zero);
    integrator.advance();
    const double error = std::abs(energy() / e0 - 1);
    drift = std::max(drift, error);
    if (n >= steps_per_period * (periods - 1)) drift_last_period = std::max(drift_last_period, error);
    const Eigen::VectorXd& q = integrator.state().q;
    const double w = model.shell().node_displacement(tip, q).z();
    highest = std::max(highest, w);
    lowest = std::min(lowest, w);
    largest_rotation =
        std::max(largest_rotation, std::abs(q[free_dof(model.shell().dof_map(), tip, Dof::theta_y)]));
  }
  std::printf(
      "free vibration, %d periods of %d steps: the tip swings between %.3f L and %.3f L (turning by up to "
      "%.0f°); energy drift %.2e (%.2e in the last period)\n",
      periods, steps_per_period, lowest, highest, largest_rotation * 180 / M_PI, drift, drift_last_period);
  EXPECT_GT(highest, 0.4);
  EXPECT_LT(lowest, -0.4);
  EXPECT_LT(drift, 2e-3);
}

// A strip along y, clamped on the rotation axis (y = 0), spinning at a constant rate about x: bending
// out of its plane is bending in the plane of rotation (the flapping wing's), stiffened by the
// centrifugal tension and softened by −Ω² S.
const ShellMaterial blade_material{7.0e4, 0.3, 0.002, 2.7};

TEST(CorotationalFrameShell, ASpinningFrameStiffensItAsTheLinearShellsGeometricStiffnessDoes) {
  const ShellMesh mesh = rectangle_mesh(0.04, 1.0, 3, 41);
  const Constraints root = clamped_where(mesh, at_y0);
  RotatingFrameShell linear(mesh, blade_material, root);
  CorotationalFrameShell corotational(mesh, blade_material, root);
  const double Omega = 0.5 * modal_analysis(linear.shell(), 1).omega[0];
  linear.set_frame({Omega, 0.0});
  corotational.set_frame({Omega, 0.0});
  // A small load normal to the strip at its tip: the deflection it adds to the centrifugal equilibrium.
  Eigen::VectorXd tip_load = Eigen::VectorXd::Zero(linear.dofs());
  const std::vector<int> tip = nodes_where(mesh, [](const Eigen::Vector3d& p) { return p.y() > 1 - 1e-12; });
  for (const int n : tip) tip_load[free_dof(linear.shell().dof_map(), n, Dof::w)] = 1e-9 / tip.size();
  const auto tip_w = [&](const Eigen::VectorXd& q) {
    double w = 0;
    for (const int n : tip) w += linear.shell().node_displacement(n, q).z() / tip.size();
    return w;
  };
  const auto linear_response = [&](const SparseMatrix& K) {
    Eigen::SimplicialLDLT<SparseMatrix> solver(K);
    return tip_w(solver.solve(tip_load));
  };
  const double at_rest = linear_response(linear.shell().stiffness());
  const double with_KG = linear_response(linear.tangent_stiffness(Eigen::VectorXd()));
  const double without_KG =
      linear_response(linear.shell().stiffness() - Omega * Omega * linear.spin_softening_per_rate_squared());
  const Eigen::VectorXd centrifugal = corotational.inertial_load();
  const StaticOptions options{2, 1e-13, 300};
  const double co_rotational = tip_w(solve_static(corotational, centrifugal + tip_load, options)) -
                               tip_w(solve_static(corotational, centrifugal, options));
  // The share of the spin softening's extra deflection that the stiffening takes back.
  const double share_KG = (without_KG - with_KG) / (without_KG - at_rest);
  const double share_corotational = (without_KG - co_rotational) / (without_KG - at_rest);
  std::printf(
      "spinning strip at Ω = ω1/2, tip deflection of a small tip load over that at rest: spin "
      "softening alone %.4f, with K_G %.4f, co-rotational %.4f; the stiffening's share %.4f vs "
      "%.4f\n",
      without_KG / at_rest, with_KG / at_rest, co_rotational / at_rest, share_KG, share_corotational);
  EXPECT_GT(without_KG / with_KG, 1.2);  // the stiffening is large enough to tell
  EXPECT_NEAR(share_corotational / share_KG, 1.0, 0.03);
  EXPECT_NEAR(co_rotational / with_KG, 1.0, 0.03);
}

}  // namespace
}  // namespace fsidoe::structure::shell

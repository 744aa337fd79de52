#include "solver/structure/shell/corotational_shell.hpp"

#include <Eigen/SparseLU>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/AutoDiff>

#include "solver/structure/shell/flat_shell_triangle.hpp"

namespace fsidoe::structure::shell {
namespace {

using Derivatives = Eigen::Matrix<double, 18, 1>;
using Dual = Eigen::AutoDiffScalar<Derivatives>;
using Vector3 = Eigen::Matrix<Dual, 3, 1>;
using Matrix3 = Eigen::Matrix<Dual, 3, 3>;

Matrix3 skew(const Vector3& w) {
  Matrix3 W;
  W << Dual(0.0), -w.z(), w.y(), w.z(), Dual(0.0), -w.x(), -w.y(), w.x(), Dual(0.0);
  return W;
}

Eigen::Matrix3d rotation_of_spin(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

}  // namespace

CorotationalShell::CorotationalShell(ShellMesh mesh, const ShellMaterial& material,
                                     const Constraints& constraints)
    : mesh_(std::move(mesh)), dof_map_(constraints) {
  if (constraints.nodes() != mesh_.node_count())
    throw std::invalid_argument("co-rotational shell: constraints for " +
                                std::to_string(constraints.nodes()) + " nodes on a mesh of " +
                                std::to_string(mesh_.node_count()));
  for (const auto& t : mesh_.triangles) {
    const std::array<Eigen::Vector3d, 3> corners{mesh_.nodes[t[0]], mesh_.nodes[t[1]], mesh_.nodes[t[2]]};
    const FlatShellTriangle element(corners, material);
    local_stiffness_.push_back(element.local_stiffness());
    reference_frame_.push_back(element.rotation());
  }
}

CorotationalState CorotationalShell::reference() const {
  return {std::vector<Eigen::Vector3d>(mesh_.node_count(), Eigen::Vector3d::Zero()),
          std::vector<Eigen::Matrix3d>(mesh_.node_count(), Eigen::Matrix3d::Identity())};
}

CorotationalShell::ElementResponse CorotationalShell::element_response(int e,
                                                                       const CorotationalState& state) const {
  const auto& t = mesh_.triangles[e];
  const Eigen::Matrix3d& R0 = reference_frame_[e];
  // The 18 perturbations (δu_i, ω_i) about the current state, seeded as the AD variables; exp([ω]×) is
  // taken to second order, exact for the first derivatives at ω = 0.
  std::array<Vector3, 3> x;
  std::array<Matrix3, 3> R;
  Eigen::Vector3d X_centroid = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) X_centroid += mesh_.nodes[t[i]] / 3;
  for (int i = 0; i < 3; ++i) {
    Vector3 du, w;
    for (int k = 0; k < 3; ++k) {
      du[k] = Dual(0.0, 18, 6 * i + k);
      w[k] = Dual(0.0, 18, 6 * i + 3 + k);
    }
    const Eigen::Vector3d current = mesh_.nodes[t[i]] + state.displacement[t[i]];
    x[i] = current.cast<Dual>() + du;
    const Matrix3 W = skew(w);
    R[i] = (Matrix3::Identity() + W + Dual(0.5) * W * W) * state.rotation[t[i]].cast<Dual>();
  }
  // The co-rotated frame of the current corners.
  const Vector3 a = x[1] - x[0], b = x[2] - x[0];
  const Vector3 e1 = a / a.norm();
  const Vector3 n = a.cross(b);
  const Vector3 e3 = n / n.norm();
  const Vector3 e2 = e3.cross(e1);
  Matrix3 Rc;
  Rc.row(0) = e1.transpose();
  Rc.row(1) = e2.transpose();
  Rc.row(2) = e3.transpose();
  const Vector3 centroid = (x[0] + x[1] + x[2]) / Dual(3.0);
  Eigen::Matrix<Dual, 18, 1> d;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d reference_local = R0 * (mesh_.nodes[t[i]] - X_centroid);
    d.segment<3>(6 * i) = Rc * (x[i] - centroid) - reference_local.cast<Dual>();
    const Matrix3 Rbar = Rc * R[i] * R0.transpose().cast<Dual>();
    // The skew part's axial vector s = sin θ̄ · axis; θ̄ = s asin|s|/|s|, the factor as its series in
    // |s|² (smooth at s = 0, where AD needs it; 1e-8 at θ̄ = 20°).
    Vector3 s(Dual(0.5) * (Rbar(2, 1) - Rbar(1, 2)), Dual(0.5) * (Rbar(0, 2) - Rbar(2, 0)),
              Dual(0.5) * (Rbar(1, 0) - Rbar(0, 1)));
    const Dual s2 = s.squaredNorm();
    const Dual factor = Dual(1.0) + s2 * (Dual(1.0 / 6) + s2 * (Dual(3.0 / 40) + s2 * Dual(5.0 / 112)));
    d.segment<3>(6 * i + 3) = s * factor;
  }
  Eigen::Matrix<double, 18, 1> values;
  Eigen::Matrix<double, 18, 18> J;
  for (int k = 0; k < 18; ++k) {
    values[k] = d[k].value();
    J.row(k) = d[k].derivatives().transpose();
  }
  const Eigen::Matrix<double, 18, 18>& K = local_stiffness_[e];
  const Eigen::Matrix<double, 18, 1> local_force = K * values;
  return {0.5 * values.dot(local_force), J.transpose() * local_force, J.transpose() * K * J};
}

double CorotationalShell::strain_energy(const CorotationalState& state) const {
  double energy = 0;
  for (int e = 0; e < static_cast<int>(mesh_.triangles.size()); ++e)
    energy += element_response(e, state).energy;
  return energy;
}

CorotationalShell::ElementResponse CorotationalShell::mapped_response(
    int e, const CorotationalState& state, const std::vector<Eigen::Matrix3d>* spin_maps) const {
  ElementResponse r = element_response(e, state);
  if (!spin_maps) return r;
  Eigen::Matrix<double, 18, 18> T = Eigen::Matrix<double, 18, 18>::Identity();
  for (int i = 0; i < 3; ++i) T.block<3, 3>(6 * i + 3, 6 * i + 3) = (*spin_maps)[mesh_.triangles[e][i]];
  r.force = T.transpose() * r.force;
  r.stiffness = T.transpose() * r.stiffness * T;
  return r;
}

Eigen::VectorXd CorotationalShell::assemble_force(const CorotationalState& state,
                                                  const std::vector<Eigen::Matrix3d>* spin_maps) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs());
  for (int e = 0; e < static_cast<int>(mesh_.triangles.size()); ++e) {
    const ElementResponse r = mapped_response(e, state, spin_maps);
    for (int i = 0; i < 18; ++i) {
      const int g = dof_map_.free_index(dofs_per_node * mesh_.triangles[e][i / 6] + i % 6);
      if (g >= 0) f[g] += r.force[i];
    }
  }
  return f;
}

SparseMatrix CorotationalShell::assemble_tangent(const CorotationalState& state,
                                                 const std::vector<Eigen::Matrix3d>* spin_maps) const {
  std::vector<Eigen::Triplet<double>> entries;
  for (int e = 0; e < static_cast<int>(mesh_.triangles.size()); ++e) {
    const ElementResponse r = mapped_response(e, state, spin_maps);
    for (int i = 0; i < 18; ++i) {
      const int gi = dof_map_.free_index(dofs_per_node * mesh_.triangles[e][i / 6] + i % 6);
      if (gi < 0) continue;
      for (int j = 0; j < 18; ++j) {
        const int gj = dof_map_.free_index(dofs_per_node * mesh_.triangles[e][j / 6] + j % 6);
        if (gj >= 0) entries.emplace_back(gi, gj, r.stiffness(i, j));
      }
    }
  }
  SparseMatrix K(dofs(), dofs());
  K.setFromTriplets(entries.begin(), entries.end());
  return K;
}

void CorotationalShell::check_maps(const std::vector<Eigen::Matrix3d>& spin_maps) const {
  if (static_cast<int>(spin_maps.size()) != mesh_.node_count())
    throw std::invalid_argument("co-rotational shell: " + std::to_string(spin_maps.size()) +
                                " spin maps for a mesh of " + std::to_string(mesh_.node_count()) + " nodes");
}

Eigen::VectorXd CorotationalShell::internal_force(const CorotationalState& state) const {
  return assemble_force(state, nullptr);
}

SparseMatrix CorotationalShell::tangent_stiffness(const CorotationalState& state) const {
  return assemble_tangent(state, nullptr);
}

Eigen::VectorXd CorotationalShell::internal_force(const CorotationalState& state,
                                                  const std::vector<Eigen::Matrix3d>& spin_maps) const {
  check_maps(spin_maps);
  return assemble_force(state, &spin_maps);
}

SparseMatrix CorotationalShell::tangent_stiffness(const CorotationalState& state,
                                                  const std::vector<Eigen::Matrix3d>& spin_maps) const {
  check_maps(spin_maps);
  return assemble_tangent(state, &spin_maps);
}

CorotationalState CorotationalShell::update(const CorotationalState& state,
                                            const Eigen::VectorXd& increment) const {
  const Eigen::VectorXd all = dof_map_.expand(increment);
  CorotationalState next = state;
  for (int n = 0; n < mesh_.node_count(); ++n) {
    next.displacement[n] += all.segment<3>(dofs_per_node * n);
    next.rotation[n] = rotation_of_spin(all.segment<3>(dofs_per_node * n + 3)) * state.rotation[n];
  }
  return next;
}

CorotationalState CorotationalShell::solve_static(const Eigen::VectorXd& load,
                                                  const CorotationalOptions& options) const {
  CorotationalState state = reference();
  Eigen::SparseLU<SparseMatrix> solver;
  for (int step = 1; step <= options.load_steps; ++step) {
    const Eigen::VectorXd f = load * (static_cast<double>(step) / options.load_steps);
    for (int it = 0;; ++it) {
      solver.compute(tangent_stiffness(state));
      if (solver.info() != Eigen::Success) throw std::runtime_error("co-rotational shell: singular tangent");
      const Eigen::VectorXd increment = solver.solve(f - internal_force(state));
      state = update(state, increment);
      double largest = 0;
      for (const Eigen::Vector3d& u : state.displacement)
        largest = std::max(largest, u.lpNorm<Eigen::Infinity>());
      if (increment.lpNorm<Eigen::Infinity>() <= options.tolerance * (1 + largest)) break;
      if (it + 1 >= options.max_iterations)
        throw std::runtime_error("co-rotational shell: Newton did not converge in load step " +
                                 std::to_string(step));
    }
  }
  return state;
}

}  // namespace fsidoe::structure::shell

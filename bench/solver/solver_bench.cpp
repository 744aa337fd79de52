// fsi-solve speed and coupling benchmark (issue 3, "Speed"), and the table of the 12 reference points.
//   solver_bench              the bench point on one core: wall time against 1.0 s, sub-iterations per
//                             step with each accelerator, IQN-ILS vs Aitken on the very flexible plate
//   solver_bench --reference [beam|corotational] [newmark|generalized_alpha]
//                             St ∈ {0.075, 0.15, 0.25, 0.4} × h_s* ∈ {4.23e-3, 1.41e-3, 0.56e-3}
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <optional>

#include "solver/cases/panel2d_fluid.hpp"
#include "solver/cases/plunging_airfoil.hpp"

namespace {

using fsidoe::cases::Objectives;

struct Run {
  std::optional<Objectives> objectives;  // empty when it diverged
  double wall_s = 0;
  double cpu_s = 0;  // this process's CPU time: the figure to trust on a shared machine
  std::string message;
  fsidoe::nondim::Scaling scaling;
};

nlohmann::json point(double St, double h_s_star, const std::string& method, const std::string& structure,
                     const std::string& integrator = "newmark") {
  return {{"campaign", "bench"},
          {"point", "bench"},
          {"case", "plunging_airfoil"},
          {"fluid", {{"model", "panel2d"}}},
          {"structure", {{"model", structure}, {"elements", 40}, {"integrator", integrator}}},
          {"coupling", {{"method", method}, {"omega0", method == "constant" ? 0.5 : 0.05}}},
          {"time", {{"cycles", 4}, {"steps_per_cycle", 200}, {"average_last_cycles", 2}}},
          {"parameters",
           {{"Re", 9000},
            {"rho_star", 7.8},
            {"h_s_star", h_s_star},
            {"St", St},
            {"h_a_star", 0.194},
            {"nu", 0.3},
            {"E_star", 2.1e10}}}};
}

Run run(const nlohmann::json& document) {
  const fsidoe::io::PointSpec spec = fsidoe::io::parse_point(document);
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  fsidoe::cases::PlungingAirfoil airfoil(
      spec, std::make_unique<fsidoe::cases::Panel2dFluid>(spec.fluid.panel2d, MPI_COMM_SELF));
  Run r;
  r.scaling = spec.scaling;
  try {
    while (!airfoil.finished()) airfoil.advance();
    r.objectives = airfoil.objectives();
  } catch (const fsidoe::cases::DivergenceError& e) {
    r.message = e.what();
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return r;
}

void bench() {
  std::printf(
      "bench point: St 0.25, h_s* 1.41e-3, Re 9000, rho* 7.8, h_a* 0.194, E* 2.1e10, 4 cycles x 200 steps, "
      "40 elements, 40 panels, one core\n");
  std::printf("%-10s %10s %10s %10s %12s %10s\n", "coupling", "wall [s]", "/ 1.0 s", "cpu [s]", "<N_FSI>",
              "C_T");
  for (const char* method : {"constant", "aitken", "iqn-ils"}) {
    const Run r = run(point(0.25, 1.41e-3, method, "beam"));
    if (r.objectives)
      std::printf("%-10s %10.3f %10.3f %10.3f %12.2f %10.4f\n", method, r.wall_s, r.wall_s / 1.0, r.cpu_s,
                  r.objectives->n_fsi, r.objectives->thrust);
    else
      std::printf("%-10s %10.3f %10s %10.3f %12s %10s  (%s)\n", method, r.wall_s, "-", r.cpu_s, "diverged",
                  "-", r.message.c_str());
  }
  std::printf("\nvery flexible plate (h_s* 0.56e-3), St 0.25:\n");
  const Run aitken = run(point(0.25, 0.56e-3, "aitken", "beam"));
  const Run iqn = run(point(0.25, 0.56e-3, "iqn-ils", "beam"));
  if (aitken.objectives && iqn.objectives)
    std::printf("<N_FSI> aitken %.2f, iqn-ils %.2f: ratio %.2f (target >= 2)\n", aitken.objectives->n_fsi,
                iqn.objectives->n_fsi, aitken.objectives->n_fsi / iqn.objectives->n_fsi);
  else
    std::printf("diverged: %s %s\n", aitken.message.c_str(), iqn.message.c_str());
}

void reference_table(const std::string& structure, const std::string& integrator) {
  std::printf(
      "12 reference points (Re 9000, rho* 7.8, h_a* 0.194, 4 cycles x 200 steps, %s, %s, 40 elements)\n",
      structure.c_str(), integrator.c_str());
  std::printf("%6s %9s %9s %9s %9s %9s %9s %10s %10s %9s %9s\n", "St", "h_s*", "C_T", "twist", "bending",
              "N_aitken", "N_iqn", "gamma_fsi", "gamma_T", "wall_a", "wall_i");
  for (double h_s : {4.23e-3, 1.41e-3, 0.56e-3})
    for (double St : {0.075, 0.15, 0.25, 0.4}) {
      const Run a = run(point(St, h_s, "aitken", structure, integrator));
      const Run q = run(point(St, h_s, "iqn-ils", structure, integrator));
      const Run& shown = q.objectives ? q : a;
      if (!shown.objectives) {
        std::printf("%6.3f %9.2e diverged: %s\n", St, h_s, q.message.c_str());
        continue;
      }
      const Objectives& o = *shown.objectives;
      std::printf("%6.3f %9.2e %9.4f %9.3f %9.3f %9.2f %9.2f %10.3g %10.3g %9.3f %9.3f\n", St, h_s, o.thrust,
                  o.twist_deg, o.bending_deg, a.objectives ? a.objectives->n_fsi : -1.0,
                  q.objectives ? q.objectives->n_fsi : -1.0, shown.scaling.gamma_fsi,
                  shown.scaling.gamma_thrust, a.wall_s, q.wall_s);
    }
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  if (argc > 1 && std::strcmp(argv[1], "--reference") == 0)
    reference_table(argc > 2 ? argv[2] : "beam", argc > 3 ? argv[3] : "newmark");
  else
    bench();
  MPI_Finalize();
  return 0;
}

// The flapping wing (cases/flapping_wing) at the resolution of campaigns/zimmerman-hover.json (12 x 24
// panels, 9 x 17 shell nodes, 4 cycles of 40 steps, a wake of 1 cycle and 1 more fading out): one point's
// wall and CPU time on one core and the split of a step; <C_T>'s convergence in lattice size, steps per cycle
// and wake length; and the study's twelve points (Table 5 and the two test points); the linear and the
// co-rotational shell side by side on the study's flexible points. Not a ctest test: run by hand in a Release
// build,
//   flapping_wing_bench timing | convergence | study | shells
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "solver/cases/flapping_wing.hpp"
#include "solver/io/point_file.hpp"

namespace {

using fsidoe::cases::FlappingWing;
using fsidoe::cases::UvlmFluid;

// The shipped campaign's solver block with the point's parameters.
nlohmann::json campaign_point(double Pi1, double rho_star) {
  std::ifstream in(std::string(FSIDOE_SOURCE_DIR) + "/campaigns/zimmerman-hover.json");
  const nlohmann::json campaign = nlohmann::json::parse(in);
  nlohmann::json point = {{"campaign", campaign["name"]}, {"point", "bench"}, {"case", campaign["case"]}};
  for (const char* part : {"fluid", "structure", "coupling", "time"}) point[part] = campaign["solver"][part];
  point["parameters"] = campaign["fixed"];
  point["parameters"]["Pi1"] = Pi1;
  point["parameters"]["rho_star"] = rho_star;
  return point;
}

struct Run {
  fsidoe::cases::Objectives objectives;
  double wall_s = 0, cpu_s = 0;
  int steps = 0;
  fsidoe::cases::WingTimings wing;
  fsidoe::fluid::uvlm::UvlmTimings fluid;
  std::vector<double> f_hz;
};

Run run(const nlohmann::json& point) {
  const fsidoe::io::PointSpec spec = fsidoe::io::parse_point(point);
  const auto& u = spec.fluid.uvlm3d;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu = std::clock();
  FlappingWing wing(spec, std::make_unique<UvlmFluid>(u.chord_panels + 1, u.span_panels + 1, u.options,
                                                      spec.scaling.AR, MPI_COMM_SELF));
  while (!wing.finished()) wing.advance();
  Run r;
  r.objectives = wing.objectives();
  r.f_hz = wing.result_blocks()["modal"]["f_hz"].get<std::vector<double>>();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.cpu_s = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
  r.steps = wing.steps();
  r.wing = wing.timings();
  r.fluid = wing.fluid().uvlm().timings();
  return r;
}

void timing() {
  const Run r = run(campaign_point(586, 306));
  const double per = 1e3 / r.steps;
  const double coupling = r.wing.steps - r.wing.fluid_solve - r.wing.shell_solve - r.fluid.wake_convection;
  std::printf(
      "test point (Pi1 586, rho* 306), 12 x 24 panels, 9 x 17 nodes, %d steps: %.2f s wall, %.2f s CPU "
      "(<N_FSI> %.2f)\n per step %.2f ms: wake Biot-Savart at the surface %.2f, bound solve %.2f, wake "
      "convection %.2f, shell %.2f, coupling and transfers %.2f\n",
      r.steps, r.wall_s, r.cpu_s, r.objectives.n_fsi, per * r.wing.steps, per * r.fluid.wake_biot_savart,
      per * r.fluid.bound_solve, per * r.fluid.wake_convection, per * r.wing.shell_solve, per * coupling);
}

// A flexible point of the study's design (Table 5: Pi1 3.16e2, rho* 3.16e1), where the wing deforms. In hover
// the wake stays by the wing and a cycle's <C_T> scatters by 2-3 % about its mean: each variant runs 10
// cycles and gives the mean over cycles 3-10 ("long"), so that the discretization's effect shows above that
// scatter; "4 cycles" is the campaign's own figure (the mean over cycles 3-4), beside it.
void convergence() {
  const double Pi1 = 316, rho_star = 31.6;
  auto long_run = [&](nlohmann::json p) {
    p["time"]["cycles"] = 10;
    p["time"]["average_last_cycles"] = 8;
    return run(p);
  };
  auto both = [&](const std::string& what, const nlohmann::json& p) {
    const Run campaign = run(p), longer = long_run(p);
    std::printf(
        "  %-22s long <C_T> %.5e  bending %6.3f  twist %6.3f | 4 cycles <C_T> %.5e | %6.2f s CPU (4 "
        "cycles)\n",
        what.c_str(), longer.objectives.thrust, longer.objectives.bending_deg, longer.objectives.twist_deg,
        campaign.objectives.thrust, campaign.cpu_s);
  };
  std::printf("Pi1 %g, rho* %g; the campaign's resolution but for the varied part\n lattice:\n", Pi1,
              rho_star);
  for (const auto& [nc, ns] :
       {std::pair{4, 8}, std::pair{6, 12}, std::pair{8, 16}, std::pair{12, 24}, std::pair{16, 32}}) {
    nlohmann::json p = campaign_point(Pi1, rho_star);
    p["fluid"]["lattice"] = {{"chord", nc}, {"span", ns}};
    both(std::to_string(nc) + " x " + std::to_string(ns), p);
  }
  std::printf(" steps per cycle:\n");
  for (const int n : {20, 40, 80}) {
    nlohmann::json p = campaign_point(Pi1, rho_star);
    p["time"]["steps_per_cycle"] = n;
    both(std::to_string(n), p);
  }
  std::printf(
      " wake kept at full strength, in cycles (then one more fading out; 'abrupt': dropped at once):\n");
  for (const auto& [w, fade] : {std::pair{1, 0}, std::pair{1, 1}, std::pair{2, 1}, std::pair{3, 1}}) {
    nlohmann::json p = campaign_point(Pi1, rho_star);
    p["fluid"]["wake"] = {{"cycles", w}, {"fade_cycles", fade}};
    both(std::to_string(w) + (fade == 0 ? " abrupt" : " + 1 fading"), p);
  }
  std::printf(" shell mesh:\n");
  for (const auto& [nc, ns] : {std::pair{5, 9}, std::pair{9, 17}, std::pair{17, 33}}) {
    nlohmann::json p = campaign_point(Pi1, rho_star);
    p["structure"]["mesh"] = {{"chord", nc}, {"span", ns}};
    both(std::to_string(nc) + " x " + std::to_string(ns), p);
  }
}

void study() {
  const std::vector<std::pair<double, double>> points = {
      {1.04e2, 1e1}, {1.04e5, 1e1},    {1.04e5, 1e4}, {1e3, 1e3},       {3.29e3, 3.16e2}, {1.04e5, 3.16e2},
      {3.29e3, 1e1}, {4.38e4, 2.19e3}, {1e4, 1e2},    {3.16e2, 3.16e1}, {5.86e2, 3.06e2}, {3.78e3, 5.72e1}};
  std::printf("%9s %9s %8s %8s %8s %8s %10s %8s %8s %7s %7s\n", "Pi1", "rho*", "f1 Hz", "f2 Hz", "f3 Hz",
              "f4 Hz", "<C_T>", "bend deg", "twist", "<N_FSI>", "CPU s");
  for (const auto& [Pi1, rho_star] : points) {
    const Run r = run(campaign_point(Pi1, rho_star));
    std::printf("%9.3g %9.3g %8.1f %8.1f %8.1f %8.1f %10.3e %8.3f %8.3f %7.2f %7.2f\n", Pi1, rho_star,
                r.f_hz[0], r.f_hz[1], r.f_hz[2], r.f_hz[3], r.objectives.thrust, r.objectives.bending_deg,
                r.objectives.twist_deg, r.objectives.n_fsi, r.cpu_s);
  }
}

// Where the linear rotating-frame shell and the co-rotational one differ: the study's flexible points
// (those that bend by degrees), each with both shells, and the relative differences (co-rotational over
// linear, minus 1).
void shells() {
  const std::vector<std::pair<double, double>> points = {
      {1.04e2, 1e1}, {1e3, 1e3}, {3.16e2, 3.16e1}, {5.86e2, 3.06e2}};
  std::printf("%8s %8s %-18s %10s %9s %9s %7s %7s %7s\n", "Pi1", "rho*", "shell", "<C_T>", "bend deg",
              "twist", "<N_FSI>", "wall s", "CPU s");
  for (const auto& [Pi1, rho_star] : points) {
    nlohmann::json point = campaign_point(Pi1, rho_star);
    point["structure"]["model"] = "shell";
    const Run linear = run(point);
    point["structure"]["model"] = "corotational_shell";
    const Run corotational = run(point);
    for (const auto& [name, r] :
         {std::pair{"shell", &linear}, std::pair{"corotational_shell", &corotational}})
      std::printf("%8.3g %8.3g %-18s %10.3e %9.3f %9.3f %7.2f %7.2f %7.2f\n", Pi1, rho_star, name,
                  r->objectives.thrust, r->objectives.bending_deg, r->objectives.twist_deg,
                  r->objectives.n_fsi, r->wall_s, r->cpu_s);
    const auto relative = [](double a, double b) { return 100 * (a / b - 1); };
    const fsidoe::cases::Objectives &c = corotational.objectives, &l = linear.objectives;
    std::printf("%8s %8s %-18s %+9.1f%% %+8.1f%% %+8.1f%% %+6.1f%% %+6.0f%% %+6.0f%%\n", "", "", "difference",
                relative(c.thrust, l.thrust), relative(c.bending_deg, l.bending_deg),
                relative(c.twist_deg, l.twist_deg), relative(c.n_fsi, l.n_fsi),
                relative(corotational.wall_s, linear.wall_s), relative(corotational.cpu_s, linear.cpu_s));
  }
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // line by line into a file, too
  const std::string mode = argc > 1 ? argv[1] : "timing";
  int code = 0;
  if (mode == "timing") {
    timing();
  } else if (mode == "convergence") {
    convergence();
  } else if (mode == "study") {
    study();
  } else if (mode == "shells") {
    shells();
  } else {
    std::fprintf(stderr, "usage: flapping_wing_bench timing|convergence|study|shells\n");
    code = 2;
  }
  MPI_Finalize();
  return code;
}

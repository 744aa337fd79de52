// Surrogate speed and accuracy against bounds and against scikit-learn (issue 4):
// (a) 8 members + PRESS + WAS on 10 points in 2D: <= 50 ms and >= 20x faster than scikit-learn's trio
//     (GPR with restarts, SVR, quadratic least squares, each with brute-force leave-one-out);
// (b) the same on 200 points in 4D: <= 3 s;  (c) WAS prediction >= 2e5 points/s on one core;
// and KRG's leave-one-out error beside scikit-learn GPR's on the same data (ours should be no worse), at
// the fitted hyperparameters and refitting them on every fold; and its time beside GPR's three ways: our
// closed form against GPR refitting in every fold, and like with like (both at fixed hyperparameters, both
// refitting in every fold).
// Every figure is printed as a ratio; >= 1 meets the target.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "surrogates/batch_kernels.hpp"
#include "surrogates/ensemble.hpp"
#include "tests/unit/surrogates/test_data.hpp"

namespace fs = fsidoe::surrogates;
namespace ft = fsidoe::surrogates::testing;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class F>
double median_seconds(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(seconds_since(t0));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Runs the scikit-learn peer on unit-cube data; nothing if python3-sklearn is missing.
std::optional<nlohmann::json> sklearn_peer(const Eigen::MatrixXd& U, const Eigen::VectorXd& y,
                                           const std::string& tag) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("fsidoe_bench_" + tag + ".csv");
  {
    std::ofstream out(file);
    for (Eigen::Index k = 0; k < U.cols(); ++k) out << "x" << k << ",";
    out << "y\n" << std::setprecision(17);
    for (Eigen::Index i = 0; i < U.rows(); ++i) {
      for (Eigen::Index k = 0; k < U.cols(); ++k) out << U(i, k) << ",";
      out << y[i] << "\n";
    }
  }
  // One core for the peer too (BLAS threads off).
  const std::string cmd = "OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 /usr/bin/python3 " +
                          std::string(SKLEARN_PEER) + " " + file.string() + " 3 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return std::nullopt;
  std::string text;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) text += buffer;
  const int status = pclose(pipe);
  std::filesystem::remove(file);
  if (status != 0 || text.empty()) return std::nullopt;
  return nlohmann::json::parse(text);
}

// RMS leave-one-out of KRG refitted (theta included) without each point in turn, over std(y).
double refit_loo(const Eigen::MatrixXd& U, const Eigen::VectorXd& y, const fs::UnitBox& box) {
  const Eigen::Index n = U.rows();
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::MatrixXd Ui(n - 1, U.cols());
    Eigen::VectorXd yi(n - 1);
    Ui << U.topRows(i), U.bottomRows(n - 1 - i);
    yi << y.head(i), y.tail(n - 1 - i);
    fs::Kriging krg;
    krg.fit(Ui, yi, box);
    sum += std::pow(y[i] - krg(U.row(i).transpose()), 2);
  }
  return std::sqrt(sum / static_cast<double>(n)) / std::sqrt((y.array() - y.mean()).square().mean());
}

fs::UnitBox unit_box(Eigen::Index d) {
  return fs::UnitBox(Eigen::VectorXd::Zero(d), Eigen::VectorXd::Ones(d));
}

// The reference campaign's design: face-centred central composite (9 points) plus one fill point.
Eigen::MatrixXd fccd_plus_one() {
  Eigen::MatrixXd U(10, 2);
  U << 0, 0, 0.5, 0, 1, 0, 0, 0.5, 0.5, 0.5, 1, 0.5, 0, 1, 0.5, 1, 1, 1, 0.25, 0.75;
  return U;
}

void ratio_line(const std::string& what, double ratio, const std::string& detail) {
  std::cout << "  " << std::left << std::setw(58) << what << std::right << std::setw(9)
            << std::setprecision(3) << ratio << "  " << (ratio >= 1.0 ? "ok  " : "MISS") << "  " << detail
            << "\n";
}

std::string fmt(double v, const char* unit) {
  std::ostringstream s;
  s << std::setprecision(4) << v << " " << unit;
  return s.str();
}

}  // namespace

int main() {
  std::cout << "surrogates bench (ratios: >= 1 meets the target)\n";
  fs::EnsembleOptions no_own_press;
  no_own_press.ensemble_press_max_points = 0;

  // (a) 10 points in 2D, Branin over its box.
  const Eigen::MatrixXd Ua = fccd_plus_one();
  const Eigen::VectorXd ya = ft::branin_values(ft::branin_inputs(Ua));
  fs::Ensemble ea;
  const double ta = median_seconds(21, [&] { ea = fs::Ensemble::fit(Ua, ya, unit_box(2), no_own_press); });
  const double ta_own = median_seconds(5, [&] { fs::Ensemble::fit(Ua, ya, unit_box(2)); });
  ratio_line("(a) 10 pts 2D, 8 members + PRESS + WAS: 50 ms / ours", 0.05 / ta, fmt(ta * 1e3, "ms"));
  std::cout << "      with the ensemble's own PRESS (10 refits of everything): " << fmt(ta_own * 1e3, "ms")
            << "\n";
  const std::optional<nlohmann::json> peer_a = sklearn_peer(Ua, ya, "a");
  if (peer_a) {
    const double tp = peer_a->at("seconds").get<double>();
    ratio_line("(a) scikit-learn trio / ours, divided by 20", tp / ta / 20.0,
               "trio " + fmt(tp * 1e3, "ms") + ", speed-up " + fmt(tp / ta, "x"));
  } else {
    std::cout << "  (a) scikit-learn peer unavailable (apt-get install python3-sklearn)\n";
  }

  // (b) 200 points in 4D.
  const Eigen::MatrixXd Ub = ft::maximin_design(200, 4, 7, 20);
  const Eigen::VectorXd yb = ft::smooth_values(Ub);
  fs::Ensemble eb;
  const double tb = median_seconds(3, [&] { eb = fs::Ensemble::fit(Ub, yb, unit_box(4)); });
  ratio_line("(b) 200 pts 4D, 8 members + PRESS + WAS: 3 s / ours", 3.0 / tb, fmt(tb, "s"));
  std::cout << "      per member (s):";
  for (const std::string& name : fs::all_member_names()) {
    fs::EnsembleOptions one = no_own_press;
    one.members = {name};
    std::cout << " " << name << " " << std::setprecision(3)
              << median_seconds(1, [&] { fs::Ensemble::fit(Ub, yb, unit_box(4), one); });
  }
  std::cout << "\n";

  // (c) WAS prediction throughput, one core, batches of 100 000 points.
  {
    // One kernel sum over 200 centres in 4D (KRG's on the 200-point model) on each instruction set.
    const Eigen::MatrixXd P = ft::uniform_points(20000, 4, 3), V = ft::uniform_points(200, 4, 4);
    const fs::detail::WeightedKernel gaussian{fs::KernelType::gaussian, Eigen::VectorXd::Constant(4, 0.4)};
    const Eigen::VectorXd c = Eigen::VectorXd::Ones(200);
    const auto ns_per_value = [&](fs::detail::Isa isa) {
      return median_seconds(3, [&] { fs::detail::kernel_sum(gaussian, P, V, c, isa); }) / 4e6 * 1e9;
    };
    std::cout << "      Gaussian kernel sums, ns per kernel value: x86-64 baseline "
              << fmt(ns_per_value(fs::detail::Isa::baseline), "");
    if (fs::detail::best_isa() == fs::detail::Isa::avx2)
      std::cout << ", AVX2 + FMA (picked at run time here) " << fmt(ns_per_value(fs::detail::Isa::avx2), "");
    std::cout << "\n";
  }
  for (const auto& [label, e, d] : {std::tuple<const char*, const fs::Ensemble&, int>{"10-pt 2D", ea, 2},
                                    std::tuple<const char*, const fs::Ensemble&, int>{"200-pt 4D", eb, 4}}) {
    const Eigen::MatrixXd P = ft::uniform_points(100000, d, 11);
    const double tc = median_seconds(5, [&] { e.predict(P); });
    ratio_line(std::string("(c) WAS predict, ") + label + " model: ours / 2e5 pts/s", 1e5 / tc / 2e5,
               fmt(1e5 / tc, "pts/s"));
    std::cout << "      per member (ms per 1e5 points):";
    for (std::size_t m = 0; m < e.size(); ++m)
      std::cout << " " << e.member(m).name() << " " << std::setprecision(3)
                << median_seconds(3, [&] { e.member(m).predict(P); }) * 1e3;
    std::cout << "\n";
  }

  // KRG leave-one-out beside scikit-learn GPR's, both standardized (RMS / std(y)), like with like: at the
  // hyperparameters fitted on all points (ours in closed form, GPR refitted with its kernel held), and
  // refitting the hyperparameters on every fold (both brute force). GPR has no trend; ours is linear.
  const Eigen::MatrixXd Ub30 = ft::maximin_design(30, 2, 2024);
  const Eigen::VectorXd yb30 = ft::branin_values(ft::branin_inputs(Ub30));
  const std::optional<nlohmann::json> peer_b30 = sklearn_peer(Ub30, yb30, "branin30");
  std::cout << "  KRG leave-one-out (RMS / std y) beside scikit-learn GPR's, ratio GPR / ours:\n";
  // What the timings below need of each data set.
  struct Timing {
    const char* label;
    const Eigen::MatrixXd& U;
    const Eigen::VectorXd& y;
    const nlohmann::json& peer;
    Eigen::VectorXd theta;
    double nugget;
  };
  std::vector<Timing> timings;
  for (const auto& [label, U, y, peer] :
       {std::tuple<const char*, const Eigen::MatrixXd&, const Eigen::VectorXd&,
                   const std::optional<nlohmann::json>&>{"10 pts 2D", Ua, ya, peer_a},
        std::tuple<const char*, const Eigen::MatrixXd&, const Eigen::VectorXd&,
                   const std::optional<nlohmann::json>&>{"Branin 30 pts", Ub30, yb30, peer_b30}}) {
    if (!peer) continue;
    const fs::UnitBox box = unit_box(U.cols());
    fs::Kriging krg;
    krg.fit(U, y, box);
    fs::KrigingOptions profile_options;
    profile_options.likelihood = fs::KrigingLikelihood::profile;
    fs::Kriging profile(profile_options);
    profile.fit(U, y, box);
    const double fixed = krg.standardized_press(),
                 gpr_fixed = peer->at("gpr_fixed_kernel_press").get<double>();
    ratio_line(std::string("  ") + label + ", at the fitted hyperparameters", gpr_fixed / fixed,
               "ours " + fmt(fixed, "") + ", GPR " + fmt(gpr_fixed, ""));
    const double refit = refit_loo(U, y, box), gpr_refit = peer->at("press").at("GPR").get<double>();
    ratio_line(std::string("  ") + label + ", refitting them on every fold", gpr_refit / refit,
               "ours " + fmt(refit, "") + ", GPR " + fmt(gpr_refit, ""));
    std::cout << "      theta: ours (REML) " << krg.theta().transpose() << ", nugget " << krg.nugget()
              << "; GPR " << peer->at("gpr_theta").dump() << "; profile likelihood: theta "
              << profile.theta().transpose() << ", LOO " << fmt(profile.standardized_press(), "") << "\n";
    timings.push_back({label, U, y, *peer, krg.theta(), krg.nugget()});
  }
  // The same leave-one-out timed three ways, KRG against GPR alone (not the trio): our closed form after
  // the likelihood fit against GPR refitting its kernel in every fold (what (a) sets side by side), then
  // like with like: both at hyperparameters held fixed (ours in closed form, GPR's n fits with its fitted
  // kernel), and both refitting the hyperparameters in every fold (a fit on all points and n refits each).
  std::cout << "  KRG leave-one-out timed beside scikit-learn GPR's, ratio GPR / ours (>= 1: ours faster):\n";
  for (const auto& t : timings) {
    const fs::UnitBox box = unit_box(t.U.cols());
    fs::KrigingOptions held;
    held.theta = t.theta;
    held.nugget = t.nugget;
    const double ours_fit = median_seconds(21, [&] { fs::Kriging().fit(t.U, t.y, box); });
    const double ours_fixed = median_seconds(21, [&] { fs::Kriging(held).fit(t.U, t.y, box); });
    const double ours_refit = median_seconds(3, [&] {
      fs::Kriging().fit(t.U, t.y, box);
      refit_loo(t.U, t.y, box);
    });
    const double gpr_refit = t.peer.at("gpr_refit_seconds").get<double>(),
                 gpr_fixed = t.peer.at("gpr_fixed_seconds").get<double>();
    ratio_line(std::string("  ") + t.label + ": GPR refit per fold / KRG closed form", gpr_refit / ours_fit,
               "GPR " + fmt(gpr_refit * 1e3, "ms") + ", KRG fit + closed form " + fmt(ours_fit * 1e3, "ms"));
    ratio_line(std::string("  ") + t.label + ": both at fixed hyperparameters", gpr_fixed / ours_fixed,
               "GPR " + fmt(gpr_fixed * 1e3, "ms") + ", KRG closed form " + fmt(ours_fixed * 1e3, "ms"));
    ratio_line(std::string("  ") + t.label + ": both refitting them in every fold", gpr_refit / ours_refit,
               "GPR " + fmt(gpr_refit * 1e3, "ms") + ", KRG " + fmt(ours_refit * 1e3, "ms"));
    // How much of the fixed-hyperparameter gap is the closed form: our own n refits at the held theta.
    fs::KrigingOptions held_brute = held;
    held_brute.loo = fs::LooMethod::brute_force;
    const double ours_brute = median_seconds(21, [&] { fs::Kriging(held_brute).fit(t.U, t.y, box); });
    std::cout << "      KRG at the same hyperparameters by n refits instead of the closed form: "
              << fmt(ours_brute * 1e3, "ms") << " (GPR / that " << std::setprecision(3)
              << gpr_fixed / ours_brute << ")\n";
  }
  if (peer_a)
    std::cout << "  scikit-learn LOO on (a): SVR " << peer_a->at("press").at("SVR") << ", quadratic "
              << peer_a->at("press").at("PRS") << "; ours: SVR5 " << ea.member(6).standardized_press()
              << ", PRS " << ea.member(0).standardized_press() << "\n";
  return 0;
}

#include "solver/nondim/nondim.hpp"

#include <algorithm>
#include <cmath>

namespace fsidoe::nondim {
namespace {

constexpr double kPi = 3.14159265358979323846;

const std::vector<ParameterGroup>& plunging_airfoil_groups() {
  static const std::vector<ParameterGroup> groups = {
      {{"Re"}}, {{"rho_star"}}, {{"h_s_star"}}, {{"h_a_star"}}, {{"St", "k"}}, {{"Pi1", "E_star"}}, {{"nu"}}};
  return groups;
}

// The single given member of `group`; throws if none or several are given.
std::pair<std::string, double> pick(const ParameterValues& given, const ParameterGroup& group) {
  std::vector<std::string> present;
  for (const auto& name : group.names)
    if (given.count(name)) present.push_back(name);
  auto alternatives = [&] {
    std::string s;
    for (const auto& name : group.names) s += (s.empty() ? "" : " or ") + name;
    return s;
  };
  if (present.empty()) throw ParameterError(group.names.front(), "missing (give " + alternatives() + ")");
  if (present.size() > 1)
    throw ParameterError(present[1],
                         "given together with " + present[0] + " (give only one of " + alternatives() + ")");
  return {present.front(), given.at(present.front())};
}

double positive(const std::string& name, double value) {
  if (!std::isfinite(value) || value <= 0) throw ParameterError(name, "must be a finite number > 0");
  return value;
}

}  // namespace

std::vector<std::string> known_cases() { return {"plunging_airfoil"}; }

std::vector<ParameterGroup> case_parameters(const std::string& case_name) {
  if (case_name == "plunging_airfoil") return plunging_airfoil_groups();
  throw ParameterError("case", "unknown case \"" + case_name + "\" (known: plunging_airfoil)");
}

bool is_case_parameter(const std::string& case_name, const std::string& name) {
  for (const auto& group : case_parameters(case_name))
    if (std::find(group.names.begin(), group.names.end(), name) != group.names.end()) return true;
  return false;
}

Scaling plunging_airfoil(const ParameterValues& given, const PlungingAirfoilGeometry& geometry) {
  for (const auto& [name, value] : given) {
    if (!is_case_parameter("plunging_airfoil", name))
      throw ParameterError(name, "not a parameter of case plunging_airfoil");
  }
  const auto& groups = plunging_airfoil_groups();
  Scaling s;
  s.Re = positive("Re", pick(given, groups[0]).second);
  s.rho_star = positive("rho_star", pick(given, groups[1]).second);
  s.h_s_star = positive("h_s_star", pick(given, groups[2]).second);
  s.h_a_star = positive("h_a_star", pick(given, groups[3]).second);
  const auto [frequency_name, frequency] = pick(given, groups[4]);
  positive(frequency_name, frequency);
  // St = f h_a / U and k = π f c / U, hence k = π St / h_a*.
  s.St = frequency_name == "St" ? frequency : frequency * s.h_a_star / kPi;
  s.k = frequency_name == "k" ? frequency : kPi * frequency / s.h_a_star;
  const auto [nu_name, nu] = pick(given, groups[6]);
  if (!std::isfinite(nu) || nu < 0 || nu >= 0.5) throw ParameterError(nu_name, "must be in [0, 0.5)");
  s.nu = nu;
  const double plate_factor = 12.0 * (1.0 - s.nu * s.nu);
  const auto [stiffness_name, stiffness] = pick(given, groups[5]);
  positive(stiffness_name, stiffness);
  if (stiffness_name == "Pi1") {
    s.Pi1 = stiffness;
    s.E_star = s.Pi1 * plate_factor / std::pow(s.h_s_star, 3);
  } else {
    s.E_star = stiffness;
    s.Pi1 = s.E_star * std::pow(s.h_s_star, 3) / plate_factor;
  }
  s.Pi0 = s.rho_star * s.h_s_star * std::pow(s.k / kPi, 2);
  // (2π f_n)² = (k₁L)⁴ D / (m L⁴); in units of ρ_f, U, c: D = Π1, m = ρ* h_s*, 2π f = 2k.
  const double L = geometry.elastic_length();
  const double omega_n =
      std::pow(kCantileverFirstRoot, 2) / (L * L) * std::sqrt(s.Pi1 / (s.rho_star * s.h_s_star));
  s.f_n_over_f = omega_n / (2.0 * s.k);
  const double St_k = s.St * s.k;
  s.gamma_fsi = (St_k / s.Pi0) * (St_k / s.Pi1);
  s.gamma_thrust = St_k / (s.Pi0 * (s.f_n_over_f * s.f_n_over_f - 1.0));
  // N_ei = ρ_f h_s h_a f² c³ / (E h_s³) = h_a* (f c / U)² / (E* h_s*²), with f c / U = k / π.
  s.N_ei = s.h_a_star * std::pow(s.k / kPi, 2) / (s.E_star * s.h_s_star * s.h_s_star);
  return s;
}

Scaling compute(const std::string& case_name, const ParameterValues& given) {
  if (case_name == "plunging_airfoil") return plunging_airfoil(given);
  throw ParameterError("case", "unknown case \"" + case_name + "\" (known: plunging_airfoil)");
}

std::map<std::string, double> to_map(const Scaling& s) {
  return {{"Re", s.Re},
          {"St", s.St},
          {"k", s.k},
          {"rho_star", s.rho_star},
          {"h_s_star", s.h_s_star},
          {"h_a_star", s.h_a_star},
          {"nu", s.nu},
          {"E_star", s.E_star},
          {"Pi0", s.Pi0},
          {"Pi1", s.Pi1},
          {"f_n_over_f", s.f_n_over_f},
          {"gamma_fsi", s.gamma_fsi},
          {"gamma_thrust", s.gamma_thrust},
          {"N_ei", s.N_ei}};
}

std::optional<double> apriori_thrust(const Scaling& s) {
  if (s.gamma_thrust <= 0) return std::nullopt;
  return std::pow(10.0, 2.26) * s.Pi1 * s.St * std::pow(s.gamma_thrust, 1.28);
}

}  // namespace fsidoe::nondim

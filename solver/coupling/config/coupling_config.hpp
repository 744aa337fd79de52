// The "coupling" block of a point file, and the accelerator and convergence measure it selects.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "solver/coupling/acceleration.hpp"
#include "solver/coupling/convergence.hpp"

namespace fsidoe::coupling {

struct CouplingConfig {
  enum class Method { constant, aitken, iqn_ils };
  enum class Convergence { absolute, relative };

  Method method = Method::aitken;
  double omega0 =
      0.05;  // constant: the factor; Aitken: the cap of a step's first ω; IQN-ILS: first iteration
  double tolerance = 1e-6;
  int max_iterations = 200;
  Convergence convergence = Convergence::absolute;
  int reuse = 8;  // IQN-ILS: time steps whose differences are reused
  double filter_limit = 1e-3;
  bool fail_on_max_iterations = true;  // false: accept the last iterate and go on
};

std::string method_name(CouplingConfig::Method method);

// Parses and validates; throws io::ConfigError naming the JSON path (`path` is the block's own).
CouplingConfig parse_coupling_config(const nlohmann::json& block, const std::string& path = "/coupling");

std::unique_ptr<Acceleration> make_acceleration(const CouplingConfig& config);
std::unique_ptr<ConvergenceMeasure> make_convergence(const CouplingConfig& config);

}  // namespace fsidoe::coupling

#include "solver/coupling/config/coupling_config.hpp"

#include "solver/coupling/aitken.hpp"
#include "solver/coupling/constant_relaxation.hpp"
#include "solver/coupling/iqn_ils.hpp"
#include "solver/io/json_reader.hpp"

namespace fsidoe::coupling {

std::string method_name(CouplingConfig::Method method) {
  switch (method) {
    case CouplingConfig::Method::constant:
      return "constant";
    case CouplingConfig::Method::aitken:
      return "aitken";
    case CouplingConfig::Method::iqn_ils:
      return "iqn-ils";
  }
  return "";
}

CouplingConfig parse_coupling_config(const nlohmann::json& block, const std::string& path) {
  io::JsonObjectReader reader(block, path);
  CouplingConfig c;
  const std::string method = reader.choice("method", "aitken", {"constant", "aitken", "iqn-ils"});
  c.method = method == "constant" ? CouplingConfig::Method::constant
             : method == "aitken" ? CouplingConfig::Method::aitken
                                  : CouplingConfig::Method::iqn_ils;
  c.omega0 = reader.number(
      "omega0", c.omega0, [](double v) { return v > 0 && v <= 1; }, "a number in (0, 1]");
  c.tolerance = reader.number(
      "tolerance", c.tolerance, [](double v) { return v > 0; }, "a number > 0");
  c.max_iterations = reader.integer("max_iterations", c.max_iterations, 1, 100000);
  c.convergence = reader.choice("convergence", "absolute", {"absolute", "relative"}) == "absolute"
                      ? CouplingConfig::Convergence::absolute
                      : CouplingConfig::Convergence::relative;
  c.reuse = reader.integer("reuse", c.reuse, 0, 100);
  c.filter_limit = reader.number(
      "filter_limit", c.filter_limit, [](double v) { return v > 0 && v < 1; }, "a number in (0, 1)");
  c.fail_on_max_iterations = reader.choice("on_max_iterations", "fail", {"fail", "continue"}) == "fail";
  reader.reject_unknown_keys();
  return c;
}

std::unique_ptr<Acceleration> make_acceleration(const CouplingConfig& config) {
  switch (config.method) {
    case CouplingConfig::Method::constant:
      return std::make_unique<ConstantRelaxation>(config.omega0);
    case CouplingConfig::Method::aitken:
      return std::make_unique<Aitken>(config.omega0);
    case CouplingConfig::Method::iqn_ils:
      return std::make_unique<IqnIls>(config.omega0, config.reuse, config.filter_limit);
  }
  return nullptr;
}

std::unique_ptr<ConvergenceMeasure> make_convergence(const CouplingConfig& config) {
  if (config.convergence == CouplingConfig::Convergence::absolute)
    return std::make_unique<AbsoluteConvergence>(config.tolerance);
  return std::make_unique<RelativeConvergence>(config.tolerance);
}

}  // namespace fsidoe::coupling

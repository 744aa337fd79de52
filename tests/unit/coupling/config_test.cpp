// The "coupling" block: defaults, and every error names its JSON path.
#include <gtest/gtest.h>

#include "solver/coupling/config/coupling_config.hpp"
#include "solver/io/json_reader.hpp"

namespace fsidoe::coupling {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_coupling_config(nlohmann::json::parse(text));
  } catch (const io::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CouplingConfig, DefaultsWhenEveryKeyIsOmitted) {
  const CouplingConfig c = parse_coupling_config(nlohmann::json::object());
  EXPECT_EQ(c.method, CouplingConfig::Method::aitken);
  EXPECT_EQ(c.omega0, 0.05);
  EXPECT_EQ(c.tolerance, 1e-6);
  EXPECT_EQ(c.max_iterations, 200);
  EXPECT_EQ(c.convergence, CouplingConfig::Convergence::absolute);
  EXPECT_EQ(c.reuse, 8);
  EXPECT_TRUE(c.fail_on_max_iterations);
}

TEST(CouplingConfig, ReadsEveryKey) {
  const CouplingConfig c = parse_coupling_config(nlohmann::json::parse(
      R"({"method": "iqn-ils", "omega0": 0.1, "tolerance": 1e-8, "max_iterations": 50, "convergence": "relative",
          "reuse": 4, "filter_limit": 1e-2, "on_max_iterations": "continue"})"));
  EXPECT_EQ(c.method, CouplingConfig::Method::iqn_ils);
  EXPECT_EQ(c.omega0, 0.1);
  EXPECT_EQ(c.tolerance, 1e-8);
  EXPECT_EQ(c.max_iterations, 50);
  EXPECT_EQ(c.convergence, CouplingConfig::Convergence::relative);
  EXPECT_EQ(c.reuse, 4);
  EXPECT_EQ(c.filter_limit, 1e-2);
  EXPECT_FALSE(c.fail_on_max_iterations);
  EXPECT_EQ(make_acceleration(c)->name(), "iqn-ils");
}

TEST(CouplingConfig, ErrorsNameThePath) {
  EXPECT_EQ(error_of(R"({"omega0": 1.5})"), "/coupling/omega0: expected a number in (0, 1]");
  EXPECT_EQ(error_of(R"({"omega0": "0.5"})"), "/coupling/omega0: expected a number in (0, 1]");
  EXPECT_EQ(error_of(R"({"method": "newton"})"),
            "/coupling/method: expected one of \"constant\", \"aitken\", \"iqn-ils\"");
  EXPECT_EQ(error_of(R"({"max_iterations": 2.5})"),
            "/coupling/max_iterations: expected an integer in [1, 100000]");
  EXPECT_EQ(error_of(R"({"tolerance": -1})"), "/coupling/tolerance: expected a number > 0");
  EXPECT_EQ(error_of(R"({"on_max_iterations": true})"),
            "/coupling/on_max_iterations: expected one of \"fail\", \"continue\"");
  EXPECT_EQ(error_of(R"({"relaxation": 0.5})"), "/coupling/relaxation: unknown key");
  EXPECT_EQ(error_of(R"([1, 2])"), "/coupling: expected an object");
}

}  // namespace
}  // namespace fsidoe::coupling

namespace fsidoe::coupling {
namespace {

TEST(Convergence, AbsoluteAndRelativeMeasures) {
  const Eigen::Vector2d x(100.0, 0.0), x_tilde(100.0, 1e-5);
  EXPECT_FALSE(AbsoluteConvergence(1e-6).converged(x, x_tilde));
  EXPECT_TRUE(AbsoluteConvergence(1e-4).converged(x, x_tilde));
  EXPECT_TRUE(RelativeConvergence(1e-6).converged(x, x_tilde));  // 1e-5 < 1e-6 · 100
  EXPECT_FALSE(RelativeConvergence(1e-8).converged(x, x_tilde));
  CouplingConfig relative;
  relative.convergence = CouplingConfig::Convergence::relative;
  relative.tolerance = 1e-6;
  EXPECT_TRUE(make_convergence(relative)->converged(x, x_tilde));
  EXPECT_FALSE(make_convergence(CouplingConfig{})->converged(x, x_tilde));
}

}  // namespace
}  // namespace fsidoe::coupling

// Point-file validation: defaults, and the exact error of every kind of mistake.
#include "io/point_file.hpp"

#include <gtest/gtest.h>

namespace fsidoe::io {
namespace {

nlohmann::json valid_point() {
  return nlohmann::json::parse(R"({
    "campaign": "plunging-airfoil", "point": "p0007", "case": "plunging_airfoil",
    "fluid": {"model": "panel2d"},
    "parameters": {"Re": 9000, "rho_star": 7.8, "h_s_star": 1.41e-3, "St": 0.25, "h_a_star": 0.194, "nu": 0.3,
                   "E_star": 2.1e10}})");
}

std::string error_of(const nlohmann::json& point) {
  try {
    parse_point(point);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

// `valid_point()` with the value at `pointer` replaced (or removed when `value` is null).
std::string error_with(const std::string& pointer, const nlohmann::json& value) {
  nlohmann::json point = valid_point();
  const nlohmann::json::json_pointer p(pointer);
  if (value.is_null())
    point[p.parent_pointer()].erase(p.back());
  else
    point[p] = value;
  return error_of(point);
}

TEST(PointFile, DefaultsAndResolvedParameters) {
  const PointSpec spec = parse_point(valid_point());
  EXPECT_EQ(spec.point, "p0007");
  EXPECT_EQ(spec.fluid.panel2d.panels, 40);
  EXPECT_EQ(spec.fluid.panel2d.Re, 9000);
  EXPECT_EQ(spec.structure.model, StructureConfig::Model::beam);
  EXPECT_EQ(spec.structure.elements, 40);
  EXPECT_EQ(spec.structure.integrator.scheme, structure::Scheme::newmark);
  EXPECT_EQ(spec.coupling.method, coupling::CouplingConfig::Method::aitken);
  EXPECT_EQ(spec.time.cycles, 4);
  EXPECT_EQ(spec.time.steps_per_cycle, 200);
  EXPECT_EQ(spec.time.average_last_cycles, 2);
  EXPECT_NEAR(spec.scaling.k, M_PI * 0.25 / 0.194, 1e-12);
  EXPECT_NEAR(spec.scaling.Pi1, 2.1e10 * std::pow(1.41e-3, 3) / (12 * (1 - 0.09)), 1e-9);
}

TEST(PointFile, TheCorotationalBeamDefaultsToGeneralizedAlpha) {
  nlohmann::json point = valid_point();
  point["structure"] = {{"model", "corotational"}};
  EXPECT_EQ(parse_point(point).structure.integrator.scheme, structure::Scheme::generalized_alpha);
  point["structure"]["integrator"] = "newmark";
  EXPECT_EQ(parse_point(point).structure.integrator.scheme, structure::Scheme::newmark);
}

TEST(PointFile, ReadsEveryBlock) {
  nlohmann::json point = valid_point();
  point["fluid"] = {{"model", "panel2d"}, {"panels", 50},           {"core_radius", 0.01},
                    {"free_wake", false}, {"skin_friction", false}, {"leading_edge_suction", false}};
  point["structure"] = {
      {"model", "corotational"}, {"elements", 12}, {"integrator", "generalized_alpha"}, {"rho_inf", 0.5}};
  point["time"] = {{"cycles", 3}, {"steps_per_cycle", 64}, {"average_last_cycles", 1}};
  point["coupling"] = {{"method", "iqn-ils"}, {"reuse", 3}};
  const PointSpec spec = parse_point(point);
  EXPECT_EQ(spec.fluid.panel2d.panels, 50);
  EXPECT_EQ(spec.fluid.panel2d.core_radius, 0.01);
  EXPECT_FALSE(spec.fluid.panel2d.free_wake);
  EXPECT_FALSE(spec.fluid.panel2d.skin_friction);
  EXPECT_FALSE(spec.fluid.panel2d.leading_edge_suction);
  EXPECT_EQ(spec.structure.model, StructureConfig::Model::corotational);
  EXPECT_EQ(spec.structure.elements, 12);
  EXPECT_EQ(spec.structure.integrator.scheme, structure::Scheme::generalized_alpha);
  EXPECT_EQ(spec.structure.integrator.rho_inf, 0.5);
  EXPECT_EQ(spec.time.cycles, 3);
  EXPECT_EQ(spec.time.steps_per_cycle, 64);
  EXPECT_EQ(spec.time.average_last_cycles, 1);
  EXPECT_EQ(spec.coupling.method, coupling::CouplingConfig::Method::iqn_ils);
  EXPECT_EQ(spec.coupling.reuse, 3);
}

TEST(PointFile, ErrorsNameTheJsonPath) {
  EXPECT_EQ(error_with("/coupling", {{"omega0", 0}}), "/coupling/omega0: expected a number in (0, 1]");
  EXPECT_EQ(error_with("/campaign", nullptr), "/campaign: missing (expected a non-empty string)");
  EXPECT_EQ(error_with("/point", 7), "/point: expected a non-empty string");
  EXPECT_EQ(error_with("/case", "flapping"), "/case: expected one of \"plunging_airfoil\"");
  EXPECT_EQ(error_with("/fluid", nullptr), "/fluid: missing (expected an object)");
  EXPECT_EQ(error_with("/fluid/model", "ns3d"), "/fluid/model: expected one of \"panel2d\"");
  EXPECT_EQ(error_with("/fluid/panels", 1), "/fluid/panels: expected an integer in [2, 10000]");
  EXPECT_EQ(error_with("/fluid/free_wake", "yes"), "/fluid/free_wake: expected true or false");
  EXPECT_EQ(error_with("/fluid/viscosity", 1), "/fluid/viscosity: unknown key");
  EXPECT_EQ(error_with("/structure", {{"model", "shell"}}),
            "/structure/model: expected one of \"beam\", \"corotational\"");
  EXPECT_EQ(error_with("/structure", {{"integrator", "euler"}}),
            "/structure/integrator: expected one of \"newmark\", \"generalized_alpha\"");
  EXPECT_EQ(error_with("/structure", {{"elements", 0}}),
            "/structure/elements: expected an integer in [1, 2000]");
  EXPECT_EQ(error_with("/structure", {{"rho_inf", 1.2}}), "/structure/rho_inf: expected a number in [0, 1]");
  EXPECT_EQ(error_with("/time", {{"cycles", 2}, {"average_last_cycles", 3}}),
            "/time/average_last_cycles: expected an integer in [1, 2]");
  EXPECT_EQ(error_with("/time", {{"steps", 3}}), "/time/steps: unknown key");
  EXPECT_EQ(error_with("/parameters/St", "0.25"), "/parameters/St: expected a number");
  EXPECT_EQ(error_with("/parameters/St", nullptr), "/parameters/St: missing (give St or k)");
  EXPECT_EQ(error_with("/parameters/k", 4.0),
            "/parameters/k: given together with St (give only one of St or k)");
  EXPECT_EQ(error_with("/parameters/Re", -1), "/parameters/Re: must be a finite number > 0");
  EXPECT_EQ(error_with("/parameters/Mach", 0.1),
            "/parameters/Mach: not a parameter of case plunging_airfoil");
  EXPECT_EQ(error_with("/extra", 1), "/extra: unknown key");
  EXPECT_EQ(error_of(nlohmann::json::array()), "/: expected an object");
}

}  // namespace
}  // namespace fsidoe::io

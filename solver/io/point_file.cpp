#include "io/point_file.hpp"

#include <fstream>
#include <sstream>

namespace fsidoe::io {
namespace {

FluidConfig parse_fluid(JsonObjectReader reader) {
  FluidConfig f;
  f.model = reader.choice("model", std::nullopt, {"panel2d"});
  fluid::Panel2dOptions& p = f.panel2d;
  p.panels = reader.integer("panels", p.panels, 2, 10000);
  p.core_radius = reader.number(
      "core_radius", p.core_radius, [](double v) { return v >= 0 && v < 1; }, "a number in [0, 1)");
  p.leading_edge_suction = reader.boolean("leading_edge_suction", p.leading_edge_suction);
  p.free_wake = reader.boolean("free_wake", p.free_wake);
  p.skin_friction = reader.boolean("skin_friction", p.skin_friction);
  reader.reject_unknown_keys();
  return f;
}

StructureConfig parse_structure(JsonObjectReader reader) {
  StructureConfig s;
  s.model = reader.choice("model", "beam", {"beam", "corotational"}) == "beam"
                ? StructureConfig::Model::beam
                : StructureConfig::Model::corotational;
  s.elements = reader.integer("elements", s.elements, 1, 2000);
  // The co-rotational beam's stiff membrane modes need numerical damping: undamped (average
  // acceleration) they ring from step to step and pollute the loads, so its default is generalized-α.
  const std::string default_scheme =
      s.model == StructureConfig::Model::beam ? "newmark" : "generalized_alpha";
  s.integrator.scheme =
      reader.choice("integrator", default_scheme, {"newmark", "generalized_alpha"}) == "newmark"
          ? structure::Scheme::newmark
          : structure::Scheme::generalized_alpha;
  s.integrator.rho_inf = reader.number(
      "rho_inf", s.integrator.rho_inf, [](double v) { return v >= 0 && v <= 1; }, "a number in [0, 1]");
  reader.reject_unknown_keys();
  return s;
}

TimeConfig parse_time(JsonObjectReader reader) {
  TimeConfig t;
  t.cycles = reader.integer("cycles", t.cycles, 1, 1000);
  t.steps_per_cycle = reader.integer("steps_per_cycle", t.steps_per_cycle, 4, 100000);
  t.average_last_cycles =
      reader.integer("average_last_cycles", std::min(t.average_last_cycles, t.cycles), 1, t.cycles);
  reader.reject_unknown_keys();
  return t;
}

}  // namespace

PointSpec parse_point(const nlohmann::json& document) {
  JsonObjectReader root(document, "");
  PointSpec spec;
  spec.campaign = root.string("campaign", std::nullopt);
  spec.point = root.string("point", std::nullopt);
  spec.case_name = root.choice("case", std::nullopt, nondim::known_cases());
  spec.fluid = parse_fluid(root.object("fluid", true));
  spec.structure = parse_structure(root.object("structure", false));
  spec.coupling = coupling::parse_coupling_config(
      root.has("coupling") ? root.raw("coupling") : nlohmann::json::object(), "/coupling");
  spec.time = parse_time(root.object("time", false));

  JsonObjectReader parameters = root.object("parameters", true);
  for (const auto& item : root.raw("parameters").items()) {
    const std::string path = child_path("/parameters", item.key());
    if (!nondim::is_case_parameter(spec.case_name, item.key()))
      throw ConfigError(path, "not a parameter of case " + spec.case_name);
    spec.parameters[item.key()] = parameters.number(
        item.key(), std::nullopt, [](double) { return true; }, "a number");
  }
  try {
    spec.scaling = nondim::compute(spec.case_name, spec.parameters);
  } catch (const nondim::ParameterError& e) {
    const std::string prefix = e.parameter() + ": ";
    const std::string message = std::string(e.what()).substr(prefix.size());
    throw ConfigError(child_path("/parameters", e.parameter()), message);
  }
  spec.fluid.panel2d.Re = spec.scaling.Re;
  root.reject_unknown_keys();
  return spec;
}

PointSpec parse_point_text(const std::string& text) {
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError("/", std::string("not valid JSON: ") + e.what());
  }
  return parse_point(document);
}

PointSpec read_point_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("/", "cannot read point file " + path);
  std::stringstream text;
  text << in.rdbuf();
  return parse_point_text(text.str());
}

}  // namespace fsidoe::io

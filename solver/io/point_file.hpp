// The point file of DESIGN.md ("The process boundary"): parsed and validated; every error names the
// JSON path of the offending value. Defaults of every optional key are the member initializers here
// and in CouplingConfig.
#pragma once

#include <string>

#include "coupling/config/coupling_config.hpp"
#include "fluid/panel2d/panel2d.hpp"
#include "io/json_reader.hpp"
#include "nondim/nondim.hpp"
#include "structure/time_integrator.hpp"

namespace fsidoe::io {

struct FluidConfig {
  std::string model = "panel2d";
  fluid::Panel2dOptions panel2d;  // Re is filled in from the parameters
};

struct StructureConfig {
  enum class Model { beam, corotational };
  Model model = Model::beam;
  int elements = 40;
  structure::IntegratorOptions
      integrator;  // default: newmark for the beam, generalized-α (ρ∞ 0.8) co-rotational
};

struct TimeConfig {
  int cycles = 4;
  int steps_per_cycle = 200;
  int average_last_cycles = 2;
};

struct PointSpec {
  std::string campaign, point, case_name;
  FluidConfig fluid;
  StructureConfig structure;
  coupling::CouplingConfig coupling;
  TimeConfig time;
  nondim::ParameterValues parameters;
  nondim::Scaling scaling;  // resolved from the parameters by nondim
};

// Throws ConfigError.
PointSpec parse_point(const nlohmann::json& document);
// Parses JSON text; syntax errors are ConfigErrors at "/".
PointSpec parse_point_text(const std::string& text);
// Reads and parses the file; unreadable files and JSON syntax errors are ConfigErrors too (at "/").
PointSpec read_point_file(const std::string& path);

}  // namespace fsidoe::io

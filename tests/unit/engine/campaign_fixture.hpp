// The reference campaign of the issue, as a JSON value tests can vary.
#pragma once

#include <nlohmann/json.hpp>

inline nlohmann::json reference_campaign() {
  return nlohmann::json::parse(R"({
    "name": "plunging-airfoil", "case": "plunging_airfoil",
    "fixed": {"Re": 9000, "rho_star": 7.8, "h_a_star": 0.194, "nu": 0.3, "E_star": 2.1e10},
    "variables": [{"name": "St", "min": 0.075, "max": 0.4, "scale": "linear"},
                  {"name": "h_s_star", "min": 5.6e-4, "max": 4.23e-3, "scale": "log"}],
    "constraints": [],
    "design": {"method": "fccd", "training_points": 10, "test_points": 2, "seed": 1,
               "test": [{"St": 0.2, "h_s_star": 1.0e-3}]},
    "solver": {"fluid": {"model": "panel2d"}, "structure": {"model": "beam", "elements": 40},
               "coupling": {"method": "aitken", "omega0": 0.05, "tolerance": 1e-6, "max_iterations": 200},
               "time": {"cycles": 4, "steps_per_cycle": 200, "average_last_cycles": 2},
               "ranks": 1, "timeout_s": 900},
    "objectives": ["thrust", "bending_deg", "twist_deg", "n_fsi"],
    "surrogates": {"members": ["KRG", "PRS", "SVR1", "SVR2", "SVR3", "SVR4", "SVR5", "SVR6"], "weighting": "pws"},
    "executor": {"backend": "local", "slots": 2, "retries": 1}})");
}

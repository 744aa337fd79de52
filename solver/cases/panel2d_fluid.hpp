// The unsteady vortex-panel fluid (fluid/panel2d) as the case's fluid model.
#pragma once

#include "solver/cases/fluid_model.hpp"

namespace fsidoe::cases {

class Panel2dFluid final : public FluidModel {
 public:
  Panel2dFluid(const fluid::Panel2dOptions& options, MPI_Comm comm) : panel_(options, comm) {}

  fluid::Loads solve(const fluid::CamberLine& body, double dt) override { return panel_.solve(body, dt); }
  void advance() override { panel_.advance(); }
  std::string name() const override { return "panel2d"; }
  void save(std::ostream& out) const override { panel_.save(out); }
  void load(std::istream& in) override { panel_.load(in); }

 private:
  fluid::Panel2d panel_;
};

}  // namespace fsidoe::cases

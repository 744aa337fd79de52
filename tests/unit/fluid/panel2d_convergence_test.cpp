// Longer validation runs (label long): convergence of the loads with panels and steps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "solver/fluid/panel2d/panel2d.hpp"
#include "tests/unit/fluid/plate_motion.hpp"

using fsidoe::fluid::Panel2dOptions;
using fsidoe::fluid::testing::garrick_rows;
using fsidoe::fluid::testing::mean_plunge_thrust;
using fsidoe::fluid::testing::plunge_lift_amplitude;
using fsidoe::fluid::testing::theodorsen_lift_amplitude;

namespace {

Panel2dOptions inviscid(int panels) {
  Panel2dOptions options;
  options.panels = panels;
  options.skin_friction = false;
  return options;
}

}  // namespace

TEST(Panel2dConvergence, LiftApproachesTheodorsenAsPanelsAreAdded) {
  for (const auto& row : garrick_rows()) {
    if (row.h_a != 0.02 || (row.k != 2.0 && row.k != 6.5)) continue;
    double previous = 1;
    for (const int panels : {20, 40, 80}) {
      const double error =
          std::abs(std::abs(plunge_lift_amplitude(inviscid(panels), row.h_a, row.k, 100, 6)) /
                       std::abs(theodorsen_lift_amplitude(row)) -
                   1);
      std::printf("Theodorsen, k = %.1f, %d panels: |C_L| off by %.2f %%\n", row.k, panels, 100 * error);
      EXPECT_LT(error, previous) << panels << " panels";
      previous = error;
    }
    EXPECT_LT(previous, 0.02);
  }
}

TEST(Panel2dConvergence, ThrustMatchesGarrickWithinOnePercentOnFinerGrids) {
  for (const auto& row : garrick_rows()) {
    if (row.h_a != 0.02 || (row.k != 1.0 && row.k != 4.0 && row.k != 6.5)) continue;
    const double thrust = mean_plunge_thrust(inviscid(80), row.h_a, row.k, 200, 6, 2);
    std::printf("Garrick, h_a/c = 0.02, k = %.1f, 80 panels, 200 steps/cycle: %+.2f %%\n", row.k,
                100 * (thrust / row.thrust - 1));
    EXPECT_NEAR(thrust / row.thrust, 1.0, 0.01) << "k = " << row.k;
  }
}

TEST(Panel2dConvergence, BoundsTheWaterTunnelAmplitudeWithTwiceTheSteps) {
  // Measured departures from Garrick (200 steps per cycle, 40 panels), in per cent; bound: within one
  // percentage point of them.
  const std::map<double, double> measured = {{0.5, 0.49},  {0.75, 1.98}, {1.0, 3.38}, {1.25, 4.74},
                                             {1.5, 5.98},  {2.0, 8.08},  {2.5, 9.64}, {3.0, 10.85},
                                             {4.0, 13.01}, {5.0, 15.52}, {6.5, 14.62}};
  std::printf("Garrick, h_a/c = 0.194, 200 steps/cycle:  k   departure\n");
  int checked = 0;
  for (const auto& row : garrick_rows()) {
    if (row.h_a != 0.194 || row.k < 0.5) continue;
    const double thrust = mean_plunge_thrust(inviscid(40), row.h_a, row.k, 200, 6, 2);
    const double departure = 100 * (thrust / row.thrust - 1);
    std::printf("                                       %5.2f  %+.2f %%\n", row.k, departure);
    EXPECT_NEAR(departure, measured.at(row.k), 1.0) << "k = " << row.k;
    ++checked;
  }
  EXPECT_EQ(checked, 11);
}

#include "surrogates/power_law.hpp"

#include <gtest/gtest.h>

#include "tests/unit/surrogates/test_data.hpp"

using fsidoe::surrogates::testing::error_of;

#include <cmath>
#include <limits>

namespace fs = fsidoe::surrogates;

TEST(PowerLaw, RecoversThePublishedThrustLaw) {
  const int n = 12;
  Eigen::VectorXd gamma(n), pi1(n), st(n), ct(n);
  for (int i = 0; i < n; ++i) {
    gamma[i] = std::pow(10.0, -3.0 + 0.25 * i);
    pi1[i] = 0.5 + 0.1 * i;
    st[i] = 0.1 + 0.02 * i;
    ct[i] = std::pow(10.0, 2.26) * pi1[i] * st[i] * std::pow(gamma[i], 1.28);
  }
  const fs::PowerLaw law = fs::fit_thrust_law(gamma, ct, pi1, st);
  EXPECT_NEAR(law.exponent, 1.28, 1e-12);
  EXPECT_NEAR(std::log10(law.coefficient), 2.26, 1e-12);
  EXPECT_NEAR(law.r_squared, 1.0, 1e-12);
  EXPECT_EQ(law.points, n);
  EXPECT_EQ(law.skipped, 0);
  EXPECT_NEAR(law(1e-2), std::pow(10.0, 2.26) * std::pow(1e-2, 1.28), 1e-10);
}

TEST(PowerLaw, LeastSquaresInLogSpaceSkippingNonPositiveValues) {
  // log10 y = {0, 1.1, 1.9, 3.2} at log10 x = {0, 1, 2, 3}, plus pairs that must be skipped.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd x(7), y(7);
  x << 1.0, 10.0, -5.0, 100.0, 1000.0, 3.0, nan;
  y << 1.0, std::pow(10.0, 1.1), 4.0, std::pow(10.0, 1.9), std::pow(10.0, 3.2), 0.0, 1.0;
  const fs::PowerLaw law = fs::fit_coupling_law(x, y);
  // By hand: mean lx = 1.5, mean ly = 1.55, Sxx = 5, Sxy = 5.2 -> b = 1.04, log10 a = 1.55 - 1.56 = -0.01.
  EXPECT_NEAR(law.exponent, 1.04, 1e-13);
  EXPECT_NEAR(std::log10(law.coefficient), -0.01, 1e-13);
  const double ss_res = std::pow(0.01, 2) + std::pow(0.07, 2) + std::pow(0.17, 2) + std::pow(0.09, 2);
  const double ss_tot = std::pow(1.55, 2) + std::pow(0.45, 2) + std::pow(0.35, 2) + std::pow(1.65, 2);
  EXPECT_NEAR(law.r_squared, 1.0 - ss_res / ss_tot, 1e-13);
  EXPECT_EQ(law.points, 4);
  EXPECT_EQ(law.skipped, 3);
  const fs::PowerLaw back = fs::PowerLaw::from_json(nlohmann::json::parse(law.to_json().dump()));
  EXPECT_EQ(back.coefficient, law.coefficient);
  EXPECT_EQ(back.exponent, law.exponent);
  EXPECT_EQ(back.skipped, 3);
}

TEST(PowerLaw, Errors) {
  EXPECT_EQ(error_of([] { fs::fit_power_law(Eigen::Vector2d(1, 2), Eigen::Vector3d(1, 2, 3)); }),
            "power-law fit: 2 x values but 3 y values");
  EXPECT_EQ(error_of([] { fs::fit_power_law(Eigen::Vector3d(1, -2, 3), Eigen::Vector3d(1, 2, -3)); }),
            "power-law fit: 1 pairs with positive x and y (2 skipped); at least 2 are needed");
  EXPECT_EQ(error_of([] { fs::fit_power_law(Eigen::Vector2d(2, 2), Eigen::Vector2d(1, 3)); }),
            "power-law fit: every x equals 2; the exponent is undetermined");
  EXPECT_EQ(error_of([] {
              fs::fit_thrust_law(Eigen::Vector2d(1, 2), Eigen::Vector2d(1, 2), Eigen::Vector3d(1, 1, 1),
                                 Eigen::Vector2d(1, 1));
            }),
            "thrust law: thrust, Pi1 and St must have the same size");
  EXPECT_EQ(error_of([] {
              fs::PowerLaw::from_json({{"coefficient", 1.0}});
            }),
            "power law JSON: missing \"exponent\"");
}

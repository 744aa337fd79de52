#include "solver/nondim/nondim.hpp"

#include <gtest/gtest.h>

#include <cmath>

using fsidoe::nondim::ParameterError;
using fsidoe::nondim::plunging_airfoil;

namespace {
constexpr double kPi = 3.14159265358979323846;

fsidoe::nondim::ParameterValues reference_point() {
  return {{"Re", 9000}, {"rho_star", 7.8}, {"h_s_star", 1.41e-3}, {"h_a_star", 0.194},
          {"St", 0.25}, {"nu", 0.3},       {"E_star", 2.1e10}};
}
}  // namespace

TEST(Nondim, DerivesFrequencyStiffnessAndShapeFactors) {
  const auto s = plunging_airfoil(reference_point());
  EXPECT_NEAR(s.k, kPi * 0.25 / 0.194, 1e-12);
  EXPECT_NEAR(s.Pi1, 2.1e10 * std::pow(1.41e-3, 3) / (12 * (1 - 0.09)), 1e-9);
  EXPECT_NEAR(s.Pi0, 7.8 * 1.41e-3 * std::pow(s.k / kPi, 2), 1e-14);
  EXPECT_NEAR(s.gamma_fsi, std::pow(s.St * s.k, 2) / (s.Pi0 * s.Pi1), 1e-14);
  EXPECT_NEAR(s.N_ei, 0.194 * std::pow(s.k / kPi, 2) / (2.1e10 * 1.41e-3 * 1.41e-3), 1e-18);
}

TEST(Nondim, NaturalFrequencyIsTheCantileverOne) {
  // (2π f_n)² = (k₁L)⁴ D / (m L⁴), elastic length 0.9 c, m = ρ* h_s*, D = Π1, 2π f = 2k.
  const auto s = plunging_airfoil(reference_point());
  const double L = 0.9;
  const double omega_n = 1.875104 * 1.875104 / (L * L) * std::sqrt(s.Pi1 / (7.8 * 1.41e-3));
  EXPECT_NEAR(s.f_n_over_f, omega_n / (2 * s.k), 1e-5 * s.f_n_over_f);
  EXPECT_NEAR(s.gamma_thrust, s.St * s.k / (s.Pi0 * (s.f_n_over_f * s.f_n_over_f - 1)), 1e-12);
}

TEST(Nondim, AlternativesGiveTheSamePoint) {
  const auto a = plunging_airfoil(reference_point());
  auto by_k = reference_point();
  by_k.erase("St");
  by_k["k"] = a.k;
  by_k.erase("E_star");
  by_k["Pi1"] = a.Pi1;
  const auto b = plunging_airfoil(by_k);
  EXPECT_NEAR(b.St, a.St, 1e-14);
  EXPECT_NEAR(b.E_star / a.E_star, 1.0, 1e-12);
  EXPECT_NEAR(b.gamma_thrust / a.gamma_thrust, 1.0, 1e-12);
}

TEST(Nondim, MissingDoubledAndInvalidParametersAreNamed) {
  auto missing = reference_point();
  missing.erase("St");
  try {
    plunging_airfoil(missing);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "St");
    EXPECT_STREQ(e.what(), "St: missing (give St or k)");
  }
  auto doubled = reference_point();
  doubled["k"] = 4;
  try {
    plunging_airfoil(doubled);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "k: given together with St (give only one of St or k)");
  }
  auto negative = reference_point();
  negative["Re"] = -1;
  EXPECT_THROW(plunging_airfoil(negative), ParameterError);
  auto unknown = reference_point();
  unknown["Ma"] = 0.1;
  try {
    plunging_airfoil(unknown);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "Ma: not a parameter of case plunging_airfoil");
  }
}

TEST(Nondim, AprioriThrustFollowsThePublishedLaw) {
  const auto s = plunging_airfoil(reference_point());
  const auto ct = fsidoe::nondim::apriori_thrust(s);
  ASSERT_TRUE(ct.has_value());
  EXPECT_NEAR(*ct, std::pow(10, 2.26) * s.Pi1 * s.St * std::pow(s.gamma_thrust, 1.28), 1e-12);
}

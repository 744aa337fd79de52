#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "engine/doe/design.hpp"
#include "tests/unit/engine/campaign_fixture.hpp"

using namespace fsidoe;
using nlohmann::json;

namespace {

campaign::Campaign with_variables(size_t n, int training_points) {
  auto doc = reference_campaign();
  // Re, rho_star and h_a_star become design variables in turn.
  const std::vector<json> extra = {{{"name", "Re"}, {"min", 1000}, {"max", 10000}, {"scale", "log"}},
                                   {{"name", "rho_star"}, {"min", 1}, {"max", 10}, {"scale", "log"}}};
  for (size_t i = 2; i < n; ++i) {
    doc["fixed"].erase(extra[i - 2]["name"].get<std::string>());
    doc["variables"].push_back(extra[i - 2]);
  }
  doc["design"]["training_points"] = training_points;
  doc["design"]["test"] = json::array();
  doc["design"]["test_points"] = 0;
  return campaign::parse(doc);
}

}  // namespace

TEST(Fccd, CountsAreVerticesFaceCentresAndCentre) {
  for (size_t n : {2, 3, 4}) {
    const auto points = doe::fccd(n);
    EXPECT_EQ(points.size(), (size_t{1} << n) + 2 * n + 1);
    std::set<std::vector<double>> distinct(points.begin(), points.end());
    EXPECT_EQ(distinct.size(), points.size());
  }
}

TEST(Fccd, OneVariableHasTheEndsAndTheCentreOnce) {
  const std::vector<doe::UnitPoint> expected = {{0}, {1}, {0.5}};
  EXPECT_EQ(doe::fccd(1), expected);
}

TEST(Fccd, CoordinatesInTwoDimensions) {
  const std::vector<doe::UnitPoint> expected = {{0, 0},   {1, 0},   {0, 1},   {1, 1},    {0, 0.5},
                                                {1, 0.5}, {0.5, 0}, {0.5, 1}, {0.5, 0.5}};
  EXPECT_EQ(doe::fccd(2), expected);
}

TEST(Fccd, EveryFaceCentreHasOneCoordinateOnTheBoundaryAndTheRestAtHalf) {
  const auto points = doe::fccd(3);
  for (size_t i = 8; i < 14; ++i) {
    int on_boundary = 0, at_half = 0;
    for (double x : points[i]) on_boundary += (x == 0 || x == 1), at_half += (x == 0.5);
    EXPECT_EQ(on_boundary, 1);
    EXPECT_EQ(at_half, 2);
  }
  EXPECT_EQ(points.back(), doe::UnitPoint(3, 0.5));
}

TEST(Design, ReferenceCampaignHasTenTrainingAndTwoTestPoints) {
  const auto c = campaign::parse(reference_campaign());
  const auto points = doe::build(c);
  ASSERT_EQ(points.size(), 12u);
  int train = 0, fccd = 0;
  for (const auto& p : points) {
    train += p.role == doe::Role::train;
    fccd += p.origin == "fccd";
  }
  EXPECT_EQ(train, 10);
  EXPECT_EQ(fccd, 9);
  EXPECT_EQ(points[10].origin, "explicit");
  EXPECT_NEAR(points[10].physical.at("St"), 0.2, 1e-12);
  EXPECT_NEAR(points[10].physical.at("h_s_star"), 1e-3, 1e-15);
  // Vertex (1, 1) of the unit box is (St max, h_s* max) in physical terms; log scale maps back exactly.
  EXPECT_NEAR(points[3].physical.at("St"), 0.4, 1e-12);
  EXPECT_NEAR(points[3].physical.at("h_s_star"), 4.23e-3, 1e-15);
  EXPECT_NEAR(points[3].scaled[1], std::log10(4.23e-3), 1e-12);
  EXPECT_EQ(points[0].physical.at("Re"), 9000);  // fixed parameters are part of every point
}

TEST(Design, IsReproducibleFromTheSeedAndKeysAreDistinct) {
  const auto c = with_variables(3, 30);
  const auto a = doe::build(c), b = doe::build(c);
  std::set<std::string> keys;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].unit, b[i].unit);
    EXPECT_EQ(a[i].key, b[i].key);
    keys.insert(a[i].key);
  }
  EXPECT_EQ(keys.size(), a.size());
}

TEST(Design, ConstraintsDropInfeasibleFccdPointsAndKeepTheFillFeasible) {
  // The flapping-wing study's cut: log10 rho* - log10 Pi1 <= 0, over Pi1 in [1e2, 1e5], rho* in [1e1, 1e4].
  auto doc = reference_campaign();
  doc["fixed"].erase("rho_star");
  doc["fixed"].erase("E_star");
  doc["fixed"]["St"] = 0.25;
  doc["variables"] = json::array({{{"name", "Pi1"}, {"min", 1e2}, {"max", 1e5}, {"scale", "log"}},
                                  {{"name", "rho_star"}, {"min", 1e1}, {"max", 1e4}, {"scale", "log"}}});
  doc["fixed"]["h_s_star"] = 1.41e-3;
  doc["constraints"] = json::array({{{"coefficients", {{"rho_star", 1}, {"Pi1", -1}}}, {"max", 0}}});
  doc["design"]["test"] = json::array();
  doc["design"]["training_points"] = 12;
  const auto c = campaign::parse(doc);
  const auto points = doe::build(c);
  int fccd = 0;
  for (const auto& p : points) {
    fccd += p.origin == "fccd";
    EXPECT_LE(std::log10(p.physical.at("rho_star")) - std::log10(p.physical.at("Pi1")), 1e-9) << p.id;
  }
  // In the unit square the cut u_rho <= u_Pi1 removes (0,1), (0,0.5) and (0.5,1): 6 of 9 remain.
  EXPECT_EQ(fccd, 6);
  EXPECT_EQ(points.size(), 14u);
}

TEST(Design, TooFewTrainingPointsForTheFccdIsAnError) {
  auto doc = reference_campaign();
  doc["design"]["training_points"] = 5;
  try {
    doe::build(campaign::parse(doc));
    FAIL();
  } catch (const campaign::ValidationError& e) {
    EXPECT_EQ(e.issues().at(0).to_string(),
              "/design/training_points: must be ≥ 9, the number of feasible FCCD points in 2 dimensions");
  }
}

TEST(Design, AnExplicitTestPointOnATrainingPointIsADuplicate) {
  auto doc = reference_campaign();
  doc["design"]["test"] = json::array({{{"St", 0.4}, {"h_s_star", 4.23e-3}}});
  try {
    doe::build(campaign::parse(doc));
    FAIL();
  } catch (const campaign::ValidationError& e) {
    EXPECT_EQ(e.issues().at(0).to_string(), "/design/test/0: duplicates design point p0004");
  }
}

TEST(Maximin, FillBeatsARandomDesignOfTheSameSizeForTwentySeeds) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    for (size_t n : {2, 3}) {
      const size_t total = 20;
      const auto base = doe::fccd(n);
      auto filled = base;
      for (auto& p : doe::maximin_fill(
               base, total - base.size(), n, [](const doe::UnitPoint&) { return true; }, seed))
        filled.push_back(p);
      doe::UniformSampler sampler(seed + 1000);
      std::vector<doe::UnitPoint> random;
      for (size_t i = 0; i < filled.size(); ++i) random.push_back(sampler.point(n));
      EXPECT_GE(doe::min_pairwise_distance(filled), doe::min_pairwise_distance(random)) << "seed " << seed;
      // And the fill never lands on a point it already has.
      EXPECT_GT(doe::min_pairwise_distance(filled), 0.05) << "seed " << seed;
    }
  }
}

TEST(Maximin, InfeasibleRegionIsReported) {
  EXPECT_THROW(doe::maximin_fill(
                   {}, 3, 2, [](const doe::UnitPoint&) { return false; }, 1),
               std::runtime_error);
}

TEST(PointKey, DependsOnlyOnTheRoundedScaledVector) {
  EXPECT_EQ(doe::point_key({0.1, -3.0}), doe::point_key({0.1 + 1e-15, -3.0}));
  EXPECT_NE(doe::point_key({0.1, -3.0}), doe::point_key({0.1, -3.001}));
  EXPECT_EQ(doe::point_key({0.1}).size(), 16u);
}

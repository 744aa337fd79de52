// The high-fidelity path end to end: campaigns/plunging-airfoil-ns2d.json (the Navier-Stokes fluid at
// Re 500 on a coarse grid; 4 FCCD points, St 0.15-0.35 on the intermediate plate and St 0.15 on a thicker
// one, and the test point St 0.3; one cycle each) from `fsidoe run` through the real fsi-solve to stored
// results.
#include <cmath>
#include <fstream>

#include "tests/integration/harness.hpp"

namespace fsidoe::it {
namespace {

class Ns2dCampaign : public EngineTest {
 protected:
  // The shipped campaign, renamed "t" so that its runs land where the harness looks.
  static json shipped() {
    std::ifstream in(std::string(FSIDOE_SOURCE_DIR) + "/campaigns/plunging-airfoil-ns2d.json");
    json c = json::parse(in);
    c["name"] = "t";
    return c;
  }
};

}  // namespace

TEST_F(Ns2dCampaign, RunsEndToEndWithSaneObjectives) {
  json c = shipped();
  ASSERT_EQ(c["solver"]["fluid"]["model"], "ns2d");
  c["executor"]["retries"] = 0;  // a crash of the real solver fails the test
  write_campaign(c);
  const auto out = fsidoe(
      {"run", campaign_file_.string(), "--db", db_.string(), "--solver", FSI_SOLVE, "--no-serve"}, 240);
  ASSERT_EQ(out.code, 0) << out.out << out.err;
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM points"), "5");
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM results"), "5");
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM attempts"), "5") << "one attempt per point";
  EXPECT_EQ(scalar("PRAGMA integrity_check"), "ok");

  std::map<double, double> thrust_by_st;
  for (int i = 1; i <= 5; ++i) {
    const auto dir = point_dir(label(i));
    const auto point = json::parse(read_text(dir / "point.json"));
    EXPECT_EQ(point["fluid"]["model"], "ns2d");
    const auto result = json::parse(read_text(dir / "result.json"));
    EXPECT_EQ(result["status"], "converged") << label(i);
    EXPECT_EQ(result["solver"]["fluid"], "ns2d");
    EXPECT_EQ(result["cost"]["steps"], 20);
    const json& o = result["objectives"];
    for (const char* name : {"thrust", "bending_deg", "twist_deg", "n_fsi"})
      EXPECT_TRUE(std::isfinite(o[name].get<double>())) << label(i) << " " << name;
    // At Re 500 on this grid the plunging plate makes thrust from St 0.25 on (about 2-6; panel2d at
    // Re 9000: 2-9) and about none at St 0.15 (viscous drag), bends by degrees, and the coupling needs a
    // few IQN-ILS sub-iterations.
    const double st = point["parameters"]["St"].get<double>();
    EXPECT_GT(o["thrust"].get<double>(), st >= 0.25 ? 0.5 : -1.0) << label(i);
    EXPECT_LT(o["thrust"].get<double>(), 20.0) << label(i);
    EXPECT_GT(o["bending_deg"].get<double>(), 0.5) << label(i);
    EXPECT_LT(o["bending_deg"].get<double>(), 45.0) << label(i);
    EXPECT_GE(o["n_fsi"].get<double>(), 2.0) << label(i);
    EXPECT_LT(o["n_fsi"].get<double>(), 30.0) << label(i);
    if (std::abs(point["parameters"]["h_s_star"].get<double>() - 1.41e-3) < 1e-9)
      thrust_by_st[st] = o["thrust"].get<double>();
  }
  // On the intermediate plate thrust rises with St (three FCCD points and the test point).
  ASSERT_EQ(thrust_by_st.size(), 4u);
  double previous = -1;
  for (const auto& [st, thrust] : thrust_by_st) {
    EXPECT_GT(thrust, previous) << "St " << st;
    previous = thrust;
  }
}

}  // namespace fsidoe::it

// Whole campaigns through the real `fsi-solve`: the product's own path from `fsidoe run` to stored
// results, on one rank per point and on two ranks through mpirun.
#include <cmath>
#include <fstream>

#include "tests/integration/harness.hpp"

namespace fsidoe::it {
namespace {

class RealSolver : public EngineTest {
 protected:
  // The reference campaign on a coarse, short run: 9 FCCD points, one cycle of 40 steps each. No
  // retries: a crash of the real solver must fail the test, not be absorbed; and a timeout far above a
  // point's seconds (two ranks on a loaded 2-core box took 30 s), so that only a crash or a hang fails it.
  static json quick_campaign(int ranks, int slots) {
    return campaign({{"design", {{"training_points", 9}, {"test_points", 0}}},
                     {"solver",
                      {{"fluid", {{"model", "panel2d"}, {"panels", 20}}},
                       {"structure", {{"model", "beam"}, {"elements", 10}}},
                       {"coupling", {{"method", "iqn-ils"}, {"tolerance", 1e-6}, {"max_iterations", 100}}},
                       {"time", {{"cycles", 1}, {"steps_per_cycle", 40}, {"average_last_cycles", 1}}},
                       {"ranks", ranks},
                       {"timeout_s", 240}}},
                     {"executor", {{"slots", slots}, {"retries", 0}}}});
  }
  Output run_real(const fs::path& db) {
    return fsidoe({"run", campaign_file_.string(), "--db", db.string(), "--solver", FSI_SOLVE, "--no-serve"},
                  120);
  }
  std::map<std::string, json> objectives(const fs::path& db) {
    const auto exported = fsidoe({"export", "--db", db.string(), "--format", "json"});
    EXPECT_EQ(exported.code, 0) << exported.err;
    std::map<std::string, json> by_point;
    const auto document = json::parse(exported.out);  // kept: a range over a temporary's member dangles
    for (const auto& p : document["points"]) by_point[p["id"].get<std::string>()] = p["objectives"];
    return by_point;
  }
};

}  // namespace

TEST_F(RealSolver, CampaignCompletesAndTwoRanksGiveTheOneRankResults) {
  write_campaign(quick_campaign(1, 2));
  const auto one = run_real(db_);
  ASSERT_EQ(one.code, 0) << one.out << one.err;
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM results"), "9");
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM attempts"), "9") << "one attempt per point";
  EXPECT_EQ(scalar("PRAGMA integrity_check"), "ok");
  for (int i = 1; i <= 9; ++i) {
    const auto dir = point_dir(label(i));
    const auto result = json::parse(read_text(dir / "result.json"));
    EXPECT_EQ(result["status"], "converged");
    EXPECT_EQ(result["cost"]["steps"], 40);
    // history.csv: a header and one row per step.
    std::ifstream history(dir / "history.csv");
    int lines = 0;
    for (std::string line; std::getline(history, line);) ++lines;
    EXPECT_EQ(lines, 41) << label(i);
  }
  const auto by_point = objectives(db_);
  // Thrust rises with St on every plate (FCCD: p0001/p0002, p0003/p0004 and p0005/p0006 differ in St only).
  for (auto [low, high] : {std::pair{"p0001", "p0002"}, {"p0003", "p0004"}, {"p0005", "p0006"}})
    EXPECT_LT(by_point.at(low)["thrust"].get<double>(), by_point.at(high)["thrust"].get<double>()) << low;

  const fs::path two_ranks_db = dir_ / "two-ranks" / "fsidoe.db";
  fs::create_directories(two_ranks_db.parent_path());
  write_campaign(quick_campaign(2, 2));
  const auto two = run_real(two_ranks_db);
  ASSERT_EQ(two.code, 0) << two.out << two.err;
  // One attempt per point: no point directory holds a second attempt's files.
  for (const auto& point : fs::directory_iterator(dir_ / "two-ranks/runs/t"))
    for (const auto& file :
         point.is_directory() ? fs::directory_iterator(point.path()) : fs::directory_iterator())
      EXPECT_NE(file.path().filename().string().rfind("attempt-", 0) == 0 &&
                    file.path().filename().string().rfind("attempt-1.", 0) != 0,
                true)
          << file.path();
  const auto point = json::parse(read_text(dir_ / "two-ranks/runs/t/p0001/result.json"));
  EXPECT_EQ(point["cost"]["ranks"], 2);
  for (const auto& [id, values] : objectives(two_ranks_db))
    for (const auto& name : {"thrust", "bending_deg", "twist_deg", "n_fsi"})
      EXPECT_NEAR(values[name].get<double>(), by_point.at(id)[name].get<double>(),
                  1e-9 * (1 + std::abs(by_point.at(id)[name].get<double>())))
          << id << " " << name;
}

TEST_F(RealSolver, SettingsTheSolverRejectsAreCampaignErrorsBeforeAnythingIsStored) {
  auto c = quick_campaign(1, 2);
  c["solver"]["coupling"]["omega0"] = 2.0;
  write_campaign(c);
  const auto out = run_real(db_);
  EXPECT_EQ(out.code, 2);
  EXPECT_EQ(out.err,
            "error: " + campaign_file_.string() + ": /solver/coupling/omega0: expected a number in (0, 1]\n");
  EXPECT_FALSE(fs::exists(db_));
  EXPECT_FALSE(fs::exists(dir_ / "runs"));
}

}  // namespace fsidoe::it

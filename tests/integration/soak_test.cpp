// The kill -9 soak (issue 12, "Tests and figures"): `fsidoe run` killed at random moments over and over,
// restarted each time, until the campaign is done; then the store holds what an uninterrupted run of the
// same campaign holds (the same points done with the same objectives), every point was launched exactly
// once (a restart adopts running solvers and ingests finished ones: kills explain only attempts recorded as
// lost, which never reached a solver), and no result is lost. Prints its figures. The default variant takes
// about 30 s; the long one (FSIDOE_LONG_TESTS) kills 200 times.
#include <chrono>
#include <iostream>
#include <random>
#include <thread>

#include "tests/integration/harness.hpp"

namespace fsidoe::it {
namespace {

class Soak : public EngineTest {
 protected:
  void soak(int kills, int training_points, unsigned seed) {
    write_campaign(campaign({{"design", {{"training_points", training_points}, {"test_points", 2}}},
                             {"executor", {{"slots", 2}, {"retries", 1}}}}));
    const int points = training_points + 2;

    // The uninterrupted run, on a store of its own.
    const auto soak_db = db_;
    db_ = dir_ / "reference" / "store.db";
    fs::create_directories(db_.parent_path());
    write_plan({{"default", {{"do", "succeed"}}}});
    const auto reference = run(120);
    ASSERT_EQ(reference.code, 0) << reference.err;
    const Rows expected = query(
        "SELECT p.label, p.state, r.objectives FROM points p JOIN results r ON r.point_id = p.id ORDER BY "
        "p.label");
    ASSERT_EQ(static_cast<int>(expected.size()), points);

    // The soak: each point works a little, so that kills land while solvers run, between them and in
    // fsidoe's own start-up.
    db_ = soak_db;
    write_plan({{"default", {{"do", "succeed"}, {"sleep_s", 0.2}}}});
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> moment(0.05, 0.5);
    const auto started = std::chrono::steady_clock::now();
    int killed = 0;
    while (killed < kills) {
      auto runner = start_run();
      if (runner->wait(moment(random))) break;  // the campaign is done already
      runner->kill9();
      ++killed;
    }
    const auto o = run(120);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    EXPECT_EQ(o.code, 0) << o.err;

    EXPECT_GE(killed, kills) << "the campaign ended before the kills did: give it more points";
    EXPECT_EQ(query("SELECT p.label, p.state, r.objectives FROM points p JOIN results r ON r.point_id = p.id "
                    "ORDER BY p.label"),
              expected);
    expect_complete_with_single_launches();
    const auto lost = scalar("SELECT COUNT(*) FROM attempts WHERE outcome = 'lost'");
    const auto ingested = scalar("SELECT COUNT(*) FROM attempts WHERE executor = 'ingest'");
    int launched = 0;
    for (int i = 1; i <= points; ++i) launched += launch_count(label(i));
    std::cout << "soak: " << killed << " kill -9 of fsidoe run (seed " << seed
              << ", 0.05-0.5 s after each start), " << points << " points, " << launched
              << " solver launches, " << lost << " attempts lost (begun, never launched), " << ingested
              << " results ingested after a restart, results identical to the uninterrupted run's; " << wall_s
              << " s\n";
  }
};

TEST_F(Soak, TwentyFiveKillsLoseAndDuplicateNothing) { soak(25, 50, 12); }

#ifdef FSIDOE_LONG_TESTS
TEST_F(Soak, TwoHundredKillsLoseAndDuplicateNothing) { soak(200, 600, 2026); }
#endif

}  // namespace
}  // namespace fsidoe::it

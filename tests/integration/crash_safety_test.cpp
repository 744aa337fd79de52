// kill -9 of `fsidoe` at several moments of a campaign, then the same `fsidoe run` again: the campaign
// completes, no result is lost, no point is launched twice, a live solver is adopted, a finished one
// ingested, and the store stays intact. Also: one runner per campaign.
#include <signal.h>

#include "tests/integration/harness.hpp"

namespace fsidoe::it {
namespace {

using CrashSafety = EngineTest;

TEST_F(CrashSafety, KilledWhileTheStoreIsCreatedThenResumed) {
  write_plan({{"default", {{"do", "succeed"}}}});
  auto runner = start_run();
  ASSERT_TRUE(eventually([&] { return fs::exists(db_); }, 20));
  runner->kill9();  // somewhere in creating, migrating or registering: each one transaction
  const auto o = run();
  EXPECT_EQ(o.code, 0) << o.err;
  expect_complete_with_single_launches();
}

TEST_F(CrashSafety, KilledRightAfterTheFirstAttemptBeginsThenResumed) {
  write_plan({{"default", {{"do", "succeed"}, {"sleep_s", 0.2}}}});
  auto runner = start_run();
  ASSERT_TRUE(
      eventually([&] { return try_scalar("SELECT COUNT(*) FROM attempts").value_or("0") != "0"; }, 20))
      << runner->err();
  runner->kill9();  // before, during or just after the fork of the first supervisor
  const auto o = run();
  EXPECT_EQ(o.code, 0) << o.err;
  expect_complete_with_single_launches();
  // An attempt recorded as lost never reached its solver.
  for (const auto& row : query("SELECT p.label, a.number, a.message FROM attempts a JOIN points p ON p.id = "
                               "a.point_id WHERE a.outcome = 'lost'")) {
    EXPECT_FALSE(fs::exists(point_dir(row[0]) / ("attempt-" + row[1] + ".pid"))) << row[0];
    EXPECT_EQ(row[2], "fsidoe stopped before the solver was launched");
  }
}

TEST_F(CrashSafety, KilledWhileSolversRunThenTheLiveSolversAreAdopted) {
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}});
  auto first = start_run();
  ASSERT_TRUE(eventually([&] { return launch_count("p0001") == 1 && launch_count("p0002") == 1; }, 20))
      << first->err();
  // Wait for the first runner to have recorded the solvers' progress, so that what the second adds is its
  // own.
  ASSERT_TRUE(eventually([&] { return progress_events("p0001") > 0 && progress_events("p0002") > 0; }, 20));
  first->kill9();
  for (const char* point : {"p0001", "p0002"}) {
    const auto l = launches(point).front();
    EXPECT_TRUE(alive(l.pid, l.start_time)) << point << ": a solver must survive fsidoe's death";
  }
  const int before1 = progress_events("p0001"), before2 = progress_events("p0002");

  auto second = start_run();
  // The second runner follows the surviving solvers (it records their progress again) ...
  ASSERT_TRUE(eventually(
      [&] { return progress_events("p0001") > before1 && progress_events("p0002") > before2; }, 20))
      << second->err();
  // ... and, its two slots taken by them, starts nothing else and re-runs neither.
  EXPECT_EQ(launch_count("p0001"), 1);
  EXPECT_EQ(launch_count("p0002"), 1);
  EXPECT_EQ(launch_count("p0003"), 0);
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM attempts"), "2");

  release();
  const auto code = second->wait(60);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << second->err();
  expect_complete_with_single_launches();
  expect_attempts("p0001", {{"done", "0", ""}});
}

TEST_F(CrashSafety, KilledBetweenASolversEndAndItsIngestionThenTheResultIsIngested) {
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}});
  auto first = start_run();
  ASSERT_TRUE(eventually([&] { return launch_count("p0001") == 1 && launch_count("p0002") == 1; }, 20))
      << first->err();
  first->kill9();
  // p0002's supervisor dies too (as in a machine crash): its solver finishes with no exit status recorded.
  std::istringstream pid_file(read_text(point_dir("p0002") / "attempt-1.pid"));
  pid_t supervisor = 0;
  pid_file >> supervisor;
  ASSERT_GT(supervisor, 0);
  ASSERT_EQ(::kill(supervisor, SIGKILL), 0);

  release();
  // Both solvers end while no fsidoe runs.
  ASSERT_TRUE(eventually([&] { return read_text(point_dir("p0001") / "attempt-1.exit") == "exit 0\n"; }, 20));
  ASSERT_TRUE(eventually(
      [&] {
        const auto l = launches("p0002").front();
        return !alive(l.pid, l.start_time);
      },
      20));
  EXPECT_TRUE(fs::exists(point_dir("p0002") / "result.json"));
  EXPECT_FALSE(fs::exists(point_dir("p0002") / "attempt-1.exit"));
  // Nothing is in the store yet: both attempts are still running there.
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM attempts WHERE outcome = 'running'"), "2");
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM results"), "0");

  const auto o = run();
  EXPECT_EQ(o.code, 0) << o.err;
  expect_complete_with_single_launches();
  expect_attempts("p0001", {{"done", "0", ""}});
  expect_attempts("p0002", {{"done", "NULL", ""}});  // complete result.json, exit status unknown
}

TEST_F(CrashSafety, KilledRepeatedlyAtProgressMilestonesThenResumed) {
  write_plan({{"default", {{"do", "succeed"}, {"sleep_s", 0.1}}}});
  const auto done = [&] {
    return std::stoi(try_scalar("SELECT COUNT(*) FROM points WHERE state = 'done'").value_or("0"));
  };
  for (int milestone : {1, 4, 7, 10}) {
    SCOPED_TRACE("killed at " + std::to_string(milestone) + " points done");
    auto runner = start_run();
    ASSERT_TRUE(eventually([&] { return done() >= milestone; }, 30)) << runner->err();
    runner->kill9();
    EXPECT_EQ(scalar("PRAGMA integrity_check"), "ok");
  }
  const auto o = run();
  EXPECT_EQ(o.code, 0) << o.err;
  expect_complete_with_single_launches();
}

TEST_F(CrashSafety, ASecondRunnerOfTheSameCampaignIsRefused) {
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}});
  auto first = start_run();
  ASSERT_TRUE(eventually([&] { return launch_count("p0001") == 1 && launch_count("p0002") == 1; }, 20))
      << first->err();
  const auto second = run();
  EXPECT_EQ(second.code, 1);
  EXPECT_EQ(second.err, "error: campaign \"t\" is being run by another fsidoe on " + db_.string() + "\n");
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM attempts"), "2");  // it launched nothing
  EXPECT_EQ(launch_count("p0003"), 0);

  release();
  const auto code = first->wait(60);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << first->err();
  expect_complete_with_single_launches();
}

}  // namespace
}  // namespace fsidoe::it

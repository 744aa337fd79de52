// Whole campaigns through `fsidoe run` with injected solver faults: how each attempt is classified,
// retried and recorded; cancel and pause of a running campaign; retry of failed points.
#include <chrono>
#include <thread>

#include "tests/integration/harness.hpp"

namespace fsidoe::it {
namespace {

using Faults = EngineTest;

TEST_F(Faults, EachFaultIsClassifiedRetriedOrNotAndRecorded) {
  write_campaign(campaign({{"solver", {{"timeout_s", 1.5}}}, {"executor", {{"kill_grace_s", 0.5}}}}));
  write_plan({{"default", {{"do", "succeed"}, {"sleep_s", 0.05}}},
              {"p0001", {{{"do", "crash"}, {"code", 7}, {"message", "boom"}}, {{"do", "succeed"}}}},
              {"p0002", {{{"do", "crash"}, {"how", "abort"}}, {{"do", "crash"}, {"how", "segv"}}}},
              {"p0003", {{{"do", "hang"}}, {{"do", "succeed"}}}},
              {"p0004", {{"do", "hang"}, {"ignore_sigterm", true}}},
              {"p0005", {{"do", "diverge"}}},
              {"p0006", {{"do", "invalid"}}},
              {"p0007", {{{"do", "partial"}}, {{"do", "succeed"}}}}});
  const auto o = run();
  EXPECT_EQ(o.code, 1) << o.err;  // not every point done
  EXPECT_NE(o.out.find("\nt: 8/12 done, 3 failed, 1 timeout, 0 cancelled\n"), std::string::npos) << o.out;
  // What did not end done is a warning, on stderr.
  EXPECT_NE(
      untimed(o.err).find("\nwarning: p0006 invalid (attempt 1) the solver rejected the point file (exit "
                          "code 2)\n"),
      std::string::npos)
      << o.err;

  // A crash is retried (retries = 1) and its stderr kept with the attempt.
  expect_attempts("p0001",
                  {{"crashed", "7", "crashed (exit code 7)", "p0001 launch 1: crashing (exit): boom"},
                   {"done", "0", "", "p0001 launch 2: converged"}});
  EXPECT_EQ(point_state("p0001"), "done");
  // Crashing by signal on every try exhausts the retries: failed.
  expect_attempts("p0002", {{"crashed", "NULL", "killed by signal 6", "crashing (abort)"},
                            {"crashed", "NULL", "killed by signal 11", "crashing (segv)"}});
  EXPECT_EQ(point_state("p0002"), "failed");
  // A hang past timeout_s gets SIGTERM, checkpoints and exits 4 (timeout), then the retry succeeds.
  expect_attempts("p0003", {{"timeout", "4", "exceeded timeout_s = 1.5 s", "SIGTERM, checkpoint written"},
                            {"done", "0", ""}});
  EXPECT_EQ(json::parse(read_text(point_dir("p0003") / "checkpoint.json")).at("launch"), 1);
  EXPECT_EQ(point_state("p0003"), "done");
  // A solver ignoring SIGTERM is SIGKILLed after kill_grace_s; timed out on both tries: state timeout.
  expect_attempts("p0004", {{"timeout", "NULL", "exceeded timeout_s = 1.5 s", "hanging until signalled"},
                            {"timeout", "NULL", "exceeded timeout_s = 1.5 s", "hanging until signalled"}});
  EXPECT_EQ(point_state("p0004"), "timeout");
  EXPECT_FALSE(fs::exists(point_dir("p0004") / "checkpoint.json"));
  for (const auto& row : query("SELECT a.ended_at - a.started_at FROM attempts a JOIN points p ON p.id = "
                               "a.point_id WHERE p.label = 'p0004'"))
    EXPECT_GE(std::stod(row[0]), 1.5 + 0.5 - 0.05);  // SIGKILL only after the grace period
  // Divergence is final: failed after one try, with the solver's message.
  expect_attempts(
      "p0005",
      {{"diverged", "3", "the coupling or the solver diverged (exit code 3): coupling residual grew past 1e3",
        "diverged: coupling residual grew past 1e3"}});
  EXPECT_EQ(point_state("p0005"), "failed");
  // Invalid input is never retried.
  expect_attempts("p0006", {{"invalid", "2", "the solver rejected the point file (exit code 2)",
                             "error: the point file is invalid (injected)"}});
  EXPECT_EQ(point_state("p0006"), "failed");
  // Exit 0 with a torn result.json is a crash, and retried.
  // Torn inside the name "thrust" (the fault solver's partial result): the message says where.
  expect_attempts("p0007",
                  {{"crashed", "0",
                    "exit code 0 but result.json is incomplete or malformed: /objectives/n_fsi: parse error "
                    "at line 27, column 9: syntax error while parsing object key - invalid string: missing "
                    "closing quote; last read: '\"thr'; expected string literal",
                    "wrote a partial result.json"},
                   {"done", "0", ""}});
  EXPECT_EQ(point_state("p0007"), "done");
  for (int i = 8; i <= kPoints; ++i) expect_attempts(label(i), {{"done", "0", ""}});

  // Each attempt is exactly one launch; results only for done points, with the solver's values.
  for (int i = 1; i <= kPoints; ++i) {
    SCOPED_TRACE(label(i));
    EXPECT_EQ(std::to_string(launch_count(label(i))),
              scalar("SELECT COUNT(*) FROM attempts a JOIN points p ON p.id = a.point_id WHERE p.label = '" +
                     label(i) + "'"));
  }
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM results"), "8");
  EXPECT_EQ(
      scalar("SELECT COUNT(*) FROM results r JOIN points p ON p.id = r.point_id WHERE p.state <> 'done'"),
      "0");
  expect_results_match_parameters();
  // Progress lines were parsed and kept.
  EXPECT_EQ(json::parse(scalar("SELECT a.progress FROM attempts a JOIN points p ON p.id = a.point_id "
                               "WHERE p.label = 'p0008'"))
                .at("step"),
            10);
  expect_no_solver_alive();
  EXPECT_EQ(scalar("PRAGMA integrity_check"), "ok");
}

TEST_F(Faults, CancelStopsRunningSolversAndCancelsPendingPoints) {
  write_plan({{"default", {{"do", "hang"}}}});
  auto runner = start_run();
  ASSERT_TRUE(eventually([&] { return launch_count("p0001") == 1 && launch_count("p0002") == 1; }, 20))
      << runner->err();

  const auto c = fsidoe({"cancel", "t", "--db", db_.string()});
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(c.out, "cancelled t: 10 pending points cancelled; the running fsidoe stops the running points\n");
  const auto code = runner->wait(20);
  ASSERT_TRUE(code.has_value()) << "fsidoe run did not stop after cancel";
  EXPECT_EQ(*code, 1);
  EXPECT_NE(runner->out().find("\nt: 0/12 done, 0 failed, 0 timeout, 12 cancelled\n"), std::string::npos)
      << runner->out();

  EXPECT_EQ(scalar("SELECT state FROM campaigns WHERE name = 't'"), "cancelled");
  for (const auto& [point, state] : point_states()) EXPECT_EQ(state, "cancelled") << point;
  // The two running solvers got SIGTERM (checkpoint, exit 4) and no other point was started.
  for (const char* running : {"p0001", "p0002"}) {
    expect_attempts(running, {{"cancelled", "4", "cancelled", "SIGTERM, checkpoint written"}});
    EXPECT_TRUE(fs::exists(point_dir(running) / "checkpoint.json")) << running;
  }
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM attempts"), "2");
  for (int i = 3; i <= kPoints; ++i) EXPECT_EQ(launch_count(label(i)), 0) << label(i);
  expect_no_solver_alive();

  // Retry makes the cancelled points pending again; a new run completes the campaign.
  write_plan({{"default", {{"do", "succeed"}}}});
  const auto r = fsidoe({"retry", "t", "--db", db_.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "t: 12 points pending again; `fsidoe run` runs them (a running one picks them up)\n");
  const auto o = run();
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(scalar("SELECT state FROM campaigns WHERE name = 't'"), "active");
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM points WHERE state = 'done'"), "12");
  expect_attempts("p0001", {{"cancelled", "4", "cancelled"}, {"done", "0", ""}});
  EXPECT_EQ(launch_count("p0001"), 2);
  EXPECT_EQ(launch_count("p0003"), 1);
  expect_results_match_parameters();
}

// Pause holds back new points, not running ones; resume lets the same runner go on.
TEST_F(Faults, APausedCampaignStartsNoPointUntilItIsResumed) {
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}});
  auto runner = start_run();
  ASSERT_TRUE(eventually([&] { return launch_count("p0001") == 1 && launch_count("p0002") == 1; }, 20))
      << runner->err();
  const auto p = fsidoe({"pause", "t", "--db", db_.string()});
  EXPECT_EQ(p.code, 0) << p.err;
  EXPECT_EQ(p.out,
            "paused t: no new point starts; running ones run to their end; `fsidoe resume t` starts points "
            "again\n");
  ASSERT_TRUE(eventually(
      [&] {
        return untimed(runner->out())
                   .find("\ninfo: t paused: no new point starts until `fsidoe resume t`\n") !=
               std::string::npos;
      },
      10))
      << runner->out();
  EXPECT_EQ(scalar("SELECT state FROM campaigns WHERE name = 't'"), "active");  // a flag beside the state
  EXPECT_EQ(scalar("SELECT paused FROM campaigns WHERE name = 't'"), "1");
  release();  // the two running points finish; their slots stay free
  ASSERT_TRUE(
      eventually([&] { return scalar("SELECT COUNT(*) FROM points WHERE state = 'done'") == "2"; }, 20))
      << runner->err();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // three looks at the campaign's state
  EXPECT_FALSE(runner->wait(0).has_value()) << "a paused campaign's runner waits for its resume";
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM attempts"), "2");
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM points WHERE state = 'pending'"), "10");
  EXPECT_EQ(fsidoe({"pause", "t", "--db", db_.string()}).out, "t is paused already\n");

  const auto r = fsidoe({"resume", "t", "--db", db_.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "resumed t: its running fsidoe starts points again (else `fsidoe run`)\n");
  const auto code = runner->wait(60);
  ASSERT_TRUE(code.has_value()) << "fsidoe run did not finish after resume";
  EXPECT_EQ(*code, 0) << runner->err();
  EXPECT_NE(untimed(runner->out()).find("\ninfo: t resumed\n"), std::string::npos) << runner->out();
  expect_complete_with_single_launches();
  EXPECT_EQ(fsidoe({"resume", "t", "--db", db_.string()}).out, "t is not paused already\n");

  // Only an active campaign pauses.
  EXPECT_EQ(fsidoe({"cancel", "t", "--db", db_.string()}).code, 0);
  const auto refused = fsidoe({"pause", "t", "--db", db_.string()});
  EXPECT_EQ(refused.code, 2);
  EXPECT_EQ(refused.err, "error: t: the campaign is cancelled: only an active one pauses\n");
  EXPECT_EQ(scalar("SELECT state FROM campaigns WHERE name = 't'"), "cancelled");
}

TEST_F(Faults, CancelWithoutARunningFsidoeStopsTheOrphanedSolvers) {
  write_plan({{"default", {{"do", "hang"}}}});
  auto runner = start_run();
  ASSERT_TRUE(eventually([&] { return launch_count("p0001") == 1 && launch_count("p0002") == 1; }, 20))
      << runner->err();
  runner->kill9();  // the solvers survive it, in their own sessions
  const auto held = launches("p0001").front();
  EXPECT_TRUE(alive(held.pid, held.start_time));

  const auto c = fsidoe({"cancel", "t", "--db", db_.string()});
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(c.out, "cancelled t: 10 pending points cancelled, 2 running solvers sent SIGTERM\n");
  for (const char* point : {"p0001", "p0002"})
    EXPECT_TRUE(eventually([&] { return read_text(point_dir(point) / "attempt-1.exit") == "exit 4\n"; }, 10))
        << point;

  // The next run records the stopped attempts as cancelled and starts nothing.
  const auto o = run();
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(o.err.find("campaign \"t\" was cancelled; `fsidoe retry t` makes its points pending again\n"),
            std::string::npos)
      << o.err;
  for (const auto& [point, state] : point_states()) EXPECT_EQ(state, "cancelled") << point;
  for (const char* point : {"p0001", "p0002"}) {
    expect_attempts(point, {{"cancelled", "4", "cancelled", "SIGTERM, checkpoint written"}});
    EXPECT_EQ(launch_count(point), 1);
  }
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM attempts"), "2");
  expect_no_solver_alive();
}

TEST_F(Faults, RetriedFailedPointsRunAgainAndComplete) {
  write_plan({{"default", {{"do", "succeed"}}},
              {"p0003", {{{"do", "diverge"}}}},
              {"p0004", {{{"do", "invalid"}}}},
              {"p0005", {{{"do", "crash"}}, {{"do", "crash"}}}}});
  auto o = run();
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM points WHERE state = 'failed'"), "3");

  const auto done = fsidoe({"retry", "t", "--point", "p0001", "--db", db_.string()});
  EXPECT_EQ(done.code, 2);
  EXPECT_EQ(done.err,
            "error: point p0001 is done: only failed, timeout or cancelled points can be retried\n");

  // One point first: only it runs again.
  auto r = fsidoe({"retry", "t", "--point", "p0003", "--db", db_.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "t: 1 points pending again; `fsidoe run` runs them (a running one picks them up)\n");
  o = run();
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_EQ(point_state("p0003"), "done");
  expect_attempts("p0003",
                  {{"diverged", "3",
                    "the coupling or the solver diverged (exit code 3): coupling residual grew past 1e3"},
                   {"done", "0", ""}});
  EXPECT_EQ(point_state("p0004"), "failed");
  EXPECT_EQ(point_state("p0005"), "failed");

  // Then every failed one; the rerun completes the campaign, done points untouched.
  r = fsidoe({"retry", "t", "--db", db_.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "t: 2 points pending again; `fsidoe run` runs them (a running one picks them up)\n");
  o = run();
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("t: 12 points, 10 done already, 2 slots, 1 rank(s) per point\n"), std::string::npos)
      << o.out;
  expect_attempts("p0004",
                  {{"invalid", "2", "the solver rejected the point file (exit code 2)"}, {"done", "0", ""}});
  expect_attempts("p0005", {{"crashed", "1", "crashed (exit code 1)"},
                            {"crashed", "1", "crashed (exit code 1)"},
                            {"done", "0", ""}});
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM points WHERE state = 'done'"), "12");
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM results"), "12");
  for (int i = 1; i <= kPoints; ++i) {
    const int expected = i == 3 || i == 4 ? 2 : i == 5 ? 3 : 1;
    EXPECT_EQ(launch_count(label(i)), expected) << label(i);
  }
  expect_results_match_parameters();
  EXPECT_EQ(scalar("PRAGMA integrity_check"), "ok");
}

TEST_F(Faults, ARetryDuringARunIsPickedUpByTheRunningFsidoe) {
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}, {"p0001", {{{"do", "invalid"}}}}});
  auto runner = start_run();
  // p0001 fails at once; p0002 and p0003 then hold both slots.
  ASSERT_TRUE(eventually(
      [&] { return try_scalar("SELECT state FROM points WHERE label = 'p0001'") == "failed"; }, 20))
      << runner->err();
  const auto r = fsidoe({"retry", "t", "--point", "p0001", "--db", db_.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(point_state("p0001"), "pending");
  release();
  const auto code = runner->wait(60);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << runner->err();
  EXPECT_NE(untimed(runner->out()).find("\ninfo: p0001 started (attempt 2)\n"), std::string::npos)
      << runner->out();
  expect_attempts("p0001",
                  {{"invalid", "2", "the solver rejected the point file (exit code 2)"}, {"done", "0", ""}});
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM points WHERE state = 'done'"), "12");
  expect_results_match_parameters();
}

TEST_F(Faults, MultiRankPointsRunUnderMpirunAndTakeAllTheirSlots) {
  // Two ranks per point against two slots: one point at a time, each under mpirun. The grace period
  // leaves mpirun the second or so it takes to end the job after rank 0 has stopped.
  write_campaign(
      campaign({{"solver", {{"ranks", 2}, {"timeout_s", 2.5}}}, {"executor", {{"kill_grace_s", 3}}}}));
  write_plan({{"default", {{"do", "succeed"}}}, {"p0002", {{{"do", "hang"}}, {{"do", "succeed"}}}}});
  const auto o = run(120);
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM points WHERE state = 'done'"), "12");
  // The hang is stopped through mpirun (SIGTERM reaches rank 0, which checkpoints) and retried.
  const auto p0002 = query(
      "SELECT a.outcome, a.message, a.stderr_tail, COALESCE(a.exit_code, 'NULL') FROM attempts a "
      "JOIN points p ON p.id = a.point_id WHERE p.label = 'p0002' ORDER BY a.number");
  ASSERT_EQ(p0002.size(), 2u);
  EXPECT_EQ(p0002[0][0], "timeout");
  EXPECT_EQ(p0002[0][3], "4");  // the ranks got the SIGTERM (mpirun's own SIGTERM handling ends with 1)
  EXPECT_EQ(p0002[0][1], "exceeded timeout_s = 2.5 s");
  EXPECT_NE(p0002[0][2].find("SIGTERM, checkpoint written"), std::string::npos) << p0002[0][2];
  EXPECT_EQ(p0002[1][0], "done");
  // Never two points at once.
  const auto spans = query("SELECT started_at, ended_at FROM attempts ORDER BY started_at");
  ASSERT_EQ(spans.size(), 13u);
  for (size_t i = 1; i < spans.size(); ++i)
    EXPECT_GE(std::stod(spans[i][0]), std::stod(spans[i - 1][1]))
        << "attempts " << i - 1 << " and " << i << " overlap";
  for (int i = 1; i <= kPoints; ++i) EXPECT_EQ(launch_count(label(i)), i == 2 ? 2 : 1) << label(i);
  expect_results_match_parameters();
  expect_no_solver_alive();
}

TEST_F(Faults, AMultiRankSolverKilledAfterTheGracePeriodLeavesNoRankBehind) {
  // mpirun puts each rank in its own process group: SIGKILL must reach them all the same.
  write_campaign(campaign(
      {{"solver", {{"ranks", 2}, {"timeout_s", 1}}}, {"executor", {{"kill_grace_s", 0.2}, {"retries", 0}}}}));
  write_plan({{"default", {{"do", "succeed"}}}, {"p0001", {{"do", "hang"}, {"ignore_sigterm", true}}}});
  const auto o = run(120);
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_EQ(point_state("p0001"), "timeout");
  expect_no_solver_alive();
}

}  // namespace
}  // namespace fsidoe::it

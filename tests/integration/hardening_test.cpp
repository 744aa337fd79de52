// What a solver writes cannot stop `fsidoe run` (bad numbers in result.json, malformed progress, exit and
// pid files, FIFOs and links where files belong), a full device is waited out instead of failing the
// attempts in flight, and what fsidoe creates is its user's alone (issue 12, items 1, 6 and 8).
#include <sys/stat.h>

#include <fstream>
#include <regex>

#include "tests/integration/harness.hpp"
#include "tests/tools/small_filesystem.hpp"

namespace fsidoe::it {
namespace {

using Hardening = EngineTest;

// A converged result.json as the fault solver writes it, with the raw text of its parts.
std::string result_text(const std::string& objectives, const std::string& nondim = "{}",
                        const std::string& cost = R"({"wall_s": 0.1})") {
  return R"({"status": "converged", "objectives": )" + objectives + R"(, "nondim": )" + nondim +
         R"(, "cost": )" + cost + R"(, "solver": {"version": "fault-solver"}})";
}

const std::string kGoodObjectives = R"({"thrust": 0.1, "bending_deg": 1, "twist_deg": 2, "n_fsi": 5})";

json succeed_with(const std::string& result) { return {{"do", "succeed"}, {"result", result}}; }

int count(const std::string& text, const std::string& part) {
  int n = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++n;
  return n;
}

// Every file under `directory` whose name says it is a temporary one, and every empty attempt file.
std::vector<std::string> junk(const fs::path& directory) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(directory)) {
    const std::string name = entry.path().filename();
    const bool attempt_file = name.rfind("attempt-", 0) == 0;
    if (name.find(".tmp") != std::string::npos ||
        (attempt_file && entry.is_regular_file() && fs::file_size(entry.path()) == 0))
      found.push_back(fs::relative(entry.path(), directory));
  }
  return found;
}

unsigned mode(const fs::path& path) { return static_cast<unsigned>(fs::status(path).permissions()) & 0777; }

TEST_F(Hardening, BadNumbersInAResultAreMalformedResultsRetriedAsCrashes) {
  write_plan(
      {{"default", {{"do", "succeed"}}},
       {"p0001", {succeed_with(result_text(R"({"thrust": 1e999, "n_fsi": 5})")), {{"do", "succeed"}}}},
       {"p0002", {succeed_with(result_text(R"({"thrust": -1e999})")), {{"do", "succeed"}}}},
       {"p0003",
        {succeed_with(result_text(kGoodObjectives, "{}", R"({"wall_s": "slow"})")), {{"do", "succeed"}}}},
       {"p0004",
        {succeed_with(result_text(kGoodObjectives, R"({"St": 0.2, "Pi0": 1e999})")), {{"do", "succeed"}}}},
       {"p0005",
        {succeed_with(
             result_text(R"({"thrust": 0.1, "bending_deg": 1, "twist_deg": 2, "n_fsi": 5, "lift": "x"})")),
         {{"do", "succeed"}}}}});
  const auto o = run();
  EXPECT_EQ(o.code, 0) << o.err;
  const std::string malformed = "exit code 0 but result.json is incomplete or malformed: ";
  expect_attempts("p0001",
                  {{"crashed", "0", malformed + "/objectives/thrust: number overflow parsing '1e999'"},
                   {"done", "0", ""}});
  expect_attempts("p0002",
                  {{"crashed", "0", malformed + "/objectives/thrust: number overflow parsing '-1e999'"},
                   {"done", "0", ""}});
  expect_attempts("p0003",
                  {{"crashed", "0", "exit code 0 but result.json: /cost/wall_s is not a non-negative number"},
                   {"done", "0", ""}});
  expect_attempts("p0004", {{"crashed", "0", malformed + "/nondim/Pi0: number overflow parsing '1e999'"},
                            {"done", "0", ""}});
  expect_attempts("p0005", {{"crashed", "0", "exit code 0 but result.json: /objectives/lift is not a number"},
                            {"done", "0", ""}});
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM points WHERE state = 'done'"), std::to_string(kPoints));
  expect_results_match_parameters();
}

TEST_F(Hardening, ABadNumberWrittenIntoAFinishedResultWhileNoRunnerRanIsRetried) {
  // The issue's reproduction: the runner killed, the solvers finish, their results are spoilt, run again.
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}});
  auto first = start_run();
  ASSERT_TRUE(eventually([&] { return launch_count("p0001") == 1 && launch_count("p0002") == 1; }, 20))
      << first->err();
  first->kill9();
  write_plan({{"default", {{"do", "succeed"}}}});
  release();
  for (const char* point : {"p0001", "p0002"})
    ASSERT_TRUE(eventually([&] { return read_text(point_dir(point) / "attempt-1.exit") == "exit 0\n"; }, 20));
  const auto spoil = [&](const char* point, const std::string& pattern, const std::string& value) {
    const auto path = point_dir(point) / "result.json";
    const std::string text = read_text(path);
    std::ofstream(path) << std::regex_replace(text, std::regex(pattern), value);
  };
  spoil("p0001", "\"thrust\": [^,\n]+", "\"thrust\": 1e999");
  spoil("p0002", "\"wall_s\": [^,\n]+", "\"wall_s\": \"slow\"");
  const auto o = run();
  EXPECT_EQ(o.code, 0) << o.err;
  expect_attempts("p0001",
                  {{"crashed", "0",
                    "exit code 0 but result.json is incomplete or malformed: /objectives/thrust: number "
                    "overflow parsing '1e999'"},
                   {"done", "0", ""}});
  expect_attempts("p0002",
                  {{"crashed", "0", "exit code 0 but result.json: /cost/wall_s is not a non-negative number"},
                   {"done", "0", ""}});
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM points WHERE state = 'done'"), std::to_string(kPoints));
  expect_results_match_parameters();
}

TEST_F(Hardening, NothingTheSolverWritesStopsTheRunner) {
  // A timeout and a grace long enough for solvers at niceness 19 on a loaded machine (p0002's test).
  write_campaign(campaign({{"solver", {{"timeout_s", 2.5}}}, {"executor", {{"kill_grace_s", 10}}}}));
  const std::string garbage = "not json\n{\"step\": \"x\"}\n[1, 2]\n{\"t\": 1e999}\n\u00ff\u00fe\n";
  write_plan(
      {{"default", {{"do", "succeed"}}},
       // Malformed progress lines (a 3 MiB one among them) around the valid ones the work prints.
       {"p0001", {{"do", "succeed"}, {"stdout", garbage}, {"long_line", 3 << 20}}},
       // A record that is no exit record does not keep the timeout's SIGTERM from the solver.
       {"p0002", {{{"do", "hang"}, {"write", {{"attempt-1.exit", "exit banana\n"}}}}, {{"do", "succeed"}}}},
       // FIFOs where the runner reads (opened, they would block it for ever) and a link to elsewhere.
       {"p0003", {{{"do", "crash"}, {"code", 0}, {"fifo", {"result.json"}}}, {{"do", "succeed"}}}},
       {"p0004", {{"do", "succeed"}, {"fifo", {"attempt-1.out", "attempt-1.err"}}}},
       {"p0005", {{"do", "succeed"}, {"symlink", {{"history.csv", "/etc/passwd"}}}}},
       // Bytes that are not UTF-8 on stderr: the stderr tail goes into JSON documents.
       {"p0006", {{"do", "succeed"}, {"stderr", "bad \u00ff\u00fe bytes\n"}}}});
  const auto o = run(60);
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM points WHERE state = 'done'"), std::to_string(kPoints));
  EXPECT_EQ(json::parse(scalar("SELECT a.progress FROM attempts a JOIN points p ON p.id = a.point_id "
                               "WHERE p.label = 'p0001'")),
            (json{{"t", json::parse(scalar("SELECT json_extract(a.progress, '$.t') FROM attempts a JOIN "
                                           "points p ON p.id = a.point_id WHERE p.label = 'p0001'"))},
                  {"step", 10},
                  {"steps", 10},
                  {"n_fsi", 4},
                  {"residual", 1e-7}}));
  expect_attempts("p0002", {{"timeout", "4", "exceeded timeout_s = 2.5 s", "SIGTERM, checkpoint written"},
                            {"done", "0", ""}});
  expect_attempts("p0003",
                  {{"crashed", "0", "exit code 0 but result.json is not a regular file"}, {"done", "0", ""}});
  expect_attempts("p0004", {{"done", "0", ""}});
  EXPECT_EQ(scalar("SELECT r.history_path FROM results r JOIN points p ON p.id = r.point_id WHERE p.label = "
                   "'p0005'"),
            "");
  EXPECT_NE(scalar("SELECT a.stderr_tail FROM attempts a JOIN points p ON p.id = a.point_id WHERE p.label = "
                   "'p0006'")
                .find("bad \xef\xbf\xbd\xef\xbf\xbd bytes"),
            std::string::npos);
  expect_no_solver_alive();
}

TEST_F(Hardening, ARewrittenPidFileDoesNotMisleadTheRestartedRunner) {
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}});
  auto first = start_run();
  ASSERT_TRUE(eventually([&] { return launch_count("p0001") == 1 && launch_count("p0002") == 1; }, 20))
      << first->err();
  ASSERT_TRUE(eventually([&] { return progress_events("p0001") > 0 && progress_events("p0002") > 0; }, 20));
  first->kill9();
  // p0001's pid file names another live process (with its right start time), p0002's is garbage.
  Process decoy({"/bin/sleep", "600"}, dir_, {}, dir_ / "decoy.out", dir_ / "decoy.err");
  ASSERT_TRUE(eventually([&] { return start_time(decoy.pid()).has_value(); }, 5));
  std::ofstream(point_dir("p0001") / "attempt-1.pid")
      << decoy.pid() << " " << *start_time(decoy.pid()) << "\n";
  std::ofstream(point_dir("p0002") / "attempt-1.pid") << "garbage\n";
  const int before1 = progress_events("p0001"), before2 = progress_events("p0002");

  auto second = start_run();
  // It follows the real supervisors (found by their command lines) and re-runs neither point.
  ASSERT_TRUE(eventually(
      [&] { return progress_events("p0001") > before1 && progress_events("p0002") > before2; }, 20))
      << second->err();
  EXPECT_EQ(launch_count("p0001"), 1);
  EXPECT_EQ(launch_count("p0002"), 1);
  EXPECT_EQ(launch_count("p0003"), 0);
  release();
  const auto code = second->wait(60);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << second->err();
  expect_complete_with_single_launches();
  EXPECT_TRUE(alive(decoy.pid(), *start_time(decoy.pid()))) << "the decoy was signalled";
}

TEST_F(Hardening, AFullDeviceIsWaitedOutWithoutCountingAgainstRetriesOrLeavingJunk) {
  // The store and the runs on a small device of their own; the campaign, the plan and the runner's output
  // outside it (so that the runner's message can be read).
  testing_tools::SmallFilesystem disk(dir_ / "disk", 8 << 20);
  db_ = dir_ / "disk" / "store.db";
  write_campaign(campaign({{"executor", {{"retries", 0}}}}));  // a counted failure would fail the point
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}});
  auto runner = start_run();
  ASSERT_TRUE(eventually([&] { return launch_count("p0001") == 1 && launch_count("p0002") == 1; }, 20))
      << runner->err();
  disk.fill();
  write_plan({{"default", {{"do", "succeed"}}}});
  release();  // both solvers fail to write their outputs, their supervisors to write their exit records

  const std::string waiting = "waiting for space";
  ASSERT_TRUE(eventually([&] { return runner->err().find(waiting) != std::string::npos; }, 20))
      << runner->err();
  EXPECT_FALSE(runner->wait(3).has_value()) << "the runner exited: " << runner->err();
  EXPECT_EQ(launch_count("p0003"), 0);  // nothing new starts on a full device

  disk.unfill();
  const auto code = runner->wait(60);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << runner->out() << runner->err();
  EXPECT_EQ(count(runner->err(), waiting), 1) << runner->err();  // a warning
  EXPECT_NE(runner->out().find("t: space again, going on\n"), std::string::npos) << runner->out();
  for (const char* point : {"p0001", "p0002"}) {
    expect_attempts(point,
                    {{"no_space", "NULL",
                      "no space left on the device: the attempt's pid file or exit record could not be "
                      "written"},
                     {"done", "0", ""}});
    EXPECT_EQ(scalar(std::string("SELECT attempts FROM points WHERE label = '") + point + "'"), "1");
  }
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM points WHERE state = 'done'"), std::to_string(kPoints));
  EXPECT_EQ(junk(dir_ / "disk"), std::vector<std::string>{});
  stop_solvers();
}

TEST_F(Hardening, TheStoreAndTheRunsAreTheOwnersAlone) {
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}});
  ::umask(022);  // what a shell usually has: fsidoe does not inherit it
  auto runner = start_run();
  ASSERT_TRUE(eventually([&] { return launch_count("p0001") == 1 && launch_count("p0002") == 1; }, 20))
      << runner->err();
  // While it runs, the store's write-ahead log and shared memory exist too.
  for (const auto& file : {db_, fs::path(db_.string() + "-wal"), fs::path(db_.string() + "-shm")})
    EXPECT_EQ(mode(file), 0600u) << file;
  for (const auto& directory : {dir_ / "runs", runs_dir(), point_dir("p0001")})
    EXPECT_EQ(mode(directory), 0700u) << directory;
  release();
  const auto code = runner->wait(60);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << runner->err();
  for (const char* file : {"point.json", "attempt-1.out", "attempt-1.err", "attempt-1.pid", "attempt-1.exit",
                           "result.json", "history.csv"})
    EXPECT_EQ(mode(point_dir("p0001") / file), 0600u) << file;
}

TEST_F(Hardening, UmaskChoosesOtherModes) {
  auto runner = start_run({"--no-serve"}, {"--umask", "027"});
  const auto code = runner->wait(60);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << runner->err();
  EXPECT_EQ(mode(db_), 0640u);
  EXPECT_EQ(mode(dir_ / "runs"), 0750u);
  EXPECT_EQ(mode(point_dir("p0001") / "result.json"), 0640u);
  const auto bad = fsidoe({"--umask", "8", "status", "--db", db_.string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--umask: an octal mask such as 077 or 027, not \"8\""), std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace fsidoe::it

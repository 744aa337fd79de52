// What the command line tells its user besides its results: --version of every binary, the timestamped log
// lines of `run` and `serve` at the levels -q and -v choose, the access log of the server, and the
// FSIDOE_DB and FSIDOE_PORT variables behind --db and --port.
#include <chrono>
#include <cmath>
#include <ctime>
#include <regex>
#include <set>
#include <sstream>

#include "tests/integration/harness.hpp"

namespace fsidoe::it {
namespace {

using CliLogs = EngineTest;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// `text` as a regular expression matching it literally.
std::string literal(const std::string& text) {
  static const std::regex special(R"([.^$|()\[\]{}*+?\\])");
  return std::regex_replace(text, special, R"(\$&)");
}

const std::regex& log_line() {
  static const std::regex line(
      R"(^(\d{4})-(\d\d)-(\d\d)T(\d\d):(\d\d):(\d\d)\.(\d{3})Z (debug|info|warning|error): .+$)");
  return line;
}

// The time of a log line, in seconds since 1970 (UTC).
double log_time(const std::smatch& m) {
  std::tm utc{};
  utc.tm_year = std::stoi(m[1]) - 1900;
  utc.tm_mon = std::stoi(m[2]) - 1;
  utc.tm_mday = std::stoi(m[3]);
  utc.tm_hour = std::stoi(m[4]);
  utc.tm_min = std::stoi(m[5]);
  utc.tm_sec = std::stoi(m[6]);
  return static_cast<double>(::timegm(&utc)) + std::stoi(m[7]) / 1000.0;
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Every line of `text` is a log line of one of `levels`, stamped between `from` and `to` (UTC seconds).
void expect_log_lines(const std::string& text, const std::set<std::string>& levels, double from, double to) {
  for (const auto& line : lines_of(text)) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(line, m, log_line())) << line;
    EXPECT_EQ(levels.count(m[8]), 1u) << line;
    EXPECT_GE(log_time(m), std::floor(from * 1000) / 1000) << line;
    EXPECT_LE(log_time(m), to) << line;
  }
}

// `out` of a run: its log lines first, then the final summary from the line "t: N/12 done, ..." on.
std::pair<std::string, std::string> log_and_summary(const std::string& out) {
  const auto at = out.find("\nt: ");
  if (out.rfind("t: ", 0) == 0) return {"", out};
  if (at == std::string::npos) return {out, ""};
  return {out.substr(0, at + 1), out.substr(at + 1)};
}

TEST_F(CliLogs, EveryBinaryPrintsTheProjectVersionWithItsCommitAndExits0) {
  // Built from this checkout: the commit is there, "-dirty" when tracked files differ from it.
  const bool checkout = fs::exists(fs::path(FSIDOE_SOURCE_DIR) / ".git");
  const std::regex version(std::string("^fsidoe ") + literal(FSIDOE_PROJECT_VERSION) +
                           (checkout ? R"( \(git [0-9a-f]{4,40}(-dirty)?\))" : "") + "\n$");
  const fs::path solver_dir = fs::path(FSI_SOLVE).parent_path();
  for (const std::string& binary :
       {std::string(FSIDOE_BIN), std::string(FSI_SOLVE), (solver_dir / "fsi-solve-ns2d").string()}) {
    Process p({binary, "--version"}, dir_, {}, dir_ / "version.out", dir_ / "version.err");
    EXPECT_EQ(p.wait(30), 0) << binary << ": " << p.err();
    EXPECT_TRUE(std::regex_match(p.out(), version)) << binary << ": " << p.out();
    EXPECT_EQ(p.err(), "") << binary;
  }
}

// A run's lines at each verbosity, with a point that fails (a warning) among eleven that succeed.
TEST_F(CliLogs, ARunLogsTimestampedLinesAndQuietKeepsWarningsAndTheSummaryVerboseAddsTheScheduler) {
  write_plan({{"default", {{"do", "succeed"}}}, {"p0006", {{"do", "invalid"}}}});
  const std::string invalid = "p0006 invalid (attempt 1) the solver rejected the point file (exit code 2)";

  // Normal: info lines on stdout (the header, each start and end), warnings on stderr; then the summary.
  double from = now_s();
  auto normal = start_run({"--no-serve"});
  ASSERT_EQ(normal->wait(60), 1);  // a point failed
  double to = now_s();
  auto [log, summary] = log_and_summary(normal->out());
  expect_log_lines(log, {"info"}, from, to);
  expect_log_lines(normal->err(), {"warning"}, from, to);
  EXPECT_EQ(lines_of(untimed(log)).front(),
            "info: t: 12 points, 0 done already, 2 slots, 1 rank(s) per point");
  EXPECT_NE(untimed(log).find("info: p0001 started (attempt 1)\n"), std::string::npos) << log;
  EXPECT_TRUE(
      std::regex_search(untimed(log), std::regex(R"(\ninfo: p0001 done \(attempt 1, \S+ s\) thrust=)")))
      << log;
  EXPECT_EQ(untimed(normal->err()), "warning: " + invalid + "\n");
  EXPECT_EQ(summary.rfind("t: 11/12 done, 1 failed, 0 timeout, 0 cancelled\nstore: ", 0), 0u) << summary;
  EXPECT_NE(summary.find("\ndashboard: fsidoe serve --db "), std::string::npos) << summary;

  // Quiet: the warning and the summary only.
  fs::remove(db_);
  fs::remove_all(runs_dir());
  from = now_s();
  auto quiet = start_run({"--no-serve", "-q"});
  ASSERT_EQ(quiet->wait(60), 1);
  to = now_s();
  EXPECT_EQ(quiet->out().rfind("t: 11/12 done, 1 failed, 0 timeout, 0 cancelled\nstore: ", 0), 0u)
      << quiet->out();
  EXPECT_EQ(quiet->out().find("info: "), std::string::npos) << quiet->out();
  expect_log_lines(quiet->err(), {"warning"}, from, to);
  EXPECT_EQ(untimed(quiet->err()), "warning: " + invalid + "\n");

  // Verbose: the scheduler's detail of each dispatch and finish besides.
  fs::remove(db_);
  fs::remove_all(runs_dir());
  from = now_s();
  auto verbose = start_run({"--no-serve", "--verbose"});
  ASSERT_EQ(verbose->wait(60), 1);
  to = now_s();
  std::tie(log, summary) = log_and_summary(verbose->out());
  expect_log_lines(log, {"debug", "info"}, from, to);
  const std::string point_dir_1 = literal(point_dir("p0001").string());
  EXPECT_TRUE(
      std::regex_search(untimed(log), std::regex("\ndebug: p0001 attempt 1 dispatched to local on \\S+: pid "
                                                 "[0-9]+, 1 rank\\(s\\), [12]/2 slots in use, "
                                                 "timeout 30 s: \\S+fsidoe-fault-solver " +
                                                 point_dir_1 + "/point.json --out " + point_dir_1 + "\n")))
      << log;
  EXPECT_TRUE(std::regex_search(
      untimed(log), std::regex("\ndebug: p0001 attempt 1 finished: exit code 0; result.json valid; done, "
                               "the point is done, solver wall time \\S+ s\n")))
      << log;
  EXPECT_NE(
      untimed(log).find("\ndebug: p0006 attempt 1 finished: exit code 2; no valid result.json; invalid, the "
                        "point is failed\n"),
      std::string::npos)
      << log;
  EXPECT_EQ(untimed(verbose->err()), "warning: " + invalid + "\n");
  EXPECT_EQ(summary.rfind("t: 11/12 done, 1 failed", 0), 0u) << summary;

  // One level or the other.
  const auto both = fsidoe({"run", campaign_file_.string(), "--db", db_.string(), "-q", "-v"});
  EXPECT_EQ(both.code, 2);
  EXPECT_EQ(both.err.rfind("--verbose excludes --quiet", 0), 0u) << both.err;
}

// Where `fsidoe serve` says it serves.
std::optional<int> served_port(const std::string& out) {
  static const std::regex serving(R"(info: serving http://127\.0\.0\.1:([0-9]+) )");
  std::smatch m;
  if (!std::regex_search(out, m, serving)) return std::nullopt;
  return std::stoi(m[1]);
}

TEST_F(CliLogs, TheAccessLogHasALinePerRequestFlushedAsItIsAnswered) {
  write_plan({{"default", {{"do", "succeed"}}}});
  ASSERT_EQ(run().code, 0);
  const fs::path access = dir_ / "access.log";
  const double from = now_s();
  Process serve(
      {FSIDOE_BIN, "serve", "--db", db_.string(), "--port", "0", "--access-log", access.string(), "-v"}, dir_,
      {}, dir_ / "serve.out", dir_ / "serve.err");
  std::optional<int> port;
  ASSERT_TRUE(eventually([&] { return (port = served_port(serve.out())).has_value(); }, 20))
      << serve.out() << serve.err();
  EXPECT_NE(serve.out().find("; access log " + access.string() + "\n"), std::string::npos) << serve.out();

  const auto campaigns = http_get("127.0.0.1", *port, "/api/campaigns");
  const auto missing = http_get("127.0.0.1", *port, "/api/campaigns/nope?state=done");
  const auto page = http_get("127.0.0.1", *port, "/");
  ASSERT_TRUE(campaigns && missing && page);
  EXPECT_EQ(missing->status, 404);
  // Each line is in the file once its answer is out, while the server still runs.
  std::vector<std::string> lines;
  ASSERT_TRUE(eventually([&] { return (lines = lines_of(read_text(access))).size() == 3; }, 5))
      << read_text(access);
  const double to = now_s();
  const std::regex entry(
      R"(^(\d{4})-(\d\d)-(\d\d)T(\d\d):(\d\d):(\d\d)\.(\d{3})Z (GET) (\S+) ([0-9]{3}) ([0-9]+) ([0-9]+\.[0-9]{3})$)");
  const std::vector<std::pair<std::string, int>> expected = {
      {"/api/campaigns", 200}, {"/api/campaigns/nope?state=done", 404}, {"/", 200}};
  const std::vector<std::size_t> bodies = {campaigns->body.size(), missing->body.size(), page->body.size()};
  // A line is written once its answer's last byte is out, on the connection's worker: the client may
  // have its answer and send the next request first, so the lines may come in any order.
  std::vector<bool> seen(expected.size(), false);
  for (const std::string& line : lines) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(line, m, entry)) << line;
    EXPECT_GE(log_time(m), std::floor(from * 1000) / 1000) << line;
    EXPECT_LE(log_time(m), to) << line;
    std::size_t i = 0;
    while (i < expected.size() && expected[i].first != m[9]) ++i;
    ASSERT_LT(i, expected.size()) << line;
    EXPECT_FALSE(seen[i]) << line;
    seen[i] = true;
    EXPECT_EQ(std::stoi(m[10]), expected[i].second) << line;
    // The bytes sent: the answer's head and its body.
    EXPECT_GT(std::stoul(m[11]), bodies[i]) << line;
    EXPECT_LT(std::stoul(m[11]), bodies[i] + 1024) << line;
    EXPECT_LT(std::stod(m[12]), 5000.0) << line;
  }
  // -v shows each request too, as a debug line (less the time: the log line has its own).
  EXPECT_NE(untimed(serve.out()).find("\ndebug: GET /api/campaigns/nope?state=done 404 "), std::string::npos)
      << serve.out();

  // Off by default: a server without --access-log writes no such file.
  Process plain({FSIDOE_BIN, "serve", "--db", db_.string(), "--port", "0"}, dir_, {}, dir_ / "plain.out",
                dir_ / "plain.err");
  ASSERT_TRUE(eventually([&] { return (port = served_port(plain.out())).has_value(); }, 20)) << plain.err();
  ASSERT_TRUE(http_get("127.0.0.1", *port, "/api/campaigns"));
  EXPECT_EQ(untimed(plain.out()).find("debug: "), std::string::npos) << plain.out();
  EXPECT_EQ(plain.out().find("access log"), std::string::npos) << plain.out();

  // A file that cannot be opened is an error naming it.
  const auto refused = fsidoe(
      {"serve", "--db", db_.string(), "--port", "0", "--access-log", (dir_ / "no" / "such.log").string()});
  EXPECT_EQ(refused.code, 1);
  EXPECT_EQ(untimed(refused.err), "error: cannot open the access log " + (dir_ / "no" / "such.log").string() +
                                      ": No such file or directory\n");
}

TEST_F(CliLogs, FsidoeDbAndFsidoePortStandForTheFlagsWhichWinOverThem) {
  write_plan({{"default", {{"do", "succeed"}}}});
  ASSERT_EQ(run().code, 0);
  const std::string with_db = "FSIDOE_DB=" + db_.string();

  // FSIDOE_DB: the store of every command with --db when it has none; --db wins.
  Process status({FSIDOE_BIN, "status", "--json"}, dir_, {with_db}, dir_ / "status.out", dir_ / "status.err");
  ASSERT_EQ(status.wait(30), 0) << status.err();
  EXPECT_EQ(json::parse(status.out()).at("campaigns").at(0).at("done"), 12);
  const std::string elsewhere = (dir_ / "elsewhere.db").string();
  Process flag({FSIDOE_BIN, "status", "--db", elsewhere}, dir_, {with_db}, dir_ / "flag.out",
               dir_ / "flag.err");
  EXPECT_EQ(flag.wait(30), 2);
  EXPECT_EQ(flag.err(), "error: no store at " + elsewhere + " (run a campaign first, or give --db)\n");

  // FSIDOE_PORT: the port of `serve` (and `run`) without --port; 0 is any free one, not the default 8080.
  Process serve({FSIDOE_BIN, "serve"}, dir_, {with_db, "FSIDOE_PORT=0"}, dir_ / "serve.out",
                dir_ / "serve.err");
  std::optional<int> port;
  ASSERT_TRUE(eventually([&] { return (port = served_port(serve.out())).has_value(); }, 20)) << serve.err();
  EXPECT_NE(*port, 8080);
  const auto reply = http_get("127.0.0.1", *port, "/api/campaigns/t");
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(json::parse(reply->body).at("name"), "t");  // the store FSIDOE_DB names
  // --port wins: a port held here is what it tries, whatever FSIDOE_PORT says.
  const HeldPort held;
  ASSERT_TRUE(held.held());
  Process taken({FSIDOE_BIN, "serve", "--port", std::to_string(held.port())}, dir_,
                {with_db, "FSIDOE_PORT=0"}, dir_ / "taken.out", dir_ / "taken.err");
  EXPECT_EQ(taken.wait(30), 1);
  EXPECT_EQ(untimed(taken.err()),
            "error: cannot listen on 127.0.0.1:" + std::to_string(held.port()) + " (in use?)\n");

  // A bad FSIDOE_PORT is an error naming the variable, where the port is needed; --port makes it moot.
  for (const std::string& bad : std::vector<std::string>{"80x", "65536", "-1", " 8080"}) {
    Process refused({FSIDOE_BIN, "serve"}, dir_, {with_db, "FSIDOE_PORT=" + bad}, dir_ / "bad.out",
                    dir_ / "bad.err");
    EXPECT_EQ(refused.wait(30), 2) << bad;
    EXPECT_EQ(refused.err(),
              "error: FSIDOE_PORT=\"" + bad + "\" is not a port number (0 to 65535; 0: any free port)\n");
    EXPECT_EQ(refused.out(), "");
  }
  Process run_refused({FSIDOE_BIN, "run", campaign_file_.string(), "--solver", FAULT_SOLVER}, dir_,
                      {with_db, "FSIDOE_PORT=http"}, dir_ / "run.out", dir_ / "run.err");
  EXPECT_EQ(run_refused.wait(30), 2);
  EXPECT_EQ(run_refused.err(),
            "error: FSIDOE_PORT=\"http\" is not a port number (0 to 65535; 0: any free port)\n");
  Process no_serve({FSIDOE_BIN, "run", campaign_file_.string(), "--solver", FAULT_SOLVER, "--no-serve", "-q"},
                   dir_, {with_db, "FSIDOE_PORT=http"}, dir_ / "no-serve.out", dir_ / "no-serve.err");
  EXPECT_EQ(no_serve.wait(30), 0) << no_serve.err();
  EXPECT_EQ(no_serve.out().rfind("t: 12/12 done", 0), 0u) << no_serve.out();  // the store FSIDOE_DB names
  Process flag_port({FSIDOE_BIN, "serve", "--port", "0"}, dir_, {with_db, "FSIDOE_PORT=http"},
                    dir_ / "fp.out", dir_ / "fp.err");
  EXPECT_TRUE(eventually([&] { return served_port(flag_port.out()).has_value(); }, 20)) << flag_port.err();
}

}  // namespace
}  // namespace fsidoe::it

// The server's writing endpoints against real runners: POST /api/campaigns and .../retry start `fsidoe
// run` (the real one, with the real solver), and POST .../cancel signals the solvers of a runner that died.
#include "web/runner.hpp"

#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "engine/scheduler/run_lock.hpp"
#include "engine/store/layout.hpp"
#include "engine/store/store.hpp"
#include "tests/unit/engine/campaign_fixture.hpp"
#include "web/server.hpp"
#include "web/token.hpp"

using namespace fsidoe;
using nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

class RunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory = fs::path(testing::TempDir()) / ("web-runner-" + std::to_string(::getpid()));
    fs::remove_all(directory);
    fs::create_directories(directory);
    db = (directory / "fsidoe.db").string();
    store::Store create(db);
    web::ServerOptions options;
    options.db = db;
    options.port = 0;
    options.threads = 4;
    options.solver = {FSI_SOLVE_EXECUTABLE};
    options.runner = {FSIDOE_EXECUTABLE, FSI_SOLVE_EXECUTABLE};
    server.emplace(options);
    server->start();
    client.emplace("127.0.0.1", server->port());
    client->set_read_timeout(10);
    bearer = {{"Authorization", "Bearer " + web::load_or_create_token(db)}};
  }
  void TearDown() override {
    // Runners left behind (a failed expectation) must not outlive the test: cancel stops them.
    for (const auto& name : {"quick", "slow"})
      client->Post(("/api/campaigns/" + std::string(name) + "/cancel").c_str(), bearer, "",
                   "application/json");
    wait_for(
        "no runner holds \"slow\"", [&] { return lock_free("slow"); }, 20);
    // A runner started just before the cancel may not hold the lock yet: it finds nothing to run and
    // exits, but it writes under the directory until then.
    for (const pid_t pid : runners)
      wait_for(
          "runner " + std::to_string(pid) + "'s exit", [&] { return ::kill(pid, 0) != 0 && errno == ESRCH; },
          20);
    server.reset();
    fs::remove_all(directory);
  }

  // Nine points over (St, h_s*) with `cycles` of the plunge each: 1 cycle is a few milliseconds of
  // solver time, 40 cycles several seconds.
  static json campaign(const std::string& name, int cycles) {
    auto c = reference_campaign();
    c["name"] = name;
    c["design"] = {{"method", "fccd"}, {"training_points", 9}, {"test_points", 0}, {"seed", 1}};
    c["solver"]["fluid"] = {{"model", "panel2d"}, {"panels", cycles > 1 ? 40 : 10}};
    c["solver"]["structure"] = {{"model", "beam"}, {"elements", cycles > 1 ? 40 : 6}};
    c["solver"]["coupling"] = {{"method", "iqn-ils"}, {"tolerance", 1e-6}, {"max_iterations", 200}};
    c["solver"]["time"] = {
        {"cycles", cycles}, {"steps_per_cycle", cycles > 1 ? 200 : 20}, {"average_last_cycles", 1}};
    // No retries: a crash of the real solver must fail the test, not be absorbed.
    c["executor"] = {{"backend", "local"}, {"slots", 1}, {"retries", 0}};
    c["objectives"] = {"thrust", "n_fsi"};
    return c;
  }

  json post(const std::string& path, const std::string& body, int expected_status) {
    auto response = client->Post(path.c_str(), bearer, body, "application/json");
    EXPECT_TRUE(response) << path;
    if (!response) return {};
    EXPECT_EQ(response->status, expected_status) << path << ": " << response->body;
    auto answer = json::parse(response->body);
    if (answer.contains("runner") && answer["runner"].contains("pid"))
      runners.push_back(static_cast<pid_t>(answer["runner"]["pid"].get<long>()));
    return answer;
  }
  json get(const std::string& path) {
    auto response = client->Get(path.c_str());
    EXPECT_TRUE(response && response->status == 200) << path;
    return response ? json::parse(response->body) : json();
  }

  template <class Predicate>
  static void wait_for(const std::string& what, Predicate done, double seconds) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (!done()) {
      ASSERT_LT(Clock::now(), end) << "timed out waiting for " << what;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  // Whether the campaign's run lock is free: its runner, if it had one, has exited.
  bool lock_free(const std::string& name) const {
    const auto runs = store::RunsLayout::beside(db);
    if (!fs::exists(runs.campaign(name))) return true;
    return scheduler::RunLock(runs.lock(name)).held();
  }

  // The first running point whose solver is under way (it reported a step): its label and attempt number.
  std::pair<std::string, int> running_point(const std::string& name) {
    std::pair<std::string, int> found;
    wait_for(
        "a running solver",
        [&] {
          const auto running = get("/api/campaigns/" + name + "/points?state=running");
          for (const auto& p : running["points"]) {
            const auto point = get("/api/campaigns/" + name + "/points/" + p["id"].get<std::string>());
            const auto& last = point["attempts"].back();
            if (last["outcome"] == "running" && last["pid"].is_number() &&
                last["progress"].contains("step")) {
              found = {point["id"], last["number"]};
              return true;
            }
          }
          return false;
        },
        20);
    return found;
  }

  fs::path directory;
  std::string db;
  std::optional<web::Server> server;
  std::optional<httplib::Client> client;
  httplib::Headers bearer;
  std::vector<pid_t> runners;  // every runner a post started, to be waited for before the directory goes
};

TEST_F(RunnerTest, APostedCampaignIsRunToTheEndByTheRunnerItStarts) {
  const auto created = post("/api/campaigns", campaign("quick", 1).dump(), 201);
  ASSERT_EQ(created["runner"]["started"], true) << created.dump();
  EXPECT_GT(created["runner"]["pid"].get<long>(), 0);
  const fs::path log = created["runner"]["log"].get<std::string>();
  EXPECT_EQ(log, fs::path(directory / "runs" / "quick" / "runner.log"));
  // Whatever it runs, one runner: a second post while it runs starts none. (Its points take milliseconds
  // of solver time, too short to see one report progress; the runner holds the lock from its first
  // point to its end.)
  wait_for(
      "a point started", [&] { return get("/api/campaigns/quick")["counts"]["running"] == 1; }, 20);
  EXPECT_EQ(post("/api/campaigns", campaign("quick", 1).dump(), 200)["runner"],
            json({{"started", false}, {"reason", "a runner is already running the campaign"}}));
  json counts;
  wait_for(
      "the campaign done",
      [&] {
        counts = get("/api/campaigns/quick")["counts"];
        return counts["done"] == 9;
      },
      30);
  wait_for(
      "the runner's exit", [&] { return lock_free("quick"); }, 10);
  std::ifstream in(log);
  const std::string output((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(output.find("quick: 9/9 done"), std::string::npos) << output;
  EXPECT_EQ(post("/api/campaigns", campaign("quick", 1).dump(), 200)["runner"],
            json({{"started", false}, {"reason", "no point is pending or running"}}));
}

TEST_F(RunnerTest, CancelStopsTheSolversOfARunnerThatDied) {
  const auto created = post("/api/campaigns", campaign("slow", 40).dump(), 201);
  ASSERT_EQ(created["runner"]["started"], true) << created.dump();
  const auto [label, attempt] = running_point("slow");
  // kill -9 of the runner: the solver lives on under its supervisor, with nobody to stop it.
  ASSERT_EQ(::kill(static_cast<pid_t>(created["runner"]["pid"].get<long>()), SIGKILL), 0);
  wait_for(
      "the runner's death", [&] { return lock_free("slow"); }, 10);
  const auto cancelled = post("/api/campaigns/slow/cancel", "", 200);
  EXPECT_EQ(cancelled["runner_alive"], false);
  EXPECT_EQ(cancelled["terminated"], 1);
  EXPECT_EQ(cancelled["cancelled"], 8);
  // SIGTERM: the solver checkpoints and exits 4, which its supervisor records.
  const auto exit_file =
      directory / "runs" / "slow" / label / ("attempt-" + std::to_string(attempt) + ".exit");
  wait_for(
      "the solver's exit", [&] { return fs::exists(exit_file); }, 10);
  std::ifstream in(exit_file);
  std::string status;
  std::getline(in, status);
  EXPECT_EQ(status, "exit 4");
  // Retrying a cancelled point starts a runner again.
  const auto other = get("/api/campaigns/slow/points?state=cancelled")["points"][0]["id"].get<std::string>();
  const auto retried = post("/api/campaigns/slow/points/" + other + "/retry", "", 200);
  EXPECT_EQ(retried["state"], "pending");
  EXPECT_EQ(retried["runner"]["started"], true) << retried.dump();
}

TEST_F(RunnerTest, CancelLeavesALiveRunnersSolversToIt) {
  post("/api/campaigns", campaign("slow", 40).dump(), 201);
  running_point("slow");
  const auto cancelled = post("/api/campaigns/slow/cancel", "", 200);
  EXPECT_EQ(cancelled["runner_alive"], true);
  EXPECT_EQ(cancelled["terminated"], 0);
  // The runner sees the cancel in the store, stops its solver and exits.
  wait_for(
      "the runner's exit", [&] { return lock_free("slow"); }, 20);
  EXPECT_EQ(get("/api/campaigns/slow")["counts"]["running"], 0);
}

// The fsidoe command line as a user meets it: validation before anything is written, a changed campaign
// refused, the machine-readable shapes of `design`, `export` and `status`, and `run` serving the store
// while it runs (the default, without --no-serve).
#include <cmath>
#include <fstream>
#include <iomanip>
#include <regex>
#include <set>
#include <sstream>

#include "tests/integration/harness.hpp"

namespace fsidoe::it {
namespace {

using Cli = EngineTest;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Where `fsidoe run` says it serves: "TIME info: serving http://ADDRESS:PORT (...)" on its stdout.
struct Served {
  std::string address;
  int port = 0;
};
std::optional<Served> served_at(const std::string& out) {
  static const std::regex serving(R"(^info: serving http://([0-9.]+):([0-9]+)/? \(writing endpoints: )");
  std::smatch m;
  for (const auto& line : lines(untimed(out)))
    if (std::regex_search(line, m, serving)) return Served{m[1], std::stoi(m[2])};
  return std::nullopt;
}

std::vector<std::string> split(const std::string& line) {
  // No field here holds a quoted comma; a trailing empty field counts.
  std::vector<std::string> fields(1);
  for (char c : line) {
    if (c == ',')
      fields.emplace_back();
    else
      fields.back() += c;
  }
  return fields;
}

TEST_F(Cli, AnInvalidCampaignExits2NamingThePathAndCreatesNoStore) {
  auto c = campaign();
  c["variables"][1]["min"] = -1e-4;
  write_campaign(c);
  const std::string expected =
      "error: " + campaign_file_.string() + ": /variables/1/min: must be > 0 for \"scale\": \"log\"\n";
  const auto o = run();
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, expected);
  EXPECT_FALSE(fs::exists(db_));
  EXPECT_FALSE(fs::exists(dir_ / "runs"));
  const auto d = fsidoe({"design", campaign_file_.string()});
  EXPECT_EQ(d.code, 2);
  EXPECT_EQ(d.err, expected);
  EXPECT_EQ(d.out, "");

  // An unknown key, with a did-you-mean.
  c = campaign();
  c["executor"]["slot"] = 2;
  write_campaign(c);
  const auto u = run();
  EXPECT_EQ(u.code, 2);
  EXPECT_EQ(u.err, "error: " + campaign_file_.string() +
                       ": /executor/slot: unknown key (did you mean \"slots\"?)\n");
  EXPECT_FALSE(fs::exists(db_));
}

TEST_F(Cli, SolverSettingsTheSolverRejectsExit2UnderSolverAndCreateNoStore) {
  // The solver's settings check (`SOLVER --check POINT.json`) names paths in the point file.
  write_plan({{"check", {"/coupling/omega0: must be in (0, 1]", "/time/cycles: must be > 0"}}});
  const auto o = run();
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, "error: " + campaign_file_.string() + ": /solver/coupling/omega0: must be in (0, 1]\n" +
                       "error: " + campaign_file_.string() + ": /solver/time/cycles: must be > 0\n");
  EXPECT_FALSE(fs::exists(db_));
  EXPECT_FALSE(fs::exists(dir_ / "runs"));
}

TEST_F(Cli, AChangedCampaignUnderTheSameNameIsRefusedAndTheSameOneResumes) {
  const auto first = run();
  ASSERT_EQ(first.code, 0) << first.err;

  write_campaign(campaign({{"design", {{"seed", 2}}}, {"executor", {{"slots", 1}}}}));
  const auto changed = run();
  EXPECT_EQ(changed.code, 2);
  EXPECT_EQ(
      changed.err,
      "error: campaign \"t\" is already in the store with a different definition; changed: /design/seed, "
      "/executor/slots (use another name or another --db)\n");

  // The original file again: nothing left to do, nothing launched again.
  write_campaign(campaign());
  const auto again = run();
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("t: 12 points, 12 done already, 2 slots, 1 rank(s) per point\n"),
            std::string::npos)
      << again.out;
  expect_complete_with_single_launches();
}

// What the store refuses (no such point, one that cannot be retried) is the user's to fix: exit 2. A store
// file that is not a database is a fault, not invalid input: exit 1, with SQLite's own words.
TEST_F(Cli, ARefusedRequestExits2AndAFaultOfTheStoreFileExits1) {
  const auto first = run();
  ASSERT_EQ(first.code, 0) << first.err;
  const auto missing = fsidoe({"retry", "t", "--point", "p9999", "--db", db_.string()});
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(missing.err, "error: no point p9999 in this campaign\n");
  const auto done = fsidoe({"retry", "t", "--point", "p0001", "--db", db_.string()});
  EXPECT_EQ(done.code, 2);
  EXPECT_EQ(done.err,
            "error: point p0001 is done: only failed, timeout or cancelled points can be retried\n");

  const auto garbage = dir_ / "garbage.db";
  { std::ofstream(garbage) << std::string(4096, 'x'); }
  const std::string fault = "error: file is not a database (in: PRAGMA journal_mode = WAL)\n";
  for (const std::vector<std::string>& command : {std::vector<std::string>{"retry", "t"},
                                                  {"retry", "t", "--point", "p0001"},
                                                  {"pause", "t"},
                                                  {"cancel", "t"},
                                                  {"status"}}) {
    auto args = command;
    args.insert(args.end(), {"--db", garbage.string()});
    const auto o = fsidoe(args);
    EXPECT_EQ(o.code, 1) << command.front();
    EXPECT_EQ(o.err, fault) << command.front();
  }
}

TEST_F(Cli, DesignPrintsEveryPointInEachFormatWithoutStoringAnything) {
  const auto j = fsidoe({"design", campaign_file_.string(), "--format", "json"});
  ASSERT_EQ(j.code, 0) << j.err;
  const auto design = json::parse(j.out);
  ASSERT_EQ(design.at("points").size(), 12u);
  std::set<std::string> ids;
  int train = 0, test = 0;
  for (const auto& p : design["points"]) {
    SCOPED_TRACE(p.dump());
    ids.insert(p.at("id").get<std::string>());
    (p.at("role") == "train" ? train : test) += 1;
    EXPECT_TRUE(p.at("role") == "train" || p.at("role") == "test");
    // physical holds every parameter, design variables included; scaled is log10 for a log variable.
    for (const char* name : {"Re", "rho_star", "h_a_star", "nu", "E_star", "St", "h_s_star"})
      EXPECT_TRUE(p.at("physical").contains(name)) << name;
    EXPECT_EQ(p.at("scaled").size(), 2u);
    EXPECT_DOUBLE_EQ(p["scaled"].at("St").get<double>(), p["physical"]["St"].get<double>());
    EXPECT_NEAR(p["scaled"].at("h_s_star").get<double>(), std::log10(p["physical"]["h_s_star"].get<double>()),
                1e-12);
    EXPECT_GE(p["physical"]["St"].get<double>(), 0.075);
    EXPECT_LE(p["physical"]["St"].get<double>(), 0.4);
    for (const char* name : {"gamma_fsi", "gamma_thrust", "Pi0", "Pi1", "k"})
      EXPECT_TRUE(p.at("nondim").contains(name)) << name;
  }
  EXPECT_EQ(ids, (std::set<std::string>{"p0001", "p0002", "p0003", "p0004", "p0005", "p0006", "p0007",
                                        "p0008", "p0009", "p0010", "p0011", "p0012"}));
  EXPECT_EQ(train, 10);
  EXPECT_EQ(test, 2);

  const auto csv = fsidoe({"design", campaign_file_.string(), "--format", "csv"});
  ASSERT_EQ(csv.code, 0) << csv.err;
  const auto rows = lines(csv.out);
  ASSERT_EQ(rows.size(), 13u);
  const auto header = split(rows[0]);
  for (const char* column :
       {"id", "role", "scaled_St", "scaled_h_s_star", "St", "h_s_star", "Re", "gamma_fsi", "gamma_thrust"})
    EXPECT_NE(std::find(header.begin(), header.end(), column), header.end()) << column;
  EXPECT_EQ(header[0], "id");
  for (size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(split(rows[i]).size(), header.size()) << rows[i];
  EXPECT_EQ(split(rows[1])[0], "p0001");

  const auto table = fsidoe({"design", campaign_file_.string()});
  ASSERT_EQ(table.code, 0) << table.err;
  const auto table_rows = lines(table.out);
  ASSERT_EQ(table_rows.size(), 14u);  // a title, a header, 12 points
  EXPECT_EQ(table_rows[0], "t: 12 points (case plunging_airfoil)");
  EXPECT_EQ(table_rows[2].rfind("p0001", 0), 0u);

  // Reproducible, and nothing stored anywhere (not even ./fsidoe.db in the working directory).
  EXPECT_EQ(fsidoe({"design", campaign_file_.string(), "--format", "json"}).out, j.out);
  EXPECT_FALSE(fs::exists(dir_ / "fsidoe.db"));
  EXPECT_FALSE(fs::exists(db_));
  EXPECT_FALSE(fs::exists(dir_ / "runs"));
}

TEST_F(Cli, ExportAndStatusGiveEveryPointWithItsStateAndObjectives) {
  const auto none = fsidoe({"status", "--db", db_.string()});
  EXPECT_EQ(none.code, 2);
  EXPECT_EQ(none.err, "error: no store at " + db_.string() + " (run a campaign first, or give --db)\n");

  write_plan({{"default", {{"do", "succeed"}}}, {"p0005", {{"do", "diverge"}}}});
  ASSERT_EQ(run().code, 1);

  const auto st = fsidoe({"status", "--db", db_.string(), "--json"});
  ASSERT_EQ(st.code, 0) << st.err;
  const auto status = json::parse(st.out).at("campaigns");
  ASSERT_EQ(status.size(), 1u);
  EXPECT_EQ(status[0].at("campaign"), "t");
  EXPECT_EQ(status[0].at("state"), "active");
  EXPECT_EQ(status[0].at("total"), 12);
  EXPECT_EQ(status[0].at("done"), 11);
  EXPECT_EQ(status[0].at("failed"), 1);
  for (const char* zero : {"pending", "running", "timeout", "cancelled"})
    EXPECT_EQ(status[0].at(zero), 0) << zero;

  const auto ej = fsidoe({"export", "--db", db_.string(), "--format", "json"});
  ASSERT_EQ(ej.code, 0) << ej.err;
  const auto exported = json::parse(ej.out);
  EXPECT_EQ(exported.at("campaign"), "t");
  ASSERT_EQ(exported.at("points").size(), 12u);
  // The design's points are the stored ones, parameter for parameter.
  const auto design = json::parse(fsidoe({"design", campaign_file_.string(), "--format", "json"}).out);
  for (size_t i = 0; i < 12; ++i) {
    const auto& p = exported["points"][i];
    SCOPED_TRACE(p.dump());
    EXPECT_EQ(p.at("id"), label(static_cast<int>(i) + 1));
    EXPECT_EQ(p.at("role"), design["points"][i]["role"]);
    EXPECT_EQ(p.at("physical"), design["points"][i]["physical"]);
    EXPECT_EQ(p.at("attempts"), 1);
    EXPECT_TRUE(p.at("nondim").is_object());
    if (p["id"] == "p0005") {
      EXPECT_EQ(p.at("state"), "failed");
      EXPECT_EQ(p.at("objectives"), json::object());
      EXPECT_TRUE(p.at("wall_s").is_null());
      continue;
    }
    EXPECT_EQ(p.at("state"), "done");
    const double St = p["physical"]["St"], h = p["physical"]["h_s_star"];
    EXPECT_DOUBLE_EQ(p.at("objectives").at("thrust").get<double>(), St * h * 1e3);
    EXPECT_DOUBLE_EQ(p["objectives"].at("n_fsi").get<double>(), 4 + St);
    EXPECT_GE(p.at("wall_s").get<double>(), 0.0);
  }

  const auto ec = fsidoe({"export", "--db", db_.string(), "--format", "csv"});
  ASSERT_EQ(ec.code, 0) << ec.err;
  const auto rows = lines(ec.out);
  ASSERT_EQ(rows.size(), 13u);
  const auto header = split(rows[0]);
  ASSERT_GE(header.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(header.begin(), header.begin() + 4),
            (std::vector<std::string>{"id", "role", "state", "attempts"}));
  for (const char* column : {"St", "h_s_star", "thrust", "bending_deg", "twist_deg", "n_fsi", "wall_s"})
    EXPECT_NE(std::find(header.begin(), header.end(), column), header.end()) << column;
  const auto column = [&](const char* name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto fields = split(rows[i]);
    ASSERT_EQ(fields.size(), header.size()) << rows[i];
    EXPECT_EQ(fields[0], label(static_cast<int>(i)));
    EXPECT_EQ(fields[column("state")], i == 5 ? "failed" : "done");
    if (i == 5) {
      EXPECT_EQ(fields[column("thrust")], "");
    } else {
      EXPECT_DOUBLE_EQ(std::stod(fields[column("thrust")]),
                       std::stod(fields[column("St")]) * std::stod(fields[column("h_s_star")]) * 1e3);
    }
  }
}

TEST_F(Cli, StatusDuringARunShowsTheRunningPointsWithTheirProgress) {
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}});
  auto runner = start_run();
  // Each held solver has printed its ten progress lines; the runner stores the last one it parsed.
  json status;
  const bool shown = eventually(
      [&] {
        const auto st = fsidoe({"status", "--db", db_.string(), "--json"});
        if (st.code != 0) return false;  // no store yet
        const auto campaigns = json::parse(st.out).at("campaigns");
        if (campaigns.empty()) return false;  // not registered yet
        status = campaigns[0];
        const auto& running = status.at("running_points");
        return running.size() == 2 && running[0].at("progress").value("step", 0) == 10 &&
               running[1].at("progress").value("step", 0) == 10;
      },
      20);
  ASSERT_TRUE(shown) << status.dump(2);
  EXPECT_EQ(status.at("running"), 2);
  EXPECT_EQ(status.at("pending"), 10);
  EXPECT_EQ(status.at("running_points")[0].at("id"), "p0001");
  EXPECT_EQ(status.at("running_points")[1].at("id"), "p0002");
  EXPECT_EQ(status.at("running_points")[0].at("attempt"), 1);
  EXPECT_EQ(status.at("running_points")[0].at("progress").at("steps"), 10);

  const auto text = fsidoe({"status", "--db", db_.string()});
  EXPECT_EQ(text.out,
            "t (active): 0/12 done, 2 running, 10 pending, 0 failed, 0 timeout, 0 cancelled\n"
            "  p0001 attempt 1: step 10/10\n"
            "  p0002 attempt 1: step 10/10\n");
  release();
  const auto code = runner->wait(60);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << runner->err();
}

// The campaign's counts as the server reports them while the run goes (nothing while it does not answer).
std::optional<json> served_campaign(const Served& at) {
  const auto reply = http_get(at.address, at.port, "/api/campaigns/t");
  if (!reply || reply->status != 200) return std::nullopt;
  return json::parse(reply->body);
}

TEST_F(Cli, ARunServesTheStoreWhileItRunsAndStopsServingWithIt) {
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}});
  auto runner = start_run({"--port", "0"});
  std::optional<Served> at;
  ASSERT_TRUE(eventually([&] { return (at = served_at(runner->out())).has_value(); }, 20)) << runner->out();
  EXPECT_EQ(at->address, "127.0.0.1");
  EXPECT_EQ(lines(untimed(runner->out())).front(),
            "info: serving http://127.0.0.1:" + std::to_string(at->port) +
                " (writing endpoints: Authorization: Bearer $(fsidoe token --db " + db_.string() + "))");
  // While both slots hold a solver, the server shows them running from the store the run writes.
  json campaign;
  ASSERT_TRUE(eventually(
      [&] {
        const auto c = served_campaign(*at);
        if (c) campaign = *c;
        return c && campaign.at("counts").at("running") == 2;
      },
      20))
      << campaign.dump(2);
  EXPECT_EQ(campaign.at("name"), "t");
  EXPECT_EQ(campaign.at("counts").at("pending"), 10);
  const auto page = http_get(at->address, at->port, "/");
  ASSERT_TRUE(page.has_value());
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<html"), std::string::npos);
  const auto point = http_get(at->address, at->port, "/api/campaigns/t/points/p0001");
  ASSERT_TRUE(point.has_value());
  EXPECT_EQ(json::parse(point->body).at("state"), "running");

  release();
  const auto code = runner->wait(60);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << runner->err();
  EXPECT_EQ(runner->err(), "");
  expect_complete_with_single_launches();
  // The server ended with the run.
  EXPECT_FALSE(http_get(at->address, at->port, "/api/campaigns").has_value());
}

TEST_F(Cli, ARunWhosePortIsInUseSaysSoAndRunsWithoutTheServer) {
  const HeldPort taken;
  ASSERT_TRUE(taken.held());
  const std::string port = std::to_string(taken.port());
  auto runner = start_run({"--port", port});
  const auto code = runner->wait(60);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << runner->err();
  EXPECT_EQ(untimed(runner->err()),
            "warning: cannot listen on 127.0.0.1:" + port + " (in use?); running without the HTTP server\n");
  EXPECT_EQ(runner->out().find("serving"), std::string::npos) << runner->out();
  expect_complete_with_single_launches();
}

TEST_F(Cli, ARunServesOnTheAddressGivenWithBindOnly) {
  // Any 127.x.y.z is this machine's loopback: a second address to tell "bound there" from "bound to all".
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}});
  auto runner = start_run({"--bind", "127.0.0.2", "--port", "0"});
  std::optional<Served> at;
  ASSERT_TRUE(eventually([&] { return (at = served_at(runner->out())).has_value(); }, 20)) << runner->out();
  EXPECT_EQ(at->address, "127.0.0.2");
  const auto reply = http_get("127.0.0.2", at->port, "/api/campaigns/t");
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->status, 200) << reply->body;
  EXPECT_EQ(json::parse(reply->body).at("name"), "t");
  EXPECT_FALSE(http_get("127.0.0.1", at->port, "/api/campaigns/t").has_value());
  release();
  const auto code = runner->wait(60);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << runner->err();
  expect_complete_with_single_launches();
}

TEST_F(Cli, ARunWithoutServeOptionsServesOn8080OrSaysItCannot) {
  // The true default: 127.0.0.1:8080. Whoever holds 8080 on this machine (another server, a CI service),
  // the run goes on: it serves there when the port is free, and says it cannot when it is not.
  write_plan({{"default", {{"do", "succeed"}, {"wait_for", "release"}}}});
  auto runner = start_run({});
  const std::string fallback =
      "warning: cannot listen on 127.0.0.1:8080 (in use?); running without the HTTP server\n";
  std::optional<Served> at;
  ASSERT_TRUE(
      eventually([&] { return (at = served_at(runner->out())) || untimed(runner->err()) == fallback; }, 20))
      << runner->out() << runner->err();
  if (at) {
    EXPECT_EQ(at->address, "127.0.0.1");
    EXPECT_EQ(at->port, 8080);
    // It is this run's server: it shows this run's campaign with its two held solvers.
    json campaign;
    EXPECT_TRUE(eventually(
        [&] {
          const auto c = served_campaign(*at);
          if (c) campaign = *c;
          return c && campaign.at("counts").at("running") == 2;
        },
        20))
        << campaign.dump(2);
  } else {
    std::cout << "8080 was in use: the run went on without its server, as it should\n";
  }
  release();
  const auto code = runner->wait(60);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << runner->err();
  expect_complete_with_single_launches();
}

// "on_max_iterations": "continue" through the real solver: every step stops at max_iterations, the run goes
// on to its end, and result.json's warnings reach the store, `fsidoe export` and the REST API.
TEST_F(Cli, WarningsOfAResultReachTheStoreTheExportAndTheRestApi) {
  write_campaign(campaign({{"design", {{"training_points", 9}, {"test_points", 0}}},
                           {"solver",
                            {{"fluid", {{"model", "panel2d"}, {"panels", 10}}},
                             {"structure", {{"model", "beam"}, {"elements", 4}}},
                             {"coupling",
                              {{"method", "iqn-ils"},
                               {"tolerance", 1e-300},  // no residual gets below it
                               {"max_iterations", 10},
                               {"on_max_iterations", "continue"}}},
                             {"time", {{"cycles", 1}, {"steps_per_cycle", 8}, {"average_last_cycles", 1}}}}},
                           {"executor", {{"retries", 0}}}}));
  const auto o = fsidoe(
      {"run", campaign_file_.string(), "--db", db_.string(), "--solver", FSI_SOLVE, "--no-serve"}, 120);
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  const json warnings =
      json::array({"8 steps stopped at max_iterations unconverged (on_max_iterations: continue)"});
  const auto result = json::parse(read_text(point_dir("p0001") / "result.json"));
  EXPECT_EQ(result.at("warnings"), warnings);
  EXPECT_EQ(result.at("cost").at("steps"), 8);
  EXPECT_EQ(result.at("objectives").at("n_fsi"), 10.0);

  EXPECT_EQ(scalar("SELECT COUNT(*) FROM results"), "9");
  for (const auto& row : query("SELECT warnings FROM results")) EXPECT_EQ(json::parse(row[0]), warnings);

  const auto exported = fsidoe({"export", "--db", db_.string(), "--format", "json"});
  ASSERT_EQ(exported.code, 0) << exported.err;
  for (const auto& p : json::parse(exported.out).at("points"))
    EXPECT_EQ(p.at("warnings"), warnings) << p.dump();
  const auto csv = fsidoe({"export", "--db", db_.string(), "--format", "csv"});
  ASSERT_EQ(csv.code, 0) << csv.err;
  const auto rows = lines(csv.out);
  const auto header = split(rows.at(0));
  const auto column = std::find(header.begin(), header.end(), "warnings");
  ASSERT_NE(column, header.end()) << rows[0];
  EXPECT_EQ(split(rows.at(1)).at(static_cast<size_t>(column - header.begin())),
            warnings[0].get<std::string>());

  Process server({FSIDOE_BIN, "serve", "--db", db_.string(), "--port", "0"}, dir_, {}, dir_ / "serve.out",
                 dir_ / "serve.err");
  std::optional<Served> at;
  ASSERT_TRUE(eventually([&] { return (at = served_at(server.out())).has_value(); }, 20)) << server.out();
  const auto point = http_get(at->address, at->port, "/api/campaigns/t/points/p0001");
  ASSERT_TRUE(point.has_value());
  ASSERT_EQ(point->status, 200) << point->body;
  EXPECT_EQ(json::parse(point->body).at("result").at("warnings"), warnings);
  const auto points = http_get(at->address, at->port, "/api/campaigns/t/points");
  ASSERT_TRUE(points.has_value());
  ASSERT_EQ(points->status, 200) << points->body;
  for (const auto& p : json::parse(points->body).at("points"))
    EXPECT_EQ(p.at("warnings"), warnings) << p.dump();
}

// What `fsidoe export --format csv` writes, `fsidoe surrogate fit` reads (RFC 4180): a field with commas,
// quotes and a line break in it (a solver's warnings) is quoted on the way out and whole on the way in.
TEST_F(Cli, AnExportedCsvWithQuotedFieldsIsWhatSurrogateFitReads) {
  const json warnings =
      json::array({"3 steps stopped at max_iterations, \"continue\"", "line one\r\nline two"});
  write_plan({{"default", {{"do", "succeed"}, {"warnings", warnings}}}});
  ASSERT_EQ(run().code, 0);
  const auto exported = fsidoe({"export", "t", "--db", db_.string(), "--format", "csv"});
  ASSERT_EQ(exported.code, 0) << exported.err;
  EXPECT_NE(
      exported.out.find(",\"3 steps stopped at max_iterations, \"\"continue\"\"; line one\r\nline two\"\n"),
      std::string::npos)
      << exported.out;
  const fs::path table = dir_ / "export.csv";
  std::ofstream(table, std::ios::binary) << exported.out;
  const std::vector<std::string> fit = {"surrogate",   "fit",       table.string(), "--inputs",
                                        "St,h_s_star", "--output",  "thrust",       "--log",
                                        "h_s_star",    "--members", "PRS,KRG",      "--json"};
  const auto from_csv = fsidoe(fit);
  ASSERT_EQ(from_csv.code, 0) << from_csv.err;
  // The same fit from a table of those columns alone, written without any quoting.
  std::ostringstream plain;
  plain << "St,h_s_star,thrust\n" << std::setprecision(17);
  const json points = json::parse(fsidoe({"export", "t", "--db", db_.string(), "--format", "json"}).out);
  for (const auto& p : points.at("points"))
    plain << p.at("physical").at("St").get<double>() << "," << p.at("physical").at("h_s_star").get<double>()
          << "," << p.at("objectives").at("thrust").get<double>() << "\n";
  std::ofstream(dir_ / "plain.csv") << plain.str();
  auto plain_fit = fit;
  plain_fit[2] = (dir_ / "plain.csv").string();
  const auto from_plain = fsidoe(plain_fit);
  ASSERT_EQ(from_plain.code, 0) << from_plain.err;
  EXPECT_EQ(json::parse(from_csv.out).at("members"), json::parse(from_plain.out).at("members"));
}

}  // namespace
}  // namespace fsidoe::it

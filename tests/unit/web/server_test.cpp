#include "web/server.hpp"

#include <gtest/gtest.h>
#include <httplib.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "../engine/campaign_fixture.hpp"
#include "store/store.hpp"

using namespace fsidoe;
using nlohmann::json;
namespace fs = std::filesystem;

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory = fs::path(testing::TempDir()) / ("web-" + std::to_string(::getpid()));
    fs::remove_all(directory);
    fs::create_directories(directory);
    db = (directory / "fsidoe.db").string();
    writer.emplace(db);
    const auto c = campaign::parse(reference_campaign());
    id = writer->register_campaign(c, doe::build(c)).id;
    server.emplace(web::ServerOptions{db, "127.0.0.1", 0, 2});
    server->start();
    client.emplace("127.0.0.1", server->port());
  }
  void TearDown() override {
    server.reset();
    fs::remove_all(directory);
  }

  json get(const std::string& path, int expected_status) {
    auto response = client->Get(path.c_str());
    EXPECT_TRUE(response) << path;
    if (!response) return {};
    EXPECT_EQ(response->status, expected_status) << path;
    EXPECT_EQ(response->get_header_value("Content-Type"), "application/json");
    return json::parse(response->body);
  }

  fs::path directory;
  std::string db;
  store::Id id = 0;
  std::optional<store::Store> writer;
  std::optional<web::Server> server;
  std::optional<httplib::Client> client;
};

TEST_F(ServerTest, ListsCampaignsWithTheirCounts) {
  const auto body = get("/api/campaigns", 200);
  ASSERT_EQ(body["campaigns"].size(), 1u);
  EXPECT_EQ(body["campaigns"][0]["name"], "plunging-airfoil");
  EXPECT_EQ(body["campaigns"][0]["counts"]["pending"], 12);
}

TEST_F(ServerTest, SeesTheWritersCommitsWhileItRuns) {
  writer->begin_attempt(*writer->point(id, "p0001"), "local", "h");
  const auto body = get("/api/campaigns/plunging-airfoil", 200);
  EXPECT_EQ(body["counts"]["running"], 1);
  EXPECT_EQ(body["spec"]["design"]["training_points"], 10);
}

TEST_F(ServerTest, PointsFilterByState) {
  writer->begin_attempt(*writer->point(id, "p0003"), "local", "h");
  const auto running = get("/api/campaigns/plunging-airfoil/points?state=running", 200);
  ASSERT_EQ(running["points"].size(), 1u);
  EXPECT_EQ(running["points"][0]["id"], "p0003");
  EXPECT_EQ(get("/api/campaigns/plunging-airfoil/points", 200)["points"].size(), 12u);
}

TEST_F(ServerTest, UnknownCampaignAndEndpointAreJson404) {
  EXPECT_EQ(get("/api/campaigns/nope", 404)["error"], "no campaign \"nope\"");
  EXPECT_EQ(get("/api/nothing", 404)["error"], "no such endpoint: GET /api/nothing");
}

TEST_F(ServerTest, ABusyPortIsReportedByAddress) {
  web::Server second(web::ServerOptions{db, "127.0.0.1", server->port(), 1});
  try {
    second.start();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot listen on 127.0.0.1:" + std::to_string(server->port()) + " (in use?)");
  }
}

// The engine's analysis after `fsidoe run`: the campaign's surrogates are fitted once its training points
// are done, with no server running, and a server started later uses those versions instead of refitting.
#include <chrono>
#include <regex>
#include <thread>

#include "tests/integration/harness.hpp"

namespace fsidoe::it {
namespace {

class Analysis : public EngineTest {
 protected:
  // Every stored surrogate version: objective, version, the number of training points it was fitted on.
  Rows versions() const {
    return query(
        "SELECT objective, version, json_array_length(summary, '$.training') FROM surrogates "
        "ORDER BY objective, version");
  }
};

const Rows kOneVersionEach = {
    {"bending_deg", "1", "10"}, {"n_fsi", "1", "10"}, {"thrust", "1", "10"}, {"twist_deg", "1", "10"}};

TEST_F(Analysis, ARunWithoutServerLeavesOneVersionPerObjectiveAndARunWithNothingNewAddsNone) {
  write_campaign(campaign());
  const auto first = run();
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_EQ(first.err, "");
  // Fitted on the 10 training points; the 2 test points check a surrogate, never train it.
  EXPECT_EQ(versions(), kOneVersionEach);
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM events WHERE kind = 'surrogate_version'"), "4");

  const auto second = run();
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_EQ(second.err, "");
  EXPECT_EQ(versions(), kOneVersionEach);
  expect_complete_with_single_launches();
}

TEST_F(Analysis, AServerStartedAfterTheRunServesTheVersionsTheRunFitted) {
  write_campaign(campaign());
  const auto o = run();
  ASSERT_EQ(o.code, 0) << o.err;
  const auto fitted_at = scalar("SELECT group_concat(created_at) FROM surrogates ORDER BY objective");

  Process server({FSIDOE_BIN, "serve", "--db", db_.string(), "--port", "0"}, dir_, {}, dir_ / "serve.out",
                 dir_ / "serve.err");
  static const std::regex serving(R"(serving http://127\.0\.0\.1:([0-9]+))");
  std::smatch m;
  std::string out;
  ASSERT_TRUE(eventually([&] { return std::regex_search(out = server.out(), m, serving); }, 20))
      << server.out() << server.err();
  const int port = std::stoi(m[1]);
  const auto reply = http_get("127.0.0.1", port, "/api/campaigns/t/surrogates");
  ASSERT_TRUE(reply.has_value());
  ASSERT_EQ(reply->status, 200) << reply->body;
  const auto listed = json::parse(reply->body).at("surrogates");
  ASSERT_EQ(listed.size(), 4u);
  for (const auto& s : listed) {
    EXPECT_EQ(s.at("version"), 1) << s.dump();
    EXPECT_EQ(s.at("points"), 10) << s.dump();
    EXPECT_EQ(s.at("versions").size(), 1u) << s.dump();
  }
  // The server's own fit of finished campaigns (a pass a second after it starts) finds them fitted too.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_EQ(versions(), kOneVersionEach);
  EXPECT_EQ(scalar("SELECT group_concat(created_at) FROM surrogates ORDER BY objective"), fitted_at);
  EXPECT_EQ(server.err(), "");
}

}  // namespace
}  // namespace fsidoe::it

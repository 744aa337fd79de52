// The store's read queries that the server's views and surrogate fits rest on (engine/store: the store owns
// every SQL statement), over a real store file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "engine/store/store.hpp"
#include "tests/unit/engine/campaign_fixture.hpp"

using namespace fsidoe;
using nlohmann::json;
namespace fs = std::filesystem;

class StoreReads : public ::testing::Test {
 protected:
  void SetUp() override {
    directory = fs::path(testing::TempDir()) / ("web-store-" + std::to_string(::getpid()));
    fs::remove_all(directory);
    fs::create_directories(directory);
    store.emplace((directory / "fsidoe.db").string());
  }
  void TearDown() override {
    store.reset();
    fs::remove_all(directory);
  }

  store::Id register_reference() {
    const auto c = campaign::parse(reference_campaign());
    return store->register_campaign(c, doe::build(c)).id;
  }

  // Ends the point's new attempt as `state`, with a result when done.
  void end(store::Id campaign, const std::string& label, store::PointState state, double wall_s = 0) {
    const auto attempt = store->begin_attempt(*store->point(campaign, label), "local", "h");
    store::AttemptEnd end;
    end.point_state = state;
    end.outcome = state == store::PointState::done ? store::Outcome::done : store::Outcome::diverged;
    if (state == store::PointState::done) {
      store::ResultRow result;
      result.objectives = {{"thrust", wall_s * 10}};
      result.nondim = json::object();
      result.cost = json::object();
      result.solver = json::object();
      result.wall_s = wall_s;
      end.result = result;
    }
    store->end_attempt(attempt, end);
  }

  fs::path directory;
  std::optional<store::Store> store;
};

TEST_F(StoreReads, TrainingRowsAreTheDoneNonTestPointsInIdOrder) {
  const auto id = register_reference();
  std::vector<std::string> test_points;
  for (const auto& p : store->points(id))
    if (p.role == store::Role::test) test_points.push_back(p.label);
  ASSERT_EQ(test_points.size(), 2u);
  end(id, "p0003", store::PointState::done, 1.5);
  end(id, "p0001", store::PointState::done, 0.5);
  end(id, test_points[0], store::PointState::done, 2.0);  // checks a surrogate, never trains one
  end(id, "p0004", store::PointState::failed);
  store->begin_attempt(*store->point(id, "p0002"), "local", "h");  // running
  EXPECT_EQ(store->training_labels(id), std::vector<std::string>({"p0001", "p0003"}));
  const auto rows = store->training_results(id);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].label, "p0001");
  EXPECT_EQ(rows[0].scaled, store->point(id, "p0001")->scaled);
  EXPECT_EQ(rows[1].objectives, json({{"thrust", 15.0}}));
  // 10 training points: 2 done and 1 failed are finished, 1 running and 6 pending are not.
  EXPECT_EQ(store->unfinished_training(id), 7);
  const auto walls = store->wall_totals(id);  // every result, test points' too
  EXPECT_EQ(walls.results, 3);
  EXPECT_DOUBLE_EQ(walls.wall_s, 4.0);
}

TEST_F(StoreReads, EachQueryStaysWithinItsCampaign) {
  const auto first = register_reference();
  auto other = reference_campaign();
  other["name"] = "other";
  const auto c = campaign::parse(other);
  const auto second = store->register_campaign(c, doe::build(c)).id;
  end(second, "p0001", store::PointState::done, 3.0);
  EXPECT_TRUE(store->training_labels(first).empty());
  EXPECT_EQ(store->training_labels(second), std::vector<std::string>({"p0001"}));
  EXPECT_EQ(store->wall_totals(first).results, 0);
  EXPECT_DOUBLE_EQ(store->wall_totals(first).wall_s, 0.0);
  EXPECT_EQ(store->unfinished_training(first), 10);
  EXPECT_EQ(store->unfinished_training(second), 9);
}

TEST_F(StoreReads, TheLastEventIdIsTheNewestEventsOrZero) {
  EXPECT_EQ(store->last_event_id(), 0);
  const auto id = register_reference();
  end(id, "p0001", store::PointState::done, 1.0);
  const auto events = store->events_after(0, 1000);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(store->last_event_id(), events.back().id);
}

// A read-only connection keeps its last training labels only while nobody has committed since.
TEST_F(StoreReads, AReadOnlyConnectionSeesEveryCommitSinceItsLastAnswer) {
  const auto id = register_reference();
  store::Store reader(store->path(), store::Database::Mode::read_only);
  EXPECT_TRUE(reader.training_labels(id).empty());
  EXPECT_TRUE(reader.training_labels(id).empty());  // answered again without a change
  end(id, "p0002", store::PointState::done, 1.0);
  EXPECT_EQ(reader.training_labels(id), std::vector<std::string>({"p0002"}));
  store->add_event(id, std::nullopt, store::EventKind::campaign_state,
                   json::object());  // any commit, even one that changes no label
  EXPECT_EQ(reader.training_labels(id), std::vector<std::string>({"p0002"}));
  end(id, "p0001", store::PointState::done, 1.0);
  EXPECT_EQ(reader.training_labels(id), std::vector<std::string>({"p0001", "p0002"}));
}

// One runner per campaign: the run lock, held by another open file (as another fsidoe holds it).
#include "engine/scheduler/run_lock.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <thread>

using fsidoe::scheduler::RunLock;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

fs::path lock_path() {
  const fs::path directory = fs::path(testing::TempDir()) / ("run-lock-" + std::to_string(::getpid()));
  fs::create_directories(directory);
  return directory / ".lock";
}

double seconds_since(Clock::time_point begin) {
  return std::chrono::duration<double>(Clock::now() - begin).count();
}

}  // namespace

TEST(RunLock, OneHolderAtATimeAndFreeOnceItIsGone) {
  const auto path = lock_path();
  auto first = std::make_unique<RunLock>(path);
  ASSERT_TRUE(first->held());
  EXPECT_FALSE(RunLock(path).held());
  first.reset();
  EXPECT_TRUE(RunLock(path).held());
}

TEST(RunLock, WaitsForAHolderThatLetsGoSoon) {
  const auto path = lock_path();
  auto holder = std::make_unique<RunLock>(path);
  std::thread letting_go([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    holder.reset();
  });
  const auto begin = Clock::now();
  const RunLock waiting(path, 3.0);
  letting_go.join();
  EXPECT_TRUE(waiting.held());
  EXPECT_GT(seconds_since(begin), 0.15);
  EXPECT_LT(seconds_since(begin), 2.0);
}

TEST(RunLock, GivesUpAfterItsWait) {
  const auto path = lock_path();
  const RunLock holder(path);
  const auto begin = Clock::now();
  EXPECT_FALSE(RunLock(path, 0.3).held());
  EXPECT_GE(seconds_since(begin), 0.3);
}

// Where a store's campaigns keep their files: runs/ beside the store file, in it a directory per campaign
// (its runner's lock, the spec a server-started runner reads, that runner's log) and in that one per
// point (point.json, result.json, history.csv and each attempt's files, executors::AttemptFiles).
#pragma once

#include <filesystem>
#include <string>
#include <utility>

namespace fsidoe::store {

class RunsLayout {
 public:
  explicit RunsLayout(std::filesystem::path root) : root_(std::move(root)) {}
  // runs/ beside the store at `store_path`, as an absolute path (a runner may start elsewhere).
  static RunsLayout beside(const std::filesystem::path& store_path) {
    return RunsLayout(std::filesystem::absolute(store_path).parent_path() / "runs");
  }

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path campaign(const std::string& name) const { return root_ / name; }
  std::filesystem::path point(const std::string& campaign_name, const std::string& label) const {
    return campaign(campaign_name) / label;
  }
  // The lock a campaign's one runner holds (scheduler::RunLock).
  std::filesystem::path lock(const std::string& campaign_name) const {
    return campaign(campaign_name) / ".lock";
  }
  std::filesystem::path spec(const std::string& campaign_name) const {
    return campaign(campaign_name) / "campaign.json";
  }
  std::filesystem::path runner_log(const std::string& campaign_name) const {
    return campaign(campaign_name) / "runner.log";
  }

 private:
  std::filesystem::path root_;
};

}  // namespace fsidoe::store

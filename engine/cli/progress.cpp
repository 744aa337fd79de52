#include "engine/cli/progress.hpp"

#include <cstdio>
#include <iostream>
#include <sstream>

#include "engine/cli/format.hpp"

namespace fsidoe::cli {

Progress::Progress(const campaign::Campaign& campaign, const store::Counts& initial, bool bar,
                   log::Logger log)
    : campaign_(campaign),
      bar_(bar),
      log_(std::move(log)),
      finished_at_start_(initial.done + initial.failed + initial.timeout + initial.cancelled) {
  log_.info(campaign.name + ": " + std::to_string(initial.total()) + " points, " +
            std::to_string(initial.done) + " done already, " + std::to_string(campaign.executor.slots) +
            " slots, " + std::to_string(campaign.solver.ranks) + " rank(s) per point");
}

std::string Progress::eta(const store::Counts& counts) const {
  if (finished_this_run_ == 0 || counts.pending + counts.running == 0) return "--:--";
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  const double remaining = elapsed / finished_this_run_ * (counts.pending + counts.running);
  char text[32];
  std::snprintf(text, sizeof text, "%d:%02d", static_cast<int>(remaining) / 60,
                static_cast<int>(remaining) % 60);
  return text;
}

void Progress::draw(const store::Counts& c) {
  const int width = 30;
  const int finished = c.done + c.failed + c.timeout + c.cancelled;
  const int filled = c.total() ? width * finished / c.total() : width;
  std::ostringstream line;
  line << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << c.done << "/"
       << c.total() << " done, " << c.failed + c.timeout << " failed, " << c.running << " running, ETA "
       << eta(c) << "   ";
  std::cout << line.str() << std::flush;
}

scheduler::Observer Progress::observer() {
  scheduler::Observer o;
  // With the bar, a line per point only for what did not go well (and all of them with -v).
  o.on_start = [this](const store::PointRow& point, const store::AttemptRow& attempt) {
    log_.log(bar_ ? log::Level::debug : log::Level::info,
             point.label + " started (attempt " + std::to_string(attempt.number) + ")");
  };
  o.on_end = [this](const store::PointRow& point, const store::AttemptRow& attempt,
                    const store::AttemptEnd& end) {
    if (end.point_state != store::PointState::pending) ++finished_this_run_;
    // A point that did not end done is a warning (-q shows it); a cancelled one is what was asked for.
    const bool well = end.outcome == store::Outcome::done || end.outcome == store::Outcome::cancelled;
    const auto level = !well ? log::Level::warning : bar_ ? log::Level::debug : log::Level::info;
    if (!log_.enabled(level)) return;
    std::ostringstream line;
    line << point.label << " " << store::to_string(end.outcome) << " (attempt " << attempt.number;
    if (end.result) {
      line << ", " << significant(end.result->wall_s) << " s)";
      for (const auto& name : campaign_.objectives)
        line << " " << name << "=" << significant(end.result->objectives[name].get<double>());
    } else {
      line << ") " << end.message << (end.point_state == store::PointState::pending ? "; will retry" : "");
    }
    log_.log(level, line.str());
  };
  o.on_tick = [this](const store::Counts& counts) {
    if (bar_) draw(counts);
  };
  o.on_pause = [this](bool paused) {
    log_.info(paused ? campaign_.name + " paused: no new point starts until `fsidoe resume " +
                           campaign_.name + "`"
                     : campaign_.name + " resumed");
  };
  o.on_no_space = [this](const std::string& problem) {
    log_.warning(campaign_.name + ": no space left (" + problem +
                 "); waiting for space: nothing new starts, and what failed is done again once there is");
  };
  o.on_space_again = [this] { log_.info(campaign_.name + ": space again, going on"); };
  return o;
}

void Progress::finish(const store::Counts& c) {
  if (bar_) std::cout << "\n";
  std::cout << campaign_.name << ": " << c.done << "/" << c.total() << " done, " << c.failed << " failed, "
            << c.timeout << " timeout, " << c.cancelled << " cancelled\n";
}

}  // namespace fsidoe::cli

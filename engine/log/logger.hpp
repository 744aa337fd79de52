// The log lines of fsidoe's long-running commands (`run`, `serve`) and of what they drive (the scheduler,
// the executors, the web server): "2025-01-31T12:34:56.789Z info: MESSAGE", the time in UTC to the
// millisecond. A value handed to whoever logs (docs/architecture.md, "Logs"); a default-constructed one
// discards every line.
#pragma once

#include <chrono>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>

namespace fsidoe::log {

// In increasing order: a logger shows its threshold and every level above it.
enum class Level { debug, info, warning, error };
std::string_view to_string(Level level);

// ISO 8601 in UTC with milliseconds: "2025-01-31T12:34:56.789Z".
std::string timestamp(std::chrono::system_clock::time_point time);

class Logger {
 public:
  Logger() = default;  // discards every line
  // Lines at `threshold` and above, each flushed: debug and info to `out`, warnings and errors to `err`.
  // `status_line`: a line redrawn in place (the progress bar) may stand on `out`, a terminal; it is
  // cleared before each line, and redrawn by its owner after.
  Logger(Level threshold, std::ostream& out, std::ostream& err, bool status_line = false);

  bool enabled(Level level) const { return sink_ != nullptr && level >= threshold_; }
  void log(Level level, std::string_view message) const;
  void debug(std::string_view message) const { log(Level::debug, message); }
  void info(std::string_view message) const { log(Level::info, message); }
  void warning(std::string_view message) const { log(Level::warning, message); }
  void error(std::string_view message) const { log(Level::error, message); }

 private:
  struct Sink;  // the streams and the lock that keeps lines of several threads whole
  std::shared_ptr<Sink> sink_;
  Level threshold_ = Level::error;
};

}  // namespace fsidoe::log

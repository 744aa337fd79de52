#include "engine/log/logger.hpp"

#include <cstdio>
#include <ctime>
#include <mutex>
#include <ostream>

namespace fsidoe::log {

std::string_view to_string(Level level) {
  switch (level) {
    case Level::debug:
      return "debug";
    case Level::info:
      return "info";
    case Level::warning:
      return "warning";
    case Level::error:
      return "error";
  }
  return "?";
}

std::string timestamp(std::chrono::system_clock::time_point time) {
  using namespace std::chrono;
  const auto since_epoch = duration_cast<milliseconds>(time.time_since_epoch()).count();
  // Floor division: a time before 1970 still has its milliseconds in [0, 1000).
  auto seconds = static_cast<std::time_t>(since_epoch / 1000);
  long millis = static_cast<long>(since_epoch % 1000);
  if (millis < 0) {
    millis += 1000;
    --seconds;
  }
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[40];
  const std::size_t n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(text + n, sizeof text - n, ".%03ldZ", millis);
  return text;
}

struct Logger::Sink {
  Sink(std::ostream& o, std::ostream& e, bool line) : out(o), err(e), status_line(line) {}
  std::ostream& out;
  std::ostream& err;
  bool status_line;
  std::mutex mutex;
};

Logger::Logger(Level threshold, std::ostream& out, std::ostream& err, bool status_line)
    : sink_(std::make_shared<Sink>(out, err, status_line)), threshold_(threshold) {}

void Logger::log(Level level, std::string_view message) const {
  if (!enabled(level)) return;
  std::string line = timestamp(std::chrono::system_clock::now());
  line += ' ';
  line += to_string(level);
  line += ": ";
  line += message;
  line += '\n';
  std::lock_guard<std::mutex> lock(sink_->mutex);
  if (sink_->status_line) sink_->out << "\r\033[K" << std::flush;
  // Flushed line by line: a log followed as it grows (tail -f) sees each line at once.
  (level >= Level::warning ? sink_->err : sink_->out) << line << std::flush;
}

}  // namespace fsidoe::log

#include "engine/scheduler/scheduler.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/store/layout.hpp"

namespace fsidoe::scheduler {
namespace {

using nlohmann::json;
using store::Outcome;
using store::PointState;

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

Classification classify(const executors::ExitStatus& status, bool gone, bool timed_out, bool cancelled) {
  if (cancelled) return {Outcome::cancelled, false, "cancelled"};
  if (timed_out) return {Outcome::timeout, true, "exceeded the campaign's timeout_s"};
  if (status.time_limit)
    return {Outcome::timeout, true, "the batch system stopped it at its time limit (" + status.cause + ")"};
  if (status.cause == "OUT_OF_MEMORY")
    return {Outcome::crashed, true, "the job ran out of memory (OUT_OF_MEMORY)"};
  if (status.cause == "CANCELLED")
    // The script may record the solver's exit (4 after its checkpoint) before the cancel stops it too.
    return {Outcome::crashed, true,
            "the job was cancelled outside fsidoe (CANCELLED) " +
                (gone || !status.exit_code
                     ? std::string("before it recorded an exit status")
                     : "after its solver exited with code " + std::to_string(*status.exit_code))};
  if (gone && !status.cause.empty())
    return {Outcome::crashed, true, "the job ended as " + status.cause + " without recording an exit status"};
  if (gone) return {Outcome::crashed, true, "the solver vanished without recording an exit status"};
  if (status.signal) return {Outcome::crashed, true, "killed by signal " + std::to_string(*status.signal)};
  switch (status.exit_code.value_or(-1)) {
    case 0:
      return {Outcome::done, false, ""};
    case 2:
      return {Outcome::invalid, false, "the solver rejected the point file (exit code 2)"};
    case 3:
      return {Outcome::diverged, false, "the coupling or the solver diverged (exit code 3)"};
    case 4:
      return {Outcome::timeout, true, "stopped by SIGTERM after writing a checkpoint (exit code 4)"};
    default:
      return {Outcome::crashed, true, "crashed (exit code " + std::to_string(*status.exit_code) + ")"};
  }
}

std::optional<store::ResultRow> read_result(const std::filesystem::path& directory,
                                            const std::vector<std::string>& objectives,
                                            std::string& problem) {
  const auto path = directory / "result.json";
  if (!std::filesystem::exists(path)) {
    problem = "result.json is missing";
    return std::nullopt;
  }
  json result;
  try {
    result = json::parse(read_file(path));
  } catch (const json::parse_error&) {
    problem = "result.json is incomplete or malformed";
    return std::nullopt;
  }
  if (!result.is_object() || result.value("status", "") != "converged") {
    problem = "result.json does not report a converged run";
    return std::nullopt;
  }
  for (const char* part : {"objectives", "nondim", "cost", "solver"}) {
    if (!result.contains(part) || !result[part].is_object()) {
      problem = std::string("result.json lacks the object \"") + part + "\"";
      return std::nullopt;
    }
  }
  for (const auto& name : objectives) {
    const auto& value = result["objectives"].value(name, json());
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
      problem = "result.json lacks a finite value for objective \"" + name + "\"";
      return std::nullopt;
    }
  }
  store::ResultRow row;
  row.objectives = result["objectives"];
  row.nondim = result["nondim"];
  row.cost = result["cost"];
  row.solver = result["solver"];
  row.wall_s = row.cost.value("wall_s", 0.0);
  const auto history = directory / "history.csv";
  row.history_path = std::filesystem::exists(history) ? history.string() : "";
  return row;
}

json point_file(const campaign::Campaign& campaign, const store::PointRow& point) {
  const auto& s = campaign.solver;
  return {{"campaign", campaign.name},
          {"point", point.label},
          {"case", campaign.case_name},
          {"fluid", s.fluid},
          {"structure", s.structure},
          {"coupling", s.coupling},
          {"time", s.time},
          {"parameters", point.physical}};
}

std::string file_tail(const std::filesystem::path& path, size_t max_bytes) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return "";
  const auto size = static_cast<size_t>(in.tellg());
  const size_t start = size > max_bytes ? size - max_bytes : 0;
  in.seekg(static_cast<std::streamoff>(start));
  std::string tail(size - start, '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  return tail;
}

Scheduler::Scheduler(store::Store& store, const campaign::Campaign& campaign, store::CampaignRow row,
                     executors::Executor& executor, Options options, Observer observer)
    : store_(store),
      campaign_(campaign),
      row_(std::move(row)),
      executor_(executor),
      options_(std::move(options)),
      observer_(std::move(observer)) {}

std::filesystem::path Scheduler::point_directory(const store::PointRow& point) const {
  return store::RunsLayout(options_.runs_directory).point(campaign_.name, point.label);
}

int Scheduler::slots_in_use() const { return static_cast<int>(running_.size()) * campaign_.solver.ranks; }

store::Counts Scheduler::run() {
  recover();
  bool cancelling = false, paused = false;
  double next_state_check = 0, next_tick = 0;
  while (true) {
    double now = store::now_seconds();
    if (now >= next_state_check) {
      const auto state = store_.campaign_state(row_.id);
      if (!cancelling && state == store::CampaignState::cancelled) {
        cancelling = true;
        for (auto& [id, r] : running_) stop(r, true, now);
      }
      if ((state == store::CampaignState::paused) != paused) {
        paused = !paused;
        if (observer_.on_pause) observer_.on_pause(paused);
      }
      next_state_check = now + 0.5;
    }
    const int free_slots = campaign_.executor.slots - slots_in_use();
    if (!cancelling && !paused && free_slots >= campaign_.solver.ranks && now >= launch_paused_until_) {
      for (const auto& point :
           store_.points_in_state(row_.id, PointState::pending, free_slots / campaign_.solver.ranks)) {
        if (!executor_.can_launch() || store::now_seconds() < launch_paused_until_) break;
        if (!launch(point)) {
          next_state_check = 0;  // paused or cancelled since the last look: see which at once
          break;
        }
      }
    }
    for (auto it = running_.begin(); it != running_.end();) {
      follow(it->second);
      it = it->second.attempt.outcome == Outcome::running ? std::next(it) : running_.erase(it);
    }
    now = store::now_seconds();
    if (observer_.on_tick && now >= next_tick) {
      observer_.on_tick(store_.counts(row_.id));
      next_tick = now + 0.5;
    }
    if (running_.empty()) {
      const auto counts = store_.counts(row_.id);
      if (counts.pending == 0 || cancelling) {
        if (observer_.on_tick) observer_.on_tick(counts);
        return counts;
      }
    }
    executor_.wait_for_activity(options_.poll_interval_s);
  }
}

void Scheduler::recover() {
  for (auto& [point, attempt] : store_.running_attempts(row_.id)) {
    const executors::AttemptFiles files{point_directory(point), attempt.number};
    // A supervisor forked just before fsidoe died may not have written its pid file yet: give it a moment
    // before calling the attempt lost, or the point would run twice.
    const double settle_until = attempt.started_at + executor_.start_grace_s(files);
    while (!executor_.was_started(files) && store::now_seconds() < settle_until)
      executor_.wait_for_activity(0.05);
    if (!executor_.was_started(files)) {
      store::AttemptEnd end;
      end.outcome = Outcome::lost;
      end.point_state = PointState::pending;
      end.message = "fsidoe stopped before the solver was launched";
      store_.end_attempt(attempt, end);
      continue;
    }
    Running r;
    r.point = point;
    r.attempt = attempt;
    r.job = {files, attempt.pid.value_or(0), attempt.job_id.value_or("")};
    r.deadline = attempt.started_at + campaign_.solver.timeout_s;
    if (auto job = executor_.adopt(files)) {
      r.job = *job;
      // Killed between the submission and the store's write: the job id is known now.
      if (!attempt.job_id && !job->job_id.empty())
        store_.set_attempt_process(attempt.id, job->process, job->job_id);
      running_.emplace(attempt.id, std::move(r));
    } else {
      finish(r, executors::ExitStatus{}, true);
    }
  }
}

bool Scheduler::ingest_existing(const store::PointRow& point) {
  const auto directory = point_directory(point);
  std::string problem;
  auto result = read_result(directory, campaign_.objectives, problem);
  if (!result) return false;
  // Only a result computed from exactly this point file belongs to this point.
  std::error_code error;
  json written;
  try {
    written = json::parse(read_file(directory / "point.json"));
  } catch (const json::parse_error&) {
    return false;
  }
  if (written != point_file(campaign_, point)) return false;
  auto attempt = store_.begin_attempt(point, "ingest", executor_.host());
  store::AttemptEnd end;
  end.outcome = Outcome::done;
  end.point_state = PointState::done;
  end.message = "ingested the existing result.json";
  end.result = result;
  end.result->attempt_id = attempt.id;
  store_.end_attempt(attempt, end);
  if (observer_.on_end) observer_.on_end(point, attempt, end);
  return true;
}

bool Scheduler::launch(const store::PointRow& point) {
  store::AttemptRow attempt;
  const auto directory = point_directory(point);
  const auto point_path = directory / "point.json";
  try {
    if (ingest_existing(point)) return true;
    std::filesystem::create_directories(directory);
    write_file_atomically(point_path, point_file(campaign_, point).dump(2) + "\n");
    attempt = store_.begin_attempt(point, executor_.name(), executor_.host());
  } catch (const store::NotLaunchable&) {
    return false;
  }
  executors::LaunchSpec spec;
  spec.files = {directory, attempt.number};
  spec.job_name = campaign_.name + "-" + point.key;
  spec.ranks = campaign_.solver.ranks;
  spec.time_limit_s = campaign_.solver.timeout_s + campaign_.executor.kill_grace_s;
  if (spec.ranks > 1 && !executor_.launches_ranks()) {
    spec.command = options_.mpirun;
    spec.command.insert(spec.command.end(), {"-np", std::to_string(spec.ranks)});
  }
  spec.command.insert(spec.command.end(), options_.solver.begin(), options_.solver.end());
  spec.command.insert(spec.command.end(), {point_path.string(), "--out", directory.string()});

  Running r;
  r.point = point;
  r.attempt = attempt;
  r.deadline = attempt.started_at + campaign_.solver.timeout_s;
  try {
    r.job = executor_.launch(spec);
  } catch (const executors::Unavailable& e) {
    // Nothing was submitted: the point waits for the backend, it did not fail.
    store::AttemptEnd end;
    end.outcome = Outcome::lost;
    end.point_state = PointState::pending;
    end.message = std::string("could not launch, will try again: ") + e.what();
    store_.end_attempt(attempt, end);
    launch_paused_until_ = store::now_seconds() + kLaunchBackoff_s;
    return true;
  } catch (const std::exception& e) {
    store::AttemptEnd end;
    end.outcome = Outcome::crashed;
    end.point_state = PointState::failed;
    end.message = std::string("could not launch: ") + e.what();
    store_.end_attempt(attempt, end);
    if (observer_.on_end) observer_.on_end(point, attempt, end);
    return true;
  }
  store_.set_attempt_process(attempt.id, r.job.process,
                             r.job.job_id.empty() ? std::nullopt : std::optional<std::string>(r.job.job_id));
  if (observer_.on_start) observer_.on_start(point, attempt);
  running_.emplace(attempt.id, std::move(r));
  return true;
}

void Scheduler::stop(Running& r, bool cancelled, double now) {
  if (r.kill_at > 0) return;
  r.cancelled = cancelled;
  r.timed_out = !cancelled;
  executor_.terminate(r.job);
  r.kill_at = now + campaign_.executor.kill_grace_s;
}

void Scheduler::follow(Running& r) {
  const double now = store::now_seconds();
  if (r.kill_at == 0 && executor_.is_queued(r.job)) r.deadline = now + campaign_.solver.timeout_s;
  if (r.kill_at == 0 && now > r.deadline) stop(r, false, now);
  if (r.kill_at > 0 && now > r.kill_at) {
    executor_.kill(r.job);
    r.kill_at = INFINITY;
  }

  // Progress: complete JSON lines appended to the attempt's stdout since the last look.
  std::ifstream out(r.job.files.out(), std::ios::binary);
  if (out) {
    out.seekg(static_cast<std::streamoff>(r.progress_offset));
    std::string chunk((std::istreambuf_iterator<char>(out)), std::istreambuf_iterator<char>());
    const auto last_newline = chunk.rfind('\n');
    if (last_newline != std::string::npos) {
      r.progress_offset += last_newline + 1;
      std::istringstream lines(chunk.substr(0, last_newline));
      for (std::string line; std::getline(lines, line);) {
        auto parsed = json::parse(line, nullptr, false);
        if (parsed.is_object()) r.last_progress = std::move(parsed);
      }
      if (!r.last_progress.is_null() && now - r.last_progress_write >= options_.progress_interval_s) {
        store_.record_progress(r.attempt.id, r.last_progress);
        r.last_progress_write = now;
      }
    }
  }

  bool gone = false;
  if (auto status = executor_.poll(r.job, gone)) finish(r, *status, gone);
}

int Scheduler::counted_tries(const Running& r) {
  // An adopted attempt's count is the point's, as the store keeps it.
  if (r.attempt.counted > 0) return r.attempt.counted;
  const auto point = store_.point(row_.id, r.point.label);
  return point ? point->attempts : r.attempt.number;
}

void Scheduler::finish(Running& r, const executors::ExitStatus& status, bool gone) {
  const auto directory = point_directory(r.point);
  std::string problem;
  auto result = read_result(directory, campaign_.objectives, problem);
  Classification c{Outcome::done, false, ""};
  // A valid result counts even when the supervisor vanished after the solver had finished.
  if (!(result && (status.exit_code == 0 || (gone && !r.timed_out && !r.cancelled)))) {
    c = classify(status, gone, r.timed_out, r.cancelled);
    if (c.outcome == Outcome::done) c = {Outcome::crashed, true, "exit code 0 but " + problem};
    if (c.outcome == Outcome::timeout && r.timed_out)
      c.message = "exceeded timeout_s = " + json(campaign_.solver.timeout_s).dump() + " s";
  }
  store::AttemptEnd end;
  end.outcome = c.outcome;
  end.exit_code = status.exit_code;
  end.stderr_tail = file_tail(r.job.files.err(), 4096);
  end.message = c.message;
  if (c.outcome == Outcome::diverged) {
    auto diverged = json::parse(read_file(directory / "result.json"), nullptr, false);
    if (diverged.is_object() && diverged.contains("message") && diverged["message"].is_string())
      end.message += ": " + diverged["message"].get<std::string>();
  }
  if (c.outcome == Outcome::done) {
    end.point_state = PointState::done;
    end.result = result;
    end.result->attempt_id = r.attempt.id;
  } else if (c.outcome == Outcome::cancelled) {
    end.point_state = PointState::cancelled;
  } else if (c.retryable && counted_tries(r) <= campaign_.executor.retries) {
    end.point_state = PointState::pending;
  } else {
    end.point_state = c.outcome == Outcome::timeout ? PointState::timeout : PointState::failed;
  }
  if (!r.last_progress.is_null()) store_.record_progress(r.attempt.id, r.last_progress);
  store_.end_attempt(r.attempt, end);
  r.attempt.outcome = c.outcome;
  if (observer_.on_end) observer_.on_end(r.point, r.attempt, end);
}

}  // namespace fsidoe::scheduler

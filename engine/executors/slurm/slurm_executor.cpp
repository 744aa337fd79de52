#include "engine/executors/slurm/slurm_executor.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <set>
#include <sstream>

#include "engine/executors/slurm/command.hpp"
#include "solver/io/atomic_file.hpp"

namespace fsidoe::executors {
namespace {

const char* const kCommentPrefix = "fsidoe:";
const char* const kNameLine = "# job name: ";
// How long the queue is searched for a job whose sbatch did not answer (its controller was that slow).
constexpr double kUnansweredLook_s = 300;
// How long a failed exit record waits for its job's final state in the queue.
constexpr double kFinalStateWait_s = 10;
// A job in these states waits to run (again, when requeued).
const std::set<std::string> kWaitingStates = {"PENDING",     "CONFIGURING",  "REQUEUED",
                                              "REQUEUE_FED", "REQUEUE_HOLD", "SPECIAL_EXIT"};

double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

// One word for sh: single quotes, with each ' written as '\''.
std::string shell_quote(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// The job name a job script written by job_script() names.
std::optional<std::string> script_job_name(const std::filesystem::path& script) {
  std::istringstream in(read_attempt_file(script, 0, 1 << 16).value_or(""));
  for (std::string line; std::getline(in, line);)
    if (line.rfind(kNameLine, 0) == 0) return line.substr(std::strlen(kNameLine));
  return std::nullopt;
}

// sbatch's words for a controller that is down, busy or unreachable: the submission may work later.
// A command that cannot be executed at all (no Slurm client here) will not work later either.
bool transient_failure(const CommandResult& r) {
  if (!r.started) return false;
  if (r.timed_out) return true;
  for (const char* word : {"Unable to contact", "Socket timed out", "temporarily", "Zero Bytes",
                           "Connection refused", "Communication connection failure", "Transport endpoint"})
    if (r.err.find(word) != std::string::npos) return true;
  return false;
}

}  // namespace

std::map<std::string, QueueEntry> parse_queue(const std::string& text) {
  std::map<std::string, QueueEntry> jobs;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    // id|state|name|comment; the comment comes last and may hold anything.
    const auto a = line.find('|');
    const auto b = a == std::string::npos ? a : line.find('|', a + 1);
    const auto c = b == std::string::npos ? b : line.find('|', b + 1);
    if (c == std::string::npos) continue;
    const auto id = trim(line.substr(0, a));
    if (id.empty()) continue;
    jobs[id] = {trim(line.substr(a + 1, b - a - 1)), line.substr(b + 1, c - b - 1), line.substr(c + 1)};
  }
  return jobs;
}

std::optional<ExitStatus> job_ending(const std::string& state) {
  static const std::set<std::string> ended = {"BOOT_FAIL", "CANCELLED",     "COMPLETED", "DEADLINE", "FAILED",
                                              "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED", "TIMEOUT"};
  if (!ended.count(state)) return std::nullopt;  // alive, or a state this version does not know: wait
  ExitStatus status;
  status.cause = state;
  status.time_limit = state == "TIMEOUT" || state == "DEADLINE";
  return status;
}

std::string job_comment(const AttemptFiles& files) { return kCommentPrefix + files.exit().string(); }

std::vector<std::string> sbatch_arguments(const LaunchSpec& spec, const SlurmSettings& settings) {
  const auto& f = spec.files;
  std::vector<std::string> argv = {
      "sbatch", "--parsable", "--job-name=" + spec.job_name, "--comment=" + job_comment(f),
      "--ntasks=" + std::to_string(spec.ranks), "--chdir=" + f.directory.string(),
      "--output=" + f.out().string(), "--error=" + f.err().string(),
      // A requeued job runs the script again: its output goes on after the first run's.
      "--open-mode=append"};
  // Slurm keeps time limits in whole minutes.
  if (spec.time_limit_s > 0)
    argv.push_back("--time=" + std::to_string(static_cast<long>(std::ceil(spec.time_limit_s / 60.0))));
  if (!settings.partition.empty()) argv.push_back("--partition=" + settings.partition);
  if (!settings.account.empty()) argv.push_back("--account=" + settings.account);
  argv.push_back(f.script().string());
  return argv;
}

std::string job_script(const LaunchSpec& spec) {
  if (spec.command.empty()) throw std::invalid_argument("empty solver command");
  const auto& f = spec.files;
  const auto exit_file = f.exit().string();
  std::ostringstream s;
  s << "#!/bin/sh\n"
    << "# fsidoe: attempt " << f.attempt << " of " << f.directory.string() << "\n"
    << kNameLine << spec.job_name << "\n"
    << "srun --mpi=pmix --ntasks=" << spec.ranks << " --kill-on-bad-exit=1";
  for (const auto& word : spec.command) s << " " << shell_quote(word);
  s << "\ncode=$?\n"
    // Durable as io::write_atomically: the record and then its directory reach the disk (coreutils' sync
    // of a file or directory is its fsync).
    << "printf 'exit %d\\n' \"$code\" > " << shell_quote(exit_file + ".tmp") << " && sync "
    << shell_quote(exit_file + ".tmp") << " && mv -f " << shell_quote(exit_file + ".tmp") << " "
    << shell_quote(exit_file) << " && sync " << shell_quote(f.directory.string()) << "\n";
  return s.str();
}

SlurmExecutor::SlurmExecutor(SlurmSettings settings) : settings_(std::move(settings)) {}

std::string SlurmExecutor::host() const {
  char name[256] = {};
  gethostname(name, sizeof name - 1);
  return name;
}

bool SlurmExecutor::refresh() const {
  const double now = now_s();
  if (now < next_refresh_) return last_look_ok_;
  const auto r = run_command({"squeue", "--noheader", "--me", "--states=all", "--format=%i|%T|%j|%k"},
                             settings_.command_timeout_s);
  if (!r.ok()) {
    backoff_s_ =
        std::min(settings_.max_backoff_s, backoff_s_ > 0 ? 2 * backoff_s_ : settings_.poll_interval_s);
    next_refresh_ = now_s() + backoff_s_;
    std::ostringstream message;
    message << "squeue: " << r.problem() << "; the jobs are kept as they were, next look in " << backoff_s_
            << " s";
    settings_.log.warning(message.str());
    last_look_ok_ = false;
    return false;
  }
  queue_.clear();
  for (auto& [id, entry] : parse_queue(r.out))
    if (entry.comment.rfind(kCommentPrefix, 0) == 0) queue_.emplace(id, std::move(entry));
  queue_taken_at_ = now;
  last_look_ok_ = true;
  backoff_s_ = 0;
  next_refresh_ = now + settings_.poll_interval_s;
  cancel_unanswered();
  return true;
}

void SlurmExecutor::cancel_unanswered() const {
  for (auto it = unanswered_.begin(); it != unanswered_.end();) {
    const auto& [comment, entry] = *it;
    std::string found;
    for (const auto& [id, job] : queue_)
      if (job.comment == comment && job.name == entry.first) found = id;
    if (!found.empty()) run_command({"scancel", found}, settings_.command_timeout_s);
    it = !found.empty() || queue_taken_at_ > entry.second ? unanswered_.erase(it) : std::next(it);
  }
}

std::optional<std::string> SlurmExecutor::find_job(const AttemptFiles& files) const {
  if (auto id = trim(read_attempt_file(files.job_id(), 0, 64).value_or("")); !id.empty()) return id;
  const auto name = script_job_name(files.script());
  if (!name || !refresh()) return std::nullopt;
  const auto comment = job_comment(files);
  for (const auto& [id, entry] : queue_)
    if (entry.name == *name && entry.comment == comment) return id;
  return std::nullopt;
}

std::string SlurmExecutor::job_id(const Job& job) const {
  if (!job.job_id.empty()) return job.job_id;
  return find_job(job.files).value_or("");
}

bool SlurmExecutor::can_launch() {
  if (!settings_.max_queued) return true;
  if (!refresh()) return false;
  int pending = 0;
  for (const auto& [id, submitted] : submitted_at_) {
    const auto it = queue_.find(id);
    if (submitted >= queue_taken_at_ || (it != queue_.end() && it->second.state == "PENDING")) ++pending;
  }
  return pending < *settings_.max_queued;
}

double SlurmExecutor::start_grace_s(const AttemptFiles& files) const {
  // The script is written before sbatch runs: without it nothing was submitted. With it, an sbatch that
  // outlived its fsidoe may still be talking to the controller (sbatch's own message timeout is 10 s).
  return std::filesystem::exists(files.script()) ? settings_.command_timeout_s : 0;
}

Job SlurmExecutor::launch(const LaunchSpec& spec) {
  const auto& f = spec.files;
  std::error_code ignored;
  std::filesystem::remove(f.exit(), ignored);
  std::filesystem::remove(f.job_id(), ignored);
  io::write_atomically(f.script(), job_script(spec));
  const auto r = run_command(sbatch_arguments(spec, settings_), settings_.command_timeout_s);
  if (!r.ok()) {
    // sbatch gave up on the controller, which may have queued the job all the same.
    if (r.timed_out) unanswered_[job_comment(f)] = {spec.job_name, now_s() + kUnansweredLook_s};
    if (transient_failure(r)) throw Unavailable("sbatch failed: " + r.problem());
    throw std::runtime_error("sbatch failed: " + r.problem());
  }
  const auto id = trim(r.out.substr(0, r.out.find(';')));  // "ID" or "ID;CLUSTER"
  if (id.empty() || id.find_first_not_of("0123456789_") != std::string::npos)
    throw std::runtime_error("sbatch printed no job id: " + trim(r.out));
  io::write_atomically(f.job_id(), id + "\n");
  submitted_at_[id] = now_s();
  exit_watch_.watch(f.directory);
  return Job{f, 0, id};
}

bool SlurmExecutor::was_started(const AttemptFiles& files) const {
  if (std::filesystem::exists(files.exit()) || std::filesystem::exists(files.job_id())) return true;
  if (!std::filesystem::exists(files.script())) return false;
  // A silent controller cannot rule a submission out, and a second submission is what must never happen.
  if (!refresh()) return true;
  return find_job(files).has_value();
}

std::optional<Job> SlurmExecutor::adopt(const AttemptFiles& files) {
  const auto id = find_job(files);
  // Found by name: the id file the killed fsidoe did not get to write.
  if (id && !std::filesystem::exists(files.job_id())) io::write_atomically(files.job_id(), *id + "\n");
  // Known to the controller (alive, or ended in a state poll() reports), or not known because it is silent.
  const bool exited = std::filesystem::exists(files.exit());
  if (!exited && (!id || (refresh() && !queue_.count(*id)))) return std::nullopt;
  if (id) submitted_at_.emplace(*id, 0);
  exit_watch_.watch(files.directory);
  return Job{files, 0, id.value_or("")};
}

std::optional<ExitStatus> SlurmExecutor::poll(const Job& job, bool& gone) {
  gone = false;
  retry_cancels();
  const auto id = job_id(job);
  if (auto status = read_exit_file(job.files.exit())) {
    if (status->exit_code != 0 && !final_state(job, id, *status)) return std::nullopt;
    forget(job, id);
    return status;
  }
  if (!refresh()) return std::nullopt;
  const auto submitted = submitted_at_.find(id);
  if (submitted != submitted_at_.end() && submitted->second >= queue_taken_at_) return std::nullopt;
  std::optional<ExitStatus> ending = ExitStatus{};  // not in the queue: the controller forgot it
  if (const auto it = queue_.find(id); it != queue_.end()) {
    ending = job_ending(it->second.state);
    if (!ending) {
      ended_seen_at_.erase(id);
      return std::nullopt;
    }
  }
  // The script may have recorded the exit between the first look and squeue.
  if (auto late = read_exit_file(job.files.exit())) {
    forget(job, id);
    return late;
  }
  if (!settled_ending(id)) return std::nullopt;
  gone = true;
  forget(job, id);
  return ending;
}

bool SlurmExecutor::final_state(const Job& job, const std::string& id, ExitStatus& status) {
  // The script records srun's exit code also when Slurm stopped the job at its time limit (the solver
  // exits 4 after its checkpoint, or 137 once killed): the job's final state says why it failed.
  const double first_seen = failed_seen_at_.emplace(id, now_s()).first->second;
  if (id.empty() || !refresh()) return true;
  const auto it = queue_.find(id);
  if (it == queue_.end()) return true;
  if (kWaitingStates.count(it->second.state)) {
    // Requeued (preempted, or scontrol requeue): the record is the stopped run's, and the job runs again.
    std::filesystem::remove(job.files.exit());
    failed_seen_at_.erase(id);
    ended_seen_at_.erase(id);
    return false;
  }
  const auto ending = job_ending(it->second.state);
  if (!ending) {
    ended_seen_at_.erase(id);
    return now_s() - first_seen > kFinalStateWait_s;  // still completing
  }
  if (!settled_ending(id)) return false;  // the stopped run's record may be written already
  status.cause = ending->cause;
  status.time_limit = ending->time_limit;
  return true;
}

bool SlurmExecutor::settled_ending(const std::string& id) {
  return ended_seen_at_.emplace(id, queue_taken_at_).first->second != queue_taken_at_;
}

bool SlurmExecutor::is_queued(const Job& job) {
  if (!refresh()) return false;
  const auto it = queue_.find(job_id(job));
  return it != queue_.end() && kWaitingStates.count(it->second.state);
}

void SlurmExecutor::terminate(const Job& job) {
  if (read_exit_file(job.files.exit())) return;
  const auto id = job_id(job);
  if (id.empty()) return;
  // A pending job has nothing to save: cancelled if it is still pending when the controller looks (the
  // last snapshot may be a second old). Then, without --batch or --full, SIGTERM goes to the job's steps
  // only: the solver under srun checkpoints and exits 4, srun passes that on, the script records it.
  run_command({"scancel", "--state=PENDING", id}, settings_.command_timeout_s);
  const auto r = run_command({"scancel", "--signal=TERM", id}, settings_.command_timeout_s);
  if (!r.ok() && transient_failure(r)) settings_.log.warning("scancel of job " + id + ": " + r.problem());
}

void SlurmExecutor::kill(const Job& job) {
  const auto id = job_id(job);
  if (id.empty()) return;
  const auto r = run_command({"scancel", id}, settings_.command_timeout_s);
  if (!r.ok() && transient_failure(r)) {
    settings_.log.warning("scancel of job " + id + ": " + r.problem() + "; trying again");
    cancels_[id] = now_s() + settings_.poll_interval_s;
  }
}

void SlurmExecutor::forget(const Job& job, const std::string& id) {
  exit_watch_.unwatch(job.files.directory);
  submitted_at_.erase(id);
  cancels_.erase(id);
  ended_seen_at_.erase(id);
  failed_seen_at_.erase(id);
}

void SlurmExecutor::retry_cancels() {
  const double now = now_s();
  for (auto it = cancels_.begin(); it != cancels_.end();) {
    if (now < it->second) {
      ++it;
      continue;
    }
    const auto r = run_command({"scancel", it->first}, settings_.command_timeout_s);
    if (r.ok() || !transient_failure(r)) {
      it = cancels_.erase(it);
    } else {
      it->second = now + settings_.max_backoff_s;
      ++it;
    }
  }
}

void SlurmExecutor::wait_for_activity(double max_seconds) { exit_watch_.wait(max_seconds); }

}  // namespace fsidoe::executors

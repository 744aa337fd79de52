// The Slurm executor without a cluster: its parsing of squeue, its job script and sbatch line, and its
// handling of the controller's answers through stand-in sbatch/squeue/scancel scripts first on PATH, so
// that states a one-node test cluster cannot produce on demand (TIMEOUT, OUT_OF_MEMORY, a silent
// controller) are covered too. tests/slurm runs it against a real Slurm.
#include "engine/executors/slurm/slurm_executor.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engine/campaign/campaign.hpp"
#include "engine/executors/make_executor.hpp"
#include "engine/scheduler/scheduler.hpp"
#include "tests/unit/engine/campaign_fixture.hpp"

using namespace fsidoe;
using namespace fsidoe::executors;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

LaunchSpec spec_in(const fs::path& dir, int ranks = 1) {
  LaunchSpec spec;
  spec.files = {dir, 1};
  spec.job_name = "camp-0123abcd";
  spec.command = {"/opt/fsi solve/fsi-solve", (dir / "point.json").string(), "--out", dir.string()};
  spec.ranks = ranks;
  return spec;
}

TEST(SlurmQueue, ParsesIdStateNameAndAComment) {
  const auto jobs = parse_queue(
      "12|RUNNING|camp-a|fsidoe:/r/p1/attempt-1.exit\n"
      "  13|PENDING|camp-b|fsidoe:/r/with|bar/attempt-2.exit\n"
      "garbage\n"
      "14|COMPLETED|other|\n");
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs.at("12").state, "RUNNING");
  EXPECT_EQ(jobs.at("12").name, "camp-a");
  EXPECT_EQ(jobs.at("13").comment, "fsidoe:/r/with|bar/attempt-2.exit");
  EXPECT_EQ(jobs.at("14").comment, "");
}

TEST(SlurmQueue, LiveStatesAreNoEndingAndEndedOnesNameTheirCause) {
  for (const char* alive : {"PENDING", "RUNNING", "COMPLETING", "CONFIGURING", "REQUEUED", "SUSPENDED",
                            "REQUEUE_HOLD", "SIGNALING", "SOME_FUTURE_STATE"})
    EXPECT_FALSE(job_ending(alive)) << alive;
  for (const char* ended :
       {"CANCELLED", "COMPLETED", "FAILED", "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED", "BOOT_FAIL"}) {
    const auto e = job_ending(ended);
    ASSERT_TRUE(e) << ended;
    EXPECT_EQ(e->cause, ended);
    EXPECT_FALSE(e->time_limit) << ended;
    EXPECT_FALSE(e->exit_code) << ended;
  }
  EXPECT_TRUE(job_ending("TIMEOUT")->time_limit);
  EXPECT_TRUE(job_ending("DEADLINE")->time_limit);
}

TEST(SlurmClassify, BatchEndingsMapToTheLocalOutcomes) {
  using store::Outcome;
  const auto c = [](const std::string& state) {
    return scheduler::classify(*job_ending(state), true, false, false);
  };
  EXPECT_EQ(c("TIMEOUT").outcome, Outcome::timeout);
  EXPECT_TRUE(c("TIMEOUT").retryable);
  EXPECT_EQ(c("TIMEOUT").message, "the batch system stopped it at its time limit (TIMEOUT)");
  EXPECT_EQ(c("CANCELLED").outcome, Outcome::crashed);
  EXPECT_TRUE(c("CANCELLED").retryable);
  EXPECT_EQ(c("CANCELLED").message,
            "the job was cancelled outside fsidoe (CANCELLED) before it recorded an exit status");
  // The solver had checkpointed and the script recorded its 4 before the cancel reached the script.
  auto recorded = *job_ending("CANCELLED");
  recorded.exit_code = 4;
  const auto after_exit = scheduler::classify(recorded, false, false, false);
  EXPECT_EQ(after_exit.outcome, Outcome::crashed);
  EXPECT_TRUE(after_exit.retryable);
  EXPECT_EQ(after_exit.message,
            "the job was cancelled outside fsidoe (CANCELLED) after its solver exited with code 4");
  EXPECT_EQ(c("OUT_OF_MEMORY").message, "the job ran out of memory (OUT_OF_MEMORY)");
  EXPECT_EQ(c("NODE_FAIL").message, "the job ended as NODE_FAIL without recording an exit status");
  EXPECT_EQ(c("PREEMPTED").outcome, Outcome::crashed);
  // fsidoe's own timeout and cancel come first.
  EXPECT_EQ(scheduler::classify(*job_ending("CANCELLED"), true, true, false).outcome, Outcome::timeout);
  EXPECT_EQ(scheduler::classify(*job_ending("TIMEOUT"), true, false, true).outcome, Outcome::cancelled);
}

TEST(SlurmScript, RunsTheSolverUnderSrunAndRecordsItsExitAtomicallyAndDurably) {
  const fs::path dir = "/runs/c/p0001";
  const auto script = job_script(spec_in(dir, 2));
  EXPECT_NE(script.find("# job name: camp-0123abcd\n"), std::string::npos) << script;
  EXPECT_NE(script.find("srun --mpi=pmix --ntasks=2 --kill-on-bad-exit=1 '/opt/fsi solve/fsi-solve' "
                        "'/runs/c/p0001/point.json' '--out' '/runs/c/p0001'\n"),
            std::string::npos)
      << script;
  EXPECT_NE(script.find("printf 'exit %d\\n' \"$code\" > '/runs/c/p0001/attempt-1.exit.tmp' && sync "
                        "'/runs/c/p0001/attempt-1.exit.tmp' && mv -f '/runs/c/p0001/attempt-1.exit.tmp' "
                        "'/runs/c/p0001/attempt-1.exit' && sync '/runs/c/p0001'\n"),
            std::string::npos)
      << script;
}

TEST(SlurmScript, SbatchLineCarriesNameTasksFilesAndTheLimitInWholeMinutes) {
  auto spec = spec_in("/runs/c/p0001");
  spec.time_limit_s = 61;
  SlurmSettings settings;
  settings.partition = "short";
  settings.account = "fsi-lab";
  const std::vector<std::string> expected = {"sbatch",
                                             "--parsable",
                                             "--job-name=camp-0123abcd",
                                             "--comment=fsidoe:/runs/c/p0001/attempt-1.exit",
                                             "--ntasks=1",
                                             "--chdir=/runs/c/p0001",
                                             "--output=/runs/c/p0001/attempt-1.out",
                                             "--error=/runs/c/p0001/attempt-1.err",
                                             "--open-mode=append",
                                             "--time=2",
                                             "--partition=short",
                                             "--account=fsi-lab",
                                             "/runs/c/p0001/attempt-1.sbatch"};
  EXPECT_EQ(sbatch_arguments(spec, settings), expected);
}

// sbatch, squeue and scancel stand-ins in a temporary directory first on PATH. squeue prints the file
// `queue` (or fails while `down` exists); sbatch prints `submit` (or fails with the text of `reject`);
// every call is logged in `calls`.
class FakeSlurm : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) / ("fake-slurm-" + std::to_string(::getpid()) + "-" +
                                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "bin");
    fs::create_directories(dir_ / "point");
    const std::string d = dir_.string();
    script("squeue", "[ -e '" + d +
                         "/down' ] && { echo 'squeue: error: Unable to contact slurm controller' >&2; "
                         "exit 1; }\ncat '" +
                         d + "/queue' 2>/dev/null\n");
    script("sbatch",
           "[ -e '" + d + "/reject' ] && { cat '" + d + "/reject' >&2; exit 1; }\ncat '" + d + "/submit'\n");
    script("scancel", "exit 0\n");
    write_text(dir_ / "submit", "77;cluster\n");
    write_text(dir_ / "queue", "");
    path_ = std::getenv("PATH");
    setenv("PATH", (d + "/bin:" + path_).c_str(), 1);
    settings_.poll_interval_s = 0;  // a fresh look at every call
    settings_.max_backoff_s = 0;
  }
  void TearDown() override {
    setenv("PATH", path_.c_str(), 1);
    fs::remove_all(dir_);
  }
  void script(const std::string& name, const std::string& body) {
    const auto path = dir_ / "bin" / name;
    write_text(path, "#!/bin/sh\necho " + name + " \"$@\" >> '" + (dir_ / "calls").string() + "'\n" + body);
    fs::permissions(path, fs::perms::owner_all);
  }
  void queue(const std::string& state, const std::string& id = "77") {
    write_text(dir_ / "queue",
               id + "|" + state + "|camp-0123abcd|" + job_comment({dir_ / "point", 1}) + "\n");
  }

  fs::path dir_;
  std::string path_;
  SlurmSettings settings_;
};

TEST_F(FakeSlurm, LaunchWritesTheScriptAndTheJobIdBesideTheAttempt) {
  SlurmExecutor executor(settings_);
  const auto job = executor.launch(spec_in(dir_ / "point"));
  EXPECT_EQ(job.job_id, "77");
  EXPECT_EQ(read_text(dir_ / "point" / "attempt-1.jobid"), "77\n");
  EXPECT_TRUE(fs::exists(dir_ / "point" / "attempt-1.sbatch"));
  EXPECT_TRUE(executor.was_started(job.files));
}

TEST_F(FakeSlurm, ASilentControllerDelaysSubmissionAndTrackingButEndsNothing) {
  SlurmExecutor executor(settings_);
  write_text(dir_ / "reject",
             "sbatch: error: Batch job submission failed: Unable to contact slurm controller\n");
  EXPECT_THROW(executor.launch(spec_in(dir_ / "point")), Unavailable);
  write_text(dir_ / "reject",
             "sbatch: error: Batch job submission failed: Invalid partition name specified\n");
  try {
    executor.launch(spec_in(dir_ / "point"));
    ADD_FAILURE() << "an invalid partition is no reason to wait";
  } catch (const Unavailable&) {
    ADD_FAILURE() << "an invalid partition is no reason to wait";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(
        e.what(),
        "sbatch failed: sbatch: error: Batch job submission failed: Invalid partition name specified");
  }
  fs::remove(dir_ / "reject");
  setenv("PATH", "/nonexistent", 1);
  try {
    executor.launch(spec_in(dir_ / "point"));
    ADD_FAILURE() << "without sbatch there is nothing to wait for";
  } catch (const Unavailable&) {
    ADD_FAILURE() << "without sbatch there is nothing to wait for";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "sbatch failed: cannot execute sbatch: No such file or directory");
  }
  setenv("PATH", (dir_.string() + "/bin:" + path_).c_str(), 1);
  const auto job = executor.launch(spec_in(dir_ / "point"));
  write_text(dir_ / "down", "");
  bool gone = true;
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(executor.poll(job, gone));
    EXPECT_FALSE(gone);
  }
  fs::remove(dir_ / "down");
  queue("RUNNING");
  EXPECT_FALSE(executor.poll(job, gone));
  queue("TIMEOUT");
  EXPECT_FALSE(executor.poll(job, gone)) << "an ending without an exit record counts at the second look";
  const auto status = executor.poll(job, gone);
  ASSERT_TRUE(status);
  EXPECT_TRUE(gone);
  EXPECT_TRUE(status->time_limit);
  EXPECT_EQ(status->cause, "TIMEOUT");
}

TEST_F(FakeSlurm, AnExitRecordWinsOverTheQueueAndAForgottenJobIsGone) {
  SlurmExecutor executor(settings_);
  const auto job = executor.launch(spec_in(dir_ / "point"));
  queue("COMPLETED");
  write_text(job.files.exit(), "exit 3\n");
  bool gone = true;
  EXPECT_FALSE(executor.poll(job, gone));  // a failed record's ending counts at the second look
  auto status = executor.poll(job, gone);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->exit_code, 3);
  EXPECT_FALSE(gone);

  fs::remove(job.files.exit());
  write_text(dir_ / "queue", "");
  EXPECT_FALSE(executor.poll(job, gone));
  status = executor.poll(job, gone);
  ASSERT_TRUE(status);
  EXPECT_TRUE(gone);
  EXPECT_EQ(status->cause, "");
  EXPECT_EQ(scheduler::classify(*status, gone, false, false).message,
            "the solver vanished without recording an exit status");
}

TEST_F(FakeSlurm, AFailedExitRecordWaitsForTheJobsFinalState) {
  SlurmExecutor executor(settings_);
  const auto job = executor.launch(spec_in(dir_ / "point"));
  // Slurm's time limit: the script still records srun's code (137 for a solver killed after KillWait).
  write_text(job.files.exit(), "exit 137\n");
  bool gone = true;
  queue("COMPLETING");
  EXPECT_FALSE(executor.poll(job, gone));
  queue("TIMEOUT");
  EXPECT_FALSE(executor.poll(job, gone));  // an ending counts once a later look still shows it
  const auto status = executor.poll(job, gone);
  ASSERT_TRUE(status);
  EXPECT_FALSE(gone);
  EXPECT_EQ(status->exit_code, 137);
  EXPECT_TRUE(status->time_limit);
  const auto c = scheduler::classify(*status, gone, false, false);
  EXPECT_EQ(c.outcome, store::Outcome::timeout);
  EXPECT_EQ(c.message, "the batch system stopped it at its time limit (TIMEOUT)");
}

TEST_F(FakeSlurm, ARequeuedJobPassingThroughFailedIsNotEnded) {
  SlurmExecutor executor(settings_);
  const auto job = executor.launch(spec_in(dir_ / "point"));
  bool gone = false;
  for (const char* state : {"RUNNING", "FAILED", "PENDING", "RUNNING", "COMPLETING"}) {
    queue(state);
    EXPECT_FALSE(executor.poll(job, gone)) << state;
  }
  queue("OUT_OF_MEMORY");
  EXPECT_FALSE(executor.poll(job, gone));
  const auto status = executor.poll(job, gone);
  ASSERT_TRUE(status);
  EXPECT_TRUE(gone);
  EXPECT_EQ(scheduler::classify(*status, gone, false, false).message,
            "the job ran out of memory (OUT_OF_MEMORY)");
}

// Requeued after the solver checkpointed and the script recorded its 4 (preemption, scontrol requeue): the
// record is the stopped run's; the job is followed through its next run, whose record counts.
TEST_F(FakeSlurm, AnExitRecordBeforeARequeueIsTheStoppedRunsNotTheJobs) {
  SlurmExecutor executor(settings_);
  const auto job = executor.launch(spec_in(dir_ / "point"));
  write_text(job.files.exit(), "exit 4\n");
  bool gone = false;
  for (const char* state : {"FAILED", "PENDING"}) {
    queue(state);
    EXPECT_FALSE(executor.poll(job, gone)) << state;
  }
  EXPECT_FALSE(fs::exists(job.files.exit())) << "the stopped run's record is dropped";
  for (const char* state : {"PENDING", "RUNNING"}) {
    queue(state);
    EXPECT_FALSE(executor.poll(job, gone)) << state;
  }
  write_text(job.files.exit(), "exit 0\n");
  const auto status = executor.poll(job, gone);
  ASSERT_TRUE(status);
  EXPECT_FALSE(gone);
  EXPECT_EQ(status->exit_code, 0);
}

TEST_F(FakeSlurm, AJobWhoseSubmissionGotNoAnswerIsCancelledWhenItShowsUp) {
  script("sbatch", "[ -e '" + dir_.string() + "/slow' ] && sleep 5\ncat '" + dir_.string() + "/submit'\n");
  settings_.command_timeout_s = 0.3;
  SlurmExecutor executor(settings_);
  write_text(dir_ / "slow", "");
  EXPECT_THROW(executor.launch(spec_in(dir_ / "point")), Unavailable);
  // The controller had queued it all the same (as job 88); the point's next attempt is job 77.
  fs::remove(dir_ / "slow");
  auto again = spec_in(dir_ / "point");
  again.files.attempt = 2;
  const auto job = executor.launch(again);
  write_text(dir_ / "queue", "88|PENDING|camp-0123abcd|" + job_comment({dir_ / "point", 1}) +
                                 "\n77|PENDING|camp-0123abcd|" + job_comment(again.files) + "\n");
  bool gone = false;
  EXPECT_FALSE(executor.poll(job, gone));
  const auto calls = read_text(dir_ / "calls");
  EXPECT_NE(calls.find("scancel 88\n"), std::string::npos) << calls;
  EXPECT_EQ(calls.find("scancel 77"), std::string::npos) << calls;
}

TEST_F(FakeSlurm, AdoptionFindsAJobByNameAndCommentWhenItsIdFileIsMissing) {
  {
    SlurmExecutor before_the_kill(settings_);
    before_the_kill.launch(spec_in(dir_ / "point"));
  }
  const AttemptFiles files{dir_ / "point", 1};
  fs::remove(files.job_id());
  queue("PENDING");
  SlurmExecutor restarted(settings_);
  EXPECT_TRUE(restarted.was_started(files));
  const auto job = restarted.adopt(files);
  ASSERT_TRUE(job);
  EXPECT_EQ(job->job_id, "77");
  EXPECT_EQ(read_text(files.job_id()), "77\n");
  EXPECT_TRUE(restarted.is_queued(*job));
  // Another attempt of the same point (same name, other comment) is not this one.
  EXPECT_FALSE(restarted.adopt({dir_ / "point", 2}));
  // No script: never submitted, and nothing to wait for.
  EXPECT_FALSE(restarted.was_started({dir_ / "point", 2}));
  EXPECT_EQ(restarted.start_grace_s({dir_ / "point", 2}), 0);
}

TEST_F(FakeSlurm, MaxQueuedBoundsThePendingJobs) {
  settings_.max_queued = 1;
  SlurmExecutor executor(settings_);
  EXPECT_TRUE(executor.can_launch());
  const auto job = executor.launch(spec_in(dir_ / "point"));
  queue("PENDING");
  EXPECT_FALSE(executor.can_launch());
  queue("RUNNING");
  EXPECT_TRUE(executor.can_launch());
  (void)job;
}

TEST_F(FakeSlurm, TerminateCancelsAPendingJobAndSignalsTheStepsOfARunningOne) {
  SlurmExecutor executor(settings_);
  const auto job = executor.launch(spec_in(dir_ / "point"));
  executor.terminate(job);
  executor.kill(job);
  const auto calls = read_text(dir_ / "calls");
  EXPECT_NE(calls.find("scancel --state=PENDING 77\nscancel --signal=TERM 77\nscancel 77\n"),
            std::string::npos)
      << calls;
}

TEST(MakeExecutor, TheCampaignsBackendChoosesTheExecutor) {
  auto doc = reference_campaign();
  EXPECT_EQ(executors::make_executor(campaign::parse(doc).executor, "/proc/self/exe", {})->name(), "local");
  doc["executor"]["backend"] = "slurm";
  const auto slurm = executors::make_executor(campaign::parse(doc).executor, "/proc/self/exe", {});
  EXPECT_EQ(slurm->name(), "slurm");
  EXPECT_TRUE(slurm->launches_ranks());
}

}  // namespace

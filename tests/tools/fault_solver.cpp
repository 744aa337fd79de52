// fsidoe-fault-solver: a stand-in for fsi-solve that misbehaves on request, so the engine's scheduler,
// executor and crash recovery can be tested without the physics. A test tool only: the product always
// runs the real fsi-solve.
//
// Usage: fsidoe-fault-solver POINT.json --out DIR
//        fsidoe-fault-solver --check POINT.json   (the settings check; see check() below)
//
// It honours fsi-solve's contract (docs/architecture.md, "The process boundary"): progress JSON lines on
// stdout, DIR/result.json written atomically, DIR/history.csv, exit 0 done, 2 invalid input, 3 diverged, 4
// stopped by SIGTERM after a checkpoint, anything else a crash.
//
// What it does is read from the plan file named by $FSIDOE_FAULT_PLAN (none: succeed at once):
//   {"default": ACTION, "p0003": [ACTION for launch 1, ACTION for launch 2, ...], "p0004": ACTION}
// A point's list is indexed by its launch number; past the end of the list (or for a point not named)
// "default" applies, and without a default the point succeeds.
// The launch number is 1 + the number of lines already in DIR/launches.log, to which every start appends
// "PID START_TIME LAUNCH ACTION" before acting: tests count launches per point from that file.
//
// ACTION: {"do": "succeed" | "crash" | "hang" | "diverge" | "invalid" | "partial", ...options}
//   sleep_s: float     seconds to work before acting (progress lines meanwhile); default 0
//   wait_for: "path"   before acting, wait until this file exists (relative paths: beside the plan file);
//                      lets a test hold a solver mid-run without sleeping for a guessed time
//   how (crash):       "exit" (default, exit code `code`, default 1) | "abort" (SIGABRT) | "segv" (SIGSEGV)
//   ignore_sigterm:    true: SIGTERM is ignored (only SIGKILL stops it); default false
//   message:           text for diverge/invalid/crash (stderr, and result.json for diverge)
//   result (succeed):  the text written as result.json instead of the computed result (e.g. "1e999")
//   warnings (succeed): ["text", ...]: the computed result's warnings
//   write:             {"NAME": "text"}: files written in DIR before acting (attempt-N.exit, history.csv...)
//   fifo, symlink:     ["NAME"], {"NAME": "TARGET"}: named pipes and symbolic links made in DIR before acting
//   stdout, stderr:    text written to stdout / stderr before acting (malformed progress lines), each
//                      character U+0000-U+00FF as one byte: "\u00ff" writes the byte 0xFF, no UTF-8
//   long_line:         N: then a line of N bytes on stdout (no progress line can be that long)
// A write that fails for want of space ends the run with exit code 75, as fsi-solve does.
// On SIGTERM (unless ignored) at any time it writes DIR/checkpoint.json and exits 4, like fsi-solve.
// Under mpirun only rank 0 does any of this; the other ranks exit 0 at once.
// Success: objectives thrust = St·h_s_star·1e3, bending_deg = 100·St, twist_deg = 1e4·h_s_star,
// n_fsi = 4 + St (parameters missing from the point count as 1), so tests can check ingested values;
// nondim: the point's parameters and, where they determine them, the case's derived numbers (γ_thrust,
// γ_FSI, ...) from solver/nondim, as fsi-solve reports them.
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include "solver/io/atomic_file.hpp"
#include "solver/nondim/nondim.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

volatile sig_atomic_t sigterm_received = 0;
void on_sigterm(int) { sigterm_received = 1; }

struct Context {
  fs::path out;
  std::string point;
  int launch = 0;
  json parameters;
  std::string case_name;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using fsidoe::io::write_atomically;

double elapsed_s(const Context& c) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - c.started).count();
}

double parameter(const Context& c, const char* name) {
  const auto it = c.parameters.find(name);
  return it != c.parameters.end() && it->is_number() ? it->get<double>() : 1.0;
}

[[noreturn]] void stop_after_checkpoint(const Context& c) {
  write_atomically(c.out / "checkpoint.json",
                   json{{"point", c.point}, {"launch", c.launch}, {"t", elapsed_s(c)}}.dump() + "\n");
  std::cerr << "fault-solver: " << c.point << " launch " << c.launch << ": SIGTERM, checkpoint written"
            << std::endl;
  std::exit(4);
}

// Waits up to `seconds` (forever when negative) with SIGTERM blocked except inside ppoll, so a signal
// arriving between the check and the wait cannot be missed.
void wait_interruptibly(const Context& c, double seconds, const sigset_t& unblocked) {
  if (sigterm_received) stop_after_checkpoint(c);
  timespec ts{};
  if (seconds >= 0) {
    ts.tv_sec = static_cast<time_t>(seconds);
    ts.tv_nsec = static_cast<long>((seconds - static_cast<double>(ts.tv_sec)) * 1e9);
  }
  ::ppoll(nullptr, 0, seconds >= 0 ? &ts : nullptr, &unblocked);
  if (sigterm_received) stop_after_checkpoint(c);
}

void progress(const Context& c, int step, int steps) {
  std::cout
      << json{{"t", elapsed_s(c)}, {"step", step}, {"steps", steps}, {"n_fsi", 4}, {"residual", 1e-7}}.dump()
      << std::endl;
}

// Works for `sleep_s` seconds in ten steps, one progress line each.
void work(const Context& c, double sleep_s, const sigset_t& unblocked) {
  const int steps = 10;
  for (int step = 1; step <= steps; ++step) {
    const auto until = c.started + std::chrono::duration<double>(sleep_s * step / steps);
    for (auto now = std::chrono::steady_clock::now(); now < until; now = std::chrono::steady_clock::now())
      wait_interruptibly(c, std::chrono::duration<double>(until - now).count(), unblocked);
    progress(c, step, steps);
  }
}

json result(const Context& c) {
  const double St = parameter(c, "St"), h = parameter(c, "h_s_star");
  json numbers = json::object();
  fsidoe::nondim::ParameterValues given;
  for (const auto& [name, value] : c.parameters.items())
    if (value.is_number()) numbers[name] = value, given[name] = value.get<double>();
  try {
    for (const auto& [name, value] : fsidoe::nondim::to_map(fsidoe::nondim::compute(c.case_name, given)))
      numbers[name] = value;
  } catch (const fsidoe::nondim::ParameterError&) {
    // A point without the case's full parameter set (some fault tests) reports its parameters only.
  }
  return {{"status", "converged"},
          {"objectives",
           {{"thrust", St * h * 1e3}, {"bending_deg", 100 * St}, {"twist_deg", 1e4 * h}, {"n_fsi", 4 + St}}},
          {"nondim", numbers},
          {"cost", {{"wall_s", elapsed_s(c)}, {"ranks", 1}, {"steps", 10}, {"fsi_iterations", 40}}},
          {"solver", {{"version", "fault-solver"}, {"fluid", "none"}, {"coupling", "none"}}}};
}

// The characters U+0000-U+00FF of UTF-8 `text` as one byte each (JSON strings cannot hold other bytes).
std::string as_bytes(const std::string& text) {
  std::string bytes;
  for (size_t i = 0; i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if ((byte & 0xE0) == 0xC0 && i + 1 < text.size())
      bytes += static_cast<char>(((byte & 0x1F) << 6) | (static_cast<unsigned char>(text[++i]) & 0x3F));
    else
      bytes += static_cast<char>(byte);
  }
  return bytes;
}

int act(const Context& c, const json& action, const fs::path& plan_dir, const sigset_t& unblocked) {
  const std::string what = action.value("do", "succeed");
  const std::string message = action.value("message", "");
  if (action.value("ignore_sigterm", false)) std::signal(SIGTERM, SIG_IGN);
  const json writes = action.value("write", json::object()), fifos = action.value("fifo", json::array()),
             links = action.value("symlink", json::object());
  for (const auto& [name, text] : writes.items())
    std::ofstream(c.out / name, std::ios::binary | std::ios::trunc) << text.get<std::string>();
  for (const auto& name : fifos) {
    fs::remove(c.out / name.get<std::string>());
    if (::mkfifo((c.out / name.get<std::string>()).c_str(), 0644) != 0)
      throw std::runtime_error("cannot make the FIFO " + name.get<std::string>());
  }
  for (const auto& [name, target] : links.items()) {
    fs::remove(c.out / name);
    fs::create_symlink(target.get<std::string>(), c.out / name);
  }
  std::cout << as_bytes(action.value("stdout", ""));
  if (const size_t n = action.value("long_line", 0); n > 0) std::cout << std::string(n, 'y') << "\n";
  std::cout << std::flush;
  std::cerr << as_bytes(action.value("stderr", "")) << std::flush;
  work(c, action.value("sleep_s", 0.0), unblocked);
  if (action.contains("wait_for")) {
    fs::path release = action["wait_for"].get<std::string>();
    if (release.is_relative()) release = plan_dir / release;
    while (!fs::exists(release)) wait_interruptibly(c, 0.01, unblocked);
  }
  const std::string who = "fault-solver: " + c.point + " launch " + std::to_string(c.launch) + ": ";
  if (what == "succeed") {
    if (fs::symlink_status(c.out / "history.csv").type() != fs::file_type::symlink) {
      std::ostringstream history;
      history << "t,C_T,C_L,tip_deflection,bending,twist,n_fsi\n";
      for (int i = 0; i < 10; ++i) history << 0.1 * i << ",0.1,0,0,0,0,4\n";
      write_atomically(c.out / "history.csv", history.str());
    }
    json computed = result(c);
    if (action.contains("warnings")) computed["warnings"] = action["warnings"];
    write_atomically(c.out / "result.json", action.contains("result") ? action["result"].get<std::string>()
                                                                      : computed.dump(2) + "\n");
    std::cerr << who << "converged" << std::endl;
    return 0;
  }
  if (what == "crash") {
    const std::string how = action.value("how", "exit");
    std::cerr << who << "crashing (" << how << ")" << (message.empty() ? "" : ": " + message) << std::endl;
    if (how == "abort") std::abort();
    if (how == "segv") {
      std::signal(SIGSEGV, SIG_DFL);
      std::raise(SIGSEGV);
    }
    return action.value("code", 1);
  }
  if (what == "hang") {
    std::cerr << who << "hanging until signalled" << std::endl;
    for (;;) wait_interruptibly(c, -1, unblocked);
  }
  if (what == "diverge") {
    const std::string why = message.empty() ? "coupling residual grew past 1e3" : message;
    write_atomically(c.out / "result.json",
                     json{{"status", "diverged"}, {"message", why}, {"step", 10}}.dump(2) + "\n");
    std::cerr << who << "diverged: " << why << std::endl;
    return 3;
  }
  if (what == "invalid") {
    std::cerr << "error: " << (message.empty() ? "the point file is invalid (injected)" : message)
              << std::endl;
    return 2;
  }
  if (what == "partial") {
    const std::string full = result(c).dump(2);
    // Written in place, not renamed: the torn file a solver killed mid-write would leave. Torn inside the
    // name "thrust", past cost.wall_s (whose digits vary), so the parser's message is always the same.
    std::ofstream(c.out / "result.json", std::ios::trunc) << full.substr(0, full.find("\"thrust\"") + 4);
    std::cerr << who << "wrote a partial result.json" << std::endl;
    return 0;
  }
  std::cerr << "fault-solver: unknown action \"" << what << "\"" << std::endl;
  return 64;
}

std::optional<unsigned long long> own_start_time() {
  const std::string stat = read_text("/proc/self/stat");
  std::istringstream fields(stat.substr(stat.rfind(')') + 2));
  std::string field;
  for (int i = 3; i < 22; ++i) fields >> field;
  unsigned long long start = 0;
  if (fields >> start) return start;
  return std::nullopt;
}

}  // namespace

// `--check POINT.json`: the engine's validation of the solver settings before anything is stored. It
// accepts any readable point file, unless the plan lists "check" lines ("JSON-POINTER: message"): then it
// prints them on stderr and exits 2, as fsi-solve does for bad settings.
int check(const char* point_path) {
  try {
    (void)json::parse(read_text(point_path)).at("parameters");
  } catch (const std::exception& e) {
    std::cerr << "/: " << e.what() << std::endl;
    return 2;
  }
  const char* plan_path = std::getenv("FSIDOE_FAULT_PLAN");
  if (!plan_path || !*plan_path) return 0;
  try {
    const json plan = json::parse(read_text(plan_path));
    if (!plan.contains("check")) return 0;
    for (const auto& line : plan["check"]) std::cerr << line.get<std::string>() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fault-solver: bad plan " << plan_path << ": " << e.what() << std::endl;
    return 64;
  }
}

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--check") return check(argv[2]);
  if (argc != 4 || std::string(argv[2]) != "--out") {
    std::cerr << "usage: fsidoe-fault-solver POINT.json --out DIR | --check POINT.json" << std::endl;
    return 2;
  }
  // SIGTERM stays blocked except while waiting, where ppoll unblocks it atomically.
  struct sigaction term {};
  term.sa_handler = on_sigterm;
  sigemptyset(&term.sa_mask);
  ::sigaction(SIGTERM, &term, nullptr);
  sigset_t blocked, unblocked;
  sigemptyset(&blocked);
  sigaddset(&blocked, SIGTERM);
  ::sigprocmask(SIG_BLOCK, &blocked, &unblocked);
  sigdelset(&unblocked, SIGTERM);

  // Under `mpirun -np R` only rank 0 acts and writes files; the others end at once, successfully, so that
  // mpirun's exit status is rank 0's.
  if (const char* rank = std::getenv("OMPI_COMM_WORLD_RANK"); rank && std::string(rank) != "0") return 0;

  Context c;
  c.out = argv[3];
  json point;
  try {
    point = json::parse(read_text(argv[1]));
    c.point = point.at("point").get<std::string>();
    c.parameters = point.at("parameters");
    c.case_name = point.value("case", "plunging_airfoil");
  } catch (const std::exception& e) {
    std::cerr << "error: " << argv[1] << ": " << e.what() << std::endl;
    return 2;
  }

  json plan = json::object();
  fs::path plan_dir = fs::current_path();
  if (const char* plan_path = std::getenv("FSIDOE_FAULT_PLAN"); plan_path && *plan_path) {
    try {
      plan = json::parse(read_text(plan_path));
      plan_dir = fs::absolute(plan_path).parent_path();
    } catch (const std::exception& e) {
      std::cerr << "fault-solver: bad plan " << plan_path << ": " << e.what() << std::endl;
      return 64;
    }
  }

  // The launch number: one more than the launches this directory has seen.
  const auto log_path = c.out / "launches.log";
  {
    std::ifstream log(log_path);
    std::string line;
    while (std::getline(log, line)) ++c.launch;
    ++c.launch;
  }
  json action = plan.value("default", json{{"do", "succeed"}});
  if (plan.contains(c.point)) {
    const json& entry = plan[c.point];
    if (entry.is_object())
      action = entry;
    else if (entry.is_array() && c.launch <= static_cast<int>(entry.size()))
      action = entry[c.launch - 1];
  }
  {
    // One write(2) with O_APPEND: the line lands whole even if another process appends too.
    std::ostringstream line;
    line << ::getpid() << " " << own_start_time().value_or(0) << " " << c.launch << " "
         << action.value("do", "succeed") << "\n";
    const std::string text = line.str();
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0 || ::write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
      std::cerr << "fault-solver: cannot append to " << log_path << ": " << std::strerror(errno) << std::endl;
      return 64;
    }
    ::close(fd);
  }
  try {
    return act(c, action, plan_dir, unblocked);
  } catch (const std::system_error& e) {
    std::cerr << "fault-solver: " << e.what() << std::endl;
    return fsidoe::io::is_no_space(e.code()) ? 75 : 64;
  } catch (const std::exception& e) {
    std::cerr << "fault-solver: " << e.what() << std::endl;
    return 64;
  }
}

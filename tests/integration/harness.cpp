#include "tests/integration/harness.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

namespace fsidoe::it {

namespace {

// The fsidoe under test: the one built beside these tests, or $FSIDOE_IT_FSIDOE (another build of it,
// e.g. one with a deliberate fault, to check that these tests notice).
std::string fsidoe_binary() {
  const char* other = std::getenv("FSIDOE_IT_FSIDOE");
  return other && *other ? other : FSIDOE_BIN;
}

double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

bool eventually(const std::function<bool()>& condition, double timeout_s) {
  const double deadline = seconds_now() + timeout_s;
  while (true) {
    if (condition()) return true;
    if (seconds_now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string untimed(const std::string& text) {
  static const std::regex stamp(
      R"(^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z (?=(debug|info|warning|error): ))");
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    out += std::regex_replace(line, stamp, "", std::regex_constants::format_first_only);
    if (!in.eof()) out += '\n';
  }
  return out;
}

std::optional<unsigned long long> start_time(pid_t pid) {
  const std::string stat = read_text("/proc/" + std::to_string(pid) + "/stat");
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(stat.substr(close + 2));
  char state = 0;
  fields >> state;
  if (state == 'Z' || state == 'X') return std::nullopt;
  std::string field;
  for (int i = 4; i < 22; ++i) fields >> field;
  unsigned long long start = 0;
  if (!(fields >> start)) return std::nullopt;
  return start;
}

bool alive(pid_t pid, unsigned long long start) {
  const auto now = start_time(pid);
  return now && *now == start;
}

Process::Process(const std::vector<std::string>& argv, const fs::path& cwd,
                 const std::vector<std::string>& env, const fs::path& out, const fs::path& err)
    : out_(out), err_(err) {
  std::vector<std::string> storage = argv;
  std::vector<char*> args;
  for (auto& a : storage) args.push_back(a.data());
  args.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // No core files from the solvers' injected aborts and segfaults (the limit is inherited).
    const rlimit no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (o < 0 || e < 0 || in < 0) ::_exit(126);
    ::dup2(in, 0);
    ::dup2(o, 1);
    ::dup2(e, 2);
    for (const auto& kv : env) ::putenv(const_cast<char*>(kv.c_str()));
    ::execv(args[0], args.data());
    ::_exit(127);
  }
}

Process::~Process() {
  if (!exit_code_) kill9();
}

std::optional<int> Process::wait(double timeout_s) {
  if (exit_code_) return exit_code_;
  int status = 0;
  const bool ended = eventually([&] { return ::waitpid(pid_, &status, WNOHANG) == pid_; }, timeout_s);
  if (!ended) return std::nullopt;
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return exit_code_;
}

void Process::kill9() {
  if (exit_code_) return;
  ::kill(pid_, SIGKILL);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  exit_code_ = 128 + SIGKILL;
}

namespace {

sockaddr_in ipv4_address(const std::string& address, int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  if (::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1)
    throw std::invalid_argument("not an IPv4 address: " + address);
  return a;
}

// The body once the head and Content-Length bytes (or, without one, the end of the stream) are in.
std::optional<HttpReply> parse_reply(const std::string& received, bool ended) {
  const auto head_end = received.find("\r\n\r\n");
  if (head_end == std::string::npos) return std::nullopt;
  std::istringstream head(received.substr(0, head_end));
  std::string version, line;
  HttpReply reply;
  if (!(head >> version >> reply.status)) return std::nullopt;
  std::optional<size_t> length;
  std::getline(head, line);
  while (std::getline(head, line)) {
    const auto colon = line.find(':');
    std::string name = line.substr(0, colon);
    for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (colon != std::string::npos && name == "content-length") length = std::stoul(line.substr(colon + 1));
  }
  reply.body = received.substr(head_end + 4);
  if (length ? reply.body.size() < *length : !ended) return std::nullopt;
  if (length) reply.body.resize(*length);
  return reply;
}

}  // namespace

std::optional<HttpReply> http_get(const std::string& address, int port, const std::string& path,
                                  double timeout_s) {
  const sockaddr_in to = ipv4_address(address, port);
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return std::nullopt;
  std::optional<HttpReply> reply;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof to) == 0) {
    const std::string request = "GET " + path + " HTTP/1.1\r\nHost: " + address + ":" + std::to_string(port) +
                                "\r\nConnection: close\r\n\r\n";
    if (::send(fd, request.data(), request.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(request.size())) {
      const double deadline = seconds_now() + timeout_s;
      std::string received;
      char buffer[65536];
      for (double now = seconds_now(); !reply && now < deadline; now = seconds_now()) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, static_cast<int>((deadline - now) * 1000) + 1) <= 0) continue;
        const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
        if (n > 0) received.append(buffer, static_cast<size_t>(n));
        reply = parse_reply(received, n <= 0);
        if (n <= 0) break;
      }
    }
  }
  ::close(fd);
  return reply;
}

HeldPort::HeldPort(int port) {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a = ipv4_address("127.0.0.1", port);
  socklen_t size = sizeof a;
  if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd_, 1) != 0 ||
      ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &size) != 0) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    port_ = port;
    return;
  }
  port_ = ntohs(a.sin_port);
}

HeldPort::~HeldPort() {
  if (fd_ >= 0) ::close(fd_);
}

std::string label(int index) {
  char text[16];
  std::snprintf(text, sizeof text, "p%04d", index);
  return text;
}

void EngineTest::SetUp() {
  std::string pattern = (fs::temp_directory_path() / "fsidoe-it-XXXXXX").string();
  ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
  dir_ = pattern;
  db_ = dir_ / "store.db";
  campaign_file_ = dir_ / "campaign.json";
  plan_ = dir_ / "plan.json";
  write_campaign(campaign());
  write_plan(json::object());
}

void EngineTest::TearDown() {
  stop_solvers();
  // A failed test keeps its directory (store, point files, logs) for a look.
  if (HasFailure())
    std::cerr << "kept " << dir_ << " for inspection\n";
  else
    fs::remove_all(dir_);
}

json EngineTest::campaign(const json& patch) {
  json c = {
      {"name", "t"},
      {"case", "plunging_airfoil"},
      {"fixed", {{"Re", 9000}, {"rho_star", 7.8}, {"h_a_star", 0.194}, {"nu", 0.3}, {"E_star", 2.1e10}}},
      {"variables",
       {{{"name", "St"}, {"min", 0.075}, {"max", 0.4}},
        {{"name", "h_s_star"}, {"min", 5.6e-4}, {"max", 4.23e-3}, {"scale", "log"}}}},
      {"design", {{"training_points", 10}, {"test_points", 2}, {"seed", 1}}},
      {"solver", {{"fluid", {{"model", "panel2d"}}}, {"ranks", 1}, {"timeout_s", 30}}},
      {"executor", {{"backend", "local"}, {"slots", 2}, {"retries", 1}, {"kill_grace_s", 1}}}};
  c.merge_patch(patch);
  return c;
}

void EngineTest::write_campaign(const json& c) { std::ofstream(campaign_file_) << c.dump(2) << "\n"; }

void EngineTest::write_plan(const json& plan) {
  // Through a rename: a solver starting meanwhile reads the old plan or the new one, never half.
  const auto tmp = plan_.string() + ".tmp";
  std::ofstream(tmp) << plan.dump(2) << "\n";
  fs::rename(tmp, plan_);
}

std::unique_ptr<Process> EngineTest::start_run(const std::vector<std::string>& serve_options,
                                               const std::vector<std::string>& global) {
  static int runs = 0;
  const std::string n = std::to_string(++runs);
  std::vector<std::string> argv = {fsidoe_binary()};
  argv.insert(argv.end(), global.begin(), global.end());
  argv.insert(argv.end(), {"run", campaign_file_.string(), "--db", db_.string(), "--solver", FAULT_SOLVER});
  argv.insert(argv.end(), serve_options.begin(), serve_options.end());
  return std::make_unique<Process>(argv, dir_,
                                   std::vector<std::string>{"FSIDOE_FAULT_PLAN=" + plan_.string()},
                                   dir_ / ("run-" + n + ".out"), dir_ / ("run-" + n + ".err"));
}

Output EngineTest::fsidoe(const std::vector<std::string>& args, double timeout_s) {
  static int commands = 0;
  const std::string n = std::to_string(++commands);
  std::vector<std::string> argv = {fsidoe_binary()};
  argv.insert(argv.end(), args.begin(), args.end());
  Process p(argv, dir_, {"FSIDOE_FAULT_PLAN=" + plan_.string()}, dir_ / ("cmd-" + n + ".out"),
            dir_ / ("cmd-" + n + ".err"));
  Output o;
  const auto code = p.wait(timeout_s);
  EXPECT_TRUE(code.has_value()) << "fsidoe " << args.front() << " still running after " << timeout_s << " s";
  o.code = code.value_or(-1);
  o.out = p.out();
  o.err = p.err();
  return o;
}

Output EngineTest::run(double timeout_s) {
  auto p = start_run();
  Output o;
  const auto code = p->wait(timeout_s);
  EXPECT_TRUE(code.has_value()) << "fsidoe run still running after " << timeout_s << " s";
  o.code = code.value_or(-1);
  o.out = p->out();
  o.err = p->err();
  return o;
}

std::vector<Launch> EngineTest::launches(const std::string& label) const {
  std::vector<Launch> list;
  std::istringstream lines(read_text(point_dir(label) / "launches.log"));
  for (Launch l; lines >> l.pid >> l.start_time >> l.number >> l.action;) list.push_back(l);
  return list;
}

void EngineTest::release(const std::string& name) const { std::ofstream(dir_ / name) << "go\n"; }

namespace {

// Runs `sql` on a fresh read-only connection; false (and why in `error`) when it cannot.
bool read_only_query(const fs::path& path, const std::string& sql, Rows& rows, std::string& error) {
  sqlite3* db = nullptr;
  if (!fs::exists(path) || sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    error = "cannot open " + path.string();
    sqlite3_close(db);
    return false;
  }
  sqlite3_busy_timeout(db, 5000);
  sqlite3_stmt* s = nullptr;
  bool ok = sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) == SQLITE_OK;
  if (ok) {
    int rc = 0;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      std::vector<std::string> row;
      for (int i = 0; i < sqlite3_column_count(s); ++i) {
        const auto* text = sqlite3_column_text(s, i);
        row.push_back(text ? reinterpret_cast<const char*>(text) : "NULL");
      }
      rows.push_back(std::move(row));
    }
    ok = rc == SQLITE_DONE;
  }
  if (!ok) error = sql + ": " + sqlite3_errmsg(db);
  sqlite3_finalize(s);
  sqlite3_close(db);
  return ok;
}

}  // namespace

std::optional<std::string> EngineTest::try_scalar(const std::string& sql) const {
  Rows rows;
  std::string error;
  if (!read_only_query(db_, sql, rows, error) || rows.empty() || rows[0].empty()) {
    return std::nullopt;
  }
  return rows[0][0];
}

int EngineTest::progress_events(const std::string& label) const {
  return std::stoi(
      scalar("SELECT COUNT(*) FROM events e JOIN points p ON p.id = e.point_id "
             "WHERE e.kind = 'progress' AND p.label = '" +
             label + "'"));
}

Rows EngineTest::query(const std::string& sql) const {
  Rows rows;
  std::string error;
  if (!read_only_query(db_, sql, rows, error)) ADD_FAILURE() << error;
  return rows;
}

std::string EngineTest::scalar(const std::string& sql) const {
  const auto rows = query(sql);
  return rows.empty() || rows[0].empty() ? "" : rows[0][0];
}

std::string EngineTest::point_state(const std::string& label) const {
  return scalar("SELECT state FROM points WHERE label = '" + label + "'");
}

std::map<std::string, std::string> EngineTest::point_states() const {
  std::map<std::string, std::string> states;
  for (const auto& row : query("SELECT label, state FROM points")) states[row[0]] = row[1];
  return states;
}

void EngineTest::expect_attempts(const std::string& label,
                                 const std::vector<ExpectedAttempt>& expected) const {
  SCOPED_TRACE("point " + label);
  const auto rows = query(
      "SELECT a.number, a.outcome, COALESCE(a.exit_code, 'NULL'), a.message, a.stderr_tail "
      "FROM attempts a JOIN points p ON p.id = a.point_id WHERE p.label = '" +
      label + "' ORDER BY a.number");
  ASSERT_EQ(rows.size(), expected.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE("attempt " + rows[i][0]);
    EXPECT_EQ(rows[i][0], std::to_string(i + 1));
    EXPECT_EQ(rows[i][1], expected[i].outcome);
    EXPECT_EQ(rows[i][2], expected[i].exit_code);
    EXPECT_EQ(rows[i][3], expected[i].message);
    EXPECT_NE(rows[i][4].find(expected[i].stderr_contains), std::string::npos)
        << "stderr tail: " << rows[i][4];
  }
}

void EngineTest::expect_results_match_parameters() const {
  for (const auto& row : query(
           "SELECT p.label, p.physical, r.objectives, r.history_path FROM results r JOIN points p ON p.id = "
           "r.point_id")) {
    SCOPED_TRACE("result of " + row[0]);
    const auto physical = json::parse(row[1]);
    const auto objectives = json::parse(row[2]);
    const double St = physical.at("St"), h = physical.at("h_s_star");
    EXPECT_DOUBLE_EQ(objectives.at("thrust").get<double>(), St * h * 1e3);
    EXPECT_DOUBLE_EQ(objectives.at("bending_deg").get<double>(), 100 * St);
    EXPECT_DOUBLE_EQ(objectives.at("twist_deg").get<double>(), 1e4 * h);
    EXPECT_DOUBLE_EQ(objectives.at("n_fsi").get<double>(), 4 + St);
    EXPECT_EQ(fs::path(row[3]), point_dir(row[0]) / "history.csv");
    EXPECT_TRUE(fs::exists(row[3]));
  }
}

int EngineTest::solvers_alive() const {
  int count = 0;
  if (!fs::exists(runs_dir())) return count;
  for (const auto& entry : fs::directory_iterator(runs_dir()))
    if (entry.is_directory())
      for (const auto& l : launches(entry.path().filename())) count += alive(l.pid, l.start_time) ? 1 : 0;
  return count;
}

void EngineTest::expect_no_solver_alive() const {
  if (!fs::exists(runs_dir())) return;
  for (const auto& entry : fs::directory_iterator(runs_dir())) {
    if (!entry.is_directory()) continue;
    for (const auto& l : launches(entry.path().filename()))
      EXPECT_FALSE(alive(l.pid, l.start_time)) << entry.path().filename() << " launch " << l.number;
  }
}

void EngineTest::expect_complete_with_single_launches() const {
  EXPECT_EQ(scalar("PRAGMA integrity_check"), "ok");
  const int points = std::stoi(scalar("SELECT COUNT(*) FROM points"));
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM points WHERE state = 'done'"), std::to_string(points));
  EXPECT_EQ(scalar("SELECT COUNT(*) FROM results"), std::to_string(points));
  for (int i = 1; i <= points; ++i) {
    SCOPED_TRACE("point " + label(i));
    // Launched once: never duplicated after a restart (a result already there is ingested instead).
    EXPECT_EQ(launch_count(label(i)), 1);
    // One attempt that ran (done); an attempt begun but never launched is recorded as lost.
    EXPECT_EQ(scalar("SELECT COUNT(*) FROM attempts a JOIN points p ON p.id = a.point_id WHERE p.label = '" +
                     label(i) + "' AND a.outcome = 'done'"),
              "1");
    EXPECT_EQ(scalar("SELECT COUNT(*) FROM attempts a JOIN points p ON p.id = a.point_id WHERE p.label = '" +
                     label(i) + "' AND a.outcome NOT IN ('done', 'lost')"),
              "0");
    EXPECT_EQ(scalar("SELECT attempts FROM points WHERE label = '" + label(i) + "'"), "1");
  }
  expect_results_match_parameters();
  expect_no_solver_alive();
}

void EngineTest::stop_solvers() const {
  if (!fs::exists(runs_dir())) return;
  for (const auto& point : fs::directory_iterator(runs_dir())) {
    if (!point.is_directory()) continue;
    for (const auto& file : fs::directory_iterator(point.path())) {
      const auto name = file.path().filename().string();
      if (name.rfind("attempt-", 0) != 0 || file.path().extension() != ".pid") continue;
      std::istringstream in(read_text(file.path()));
      pid_t pid = 0;
      unsigned long long start = 0;
      // The supervisor leads its own process group: the solver (and mpirun) die with the group.
      if (in >> pid >> start && pid > 0 && alive(pid, start)) ::kill(-pid, SIGKILL);
    }
    for (const auto& l : launches(point.path().filename()))
      if (alive(l.pid, l.start_time)) ::kill(l.pid, SIGKILL);
  }
}

}  // namespace fsidoe::it

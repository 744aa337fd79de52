// fsidoe: design-of-experiments campaigns over FSI simulations of flexible flapping and plunging wings.
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <optional>

#include "engine/cli/analysis_command.hpp"
#include "engine/cli/commands.hpp"
#include "engine/cli/report_command.hpp"
#include "engine/cli/surrogate_command.hpp"
#include "engine/executors/local/supervisor.hpp"
#include "solver/io/version.hpp"

namespace {

constexpr const char* kDbVariable = "FSIDOE_DB";
constexpr const char* kPortVariable = "FSIDOE_PORT";

// --db of every command that has one: the flag, else $FSIDOE_DB (when set and not empty), else fsidoe.db.
void add_db_option(CLI::App& command, std::string& db) {
  auto* option =
      command.add_option("--db", db, "the campaign store (SQLite file; default: $FSIDOE_DB, else fsidoe.db)");
  if (const char* from_environment = std::getenv(kDbVariable); from_environment && *from_environment)
    option->default_val(std::string(from_environment));
  option->capture_default_str();
}

// $FSIDOE_PORT, read when a serving command has no --port: a port number, or nothing and an error naming
// the variable.
std::optional<int> port_from_environment(std::string& error) {
  const char* text = std::getenv(kPortVariable);
  if (text == nullptr || *text == '\0') return std::nullopt;
  const std::string value = text;
  if (value.size() <= 5 && value.find_first_not_of("0123456789") == std::string::npos) {
    const int port = std::stoi(value);
    if (port <= 65535) return port;
  }
  error =
      std::string(kPortVariable) + "=\"" + value + "\" is not a port number (0 to 65535; 0: any free port)";
  return std::nullopt;
}

// The port of a serving command: --port wins over $FSIDOE_PORT; false (after saying why) when the variable
// is needed and wrong.
bool resolve_port(const CLI::Option& flag, fsidoe::cli::HttpOptions& http) {
  if (flag.count() > 0) return true;
  std::string error;
  if (const auto port = port_from_environment(error)) http.port = *port;
  if (error.empty()) return true;
  std::cerr << "error: " << error << "\n";
  return false;
}

// -v and -q of `run` and `serve`.
void add_verbosity_flags(CLI::App& command, fsidoe::cli::Verbosity& verbosity) {
  auto* verbose = command.add_flag_callback(
      "-v,--verbose", [&verbosity] { verbosity = fsidoe::cli::Verbosity::verbose; },
      "log the detail too: each dispatch and finish of the scheduler, each request");
  command
      .add_flag_callback(
          "-q,--quiet", [&verbosity] { verbosity = fsidoe::cli::Verbosity::quiet; },
          "log warnings and errors only (and the final summary)")
      ->excludes(verbose);
}

// The HTTP server's options, the same for `run` and `serve`; returns --port.
CLI::Option* add_http_options(CLI::App& command, fsidoe::cli::HttpOptions& http) {
  auto* port =
      command
          .add_option("--port", http.port, "HTTP port (default: $FSIDOE_PORT, else 8080; 0: any free port)")
          ->check(CLI::Range(0, 65535));
  command.add_option("--bind", http.bind, "HTTP address to listen on (beyond loopback: a warning)")
      ->capture_default_str();
  command
      .add_option("--allow-host", http.allow_hosts,
                  "a Host name requests may use besides the bound address (repeatable): any other is refused")
      ->allow_extra_args(false);
  command.add_flag("--token-for-reads", http.token_for_reads,
                   "the REST API's reads and event stream need the token too (the dashboard asks for it)");
  command.add_option("--access-log", http.access_log,
                     "append a line per request to this file: time, method, target, status, bytes, ms");
  return port;
}

}  // namespace

int main(int argc, char** argv) {
  // The supervisor of a solver run, started by the local executor: before anything else, to start fast.
  if (argc > 1 && std::string(argv[1]) == fsidoe::executors::kSuperviseArgument)
    return fsidoe::executors::supervise(std::vector<std::string>(argv + 2, argv + argc));
  CLI::App app{"fsidoe: design-of-experiments campaigns over FSI simulations of flapping and plunging wings"};
  app.require_subcommand(1);
  app.set_version_flag("--version", fsidoe::version_text());
  // What fsidoe creates (the store and its -wal/-shm, runs/, the point files, the solvers' outputs, which
  // inherit the mask) is its user's alone unless --umask says otherwise. Set before any command runs.
  ::umask(077);
  app.add_option_function<std::string>(
         "--umask",
         [](const std::string& mask) { ::umask(static_cast<mode_t>(std::stoul(mask, nullptr, 8))); },
         "permissions denied on the files and directories fsidoe creates, in octal (default 077: the owner "
         "only; 027: the group may read)")
      ->check([](const std::string& mask) {
        return !mask.empty() && mask.size() <= 4 && mask.find_first_not_of("01234567") == std::string::npos
                   ? std::string()
                   : "an octal mask such as 077 or 027, not \"" + mask + "\"";
      });
  int exit_code = 0;

  fsidoe::cli::RunOptions run;
  auto* run_cmd =
      app.add_subcommand("run", "lay out a campaign's design and run every point (resumes a stopped run)");
  run_cmd->add_option("campaign", run.campaign_file, "campaign file (JSON)")->required();
  add_db_option(*run_cmd, run.db);
  run_cmd->add_option("--solver", run.solver, "solver executable (default: fsi-solve beside fsidoe)");
  bool no_serve = false;
  run_cmd->add_flag("--no-serve", no_serve, "do not serve the store over HTTP while running");
  const auto* run_port = add_http_options(*run_cmd, run.http);
  add_verbosity_flags(*run_cmd, run.verbosity);
  run_cmd->callback([&] {
    run.serve = !no_serve;
    exit_code = run.serve && !resolve_port(*run_port, run.http) ? 2 : fsidoe::cli::run(run);
  });

  std::string campaign_file, format = "table";
  auto* design_cmd =
      app.add_subcommand("design", "print a campaign's design points without running or storing anything");
  design_cmd->add_option("campaign", campaign_file, "campaign file (JSON)")->required();
  design_cmd->add_option("--format", format, "table, csv or json")
      ->check(CLI::IsMember({"table", "csv", "json"}))
      ->capture_default_str();
  design_cmd->callback([&] { exit_code = fsidoe::cli::design(campaign_file, format); });

  std::string db = "fsidoe.db", campaign;
  bool as_json = false;
  auto* status_cmd = app.add_subcommand("status", "counts per state of each campaign in the store");
  status_cmd->add_option("campaign", campaign, "only this campaign");
  add_db_option(*status_cmd, db);
  status_cmd->add_flag("--json", as_json, "machine-readable output");
  status_cmd->callback([&] { exit_code = fsidoe::cli::status(db, campaign, as_json); });

  fsidoe::cli::HttpOptions http;
  fsidoe::cli::Verbosity verbosity = fsidoe::cli::Verbosity::normal;
  auto* serve_cmd = app.add_subcommand("serve", "serve an existing store over HTTP (REST) until Ctrl-C");
  add_db_option(*serve_cmd, db);
  const auto* serve_port = add_http_options(*serve_cmd, http);
  add_verbosity_flags(*serve_cmd, verbosity);
  serve_cmd->callback(
      [&] { exit_code = resolve_port(*serve_port, http) ? fsidoe::cli::serve(db, http, verbosity) : 2; });

  auto* token_cmd =
      app.add_subcommand("token", "print the bearer token of the HTTP server's writing endpoints");
  add_db_option(*token_cmd, db);
  token_cmd->callback([&] { exit_code = fsidoe::cli::token(db); });

  auto* cancel_cmd =
      app.add_subcommand("cancel", "cancel a campaign: pending points are dropped, running ones stopped");
  cancel_cmd->add_option("campaign", campaign, "campaign name")->required();
  add_db_option(*cancel_cmd, db);
  cancel_cmd->callback([&] { exit_code = fsidoe::cli::cancel(db, campaign); });

  std::vector<std::string> points;
  auto* pause_cmd = app.add_subcommand(
      "pause", "pause a campaign: no new point starts (running ones run to their end) until resume");
  pause_cmd->add_option("campaign", campaign, "campaign name")->required();
  add_db_option(*pause_cmd, db);
  pause_cmd->callback([&] { exit_code = fsidoe::cli::pause(db, campaign, true); });

  auto* resume_cmd = app.add_subcommand("resume", "resume a paused campaign: its runner starts points again");
  resume_cmd->add_option("campaign", campaign, "campaign name")->required();
  add_db_option(*resume_cmd, db);
  resume_cmd->callback([&] { exit_code = fsidoe::cli::pause(db, campaign, false); });

  auto* retry_cmd = app.add_subcommand("retry", "make failed, timed-out and cancelled points pending again");
  retry_cmd->add_option("campaign", campaign, "campaign name")->required();
  retry_cmd->add_option("--point", points, "only these points (e.g. --point p0003 --point p0007)");
  add_db_option(*retry_cmd, db);
  retry_cmd->callback([&] { exit_code = fsidoe::cli::retry(db, campaign, points); });

  std::string export_format;
  auto* export_cmd = app.add_subcommand("export", "every point with its state, parameters and objectives");
  export_cmd->add_option("campaign", campaign, "only this campaign (default: the only one in the store)");
  add_db_option(*export_cmd, db);
  export_cmd->add_option("--format", export_format, "csv or json")
      ->check(CLI::IsMember({"csv", "json"}))
      ->required();
  export_cmd->callback([&] { exit_code = fsidoe::cli::export_results(db, campaign, export_format); });

  auto* surrogates_cmd = app.add_subcommand(
      "surrogates",
      "how far to trust a campaign's surrogates: members' PRESS and weights, errors at the test points");
  surrogates_cmd->add_option("campaign", campaign, "campaign name")->required();
  add_db_option(*surrogates_cmd, db);
  surrogates_cmd->add_flag("--json", as_json, "the whole validation as JSON, in full precision");
  surrogates_cmd->callback([&] { exit_code = fsidoe::cli::surrogates(db, campaign, as_json); });

  std::string report_file;
  auto* report_cmd = app.add_subcommand(
      "report",
      "one self-contained HTML file of a campaign: design, surrogates, validation, scaling, points");
  report_cmd->add_option("campaign", campaign, "campaign name")->required();
  add_db_option(*report_cmd, db);
  report_cmd->add_option("--out", report_file, "the HTML file to write (replaced atomically)")->required();
  report_cmd->callback([&] { exit_code = fsidoe::cli::report(db, campaign, report_file); });

  fsidoe::cli::add_surrogate_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return exit_code;
}

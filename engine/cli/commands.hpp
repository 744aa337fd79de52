// The `fsidoe` subcommands. Each returns the process exit code: 0 success, 1 the work did not complete
// (points failed, campaign cancelled), 2 invalid input.
#pragma once

#include <string>
#include <vector>

namespace fsidoe::cli {

// How much `run` and `serve` log (engine/log/logger.hpp): -q warnings and errors only (and the final
// summary), -v the scheduler's dispatch and finish detail and each request to the server besides.
enum class Verbosity { quiet, normal, verbose };

// The HTTP server of `run` and `serve` (web::ServerOptions).
struct HttpOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;                       // --port, else $FSIDOE_PORT
  std::string access_log;                // --access-log: a line per request appended to it
  std::vector<std::string> allow_hosts;  // --allow-host: Host names accepted besides the bound address
  bool token_for_reads = false;          // --token-for-reads: the API's reads need the token too
};

struct RunOptions {
  std::string campaign_file;
  std::string db = "fsidoe.db";
  std::string solver;  // empty: fsi-solve beside fsidoe (or $FSIDOE_SOLVER)
  bool serve = true;   // the HTTP server while the campaign runs
  HttpOptions http;
  Verbosity verbosity = Verbosity::normal;
};
int run(const RunOptions& options);

// Serves the store over HTTP until SIGINT or SIGTERM.
int serve(const std::string& db, const HttpOptions& http, Verbosity verbosity);
// Prints the bearer token of the store's writing endpoints (created beside the store if it has none).
int token(const std::string& db);

int design(const std::string& campaign_file, const std::string& format);
int status(const std::string& db, const std::string& campaign, bool json);
int cancel(const std::string& db, const std::string& campaign);
// `pause` true: fsidoe pause; false: fsidoe resume.
int pause(const std::string& db, const std::string& campaign, bool pause);
int retry(const std::string& db, const std::string& campaign, const std::vector<std::string>& points);
int export_results(const std::string& db, const std::string& campaign, const std::string& format);

}  // namespace fsidoe::cli

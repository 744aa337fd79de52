// The HTTP server: the REST API over the store, its live event stream, and the dashboard's files. Reads go
// through read-only SQLite connections in WAL mode, so they never block the scheduler's writes.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "engine/log/logger.hpp"
#include "web/api.hpp"
#include "web/runner.hpp"

namespace fsidoe::web {

struct ServerOptions {
  std::string db = "fsidoe.db";
  std::string bind = "127.0.0.1";
  int port = 8080;  // 0: any free port (see Server::port)
  // Threads that answer requests, whatever the number of kept-alive connections (web/multiplexing_server):
  // 0 is one per core, at least 2.
  int workers = 0;
  // The most threads: the workers, more while every worker is blocked for long, and one per open event
  // stream (at most half of them).
  int threads = 256;
  // The dashboard (index.html, app.js, style.css) and the plotting library, both served locally; empty:
  // web/static and web/vendor of fsidoe's data directory (engine/install/data_dir.hpp), found by start().
  std::string static_dir{};
  std::string vendor_dir{};
  // An event stream ends after this long and the browser's EventSource reconnects with Last-Event-ID:
  // each open stream holds a thread, so none may hold one for ever.
  double event_stream_s = 30;
  std::size_t max_body_bytes = 32u << 20;  // larger request bodies are refused with 413
  // How long a request may take to arrive; a client that sends less than it announced (or a POST without
  // Content-Length, read up to the end) holds a worker this long.
  double read_timeout_s = 5;
  // Writing endpoints need "Authorization: Bearer TOKEN"; empty: the token file beside the store,
  // created on first start (web/token.hpp).
  std::string token{};
  // The solver command (fsi-solve's path, and any arguments before POINT.json): POST /api/campaigns
  // validates a campaign's solver settings with it as `fsidoe run` does. Required.
  std::vector<std::string> solver{};
  // Every /api/ endpoint needs the token, reads and the event stream too; the dashboard's own files (no
  // data in them) stay open, so that the page loads and asks for the token.
  bool token_for_reads = false;
  // Host names a request may name besides the bound address and loopback's (localhost, 127.0.0.1, [::1]),
  // with any port: the name of this machine behind a proxy or on the LAN. Any other Host is refused (421),
  // so that a page whose name resolves to this server (DNS rebinding) cannot read from it.
  std::vector<std::string> allow_hosts{};
  // POST /api/campaigns and .../retry start `fsidoe run` for the campaign with this; `fsidoe` sets
  // /proc/self/exe, while a server without it (a library user, a test) starts none.
  RunnerCommand runner{};
  // Appends a line per request to this file, flushed (empty: none): when it came, method, target, status,
  // bytes sent, milliseconds to answer. Opened by start().
  std::string access_log{};
  // The server's own lines: runners started (info), each request as in the access log (debug).
  log::Logger log{};
};

// What to tell whoever binds to `options.bind` when it is not a loopback address (0.0.0.0, ::, a LAN
// address): anyone who can reach it reads the store without the token (unless token_for_reads), and the
// token travels in clear (plain HTTP). Empty for a loopback address.
std::string exposure_warning(const ServerOptions& options);

class Server {
 public:
  // Throws std::invalid_argument when options.solver is empty.
  explicit Server(ServerOptions options);
  ~Server();  // stops and joins
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds and serves on a background thread; throws std::runtime_error naming the address if it cannot bind
  // (or the token file if it cannot be read or created, or the data directory if it is not there).
  void start();
  void stop();
  int port() const;
  std::string url() const;  // http://ADDRESS:PORT, an IPv6 address in brackets

 private:
  struct Impl;  // keeps httplib out of this header: it is slow to compile
  std::unique_ptr<Impl> impl_;
};

}  // namespace fsidoe::web

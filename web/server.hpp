// The HTTP server: a REST view of the store for the browser and for scripts. Reads only, through
// read-only SQLite connections in WAL mode, so it never blocks the scheduler's writes.
#pragma once

#include <memory>
#include <string>

namespace fsidoe::web {

struct ServerOptions {
  std::string db = "fsidoe.db";
  std::string bind = "127.0.0.1";
  int port = 8080;  // 0: any free port (see Server::port)
  int threads = 8;
};

class Server {
 public:
  explicit Server(ServerOptions options);
  ~Server();  // stops and joins
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds and serves on a background thread; throws std::runtime_error naming the address if it cannot bind.
  void start();
  void stop();
  int port() const;
  std::string url() const;

 private:
  struct Impl;  // keeps httplib out of this header: it is slow to compile
  std::unique_ptr<Impl> impl_;
};

}  // namespace fsidoe::web

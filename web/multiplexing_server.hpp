// httplib's server with its kept-alive connections multiplexed onto a few worker threads. httplib itself
// keeps a thread per connection for as long as the connection lives: 64 clients meant 64 runnable threads
// on 2 cores, served in whatever order the kernel's scheduler picked, and a latency tail of its making.
// Here idle connections wait in one epoll set, and a worker per core takes them from it as they become
// readable, in the order they did. A response that takes long on purpose (an event stream) hands its worker's
// place to a new one. A request head is gathered as it arrives, without holding a worker, and must be whole
// within the read timeout of its first byte; its framing is checked before httplib parses it
// (web/request_head.hpp).
#pragma once

#include <httplib.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace fsidoe::web {

struct RequestHead;

// One request and its answer, as the access log shows it.
struct Exchange {
  std::chrono::system_clock::time_point received;  // when the request was whole
  std::string method, target;                      // as in the request line ("-" when it had none)
  int status = 0;
  std::size_t bytes_sent = 0;  // the answer's, head and body
  double duration_ms = 0;      // from the whole request to the answer's last byte
};

class MultiplexingServer : public httplib::Server {
 public:
  // `workers`: threads that answer requests (0: one per core, at least 2); `most_threads`: workers plus
  // threads released to long responses, at most.
  MultiplexingServer(int workers, int most_threads);
  ~MultiplexingServer() override;

  // Ends the workers (each after the request it is answering) and closes every connection; after
  // httplib::Server::stop() has ended the listening loop. Idempotent.
  void close_connections();

  // From a handler whose response lasts (an event stream): its thread leaves the pool once the response
  // has ended, and a new worker takes its place now. No effect outside a worker.
  static void release_current_worker();
  // From a handler: whether its client has closed its end of the connection (or it failed), which a
  // lasting response notices otherwise only when a write fails. False outside a worker.
  static bool current_client_gone();

  // Called on the worker after each answer (those refused before httplib parsed them too), before the
  // connection takes its next request. Set before listening.
  void set_exchange_observer(std::function<void(const Exchange&)> observer);

  struct Connection;

 private:
  using Clock = std::chrono::steady_clock;
  struct Worker;

  // httplib's accept loop hands each new connection here (through a task queue that runs it at once).
  bool process_and_close_socket(socket_t sock) override;

  void work(Worker& self);
  void serve(Connection& connection, const Worker& self);
  // Reads what the connection has received (without waiting); false when it failed.
  bool receive(Connection& connection);
  // Answers a request head refused before httplib parsed it, and closes the connection.
  void refuse(Connection& connection, const RequestHead& head, int write_ms);
  void wait_for_next_request(Connection& connection);
  void drop(Connection& connection);
  void look_after_workers();  // stuck workers, idle connections, ended threads
  void start_worker();        // under mutex_
  void release(Worker& worker);

  std::function<void(const Exchange&)> exchange_observer_;
  std::size_t base_workers_;
  std::size_t most_threads_;
  int epoll_ = -1;  // every worker waits on it for its next readable connection (leader/followers)
  int wake_ = -1;   // an eventfd in the epoll set, readable from close_connections on: wakes every worker
  std::thread housekeeper_;

  std::mutex mutex_;
  std::condition_variable stop_signal_;
  std::condition_variable threads_ended_;
  std::map<socket_t, std::unique_ptr<Connection>> connections_;
  std::map<Worker*, std::unique_ptr<Worker>> threads_;  // running or ending
  std::vector<std::unique_ptr<Worker>> finished_;       // ended, not joined yet
  std::size_t pool_ = 0;                                // workers taking requests (not released)
  bool stopping_ = false;
  bool closed_ = false;
};

}  // namespace fsidoe::web

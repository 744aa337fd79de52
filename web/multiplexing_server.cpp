#include "web/multiplexing_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>

namespace fsidoe::web {

struct MultiplexingServer::Connection {
  socket_t sock = INVALID_SOCKET;
  std::array<char, 4096> buffer{};  // read ahead of the request being parsed
  std::size_t begin = 0, end = 0;
  std::size_t requests = 0;
  bool busy = false;     // a worker has it: the idle sweep leaves it alone
  bool closing = false;  // shut down by the idle sweep; the worker that sees it readable closes it
  Clock::time_point idle_since{};
};

struct MultiplexingServer::Worker {
  std::thread thread;
  bool in_pool = true;  // false once released to a long response
  std::optional<Clock::time_point> answering_since;
};

namespace {

// Every worker answering one request for this long means handlers block (slow clients, very large
// batches): one more worker, up to most_threads.
constexpr auto kStuckAfter = std::chrono::milliseconds(200);
// A worker beyond the base count leaves after this long without a request.
constexpr auto kIdleExit = std::chrono::seconds(10);

// The worker a handler runs on, for release_current_worker.
thread_local MultiplexingServer* current_server = nullptr;
thread_local void* current_worker = nullptr;

// Runs httplib's per-connection task in its accept loop: the task only registers the connection.
class InlineQueue final : public httplib::TaskQueue {
 public:
  void enqueue(std::function<void()> task) override { task(); }
  void shutdown() override {}
};

template <typename Call>
auto retry_interrupted(Call call) {
  for (;;) {
    const auto result = call();
    if (result >= 0 || errno != EINTR) return result;
  }
}

bool wait_until_ready(socket_t sock, short events, int timeout_ms) {
  pollfd fd{sock, events, 0};
  return retry_interrupted([&] { return ::poll(&fd, 1, timeout_ms); }) > 0;
}

// Hands `connection` to the epoll set (`operation`: EPOLL_CTL_ADD or _MOD) until it is next readable, for
// one worker only (EPOLLONESHOT).
bool arm(int epoll, int operation, MultiplexingServer::Connection& connection) {
  epoll_event event{};
  event.events = EPOLLIN | EPOLLRDHUP | EPOLLONESHOT;
  event.data.ptr = &connection;
  return ::epoll_ctl(epoll, operation, connection.sock, &event) == 0;
}

int milliseconds(time_t seconds, time_t microseconds) {
  return static_cast<int>(seconds * 1000 + microseconds / 1000);
}

void address_of(socket_t sock, bool peer, std::string& ip, int& port) {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  auto* a = reinterpret_cast<sockaddr*>(&address);
  if ((peer ? ::getpeername(sock, a, &length) : ::getsockname(sock, a, &length)) != 0) return;
  char text[INET6_ADDRSTRLEN] = "";
  if (address.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<sockaddr_in*>(&address);
    ::inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
    port = ntohs(v4->sin_port);
  } else if (address.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<sockaddr_in6*>(&address);
    ::inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
    port = ntohs(v6->sin6_port);
  }
  ip = text;
}

}  // namespace

// One request's view of a connection; what it reads ahead stays in the connection for the next request.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(MultiplexingServer::Connection& connection, int read_timeout_ms, int write_timeout_ms)
      : c_(connection), read_ms_(read_timeout_ms), write_ms_(write_timeout_ms) {}

  bool is_readable() const override {
    return c_.begin < c_.end || wait_until_ready(c_.sock, POLLIN, read_ms_);
  }
  bool is_writable() const override { return wait_until_ready(c_.sock, POLLOUT, write_ms_); }

  ssize_t read(char* ptr, size_t size) override {
    if (c_.begin == c_.end) {
      if (!wait_until_ready(c_.sock, POLLIN, read_ms_)) return -1;
      if (size >= c_.buffer.size())  // a large body straight into its destination
        return retry_interrupted([&] { return ::recv(c_.sock, ptr, size, 0); });
      const ssize_t n =
          retry_interrupted([&] { return ::recv(c_.sock, c_.buffer.data(), c_.buffer.size(), 0); });
      if (n <= 0) return n;
      c_.begin = 0;
      c_.end = static_cast<std::size_t>(n);
    }
    const std::size_t count = std::min(size, c_.end - c_.begin);
    std::memcpy(ptr, c_.buffer.data() + c_.begin, count);
    c_.begin += count;
    return static_cast<ssize_t>(count);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    return retry_interrupted([&] { return ::send(c_.sock, ptr, size, MSG_NOSIGNAL); });
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    address_of(c_.sock, true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    address_of(c_.sock, false, ip, port);
  }
  socket_t socket() const override { return c_.sock; }

 private:
  MultiplexingServer::Connection& c_;
  int read_ms_, write_ms_;
};

MultiplexingServer::MultiplexingServer(int workers, int most_threads)
    : base_workers_(static_cast<std::size_t>(
          workers > 0 ? workers : std::max(2, static_cast<int>(std::thread::hardware_concurrency())))),
      most_threads_(std::max(base_workers_, static_cast<std::size_t>(std::max(1, most_threads)))) {
  epoll_ = ::epoll_create1(EPOLL_CLOEXEC);
  wake_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  epoll_event wake{};
  wake.events = EPOLLIN;
  wake.data.ptr = nullptr;
  if (epoll_ < 0 || wake_ < 0 || ::epoll_ctl(epoll_, EPOLL_CTL_ADD, wake_, &wake) != 0) {
    const std::string reason = std::strerror(errno);
    if (epoll_ >= 0) ::close(epoll_);
    if (wake_ >= 0) ::close(wake_);
    throw std::runtime_error("web server: cannot create its epoll set: " + reason);
  }
  new_task_queue = [] { return new InlineQueue; };
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = 0; i < base_workers_; ++i) start_worker();
  }
  housekeeper_ = std::thread([this] { look_after_workers(); });
}

MultiplexingServer::~MultiplexingServer() { close_connections(); }

bool MultiplexingServer::process_and_close_socket(socket_t sock) {
  int yes = 1;
  ::setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  auto connection = std::make_unique<Connection>();
  connection->sock = sock;
  connection->idle_since = Clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_ || !arm(epoll_, EPOLL_CTL_ADD, *connection)) {
    ::close(sock);
    return false;
  }
  connections_[sock] = std::move(connection);
  return true;
}

void MultiplexingServer::start_worker() {
  auto worker = std::make_unique<Worker>();
  ++pool_;
  Worker* self = worker.get();
  threads_[self] = std::move(worker);
  self->thread = std::thread([this, self] { work(*self); });
}

void MultiplexingServer::work(Worker& self) {
  current_server = this;
  current_worker = &self;
  auto idle_since = Clock::now();
  // Unlocked only while waiting and answering: the worker leaves the pool under the lock, or
  // close_connections could miss the notification of the last one.
  std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
  for (;;) {
    // One connection at a time (EPOLLONESHOT: no other worker gets it until it is armed again).
    epoll_event event{};
    const int n = ::epoll_wait(epoll_, &event, 1, 1000);
    lock.lock();
    if (stopping_) break;
    if (n <= 0 || event.data.ptr == nullptr) {
      if (pool_ > base_workers_ && Clock::now() - idle_since > kIdleExit) break;
      lock.unlock();
      continue;
    }
    auto& connection = *static_cast<Connection*>(event.data.ptr);
    connection.busy = true;
    self.answering_since = Clock::now();
    lock.unlock();
    serve(connection, self);
    lock.lock();
    self.answering_since.reset();
    if (!self.in_pool) break;  // released: pool_ no longer counts it
    idle_since = Clock::now();
    lock.unlock();
  }
  if (self.in_pool) --pool_;
  const auto it = threads_.find(&self);
  finished_.push_back(std::move(it->second));
  threads_.erase(it);
  threads_ended_.notify_all();
}

void MultiplexingServer::look_after_workers() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto last_sweep = Clock::now();
  while (!stop_signal_.wait_for(lock, std::chrono::milliseconds(50), [this] { return stopping_; })) {
    const auto now = Clock::now();
    const bool all_stuck =
        pool_ > 0 && std::all_of(threads_.begin(), threads_.end(), [&](const auto& entry) {
          const Worker& w = *entry.first;
          return !w.in_pool || (w.answering_since && now - *w.answering_since > kStuckAfter);
        });
    if (all_stuck && threads_.size() < most_threads_) start_worker();
    // Kept-alive connections idle longer than httplib's keep-alive timeout are closed, as httplib does:
    // shut down here, closed by the worker their end of file wakes (only a worker frees a connection).
    if (now - last_sweep > std::chrono::seconds(1)) {
      last_sweep = now;
      const auto timeout = std::chrono::seconds(keep_alive_timeout_sec_);
      for (auto& [sock, connection] : connections_) {
        if (connection->busy || connection->closing || now - connection->idle_since < timeout) continue;
        connection->closing = true;
        ::shutdown(sock, SHUT_RDWR);
      }
    }
    std::vector<std::unique_ptr<Worker>> ended;
    ended.swap(finished_);
    lock.unlock();
    for (auto& worker : ended) worker->thread.join();
    lock.lock();
  }
}

void MultiplexingServer::serve(Connection& connection, const Worker& self) {
  const int read_ms = milliseconds(read_timeout_sec_, read_timeout_usec_);
  const int write_ms = milliseconds(write_timeout_sec_, write_timeout_usec_);
  for (;;) {
    ConnectionStream stream(connection, read_ms, write_ms);
    const bool last = ++connection.requests >= keep_alive_max_count_;
    bool closed = false;
    const bool answered = process_request(stream, last, closed, nullptr);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) closed = true;
    }
    if (!answered || closed || last) return drop(connection);
    // A request that arrived behind this one (pipelined) is read already: no readiness will announce it.
    if (connection.begin == connection.end || !self.in_pool) break;
  }
  wait_for_next_request(connection);
}

void MultiplexingServer::wait_for_next_request(Connection& connection) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    connection.busy = false;
    connection.idle_since = Clock::now();
  }
  if (!arm(epoll_, EPOLL_CTL_MOD, connection)) drop(connection);
}

void MultiplexingServer::drop(Connection& connection) {
  const socket_t sock = connection.sock;
  std::lock_guard<std::mutex> lock(mutex_);
  ::epoll_ctl(epoll_, EPOLL_CTL_DEL, sock, nullptr);
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  connections_.erase(sock);
}

void MultiplexingServer::release_current_worker() {
  if (current_server == nullptr) return;
  current_server->release(*static_cast<Worker*>(current_worker));
}

void MultiplexingServer::release(Worker& worker) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!worker.in_pool) return;
  worker.in_pool = false;
  --pool_;
  if (pool_ < base_workers_ && threads_.size() < most_threads_) start_worker();
}

void MultiplexingServer::close_connections() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return;
    closed_ = stopping_ = true;
  }
  stop_signal_.notify_all();
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t woken = ::write(wake_, &one, sizeof one);  // else within 1 s anyway
  if (housekeeper_.joinable()) housekeeper_.join();
  std::vector<std::unique_ptr<Worker>> ended;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    threads_ended_.wait(lock, [this] { return threads_.empty(); });
    ended.swap(finished_);
  }
  for (auto& worker : ended) worker->thread.join();
  for (auto& [sock, connection] : connections_) {
    ::shutdown(sock, SHUT_RDWR);
    ::close(sock);
  }
  connections_.clear();
  ::close(epoll_);
  ::close(wake_);
}

}  // namespace fsidoe::web

#include "web/multiplexing_server.hpp"

#include <arpa/inet.h>
#include <malloc.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "web/request_head.hpp"

namespace fsidoe::web {

struct MultiplexingServer::Connection {
  socket_t sock = INVALID_SOCKET;
  // Received and not parsed yet: the request head being gathered, then what follows it (the first bytes
  // of its body, requests pipelined behind it).
  std::string input;
  std::size_t begin = 0;  // input[begin, size) is still to be parsed
  std::size_t requests = 0;
  bool busy = false;         // a worker has it: the sweep leaves it alone
  bool closing = false;      // shut down by the sweep; the worker that sees it readable closes it
  bool peer_closed = false;  // the client has sent all it will (end of file)
  Clock::time_point idle_since{};
  Clock::time_point last_received{};
  // When a request head began to arrive that is not whole yet: the sweep closes the connection once it has
  // taken longer than the read timeout (slowloris: a byte a second held a worker for ever).
  std::optional<Clock::time_point> head_since;
  // The bytes of a request's body still to come: it is gathered here too, and httplib reads it from
  // memory, so that no worker waits on a slow client. The sweep closes the connection once none has come
  // for the read timeout.
  std::size_t body_missing = 0;
  bool continued = false;  // 100 Continue sent for the body being gathered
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
// A worker beyond the base count leaves after this long without a request (and its stack, its database
// connection with it).
constexpr auto kIdleExit = std::chrono::seconds(2);
// How often the sweep looks for connections past their head deadline or idle for too long.
constexpr auto kSweepEvery = std::chrono::milliseconds(100);
// What one readiness reads at most while a request head is gathered, and while a body is.
constexpr std::size_t kReceiveChunk = 16 * 1024;
constexpr std::size_t kBodyChunk = 1u << 20;
// A connection's buffer larger than this is given back after its request (a large head or body start).
constexpr std::size_t kKeptInput = 64 * 1024;
// After a request or answer of more than this the allocator hands its free memory back to the system:
// glibc keeps freed large buffers (a 32 MiB body, its copies) in its arenas, and a fuzz once left the
// server at 250 MB from 13.5 MB idle.
constexpr std::size_t kTrimAfter = 1u << 20;
constexpr int kMapApartFrom = 256 * 1024;
// Closing with unread input resets the connection, which can destroy an answer before its client reads
// it: an answer that closes reads on for this long (or this much) first.
constexpr auto kLinger = std::chrono::milliseconds(200);
constexpr std::size_t kLingerBytes = 1u << 20;

// The worker a handler runs on, for release_current_worker.
thread_local MultiplexingServer* current_server = nullptr;
thread_local void* current_worker = nullptr;
thread_local socket_t current_socket = INVALID_SOCKET;  // of the request being answered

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

const char* reason_phrase(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 408:
      return "Request Timeout";
    case 413:
      return "Payload Too Large";
    case 414:
      return "URI Too Long";
    case 431:
      return "Request Header Fields Too Large";
    default:
      return "Error";
  }
}

// An answer of the server's own, before httplib has seen the request: the JSON error body every other
// refusal has, and the end of the connection.
std::string error_answer(int status, const std::string& message, const std::string& path) {
  const std::string body = nlohmann::json({{"error", message}, {"path", path}})
                               .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return "HTTP/1.1 " + std::to_string(status) + " " + reason_phrase(status) +
         "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\nConnection: close\r\n\r\n" + body;
}

bool send_all(socket_t sock, std::string_view data, int timeout_ms) {
  while (!data.empty()) {
    if (!wait_until_ready(sock, POLLOUT, timeout_ms)) return false;
    const ssize_t n = retry_interrupted([&] { return ::send(sock, data.data(), data.size(), MSG_NOSIGNAL); });
    if (n <= 0) return false;
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

// The method and target of a request line ("-" for what it lacks); bytes that do not print as themselves
// in a log line percent-encoded.
void request_line(std::string_view head, std::string& method, std::string& target) {
  const std::string_view line = head.substr(0, head.find_first_of("\r\n"));
  const auto first_space = line.find(' ');
  const auto second_space =
      first_space == std::string_view::npos ? first_space : line.find(' ', first_space + 1);
  const auto loggable = [](std::string_view text) {
    static const char* digits = "0123456789ABCDEF";
    std::string out;
    for (const char c : text) {
      const auto byte = static_cast<unsigned char>(c);
      if (byte > 0x20 && byte < 0x7f && byte != '%') {
        out += c;
      } else {
        out += '%';
        out += digits[byte >> 4];
        out += digits[byte & 0xf];
      }
    }
    return out.empty() ? std::string("-") : out;
  };
  method = loggable(line.substr(0, first_space));
  target = first_space == std::string_view::npos
               ? "-"
               : loggable(line.substr(first_space + 1, second_space == std::string_view::npos
                                                           ? std::string_view::npos
                                                           : second_space - first_space - 1));
}

// Statuses httplib answers before it has read a request's body (a malformed head, a bad Range, a refused
// Expect): the body's bytes would be taken for the connection's next request.
bool may_leave_body_unread(int status) {
  return status == 400 || status == 413 || status == 414 || status == 416 || status == 417 || status >= 500;
}

}  // namespace

// One request's view of a connection; what it reads ahead stays in the connection for the next request.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(MultiplexingServer::Connection& connection, int read_timeout_ms, int write_timeout_ms)
      : c_(connection), read_ms_(read_timeout_ms), write_ms_(write_timeout_ms) {}

  bool is_readable() const override { return buffered() > 0 || wait_until_ready(c_.sock, POLLIN, read_ms_); }
  bool is_writable() const override { return wait_until_ready(c_.sock, POLLOUT, write_ms_); }

  ssize_t read(char* ptr, size_t size) override {
    if (buffered() == 0) {
      c_.input.clear();
      c_.begin = 0;
      if (!wait_until_ready(c_.sock, POLLIN, read_ms_)) return -1;
      if (size >= kReceiveChunk) {  // a large body straight into its destination
        const ssize_t n = retry_interrupted([&] { return ::recv(c_.sock, ptr, size, 0); });
        if (n > 0) traffic_ += static_cast<std::size_t>(n);
        return n;
      }
      c_.input.resize(kReceiveChunk);
      const ssize_t n =
          retry_interrupted([&] { return ::recv(c_.sock, c_.input.data(), c_.input.size(), 0); });
      c_.input.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
      if (n <= 0) return n;
      traffic_ += static_cast<std::size_t>(n);
    }
    const std::size_t count = std::min(size, buffered());
    std::memcpy(ptr, c_.input.data() + c_.begin, count);
    c_.begin += count;
    return static_cast<ssize_t>(count);
  }

  ssize_t write(const char* ptr, size_t size) override {
    // httplib writes each status line whole, first: the answer's status is read from it (100 Continue
    // comes before the real one).
    if ((status_ == 0 || status_ == 100) && size >= 12 && std::string_view(ptr, 5) == "HTTP/")
      status_ = std::atoi(std::string(ptr + 9, 3).c_str());
    if (!is_writable()) return -1;
    const ssize_t n = retry_interrupted([&] { return ::send(c_.sock, ptr, size, MSG_NOSIGNAL); });
    if (n > 0) {
      traffic_ += static_cast<std::size_t>(n);
      sent_ += static_cast<std::size_t>(n);
    }
    return n;
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    address_of(c_.sock, true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    address_of(c_.sock, false, ip, port);
  }
  socket_t socket() const override { return c_.sock; }

  int status() const { return status_; }
  std::size_t traffic() const { return traffic_; }  // bytes received from the socket and sent
  std::size_t sent() const { return sent_; }

 private:
  std::size_t buffered() const { return c_.input.size() - c_.begin; }

  MultiplexingServer::Connection& c_;
  int read_ms_, write_ms_;
  int status_ = 0;
  std::size_t traffic_ = 0;
  std::size_t sent_ = 0;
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
  // glibc raises its mmap threshold to the size of each large block freed (up to 32 MiB) and its trim
  // threshold to twice that, and never trims the top of a thread's arena otherwise: after a fuzz each
  // worker's arena kept 13-15 MB of freed request bodies, 150 MB in all. Fixed thresholds: blocks of 256 KiB
  // and more (bodies, answers, buffers) are mapped apart and unmapped when freed.
  ::mallopt(M_MMAP_THRESHOLD, kMapApartFrom);
  ::mallopt(M_TRIM_THRESHOLD, kMapApartFrom);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = 0; i < base_workers_; ++i) start_worker();
  }
  housekeeper_ = std::thread([this] { look_after_workers(); });
}

MultiplexingServer::~MultiplexingServer() { close_connections(); }

bool MultiplexingServer::process_and_close_socket(socket_t sock) {
  // httplib (Debian's, built with select) answers every request on a socket numbered FD_SETSIZE or more
  // with a 500: such a connection is closed at once instead, which bounds the open connections too.
  if (sock >= FD_SETSIZE) {
    ::close(sock);
    return false;
  }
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
    const bool closing = connection.closing;
    self.answering_since = Clock::now();
    lock.unlock();
    if (closing)
      drop(connection);
    else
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
    // Kept-alive connections idle longer than httplib's keep-alive timeout are closed, as httplib does, and
    // so are those whose request head has taken longer than the read timeout since its first byte: shut
    // down here, closed by the worker their end of file wakes (only a worker frees a connection).
    if (now - last_sweep >= kSweepEvery) {
      last_sweep = now;
      const auto idle_limit = std::chrono::seconds(keep_alive_timeout_sec_);
      const auto head_limit =
          std::chrono::seconds(read_timeout_sec_) + std::chrono::microseconds(read_timeout_usec_);
      for (auto& [sock, connection] : connections_) {
        if (connection->busy || connection->closing) continue;
        const char* late = nullptr;
        if (connection->head_since) {
          if (now - *connection->head_since < head_limit) continue;
          late = "the request head did not arrive within the read timeout of its first byte";
        } else if (connection->body_missing > 0) {
          if (now - connection->last_received < head_limit) continue;
          late = "the request body stopped arriving for longer than the read timeout";
        } else if (now - connection->idle_since < idle_limit) {
          continue;
        }
        if (late) {
          // Without waiting: the client may read nothing at all.
          const std::string answer = error_answer(408, late, "/");
          [[maybe_unused]] const ssize_t sent =
              ::send(sock, answer.data(), answer.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        }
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
  if (!receive(connection)) return drop(connection);
  const int read_ms = milliseconds(read_timeout_sec_, read_timeout_usec_);
  const int write_ms = milliseconds(write_timeout_sec_, write_timeout_usec_);
  for (;;) {
    const std::string_view pending(connection.input.data() + connection.begin,
                                   connection.input.size() - connection.begin);
    if (pending.empty()) {
      if (connection.peer_closed) return drop(connection);
      break;
    }
    const RequestHead head = inspect_request_head(pending, payload_max_length_);
    if (head.verdict == RequestHead::Verdict::refused) return refuse(connection, head, write_ms);
    if (head.verdict == RequestHead::Verdict::incomplete) {
      if (connection.peer_closed) return drop(connection);
      if (!connection.head_since) connection.head_since = Clock::now();
      break;  // its next bytes make the connection readable again
    }
    connection.head_since.reset();
    const std::size_t request_size = head.size + static_cast<std::size_t>(head.body_length);
    if (pending.size() < request_size) {
      if (connection.peer_closed) return drop(connection);
      connection.body_missing = request_size - pending.size();
      // The client waits for this before it sends the body (httplib sends its own too: a client takes
      // any number of 1xx answers).
      if (head.expect_continue && !connection.continued) {
        connection.continued = true;
        if (!send_all(connection.sock, "HTTP/1.1 100 Continue\r\n\r\n", write_ms)) return drop(connection);
      }
      break;
    }
    connection.body_missing = 0;
    connection.continued = false;
    // Before its blank line (the head's last two bytes): httplib sees a length and reads no body.
    if (head.lacks_length) connection.input.insert(connection.begin + head.size - 2, "Content-Length: 0\r\n");
    Exchange exchange;
    if (exchange_observer_) {
      exchange.received = std::chrono::system_clock::now();
      request_line(pending, exchange.method, exchange.target);
    }
    const auto began = Clock::now();
    ConnectionStream stream(connection, read_ms, write_ms);
    const bool last = ++connection.requests >= keep_alive_max_count_;
    bool closed = false;
    current_socket = connection.sock;
    const bool answered = process_request(stream, last || head.close, closed, nullptr);
    current_socket = INVALID_SOCKET;
    if (exchange_observer_) {
      exchange.status = stream.status();
      exchange.bytes_sent = stream.sent();
      exchange.duration_ms = std::chrono::duration<double, std::milli>(Clock::now() - began).count();
      exchange_observer_(exchange);
    }
    connection.input.erase(0, connection.begin);
    connection.begin = 0;
    if (connection.input.capacity() > kKeptInput) connection.input.shrink_to_fit();
    // The request's buffers are freed by now.
    if (request_size + stream.traffic() > kTrimAfter) ::malloc_trim(0);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) closed = true;
    }
    if (!answered || closed || last || head.close || may_leave_body_unread(stream.status()))
      return drop(connection);
    // A request that arrived behind this one (pipelined) is read already: no readiness will announce it.
    if (!self.in_pool) break;
  }
  wait_for_next_request(connection);
}

bool MultiplexingServer::receive(Connection& connection) {
  if (connection.begin == connection.input.size()) {
    connection.input.clear();
    connection.begin = 0;
  }
  const std::size_t old_size = connection.input.size();
  connection.input.resize(old_size + std::clamp(connection.body_missing, kReceiveChunk, kBodyChunk));
  const ssize_t n = retry_interrupted([&] {
    return ::recv(connection.sock, connection.input.data() + old_size, connection.input.size() - old_size,
                  MSG_DONTWAIT);
  });
  const int error = errno;
  connection.input.resize(old_size + static_cast<std::size_t>(std::max<ssize_t>(n, 0)));
  if (n > 0) connection.last_received = Clock::now();
  if (n == 0) connection.peer_closed = true;
  return n >= 0 || error == EAGAIN || error == EWOULDBLOCK;
}

void MultiplexingServer::refuse(Connection& connection, const RequestHead& head, int write_ms) {
  const auto received = std::chrono::system_clock::now();
  const auto began = Clock::now();
  const std::string answer = error_answer(head.status, head.error, head.path);
  const bool sent = send_all(connection.sock, answer, write_ms);
  if (exchange_observer_) {
    Exchange exchange;
    exchange.received = received;
    request_line(std::string_view(connection.input).substr(connection.begin), exchange.method,
                 exchange.target);
    exchange.status = head.status;
    exchange.bytes_sent = sent ? answer.size() : 0;
    exchange.duration_ms = std::chrono::duration<double, std::milli>(Clock::now() - began).count();
    exchange_observer_(exchange);
  }
  if (sent) {
    ::shutdown(connection.sock, SHUT_WR);
    const auto until = Clock::now() + kLinger;
    char sink[kReceiveChunk];
    for (std::size_t discarded = 0; discarded < kLingerBytes;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
      if (left <= 0 || !wait_until_ready(connection.sock, POLLIN, static_cast<int>(left))) break;
      const ssize_t n = retry_interrupted([&] { return ::recv(connection.sock, sink, sizeof sink, 0); });
      if (n <= 0) break;
      discarded += static_cast<std::size_t>(n);
    }
  }
  drop(connection);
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

void MultiplexingServer::set_exchange_observer(std::function<void(const Exchange&)> observer) {
  exchange_observer_ = std::move(observer);
}

void MultiplexingServer::release_current_worker() {
  if (current_server == nullptr) return;
  current_server->release(*static_cast<Worker*>(current_worker));
}

bool MultiplexingServer::current_client_gone() {
  if (current_socket == INVALID_SOCKET) return false;
  pollfd fd{current_socket, POLLRDHUP, 0};
  return ::poll(&fd, 1, 0) > 0 && (fd.revents & (POLLRDHUP | POLLHUP | POLLERR)) != 0;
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

#include "web/server.hpp"

#include <arpa/inet.h>
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "engine/executors/make_executor.hpp"
#include "engine/install/data_dir.hpp"
#include "engine/store/layout.hpp"
#include "engine/store/store.hpp"
#include "web/api.hpp"
#include "web/multiplexing_server.hpp"
#include "web/runner.hpp"
#include "web/static_files.hpp"
#include "web/surrogates.hpp"
#include "web/token.hpp"

namespace fsidoe::web {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// Sends a body through a provider of known length, which httplib never compresses: its brotli runs at
// quality 11 whenever a browser offers "br" (9 s for Plotly's 4.8 MB, 30 ms for 10 kB of JSON), a poor
// trade on loopback.
void send(httplib::Response& response, int status, std::string content, const std::string& type) {
  response.status = status;
  if (content.empty()) return response.set_content("", type.c_str());
  auto body = std::make_shared<std::string>(std::move(content));
  response.set_content_provider(body->size(), type.c_str(),
                                [body](size_t offset, size_t length, httplib::DataSink& sink) {
                                  return sink.write(body->data() + offset, length);
                                });
}

void reply(httplib::Response& response, int status, const json& body) {
  // Messages quote what the client sent, which need not be UTF-8: replace such bytes, never throw.
  send(response, status, body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

void serve_file(const std::string& root, const std::string& relative, const httplib::Request& request,
                httplib::Response& response) {
  const auto file = resolve_static(root, relative);
  if (!file) throw ApiError(404, "no such file: " + request.path, request.path);
  std::ifstream in(*file, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  send(response, 200, content.str(), content_type(*file));
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// An address as a Host header names it: lower case, an IPv6 address in brackets, an IPv4-mapped one
// (how an IPv4 client appears on a socket bound to ::) as IPv4.
std::string host_form(std::string address) {
  address = lower(std::move(address));
  if (address.rfind("::ffff:", 0) == 0 && address.find('.') != std::string::npos) return address.substr(7);
  if (address.find(':') != std::string::npos && address.front() != '[') return "[" + address + "]";
  return address;
}

// The name in a Host header's value (NAME, NAME:PORT, [IPv6]:PORT) in host_form; empty when malformed.
std::string host_name(const std::string& host) {
  std::string name = host, port;
  if (!name.empty() && name.front() == '[') {
    const auto close = name.find(']');
    if (close == std::string::npos) return "";
    port = name.substr(close + 1);
    name.erase(close + 1);
    if (!port.empty() && port.front() != ':') return "";
    if (!port.empty()) port.erase(0, 1);
  } else if (const auto colon = name.find(':'); colon != std::string::npos) {
    port = name.substr(colon + 1);
    name.erase(colon);
  }
  if (name.empty() || port.size() > 5 ||
      !std::all_of(port.begin(), port.end(), [](unsigned char c) { return std::isdigit(c); }))
    return "";
  return lower(name);
}

bool is_loopback(const std::string& address) {
  if (lower(address) == "localhost") return true;
  in_addr v4{};
  if (::inet_pton(AF_INET, address.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (::inet_pton(AF_INET6, address.c_str(), &v6) == 1)
    return IN6_IS_ADDR_LOOPBACK(&v6) || (IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127);
  return false;
}

// The JSON-body endpoints' gate: a page of another site may POST text/plain (or a form) here without
// asking first (no CORS preflight), never application/json.
void require_json(const httplib::Request& request) {
  const std::string type = request.get_header_value("Content-Type");
  std::string media = lower(type.substr(0, type.find(';')));
  media.erase(std::remove_if(media.begin(), media.end(), [](char c) { return c == ' ' || c == '\t'; }),
              media.end());
  if (media == "application/json") return;
  throw ApiError(415,
                 request.method + " " + request.path + " needs \"Content-Type: application/json\" (" +
                     (type.empty() ? std::string("none given") : "not \"" + type + "\"") + ")",
                 "Content-Type");
}

}  // namespace

std::string exposure_warning(const ServerOptions& options) {
  if (is_loopback(options.bind)) return "";
  return "listening on " + options.bind + ", not a loopback address: whoever reaches it " +
         (options.token_for_reads ? std::string("")
                                  : "reads every campaign and result without the token (--token-for-reads "
                                    "requires it for reads too), and ") +
         "sees the token in clear when it is sent (plain HTTP: put a TLS proxy in front, or bind to "
         "127.0.0.1 and tunnel with ssh -L)";
}

struct Server::Impl {
  explicit Impl(ServerOptions o) : options(std::move(o)), http(options.workers, options.threads) {}
  ServerOptions options;
  MultiplexingServer http;
  std::thread thread;
  std::atomic<bool> listening_ended{false};
  int port = 0;
  socket_t listening_socket = INVALID_SOCKET;
  std::unique_ptr<SurrogateService> surrogates;
  std::mutex access_mutex;
  std::ofstream access_log;

  // The access log's line of an exchange, and the same (less the time: the logger has its own) at debug.
  void record(const Exchange& e) {
    char numbers[64];
    std::snprintf(numbers, sizeof numbers, " %d %zu %.3f", e.status, e.bytes_sent, e.duration_ms);
    const std::string request = e.method + " " + e.target + numbers;
    if (access_log.is_open()) {
      const std::string line = log::timestamp(e.received) + " " + request + "\n";
      std::lock_guard<std::mutex> lock(access_mutex);
      access_log << line << std::flush;
    }
    options.log.debug(request);
  }

  // Open event streams: each holds a thread, so at most half the threads may stream.
  std::atomic<int> streams{0};
  std::mutex stop_mutex;
  std::condition_variable stop_signal;
  bool stopping = false;

  // One read-only connection per worker thread, opened on its first request: opening one per request
  // halved the requests a second. No connection is shared across threads, and no finished statement
  // keeps a read transaction open (store::Statement resets), so each request sees the latest commits.
  store::Store& reader() const {
    thread_local std::unique_ptr<store::Store> connection;
    thread_local std::string path;
    if (!connection || path != options.db) {
      connection = std::make_unique<store::Store>(options.db, store::Database::Mode::read_only);
      path = options.db;
    }
    return *connection;
  }

  // Waits up to `seconds` or until stop(); true when stopping.
  bool wait_or_stop(double seconds) {
    std::unique_lock<std::mutex> lock(stop_mutex);
    return stop_signal.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return stopping; });
  }

  // Who may ask what: the dashboard's files are open, the API's reads too unless token_for_reads, writes
  // need the token.
  enum class Access { page, read, write };

  // Every request's gate, before anything else is looked at: a Host that names this server (421 for
  // another, DNS rebinding), then the token where the access needs it (401).
  void gate(const httplib::Request& request, httplib::Response& response, Access access) const {
    check_host(request);
    if (access == Access::write || (access == Access::read && options.token_for_reads))
      authorize(request, response);
  }

  void check_host(const httplib::Request& request) const {
    const auto count = request.get_header_value_count("Host");
    if (count > 1) throw ApiError(400, "more than one Host header", "Host");
    if (count == 0) {
      // HTTP/1.0 has none; a browser (what rebinding needs) always sends one.
      if (request.version == "HTTP/1.0") return;
      throw ApiError(400, "an HTTP/1.1 request needs a Host header", "Host");
    }
    const std::string host = request.get_header_value("Host");
    const std::string name = host_name(host);
    // The connection's own address too: on a wildcard bind, the address the client reached.
    std::vector<std::string> names = {"localhost", "127.0.0.1", "[::1]", host_form(options.bind),
                                      host_form(request.local_addr)};
    for (const auto& allowed : options.allow_hosts) names.push_back(host_form(allowed));
    if (!name.empty() && std::find(names.begin(), names.end(), name) != names.end()) return;
    std::string accepted = "localhost, 127.0.0.1, [::1]";
    if (!is_loopback(options.bind)) accepted += ", " + host_form(options.bind);
    for (const auto& allowed : options.allow_hosts) accepted += ", " + host_form(allowed);
    throw ApiError(421,
                   "Host \"" + host + "\" does not name this server (" + accepted +
                       "; `--allow-host NAME` allows another name)",
                   "Host");
  }

  // The token's gate: 401 without the right bearer token.
  void authorize(const httplib::Request& request, httplib::Response& response) const {
    if (!request.has_header("Authorization")) {
      response.set_header("WWW-Authenticate", "Bearer");
      throw ApiError(401, "this endpoint needs \"Authorization: Bearer TOKEN\" (`fsidoe token` prints it)",
                     "Authorization");
    }
    if (!bearer_matches(request.get_header_value("Authorization"), options.token)) {
      response.set_header("WWW-Authenticate", "Bearer error=\"invalid_token\"");
      throw ApiError(401, "wrong bearer token", "Authorization");
    }
  }

  // The campaign's runner, started when none runs it; the answer says whether and why not. The write
  // that asked for it is committed either way, so a failure to start is reported, not an error.
  nlohmann::json start_runner(store::Store& store, const std::string& name) const {
    try {
      const auto start = web::start_runner(options.runner, store, *store.find_campaign(name));
      if (start.started)
        options.log.info("campaign \"" + name + "\": runner started (pid " + std::to_string(start.pid) +
                         ", its output in " + start.log.string() + ")");
      return start.to_json();
    } catch (const std::runtime_error& e) {
      return {{"started", false}, {"reason", e.what()}};
    }
  }

  struct EventCursor {
    store::Id after;
    std::optional<store::Id> only;  // ?campaign
    Clock::time_point end, heartbeat;
    bool started = false;
    std::map<store::Id, std::string> names;
  };
  void events(const httplib::Request& request, httplib::Response& response);
  bool pump(store::Store& store, EventCursor& cursor, httplib::DataSink& sink);
  void routes();
};

// Server-sent events from the store's events table in id order, each with its id, so that a reconnecting
// EventSource resumes exactly after the last one it saw (Last-Event-ID).
void Server::Impl::events(const httplib::Request& request, httplib::Response& response) {
  auto store = std::make_shared<store::Store>(options.db, store::Database::Mode::read_only);
  const store::Id after =
      api::resume_after(*store, request.get_header_value("Last-Event-ID"), request.get_param_value("after"));
  std::optional<store::Id> only;
  if (const std::string name = request.get_param_value("campaign"); !name.empty()) {
    const auto c = store->find_campaign(name);
    if (!c) throw ApiError(404, "no campaign \"" + name + "\"", "?campaign");
    only = c->id;
  }
  const int limit = std::max(1, options.threads / 2);
  if (++streams > limit) {
    --streams;
    throw ApiError(503, "too many open event streams (" + std::to_string(limit) + "); retry later",
                   request.path);
  }
  // Gives the stream's place back when httplib drops the provider, however the stream ended.
  struct Slot {
    std::atomic<int>& count;
    ~Slot() { --count; }
  };
  auto slot = std::shared_ptr<Slot>(new Slot{streams});  // no temporary Slot: its destructor counts
  MultiplexingServer::release_current_worker();          // this thread streams; another takes the requests
  const auto now = Clock::now();
  const auto lifetime =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.event_stream_s));
  auto cursor = std::make_shared<EventCursor>(EventCursor{after, only, now + lifetime, now, false, {}});
  response.set_header("Cache-Control", "no-cache");
  response.set_chunked_content_provider("text/event-stream",
                                        [this, store, slot, cursor](size_t, httplib::DataSink& sink) {
                                          // httplib does not catch what a provider throws: a store error ends
                                          // this stream, nothing else.
                                          try {
                                            return pump(*store, *cursor, sink);
                                          } catch (const std::exception&) {
                                            return false;
                                          }
                                        });
}

// One turn of an event stream: what is new since the cursor, else a short wait. False when the client
// is gone; the stream ends (sink.done) at its deadline or when the server stops.
bool Server::Impl::pump(store::Store& store, EventCursor& cursor, httplib::DataSink& sink) {
  const auto write = [&sink](const std::string& text) { return sink.write(text.data(), text.size()); };
  if (!cursor.started) {
    cursor.started = true;
    if (!write("retry: 1000\n\n")) return false;
  }
  // A tab closed: the stream's thread is free at once, not at the next heartbeat's failed write.
  if (MultiplexingServer::current_client_gone()) return false;
  const auto batch = store.events_after(cursor.after, 200);
  for (const auto& event : batch) {
    cursor.after = event.id;
    if (cursor.only && event.campaign_id != cursor.only) continue;
    std::string name;
    if (event.campaign_id) {
      auto known = cursor.names.find(*event.campaign_id);
      if (known == cursor.names.end()) {  // a campaign created since the stream began
        for (const auto& c : store.campaigns()) cursor.names[c.id] = c.name;
        known = cursor.names.find(*event.campaign_id);
      }
      if (known != cursor.names.end()) name = known->second;
    }
    if (!write(api::sse_event(event, name))) return false;
  }
  const auto now = Clock::now();
  // A comment now and then finds clients that went away without closing.
  if (now - cursor.heartbeat > std::chrono::seconds(10)) {
    cursor.heartbeat = now;
    if (!write(": keep-alive\n\n")) return false;
  }
  if (now >= cursor.end || (batch.empty() && wait_or_stop(0.1))) sink.done();
  return true;
}

void Server::Impl::routes() {
  // Every handler's ApiError becomes its status with {"error", "path"}, and so does what the store refuses
  // (a point or campaign gone or changed since the handler looked); anything else, a SqliteError among
  // them, is a 500.
  const auto handle = [this](Access access, auto body) {
    return [this, access, body](const httplib::Request& request, httplib::Response& response) {
      try {
        gate(request, response, access);
        body(request, response);
      } catch (const ApiError& e) {
        reply(response, e.status(), e.body());
      } catch (const store::StoreError& e) {
        const int status = e.kind() == store::StoreError::Kind::not_found ? 404 : 409;
        reply(response, status, {{"error", e.what()}, {"path", request.path}});
      }
    };
  };
  http.Get("/api/openapi.json",
           handle(Access::read, [](const httplib::Request&, httplib::Response& response) {
             reply(response, 200, api::openapi());
           }));
  http.Get("/api/campaigns",
           handle(Access::read, [this](const httplib::Request&, httplib::Response& response) {
             auto& store = reader();
             reply(response, 200, api::campaigns(store));
           }));
  http.Get(R"(/api/campaigns/([^/]+))",
           handle(Access::read, [this](const httplib::Request& request, httplib::Response& response) {
             auto& store = reader();
             reply(response, 200, api::campaign(store, request.matches[1]));
           }));
  http.Get(R"(/api/campaigns/([^/]+)/points)",
           handle(Access::read, [this](const httplib::Request& request, httplib::Response& response) {
             auto& store = reader();
             reply(response, 200,
                   api::points(store, request.matches[1], request.get_param_value("state"),
                               request.get_param_value("role")));
           }));
  http.Get(R"(/api/campaigns/([^/]+)/points/([^/]+))",
           handle(Access::read, [this](const httplib::Request& request, httplib::Response& response) {
             auto& store = reader();
             reply(response, 200, api::point(store, request.matches[1], request.matches[2]));
           }));
  http.Get(R"(/api/campaigns/([^/]+)/points/([^/]+)/history)",
           handle(Access::read, [this](const httplib::Request& request, httplib::Response& response) {
             auto& store = reader();
             reply(response, 200, api::history(store, request.matches[1], request.matches[2]));
           }));
  http.Get(R"(/api/campaigns/([^/]+)/points/([^/]+)/shapes)",
           handle(Access::read, [this](const httplib::Request& request, httplib::Response& response) {
             auto& store = reader();
             reply(response, 200, api::shapes(store, request.matches[1], request.matches[2]));
           }));
  http.Get(R"(/api/campaigns/([^/]+)/points/([^/]+)/shapes/([^/]+))",
           handle(Access::read, [this](const httplib::Request& request, httplib::Response& response) {
             auto& store = reader();
             reply(response, 200,
                   api::shape(store, request.matches[1], request.matches[2], request.matches[3]));
           }));
  http.Get("/api/events",
           handle(Access::read, [this](const httplib::Request& request, httplib::Response& response) {
             events(request, response);
           }));
  http.Post("/api/campaigns",
            handle(Access::write, [this](const httplib::Request& request, httplib::Response& response) {
              require_json(request);
              store::Store store(options.db);
              auto created = api::create_campaign(store, request.body, options.solver);
              created.body["runner"] = start_runner(store, created.body["name"].get<std::string>());
              reply(response, created.status, created.body);
            }));
  http.Post(
      R"(/api/campaigns/([^/]+)/cancel)",
      handle(Access::write, [this](const httplib::Request& request, httplib::Response& response) {
        store::Store store(options.db);
        const std::string name = request.matches[1];
        const auto campaign = store.find_campaign(name);
        if (!campaign) throw ApiError(404, "no campaign \"" + name + "\"", "/api/campaigns/" + name);
        // The campaign's own backend signals the solvers no runner looks after (SIGTERM or scancel).
        const auto executor =
            executors::make_executor(campaign::parse(campaign->spec).executor, "/proc/self/exe", options.log);
        reply(response, 200, api::cancel(store, name, store::RunsLayout::beside(options.db), *executor));
      }));
  http.Post(R"(/api/campaigns/([^/]+)/pause)",
            handle(Access::write, [this](const httplib::Request& request, httplib::Response& response) {
              store::Store store(options.db);
              reply(response, 200, api::pause(store, request.matches[1], true));
            }));
  http.Post(R"(/api/campaigns/([^/]+)/resume)",
            handle(Access::write, [this](const httplib::Request& request, httplib::Response& response) {
              store::Store store(options.db);
              auto body = api::pause(store, request.matches[1], false);
              // A runner waiting in the pause goes on by itself; without one, one is started.
              body["runner"] = start_runner(store, request.matches[1]);
              reply(response, 200, body);
            }));
  http.Post(R"(/api/campaigns/([^/]+)/points/([^/]+)/retry)",
            handle(Access::write, [this](const httplib::Request& request, httplib::Response& response) {
              store::Store store(options.db);
              auto body = api::retry(store, request.matches[1], request.matches[2]);
              body["runner"] = start_runner(store, request.matches[1]);
              reply(response, 200, body);
            }));
  http.Get(R"(/api/campaigns/([^/]+)/surrogates)",
           handle(Access::read, [this](const httplib::Request& request, httplib::Response& response) {
             auto& store = reader();
             reply(response, 200,
                   surrogates->list(store, request.matches[1], request.get_param_value("objective")));
           }));
  // A read: it needs no token but with token_for_reads (a POST only because a batch of points does not fit
  // in a URL).
  http.Post(R"(/api/campaigns/([^/]+)/surrogates/([^/]+)/predict)",
            handle(Access::read, [this](const httplib::Request& request, httplib::Response& response) {
              require_json(request);
              auto& store = reader();
              send(response, 200,
                   surrogates->predict(store, request.matches[1], request.matches[2], request.body),
                   "application/json");
            }));
  http.Get(R"(/api/campaigns/([^/]+)/scaling)",
           handle(Access::read, [this](const httplib::Request& request, httplib::Response& response) {
             auto& store = reader();
             reply(response, 200, surrogates->scaling(store, request.matches[1]));
           }));
  http.Get(R"(/api/campaigns/([^/]+)/validation)",
           handle(Access::read, [this](const httplib::Request& request, httplib::Response& response) {
             auto& store = reader();
             reply(response, 200,
                   surrogates->validation(store, request.matches[1], request.get_param_value("objective")));
           }));
  http.Get(R"(/vendor/(.+))",
           handle(Access::page, [this](const httplib::Request& request, httplib::Response& response) {
             serve_file(options.vendor_dir, request.matches[1], request, response);
           }));
  http.Get(R"(/(.*))",
           handle(Access::page, [this](const httplib::Request& request, httplib::Response& response) {
             if (request.path.rfind("/api/", 0) == 0)
               throw ApiError(404, "no such endpoint: GET " + request.path, request.path);
             const std::string relative = request.matches[1];
             serve_file(options.static_dir, relative.empty() ? "index.html" : relative, request, response);
           }));
  // What httplib refuses by itself (unknown route or method, 413, malformed requests) is JSON too.
  http.set_error_handler([](const httplib::Request& request, httplib::Response& response) {
    if (response.has_header("Content-Type")) return;  // a handler's own reply
    std::string message = "HTTP status " + std::to_string(response.status);
    if (response.status == 400) message = "malformed request";
    if (response.status == 404) message = "no such endpoint: " + request.method + " " + request.path;
    if (response.status == 413) message = "request body too large";
    if (response.status == 414) message = "request URI too long";
    reply(response, response.status, {{"error", message}, {"path", request.path}});
  });
  http.set_exception_handler(
      [](const httplib::Request& request, httplib::Response& response, std::exception_ptr e) {
        std::string message = "internal error";
        try {
          std::rethrow_exception(e);
        } catch (const std::exception& error) {
          message = error.what();
        } catch (...) {
        }
        reply(response, 500, {{"error", message}, {"path", request.path}});
      });
}

Server::Server(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  if (impl_->options.solver.empty())
    throw std::invalid_argument(
        "the server needs the solver command (ServerOptions::solver): POST "
        "/api/campaigns checks the solver settings with it");
  impl_->surrogates = std::make_unique<SurrogateService>(impl_->options.db);
  // Without TCP_NODELAY every response waits on Nagle + delayed ACK (~40 ms); the default keep-alive
  // limit of 5 requests makes clients reconnect constantly under load (docs/architecture.md).
  impl_->http.set_tcp_nodelay(true);
  impl_->http.set_keep_alive_max_count(100000);
  impl_->http.set_payload_max_length(impl_->options.max_body_bytes);
  const auto read_us = static_cast<long>(impl_->options.read_timeout_s * 1e6);
  impl_->http.set_read_timeout(read_us / 1000000, read_us % 1000000);
  // httplib's default adds SO_REUSEPORT, which lets a second server silently share the port (and split the
  // requests between two stores); SO_REUSEADDR alone still allows a quick restart.
  impl_->http.set_socket_options([impl = impl_.get()](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    impl->listening_socket = sock;  // the one httplib binds (its last try)
  });
  if (!impl_->options.access_log.empty() || impl_->options.log.enabled(log::Level::debug))
    impl_->http.set_exchange_observer([impl = impl_.get()](const Exchange& e) { impl->record(e); });
  impl_->routes();
}

Server::~Server() { stop(); }

void Server::start() {
  auto& o = impl_->options;
  if (o.static_dir.empty() || o.vendor_dir.empty()) {
    const auto web = install::data_dir() / "web";
    if (o.static_dir.empty()) o.static_dir = (web / "static").string();
    if (o.vendor_dir.empty()) o.vendor_dir = (web / "vendor").string();
  }
  if (o.token.empty()) o.token = load_or_create_token(o.db);
  if (!o.access_log.empty() && !impl_->access_log.is_open()) {
    impl_->access_log.open(o.access_log, std::ios::app);
    if (!impl_->access_log)
      throw std::runtime_error("cannot open the access log " + o.access_log + ": " + std::strerror(errno));
  }
  impl_->port = o.port == 0 ? impl_->http.bind_to_any_port(o.bind)
                            : (impl_->http.bind_to_port(o.bind, o.port) ? o.port : -1);
  if (impl_->port <= 0)
    throw std::runtime_error("cannot listen on " + o.bind + ":" + std::to_string(o.port) + " (in use?)");
  // httplib listens with a queue of 5 (compiled into Debian's library): 64 clients connecting at once
  // overflowed it, and each dropped SYN came back after the kernel's 1 s retransmission. Listening again
  // on the bound socket resizes the queue.
  ::listen(impl_->listening_socket, SOMAXCONN);
  impl_->listening_ended = false;
  {
    std::lock_guard<std::mutex> lock(impl_->stop_mutex);
    impl_->stopping = false;
  }
  impl_->thread = std::thread([this] {
    impl_->http.listen_after_bind();
    impl_->listening_ended = true;
  });
  // stop() before the loop runs would be lost (httplib ignores it) and join() would hang: wait for it.
  while (!impl_->http.is_running() && !impl_->listening_ended)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void Server::stop() {
  if (!impl_->thread.joinable()) return;
  {
    // Open event streams end first: the worker threads join only once their handlers return.
    std::lock_guard<std::mutex> lock(impl_->stop_mutex);
    impl_->stopping = true;
  }
  impl_->stop_signal.notify_all();
  impl_->http.stop();
  impl_->thread.join();
  impl_->http.close_connections();
}

int Server::port() const { return impl_->port; }

std::string Server::url() const {
  return "http://" + host_form(impl_->options.bind) + ":" + std::to_string(impl_->port);
}

}  // namespace fsidoe::web

#include "web/server.hpp"

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "store/store.hpp"

namespace fsidoe::web {
namespace {

using nlohmann::json;

void reply(httplib::Response& response, int status, const json& body) {
  response.status = status;
  response.set_content(body.dump(), "application/json");
}

json counts_json(const store::Counts& c) {
  return {{"total", c.total()}, {"pending", c.pending}, {"running", c.running},    {"done", c.done},
          {"failed", c.failed}, {"timeout", c.timeout}, {"cancelled", c.cancelled}};
}

}  // namespace

struct Server::Impl {
  ServerOptions options;
  httplib::Server http;
  std::thread thread;
  std::atomic<bool> listening_ended{false};
  int port = 0;

  // One read-only connection per request: cheap next to HTTP, and no connection is shared across threads.
  store::Store open_store() const { return store::Store(options.db, store::Database::Mode::read_only); }

  void routes() {
    http.Get("/api/campaigns", [this](const httplib::Request&, httplib::Response& response) {
      auto store = open_store();
      json list = json::array();
      for (const auto& c : store.campaigns())
        list.push_back({{"name", c.name}, {"state", c.state}, {"counts", counts_json(store.counts(c.id))}});
      reply(response, 200, {{"campaigns", list}});
    });
    http.Get(R"(/api/campaigns/([^/]+))", [this](const httplib::Request& request,
                                                 httplib::Response& response) {
      auto store = open_store();
      const auto c = store.find_campaign(request.matches[1]);
      if (!c)
        return reply(response, 404, {{"error", "no campaign \"" + std::string(request.matches[1]) + "\""}});
      reply(response, 200,
            {{"name", c->name},
             {"state", c->state},
             {"spec", c->spec},
             {"counts", counts_json(store.counts(c->id))}});
    });
    http.Get(R"(/api/campaigns/([^/]+)/points)", [this](const httplib::Request& request,
                                                        httplib::Response& response) {
      auto store = open_store();
      const auto c = store.find_campaign(request.matches[1]);
      if (!c)
        return reply(response, 404, {{"error", "no campaign \"" + std::string(request.matches[1]) + "\""}});
      const std::string state = request.get_param_value("state");
      json points = json::array();
      for (const auto& p : store.points(c->id)) {
        if (!state.empty() && state != store::to_string(p.state)) continue;
        const auto result = store.result(p.id);
        points.push_back({{"id", p.label},
                          {"role", p.role},
                          {"state", store::to_string(p.state)},
                          {"attempts", p.attempts},
                          {"physical", p.physical},
                          {"nondim", p.nondim},
                          {"objectives", result ? result->objectives : json::object()}});
      }
      reply(response, 200, {{"campaign", c->name}, {"points", points}});
    });
    http.set_error_handler([](const httplib::Request& request, httplib::Response& response) {
      if (response.status == 404 && response.body.empty())
        reply(response, 404, {{"error", "no such endpoint: " + request.method + " " + request.path}});
    });
    http.set_exception_handler(
        [](const httplib::Request&, httplib::Response& response, std::exception_ptr e) {
          std::string message = "internal error";
          try {
            std::rethrow_exception(e);
          } catch (const std::exception& error) {
            message = error.what();
          }
          reply(response, 500, {{"error", message}});
        });
  }
};

Server::Server(ServerOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  // Without TCP_NODELAY every response waits on Nagle + delayed ACK (~40 ms); the default keep-alive
  // limit of 5 requests makes clients reconnect constantly under load (DESIGN.md).
  impl_->http.set_tcp_nodelay(true);
  impl_->http.set_keep_alive_max_count(100000);
  // httplib's default adds SO_REUSEPORT, which lets a second server silently share the port (and split the
  // requests between two stores); SO_REUSEADDR alone still allows a quick restart.
  impl_->http.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  const int threads = impl_->options.threads;
  impl_->http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  impl_->routes();
}

Server::~Server() { stop(); }

void Server::start() {
  auto& o = impl_->options;
  impl_->port = o.port == 0 ? impl_->http.bind_to_any_port(o.bind)
                            : (impl_->http.bind_to_port(o.bind, o.port) ? o.port : -1);
  if (impl_->port <= 0)
    throw std::runtime_error("cannot listen on " + o.bind + ":" + std::to_string(o.port) + " (in use?)");
  impl_->listening_ended = false;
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
  impl_->http.stop();
  impl_->thread.join();
}

int Server::port() const { return impl_->port; }

std::string Server::url() const {
  return "http://" + impl_->options.bind + ":" + std::to_string(impl_->port);
}

}  // namespace fsidoe::web

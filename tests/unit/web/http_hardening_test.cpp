// What a hostile client or page may try against the server (issue 12): other Host names (DNS rebinding),
// cross-site text/plain posts, non-loopback binds, reads without the token, framings that a proxy and
// this server could read differently (request smuggling), dripping heads (slowloris), the token file's
// creation by two servers at once.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <vector>

#include "engine/store/store.hpp"
#include "tests/unit/engine/campaign_fixture.hpp"
#include "tests/unit/web/raw_http.hpp"
#include "tests/unit/web/server_process.hpp"
#include "web/request_head.hpp"
#include "web/server.hpp"
#include "web/token.hpp"

using namespace fsidoe;
using nlohmann::json;
using test::Answer;
using test::exchange;
using test::get_request;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

class HardeningTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory = fs::path(testing::TempDir()) / ("web-hardening-" + std::to_string(::getpid()));
    fs::remove_all(directory);
    fs::create_directories(directory);
    db = (directory / "fsidoe.db").string();
    store::Store writer(db);
    const auto c = campaign::parse(reference_campaign());
    writer.register_campaign(c, doe::build(c));
    options.db = db;
    options.port = 0;
    options.max_body_bytes = 4096;
    options.read_timeout_s = 5;  // long: what must be answered at once is not answered by a timeout
    options.event_stream_s = 0.5;
    options.solver = {FSI_SOLVE_EXECUTABLE};
  }
  void TearDown() override {
    server.reset();
    fs::remove_all(directory);
  }
  void start() {
    server.reset();
    server.emplace(options);
    server->start();
    port = server->port();
  }
  std::string bearer() const { return "Authorization: Bearer " + web::load_or_create_token(db) + "\r\n"; }

  // A POST of `body` with `headers` and its Content-Length.
  static std::string post_request(const std::string& path, const std::string& body,
                                  const std::string& headers) {
    return "POST " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + headers +
           "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  }

  fs::path directory;
  std::string db;
  web::ServerOptions options;
  std::optional<web::Server> server;
  int port = 0;
};

// --- Host (DNS rebinding) ---------------------------------------------------------------------------

TEST_F(HardeningTest, AnotherHostIsRefused421NamingIt) {
  start();
  const std::string p = std::to_string(port);
  for (const std::string& host : std::vector<std::string>{
           "evil.example", "evil.example:" + p, "localhost.evil.example", "127.0.0.1.nip.io", "[::1", "::1",
           "localhost:http", "localhost:123456", "[::2]:" + p}) {
    const Answer a = exchange(port, "GET /api/campaigns HTTP/1.1\r\nHost: " + host + "\r\n\r\n", 2);
    ASSERT_EQ(a.status(), 421) << host << ": " << a.text;
    const auto body = json::parse(a.body());
    EXPECT_EQ(body["path"], "Host") << host;
    EXPECT_EQ(body["error"],
              "Host \"" + host +
                  "\" does not name this server (localhost, 127.0.0.1, [::1]; `--allow-host NAME` "
                  "allows another name)")
        << host;
  }
}

TEST_F(HardeningTest, LoopbackNamesWithOrWithoutAPortAreAccepted) {
  start();
  const std::string p = std::to_string(port);
  for (const std::string& host :
       std::vector<std::string>{"localhost", "localhost:" + p, "127.0.0.1", "127.0.0.1:" + p, "[::1]",
                                "[::1]:" + p, "LocalHost:" + p, "localhost:8080"}) {
    const Answer a = exchange(port, "GET /api/campaigns HTTP/1.1\r\nHost: " + host + "\r\n\r\n", 2);
    EXPECT_EQ(a.status(), 200) << host << ": " << a.text;
  }
}

TEST_F(HardeningTest, AllowedHostNamesAreAcceptedWithAnyPort) {
  options.allow_hosts = {"fsidoe.lab", "Wing.Example.org"};
  start();
  for (const std::string& host :
       std::vector<std::string>{"fsidoe.lab", "fsidoe.lab:443", "FSIDOE.LAB", "wing.example.org:8080"})
    EXPECT_EQ(exchange(port, "GET / HTTP/1.1\r\nHost: " + host + "\r\n\r\n", 2).status(), 200) << host;
  const Answer refused = exchange(port, "GET / HTTP/1.1\r\nHost: other.lab\r\n\r\n", 2);
  EXPECT_EQ(refused.status(), 421);
  EXPECT_EQ(json::parse(refused.body())["error"],
            "Host \"other.lab\" does not name this server (localhost, 127.0.0.1, [::1], fsidoe.lab, "
            "wing.example.org; `--allow-host NAME` allows another name)");
}

TEST_F(HardeningTest, EveryEndpointChecksTheHostStaticFilesAndWritesToo) {
  start();
  for (const std::string& request : std::vector<std::string>{
           std::string("GET / HTTP/1.1\r\nHost: evil.example\r\n\r\n"),
           std::string("GET /app.js HTTP/1.1\r\nHost: evil.example\r\n\r\n"),
           std::string("GET /api/events HTTP/1.1\r\nHost: evil.example\r\n\r\n"),
           "POST /api/campaigns/plunging-airfoil/cancel HTTP/1.1\r\nHost: evil.example\r\n" + bearer() +
               "Content-Length: 0\r\n\r\n"})
    EXPECT_EQ(exchange(port, request, 2).status(), 421) << request;
  EXPECT_EQ(store::Store(db).campaigns().at(0).state, store::CampaignState::active);
}

TEST_F(HardeningTest, AMissingOrRepeatedHostIs400) {
  start();
  const Answer missing = exchange(port, "GET /api/campaigns HTTP/1.1\r\n\r\n", 2);
  EXPECT_EQ(missing.status(), 400);
  EXPECT_EQ(json::parse(missing.body()),
            json({{"error", "an HTTP/1.1 request needs a Host header"}, {"path", "Host"}}));
  const Answer twice =
      exchange(port, "GET /api/campaigns HTTP/1.1\r\nHost: 127.0.0.1\r\nHost: evil.example\r\n\r\n", 2);
  EXPECT_EQ(twice.status(), 400);
  EXPECT_EQ(json::parse(twice.body())["error"], "more than one Host header");
  EXPECT_EQ(exchange(port, "GET /api/campaigns HTTP/1.0\r\n\r\n", 2).status(), 200);  // HTTP/1.0 has none
}

// --- Content-Type of the JSON-body endpoints ------------------------------------------------------------

TEST_F(HardeningTest, JsonBodyEndpointsNeedApplicationJson) {
  start();
  const std::string predict = "/api/campaigns/plunging-airfoil/surrogates/thrust/predict";
  const std::string points = R"({"points": [{"St": 0.2, "h_s_star": 0.001}]})";
  // As a page of another site posts without a preflight: text/plain, a form, or no type at all.
  for (const auto& [type, shown] : std::vector<std::pair<std::string, std::string>>{
           {"Content-Type: text/plain\r\n", "not \"text/plain\""},
           {"Content-Type: application/x-www-form-urlencoded\r\n",
            "not \"application/x-www-form-urlencoded\""},
           {"Content-Type: text/plain; charset=application/json\r\n",
            "not \"text/plain; charset=application/json\""},
           {"", "none given"}}) {
    const Answer a = exchange(port, post_request(predict, points, type), 2);
    EXPECT_EQ(a.status(), 415) << a.text;
    EXPECT_EQ(
        json::parse(a.body()),
        json({{"error", "POST " + predict + " needs \"Content-Type: application/json\" (" + shown + ")"},
              {"path", "Content-Type"}}));
  }
  // Parameters are allowed; nothing is fitted yet, so the request reaches the surrogates: 409.
  for (const std::string& type : std::vector<std::string>{
           "application/json", "application/json; charset=utf-8", "Application/JSON;charset=UTF-8"})
    EXPECT_EQ(exchange(port, post_request(predict, points, "Content-Type: " + type + "\r\n"), 2).status(),
              409)
        << type;
  // Writing: the token first (401 without), then the type.
  auto campaign = reference_campaign();
  campaign["name"] = "second";
  EXPECT_EQ(exchange(port, post_request("/api/campaigns", campaign.dump(), "Content-Type: text/plain\r\n"), 2)
                .status(),
            401);
  const Answer typed = exchange(
      port, post_request("/api/campaigns", campaign.dump(), bearer() + "Content-Type: text/plain\r\n"), 2);
  EXPECT_EQ(typed.status(), 415);
  EXPECT_EQ(json::parse(typed.body())["error"],
            "POST /api/campaigns needs \"Content-Type: application/json\" (not \"text/plain\")");
  EXPECT_FALSE(store::Store(db).find_campaign("second"));
}

TEST_F(HardeningTest, TheOpenApiDocumentListsTheNewRefusals) {
  start();
  const auto document = json::parse(exchange(port, get_request("/api/openapi.json"), 2).body());
  for (const auto& [route, item] : document["paths"].items())
    for (const auto& [method, operation] : item.items())
      EXPECT_TRUE(operation["responses"].contains("421")) << method << " " << route;
  EXPECT_TRUE(document["paths"]["/api/campaigns"]["post"]["responses"].contains("415"));
  EXPECT_TRUE(
      document["paths"]["/api/campaigns/{name}/surrogates/{objective}/predict"]["post"]["responses"].contains(
          "415"));
}

// --- non-loopback binds, the token for reads ------------------------------------------------------------

TEST(ExposureWarning, OnlyForAddressesBeyondLoopback) {
  web::ServerOptions options;
  for (const std::string& loopback :
       std::vector<std::string>{"127.0.0.1", "127.0.1.1", "::1", "localhost", "::ffff:127.0.0.1"}) {
    options.bind = loopback;
    EXPECT_EQ(web::exposure_warning(options), "") << loopback;
  }
  options.bind = "0.0.0.0";
  EXPECT_EQ(
      web::exposure_warning(options),
      "listening on 0.0.0.0, not a loopback address: whoever reaches it reads every campaign and result "
      "without the token (--token-for-reads requires it for reads too), and sees the token in clear when "
      "it is sent (plain HTTP: put a TLS proxy in front, or bind to 127.0.0.1 and tunnel with ssh -L)");
  for (const std::string& open :
       std::vector<std::string>{"::", "192.168.1.20", "fe80::1", "wing.example.org"}) {
    options.bind = open;
    EXPECT_NE(web::exposure_warning(options), "") << open;
  }
  options.bind = "::";
  options.token_for_reads = true;
  EXPECT_EQ(
      web::exposure_warning(options),
      "listening on ::, not a loopback address: whoever reaches it sees the token in clear when it is sent "
      "(plain HTTP: put a TLS proxy in front, or bind to 127.0.0.1 and tunnel with ssh -L)");
}

TEST_F(HardeningTest, AnIpv6BindIsPrintedInBracketsAndServesIpv4ClientsToo) {
  options.bind = "::";
  start();
  EXPECT_EQ(server->url(), "http://[::]:" + std::to_string(port));
  // An IPv4 client of the dual-stack socket, naming the address it reached.
  EXPECT_EQ(exchange(port, get_request("/api/campaigns"), 2).status(), 200);
  options.bind = "::1";
  start();
  EXPECT_EQ(server->url(), "http://[::1]:" + std::to_string(port));
}

// On a wildcard bind a client on the LAN names the address it reached, which is this server's own.
TEST_F(HardeningTest, OnAWildcardBindTheAddressReachedIsAccepted) {
  const auto address = test::non_loopback_ipv4();
  if (address.empty()) GTEST_SKIP() << "no non-loopback IPv4 address here";
  options.bind = "0.0.0.0";
  start();
  const auto ask = [&](const std::string& host) {
    const int fd = test::connect_ipv4(address, port);
    EXPECT_GE(fd, 0);
    test::send_all(fd, "GET /api/campaigns HTTP/1.1\r\nHost: " + host + "\r\n\r\n");
    const int status = test::receive(fd, 2).status();
    ::close(fd);
    return status;
  };
  EXPECT_EQ(ask(address + ":" + std::to_string(port)), 200);
  EXPECT_EQ(ask(address), 200);
  EXPECT_EQ(ask("evil.example:" + std::to_string(port)), 421);
}

TEST_F(HardeningTest, WithTokenForReadsEveryApiReadNeedsItAndThePageStaysOpen) {
  options.token_for_reads = true;
  start();
  const std::string base = "/api/campaigns/plunging-airfoil";
  for (const std::string& path : std::vector<std::string>{
           "/api/openapi.json", "/api/campaigns", base, base + "/points", base + "/points?state=done",
           base + "/points/p0001", base + "/points/p0001/history", base + "/surrogates", base + "/scaling",
           base + "/validation", "/api/events", "/api/events?after=0"}) {
    const Answer refused = exchange(port, get_request(path), 2);
    EXPECT_EQ(refused.status(), 401) << path;
    EXPECT_EQ(json::parse(refused.body())["path"], "Authorization") << path;
    EXPECT_NE(refused.text.find("WWW-Authenticate: Bearer"), std::string::npos) << path;
    const Answer wrong =
        exchange(port, get_request(path, "Authorization: Bearer " + std::string(64, '0') + "\r\n"), 2);
    EXPECT_EQ(wrong.status(), 401) << path;
    const Answer allowed = exchange(port, get_request(path, bearer()), 2);
    EXPECT_TRUE(allowed.status() == 200 || allowed.status() == 404)
        << path << ": " << allowed.text;  // 404: no history yet
  }
  const std::string predict = base + "/surrogates/thrust/predict";
  const std::string points = R"({"points": [{"St": 0.2, "h_s_star": 0.001}]})";
  EXPECT_EQ(exchange(port, post_request(predict, points, "Content-Type: application/json\r\n"), 2).status(),
            401);
  EXPECT_EQ(exchange(port, post_request(predict, points, bearer() + "Content-Type: application/json\r\n"), 2)
                .status(),
            409);  // nothing to fit yet: past the gate
  // The dashboard's files hold no data: the page loads and asks for the token.
  for (const std::string& path :
       std::vector<std::string>{"/", "/index.html", "/app.js", "/style.css", "/vendor/plotly.min.js"})
    EXPECT_EQ(exchange(port, get_request(path), 5).status(), 200) << path;
}

TEST_F(HardeningTest, WithoutTokenForReadsReadsNeedNone) {
  start();
  EXPECT_EQ(exchange(port, get_request("/api/campaigns"), 2).status(), 200);
  EXPECT_EQ(exchange(port, get_request("/api/events?after=0"), 2).status(), 200);
}

// `fsidoe serve` passes --bind, --allow-host and --token-for-reads on, and warns on a non-loopback bind.
TEST_F(HardeningTest, ServeWarnsOnAWildcardBindAndTakesTheNewFlags) {
  test::ServerProcess serve({"--db", db, "--bind", "::", "--port", "0", "--allow-host", "fsidoe.lab",
                             "--allow-host", "wing.lab", "--token-for-reads"},
                            directory);
  EXPECT_EQ(serve.url(), "http://[::]:" + std::to_string(serve.port()));
  EXPECT_NE(serve.err().find(
                "warning: listening on ::, not a loopback address: whoever reaches it sees the token in "
                "clear when it is sent"),
            std::string::npos)
      << serve.err();
  const auto get = [&](const std::string& host, const std::string& headers) {
    return exchange(serve.port(), "GET /api/campaigns HTTP/1.1\r\nHost: " + host + "\r\n" + headers + "\r\n",
                    2)
        .status();
  };
  EXPECT_EQ(get("wing.lab", ""), 401);
  EXPECT_EQ(get("fsidoe.lab:8080", bearer()), 200);
  EXPECT_EQ(get("wing.lab", bearer()), 200);
  EXPECT_EQ(get("evil.example", bearer()), 421);
  EXPECT_EQ(serve.stop(), 0);
}

TEST_F(HardeningTest, ServeOnLoopbackWarnsOfNothing) {
  test::ServerProcess serve({"--db", db, "--port", "0"}, directory);
  EXPECT_EQ(serve.url(), "http://127.0.0.1:" + std::to_string(serve.port()));
  EXPECT_EQ(serve.err(), "");
}

// --- HTTP framing ------------------------------------------------------------------------------------------

// RFC 7230 §3.3.3: without Content-Length or Transfer-Encoding a request's body is empty; `curl -X POST`
// without -d sends such a request. It was read up to the end of the connection, then refused 400.
TEST_F(HardeningTest, APostWithoutContentLengthHasAnEmptyBody) {
  start();
  const std::string cancel = "POST /api/campaigns/plunging-airfoil/cancel HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  const Answer unauthorized = exchange(port, cancel + "\r\n", 3);
  EXPECT_EQ(unauthorized.status(), 401) << unauthorized.text;
  EXPECT_LT(unauthorized.seconds, 1.0);
  const Answer cancelled = exchange(port, cancel + bearer() + "\r\n", 3);
  EXPECT_EQ(cancelled.status(), 200) << cancelled.text;
  EXPECT_EQ(json::parse(cancelled.body())["state"], "cancelled");
  // The campaign JSON endpoint sees an empty body: not JSON.
  const Answer empty =
      exchange(port,
               "POST /api/campaigns HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n" +
                   bearer() + "\r\n",
               3);
  EXPECT_EQ(empty.status(), 400);
  EXPECT_EQ(json::parse(empty.body())["path"], "/");
}

TEST_F(HardeningTest, ContentLengthsThatAreNoLengthAre400AtOnceAndClose) {
  start();
  for (const std::string& length :
       std::vector<std::string>{"-1", "1e23", "18446744073709551615", "9223372036854775808", "abc", "5, 5",
                                "+5", "0x10", "", "%35", "5 5"}) {
    const Answer a = exchange(
        port,
        "POST /api/campaigns HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: " + length + "\r\n\r\n12345", 3,
        true);
    EXPECT_EQ(a.status(), 400) << length << ": " << a.text;
    EXPECT_LT(a.seconds, 1.0) << length;
    EXPECT_TRUE(a.closed) << length;
    if (a.status() == 400) {
      EXPECT_EQ(json::parse(a.body()),
                json({{"error", "Content-Length \"" + length + "\" is not a length (digits only)"},
                      {"path", "Content-Length"}}))
          << length;
    }
  }
}

TEST_F(HardeningTest, ALengthBeyondTheLimitIs413WithoutReadingTheBody) {
  start();
  for (const std::string& length : std::vector<std::string>{"4097", "9223372036854775807"}) {
    const Answer a = exchange(
        port, "POST /api/campaigns HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: " + length + "\r\n\r\n{", 3,
        true);
    EXPECT_EQ(a.status(), 413) << length << ": " << a.text;
    EXPECT_LT(a.seconds, 1.0) << length;
    EXPECT_TRUE(a.closed) << length;
    EXPECT_EQ(json::parse(a.body()), json({{"error", "request body too large"}, {"path", "/api/campaigns"}}));
  }
}

// Framings a proxy in front could read otherwise than this server: refused, and the connection closed, so
// that nothing behind them (here a pipelined GET) is taken for a request.
TEST_F(HardeningTest, AmbiguousFramingsAre400AndClose) {
  start();
  const std::string post = "POST /api/campaigns/plunging-airfoil/cancel HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  const std::string behind = get_request("/api/campaigns");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {post + "Content-Length: 5\r\nContent-Length: 6\r\n\r\n123456", "two different Content-Length headers"},
      {post + "Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
       "Transfer-Encoding together with Content-Length: one of them frames the body"},
      {post + "Transfer-Encoding: chunked\r\nContent-Length: 5\r\n\r\n0\r\n\r\n",
       "Transfer-Encoding together with Content-Length: one of them frames the body"},
      {post + "Content-Length : 5\r\n\r\n12345",
       "malformed request: header name \"Content-Length \" (no spaces before the colon)"},
      {post + "X-A: b\r\n Content-Length: 5\r\n\r\n12345",
       "malformed request: a header line folded onto the next (obsolete, RFC 7230 §3.2.4)"},
      {post + "Content-Length: 5\n\r\n12345", "malformed request: a line of the head ends in LF without CR"},
      {post + "X-A: b\rContent-Length: 5\r\n\r\n12345", "malformed request: a CR inside a line of the head"},
      {"GET /api/campaigns HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 5\r\n\r\n12345",
       "a GET request carries no body"},
      {"GET /api/campaigns HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
       "a GET request carries no body"},
      {"GET /api/campaigns HTTP/1.1\r\nHost: 127.0.0.1\r\nX-A: \x01\r\n\r\n",
       "malformed request: a control character in header X-A"},
  };
  for (const auto& [request, error] : cases) {
    const Answer a = exchange(port, request + behind, 3, true);
    EXPECT_EQ(a.status(), 400) << request << ": " << a.text;
    EXPECT_EQ(a.answers(), 1) << request << ": " << a.text;
    EXPECT_TRUE(a.closed) << request;
    EXPECT_LT(a.seconds, 1.0) << request;
    if (a.status() == 400) {
      EXPECT_EQ(json::parse(a.body())["error"], error) << request;
    }
  }
  EXPECT_EQ(store::Store(db).campaigns().at(0).state, store::CampaignState::active);
  // Identical repeated lengths frame the body one way: accepted (RFC 7230 §3.3.2).
  const Answer same = exchange(port, post + "Content-Length: 0\r\nContent-Length: 0\r\n\r\n", 3);
  EXPECT_EQ(same.status(), 401) << same.text;
}

// httplib reads chunked bodies without the body limit: a client streaming one would fill the memory.
TEST_F(HardeningTest, ChunkedBodiesAre411LengthRequired) {
  start();
  const std::string post =
      "POST /api/campaigns/plunging-airfoil/surrogates/thrust/predict HTTP/1.1\r\nHost: 127.0.0.1\r\n"
      "Content-Type: application/json\r\n";
  for (const std::string& coding :
       std::vector<std::string>{"chunked", "gzip, chunked", "identity", "%63hunked"}) {
    // A chunk of 2^63 bytes announced, and the first of them sent: never read.
    const Answer a = exchange(
        port, post + "Transfer-Encoding: " + coding + "\r\n\r\n7fffffffffffffff\r\n{\"points\"", 3, true);
    EXPECT_EQ(a.status(), 411) << coding << ": " << a.text;
    EXPECT_TRUE(a.closed) << coding;
    EXPECT_LT(a.seconds, 1.0) << coding;
    EXPECT_EQ(json::parse(a.body()),
              json({{"error", "send the body with a Content-Length: this server reads no Transfer-Encoding"},
                    {"path", "Transfer-Encoding"}}));
  }
}

TEST_F(HardeningTest, ConnectionCloseAndHttp10CloseAfterTheAnswer) {
  start();
  const std::string path = "/api/campaigns";
  for (const std::string& request : std::vector<std::string>{
           get_request(path, "Connection: close\r\n"), get_request(path, "Connection: Close\r\n"),
           get_request(path, "Connection: keep-alive, close\r\n"),
           std::string("GET /api/campaigns HTTP/1.0\r\n\r\n"),
           std::string("GET /api/campaigns HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n")}) {
    const Answer a = exchange(port, request + get_request(path), 2, true);
    EXPECT_EQ(a.status(), 200) << request;
    EXPECT_EQ(a.answers(), 1) << request << ": " << a.text;  // the pipelined second one is never answered
    EXPECT_TRUE(a.closed) << request;
    EXPECT_LT(a.seconds, 1.0) << request;
    EXPECT_NE(a.text.find("Connection: close\r\n"), std::string::npos) << a.text;
  }
  // HTTP/1.1 keeps the connection: both answered, and it stays open.
  const Answer kept = exchange(port, get_request(path) + get_request(path), 0.5, true);
  EXPECT_EQ(kept.answers(), 2) << kept.text;
  EXPECT_FALSE(kept.closed);
}

// Slowloris: 200 connections that each drip their head a byte every 100 ms hold no worker, and each is
// closed (408) once its head has taken longer than the read timeout since its first byte, while other
// clients are served at once. Before, each byte restarted the read timeout: they were never closed.
TEST_F(HardeningTest, DrippingHeadsAreClosedAtTheirDeadlineWhileOthersAreServed) {
  options.read_timeout_s = 1;
  options.workers = 2;
  start();
  constexpr int kSlow = 200;
  std::vector<int> slow;
  for (int i = 0; i < kSlow; ++i) {
    slow.push_back(test::connect_loopback(port));
    ASSERT_GE(slow.back(), 0);
    ASSERT_TRUE(test::send_all(slow.back(), "GET /api/campaigns HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Drip: "));
  }
  const auto begin = Clock::now();
  std::vector<double> closed_after(kSlow, -1);
  std::vector<std::string> received(kSlow);
  double slowest_other = 0;
  int others = 0;
  while (Clock::now() - begin < std::chrono::milliseconds(3000)) {
    const double now = std::chrono::duration<double>(Clock::now() - begin).count();
    for (int i = 0; i < kSlow; ++i) {
      if (closed_after[i] >= 0) continue;
      char buffer[512];
      const ssize_t n = ::recv(slow[i], buffer, sizeof buffer, MSG_DONTWAIT);
      if (n > 0) received[i].append(buffer, static_cast<size_t>(n));
      if (n == 0 || (n < 0 && errno != EAGAIN) || !test::send_all(slow[i], "x")) closed_after[i] = now;
    }
    const Answer other = exchange(port, get_request("/api/campaigns"), 2);
    EXPECT_EQ(other.status(), 200);
    slowest_other = std::max(slowest_other, other.seconds);
    ++others;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  int timed_out = 0;
  for (int i = 0; i < kSlow; ++i) {
    EXPECT_GE(closed_after[i], 0) << "dripping connection " << i << " still open after 3 s";
    EXPECT_LT(closed_after[i], 2.0) << "connection " << i;  // 1 s deadline, a 100 ms sweep, 100 ms drips
    timed_out += received[i].rfind("HTTP/1.1 408", 0) == 0;
    ::close(slow[i]);
  }
  EXPECT_EQ(timed_out, kSlow);
  EXPECT_LT(slowest_other, 0.5);
  std::cout << others << " other requests while 200 heads dripped: slowest " << slowest_other * 1000
            << " ms\n";
}

// A body that stops short is gathered by no worker: the others are served meanwhile, and it is closed (408)
// once nothing has come for the read timeout. It held a worker for the read timeout, and ten of them every
// thread the server may have.
TEST_F(HardeningTest, BodiesThatStopShortHoldNoWorker) {
  options.read_timeout_s = 1;
  options.workers = 1;
  options.threads = 4;
  start();
  std::vector<int> short_bodies;
  for (int i = 0; i < 10; ++i) {
    short_bodies.push_back(test::connect_loopback(port));
    ASSERT_TRUE(
        test::send_all(short_bodies.back(),
                       "POST /api/campaigns/plunging-airfoil/surrogates/thrust/predict HTTP/1.1\r\nHost: "
                       "127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n{"));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto begin = Clock::now();
  for (int i = 0; i < 5; ++i) {
    const Answer other = exchange(port, get_request("/api/campaigns"), 2);
    EXPECT_EQ(other.status(), 200);
    EXPECT_LT(other.seconds, 0.3) << "request " << i;
  }
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - begin).count(), 0.5);
  for (int fd : short_bodies) {
    const Answer timed_out = test::receive(fd, 3, true);
    EXPECT_EQ(timed_out.status(), 408) << timed_out.text;
    EXPECT_TRUE(timed_out.closed);
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - begin).count(), 1.8);
    EXPECT_EQ(json::parse(timed_out.body())["error"],
              "the request body stopped arriving for longer than the read timeout");
    ::close(fd);
  }
}

// curl sends a body of more than 1 MiB only after "100 Continue" (or a second's wait).
TEST_F(HardeningTest, ExpectContinueIsAnsweredBeforeTheBody) {
  options.max_body_bytes = 4u << 20;
  start();
  const std::string body =
      R"({"points": [{"St": 0.2, "h_s_star": 0.001})" + std::string(2u << 20, ' ') + "]}";
  const int fd = test::connect_loopback(port);
  ASSERT_TRUE(test::send_all(
      fd,
      "POST /api/campaigns/plunging-airfoil/surrogates/thrust/predict HTTP/1.1\r\nHost: "
      "127.0.0.1\r\nContent-Type: application/json\r\nExpect: 100-continue\r\nContent-Length: " +
          std::to_string(body.size()) + "\r\n\r\n"));
  const Answer interim = test::receive(fd, 0.5);
  EXPECT_EQ(interim.text.rfind("HTTP/1.1 100 Continue\r\n\r\n", 0), 0u) << interim.text;
  ASSERT_TRUE(test::send_all(fd, body));
  const Answer answer = test::receive(fd, 3);
  EXPECT_EQ(answer.status(), 409) << answer.text;  // read whole; nothing fitted yet
  ::close(fd);
}

TEST(RequestHead, IncompleteUntilTheBlankLineAndRefusedAtTheFirstWrongLine) {
  using Verdict = web::RequestHead::Verdict;
  EXPECT_EQ(web::inspect_request_head("", 10).verdict, Verdict::incomplete);
  EXPECT_EQ(web::inspect_request_head("GET / HTTP/1.1\r\nHost: a\r\n", 10).verdict, Verdict::incomplete);
  const auto whole = web::inspect_request_head("GET / HTTP/1.1\r\nHost: a\r\n\r\nGET", 10);
  EXPECT_EQ(whole.verdict, Verdict::complete);
  EXPECT_EQ(whole.size, 27u);
  EXPECT_FALSE(whole.close);
  EXPECT_FALSE(whole.lacks_length);
  // A wrong length is refused before the head is whole.
  const auto early = web::inspect_request_head("POST / HTTP/1.1\r\nContent-Length: -1\r\nX-", 10);
  EXPECT_EQ(early.verdict, Verdict::refused);
  EXPECT_EQ(early.status, 400);
  EXPECT_EQ(web::inspect_request_head("POST / HTTP/1.1\r\n\r\n", 10).lacks_length, true);
  EXPECT_EQ(web::inspect_request_head("DELETE / HTTP/1.1\r\n\r\n", 10).lacks_length, false);
  EXPECT_EQ(web::inspect_request_head("GET / HTTP/1.0\r\nConnection: Keep-Alive\r\n\r\n", 10).close, false);
  EXPECT_EQ(web::inspect_request_head("GET / HTTP/1.0\r\n\r\n", 10).close, true);
  for (const std::string& line :
       std::vector<std::string>{"GET  / HTTP/1.1", "GET / HTTP/2.0", "BREW / HTTP/1.1", "GET /\x7f HTTP/1.1",
                                "GET / HTTP/1.1 x", " GET / HTTP/1.1", "GET /"}) {
    const auto refused = web::inspect_request_head(line + "\r\n\r\n", 10);
    EXPECT_EQ(refused.verdict, Verdict::refused) << line;
    EXPECT_EQ(refused.status, 400) << line;
  }
  EXPECT_EQ(web::inspect_request_head("GET /" + std::string(9000, 'a'), 10).status, 414);
  EXPECT_EQ(web::inspect_request_head("GET / HTTP/1.1\r\nX: " + std::string(9000, 'a'), 10).status, 431);
  std::string many = "GET / HTTP/1.1\r\n";
  while (many.size() <= web::kMaxRequestHead) many += "X-Header: " + std::string(100, 'a') + "\r\n";
  EXPECT_EQ(web::inspect_request_head(many, 10).status, 431);
}

// --- the token file
// -----------------------------------------------------------------------------------------

// Servers starting at the same moment on the same store: one creates the token, every other reads that one.
// The creator wrote after creating the file, and a reader at that moment found it empty ("holds no token").
TEST(TokenFile, ConcurrentCreatorsAllGetTheOneToken) {
  const auto root = fs::path(testing::TempDir()) / ("token-race-" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  constexpr int kRounds = 200, kThreads = 6;
  int failures = 0;
  for (int round = 0; round < kRounds; ++round) {
    const std::string db = (root / ("store" + std::to_string(round) + ".db")).string();
    std::atomic<int> ready{0};
    std::vector<std::string> tokens(kThreads), errors(kThreads);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
      threads.emplace_back([&, t] {
        ++ready;
        while (ready < kThreads) std::this_thread::yield();
        try {
          tokens[t] = web::load_or_create_token(db);
        } catch (const std::exception& e) {
          errors[t] = e.what();
        }
      });
    for (auto& thread : threads) thread.join();
    for (int t = 0; t < kThreads; ++t) {
      if (!errors[t].empty() || tokens[t] != tokens[0]) {
        if (failures++ < 3) ADD_FAILURE() << "round " << round << ": " << errors[t];
      }
    }
    ASSERT_EQ(tokens[0].size(), 64u);
    EXPECT_EQ(fs::status(web::token_path(db)).permissions() & fs::perms::all,
              fs::perms::owner_read | fs::perms::owner_write);
  }
  EXPECT_EQ(failures, 0);
  // Nothing left behind but the token files themselves.
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator()), kRounds);
  fs::remove_all(root);
}

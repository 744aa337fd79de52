// The framing of an HTTP/1.1 request head, checked before httplib parses it (web/multiplexing_server):
// httplib takes the first of two Content-Length headers, reads "-1" as 2^64-1 and waits for that many
// bytes, accepts Transfer-Encoding beside Content-Length (and reads chunked bodies without a limit), skips
// lines that end in a bare LF and percent-decodes header values, so that a proxy in front and this server
// could each see a different request in the same bytes (request smuggling). A head that frames its body in
// any way but by one plain Content-Length is refused here, at once, and its connection closed.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace fsidoe::web {

struct RequestHead {
  enum class Verdict {
    incomplete,  // no blank line yet, and nothing wrong so far
    complete,    // the head is whole and frames its body unambiguously
    refused,     // answer `status` with `error` and close the connection
  };
  Verdict verdict = Verdict::incomplete;
  std::size_t size = 0;  // complete: the head's bytes, its blank line included
  // complete: the connection closes after the answer (Connection: close, or HTTP/1.0 without keep-alive).
  bool close = false;
  // complete: a POST, PUT or PATCH with neither Content-Length nor Transfer-Encoding, whose body is empty
  // (RFC 7230 §3.3.3): httplib would read one up to the end of the connection.
  bool lacks_length = false;
  std::uint64_t body_length = 0;  // complete: its Content-Length
  bool expect_continue = false;   // complete: "Expect: 100-continue", the client waits to send the body
  int status = 0;                 // refused: 400, 411, 413, 414 or 431
  std::string error;              // refused: what is wrong
  std::string path;               // refused: where, a header's name or the request's target
};

// The request heads the server reads at most, and a line of one (as httplib's limits).
constexpr std::size_t kMaxRequestHead = 64 * 1024;
constexpr std::size_t kMaxRequestLine = 8192;

// Inspects the request head at the start of `input` (what a connection has received so far). Lines that
// are complete are checked as they arrive, so a wrong one is refused before the head ends; a longer body
// than `max_body` bytes is refused (413) without reading it.
RequestHead inspect_request_head(std::string_view input, std::uint64_t max_body);

}  // namespace fsidoe::web

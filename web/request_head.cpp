#include "web/request_head.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <optional>

namespace fsidoe::web {
namespace {

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

// RFC 7230 §3.2.6: the characters of a header's name (and of a method).
bool is_token_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || std::strchr("!#$%&'*+-.^_`|~", c) != nullptr;
}

// Control characters other than the tab: never in a header's value or a request's target.
bool is_control(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (u < 0x20 && c != '\t') || u == 0x7f;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

// 1*DIGIT that fits a signed 64-bit length, else nothing (-1, 1e23, 2^64-1, "5, 5", "").
std::optional<std::uint64_t> parse_length(std::string_view text) {
  constexpr std::uint64_t kMost = static_cast<std::uint64_t>(INT64_MAX);
  if (text.empty()) return std::nullopt;
  std::uint64_t value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (value > (kMost - digit) / 10) return std::nullopt;
    value = value * 10 + digit;
  }
  return value;
}

std::string quoted(std::string_view text) {
  constexpr std::size_t kShown = 64;
  std::string out = "\"" + std::string(text.substr(0, kShown)) + (text.size() > kShown ? "...\"" : "\"");
  return out;
}

}  // namespace

RequestHead inspect_request_head(std::string_view input, std::uint64_t max_body) {
  RequestHead head;
  std::string method, target = "/";
  bool request_line = true;
  std::optional<std::uint64_t> length;
  bool transfer_encoding = false;
  bool keep_alive = false, close = false, expect_continue = false;
  bool http10 = false;
  const auto refuse = [&](int status, std::string error, std::string path) {
    head.verdict = RequestHead::Verdict::refused;
    head.status = status;
    head.error = std::move(error);
    head.path = std::move(path);
    return head;
  };
  for (std::size_t at = 0;;) {
    const std::size_t lf = input.find('\n', at);
    if (lf == std::string_view::npos) {
      const std::size_t pending = input.size() - at;
      if (request_line && pending > kMaxRequestLine) return refuse(414, "request URI too long", "/");
      if (pending > kMaxRequestLine || input.size() > kMaxRequestHead)
        return refuse(431, "request head too large (lines of at most 8 KiB, 64 KiB in all)", target);
      return head;
    }
    if (lf == at || input[lf - 1] != '\r')
      return refuse(400, "malformed request: a line of the head ends in LF without CR", target);
    const std::string_view line = input.substr(at, lf - 1 - at);
    at = lf + 1;
    if (line.find('\r') != std::string_view::npos)
      return refuse(400, "malformed request: a CR inside a line of the head", target);
    if (line.size() > kMaxRequestLine || at > kMaxRequestHead) {
      if (request_line) return refuse(414, "request URI too long", "/");
      return refuse(431, "request head too large (lines of at most 8 KiB, 64 KiB in all)", target);
    }

    if (request_line) {
      request_line = false;
      const std::size_t first = line.find(' ');
      const std::size_t second = first == std::string_view::npos ? first : line.find(' ', first + 1);
      if (second == std::string_view::npos || line.find(' ', second + 1) != std::string_view::npos ||
          first == 0 || second == first + 1 || second + 1 == line.size())
        return refuse(400, "malformed request: the request line is not METHOD TARGET HTTP-VERSION", "/");
      method = line.substr(0, first);
      const std::string_view raw_target = line.substr(first + 1, second - first - 1);
      const std::string_view version = line.substr(second + 1);
      static constexpr std::array<const char*, 9> kMethods = {"GET",     "HEAD",    "POST",  "PUT",  "DELETE",
                                                              "CONNECT", "OPTIONS", "TRACE", "PATCH"};
      if (std::none_of(kMethods.begin(), kMethods.end(), [&](const char* m) { return method == m; }))
        return refuse(400, "malformed request: unknown method " + quoted(method), "/");
      if (std::any_of(raw_target.begin(), raw_target.end(), is_control))
        return refuse(400, "malformed request: a control character in the request target", "/");
      target = raw_target.substr(0, raw_target.find('?'));
      if (version != "HTTP/1.1" && version != "HTTP/1.0")
        return refuse(400,
                      "malformed request: HTTP version " + quoted(version) + " (this server speaks HTTP/1.1)",
                      target);
      http10 = version == "HTTP/1.0";
      continue;
    }

    if (line.empty()) {  // the blank line: the head is whole
      head.size = at;
      break;
    }
    if (line.front() == ' ' || line.front() == '\t')
      return refuse(400, "malformed request: a header line folded onto the next (obsolete, RFC 7230 §3.2.4)",
                    target);
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos || colon == 0)
      return refuse(400, "malformed request: a header line without NAME: VALUE", target);
    const std::string_view name = line.substr(0, colon);
    if (!std::all_of(name.begin(), name.end(), is_token_char))
      return refuse(400, "malformed request: header name " + quoted(name) + " (no spaces before the colon)",
                    target);
    const std::string_view value = trim(line.substr(colon + 1));
    if (std::any_of(value.begin(), value.end(), is_control))
      return refuse(400, "malformed request: a control character in header " + std::string(name),
                    std::string(name));

    if (iequals(name, "Content-Length")) {
      const auto parsed = parse_length(value);
      if (!parsed)
        return refuse(400, "Content-Length " + quoted(value) + " is not a length (digits only)",
                      "Content-Length");
      if (length && *length != *parsed)
        return refuse(400, "two different Content-Length headers", "Content-Length");
      length = parsed;
    } else if (iequals(name, "Transfer-Encoding")) {
      transfer_encoding = true;
    } else if (iequals(name, "Expect")) {
      expect_continue = iequals(value, "100-continue");
    } else if (iequals(name, "Connection")) {
      for (std::size_t begin = 0; begin <= value.size();) {
        const std::size_t comma = std::min(value.find(',', begin), value.size());
        const std::string_view option = trim(value.substr(begin, comma - begin));
        close = close || iequals(option, "close");
        keep_alive = keep_alive || iequals(option, "keep-alive");
        begin = comma + 1;
      }
    }
  }

  if (transfer_encoding && length)
    return refuse(400, "Transfer-Encoding together with Content-Length: one of them frames the body",
                  "Transfer-Encoding");
  // httplib reads a body for these only (DELETE by its length only): any other would be taken for the
  // connection's next request.
  const bool takes_body = method == "POST" || method == "PUT" || method == "PATCH";
  if ((transfer_encoding || (length && *length > 0)) && !takes_body && method != "DELETE")
    return refuse(400, "a " + method + " request carries no body",
                  transfer_encoding ? "Transfer-Encoding" : "Content-Length");
  // httplib reads a chunked body without a limit (max_body counts only for Content-Length): a client could
  // fill the memory. Every client of this API knows its body's length (RFC 7230 §3.3.3 allows the 411).
  if (transfer_encoding)
    return refuse(411, "send the body with a Content-Length: this server reads no Transfer-Encoding",
                  "Transfer-Encoding");
  if (length && *length > max_body) return refuse(413, "request body too large", target);
  head.verdict = RequestHead::Verdict::complete;
  head.close = close || (http10 && !keep_alive);
  head.lacks_length = takes_body && !length;
  head.body_length = length.value_or(0);
  head.expect_continue = expect_continue;
  return head;
}

}  // namespace fsidoe::web

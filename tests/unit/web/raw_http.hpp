// Raw HTTP over loopback TCP for the web tests: requests httplib's client would never send (bad lengths,
// smuggling, dripping heads), and answers read as bytes, with whether and when the server closed.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace fsidoe::test {

// A connection to 127.0.0.1:port, or to an IPv4 address; -1 on failure.
int connect_loopback(int port);
int connect_ipv4(const std::string& address, int port);
// An IPv4 address of this machine that is not loopback's; empty when there is none.
std::string non_loopback_ipv4();

// Sends all of `data`; false when the connection refused it.
bool send_all(int fd, const std::string& data);

struct Answer {
  bool bodiless = false;  // answers to HEAD: a Content-Length, and no body
  std::string text;       // every byte received
  bool complete =
      false;            // a whole answer arrived (its head and Content-Length bytes, or the head of a stream)
  bool closed = false;  // the server closed (end of file or reset)
  double seconds = 0;   // until the answer was complete, or the connection closed, or the time ran out
  int status() const;   // of the first answer, 0 for none
  std::string body() const;  // of the first answer
  int answers() const;       // how many whole answers the text holds (pipelined; 100 Continue not counted)
  std::vector<int> statuses() const;  // theirs, in order
};

// Reads from `fd` until `answers` answers are complete (and, with `until_closed`, the connection closed)
// or `timeout_s` has passed; `bodiless` for the answers to HEAD requests.
Answer receive(int fd, double timeout_s, bool until_closed = false, bool bodiless = false, int answers = 1);

// One request on a fresh connection; the connection is closed afterwards.
Answer exchange(int port, const std::string& request, double timeout_s, bool until_closed = false);

// "GET PATH HTTP/1.1" with Host 127.0.0.1 and `headers` (each line ending in CR LF).
std::string get_request(const std::string& path, const std::string& headers = "");

}  // namespace fsidoe::test

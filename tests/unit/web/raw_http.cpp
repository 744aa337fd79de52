#include "tests/unit/web/raw_http.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace fsidoe::test {
namespace {

using Clock = std::chrono::steady_clock;

struct Whole {
  int status;
  std::size_t body, end;  // where its body begins, and where the answer ends
};

// The whole answers at the start of `text`, in order; an interim 100 Continue is skipped, and an answer
// without Content-Length (a stream) is the last one.
std::vector<Whole> whole_answers(const std::string& text, bool bodiless) {
  std::vector<Whole> answers;
  for (std::size_t at = 0; text.compare(at, 7, "HTTP/1.") == 0 && text.size() >= at + 12;) {
    const auto head_end = text.find("\r\n\r\n", at);
    if (head_end == std::string::npos) break;
    const int status = std::atoi(text.substr(at + 9, 3).c_str());
    std::string head = text.substr(at, head_end - at);
    for (auto& c : head) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::size_t end = head_end + 4;
    if (status == 100) {
      at = end;
      continue;
    }
    const auto length = bodiless ? std::string::npos : head.find("\r\ncontent-length:");
    if (length == std::string::npos && bodiless) {
      answers.push_back({status, end, end});
      at = end;
      continue;
    }
    if (length == std::string::npos) {
      answers.push_back({status, end, end});
      break;
    }
    const std::size_t body = end;
    end += std::strtoull(head.c_str() + length + 17, nullptr, 10);
    if (end > text.size()) break;
    answers.push_back({status, body, end});
    at = end;
  }
  return answers;
}

}  // namespace

int connect_ipv4(const std::string& ipv4, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  if (::inet_pton(AF_INET, ipv4.c_str(), &address.sin_addr) != 1 ||
      ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

int connect_loopback(int port) { return connect_ipv4("127.0.0.1", port); }

std::string non_loopback_ipv4() {
  ifaddrs* interfaces = nullptr;
  if (::getifaddrs(&interfaces) != 0) return "";
  std::string found;
  for (const ifaddrs* i = interfaces; i != nullptr && found.empty(); i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET || (i->ifa_flags & IFF_LOOPBACK))
      continue;
    char text[INET_ADDRSTRLEN] = "";
    ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr, text, sizeof text);
    found = text;
  }
  ::freeifaddrs(interfaces);
  return found;
}

bool send_all(int fd, const std::string& data) {
  for (std::size_t sent = 0; sent < data.size();) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

int Answer::status() const {
  const auto answers = whole_answers(text, bodiless);
  return answers.empty() ? 0 : answers.front().status;
}

std::string Answer::body() const {
  const auto answers = whole_answers(text, bodiless);
  if (answers.empty()) return "";
  return text.substr(answers.front().body, answers.front().end - answers.front().body);
}

int Answer::answers() const { return static_cast<int>(whole_answers(text, bodiless).size()); }

std::vector<int> Answer::statuses() const {
  std::vector<int> out;
  for (const auto& answer : whole_answers(text, bodiless)) out.push_back(answer.status);
  return out;
}

Answer receive(int fd, double timeout_s, bool until_closed, bool bodiless, int answers) {
  Answer answer;
  answer.bodiless = bodiless;
  const auto begin = Clock::now();
  const auto deadline =
      begin + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  char buffer[65536];
  for (;;) {
    answer.complete =
        answer.complete || static_cast<int>(whole_answers(answer.text, bodiless).size()) >= answers;
    if (answer.complete && !until_closed) break;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) break;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) break;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) {
      answer.closed = true;
      break;
    }
    answer.text.append(buffer, static_cast<std::size_t>(n));
  }
  answer.complete =
      answer.complete || static_cast<int>(whole_answers(answer.text, bodiless).size()) >= answers;
  answer.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  return answer;
}

Answer exchange(int port, const std::string& request, double timeout_s, bool until_closed) {
  const int fd = connect_loopback(port);
  if (fd < 0) return {};
  const auto begin = Clock::now();
  const bool sent = send_all(fd, request);
  Answer answer = receive(fd, timeout_s, until_closed);
  answer.closed = answer.closed || !sent;
  answer.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  ::close(fd);
  return answer;
}

std::string get_request(const std::string& path, const std::string& headers) {
  return "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + headers + "\r\n";
}

}  // namespace fsidoe::test

#include "orient/server/listener_watch.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "absl/time/clock.h"
#include "orient/server/log.h"

namespace orient::server {
namespace {

// The HTTP/2 client connection preface and an empty SETTINGS frame (RFC 9113 §3.4, §6.5).
constexpr char kPreface[] = "PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n\0\0\0\x04\0\0\0\0\0";
constexpr size_t kPrefaceSize = sizeof(kPreface) - 1;

// Waits for `events` on `fd` until `deadline`; false on timeout.
bool WaitFor(int fd, short events, absl::Time deadline) {
  for (;;) {
    const int64_t ms = absl::ToInt64Milliseconds(deadline - absl::Now());
    if (ms <= 0) return false;
    pollfd p = {fd, events, 0};
    const int r = poll(&p, 1, static_cast<int>(ms));
    if (r > 0) return true;
    if (r < 0 && errno != EINTR) return false;
  }
}

}  // namespace

ProbeResult ProbeListener(const std::string& host_in, int port, absl::Duration timeout,
                          std::string* detail) {
  absl::string_view host = host_in;
  absl::ConsumePrefix(&host, "[");
  absl::ConsumeSuffix(&host, "]");
  sockaddr_storage addr = {};
  socklen_t len = 0;
  const std::string h(host);
  sockaddr_in* v4 = reinterpret_cast<sockaddr_in*>(&addr);
  sockaddr_in6* v6 = reinterpret_cast<sockaddr_in6*>(&addr);
  if (inet_pton(AF_INET, h.c_str(), &v4->sin_addr) == 1) {
    v4->sin_family = AF_INET;
    v4->sin_port = htons(static_cast<uint16_t>(port));
    if (v4->sin_addr.s_addr == htonl(INADDR_ANY)) v4->sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    len = sizeof(*v4);
  } else if (inet_pton(AF_INET6, h.c_str(), &v6->sin6_addr) == 1) {
    v6->sin6_family = AF_INET6;
    v6->sin6_port = htons(static_cast<uint16_t>(port));
    if (IN6_IS_ADDR_UNSPECIFIED(&v6->sin6_addr)) v6->sin6_addr = in6addr_loopback;
    len = sizeof(*v6);
  } else {
    // A host name (e.g. localhost): probe loopback, where such a listener is reachable too.
    v4->sin_family = AF_INET;
    v4->sin_port = htons(static_cast<uint16_t>(port));
    v4->sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    len = sizeof(*v4);
  }

  const int fd = socket(addr.ss_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    *detail = absl::StrCat("socket: ", std::strerror(errno));
    return ProbeResult::kCannotProbe;
  }
  const absl::Time deadline = absl::Now() + timeout;
  ProbeResult result = ProbeResult::kNoAnswer;
  *detail = "no answer";
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), len) != 0 && errno != EINPROGRESS) {
    *detail = absl::StrCat("connect: ", std::strerror(errno));
    result = errno == ECONNREFUSED ? ProbeResult::kRefused : ProbeResult::kCannotProbe;
  } else if (!WaitFor(fd, POLLOUT, deadline)) {
    *detail = "connect: no answer";  // the backlog is full: nobody accepts
  } else {
    int err = 0;
    socklen_t err_len = sizeof(err);
    getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &err_len);
    if (err != 0) {
      *detail = absl::StrCat("connect: ", std::strerror(err));
      result = err == ECONNREFUSED ? ProbeResult::kRefused : ProbeResult::kCannotProbe;
    } else if (send(fd, kPreface, kPrefaceSize, MSG_NOSIGNAL) !=
               static_cast<ssize_t>(kPrefaceSize)) {
      *detail = absl::StrCat("send: ", std::strerror(errno));
      result = ProbeResult::kCannotProbe;
    } else if (WaitFor(fd, POLLIN, deadline)) {
      // Bytes, an orderly close or a reset: in each case a server took the connection.
      char buf[64];
      const ssize_t n = recv(fd, buf, sizeof(buf), 0);
      if (n >= 0 || errno == ECONNRESET) {
        result = ProbeResult::kAlive;
        detail->clear();
      } else {
        *detail = absl::StrCat("recv: ", std::strerror(errno));
      }
    }
    // else: connected (the kernel queued it) but never accepted: kNoAnswer.
  }
  close(fd);
  return result;
}

ListenerWatch::ListenerWatch(std::string host, int port, absl::Duration interval, int failures)
    : host_(std::move(host)), port_(port), interval_(interval), failures_(failures) {}

ListenerWatch::~ListenerWatch() { Stop(); }

void ListenerWatch::Start() {
  thread_ = std::thread([this] { Loop(); });
}

void ListenerWatch::Stop() {
  if (!stop_.HasBeenNotified()) stop_.Notify();
  if (thread_.joinable()) thread_.join();
}

void ListenerWatch::Loop() {
  int failed = 0;
  int64_t cannot_probe = 0;
  while (!stop_.WaitForNotificationWithTimeout(interval_)) {
    std::string detail;
    const ProbeResult r = ProbeListener(host_, port_, interval_, &detail);
    if (stop_.HasBeenNotified()) return;  // shutting down: the listener closes on purpose
    switch (r) {
      case ProbeResult::kAlive:
        if (failed > 0) Log("listener check: %s:%d answers again", host_, port_);
        failed = 0;
        break;
      case ProbeResult::kCannotProbe:
        // Out of descriptors ourselves (EMFILE) is the very condition that kills gRPC's
        // accept loop; say so, sparsely, and decide on the next probe that can be made.
        if (cannot_probe++ % 10 == 0) {
          Log("listener check: cannot probe %s:%d: %s", host_, port_, detail);
        }
        break;
      case ProbeResult::kNoAnswer:
      case ProbeResult::kRefused:
        ++failed;
        Log("listener check: %s:%d failed (%d of %d): %s", host_, port_, failed, failures_, detail);
        if (failed >= failures_) {
          Log("FATAL: the listening socket on %s:%d no longer accepts connections (gRPC "
              "1.51 stops accepting after accept() fails, e.g. with EMFILE: CVE-2023-4785); "
              "exiting with status %d so that the supervisor restarts orientd",
              host_, port_, kListenerDeadExitCode);
          std::fflush(stderr);
          std::_Exit(kListenerDeadExitCode);
        }
        break;
    }
  }
}

}  // namespace orient::server

#include "tests/server/corrupting_proxy.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace orient::server_testing {
namespace {

constexpr int kPollMs = 20;

int ConnectTo(const std::string& address) {
  const std::string::size_type colon = address.rfind(':');
  int port = 0;
  if (colon == std::string::npos || !absl::SimpleAtoi(address.substr(colon + 1), &port)) return -1;
  sockaddr_in addr = {};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  if (inet_pton(AF_INET, address.substr(0, colon).c_str(), &addr.sin_addr) != 1) return -1;
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

bool SendAll(int fd, const char* data, size_t n) {
  while (n > 0) {
    const ssize_t w = send(fd, data, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    data += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

}  // namespace

CorruptingProxy::CorruptingProxy(std::string upstream, std::string marker)
    : upstream_(std::move(upstream)) {
  pattern_.push_back(static_cast<char>((5 << 3) | 2));
  pattern_.push_back(static_cast<char>(marker.size()));
  pattern_ += marker;
}

CorruptingProxy::~CorruptingProxy() {
  stop_ = true;
  if (acceptor_.joinable()) acceptor_.join();
  if (listen_fd_ >= 0) close(listen_fd_);
  absl::MutexLock lock(&mu_);
  for (std::thread& t : relays_) t.join();
}

absl::Status CorruptingProxy::Start() {
  listen_fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) return absl::InternalError(absl::StrCat("socket: ", std::strerror(errno)));
  sockaddr_in addr = {};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof(addr);
  if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), len) != 0 ||
      listen(listen_fd_, 16) != 0 ||
      getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    return absl::InternalError(absl::StrCat("bind/listen: ", std::strerror(errno)));
  }
  address_ = absl::StrCat("127.0.0.1:", ntohs(addr.sin_port));
  acceptor_ = std::thread([this] { AcceptLoop(); });
  return absl::OkStatus();
}

void CorruptingProxy::AcceptLoop() {
  while (!stop_) {
    pollfd p = {listen_fd_, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    absl::MutexLock lock(&mu_);
    relays_.emplace_back([this, fd] { Relay(fd); });
  }
}

void CorruptingProxy::Relay(int client) {
  const int server = ConnectTo(upstream_);
  if (server < 0) {
    close(client);
    return;
  }
  // Client-to-server bytes are held back by pattern size − 1, so that a pattern split across
  // two reads is still found; they are flushed when the client pauses.
  std::string pending;
  const size_t hold = pattern_.size() - 1;
  bool client_open = true;
  bool server_open = true;
  char buf[65536];
  while (!stop_ && (client_open || server_open)) {
    pollfd p[2] = {{client, static_cast<short>(client_open ? POLLIN : 0), 0},
                   {server, static_cast<short>(server_open ? POLLIN : 0), 0}};
    const int ready = poll(p, 2, kPollMs);
    if (ready == 0 && !pending.empty()) {
      if (!SendAll(server, pending.data(), pending.size())) break;
      pending.clear();
      continue;
    }
    if (ready < 0) continue;
    if (p[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t n = recv(client, buf, sizeof(buf), 0);
      if (n <= 0) {
        client_open = false;
        SendAll(server, pending.data(), pending.size());
        pending.clear();
        shutdown(server, SHUT_WR);
      } else {
        pending.append(buf, static_cast<size_t>(n));
        for (std::string::size_type at = pending.find(pattern_); at != std::string::npos;
             at = pending.find(pattern_, at + 1)) {
          pending[at] = static_cast<char>((5 << 3) | 7);  // wire type 7: no parser accepts it
          ++corrupted_;
        }
        if (pending.size() > hold) {
          const size_t send_now = pending.size() - hold;
          if (!SendAll(server, pending.data(), send_now)) break;
          pending.erase(0, send_now);
        }
      }
    }
    if (p[1].revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t n = recv(server, buf, sizeof(buf), 0);
      if (n <= 0) {
        server_open = false;
        shutdown(client, SHUT_WR);
      } else if (!SendAll(client, buf, static_cast<size_t>(n))) {
        break;
      }
    }
  }
  close(client);
  close(server);
}

}  // namespace orient::server_testing

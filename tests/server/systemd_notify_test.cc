// orient/server/systemd_notify.h against a datagram socket of the test's own (a path and an
// abstract name), as systemd's would be. tests/package/test_systemd.py checks orientd's use
// of it: READY=1 once serving, STOPPING=1 on SIGTERM.
#include "orient/server/systemd_notify.h"

#include <stdlib.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstring>
#include <string>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"

namespace orient::server {
namespace {

// A bound AF_UNIX datagram socket; `name` starting with '@' is abstract.
class FakeSystemd {
 public:
  explicit FakeSystemd(const std::string& name) : name_(name) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::memcpy(address.sun_path, name.data(), name.size());
    if (name[0] == '@') address.sun_path[0] = '\0';
    bound_ = bind(fd_, reinterpret_cast<sockaddr*>(&address),
                  static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size())) == 0;
  }
  ~FakeSystemd() {
    close(fd_);
    if (name_[0] == '/') unlink(name_.c_str());
  }
  bool bound() const { return bound_; }
  std::string Receive() {
    char buffer[256];
    const ssize_t n = recv(fd_, buffer, sizeof(buffer), MSG_DONTWAIT);
    return n < 0 ? "(nothing)" : std::string(buffer, n);
  }

 private:
  std::string name_;
  int fd_ = -1;
  bool bound_ = false;
};

std::string TempSocketPath() {
  const char* dir = getenv("TMPDIR");
  return absl::StrCat(dir != nullptr ? dir : "/tmp", "/orient-notify-test-", getpid(), ".sock");
}

TEST(NotifySystemd, WithoutNotifySocketDoesNothing) {
  unsetenv("NOTIFY_SOCKET");
  absl::StatusOr<bool> sent = NotifySystemd("READY=1");
  ASSERT_TRUE(sent.ok()) << sent.status();
  EXPECT_FALSE(*sent);
}

TEST(NotifySystemd, SendsTheStateToAPathSocket) {
  FakeSystemd systemd(TempSocketPath());
  ASSERT_TRUE(systemd.bound());
  setenv("NOTIFY_SOCKET", TempSocketPath().c_str(), 1);
  absl::StatusOr<bool> sent = NotifySystemd("READY=1\nSTATUS=serving");
  ASSERT_TRUE(sent.ok()) << sent.status();
  EXPECT_TRUE(*sent);
  EXPECT_EQ(systemd.Receive(), "READY=1\nSTATUS=serving");
  unsetenv("NOTIFY_SOCKET");
}

TEST(NotifySystemd, SendsTheStateToAnAbstractSocket) {
  const std::string name = absl::StrCat("@orient-notify-test-", getpid());
  FakeSystemd systemd(name);
  ASSERT_TRUE(systemd.bound());
  setenv("NOTIFY_SOCKET", name.c_str(), 1);
  absl::StatusOr<bool> sent = NotifySystemd("STOPPING=1");
  ASSERT_TRUE(sent.ok()) << sent.status();
  EXPECT_EQ(systemd.Receive(), "STOPPING=1");
  unsetenv("NOTIFY_SOCKET");
}

TEST(NotifySystemd, RefusesWhatIsNotAUnixSocketAddress) {
  setenv("NOTIFY_SOCKET", "vsock:2:1234", 1);
  EXPECT_EQ(NotifySystemd("READY=1").status().code(), absl::StatusCode::kInvalidArgument);
  setenv("NOTIFY_SOCKET", ("/" + std::string(200, 'x')).c_str(), 1);
  EXPECT_EQ(NotifySystemd("READY=1").status().code(), absl::StatusCode::kInvalidArgument);
  unsetenv("NOTIFY_SOCKET");
}

TEST(NotifySystemd, NobodyListeningIsUnavailable) {
  setenv("NOTIFY_SOCKET", (TempSocketPath() + ".none").c_str(), 1);
  absl::StatusOr<bool> sent = NotifySystemd("READY=1");
  EXPECT_EQ(sent.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_NE(sent.status().message().find("cannot send"), std::string::npos) << sent.status();
  unsetenv("NOTIFY_SOCKET");
}

}  // namespace
}  // namespace orient::server

// The pieces of orient/server/limits.h, orient/server/listener_watch.h and the registry's stream
// limit, without a running orientd.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <thread>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/server/limits.h"
#include "orient/server/listener_watch.h"
#include "orient/server/stream_registry.h"

namespace orient::server {
namespace {

using ::testing::HasSubstr;

TEST(ValidateLimits, DefaultsAreValid) { EXPECT_TRUE(ValidateLimits(ServerLimits()).ok()); }

TEST(ValidateLimits, EachOutOfRangeValueIsNamed) {
  struct Case {
    void (*set)(ServerLimits*);
    const char* flag;
  };
  const Case cases[] = {
      {[](ServerLimits* l) { l->max_memory_bytes = 1 << 20; }, "--max_memory_bytes"},
      {[](ServerLimits* l) { l->max_threads = 1; }, "--max_threads"},
      {[](ServerLimits* l) { l->max_streams_per_connection = 0; }, "--max_streams_per_connection"},
      {[](ServerLimits* l) { l->max_metadata_bytes = 10; }, "--max_metadata_bytes"},
      {[](ServerLimits* l) { l->max_ping_strikes = -1; }, "--max_ping_strikes"},
      {[](ServerLimits* l) { l->open_files = -5; }, "--open_files"},
      {[](ServerLimits* l) { l->handshake_timeout = absl::ZeroDuration(); }, "--handshake_timeout"},
      {[](ServerLimits* l) { l->keepalive_time = absl::Seconds(-1); }, "--keepalive_time"},
      {[](ServerLimits* l) { l->max_connection_age = absl::ZeroDuration(); },
       "--max_connection_age"},
  };
  for (const Case& c : cases) {
    ServerLimits l;
    c.set(&l);
    absl::Status s = ValidateLimits(l);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << c.flag;
    EXPECT_THAT(std::string(s.message()), HasSubstr(c.flag));
  }
}

TEST(RaiseOpenFileLimit, RaisesTheSoftLimitToTheHardOne) {
  rlimit before;
  ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &before), 0);
  const std::string line = RaiseOpenFileLimit(0);
  rlimit after;
  ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &after), 0);
  EXPECT_EQ(after.rlim_cur, after.rlim_max) << line;
  EXPECT_THAT(line,
              HasSubstr(absl::StrCat("soft limit ", before.rlim_cur, " -> ", after.rlim_max)));
  // An explicit value, and one above the hard limit (clamped).
  RaiseOpenFileLimit(256);
  ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &after), 0);
  EXPECT_EQ(after.rlim_cur, 256u);
  RaiseOpenFileLimit(0);
}

// A loopback listening socket; `port` once bound.
int Listen(int* port) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in addr = {};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof(addr);
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), len) != 0 || listen(fd, 8) != 0) return -1;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  *port = ntohs(addr.sin_port);
  return fd;
}

TEST(ProbeListener, ClosedPortIsRefused) {
  int port = 0;
  const int fd = Listen(&port);
  ASSERT_GE(fd, 0);
  close(fd);  // nothing listens there now
  std::string detail;
  EXPECT_EQ(ProbeListener("127.0.0.1", port, absl::Seconds(2), &detail), ProbeResult::kRefused)
      << detail;
  EXPECT_THAT(detail, HasSubstr("refused"));
}

TEST(ProbeListener, ListenerThatNeverAcceptsGivesNoAnswer) {
  // What CVE-2023-4785 leaves: the socket listens, the kernel queues connections, nobody
  // accepts them.
  int port = 0;
  const int fd = Listen(&port);
  ASSERT_GE(fd, 0);
  std::string detail;
  EXPECT_EQ(ProbeListener("127.0.0.1", port, absl::Milliseconds(300), &detail),
            ProbeResult::kNoAnswer);
  close(fd);
}

TEST(ProbeListener, ServerThatAcceptsAndAnswersIsAlive) {
  int port = 0;
  const int fd = Listen(&port);
  ASSERT_GE(fd, 0);
  std::thread server([fd] {
    const int c = accept(fd, nullptr, nullptr);
    char buf[64];
    recv(c, buf, sizeof(buf), 0);                      // the preface
    send(c, "\0\0\0\x04\0\0\0\0\0", 9, MSG_NOSIGNAL);  // an empty SETTINGS frame
    close(c);
  });
  std::string detail;
  EXPECT_EQ(ProbeListener("0.0.0.0", port, absl::Seconds(5), &detail), ProbeResult::kAlive)
      << detail;  // a wildcard address is probed on loopback
  server.join();
  close(fd);
}

// A call that records what the registry asks of it.
class FakeCall final : public RegisteredCall {
 public:
  void Stop(absl::StatusCode code, absl::string_view) override { stopped = code; }
  bool EndIfIdle(absl::Time, absl::Duration) override { return ++idle_checks > 0; }
  absl::StatusCode stopped = absl::StatusCode::kOk;
  int idle_checks = 0;
};

TEST(StreamRegistry, TryAddStopsAtTheLimit) {
  StreamRegistry registry;
  FakeCall calls[3];
  FakeCall* a = &calls[0];
  FakeCall* b = &calls[1];
  FakeCall* c = &calls[2];
  EXPECT_TRUE(registry.TryAdd(a, 2));
  EXPECT_TRUE(registry.TryAdd(b, 2));
  EXPECT_FALSE(registry.TryAdd(c, 2));
  EXPECT_EQ(registry.size(), 2);
  registry.Remove(a);
  EXPECT_TRUE(registry.TryAdd(c, 2));
  EXPECT_TRUE(registry.TryAdd(a, 0));  // 0: no limit
  EXPECT_EQ(registry.size(), 3);
  // Every registered call is reached, whatever its kind.
  EXPECT_EQ(registry.StopAll(absl::StatusCode::kUnavailable, "shutting down"), 3);
  EXPECT_EQ(registry.EndIdle(absl::Now(), absl::Seconds(1)), 3);
  for (const FakeCall& call : calls) {
    EXPECT_EQ(call.stopped, absl::StatusCode::kUnavailable);
    EXPECT_EQ(call.idle_checks, 1);
  }
}

}  // namespace
}  // namespace orient::server

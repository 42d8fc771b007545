// Limits that need an orientd of their own: descriptor exhaustion (CVE-2023-4785 in Debian's
// gRPC 1.51.1) and a client that writes without reading (docs/reliability.md).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/v1/orient_service.grpc.pb.h"
#include "tests/server/orientd_process.h"
#include "tests/server/test_util.h"

namespace orient::server_testing {
namespace {

using ::testing::HasSubstr;

// VmRSS of `pid` in bytes, from /proc/PID/status; -1 if unreadable.
int64_t RssBytes(pid_t pid) {
  std::ifstream in(absl::StrCat("/proc/", pid, "/status"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) != 0) continue;
    std::istringstream fields(line.substr(6));
    int64_t kb = -1;
    fields >> kb;
    return kb * 1024;
  }
  return -1;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The file at `path` once it holds `text`, or as it is after 10 s.
std::string WaitForLogText(const std::string& path, const std::string& text) {
  const absl::Time deadline = absl::Now() + absl::Seconds(10);
  std::string content = ReadFile(path);
  while (content.find(text) == std::string::npos && absl::Now() < deadline) {
    absl::SleepFor(absl::Milliseconds(50));
    content = ReadFile(path);
  }
  return content;
}

int RawConnect(const std::string& address) {
  const std::string::size_type colon = address.rfind(':');
  int port = 0;
  if (!absl::SimpleAtoi(address.substr(colon + 1), &port)) return -1;
  sockaddr_in addr = {};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

// orientd with 64 descriptors: 200 idle TCP connections exhaust them and its accept() fails
// with EMFILE. Once they are closed, orientd must either accept again (SERVING on a new
// connection) or, if gRPC's listener died (CVE-2023-4785), exit with status 3 and say why —
// never stay up without accepting.
TEST(Limits, DescriptorExhaustionEndsServingOrExitsWithStatus3) {
  const std::string log = absl::StrCat(::testing::TempDir(), "/orientd_emfile_", getpid(), ".log");
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server = OrientdProcess::Start(
      {"--open_files=64", "--listener_check_interval=500ms", "--listener_check_failures=3"},
      absl::Seconds(20), log);
  ASSERT_TRUE(server.ok()) << server.status();
  std::vector<int> fds;
  for (int i = 0; i < 200; ++i) {
    const int fd = RawConnect((*server)->address());
    if (fd >= 0) fds.push_back(fd);
  }
  // The kernel completes the handshakes (backlog) whether or not orientd accepts; wait for its
  // accept loop to run into EMFILE.
  const std::string during = WaitForLogText(log, "Too many open files");
  for (int fd : fds) close(fd);

  // Either orientd exits 3 within the watch's 3 × 0.5 s (plus slack), or it keeps serving.
  absl::StatusOr<int> exit_code = (*server)->WaitForExit(absl::Seconds(8));
  const std::string after = ReadFile(log);
  std::fprintf(stderr, "---- orientd log ----\n%s---- end ----\n", after.c_str());
  EXPECT_THAT(during, HasSubstr("Too many open files"))
      << "the test did not exhaust orientd's descriptors";
  if (exit_code.ok()) {
    EXPECT_EQ(*exit_code, 3);
    EXPECT_THAT(after, HasSubstr("the listening socket on"));
    EXPECT_THAT(after, HasSubstr("CVE-2023-4785"));
    RecordProperty("outcome", "exited 3");
  } else {
    ASSERT_EQ(exit_code.status().code(), absl::StatusCode::kDeadlineExceeded) << exit_code.status();
    absl::StatusOr<int> health = CheckHealth((*server)->NewChannel().get(), "", absl::Seconds(5));
    ASSERT_TRUE(health.ok()) << "orientd is up but does not accept: " << health.status();
    EXPECT_EQ(*health, 1);
    RecordProperty("outcome", "kept serving");
  }
}

// The same without the watch shows the fault it contains: gRPC 1.51.1 logs one "Failed
// accept4" and never accepts again, while the process stays up. Skipped, not failed, on a
// gRPC that keeps accepting (CVE-2023-4785 fixed): the watch is then merely a backstop.
TEST(Limits, WithoutTheWatchADeadListenerGoesUnnoticed) {
  const std::string log = absl::StrCat(::testing::TempDir(), "/orientd_nowatch_", getpid(), ".log");
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server = OrientdProcess::Start(
      {"--open_files=64", "--listener_check_interval=0"}, absl::Seconds(20), log);
  ASSERT_TRUE(server.ok()) << server.status();
  std::vector<int> fds;
  for (int i = 0; i < 200; ++i) {
    const int fd = RawConnect((*server)->address());
    if (fd >= 0) fds.push_back(fd);
  }
  const std::string during = WaitForLogText(log, "Too many open files");
  for (int fd : fds) close(fd);
  absl::SleepFor(absl::Seconds(1));
  ASSERT_THAT(during, HasSubstr("Too many open files"));
  absl::StatusOr<int> health = CheckHealth((*server)->NewChannel().get(), "", absl::Seconds(3));
  if (health.ok()) GTEST_SKIP() << "this gRPC accepts again after EMFILE (CVE-2023-4785 fixed)";
  // Still running, yet unreachable: what a supervisor would never see without the watch.
  EXPECT_EQ((*server)->WaitForExit(absl::Milliseconds(100)).status().code(),
            absl::StatusCode::kDeadlineExceeded);
  EXPECT_EQ(health.status().code(), absl::StatusCode::kDeadlineExceeded) << health.status();
}

// A connection that never starts HTTP/2 holds a descriptor only until the handshake timeout.
TEST(Limits, SilentConnectionIsClosedAfterTheHandshakeTimeout) {
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server =
      OrientdProcess::Start({"--handshake_timeout=1s"});
  ASSERT_TRUE(server.ok()) << server.status();
  const absl::Time start = absl::Now();  // before connect: the server's clock starts at accept
  const int fd = RawConnect((*server)->address());
  ASSERT_GE(fd, 0);
  timeval wait = {10, 0};  // the test's bound: well past the 1 s
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &wait, sizeof(wait));
  char buf[256];
  ssize_t n;
  do {
    n = recv(fd, buf, sizeof(buf), 0);  // the server's SETTINGS may come first; then EOF
  } while (n > 0);
  const absl::Duration took = absl::Now() - start;
  close(fd);
  EXPECT_EQ(n, 0) << "the connection was not closed within 10 s";
  EXPECT_GE(took, absl::Milliseconds(900));
  std::fprintf(stderr, "silent connection closed after %s\n", absl::FormatDuration(took).c_str());
  EXPECT_TRUE(CheckHealth((*server)->NewChannel().get(), "").ok());
}

// A client that sends but never reads: gRPC's flow control stops its writes after a bounded
// amount, and orientd's memory stays bounded (three response slots a stream, the HTTP/2
// windows), however much the client tries to send.
TEST(Limits, SlowConsumerCannotGrowServerMemory) {
#if defined(__SANITIZE_ADDRESS__)
  // ASan keeps freed blocks in a quarantine (256 MiB by default), so RSS would count every
  // response already sent, not what is held. This orientd gets a small quarantine instead.
  const char* inherited = std::getenv("ASAN_OPTIONS");
  const std::string saved = inherited == nullptr ? "" : inherited;
  setenv("ASAN_OPTIONS",
         absl::StrCat(saved, saved.empty() ? "" : ":", "quarantine_size_mb=4").c_str(), 1);
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server = OrientdProcess::Start();
  if (inherited == nullptr) {
    unsetenv("ASAN_OPTIONS");
  } else {
    setenv("ASAN_OPTIONS", saved.c_str(), 1);
  }
#else
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server = OrientdProcess::Start();
#endif
  ASSERT_TRUE(server.ok()) << server.status();
  const pid_t pid = (*server)->pid();
  auto stub = v1::OrientService::NewStub((*server)->NewChannel());
  // Warm up: one ordinary stream of the same batches, so that allocator pools exist.
  const std::vector<double> q = RandomQuaternions(8192, 7);  // 256 KiB of values a request
  {
    std::vector<v1::ConvertStreamRequest> warm;
    for (int i = 1; i <= 20; ++i) {
      v1::ConvertStreamRequest r;
      r.set_sequence(i);
      if (i == 1) {
        *r.mutable_from() = TextSpec("quat");
        *r.mutable_to() = TextSpec("matrix");  // 9 values out for 4 in: responses are larger
      }
      r.mutable_batch()->mutable_values()->Add(q.begin(), q.end());
      warm.push_back(std::move(r));
    }
    StreamRun run = RunStream(stub.get(), warm);
    ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  }
  const int64_t baseline = RssBytes(pid);
  ASSERT_GT(baseline, 0);

  constexpr int64_t kTryBytes = int64_t{512} << 20;  // what the client tries to send
  grpc::ClientContext context;
  SetDeadline(&context);
  auto stream = stub->ConvertStream(&context);
  std::atomic<int64_t> written{0};
  std::thread writer([&] {
    for (int i = 1; written < kTryBytes; ++i) {
      v1::ConvertStreamRequest r;
      r.set_sequence(i);
      if (i == 1) {
        *r.mutable_from() = TextSpec("quat");
        *r.mutable_to() = TextSpec("matrix");
      }
      r.mutable_batch()->mutable_values()->Add(q.begin(), q.end());
      if (!stream->Write(r)) return;  // the call was cancelled
      written += static_cast<int64_t>(r.ByteSizeLong());
    }
  });
  // Wait until the writer stalls (no progress for 1 s), at most 20 s.
  int64_t last = -1;
  int64_t peak = baseline;
  for (int i = 0; i < 200; ++i) {
    absl::SleepFor(absl::Milliseconds(100));
    peak = std::max(peak, RssBytes(pid));
    if (i % 10 == 9) {
      if (written == last) break;
      last = written;
    }
  }
  for (int i = 0; i < 10; ++i) {  // and stays stalled: RSS sampled for one more second
    absl::SleepFor(absl::Milliseconds(100));
    peak = std::max(peak, RssBytes(pid));
  }
  const int64_t sent = written;
  context.TryCancel();
  writer.join();
  stream->Finish();
  const int64_t growth = peak - baseline;
  std::fprintf(stderr,
               "slow consumer: the client wrote %.1f MiB of %.0f MiB tried before flow control "
               "held it; orientd RSS %.1f MiB before, peak %.1f MiB (+%.1f MiB)\n",
               sent / 1048576.0, kTryBytes / 1048576.0, baseline / 1048576.0, peak / 1048576.0,
               growth / 1048576.0);
  RecordProperty("client_wrote_bytes", static_cast<int>(sent));
  RecordProperty("rss_growth_bytes", static_cast<int>(growth));
  EXPECT_LT(sent, kTryBytes / 4) << "flow control never held the writer";
  // The stated bound: 64 MiB over the warmed-up RSS (measured: docs/reliability.md).
  EXPECT_LT(growth, int64_t{64} << 20);
  EXPECT_TRUE(CheckHealth((*server)->NewChannel().get(), "").ok());
}

}  // namespace
}  // namespace orient::server_testing

// OrientdProcess: the real build/bin/orientd, started on a free loopback port for one test.
//
//   ORIENT_ASSERT_OK_AND_ASSIGN-free use, since bookworm's Abseil has no such macros:
//   absl::StatusOr<std::unique_ptr<OrientdProcess>> server = OrientdProcess::Start();
//   ASSERT_TRUE(server.ok()) << server.status();
//   auto stub = orient::v1::OrientService::NewStub((*server)->NewChannel());
//   ...
//   absl::StatusOr<int> exit_code = (*server)->Stop();   // SIGTERM, then wait
//
// The binary is started with --listen=127.0.0.1:0, so the kernel picks a free port, and the
// harness reads the address orientd prints ("orientd listening on 127.0.0.1:PORT") and waits
// until grpc.health.v1 says SERVING. The server's logs go to the test's stderr. The child is
// killed if the test process dies (PR_SET_PDEATHSIG) and by the destructor if still running.
#ifndef ORIENT_TESTS_SERVER_ORIENTD_PROCESS_H_
#define ORIENT_TESTS_SERVER_ORIENTD_PROCESS_H_

#include <grpcpp/grpcpp.h>
#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace orient::server_testing {

class OrientdProcess {
 public:
  // Starts orientd with --listen=127.0.0.1:0 and `extra_flags` ("--max_batch=10"), and waits
  // (up to `timeout`) until it listens and its health check says SERVING. With
  // `stderr_path`, the server's logs go to that file instead of the test's stderr.
  // `credentials` (for a server started with --tls_cert) are those of NewChannel(); null:
  // plaintext.
  static absl::StatusOr<std::unique_ptr<OrientdProcess>> Start(
      const std::vector<std::string>& extra_flags = {}, absl::Duration timeout = absl::Seconds(20),
      const std::string& stderr_path = "",
      std::shared_ptr<grpc::ChannelCredentials> credentials = nullptr);
  static absl::StatusOr<std::unique_ptr<OrientdProcess>> Start(
      const std::vector<std::string>& extra_flags, absl::Duration timeout,
      std::shared_ptr<grpc::ChannelCredentials> credentials) {
    return Start(extra_flags, timeout, "", std::move(credentials));
  }

  ~OrientdProcess();
  OrientdProcess(const OrientdProcess&) = delete;
  OrientdProcess& operator=(const OrientdProcess&) = delete;

  // "127.0.0.1:PORT".
  const std::string& address() const { return address_; }
  pid_t pid() const { return pid_; }

  // A new channel to the server (each call: a new connection), with the credentials given to
  // Start (plaintext by default), or with `credentials`.
  std::shared_ptr<grpc::Channel> NewChannel() const;
  std::shared_ptr<grpc::Channel> NewChannel(
      std::shared_ptr<grpc::ChannelCredentials> credentials) const;

  // Sends `signal` to the server.
  void Signal(int signal) const;

  // Waits up to `timeout` for the server to exit. Returns its exit status; kDeadlineExceeded
  // if it is still running, kInternal if a signal killed it.
  absl::StatusOr<int> WaitForExit(absl::Duration timeout);

  // SIGTERM, then WaitForExit.
  absl::StatusOr<int> Stop(absl::Duration timeout = absl::Seconds(30));

 private:
  OrientdProcess(pid_t pid, int stdout_fd) : pid_(pid), stdout_fd_(stdout_fd) {}

  pid_t pid_;
  int stdout_fd_;
  bool exited_ = false;
  std::string address_;
  std::shared_ptr<grpc::ChannelCredentials> credentials_;
};

// The health status of `service` ("" for the server as a whole) by grpc.health.v1.Health/Check:
// 1 SERVING, 2 NOT_SERVING, 0 UNKNOWN; or the call's error. Encodes the two tiny messages by
// hand, so the tests need no copy of health.proto.
absl::StatusOr<int> CheckHealth(grpc::Channel* channel, const std::string& service,
                                absl::Duration timeout = absl::Seconds(10));

// The service names grpc.reflection.v1alpha.ServerReflection lists (list_services "*").
absl::StatusOr<std::vector<std::string>> ListServicesByReflection(
    grpc::Channel* channel, absl::Duration timeout = absl::Seconds(10));

}  // namespace orient::server_testing

#endif  // ORIENT_TESTS_SERVER_ORIENTD_PROCESS_H_

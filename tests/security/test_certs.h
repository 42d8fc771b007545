// Test-only TLS material and helpers of the security tests: a CA, a server certificate for
// 127.0.0.1/localhost, a good client certificate and one signed by another CA, made once per
// test process by make_test_certs.sh (openssl) in a temporary directory removed at exit.
//
//   const TestCerts& certs = TestCerts::Get();   // fails the test if openssl fails
//   OrientdProcess::Start({"--tls_cert=" + certs.Path("server.crt"), ...});
//
// Assumes openssl on PATH (scripts/install-deps.sh lists it) and /bin/bash.
#ifndef ORIENT_TESTS_SECURITY_TEST_CERTS_H_
#define ORIENT_TESTS_SECURITY_TEST_CERTS_H_

#include <grpcpp/grpcpp.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/time/time.h"

namespace orient::security_testing {

class TestCerts {
 public:
  // The process's certificates, made on first use. On failure, error() says why and every
  // path names a file that does not exist (so a test fails at its first TLS step).
  static const TestCerts& Get();

  const std::string& dir() const { return dir_; }
  const std::string& error() const { return error_; }
  // DIR/name, e.g. Path("server.crt").
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  // The file's contents ("" if it cannot be read).
  std::string Read(const std::string& name) const;
  // Writes `text` to DIR/name (mode 0600) and returns the path: token files of the tests.
  std::string Write(const std::string& name, const std::string& text) const;

  // orientd flags serving TLS with server.crt/key, and mutual TLS with ca.crt as client CA.
  std::vector<std::string> TlsFlags() const;
  std::vector<std::string> MutualTlsFlags() const;

  // Channel credentials trusting `ca` ("ca.crt"), with the client certificate `client`
  // ("client" for client.crt/client.key; "" for none).
  std::shared_ptr<grpc::ChannelCredentials> Credentials(const std::string& ca = "ca.crt",
                                                        const std::string& client = "") const;

 private:
  TestCerts() = default;
  std::string dir_;
  std::string error_;
};

// Runs orientd with `flags` until it prints its address, then stops it with SIGTERM (or until
// it exits by itself: a start-up error), and returns what it wrote on stderr. Bounded by
// `timeout` (then SIGKILL).
struct StartupRun {
  int exit_code = -1;     // its exit status; -1 if a signal (SIGKILL at the deadline) ended it
  bool listened = false;  // it printed "orientd listening on ..."
  std::string address;    // the address it printed
  std::string err;        // everything on stderr
};
// `while_listening`, if set, runs with the printed address before the SIGTERM (to send calls
// whose log lines the test then reads).
StartupRun RunOrientdStartup(
    const std::vector<std::string>& flags, absl::Duration timeout = absl::Seconds(20),
    const std::function<void(const std::string& address)>& while_listening = nullptr);

}  // namespace orient::security_testing

#endif  // ORIENT_TESTS_SECURITY_TEST_CERTS_H_

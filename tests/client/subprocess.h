// Test harness of the client tests: run a program to completion with given stdin, and start
// the real orientd on a free loopback port.
//
//   absl::StatusOr<std::unique_ptr<Orientd>> server = Orientd::Start();
//   ProcessResult r = RunProcess({kOrientCli, "convert", "--server=" + (*server)->address(),
//                                 "--from=quat", "--to=rpy"}, "1,0,0,0\n");
//   EXPECT_EQ(r.exit_code, 0) << r.err;
//
// Everything is bounded in time: a program still running at its deadline is killed (and the
// result says so), and orientd is stopped by SIGTERM, then SIGKILL, when the harness goes out
// of scope. Children die with the test process (PR_SET_PDEATHSIG). All traffic is loopback:
// orientd gets --listen=127.0.0.1:0 and the harness reads the address it prints.
#ifndef ORIENT_TESTS_CLIENT_SUBPROCESS_H_
#define ORIENT_TESTS_CLIENT_SUBPROCESS_H_

#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "gtest/gtest.h"

namespace orient::client_testing {

// The binaries under test, by path (set by tests/client/CMakeLists.txt).
inline constexpr char kOrientdPath[] = ORIENT_TEST_ORIENTD;
inline constexpr char kOrientCliPath[] = ORIENT_TEST_CLI;
inline constexpr char kSensorLogPath[] = ORIENT_TEST_SENSOR_LOG;
inline constexpr char kExampleDataDir[] = ORIENT_TEST_EXAMPLE_DATA;
inline constexpr char kTestDataDir[] = ORIENT_TEST_DATA_DIR;  // tests/data

struct ProcessResult {
  int exit_code = -1;      // the exit status, or -1 if it was killed or never ran
  bool timed_out = false;  // killed at the deadline
  std::string out;         // its stdout
  std::string err;         // its stderr
};

// Runs `argv` with `input` on its stdin, collecting stdout and stderr, for at most `timeout`.
ProcessResult RunProcess(const std::vector<std::string>& argv, const std::string& input = "",
                         absl::Duration timeout = absl::Seconds(60));

class Orientd;

// Runs `orient COMMAND --server=ADDRESS FLAGS...` (kOrientCliPath) against `server`, with
// `input` on its stdin; a run killed at the deadline is also a test failure.
ProcessResult RunCli(const Orientd& server, const std::string& command,
                     const std::vector<std::string>& flags, const std::string& input = "",
                     absl::Duration timeout = absl::Seconds(60));

class Orientd {
 public:
  // Starts kOrientdPath with --listen=127.0.0.1:0 and `flags`, and waits (up to `timeout`) for
  // the address it prints on stdout (and, when `flags` has --metrics_listen, the metrics one).
  static absl::StatusOr<std::unique_ptr<Orientd>> Start(const std::vector<std::string>& flags = {},
                                                        absl::Duration timeout = absl::Seconds(20));
  ~Orientd();
  Orientd(const Orientd&) = delete;
  Orientd& operator=(const Orientd&) = delete;

  // "127.0.0.1:PORT".
  const std::string& address() const { return address_; }
  // "127.0.0.1:PORT" of GET /metrics, or "" without --metrics_listen.
  const std::string& metrics_address() const { return metrics_address_; }
  pid_t pid() const { return pid_; }

  // SIGTERM, then waits up to `timeout` for the exit; returns the exit status (-1 if it had to
  // be killed). Once stopped, the destructor does nothing.
  int Stop(absl::Duration timeout = absl::Seconds(30));
  // SIGTERM without waiting (Stop or the destructor waits later, without a second signal):
  // several servers then shut down side by side.
  void Terminate();

 private:
  Orientd(pid_t pid, std::string address) : pid_(pid), address_(std::move(address)) {}
  pid_t pid_;
  std::string address_;
  std::string metrics_address_;
  bool stopped_ = false;
  bool terminated_ = false;
  int exit_code_ = -1;
};

// A suite whose tests share one orientd, started before its first test and stopped after its
// last (a test that must not share a server starts its own).
class SharedOrientdTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite();
  static void TearDownTestSuite();
  static Orientd* server_;
};

}  // namespace orient::client_testing

#endif  // ORIENT_TESTS_CLIENT_SUBPROCESS_H_

#include "tests/client/subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "absl/time/clock.h"
#include "gtest/gtest.h"

namespace orient::client_testing {
namespace {

// Forks and execs argv with the given pipe ends as stdin/stdout/stderr (-1: /dev/null).
pid_t Spawn(const std::vector<std::string>& argv, int in, int out, int err) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(127);
  const int devnull = open("/dev/null", O_RDWR);
  dup2(in >= 0 ? in : devnull, STDIN_FILENO);
  dup2(out >= 0 ? out : devnull, STDOUT_FILENO);
  dup2(err >= 0 ? err : devnull, STDERR_FILENO);
  // Close every other descriptor the test holds.
  for (int fd = 3; fd < 1024; ++fd) close(fd);
  execv(args[0], args.data());
  _exit(127);
}

void SetNonBlocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

// Waits for `pid` up to `timeout`; returns its exit code, or -1 (and kills it) at the deadline
// or if a signal ended it.
int Reap(pid_t pid, absl::Duration timeout, bool* timed_out) {
  const absl::Time deadline = absl::Now() + timeout;
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (r < 0) return -1;
    if (absl::Now() > deadline) {
      if (timed_out != nullptr) *timed_out = true;
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    absl::SleepFor(absl::Milliseconds(5));
  }
}

}  // namespace

ProcessResult RunProcess(const std::vector<std::string>& argv, const std::string& input,
                         absl::Duration timeout) {
  ProcessResult result;
  int in[2], out[2], err[2];
  if (pipe(in) != 0 || pipe(out) != 0 || pipe(err) != 0) {
    result.err = "pipe failed";
    return result;
  }
  const pid_t pid = Spawn(argv, in[0], out[1], err[1]);
  close(in[0]);
  close(out[1]);
  close(err[1]);
  SetNonBlocking(in[1]);
  SetNonBlocking(out[0]);
  SetNonBlocking(err[0]);
  signal(SIGPIPE, SIG_IGN);  // a child that stops reading must not kill the test

  const absl::Time deadline = absl::Now() + timeout;
  size_t written = 0;
  int in_fd = in[1];
  if (input.empty()) {
    close(in_fd);
    in_fd = -1;
  }
  bool out_open = true, err_open = true;
  char buffer[65536];
  while ((out_open || err_open) && absl::Now() < deadline) {
    pollfd fds[3] = {{out_open ? out[0] : -1, POLLIN, 0},
                     {err_open ? err[0] : -1, POLLIN, 0},
                     {in_fd, POLLOUT, 0}};
    poll(fds, 3, 50);
    if (fds[0].revents != 0) {
      const ssize_t n = read(out[0], buffer, sizeof(buffer));
      if (n > 0) result.out.append(buffer, n);
      if (n == 0 || (n < 0 && errno != EAGAIN)) out_open = false;
    }
    if (fds[1].revents != 0) {
      const ssize_t n = read(err[0], buffer, sizeof(buffer));
      if (n > 0) result.err.append(buffer, n);
      if (n == 0 || (n < 0 && errno != EAGAIN)) err_open = false;
    }
    if (in_fd >= 0 && fds[2].revents != 0) {
      const ssize_t n = write(in_fd, input.data() + written, input.size() - written);
      if (n > 0) written += n;
      if ((n < 0 && errno != EAGAIN) || written == input.size()) {
        close(in_fd);
        in_fd = -1;
      }
    }
  }
  if (in_fd >= 0) close(in_fd);
  close(out[0]);
  close(err[0]);
  result.exit_code =
      Reap(pid, std::max(deadline - absl::Now(), absl::Seconds(1)), &result.timed_out);
  if (out_open || err_open) result.timed_out = true;
  return result;
}

ProcessResult RunCli(const Orientd& server, const std::string& command,
                     const std::vector<std::string>& flags, const std::string& input,
                     absl::Duration timeout) {
  std::vector<std::string> argv = {kOrientCliPath, command, "--server=" + server.address()};
  argv.insert(argv.end(), flags.begin(), flags.end());
  ProcessResult r = RunProcess(argv, input, timeout);
  if (r.timed_out) ADD_FAILURE() << "timed out: " << absl::StrJoin(argv, " ");
  return r;
}

absl::StatusOr<std::unique_ptr<Orientd>> Orientd::Start(const std::vector<std::string>& flags,
                                                        absl::Duration timeout) {
  // Two workers and a short grace: the machine has two cores, and a test never leaves a
  // stream open at the end.
  std::vector<std::string> argv = {kOrientdPath, "--listen=127.0.0.1:0", "--worker_threads=2",
                                   "--shutdown_grace=2s"};
  argv.insert(argv.end(), flags.begin(), flags.end());
  int out[2];
  if (pipe(out) != 0) return absl::InternalError("pipe failed");
  // The server's logs go to the test's stderr, for a failing test's output.
  const pid_t pid = Spawn(argv, -1, out[1], STDERR_FILENO);
  close(out[1]);
  SetNonBlocking(out[0]);
  const absl::Time deadline = absl::Now() + timeout;
  // With --metrics_listen, a second line gives the metrics address.
  bool metrics = false;
  for (const std::string& f : flags) {
    if (absl::StartsWith(f, "--metrics_listen=") && f != "--metrics_listen=") metrics = true;
  }
  std::string text;
  char buffer[256];
  while (absl::Now() < deadline) {
    pollfd fd = {out[0], POLLIN, 0};
    poll(&fd, 1, 50);
    const ssize_t n = read(out[0], buffer, sizeof(buffer));
    if (n > 0) text.append(buffer, n);
    std::vector<absl::string_view> lines = absl::StrSplit(text, '\n');
    // Complete lines only: the last piece is what follows the last newline.
    lines.pop_back();
    if (lines.size() >= (metrics ? 2u : 1u)) {
      absl::string_view line = lines[0];
      absl::string_view metrics_line = metrics ? lines[1] : "";
      if (absl::ConsumePrefix(&line, "orientd listening on ") &&
          (!metrics || absl::ConsumePrefix(&metrics_line, "orientd metrics on "))) {
        close(out[0]);  // orientd prints nothing more on stdout
        auto server = std::unique_ptr<Orientd>(new Orientd(pid, std::string(line)));
        server->metrics_address_ = std::string(metrics_line);
        return server;
      }
      break;
    }
    if (n == 0) break;  // exited
  }
  close(out[0]);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return absl::UnavailableError(
      absl::StrCat("orientd (", kOrientdPath, ") did not print its address; stdout: '", text, "'"));
}

void Orientd::Terminate() {
  if (stopped_ || terminated_) return;
  terminated_ = true;
  kill(pid_, SIGTERM);  // a second one would force orientd to exit at once
}

int Orientd::Stop(absl::Duration timeout) {
  if (stopped_) return exit_code_;
  Terminate();
  stopped_ = true;
  exit_code_ = Reap(pid_, timeout, nullptr);  // killed at the deadline: -1
  return exit_code_;
}

Orientd::~Orientd() {
  if (stopped_) return;
  Terminate();
  if (Reap(pid_, absl::Seconds(15), nullptr) < 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

Orientd* SharedOrientdTest::server_ = nullptr;

void SharedOrientdTest::SetUpTestSuite() {
  absl::StatusOr<std::unique_ptr<Orientd>> server = Orientd::Start();
  ASSERT_TRUE(server.ok()) << server.status();
  server_ = server->release();
}

void SharedOrientdTest::TearDownTestSuite() {
  delete server_;
  server_ = nullptr;
}

}  // namespace orient::client_testing

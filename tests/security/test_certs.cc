#include "tests/security/test_certs.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "tests/client/subprocess.h"

#ifndef ORIENT_MAKE_TEST_CERTS
#error "ORIENT_MAKE_TEST_CERTS must name tests/security/make_test_certs.sh"
#endif

namespace orient::security_testing {
namespace {

std::string* g_dir_to_remove = nullptr;

void RemoveDir() {
  if (g_dir_to_remove == nullptr) return;
  client_testing::RunProcess({"/bin/rm", "-rf", *g_dir_to_remove}, "", absl::Seconds(20));
}

}  // namespace

const TestCerts& TestCerts::Get() {
  static const TestCerts* const certs = [] {
    auto* c = new TestCerts();
    const char* tmp = std::getenv("TMPDIR");
    std::string templ = absl::StrCat(tmp != nullptr && *tmp ? tmp : "/tmp", "/orient-certs-XXXXXX");
    if (mkdtemp(templ.data()) == nullptr) {
      c->error_ = absl::StrCat("mkdtemp(", templ, ") failed");
      c->dir_ = "/nonexistent-orient-certs";
      return c;
    }
    c->dir_ = templ;
    g_dir_to_remove = new std::string(templ);
    std::atexit(RemoveDir);
    client_testing::ProcessResult r = client_testing::RunProcess(
        {"/bin/bash", ORIENT_MAKE_TEST_CERTS, c->dir_}, "", absl::Seconds(60));
    if (r.exit_code != 0) {
      c->error_ = absl::StrCat("make_test_certs.sh exited ", r.exit_code, ": ", r.err);
    }
    return c;
  }();
  return *certs;
}

std::string TestCerts::Read(const std::string& name) const {
  std::ifstream in(Path(name), std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string TestCerts::Write(const std::string& name, const std::string& text) const {
  const std::string path = Path(name);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  chmod(path.c_str(), 0600);
  return path;
}

std::vector<std::string> TestCerts::TlsFlags() const {
  return {"--tls_cert=" + Path("server.crt"), "--tls_key=" + Path("server.key")};
}

std::vector<std::string> TestCerts::MutualTlsFlags() const {
  std::vector<std::string> flags = TlsFlags();
  flags.push_back("--tls_client_ca=" + Path("ca.crt"));
  return flags;
}

std::shared_ptr<grpc::ChannelCredentials> TestCerts::Credentials(const std::string& ca,
                                                                 const std::string& client) const {
  grpc::SslCredentialsOptions options;
  options.pem_root_certs = Read(ca);
  if (!client.empty()) {
    options.pem_cert_chain = Read(client + ".crt");
    options.pem_private_key = Read(client + ".key");
  }
  return grpc::SslCredentials(options);
}

StartupRun RunOrientdStartup(const std::vector<std::string>& flags, absl::Duration timeout,
                             const std::function<void(const std::string&)>& while_listening) {
  StartupRun run;
  std::vector<std::string> args = {client_testing::kOrientdPath, "--worker_threads=1"};
  args.insert(args.end(), flags.begin(), flags.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0) {
    run.err = "pipe2 failed";
    return run;
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(out[1]);
  close(err[1]);
  const absl::Time deadline = absl::Now() + timeout;
  std::string stdout_text;
  bool out_open = true, err_open = true, signalled = false;
  char buffer[4096];
  while ((out_open || err_open) && absl::Now() < deadline) {
    pollfd fds[2] = {{out_open ? out[0] : -1, POLLIN, 0}, {err_open ? err[0] : -1, POLLIN, 0}};
    if (poll(fds, 2, 50) < 0 && errno != EINTR) break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].revents == 0) continue;
      const ssize_t n = read(i == 0 ? out[0] : err[0], buffer, sizeof(buffer));
      if (n > 0) (i == 0 ? stdout_text : run.err).append(buffer, static_cast<size_t>(n));
      if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) {
        (i == 0 ? out_open : err_open) = false;
      }
    }
    const size_t newline = stdout_text.find('\n');
    if (!signalled && newline != std::string::npos) {
      constexpr absl::string_view kPrefix = "orientd listening on ";
      run.listened = absl::StartsWith(stdout_text, kPrefix);
      if (run.listened) run.address = stdout_text.substr(kPrefix.size(), newline - kPrefix.size());
      // stderr is a pipe read only by this loop: the calls must not log more than its buffer
      // (64 KiB) holds, which a few refused calls never do.
      if (run.listened && while_listening) while_listening(run.address);
      // orientd blocks SIGTERM until its sigwait, which follows every start-up log line, so
      // stopping it now loses none of them.
      kill(pid, SIGTERM);
      signalled = true;
    }
  }
  if (out_open || err_open) kill(pid, SIGKILL);
  close(out[0]);
  close(err[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

}  // namespace orient::security_testing

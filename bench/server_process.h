// A server process for the benchmark tools (orient_load, orient_soak): orientd or orient_echo
// started on a loopback port of its own choosing, logs to /dev/null, stopped with SIGTERM.
//
//   ServerProcess orient("build/bin/orientd", {"--tune_malloc=true"});
//   if (orient.address().empty()) ...   // it did not start
//
// The server's first stdout line is "NAME listening on 127.0.0.1:PORT".
#ifndef ORIENT_BENCH_SERVER_PROCESS_H_
#define ORIENT_BENCH_SERVER_PROCESS_H_

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace orient::bench {

class ServerProcess {
 public:
  ServerProcess(const std::string& path, const std::vector<std::string>& extra_flags) {
    // argv is built before fork: after it, the child makes only exec-safe calls.
    std::vector<std::string> args = {path, "--listen=127.0.0.1:0"};
    args.insert(args.end(), extra_flags.begin(), extra_flags.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    if (pipe(fds) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the tool
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      close(fds[1]);
      const int null = open("/dev/null", O_WRONLY);  // the servers' logs are not the results
      if (null >= 0) dup2(null, STDERR_FILENO);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(fds[1]);
    std::string line;
    char c;
    while (read(fds[0], &c, 1) == 1 && c != '\n') line.push_back(c);
    close(fds[0]);
    const size_t at = line.rfind(' ');
    if (at != std::string::npos) address_ = line.substr(at + 1);
  }
  ~ServerProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  const std::string& address() const { return address_; }  // empty if it did not start
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::string address_;
};

}  // namespace orient::bench

#endif  // ORIENT_BENCH_SERVER_PROCESS_H_

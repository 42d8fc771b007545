#include "tests/server/orientd_process.h"

#include <fcntl.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/support/byte_buffer.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "absl/synchronization/notification.h"
#include "absl/time/clock.h"

#ifndef ORIENTD_PATH
#error "ORIENTD_PATH must name the orientd binary (set by tests/server/CMakeLists.txt)"
#endif

namespace orient::server_testing {
namespace {

constexpr char kListeningPrefix[] = "orientd listening on ";

// Reads one line from `fd` before `deadline`.
absl::StatusOr<std::string> ReadLine(int fd, absl::Time deadline) {
  std::string line;
  for (;;) {
    const absl::Duration left = deadline - absl::Now();
    if (left <= absl::ZeroDuration()) {
      return absl::DeadlineExceededError(
          absl::StrCat("orientd printed no full line in time; got '", line, "'"));
    }
    pollfd p = {fd, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(absl::ToInt64Milliseconds(left)) + 1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    char c;
    const ssize_t n = read(fd, &c, 1);
    if (n == 0) {
      return absl::UnavailableError(
          absl::StrCat("orientd closed stdout (exited?) after '", line, "'"));
    }
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      return absl::InternalError(absl::StrCat("read: ", std::strerror(errno)));
    }
    if (c == '\n') return line;
    line.push_back(c);
  }
}

grpc::ByteBuffer ToByteBuffer(const std::string& bytes) {
  grpc::Slice slice(bytes);
  return grpc::ByteBuffer(&slice, 1);
}

std::string FromByteBuffer(const grpc::ByteBuffer& buffer) {
  std::vector<grpc::Slice> slices;
  std::string out;
  if (!buffer.Dump(&slices).ok()) return out;
  for (const grpc::Slice& s : slices) {
    out.append(reinterpret_cast<const char*>(s.begin()), s.size());
  }
  return out;
}

// A minimal protobuf wire reader: enough for the two health and reflection messages.
struct WireField {
  int number = 0;
  int wire_type = 0;
  uint64_t varint = 0;
  absl::string_view bytes;
};

bool ReadVarint(absl::string_view* in, uint64_t* out) {
  *out = 0;
  for (int shift = 0; shift < 64 && !in->empty(); shift += 7) {
    const uint8_t b = static_cast<uint8_t>(in->front());
    in->remove_prefix(1);
    *out |= static_cast<uint64_t>(b & 0x7f) << shift;
    if ((b & 0x80) == 0) return true;
  }
  return false;
}

bool ReadField(absl::string_view* in, WireField* f) {
  uint64_t tag;
  if (!ReadVarint(in, &tag)) return false;
  f->number = static_cast<int>(tag >> 3);
  f->wire_type = static_cast<int>(tag & 7);
  switch (f->wire_type) {
    case 0:
      return ReadVarint(in, &f->varint);
    case 2: {
      uint64_t len;
      if (!ReadVarint(in, &len) || len > in->size()) return false;
      f->bytes = in->substr(0, len);
      in->remove_prefix(len);
      return true;
    }
    case 1:
      if (in->size() < 8) return false;
      in->remove_prefix(8);
      return true;
    case 5:
      if (in->size() < 4) return false;
      in->remove_prefix(4);
      return true;
    default:
      return false;
  }
}

// A length-delimited field: tag, length, bytes (lengths below 128 only).
std::string StringField(int number, const std::string& value) {
  std::string out;
  out.push_back(static_cast<char>((number << 3) | 2));
  out.push_back(static_cast<char>(value.size()));
  out += value;
  return out;
}

}  // namespace

absl::StatusOr<std::unique_ptr<OrientdProcess>> OrientdProcess::Start(
    const std::vector<std::string>& extra_flags, absl::Duration timeout,
    const std::string& stderr_path, std::shared_ptr<grpc::ChannelCredentials> credentials) {
  // Everything the child needs is built before fork: after it, only exec-safe calls.
  std::vector<std::string> args = {ORIENTD_PATH, "--listen=127.0.0.1:0"};
  args.insert(args.end(), extra_flags.begin(), extra_flags.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    return absl::InternalError(absl::StrCat("pipe2: ", std::strerror(errno)));
  }
  int log_fd = -1;
  if (!stderr_path.empty()) {
    log_fd = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0) {
      return absl::InternalError(absl::StrCat("open ", stderr_path, ": ", std::strerror(errno)));
    }
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return absl::InternalError(absl::StrCat("fork: ", std::strerror(errno)));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the test
    if (getppid() != parent) _exit(127);
    dup2(fds[1], STDOUT_FILENO);  // dup2 clears O_CLOEXEC on the copy
    if (log_fd >= 0) dup2(log_fd, STDERR_FILENO);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(fds[1]);
  if (log_fd >= 0) close(log_fd);
  std::unique_ptr<OrientdProcess> process(new OrientdProcess(pid, fds[0]));
  process->credentials_ = std::move(credentials);

  const absl::Time deadline = absl::Now() + timeout;
  absl::StatusOr<std::string> line = ReadLine(process->stdout_fd_, deadline);
  if (!line.ok()) return line.status();
  absl::string_view address = *line;
  if (!absl::ConsumePrefix(&address, kListeningPrefix)) {
    return absl::InternalError(absl::StrCat("unexpected first line from orientd: '", *line, "'"));
  }
  process->address_ = std::string(address);

  std::shared_ptr<grpc::Channel> channel = process->NewChannel();
  for (;;) {
    absl::StatusOr<int> health = CheckHealth(channel.get(), "", absl::Seconds(2));
    if (health.ok() && *health == 1) break;
    if (absl::Now() > deadline) {
      return absl::DeadlineExceededError(absl::StrCat(
          "orientd at ", process->address_, " not SERVING in time: ",
          health.ok() ? absl::StrCat("status ", *health) : health.status().ToString()));
    }
    absl::SleepFor(absl::Milliseconds(50));
  }
  return process;
}

OrientdProcess::~OrientdProcess() {
  if (!exited_) {
    kill(pid_, SIGKILL);
    int status;
    waitpid(pid_, &status, 0);
  }
  close(stdout_fd_);
}

std::shared_ptr<grpc::Channel> OrientdProcess::NewChannel() const {
  return NewChannel(credentials_ != nullptr ? credentials_ : grpc::InsecureChannelCredentials());
}

std::shared_ptr<grpc::Channel> OrientdProcess::NewChannel(
    std::shared_ptr<grpc::ChannelCredentials> credentials) const {
  grpc::ChannelArguments args;
  // A distinct channel really opens its own connection (no subchannel sharing).
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  args.SetMaxReceiveMessageSize(64 << 20);
  args.SetMaxSendMessageSize(64 << 20);
  return grpc::CreateCustomChannel(address_, std::move(credentials), args);
}

void OrientdProcess::Signal(int signal) const { kill(pid_, signal); }

absl::StatusOr<int> OrientdProcess::WaitForExit(absl::Duration timeout) {
  const absl::Time deadline = absl::Now() + timeout;
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exited_ = true;
      if (WIFEXITED(status)) return WEXITSTATUS(status);
      return absl::InternalError(absl::StrCat("orientd was killed by signal ",
                                              WIFSIGNALED(status) ? WTERMSIG(status) : -1));
    }
    if (r < 0 && errno != EINTR) {
      return absl::InternalError(absl::StrCat("waitpid: ", std::strerror(errno)));
    }
    if (absl::Now() > deadline) {
      return absl::DeadlineExceededError("orientd still running");
    }
    absl::SleepFor(absl::Milliseconds(20));
  }
}

absl::StatusOr<int> OrientdProcess::Stop(absl::Duration timeout) {
  Signal(SIGTERM);
  return WaitForExit(timeout);
}

absl::StatusOr<int> CheckHealth(grpc::Channel* channel, const std::string& service,
                                absl::Duration timeout) {
  grpc::GenericStub stub(std::shared_ptr<grpc::ChannelInterface>(
      std::shared_ptr<grpc::ChannelInterface>(), channel));  // non-owning
  grpc::ClientContext context;
  context.set_deadline(absl::ToChronoTime(absl::Now() + timeout));
  // HealthCheckRequest { string service = 1; }
  const grpc::ByteBuffer request =
      ToByteBuffer(service.empty() ? std::string() : StringField(1, service));
  grpc::ByteBuffer response;
  grpc::Status status;
  absl::Notification done;
  stub.UnaryCall(&context, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &request, &response,
                 [&](grpc::Status s) {
                   status = std::move(s);
                   done.Notify();
                 });
  done.WaitForNotification();
  if (!status.ok()) {
    return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
  }
  // HealthCheckResponse { ServingStatus status = 1; }
  absl::string_view in;
  const std::string bytes = FromByteBuffer(response);
  in = bytes;
  int result = 0;
  WireField f;
  while (!in.empty() && ReadField(&in, &f)) {
    if (f.number == 1 && f.wire_type == 0) result = static_cast<int>(f.varint);
  }
  return result;
}

absl::StatusOr<std::vector<std::string>> ListServicesByReflection(grpc::Channel* channel,
                                                                  absl::Duration timeout) {
  grpc::GenericStub stub(
      std::shared_ptr<grpc::ChannelInterface>(std::shared_ptr<grpc::ChannelInterface>(), channel));
  grpc::ClientContext context;
  context.set_deadline(absl::ToChronoTime(absl::Now() + timeout));
  grpc::CompletionQueue cq;
  auto call = stub.PrepareCall(
      &context, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
  if (call == nullptr) return absl::InternalError("cannot prepare the reflection call");
  void* tag;
  bool ok;
  auto step = [&](intptr_t expected) {
    return cq.Next(&tag, &ok) && reinterpret_cast<intptr_t>(tag) == expected && ok;
  };
  call->StartCall(reinterpret_cast<void*>(1));
  if (!step(1)) return absl::UnavailableError("reflection: call did not start");
  // ServerReflectionRequest { string list_services = 7; }
  call->Write(ToByteBuffer(StringField(7, "*")), reinterpret_cast<void*>(2));
  if (!step(2)) return absl::UnavailableError("reflection: write failed");
  grpc::ByteBuffer response;
  call->Read(&response, reinterpret_cast<void*>(3));
  const bool read_ok = step(3);
  call->WritesDone(reinterpret_cast<void*>(4));
  step(4);
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(5));
  cq.Next(&tag, &ok);
  cq.Shutdown();
  while (cq.Next(&tag, &ok)) {
  }
  if (!read_ok) {
    return absl::UnavailableError(
        absl::StrCat("reflection: no response: ", status.error_message()));
  }
  // ServerReflectionResponse { ListServiceResponse list_services_response = 6; }
  // ListServiceResponse { repeated ServiceResponse service = 1; } ServiceResponse { name = 1; }
  std::vector<std::string> names;
  const std::string bytes = FromByteBuffer(response);
  absl::string_view in = bytes;
  WireField f;
  while (!in.empty() && ReadField(&in, &f)) {
    if (f.number != 6 || f.wire_type != 2) continue;
    absl::string_view list = f.bytes;
    WireField s;
    while (!list.empty() && ReadField(&list, &s)) {
      if (s.number != 1 || s.wire_type != 2) continue;
      absl::string_view service = s.bytes;
      WireField n;
      while (!service.empty() && ReadField(&service, &n)) {
        if (n.number == 1 && n.wire_type == 2) names.emplace_back(n.bytes);
      }
    }
  }
  return names;
}

}  // namespace orient::server_testing

// orientd: the Orient gRPC server. Flags, health, reflection, the ServerBuilder chain and
// signal handling; everything else is in orient_server_lib.
//
//   build/bin/orientd --listen=127.0.0.1:50051
//   orientd listening on 127.0.0.1:50051        (stdout; logs go to stderr)
//   orientd metrics on 127.0.0.1:9464           (the next line, with --metrics_listen)
//
// Security (--tls_cert, --tls_key, --tls_client_ca, --auth_token_file) is orient/server/security.h;
// all of it is off by default, and plaintext off loopback logs a loud warning.
//
// Under systemd (Type=notify, deploy/systemd/orientd.service) it sends READY=1 once it serves
// and STOPPING=1 on the signal (orient/server/systemd_notify.h).
//
// SIGINT / SIGTERM: graceful shutdown. Health turns NOT_SERVING; for --shutdown_delay new
// calls are still accepted (clients watching health move away meanwhile), then no new call is
// accepted; open streams go on being answered until their clients close them or
// --shutdown_grace passes; then each remaining stream answers what it has read and ends with
// UNAVAILABLE, and orientd exits 0. A second signal exits at once (status 1).
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "orient/base/status_macros.h"
#include "orient/server/health_service.h"
#include "orient/server/limits.h"
#include "orient/server/limits_flags.h"
#include "orient/server/log.h"
#include "orient/server/malloc_tuning.h"
#include "orient/server/metrics.h"
#include "orient/server/orient_service.h"
#include "orient/server/security.h"
#include "orient/server/service_options.h"
#include "orient/server/systemd_notify.h"

ABSL_FLAG(std::string, listen, "127.0.0.1:50051",
          "Address to listen on, HOST:PORT. Loopback by default; 0.0.0.0:PORT to serve the "
          "network. Port 0 picks a free port; the chosen address is printed on stdout.");
ABSL_FLAG(int, max_batch, orient::server::ServiceOptions().max_batch,
          "Most samples one request may hold.");
ABSL_FLAG(int64_t, max_message_bytes, orient::server::ServiceOptions().max_message_bytes,
          "Largest message received or sent, in bytes.");
ABSL_FLAG(int, worker_threads, 0, "Threads converting batches; 0 means one per CPU.");
ABSL_FLAG(int, inline_samples, orient::server::ServiceOptions().inline_samples,
          "Batches of at most this many samples are converted on the gRPC thread that received "
          "them (cheaper than a hand-off); larger ones on the worker threads. 0: always the "
          "workers.");
ABSL_FLAG(bool, tune_malloc, true,
          "Keep large message buffers in the heap for reuse (glibc mmap and trim thresholds "
          "fixed; see orient/server/malloc_tuning.h). false keeps glibc's defaults.");
ABSL_FLAG(std::string, metrics_listen, "",
          "Serve Prometheus metrics over HTTP at http://IPV4:PORT/metrics, e.g. 127.0.0.1:9464 "
          "(0.0.0.0:9464 in a container). Empty: off. Port 0 picks a free port; the chosen "
          "address is printed on stdout after the gRPC one.");
ABSL_FLAG(absl::Duration, shutdown_delay, absl::ZeroDuration(),
          "On SIGINT/SIGTERM, how long new calls are still accepted after health turns "
          "NOT_SERVING, so that clients balancing with health checks (orient --lb=round_robin) "
          "stop picking this server before it refuses calls. Part of --shutdown_grace.");
ABSL_FLAG(absl::Duration, shutdown_grace, absl::Seconds(10),
          "On SIGINT/SIGTERM, how long open streams are still served before they are ended "
          "with UNAVAILABLE.");
// Security (orient/server/security.h, docs/reliability.md "Security").
ABSL_FLAG(std::string, tls_cert, "",
          "PEM certificate chain: serve TLS only (with --tls_key). Empty: plaintext, which "
          "logs a warning unless --listen is loopback.");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls_cert.");
ABSL_FLAG(std::string, tls_client_ca, "",
          "PEM CA certificate(s): mutual TLS; every client must present a certificate signed "
          "by one of them (needs --tls_cert).");
ABSL_FLAG(std::string, auth_token_file, "",
          "File of accepted bearer tokens, one a line ('#' comments): orient.v1 calls without "
          "'authorization: Bearer TOKEN' get UNAUTHENTICATED; health needs none.");

namespace {

using orient::server::LogEvent;
using orient::server::LogLevel;

// Every start-up setting, read from the flags and checked.
struct OrientdConfig {
  orient::server::ServiceOptions options;  // with the stream limits
  orient::server::ServerLimits limits;
  orient::server::SecurityFlags security_flags;
  orient::server::ServerSecurity security;  // the files of security_flags, read
  std::string listen;
  std::string metrics_listen;  // empty: off
  absl::Duration shutdown_delay;
  absl::Duration shutdown_grace;
  int worker_threads = 1;  // resolved: 0 became one per CPU
};

// The running servers. Members are destroyed in reverse order: the watch and the metrics
// server stop before the gRPC server goes (the service, owned by main, outlives them all).
struct Serving {
  std::unique_ptr<grpc::Server> server;
  std::unique_ptr<orient::server::MetricsServer> metrics;  // null without --metrics_listen
  std::unique_ptr<orient::server::ListenerWatch> watch;    // null when the watch is off
  std::string address;                                     // --listen with the port bound
};

// Blocks the shutdown signals before any thread exists: every thread inherits the mask, and
// only sigwait receives them, as a plain call (no async-signal handler).
sigset_t BlockShutdownSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

const char* SignalName(int sig) { return sig == SIGINT ? "SIGINT" : "SIGTERM"; }

// Prints "orientd: MESSAGE" on stderr and returns `exit_status`.
int Refuse(const absl::Status& status, int exit_status) {
  std::fprintf(stderr, "orientd: %s\n", std::string(status.message()).c_str());
  return exit_status;
}

// Parses the flags (Abseil itself exits on an unknown flag or a bad value). orientd takes no
// positional argument: one is a mistake, such as "--tune_malloc false" for --tune_malloc=false.
absl::Status ParseFlags(int argc, char** argv) {
  absl::SetProgramUsageMessage("The Orient orientation-conversion gRPC server.");
  const std::vector<char*> positional = absl::ParseCommandLine(argc, argv);
  if (positional.size() > 1) {  // positional[0] is the program
    return absl::InvalidArgumentError(
        absl::StrCat("unexpected argument '", positional[1],
                     "': orientd takes only flags, each as --name=value (--help lists them)"));
  }
  return absl::OkStatus();
}

// Process-wide settings, before any server thread exists.
void TuneProcess() {
  // Debian's Abseil checks every Mutex acquisition for lock-order cycles (a debug aid: a
  // graph lookup per Lock, seen in profiles of the stream path). Our locks are never nested.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  if (absl::GetFlag(FLAGS_tune_malloc) && !orient::server::TuneMallocForMessages()) {
    LogEvent("malloc_tuning_refused", LogLevel::kWarning)
        .Add("note", "glibc refused the settings; its defaults stay")
        .Log();
  }
}

// Reads and checks every flag of the server, and reads the security files. An error
// (kInvalidArgument, or the security file's code) names the flag; orientd then exits 2.
absl::StatusOr<OrientdConfig> ConfigFromFlags() {
  OrientdConfig c;
  c.options.max_batch = absl::GetFlag(FLAGS_max_batch);
  c.options.max_message_bytes = absl::GetFlag(FLAGS_max_message_bytes);
  c.options.inline_samples = absl::GetFlag(FLAGS_inline_samples);
  if (c.options.inline_samples < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--inline_samples=", c.options.inline_samples, " must be 0 or more"));
  }
  if (c.options.max_batch < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max_batch=", c.options.max_batch, " must be at least 1"));
  }
  if (c.options.max_message_bytes < 1024 || c.options.max_message_bytes > INT_MAX) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--max_message_bytes=", c.options.max_message_bytes, " must be in [1024, ", INT_MAX, "]"));
  }
  c.worker_threads = absl::GetFlag(FLAGS_worker_threads);
  if (c.worker_threads < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--worker_threads=", c.worker_threads, " must be 0 (one per CPU) or more"));
  }
  if (c.worker_threads == 0) c.worker_threads = std::max(1u, std::thread::hardware_concurrency());
  c.limits = orient::server::LimitsFromFlags();
  ORIENT_RETURN_IF_ERROR(orient::server::AddStreamLimitsFromFlags(&c.options));
  ORIENT_RETURN_IF_ERROR(orient::server::ValidateLimits(c.limits));
  c.security_flags.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  c.security_flags.tls_key = absl::GetFlag(FLAGS_tls_key);
  c.security_flags.tls_client_ca = absl::GetFlag(FLAGS_tls_client_ca);
  c.security_flags.auth_token_file = absl::GetFlag(FLAGS_auth_token_file);
  ORIENT_ASSIGN_OR_RETURN(c.security, orient::server::LoadServerSecurity(c.security_flags));
  c.shutdown_grace = absl::GetFlag(FLAGS_shutdown_grace);
  if (c.shutdown_grace < absl::ZeroDuration()) {
    return absl::InvalidArgumentError("--shutdown_grace must not be negative");
  }
  c.shutdown_delay = absl::GetFlag(FLAGS_shutdown_delay);
  if (c.shutdown_delay < absl::ZeroDuration() || c.shutdown_delay > c.shutdown_grace) {
    return absl::InvalidArgumentError("--shutdown_delay must be in [0, --shutdown_grace]");
  }
  c.listen = absl::GetFlag(FLAGS_listen);
  c.metrics_listen = absl::GetFlag(FLAGS_metrics_listen);
  return c;
}

// Logs flags that are valid alone but work badly together.
void LogConfigWarnings(const OrientdConfig& config) {
  // The largest result: a full batch of matrices (9 doubles a sample) and a gimbal flag.
  if (static_cast<int64_t>(config.options.max_batch) * (9 * 8 + 1) >
      config.options.max_message_bytes) {
    LogEvent("config_warning", LogLevel::kWarning)
        .Add("msg",
             "a full batch of matrices would exceed --max_message_bytes; such batches "
             "get RESOURCE_EXHAUSTED")
        .Add("max_batch", config.options.max_batch)
        .Add("max_message_bytes", config.options.max_message_bytes)
        .Log();
  }
}

// "HOST:PORT" with the port replaced by the one actually bound (for --listen=HOST:0).
std::string BoundAddress(const std::string& listen, int port) {
  const std::string::size_type colon = listen.rfind(':');
  const std::string host = colon == std::string::npos ? listen : listen.substr(0, colon);
  return absl::StrCat(host, ":", port);
}

// Builds and starts the gRPC server with health (SERVING) and reflection, then the metrics
// server and the listener watch. Errors: kInvalidArgument for a malformed --metrics_listen
// (exit 2); otherwise a port, gRPC's or the metrics', that cannot be bound (exit 1).
absl::StatusOr<Serving> StartServing(const OrientdConfig& config,
                                     orient::server::OrientService* service,
                                     orient::server::HealthService* health) {
  // Our health service, not gRPC's built-in one: reflection can describe only ours.
  grpc::EnableDefaultHealthCheckService(false);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  LogEvent("open_files")
      .Add("result", orient::server::RaiseOpenFileLimit(config.limits.open_files))
      .Log();
  int port = 0;
  grpc::ServerBuilder builder;
  orient::server::ApplyLimits(config.limits, &builder);
  builder.AddListeningPort(config.listen, config.security.credentials, &port)
      .SetMaxReceiveMessageSize(static_cast<int>(config.options.max_message_bytes))
      .SetMaxSendMessageSize(static_cast<int>(config.options.max_message_bytes))
      .RegisterService(service)
      .RegisterService(health);
  Serving serving;
  serving.server = builder.BuildAndStart();
  if (serving.server == nullptr || port == 0) {
    return absl::UnavailableError(absl::StrCat(
        "cannot listen on ", config.listen,
        config.security.tls ? " (or gRPC refused --tls_cert/--tls_key: see its log above)" : ""));
  }
  health->SetAllServing(true);

  if (!config.metrics_listen.empty()) {
    absl::StatusOr<std::unique_ptr<orient::server::MetricsServer>> metrics =
        orient::server::MetricsServer::Start(config.metrics_listen, service->metrics());
    if (!metrics.ok()) {
      serving.server->Shutdown();
      return metrics.status();
    }
    serving.metrics = *std::move(metrics);
  }
  serving.address = BoundAddress(config.listen, port);
  serving.watch = orient::server::ListenerWatchFromFlags(
      config.listen.substr(0, config.listen.rfind(':')), port);
  if (serving.watch != nullptr) serving.watch->Start();
  return serving;
}

// Prints the bound addresses on stdout (what tests and scripts wait for), then logs
// event=serving with the values in force and the security line.
void AnnounceServing(const OrientdConfig& config, const Serving& serving) {
  std::printf("orientd listening on %s\n", serving.address.c_str());
  if (serving.metrics != nullptr) {
    std::printf("orientd metrics on %s\n", serving.metrics->address().c_str());
  }
  std::fflush(stdout);
  LogEvent("serving")
      .Add("address", serving.address)
      .Add("metrics", serving.metrics != nullptr ? serving.metrics->address() : "off")
      .Add("max_batch", config.options.max_batch)
      .Add("max_message_bytes", config.options.max_message_bytes)
      .Add("worker_threads", config.worker_threads)
      .AddSeconds("shutdown_grace_s", config.shutdown_grace)
      .Add("max_streams", config.options.max_streams)
      .Add("max_detect_samples", config.options.max_detect_samples)
      .AddSeconds("stream_idle_timeout_s", config.options.stream_idle_timeout)
      .Add("limits", orient::server::LimitsText(config.limits))
      .Log();
  orient::server::LogSecurity(serving.address, config.security_flags, config.security);
}

// Tells systemd `state` when orientd runs as a unit of Type=notify (deploy/systemd); logs why
// it could not. orientd goes on either way: systemd then fails the start on its timeout.
void TellSystemd(absl::string_view state) {
  absl::StatusOr<bool> sent = orient::server::NotifySystemd(state);
  if (!sent.ok()) {
    LogEvent("systemd_notify_failed", LogLevel::kWarning)
        .Add("state", state)
        .Add("msg", sent.status().message())
        .Log();
  }
}

// Waits for SIGINT or SIGTERM (blocked in every thread) and returns it.
int WaitForSignal(const sigset_t& signals) {
  int sig = 0;
  sigwait(&signals, &sig);
  return sig;
}

// From now on a second signal exits at once, with status 1.
void ExitOnSecondSignal(const sigset_t& signals) {
  std::thread([signals] {
    LogEvent("shutdown_forced", LogLevel::kWarning)
        .Add("signal", SignalName(WaitForSignal(signals)))
        .Log();
    std::_Exit(1);
  }).detach();
}

// The graceful shutdown after `sig`, step by step as the top of this file tells it.
void ShutDown(const OrientdConfig& config, int sig, const sigset_t& signals,
              orient::server::OrientService* service, orient::server::HealthService* health,
              Serving* serving) {
  const absl::Time grace_end = absl::Now() + config.shutdown_grace;
  LogEvent("shutdown_start")
      .Add("signal", SignalName(sig))
      .Add("open_streams", service->open_streams())
      .AddSeconds("delay_s", config.shutdown_delay)
      .AddSeconds("grace_s", config.shutdown_grace)
      .Log();
  TellSystemd("STOPPING=1\nSTATUS=shutting down");
  ExitOnSecondSignal(signals);

  if (serving->watch != nullptr) serving->watch->Stop();  // Shutdown closes the listener on purpose
  health->SetAllServing(false);
  // Health watchers (clients' round_robin) learn NOT_SERVING and stop picking this server;
  // calls that still arrive meanwhile are served, not refused.
  absl::SleepFor(config.shutdown_delay);
  // Health watches end now, or they would hold Shutdown below until its hard deadline.
  health->Shutdown();
  // Stops accepting calls and waits for those in flight; past the hard deadline it cancels
  // them (a backstop: the streams are ended cleanly below before that).
  grpc::Server* server = serving->server.get();
  std::thread shutdown(
      [server, grace_end] { server->Shutdown(absl::ToChronoTime(grace_end + absl::Seconds(5))); });
  if (!service->WaitForStreams(grace_end)) {
    const int n = service->StopStreams(absl::StatusCode::kUnavailable,
                                       "orientd is shutting down; every request read was "
                                       "answered; reconnect to continue");
    LogEvent("grace_over", LogLevel::kWarning)
        .Add("streams_ended", n)
        .Add("status", "UNAVAILABLE")
        .Log();
  }
  shutdown.join();
  server->Wait();
  LogEvent("stopped").Log();
}

}  // namespace

int main(int argc, char** argv) {
  const sigset_t signals = BlockShutdownSignals();
  if (absl::Status parsed = ParseFlags(argc, argv); !parsed.ok()) return Refuse(parsed, 2);
  TuneProcess();
  absl::StatusOr<OrientdConfig> config = ConfigFromFlags();
  if (!config.ok()) return Refuse(config.status(), 2);
  LogConfigWarnings(*config);

  orient::server::OrientService service(config->options, config->worker_threads);
  service.RequireTokens(config->security.tokens);
  orient::server::HealthService health({"", orient::v1::OrientService::service_full_name()});
  absl::StatusOr<Serving> serving = StartServing(*config, &service, &health);
  if (!serving.ok()) {
    const bool bad_flag = serving.status().code() == absl::StatusCode::kInvalidArgument;
    return Refuse(serving.status(), bad_flag ? 2 : 1);
  }
  AnnounceServing(*config, *serving);
  // Only now: systemd starts the units ordered after orientd once it hears READY=1.
  TellSystemd(absl::StrCat("READY=1\nSTATUS=serving on ", serving->address));

  const int sig = WaitForSignal(signals);
  ShutDown(*config, sig, signals, &service, &health, &*serving);
  return 0;
}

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
// SIGINT / SIGTERM: graceful shutdown. Health turns NOT_SERVING; for --shutdown_delay new
// calls are still accepted (clients watching health move away meanwhile), then no new call is
// accepted; open streams go on being answered until their clients close them or
// --shutdown_grace passes; then each remaining stream answers what it has read and ends with
// UNAVAILABLE, and orientd exits 0. A second signal exits at once (status 1).
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "orient/server/limits.h"
#include "orient/server/limits_flags.h"
#include "orient/server/log.h"
#include "orient/server/malloc_tuning.h"
#include "orient/server/metrics.h"
#include "orient/server/orient_service.h"
#include "orient/server/security.h"
#include "orient/server/service_options.h"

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

// "HOST:PORT" with the port replaced by the one actually bound (for --listen=HOST:0).
std::string BoundAddress(const std::string& listen, int port) {
  const std::string::size_type colon = listen.rfind(':');
  const std::string host = colon == std::string::npos ? listen : listen.substr(0, colon);
  return absl::StrCat(host, ":", port);
}

const char* SignalName(int sig) { return sig == SIGINT ? "SIGINT" : "SIGTERM"; }

}  // namespace

int main(int argc, char** argv) {
  // Block the shutdown signals before any thread exists: every thread inherits the mask, and
  // only the sigwait below receives them, as a plain call (no async-signal handler).
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  absl::SetProgramUsageMessage("The Orient orientation-conversion gRPC server.");
  absl::ParseCommandLine(argc, argv);
  // Debian's Abseil checks every Mutex acquisition for lock-order cycles (a debug aid: a
  // graph lookup per Lock, seen in profiles of the stream path). Our locks are never nested.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  if (absl::GetFlag(FLAGS_tune_malloc) && !orient::server::TuneMallocForMessages()) {
    orient::server::LogEvent("malloc_tuning_refused", orient::server::LogLevel::kWarning)
        .Add("note", "glibc refused the settings; its defaults stay")
        .Log();
  }

  orient::server::ServiceOptions options;
  options.max_batch = absl::GetFlag(FLAGS_max_batch);
  options.max_message_bytes = absl::GetFlag(FLAGS_max_message_bytes);
  options.inline_samples = absl::GetFlag(FLAGS_inline_samples);
  if (options.inline_samples < 0) {
    std::fprintf(stderr, "orientd: --inline_samples=%d must be 0 or more\n",
                 options.inline_samples);
    return 2;
  }
  const std::string listen = absl::GetFlag(FLAGS_listen);
  const absl::Duration grace = absl::GetFlag(FLAGS_shutdown_grace);
  int workers = absl::GetFlag(FLAGS_worker_threads);
  if (options.max_batch < 1) {
    std::fprintf(stderr, "orientd: --max_batch=%d must be at least 1\n", options.max_batch);
    return 2;
  }
  if (options.max_message_bytes < 1024 || options.max_message_bytes > INT_MAX) {
    std::fprintf(stderr, "orientd: --max_message_bytes=%lld must be in [1024, %d]\n",
                 static_cast<long long>(options.max_message_bytes), INT_MAX);
    return 2;
  }
  if (workers < 0) {
    std::fprintf(stderr, "orientd: --worker_threads=%d must be 0 (one per CPU) or more\n",
                 workers);
    return 2;
  }
  const orient::server::ServerLimits limits = orient::server::LimitsFromFlags();
  for (absl::Status s : {orient::server::AddStreamLimitsFromFlags(&options),
                         orient::server::ValidateLimits(limits)}) {
    if (!s.ok()) {
      std::fprintf(stderr, "orientd: %s\n", std::string(s.message()).c_str());
      return 2;
    }
  }
  orient::server::SecurityFlags security_flags;
  security_flags.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  security_flags.tls_key = absl::GetFlag(FLAGS_tls_key);
  security_flags.tls_client_ca = absl::GetFlag(FLAGS_tls_client_ca);
  security_flags.auth_token_file = absl::GetFlag(FLAGS_auth_token_file);
  absl::StatusOr<orient::server::ServerSecurity> security =
      orient::server::LoadServerSecurity(security_flags);
  if (!security.ok()) {
    std::fprintf(stderr, "orientd: %s\n", std::string(security.status().message()).c_str());
    return 2;
  }
  if (workers == 0) workers = std::max(1u, std::thread::hardware_concurrency());
  if (grace < absl::ZeroDuration()) {
    std::fprintf(stderr, "orientd: --shutdown_grace must not be negative\n");
    return 2;
  }
  const absl::Duration delay = absl::GetFlag(FLAGS_shutdown_delay);
  if (delay < absl::ZeroDuration() || delay > grace) {
    std::fprintf(stderr, "orientd: --shutdown_delay must be in [0, --shutdown_grace]\n");
    return 2;
  }

  // The largest result: a full batch of matrices (9 doubles a sample) and a gimbal flag.
  if (static_cast<int64_t>(options.max_batch) * (9 * 8 + 1) > options.max_message_bytes) {
    orient::server::LogEvent("config_warning", orient::server::LogLevel::kWarning)
        .Add("msg", "a full batch of matrices would exceed --max_message_bytes; such batches "
                    "get RESOURCE_EXHAUSTED")
        .Add("max_batch", options.max_batch)
        .Add("max_message_bytes", options.max_message_bytes)
        .Log();
  }

  orient::server::OrientService service(options, workers);
  service.RequireTokens(security->tokens);

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  int port = 0;
  orient::server::LogEvent("open_files")
      .Add("result", orient::server::RaiseOpenFileLimit(limits.open_files))
      .Log();
  grpc::ServerBuilder builder;
  orient::server::ApplyLimits(limits, &builder);
  builder.AddListeningPort(listen, security->credentials, &port)
      .SetMaxReceiveMessageSize(static_cast<int>(options.max_message_bytes))
      .SetMaxSendMessageSize(static_cast<int>(options.max_message_bytes))
      .RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (server == nullptr || port == 0) {
    std::fprintf(stderr, "orientd: cannot listen on %s%s\n", listen.c_str(),
                 security->tls ? " (or gRPC refused --tls_cert/--tls_key: see its log above)"
                               : "");
    return 1;
  }
  grpc::HealthCheckServiceInterface* health = server->GetHealthCheckService();
  health->SetServingStatus(true);
  health->SetServingStatus(orient::v1::OrientService::service_full_name(), true);

  std::unique_ptr<orient::server::MetricsServer> metrics;
  const std::string metrics_listen = absl::GetFlag(FLAGS_metrics_listen);
  if (!metrics_listen.empty()) {
    absl::StatusOr<std::unique_ptr<orient::server::MetricsServer>> started =
        orient::server::MetricsServer::Start(metrics_listen, service.metrics());
    if (!started.ok()) {
      std::fprintf(stderr, "orientd: %s\n", std::string(started.status().message()).c_str());
      server->Shutdown();
      return started.status().code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
    }
    metrics = *std::move(started);
  }

  const std::string address = BoundAddress(listen, port);
  std::unique_ptr<orient::server::ListenerWatch> watch =
      orient::server::ListenerWatchFromFlags(listen.substr(0, listen.rfind(':')), port);
  if (watch != nullptr) watch->Start();
  std::printf("orientd listening on %s\n", address.c_str());
  if (metrics != nullptr) std::printf("orientd metrics on %s\n", metrics->address().c_str());
  std::fflush(stdout);
  orient::server::LogEvent("serving")
      .Add("address", address)
      .Add("metrics", metrics != nullptr ? metrics->address() : "off")
      .Add("max_batch", options.max_batch)
      .Add("max_message_bytes", options.max_message_bytes)
      .Add("worker_threads", workers)
      .AddSeconds("shutdown_grace_s", grace)
      .Add("max_streams", options.max_streams)
      .AddSeconds("stream_idle_timeout_s", options.stream_idle_timeout)
      .Add("limits", orient::server::LimitsText(limits))
      .Log();
  orient::server::LogSecurity(address, security_flags, *security);

  int sig = 0;
  sigwait(&signals, &sig);
  const absl::Time grace_end = absl::Now() + grace;
  orient::server::LogEvent("shutdown_start")
      .Add("signal", SignalName(sig))
      .Add("open_streams", service.open_streams())
      .AddSeconds("delay_s", delay)
      .AddSeconds("grace_s", grace)
      .Log();
  std::thread([signals] {
    int again = 0;
    sigwait(&signals, &again);
    orient::server::LogEvent("shutdown_forced", orient::server::LogLevel::kWarning)
        .Add("signal", SignalName(again))
        .Log();
    std::_Exit(1);
  }).detach();

  if (watch != nullptr) watch->Stop();  // Shutdown closes the listener on purpose
  health->SetServingStatus(false);
  // Health watchers (clients' round_robin) learn NOT_SERVING and stop picking this server;
  // calls that still arrive meanwhile are served, not refused.
  absl::SleepFor(delay);
  // Stops accepting calls and waits for those in flight; past the hard deadline it cancels
  // them (a backstop: the streams are ended cleanly below before that).
  std::thread shutdown([&server, grace_end] {
    server->Shutdown(absl::ToChronoTime(grace_end + absl::Seconds(5)));
  });
  if (!service.WaitForStreams(grace_end)) {
    const int n = service.StopStreams(absl::StatusCode::kUnavailable,
                                      "orientd is shutting down; every request read was "
                                      "answered; reconnect to continue");
    orient::server::LogEvent("grace_over", orient::server::LogLevel::kWarning)
        .Add("streams_ended", n)
        .Add("status", "UNAVAILABLE")
        .Log();
  }
  shutdown.join();
  server->Wait();
  orient::server::LogEvent("stopped").Log();
  return 0;
}

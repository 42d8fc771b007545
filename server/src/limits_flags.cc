#include "orient/server/limits_flags.h"

#include <algorithm>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"

namespace {
const orient::server::ServerLimits kDefaults;
const orient::server::ServiceOptions kServiceDefaults;
}  // namespace

ABSL_FLAG(int, max_streams, kServiceDefaults.max_streams,
          "Most ConvertStream and Detect calls open at once; one more gets RESOURCE_EXHAUSTED. "
          "0: no limit.");
ABSL_FLAG(int64_t, max_detect_samples, kServiceDefaults.max_detect_samples,
          "Most orientation samples, and most IMU samples, one Detect call may send (it holds "
          "them until it answers); more gets RESOURCE_EXHAUSTED.");
ABSL_FLAG(absl::Duration, stream_idle_timeout, kServiceDefaults.stream_idle_timeout,
          "A stream with no request read and no response written for this long is ended with "
          "DEADLINE_EXCEEDED. 0: never.");
ABSL_FLAG(int64_t, max_memory_bytes, kDefaults.max_memory_bytes,
          "grpc::ResourceQuota memory: what gRPC's buffers may use before it pushes back.");
ABSL_FLAG(int, max_threads, kDefaults.max_threads,
          "grpc::ResourceQuota threads: the most threads of gRPC's synchronous services.");
ABSL_FLAG(
    int, max_streams_per_connection, kDefaults.max_streams_per_connection,
    "HTTP/2 streams (calls) open at once on one connection (GRPC_ARG_MAX_CONCURRENT_STREAMS).");
ABSL_FLAG(int, max_metadata_bytes, kDefaults.max_metadata_bytes,
          "Bytes of headers and metadata one call may carry (GRPC_ARG_MAX_METADATA_SIZE).");
ABSL_FLAG(absl::Duration, keepalive_time, kDefaults.keepalive_time,
          "The server pings a connection quiet for this long.");
ABSL_FLAG(absl::Duration, keepalive_timeout, kDefaults.keepalive_timeout,
          "A connection whose ping is not answered within this is closed.");
ABSL_FLAG(absl::Duration, min_client_ping_interval, kDefaults.min_client_ping_interval,
          "Client pings without data closer together than this are strikes.");
ABSL_FLAG(int, max_ping_strikes, kDefaults.max_ping_strikes,
          "Strikes past this close the connection (GOAWAY ENHANCE_YOUR_CALM).");
ABSL_FLAG(absl::Duration, handshake_timeout, kDefaults.handshake_timeout,
          "A connection must finish its handshake within this.");
ABSL_FLAG(absl::Duration, max_connection_idle, kDefaults.max_connection_idle,
          "A connection with no call for this long is closed (GOAWAY).");
ABSL_FLAG(absl::Duration, max_connection_age, kDefaults.max_connection_age,
          "A connection older than this gets GOAWAY; its calls have --max_connection_age_grace "
          "more.");
ABSL_FLAG(absl::Duration, max_connection_age_grace, kDefaults.max_connection_age_grace,
          "How long the calls of a connection past its age may still run.");
ABSL_FLAG(int, open_files, kDefaults.open_files,
          "RLIMIT_NOFILE soft limit set at start; 0 raises it to the hard limit.");
ABSL_FLAG(absl::Duration, listener_check_interval, absl::Seconds(5),
          "How often orientd checks that its own port still accepts connections "
          "(CVE-2023-4785); 0: never.");
ABSL_FLAG(int, listener_check_failures, 3,
          "Failed checks in a row after which orientd exits with status 3.");

namespace orient::server {

ServerLimits LimitsFromFlags() {
  ServerLimits l;
  l.max_memory_bytes = absl::GetFlag(FLAGS_max_memory_bytes);
  l.max_threads = absl::GetFlag(FLAGS_max_threads);
  l.max_streams_per_connection = absl::GetFlag(FLAGS_max_streams_per_connection);
  l.max_metadata_bytes = absl::GetFlag(FLAGS_max_metadata_bytes);
  l.keepalive_time = absl::GetFlag(FLAGS_keepalive_time);
  l.keepalive_timeout = absl::GetFlag(FLAGS_keepalive_timeout);
  l.min_client_ping_interval = absl::GetFlag(FLAGS_min_client_ping_interval);
  l.max_ping_strikes = absl::GetFlag(FLAGS_max_ping_strikes);
  l.handshake_timeout = absl::GetFlag(FLAGS_handshake_timeout);
  l.max_connection_idle = absl::GetFlag(FLAGS_max_connection_idle);
  l.max_connection_age = absl::GetFlag(FLAGS_max_connection_age);
  l.max_connection_age_grace = absl::GetFlag(FLAGS_max_connection_age_grace);
  l.open_files = absl::GetFlag(FLAGS_open_files);
  return l;
}

absl::Status AddStreamLimitsFromFlags(ServiceOptions* options) {
  options->max_streams = absl::GetFlag(FLAGS_max_streams);
  options->stream_idle_timeout = absl::GetFlag(FLAGS_stream_idle_timeout);
  options->max_detect_samples = absl::GetFlag(FLAGS_max_detect_samples);
  if (options->max_detect_samples < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max_detect_samples=", options->max_detect_samples, " must be at least 1"));
  }
  if (options->max_streams < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max_streams=", options->max_streams, " must be 0 (no limit) or more"));
  }
  if (options->stream_idle_timeout < absl::ZeroDuration()) {
    return absl::InvalidArgumentError("--stream_idle_timeout must not be negative");
  }
  return absl::OkStatus();
}

std::unique_ptr<ListenerWatch> ListenerWatchFromFlags(const std::string& host, int port) {
  const absl::Duration interval = absl::GetFlag(FLAGS_listener_check_interval);
  if (interval <= absl::ZeroDuration()) return nullptr;
  return std::make_unique<ListenerWatch>(host, port, interval,
                                         std::max(1, absl::GetFlag(FLAGS_listener_check_failures)));
}

}  // namespace orient::server

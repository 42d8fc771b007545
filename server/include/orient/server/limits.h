// ServerLimits: the transport limits orientd sets on gRPC, where gRPC's own default is
// unlimited or too loose for a service on a shared network (docs/reliability.md).
//
//   ServerLimits limits;                       // the defaults below; flags in limits_flags.cc
//   ORIENT_RETURN_IF_ERROR(ValidateLimits(limits));
//   LogEvent("open_files").Add("result", RaiseOpenFileLimit(limits.open_files)).Log();
//   ApplyLimits(limits, &builder);             // before BuildAndStart
//
// The per-request limits (batch size, message size) and the stream limits (count, idle time)
// are ServiceOptions; these are per connection and per process.
#ifndef ORIENT_SERVER_LIMITS_H_
#define ORIENT_SERVER_LIMITS_H_

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/time/time.h"

namespace orient::server {

struct ServerLimits {
  // grpc::ResourceQuota: memory gRPC may use for its buffers before it pushes back (reads
  // slow down, new connections are refused), and the most threads of its synchronous
  // services (reflection).
  int64_t max_memory_bytes = int64_t{1} << 30;
  int max_threads = 64;
  // GRPC_ARG_MAX_CONCURRENT_STREAMS: HTTP/2 streams (calls) open at once on one connection.
  int max_streams_per_connection = 100;
  // GRPC_ARG_MAX_METADATA_SIZE: bytes of request headers and metadata of one call.
  int max_metadata_bytes = 16 << 10;
  // Keepalive: the server pings a quiet connection every keepalive_time and drops it when no
  // answer comes within keepalive_timeout (a vanished client frees its connection).
  absl::Duration keepalive_time = absl::Minutes(5);
  absl::Duration keepalive_timeout = absl::Seconds(20);
  // Client pings closer together than this, with no data, are strikes; more than
  // max_ping_strikes strikes and the connection is closed (GOAWAY ENHANCE_YOUR_CALM).
  absl::Duration min_client_ping_interval = absl::Seconds(10);
  int max_ping_strikes = 2;
  // A connection that has not finished its HTTP/2 (or TLS) handshake by then is closed.
  absl::Duration handshake_timeout = absl::Seconds(10);
  // A connection with no call for max_connection_idle is closed (GOAWAY); one older than
  // max_connection_age gets GOAWAY, its calls max_connection_age_grace more to finish.
  absl::Duration max_connection_idle = absl::Minutes(10);
  absl::Duration max_connection_age = absl::Hours(2);
  absl::Duration max_connection_age_grace = absl::Minutes(10);
  // The descriptor soft limit to set at start (RLIMIT_NOFILE); 0: raise it to the hard limit.
  int open_files = 0;
};

// Checks every field is in range; kInvalidArgument names the first that is not.
absl::Status ValidateLimits(const ServerLimits& limits);

// Sets the RLIMIT_NOFILE soft limit to `open_files`, or to the hard limit when 0, and returns
// a line for the log saying what it was and is (or why it could not be changed).
std::string RaiseOpenFileLimit(int open_files);

// Sets the limits' channel arguments and resource quota on `builder`, and turns port reuse
// (SO_REUSEPORT) off, so that a second orientd cannot silently share the port.
void ApplyLimits(const ServerLimits& limits, grpc::ServerBuilder* builder);

// "max_memory_bytes=… max_threads=… …", for the start-up log line.
std::string LimitsText(const ServerLimits& limits);

}  // namespace orient::server

#endif  // ORIENT_SERVER_LIMITS_H_

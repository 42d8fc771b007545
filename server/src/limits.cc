#include "orient/server/limits.h"

#include <grpcpp/resource_quota.h>
#include <sys/resource.h>

#include <cerrno>
#include <climits>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace orient::server {
namespace {

// Milliseconds for a channel argument, clamped to int (gRPC's INT_MAX means "never").
int Ms(absl::Duration d) {
  const int64_t ms = absl::ToInt64Milliseconds(d);
  return ms > INT_MAX ? INT_MAX : static_cast<int>(ms);
}

absl::Status Positive(absl::Duration d, const char* flag) {
  if (d > absl::ZeroDuration()) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat("--", flag, "=", absl::FormatDuration(d), " must be positive"));
}

}  // namespace

absl::Status ValidateLimits(const ServerLimits& l) {
  if (l.max_memory_bytes < (int64_t{16} << 20)) {
    return absl::InvalidArgumentError(absl::StrCat("--max_memory_bytes=", l.max_memory_bytes,
                                                   " must be at least 16 MiB (16777216)"));
  }
  if (l.max_threads < 4) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max_threads=", l.max_threads, " must be at least 4"));
  }
  if (l.max_streams_per_connection < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--max_streams_per_connection=", l.max_streams_per_connection, " must be at least 1"));
  }
  if (l.max_metadata_bytes < 1024) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max_metadata_bytes=", l.max_metadata_bytes, " must be at least 1024"));
  }
  if (l.max_ping_strikes < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max_ping_strikes=", l.max_ping_strikes, " must not be negative"));
  }
  if (l.open_files < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--open_files=", l.open_files, " must be 0 (the hard limit) or more"));
  }
  for (auto [d, flag] : {std::make_pair(l.keepalive_time, "keepalive_time"),
                         std::make_pair(l.keepalive_timeout, "keepalive_timeout"),
                         std::make_pair(l.min_client_ping_interval, "min_client_ping_interval"),
                         std::make_pair(l.handshake_timeout, "handshake_timeout"),
                         std::make_pair(l.max_connection_idle, "max_connection_idle"),
                         std::make_pair(l.max_connection_age, "max_connection_age"),
                         std::make_pair(l.max_connection_age_grace, "max_connection_age_grace")}) {
    absl::Status s = Positive(d, flag);
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

std::string RaiseOpenFileLimit(int open_files) {
  rlimit lim;
  if (getrlimit(RLIMIT_NOFILE, &lim) != 0) {
    return absl::StrCat("open files: getrlimit failed: ", std::strerror(errno));
  }
  const rlim_t was = lim.rlim_cur;
  rlim_t want = open_files > 0 ? static_cast<rlim_t>(open_files) : lim.rlim_max;
  if (want > lim.rlim_max) want = lim.rlim_max;
  lim.rlim_cur = want;
  if (setrlimit(RLIMIT_NOFILE, &lim) != 0) {
    return absl::StrCat("open files: cannot set the soft limit to ", want, " (hard ", lim.rlim_max,
                        "): ", std::strerror(errno), "; it stays ", was);
  }
  return absl::StrCat("open files: soft limit ", was, " -> ", want, " (hard ", lim.rlim_max,
                      open_files > 0 ? ", --open_files)" : ")");
}

void ApplyLimits(const ServerLimits& l, grpc::ServerBuilder* builder) {
  grpc::ResourceQuota quota("orientd");
  quota.Resize(static_cast<size_t>(l.max_memory_bytes));
  quota.SetMaxThreads(l.max_threads);
  builder->SetResourceQuota(quota);  // the builder keeps its own reference
  builder->AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, l.max_streams_per_connection);
  builder->AddChannelArgument(GRPC_ARG_MAX_METADATA_SIZE, l.max_metadata_bytes);
  builder->AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, Ms(l.keepalive_time));
  builder->AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, Ms(l.keepalive_timeout));
  builder->AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS,
                              Ms(l.min_client_ping_interval));
  builder->AddChannelArgument(GRPC_ARG_HTTP2_MAX_PING_STRIKES, l.max_ping_strikes);
  builder->AddChannelArgument(GRPC_ARG_SERVER_HANDSHAKE_TIMEOUT_MS, Ms(l.handshake_timeout));
  builder->AddChannelArgument(GRPC_ARG_MAX_CONNECTION_IDLE_MS, Ms(l.max_connection_idle));
  builder->AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS, Ms(l.max_connection_age));
  builder->AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS, Ms(l.max_connection_age_grace));
  builder->AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
}

std::string LimitsText(const ServerLimits& l) {
  return absl::StrFormat(
      "max_memory_bytes=%d max_threads=%d max_streams_per_connection=%d max_metadata_bytes=%d "
      "keepalive_time=%s keepalive_timeout=%s min_client_ping_interval=%s max_ping_strikes=%d "
      "handshake_timeout=%s max_connection_idle=%s max_connection_age=%s "
      "max_connection_age_grace=%s",
      l.max_memory_bytes, l.max_threads, l.max_streams_per_connection, l.max_metadata_bytes,
      absl::FormatDuration(l.keepalive_time), absl::FormatDuration(l.keepalive_timeout),
      absl::FormatDuration(l.min_client_ping_interval), l.max_ping_strikes,
      absl::FormatDuration(l.handshake_timeout), absl::FormatDuration(l.max_connection_idle),
      absl::FormatDuration(l.max_connection_age), absl::FormatDuration(l.max_connection_age_grace));
}

}  // namespace orient::server

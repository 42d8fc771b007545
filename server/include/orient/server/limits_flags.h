// The orientd flags of the limits (docs/reliability.md, "Limits"), kept out of main.cc.
//
//   ServerLimits limits = LimitsFromFlags();
//   AddStreamLimitsFromFlags(&options);  // --max_streams, --stream_idle_timeout, ...
//   ListenerWatchFromFlags(host, port)->Start();
#ifndef ORIENT_SERVER_LIMITS_FLAGS_H_
#define ORIENT_SERVER_LIMITS_FLAGS_H_

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "orient/server/limits.h"
#include "orient/server/listener_watch.h"
#include "orient/server/service_options.h"

namespace orient::server {

ServerLimits LimitsFromFlags();

// Sets options' stream limits from their flags; kInvalidArgument for a value out of range.
absl::Status AddStreamLimitsFromFlags(ServiceOptions* options);

// The watch of --listener_check_interval and --listener_check_failures on `host:port`, not
// started; nullptr when the interval is 0 (off).
std::unique_ptr<ListenerWatch> ListenerWatchFromFlags(const std::string& host, int port);

}  // namespace orient::server

#endif  // ORIENT_SERVER_LIMITS_FLAGS_H_

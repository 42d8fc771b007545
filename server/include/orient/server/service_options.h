// ServiceOptions: the server's limits, set from flags in main.cc and reported by Describe.
#ifndef ORIENT_SERVER_SERVICE_OPTIONS_H_
#define ORIENT_SERVER_SERVICE_OPTIONS_H_

#include <cstdint>

#include "absl/time/time.h"

namespace orient::server {

struct ServiceOptions {
  // The most samples one request's batch may hold.
  int max_batch = 65536;
  // The largest message received or sent, in bytes (gRPC's own default is 4 MiB).
  int64_t max_message_bytes = 16 << 20;
  // The most ConvertStream and Detect calls open at once, over all connections; one more is refused
  // with RESOURCE_EXHAUSTED. 0: no limit.
  int max_streams = 4096;
  // The most orientation samples, and the most IMU samples, one Detect call may send: the
  // call holds its whole log (about 80 + 56 bytes a sample of each at most) until it answers.
  int64_t max_detect_samples = 1'000'000;
  // A stream that makes no progress (no request read, no response written) for this long is
  // ended with DEADLINE_EXCEEDED. Zero: never.
  absl::Duration stream_idle_timeout = absl::Minutes(10);
  // A batch of at most this many samples is converted on the gRPC thread that received it:
  // its conversion (about 3 ns a sample) costs less than handing it to a worker thread and
  // back (tens of µs of wake-ups), which made small batches 2–3× slower than the transport.
  // Larger batches go to the worker threads, so no gRPC thread is held for long. 0: always
  // the workers.
  int inline_samples = 4096;
  // The spec pairs whose converters are kept for reuse (ConverterCache); a remote caller
  // sending one pose a call then pays for the conversion, not for parsing its specs.
  int converter_cache_entries = 256;
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_SERVICE_OPTIONS_H_

// What this server allows of one batch, and where it converts it: the policy of ServiceOptions
// that is the server's own, not the core's (which judges a batch's shape).
//
//   ORIENT_RETURN_IF_ERROR(CheckBatchLimit(request.batch(), converter, options));
//   ... convert into response->mutable_result() ...
//   ORIENT_RETURN_IF_ERROR(CheckResultSize(response->result(), options));
#ifndef ORIENT_SERVER_BATCH_POLICY_H_
#define ORIENT_SERVER_BATCH_POLICY_H_

#include <cstdint>

#include "absl/status/status.h"
#include "orient/core/convert.h"
#include "orient/server/service_options.h"
#include "orient/v1/convert.pb.h"

namespace orient::server {

// kInvalidArgument if the batch holds more than options.max_batch samples of the converter's
// input width (--max_batch), before anything is converted.
absl::Status CheckBatchLimit(const v1::SampleBatch& batch, const Converter& converter,
                             const ServiceOptions& options);

// kResourceExhausted if the result would not fit in a message of options.max_message_bytes
// with room for its envelope: a result can outgrow its request (quat in, matrix out;
// resampling up).
absl::Status CheckResultSize(const v1::BatchResult& result, const ServiceOptions& options);

// Whether a batch is small enough to convert on the gRPC thread that received it
// (ServiceOptions::inline_samples): at most inline_samples × 4 values, a quaternion's width
// (wider samples count for more, as they cost more). 0 samples inline: never.
inline bool ConvertsInline(const v1::SampleBatch& batch, const ServiceOptions& options) {
  return options.inline_samples > 0 && batch.values_size() <= int64_t{4} * options.inline_samples;
}

}  // namespace orient::server

#endif  // ORIENT_SERVER_BATCH_POLICY_H_

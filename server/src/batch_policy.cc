#include "orient/server/batch_policy.h"

#include "absl/strings/str_format.h"

namespace orient::server {

absl::Status CheckBatchLimit(const v1::SampleBatch& batch, const Converter& converter,
                             const ServiceOptions& options) {
  const int64_t samples = batch.values_size() / converter.input_width();
  if (samples > options.max_batch) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "batch: %d samples exceed this server's limit of %d per message (--max_batch); "
        "split the batch",
        samples, options.max_batch));
  }
  return absl::OkStatus();
}

absl::Status CheckResultSize(const v1::BatchResult& result, const ServiceOptions& options) {
  constexpr int64_t kEnvelope = 1024;  // the rest of the response
  const int64_t bytes = static_cast<int64_t>(result.ByteSizeLong());
  if (bytes + kEnvelope > options.max_message_bytes) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "batch: the result of %d samples would be %d bytes, over this server's limit of %d "
        "(--max_message_bytes); send smaller batches",
        result.sample_count(), bytes, options.max_message_bytes));
  }
  return absl::OkStatus();
}

}  // namespace orient::server

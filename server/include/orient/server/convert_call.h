// ConvertCall: one unary Convert, without gRPC: the specs through the converter cache, the
// batch through the core into the response, the server's batch limits.
//
//   ConversionSummary counts;
//   absl::Status s = ConvertCall(request, options, &cache, &response, &counts);
//   metrics.RecordBatch(Rpc::kConvert, counts);   // when s is OK
#ifndef ORIENT_SERVER_CONVERT_CALL_H_
#define ORIENT_SERVER_CONVERT_CALL_H_

#include "absl/status/status.h"
#include "orient/core/output.h"
#include "orient/server/converter_cache.h"
#include "orient/server/service_options.h"
#include "orient/v1/convert.pb.h"

namespace orient::server {

// Fills `response` with the conversion of `request` and `counts` with its counts. Errors, with
// nothing converted: a bad spec (kInvalidArgument naming the field or word, "from: …"), a
// batch of the wrong shape ("batch.values: …", "batch.timestamps_ns: …") or over --max_batch;
// after converting, kResourceExhausted for a result over --max_message_bytes.
absl::Status ConvertCall(const v1::ConvertRequest& request, const ServiceOptions& options,
                         ConverterCache* cache, v1::ConvertResponse* response,
                         ConversionSummary* counts);

}  // namespace orient::server

#endif  // ORIENT_SERVER_CONVERT_CALL_H_

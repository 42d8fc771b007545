// Proto ⇄ core: the one file where orient.v1 messages become core types and back.
//
//   ORIENT_ASSIGN_OR_RETURN(Converter c, ConverterFromProto(req.from(), req.to()));
//   BatchConverter batches(options.max_batch);
//   ORIENT_RETURN_IF_ERROR(batches.Convert(c, req.batch(), resp->mutable_result()));
//
// The handlers never parse a spec or touch a sample themselves: they call these.
#ifndef ORIENT_SERVER_PROTO_CONVERT_H_
#define ORIENT_SERVER_PROTO_CONVERT_H_

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "orient/core/convert.h"
#include "orient/core/euler.h"
#include "orient/core/spec.h"
#include "orient/core/stream.h"
#include "orient/v1/convert.pb.h"
#include "orient/v1/spec.pb.h"
#include "orient/server/service_options.h"

namespace orient::server {

// Returns the core spec of a wire spec: the text form through ParseSpec, the structured form
// field by field and then ValidateSpec. Errors (kInvalidArgument) start with `field` ("from",
// "to") and quote the offending word or name the offending field, e.g.
// "from: unknown option 'degs' in spec 'euler:ZYX:degs'".
absl::StatusOr<Spec> SpecFromProto(const v1::Spec& spec, absl::string_view field);

// Returns the converter for two wire specs (errors as SpecFromProto, plus a frame on one
// side only).
absl::StatusOr<Converter> ConverterFromProto(const v1::Spec& from, const v1::Spec& to);

// Fills `info` with the converter's canonical specs, widths and value names.
void FillConversionInfo(const Converter& converter, v1::ConversionInfo* info);

// The wire value of a core representation.
v1::Representation RepresentationToProto(Representation r);
// The wire axes and kind of a core Euler sequence.
v1::EulerAxes EulerAxesToProto(const EulerSequence& sequence);
v1::EulerKind EulerKindToProto(const EulerSequence& sequence);

// The wire code of a core sample error.
v1::SampleErrorCode SampleErrorCodeToProto(SampleError error);

// Returns the core options of a wire StreamOptions. Errors (kInvalidArgument) name the field
// and the value: "options.resample_hz -5: expected 0 (off) or a rate in (0, 1e9] Hz".
absl::StatusOr<StreamOptions> StreamOptionsFromProto(const v1::StreamOptions& options);

// Fills `summary` (cleared first) with the stream's running totals.
void FillStreamSummary(const StreamSummary& from, v1::StreamSummary* summary);

// Whether a batch is small enough to convert on the gRPC thread that received it
// (ServiceOptions::inline_samples): at most inline_samples × 4 values, a quaternion's width
// (wider samples count for more, as they cost more). 0 samples inline: never.
inline bool IsSmall(const v1::SampleBatch& batch, int inline_samples) {
  return inline_samples > 0 && batch.values_size() <= int64_t{4} * inline_samples;
}

// True if the representation's outputs carry gimbal-lock flags (euler, ypr, rpy).
bool HasGimbalFlags(Representation r);

// Converts wire batches through the core batch API, reusing its buffers and the result's: after
// the first few batches of a stream, a batch of good samples allocates nothing. One per stream
// (not thread-safe).
class BatchConverter {
 public:
  // options.max_batch: the most samples a batch may hold; options.max_message_bytes: the
  // largest result this server may send.
  explicit BatchConverter(const ServiceOptions& options)
      : max_batch_(options.max_batch), max_result_bytes_(options.max_message_bytes) {}

  // Clears `result` (keeping its capacity) and fills it with the conversion of `batch`: the
  // values, the gimbal flags where they apply, an error per rejected sample and the timestamps
  // echoed. Errors (kInvalidArgument), before any sample is converted: a value count that is
  // not a multiple of the input width, a timestamp count other than the sample count, more
  // than max_batch samples. Each message names the expected and given counts. Afterwards,
  // kResourceExhausted if the result would not fit in max_message_bytes (send smaller batches).
  absl::Status Convert(const Converter& converter, const v1::SampleBatch& batch,
                       v1::BatchResult* result);

  // The same for one batch of a stream, through its StreamConverter (continuity, timestamp
  // order, gaps, resampling): `result` gets the stream's outputs (one per input sample, or the
  // grid points this batch completed), the errors indexed by input sample, and `gaps` (cleared
  // first) the gaps that ended in this batch. Errors as Convert, plus kInvalidArgument for a
  // resampling stream's batch without timestamps. The stream's counters are its summary().
  absl::Status ConvertStream(StreamConverter* stream, const v1::SampleBatch& batch,
                             v1::BatchResult* result,
                             google::protobuf::RepeatedPtrField<v1::StreamGap>* gaps);

  // Samples and rejected samples over every Convert call (for the stream's log line).
  int64_t samples() const { return samples_; }
  int64_t errors() const { return errors_; }
  // The rejected samples by kind (indexed by SampleError), for the metrics.
  absl::Span<const int64_t> errors_by_kind() const { return errors_by_kind_; }

 private:
  int max_batch_;
  int64_t max_result_bytes_;
  // Checks the batch's counts against the input width (the errors Convert documents).
  absl::StatusOr<int> CheckBatch(const Converter& converter, const v1::SampleBatch& batch) const;
  // Appends a SampleError per rejected sample of status_[0, n).
  void AddErrors(const Converter& converter, int n, v1::BatchResult* result);
  absl::Status CheckResultSize(int n, const v1::BatchResult& result) const;
  // A resampled stream's outputs into result; its statuses into status_.
  void CopyResampled(const StreamOutput& o, const Converter& converter, int n,
                     v1::BatchResult* result);

  std::vector<SampleStatus> status_;  // one per sample, capacity kept between batches
  StreamOutput stream_out_;  // a resampled stream's output (and any stream's gaps), capacity kept
  int64_t samples_ = 0;
  int64_t errors_ = 0;
  int64_t errors_by_kind_[kSampleErrorKinds] = {};
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_PROTO_CONVERT_H_

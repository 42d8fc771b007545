// Proto ⇄ core: the one file where orient.v1 messages become core types and back. Translation
// only: every rule about specs, batches and streams is the core's; this file decodes wire
// values, prefixes the core's messages with the field path they are about, and writes the
// core's outputs into responses.
//
//   ORIENT_ASSIGN_OR_RETURN(Spec from, SpecFromProto(request.from(), "from"));
//   ResultWriter sink(response->mutable_result());
//   ORIENT_RETURN_IF_ERROR(WithPath("batch", converter.Convert(values, times, &sink, &report)));
//   FinishResult(converter, report, response->mutable_result());
#ifndef ORIENT_SERVER_PROTO_CONVERT_H_
#define ORIENT_SERVER_PROTO_CONVERT_H_

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "orient/core/convert.h"
#include "orient/core/detect.h"
#include "orient/core/euler.h"
#include "orient/core/output.h"
#include "orient/core/spec.h"
#include "orient/core/stream.h"
#include "orient/v1/convert.pb.h"
#include "orient/v1/detect.pb.h"
#include "orient/v1/spec.pb.h"

namespace orient::server {

// `path.message`, same code, for a core message that starts with the name of the field it is
// about: "values: …" under "batch" is "batch.values: …".
absl::Status WithPath(absl::string_view path, const absl::Status& status);

// Returns the core spec of a wire spec: the text through ParseSpec, the structured form
// through BuildSpec. Errors (kInvalidArgument) start with `field` ("from", "to") and name the
// word or the field, e.g. "from: spec 'euler:ZYX:degs': unknown option 'degs' …",
// "to.structured.unit: option 'deg' does not apply to quat (it holds no angle)".
absl::StatusOr<Spec> SpecFromProto(const v1::Spec& spec, absl::string_view field);

// The spec fields of a wire StructuredSpec. Errors (kInvalidArgument): an enum value this
// server does not know, named by its field ("unit: 99 is not a known value").
absl::StatusOr<SpecFields> FieldsFromProto(const v1::StructuredSpec& spec);

// Fills `info` with the converter's canonical specs, widths and value names.
void FillConversionInfo(const Converter& converter, v1::ConversionInfo* info);

// The wire value of a core representation, Euler sequence and sample error.
v1::Representation RepresentationToProto(Representation r);
v1::EulerAxes EulerAxesToProto(const EulerSequence& sequence);
v1::EulerKind EulerKindToProto(const EulerSequence& sequence);
v1::ItemKind ItemKindToProto(ItemKind kind);
v1::ResampleMethod ResampleMethodToProto(ResampleMethod method);
v1::SampleErrorCode SampleErrorCodeToProto(SampleError error);

// Returns the core options of a wire StreamOptions. Errors (kInvalidArgument) are the core's
// under "options": "options.resample_hz: -5 is not 0 (off) or a rate in (0, 1e9] Hz".
absl::StatusOr<StreamOptions> StreamOptionsFromProto(const v1::StreamOptions& options);

// The core options of a wire DetectOptions, and the orientation's value count (the
// representation's, or value_count for auto). Errors (kInvalidArgument) name the field under
// "options": "options.value_count: 5 values, but quat holds 4".
struct DetectSetup {
  DetectOptions options;
  int value_count = 0;
};
absl::StatusOr<DetectSetup> DetectOptionsFromProto(const v1::DetectOptions& options);
// Writes the core's report into `response` (cleared first).
void FillDetectResponse(const DetectReport& report, v1::DetectResponse* response);

// Fills `summary` (cleared first) with the counts of a stream.
void FillStreamSummary(const ConversionSummary& from, v1::StreamSummary* summary);
// Replaces `gaps` with the core's.
void FillGaps(absl::Span<const Gap> from, google::protobuf::RepeatedPtrField<v1::StreamGap>* gaps);

// The wire batch's values and timestamps, as the core takes them (no copy).
inline absl::Span<const double> Values(const v1::SampleBatch& batch) {
  return absl::MakeConstSpan(batch.values().data(), batch.values_size());
}
inline absl::Span<const int64_t> Timestamps(const v1::SampleBatch& batch) {
  return absl::MakeConstSpan(batch.timestamps_ns().data(), batch.timestamps_ns_size());
}

// Writes a batch's outputs straight into a BatchResult's fields. Reserve clears the result,
// keeping the capacity of every repeated field, so a stream's later batches reuse the memory of
// its earlier ones and nothing is zeroed only to be overwritten.
class ResultWriter final : public OutputSink {
 public:
  explicit ResultWriter(v1::BatchResult* result) : result_(result) {}
  Buffers Reserve(size_t outputs, int width, bool gimbal_flags, bool timestamps) override;
  absl::Span<DerivedStatus> ReserveDerived(size_t outputs) override;
  // Writes the derived statuses (wire enums, not the core's bytes) into the result.
  void Finish();

 private:
  v1::BatchResult* result_;
  std::vector<DerivedStatus> derived_;
};

// Completes a result that a ResultWriter filled: the input sample count, and a SampleError
// per rejected sample (in index order) with the converter's message.
void FinishResult(const Converter& converter, const BatchReport& report, v1::BatchResult* result);

}  // namespace orient::server

#endif  // ORIENT_SERVER_PROTO_CONVERT_H_

// Converter: the batch API. N samples from one spec to another in one call, a status per
// sample, no allocation per sample. The server's hot path.
//
//   ORIENT_ASSIGN_OR_RETURN(Converter c, Converter::Create(from, to));
//   std::vector<double> out(n * c.output_width());
//   std::vector<SampleStatus> status(n);
//   ORIENT_RETURN_IF_ERROR(c.ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(status)));
//
// Each sample goes: values in `from` → validated, unit rotation (quaternion) in from's frame
// → the frame change (frames.h) → values in `to`. Outputs follow docs/conventions.md §3
// (canonical quaternion sign, angle ranges, gimbal-lock flag). A bad sample (§4) gets its
// SampleStatus and NaN outputs; the samples around it are unaffected.
#ifndef ORIENT_CORE_CONVERT_H_
#define ORIENT_CORE_CONVERT_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "orient/core/frames.h"
#include "orient/core/spec.h"

namespace orient {

// Why one sample was rejected (docs/conventions.md §4).
enum class SampleError : uint8_t {
  kNone = 0,
  kNonFinite,               // a value is NaN or infinite
  kQuaternionNormTooSmall,  // norm below kMinQuaternionNorm
  kMatrixNotOrthonormal,    // MᵀM − I beyond kOrthonormalTolerance
  kMatrixReflection,        // det < 0
  kMatrixDegenerate,        // orthonormalize: the nearest rotation is not unique
  kZeroAxis,                // axis–angle with a zero axis and a non-zero angle
  kTimestampOutOfOrder,     // streams: a timestamp not after the previous sample's
};


// The number of SampleError values, for tables indexed by kind.
inline constexpr int kSampleErrorKinds = 8;

// A stable snake_case name for logs and metrics ("non_finite", …).
absl::string_view SampleErrorName(SampleError e);

// What happened to one sample. Trivially copyable, 16 bytes (a batch writes one per sample),
// no allocation.
struct SampleStatus {
  SampleError error = SampleError::kNone;
  bool gimbal_lock = false;  // Euler outputs only: the sample was gimbal-locked
  uint8_t value_index = 0;   // kNonFinite: the first bad value's index in the sample
  // The bad value, the norm, the orthonormality error or the det; for
  // kTimestampOutOfOrder, how many ns the timestamp lies before the previous sample's (≥ 0).
  double detail = 0;

  bool ok() const { return error == SampleError::kNone; }
};
static_assert(sizeof(SampleStatus) == 16, "a batch writes one SampleStatus per sample");

class Converter {
 public:
  // Errors (kInvalidArgument): a spec that fails ValidateSpec; a frame on one side only.
  static absl::StatusOr<Converter> Create(const Spec& from, const Spec& to);
  static absl::StatusOr<Converter> Create(absl::string_view from, absl::string_view to);

  const Spec& from() const { return from_; }
  const Spec& to() const { return to_; }
  int input_width() const { return in_width_; }    // values per input sample
  int output_width() const { return out_width_; }  // values per output sample

  // Converts in.size() / input_width() samples. Errors (kInvalidArgument), before any
  // sample is touched: in.size() not a multiple of input_width() (naming both counts);
  // out or status of the wrong size. Otherwise OK, with one SampleStatus per sample.
  absl::Status ConvertBatch(absl::Span<const double> in, absl::Span<double> out,
                            absl::Span<SampleStatus> status) const;

  // The two halves of ConvertBatch, for stream processing that works between them
  // (resampling, continuity). ToQuaternions writes, per sample, the unit quaternion
  // (w x y z, 4 values, sign as computed) of the rotation in `to`'s frame, before `to`'s
  // `passive`; FromQuaternions writes those in `to`. Same size rules as ConvertBatch (q holds
  // 4 values per sample). A bad sample's quaternion is NaN; FromQuaternions leaves the
  // error of a sample whose status is not ok and writes NaN for it.
  absl::Status ToQuaternions(absl::Span<const double> in, absl::Span<double> q,
                             absl::Span<SampleStatus> status) const;
  absl::Status FromQuaternions(absl::Span<const double> q, absl::Span<double> out,
                               absl::Span<SampleStatus> status) const;

  struct Sample {
    std::vector<double> values;
    bool gimbal_lock = false;
  };
  // Converts one sample; a bad sample's error is returned as a status (see SampleToStatus).
  absl::StatusOr<Sample> ConvertOne(absl::Span<const double> in) const;

  // The message for a rejected sample, naming the spec, its value order, and what was wrong:
  // "quaternion norm 3e-12 is below 1e-9 (spec quat, values w x y z)". OK for a good sample.
  absl::Status SampleToStatus(const SampleStatus& s) const;

 private:
  Converter(Spec from, Spec to, std::optional<FrameChange> change);
  absl::StatusOr<size_t> CheckSizes(absl::Span<const double> in, size_t out_size,
                                    size_t out_per_sample, size_t status_size) const;
  template <typename Sink>
  void DecodeTiles(absl::Span<const double> in, size_t n, absl::Span<SampleStatus> status,
                   bool unit, Sink sink) const;

  Spec from_;
  Spec to_;
  std::optional<FrameChange> change_;
  int in_width_;
  int out_width_;
};

}  // namespace orient

#endif  // ORIENT_CORE_CONVERT_H_

// What a conversion gives back besides its values: a status per sample (docs/conventions.md
// §4), the counts of a batch or a stream, the gaps of a stream (§7), and OutputSink, the
// storage the caller owns that a batch's outputs are written into, once, in place.
//
//   BatchReport report;                         // reused from batch to batch
//   ORIENT_RETURN_IF_ERROR(converter.Convert(values, timestamps_ns, &sink, &report));
//   report.counts.errors();                     // this batch's rejected samples
#ifndef ORIENT_CORE_OUTPUT_H_
#define ORIENT_CORE_OUTPUT_H_

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <vector>

#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace orient {

// Why one sample was rejected (docs/conventions.md §4, §7).
enum class SampleError : uint8_t {
  kNone = 0,
  kNonFinite,                          // a value is NaN or infinite
  kQuaternionNormTooSmall,             // norm below kMinQuaternionNorm
  kMatrixNotOrthonormal,               // MᵀM − I beyond kOrthonormalTolerance
  kMatrixReflection,                   // det < 0
  kMatrixDegenerate,                   // orthonormalize: the nearest rotation is not unique
  kZeroAxis,                           // axis–angle with a zero axis and a non-zero angle
  kTimestampOutOfOrder,                // streams: a timestamp not after the previous sample's
  kCovarianceNotSymmetric,             // records (§8): |Σij − Σji| beyond the tolerance
  kCovarianceNotPositiveSemidefinite,  // records (§8): an eigenvalue below −tolerance
};

// A covariance (§8) may be asymmetric, or have a negative eigenvalue, by this much relative to
// its largest entry (rounding in whatever computed it) and still be accepted.
inline constexpr double kCovarianceTolerance = 1e-6;

// Every SampleError but kNone, in the order of the enum: what tests and tables loop over.
inline constexpr SampleError kSampleErrors[] = {
    SampleError::kNonFinite,
    SampleError::kQuaternionNormTooSmall,
    SampleError::kMatrixNotOrthonormal,
    SampleError::kMatrixReflection,
    SampleError::kMatrixDegenerate,
    SampleError::kZeroAxis,
    SampleError::kTimestampOutOfOrder,
    SampleError::kCovarianceNotSymmetric,
    SampleError::kCovarianceNotPositiveSemidefinite,
};
// The number of SampleError values, kNone included, for tables indexed by kind.
inline constexpr int kSampleErrorKinds = static_cast<int>(std::size(kSampleErrors)) + 1;
static_assert(static_cast<int>(SampleError::kCovarianceNotPositiveSemidefinite) ==
                  kSampleErrorKinds - 1,
              "kSampleErrors lists every SampleError after kNone, in order");

// A stable snake_case name for logs and metrics ("non_finite", …).
absl::string_view SampleErrorName(SampleError e);

// How a derived item (§9) of one output was computed.
enum class DerivedStatus : uint8_t {
  kNone = 0,     // the output has no derived item
  kCentred,      // from both neighbours: the estimate of §9
  kOneSided,     // the stream's last sample, from its predecessors alone
  kUnavailable,  // not computable (first sample, either side of a gap or a bad sample): NaN
};

// What happened to one sample. Trivially copyable, 16 bytes (a batch writes one per sample),
// no allocation.
struct SampleStatus {
  // Bits of `flags`: what a good sample carries besides its values.
  static constexpr uint8_t kCovarianceNotProvided = 1;  // a covariance came with first element −1

  SampleError error = SampleError::kNone;
  bool gimbal_lock = false;  // Euler outputs only: the sample was gimbal-locked
  uint8_t flags = 0;
  // kNonFinite: the first bad value's index in the sample; kCovarianceNotSymmetric: the index
  // of the upper-triangle element that differs from its mirror; kCovarianceNotPositive…: the
  // covariance's first value.
  uint16_t value_index = 0;
  // The bad value, the norm, the orthonormality error or the det; for
  // kTimestampOutOfOrder, how many ns the timestamp lies before the previous sample's (≥ 0);
  // for a covariance, the asymmetry relative to its largest entry, or its smallest eigenvalue.
  double detail = 0;

  bool ok() const { return error == SampleError::kNone; }
};
static_assert(sizeof(SampleStatus) == 16, "a batch writes one SampleStatus per sample");

// The counts of one batch or of a whole stream: the one set of counters the service reports
// (responses, logs and metrics are all derived from it).
struct ConversionSummary {
  int64_t samples_in = 0;
  int64_t samples_out = 0;
  int64_t errors_by_kind[kSampleErrorKinds] = {};  // indexed by SampleError; [0] stays 0
  int64_t gimbal_locked = 0;                       // good outputs flagged locked
  int64_t covariances_not_provided = 0;            // good outputs with a −1 covariance (§8)
  int64_t derived_one_sided = 0;    // good outputs whose derived items are one-sided (§9)
  int64_t derived_unavailable = 0;  // good outputs whose derived items could not be computed
  int64_t gaps = 0;
  int64_t skipped_grid_points = 0;

  int64_t errors() const;
  ConversionSummary& operator+=(const ConversionSummary& other);
};

// A step between consecutive good samples of a stream longer than its max_gap_ns.
struct Gap {
  int64_t from_ns;              // the good sample before the gap
  int64_t to_ns;                // the good sample after it
  int64_t skipped_grid_points;  // resampling: grid points not output (0 otherwise)
};

// What one batch's conversion did, besides its outputs. Reused from batch to batch: its
// vectors keep their capacity.
struct BatchReport {
  std::vector<SampleStatus> input_status;  // one per input sample
  std::vector<Gap> gaps;                   // streams: the gaps that ended in this batch
  ConversionSummary counts;                // this batch alone
};

// Where a batch's outputs go: storage the caller owns (a response's own fields, say).
class OutputSink {
 public:
  struct Buffers {
    absl::Span<double> values;          // outputs × width
    absl::Span<bool> gimbal_lock;       // one per output, or empty when not asked for
    absl::Span<int64_t> timestamps_ns;  // one per output, or empty when not asked for
  };
  virtual ~OutputSink() = default;
  // Called once per batch before any output is written: room for `outputs` outputs of
  // `width` values, with a gimbal flag each if `gimbal_flags` and a timestamp each if
  // `timestamps`. The converter then writes every element of what it asked for.
  virtual Buffers Reserve(size_t outputs, int width, bool gimbal_flags, bool timestamps) = 0;
  // Called after Reserve when the outputs have derived items (§9): room for one status per
  // output, every element written. A sink that does not keep them returns an empty span.
  virtual absl::Span<DerivedStatus> ReserveDerived(size_t outputs) {
    (void)outputs;
    return {};
  }
};

}  // namespace orient

#endif  // ORIENT_CORE_OUTPUT_H_

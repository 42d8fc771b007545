// StreamConverter: one telemetry stream's state on top of a Converter — continuity,
// timestamps, gaps and resampling onto a fixed time grid.
//
//   ORIENT_ASSIGN_OR_RETURN(StreamConverter s, StreamConverter::Create(converter, options));
//   StreamOutput out;
//   ORIENT_RETURN_IF_ERROR(s.Process(values, timestamps_ns, &out));  // batch after batch
//
// Conventions:
//  - Timestamps are int64 nanoseconds on the client's own clock, passed through unchanged.
//    Within a stream they must increase strictly: a sample whose timestamp is not after the
//    previous good sample's is rejected (kTimestampOutOfOrder) and the stream goes on.
//  - A gap is a step between consecutive good samples larger than max_gap_ns (0: no limit);
//    every gap is reported.
//  - Resampling at F Hz outputs the grid times t_k = round(k·10⁹/F) ns — integer multiples of
//    the period on the timestamps' own clock, so streams from different sources line up —
//    each by Slerp (slerp.h) between the two input samples that bracket it, computed in the
//    `to` frame. Grid points inside a gap are reported as skipped, never invented; so is an
//    interval that would need more than kMaxGridPointsPerInterval points. A grid point is
//    emitted as soon as the input sample after it arrives, so nothing is ever held back and
//    Finish() has nothing left to flush.
//  - Continuity (continuity.h) applies to the outputs, after resampling.
#ifndef ORIENT_CORE_STREAM_H_
#define ORIENT_CORE_STREAM_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "orient/core/continuity.h"
#include "orient/core/convert.h"

namespace orient {

inline constexpr int64_t kMaxGridPointsPerInterval = 1 << 20;

struct StreamOptions {
  bool continuous = false;  // continuity.h
  double resample_hz = 0;   // > 0: resample onto the grid; needs timestamps
  int64_t max_gap_ns = 0;   // > 0: report larger gaps, and never resample across them
};

// Errors (kInvalidArgument) for a negative, NaN or too high (> 1e9 Hz) rate, or a negative gap.
absl::Status ValidateStreamOptions(const StreamOptions& options);

struct Gap {
  int64_t from_ns;                 // the good sample before the gap
  int64_t to_ns;                   // the good sample after it
  int64_t skipped_grid_points;     // resampling: grid points not output (0 otherwise)
};

struct StreamSummary {
  int64_t samples_in = 0;
  int64_t samples_out = 0;
  int64_t errors_by_kind[kSampleErrorKinds] = {};  // indexed by SampleError
  int64_t gimbal_locked = 0;                       // outputs flagged locked
  int64_t gaps = 0;
  int64_t skipped_grid_points = 0;

  int64_t errors() const;
};

// What one Process call produced. Reused from call to call without reallocating.
struct StreamOutput {
  // Output samples: without resampling one per input sample (a rejected one is NaN); with
  // resampling one per grid point reached.
  std::vector<double> values;
  std::vector<int64_t> timestamps_ns;  // one per output (empty without input timestamps)
  std::vector<bool> gimbal_lock;       // one per output
  std::vector<SampleStatus> input_status;  // one per input sample
  std::vector<Gap> gaps;                   // gaps that ended in this batch
  int output_count = 0;

  void Clear();
};

class StreamConverter {
 public:
  static absl::StatusOr<StreamConverter> Create(Converter converter, StreamOptions options);

  // Changes the conversion from the next sample on. Continuity and the interpolation anchor
  // start afresh (the old outputs mean something else); timestamp order and the grid
  // position carry on, so no grid time is output twice.
  void SetConverter(Converter converter);

  // Converts one batch: in holds N·input_width values; timestamps_ns is empty or holds N.
  // Errors (kInvalidArgument), before any state changes: a value count that is not a
  // multiple of the width; a timestamp count other than 0 or N; resampling without
  // timestamps. Bad samples are reported in out->input_status, not as errors.
  absl::Status Process(absl::Span<const double> in, absl::Span<const int64_t> timestamps_ns,
                       StreamOutput* out);

  // Process without resampling, one output per input, written where the caller wants it (a
  // response's own buffers, say): out holds N·output_width values and status N. One pass
  // through the converter; timestamps are checked and gaps found as in Process. Errors: those
  // of Process, and kFailedPrecondition for a stream that resamples (use Process).
  absl::Status ProcessInPlace(absl::Span<const double> in,
                              absl::Span<const int64_t> timestamps_ns, absl::Span<double> out,
                              absl::Span<SampleStatus> status, std::vector<Gap>* gaps);

  const Converter& converter() const { return converter_; }
  const StreamOptions& options() const { return options_; }
  const StreamSummary& summary() const { return summary_; }

 private:
  StreamConverter(Converter converter, StreamOptions options);
  int64_t GridTime(int64_t k) const;
  int64_t FirstGridIndexAtOrAfter(int64_t t) const;
  // The checks both entry points make; returns the sample count.
  absl::StatusOr<size_t> CheckBatch(absl::Span<const double> in,
                                    absl::Span<const int64_t> timestamps_ns) const;
  // Counts one output and, if its status is ok, its gimbal lock, and with continuous unwraps
  // it against the previous one (in place).
  void FinishOutput(absl::Span<double> value, const SampleStatus& status);

  Converter converter_;
  StreamOptions options_;
  Continuity continuity_;
  StreamSummary summary_;
  // Scratch, reused across calls.
  std::vector<double> quats_;
  std::vector<SampleStatus> status_;
  std::vector<double> grid_q_;
  std::vector<SampleStatus> grid_status_;
  // Timestamps and resampling.
  bool has_last_time_ = false;
  int64_t last_time_ns_ = 0;
  bool has_anchor_ = false;   // the last good sample, for interpolation
  int64_t anchor_ns_ = 0;
  double anchor_q_[4] = {1, 0, 0, 0};
  bool has_next_k_ = false;
  int64_t next_k_ = 0;        // the next grid index to output
};

}  // namespace orient

#endif  // ORIENT_CORE_STREAM_H_

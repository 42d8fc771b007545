// StreamConverter: one telemetry stream's state on top of a Converter — continuity,
// timestamps, gaps and resampling onto a fixed time grid.
//
//   ORIENT_ASSIGN_OR_RETURN(StreamConverter s, StreamConverter::Create(converter, options));
//   StreamOutput out;   // or an OutputSink of the caller's, and a BatchReport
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
//    `to` frame; a record's items (docs/conventions.md §8) are interpolated linearly as input
//    and then converted with the interpolated orientation. Grid points inside a gap are reported as
//    skipped, never invented; so is an interval that would need more than kMaxGridPointsPerInterval
//    points. A grid point is emitted as soon as the input sample after it arrives, so nothing is
//    ever held back.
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

// Errors (kInvalidArgument), each naming its field: a negative, NaN or too high (> 1e9 Hz)
// resample_hz, a negative max_gap_ns.
absl::Status ValidateStreamOptions(const StreamOptions& options);

// The running totals of a stream.
using StreamSummary = ConversionSummary;

// What one Process call produced, in vectors of its own (OutputSink's simplest form). Reused
// from call to call without reallocating.
struct StreamOutput {
  // Output samples: without resampling one per input sample (a rejected one is NaN); with
  // resampling one per grid point reached.
  std::vector<double> values;
  std::vector<int64_t> timestamps_ns;      // one per output (empty without input timestamps)
  std::vector<uint8_t> gimbal_lock;        // one per output: 1 if locked
  std::vector<SampleStatus> input_status;  // one per input sample
  std::vector<Gap> gaps;                   // gaps that ended in this batch
  int output_count = 0;

  void Clear();
};

class StreamConverter {
 public:
  // Errors: those of ValidateStreamOptions.
  static absl::StatusOr<StreamConverter> Create(Converter converter, StreamOptions options);

  // Changes the conversion from the next sample on. Continuity and the interpolation anchor
  // start afresh (the old outputs mean something else); timestamp order and the grid
  // position carry on, so no grid time is output twice.
  void SetConverter(Converter converter);

  // Converts one batch: `values` holds N samples of the input width; `timestamps_ns` is empty
  // or holds N. The outputs go into `sink`: one per input sample, or with resampling one per
  // grid point this batch reached, each with its timestamp (when the batch has them) and its
  // gimbal flag (when the output carries them). `report` gets a status per input sample (bad
  // samples are reported there, not as errors), the gaps that ended in this batch and its
  // counts; summary() adds them up. Errors (kInvalidArgument), before any state changes:
  // those of Converter::CheckBatch, and "timestamps_ns: …" for a resampling stream's batch
  // without timestamps.
  absl::Status Process(absl::Span<const double> values, absl::Span<const int64_t> timestamps_ns,
                       OutputSink* sink, BatchReport* report);
  // The same into `out`'s own vectors.
  absl::Status Process(absl::Span<const double> values, absl::Span<const int64_t> timestamps_ns,
                       StreamOutput* out);

  const Converter& converter() const { return converter_; }
  const StreamOptions& options() const { return options_; }
  const StreamSummary& summary() const { return summary_; }

 private:
  StreamConverter(Converter converter, StreamOptions options);
  int64_t GridTime(int64_t k) const;
  int64_t FirstGridIndexAtOrAfter(int64_t t) const;
  // The two paths of Process, for a batch of n samples whose shape is checked.
  void ConvertInPlace(absl::Span<const double> values, absl::Span<const int64_t> timestamps_ns,
                      size_t n, OutputSink* sink, BatchReport* report);
  void Resample(absl::Span<const double> values, absl::Span<const int64_t> timestamps_ns, size_t n,
                OutputSink* sink, BatchReport* report);
  // Counts one output in `counts` and, if its status is ok, its gimbal lock, and with
  // continuous unwraps it against the previous one (in place).
  void FinishOutput(double* value, const SampleStatus& status, ConversionSummary* counts);

  Converter converter_;
  StreamOptions options_;
  Continuity continuity_;
  StreamSummary summary_;
  // Scratch, reused across calls.
  std::vector<double> quats_;
  std::vector<double> grid_q_;
  std::vector<double> grid_items_;  // records: the grid points' interpolated input items
  std::vector<SampleStatus> grid_status_;
  std::vector<int64_t> grid_times_;
  // Timestamps and resampling.
  bool has_last_time_ = false;
  int64_t last_time_ns_ = 0;
  bool has_anchor_ = false;  // the last good sample, for interpolation
  int64_t anchor_ns_ = 0;
  double anchor_q_[4] = {1, 0, 0, 0};
  std::vector<double> anchor_items_;  // records: its input items
  bool has_next_k_ = false;
  int64_t next_k_ = 0;  // the next grid index to output
};

}  // namespace orient

#endif  // ORIENT_CORE_STREAM_H_

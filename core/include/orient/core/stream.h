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
//  - Resampling by `mean` (docs/conventions.md §9) instead gives each grid point t_k the
//    chordal mean of the input samples in [t_k − P/2, t_k + P/2), P = 1/F; a window is output
//    when a sample beyond it arrives, and the last one when the stream ends (Finish).
//  - A derived item (angvel:AXES:derived, §9) is computed for each sample from its neighbours,
//    so each sample is output when its successor arrives (one behind), and the last one by
//    Finish, with a one-sided estimate. With resampling, rates are computed at the input
//    samples and then interpolated onto the grid like any item.
#ifndef ORIENT_CORE_STREAM_H_
#define ORIENT_CORE_STREAM_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "orient/core/continuity.h"
#include "orient/core/convert.h"

namespace orient {

inline constexpr int64_t kMaxGridPointsPerInterval = 1 << 20;

enum class ResampleMethod : uint8_t {
  kSlerp,  // each grid point interpolated between the two samples that bracket it
  kMean,   // each grid point the mean of the samples in its window (§9)
};

struct ResampleMethodInfo {
  ResampleMethod method;
  const char* name;  // "slerp", "mean": the CLI's --resample_method
  bool is_default;
  const char* description;
};
// Every method, the default first.
absl::Span<const ResampleMethodInfo> ResampleMethods();
std::optional<ResampleMethod> ResampleMethodFromName(absl::string_view name);

struct StreamOptions {
  bool continuous = false;  // continuity.h
  double resample_hz = 0;   // > 0: resample onto the grid; needs timestamps
  int64_t max_gap_ns = 0;   // > 0: report larger gaps, and never resample across them
  ResampleMethod resample_method = ResampleMethod::kSlerp;
};

// Errors (kInvalidArgument), each naming its field: a negative, NaN or too high (> 1e9 Hz)
// resample_hz, a negative max_gap_ns, resample_method mean without resample_hz.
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
  std::vector<DerivedStatus> derived;      // one per output with derived items, else empty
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
  // position carry on, so no grid time is output twice. Errors (kInvalidArgument), with no
  // change: an output is pending under the current conversion (has_pending()).
  absl::Status SetConverter(Converter converter);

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

  // Ends the stream: outputs what it still holds — a derived stream's last sample (one-sided),
  // a mean stream's last window — into `sink` (possibly nothing), with `report` as Process
  // gives it (no input samples). Process may not be called after it.
  void Finish(OutputSink* sink, BatchReport* report);
  void Finish(StreamOutput* out);
  // True if an output waits for a later sample or for Finish.
  bool has_pending() const;

  const Converter& converter() const { return converter_; }
  const StreamOptions& options() const { return options_; }
  const StreamSummary& summary() const { return summary_; }

 private:
  StreamConverter(Converter converter, StreamOptions options);
  int64_t GridTime(int64_t k) const;
  int64_t FirstGridIndexAtOrAfter(int64_t t) const;
  // The two paths of Process, for a batch of n samples whose shape is checked: in place (one
  // output per input, converted straight into the sink), or staged — samples decoded, their
  // times checked, rates derived, then output one by one or resampled.
  void ConvertInPlace(absl::Span<const double> values, absl::Span<const int64_t> timestamps_ns,
                      size_t n, OutputSink* sink, BatchReport* report);
  void ProcessStaged(absl::Span<const double> values, absl::Span<const int64_t> timestamps_ns,
                     size_t n, OutputSink* sink, BatchReport* report);
  bool staged() const;
  // Derivation: takes the next input sample (good or not) and stages the one it completes.
  struct Held {
    int64_t t = 0;
    double q[4] = {1, 0, 0, 0};
    std::vector<double> items;
  };
  void Derive(int64_t t, const double* q, const double* items, const SampleStatus& st);
  void StageHeld(const Held& h, const double* omega, DerivedStatus d);
  void StageSample(int64_t t, const double* q, const double* items, const double* omega,
                   DerivedStatus d, const SampleStatus& st);
  void FlushDerivation(bool end);
  // Output of the staged samples: one by one, or onto the grid by slerp or by mean.
  void EmitStaged(bool end, OutputSink* sink, BatchReport* report);
  // Staged sample j, and whether a gap (max_gap_ns) separates it from the one staged before.
  struct Staged {
    int64_t t;
    const double* q;
    const double* items;
    DerivedStatus derived;
    bool gap;
  };
  Staged StagedAt(size_t j) const;
  void Slerp(size_t j, BatchReport* report);
  void Mean(size_t j, BatchReport* report);
  void CloseWindow();
  int64_t WindowStart(int64_t k) const;
  int64_t WindowOf(int64_t t) const;
  // The bounds of the last window WindowOf found (a cache: they never change for a stream).
  mutable bool has_window_bounds_ = false;
  mutable int64_t window_bounds_k_ = 0, window_lo_ = 0, window_hi_ = 0;
  void PushGrid(int64_t t, const double* q, const double* items, DerivedStatus d);
  void WriteOutputs(size_t n, const int64_t* times, const double* q, const double* items,
                    const DerivedStatus* derived, SampleStatus* status, OutputSink* sink,
                    BatchReport* report);
  // Counts one output in `counts` and, if its status is ok, its gimbal lock, and with
  // continuous unwraps it against the previous one (in place).
  void FinishOutput(double* value, const SampleStatus& status, ConversionSummary* counts);

  Converter converter_;
  StreamOptions options_;
  Continuity continuity_;
  StreamSummary summary_;
  size_t item_width_ = 0;  // a staged sample's items: the input's, then a derived body rate
  // The input's covariances (offset among its items, value count): a "not provided" one
  // (first element −1, §8) is never blended with a real one.
  std::vector<std::pair<size_t, size_t>> covariances_;
  void KeepNotProvided(const double* a, const double* b, double* out) const;
  // Scratch, reused across calls.
  std::vector<double> quats_;
  std::vector<double> grid_q_;
  std::vector<double> grid_items_;  // the grid points' interpolated items
  std::vector<SampleStatus> grid_status_;
  std::vector<int64_t> grid_times_;
  std::vector<DerivedStatus> grid_derived_;
  std::vector<double> lerped_;
  // Staged samples of one call: decoded, times checked, rates derived.
  std::vector<int64_t> st_times_;
  std::vector<double> st_q_;
  std::vector<double> st_items_;
  std::vector<DerivedStatus> st_derived_;
  std::vector<SampleStatus> st_status_;
  // Derivation: the good samples of the current run (no gap or bad sample between them),
  // oldest first; the newest waits for its successor.
  Held run_[3];
  int run_count_ = 0;
  bool has_last_staged_ = false;
  int64_t last_staged_ns_ = 0;
  // Mean resampling: the open window's sums.
  bool has_window_ = false;
  int64_t window_k_ = 0;
  double window_m_[16] = {};
  std::vector<double> window_items_;
  double window_rate_[3] = {};
  int64_t window_count_ = 0, window_rates_ = 0;
  std::vector<int64_t> window_covariances_;  // per covariance: the samples that provided it
  DerivedStatus window_derived_ = DerivedStatus::kNone;
  bool finished_ = false;
  // Timestamps and resampling.
  bool has_last_time_ = false;
  int64_t last_time_ns_ = 0;
  bool has_anchor_ = false;  // the last good sample, for interpolation
  int64_t anchor_ns_ = 0;
  double anchor_q_[4] = {1, 0, 0, 0};
  std::vector<double> anchor_items_;  // its items
  DerivedStatus anchor_derived_ = DerivedStatus::kNone;
  bool has_next_k_ = false;
  int64_t next_k_ = 0;  // the next grid index to output
};

}  // namespace orient

#endif  // ORIENT_CORE_STREAM_H_

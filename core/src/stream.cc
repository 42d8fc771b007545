#include "orient/core/stream.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "absl/strings/str_format.h"
#include "orient/base/status_macros.h"
#include "orient/core/slerp.h"

namespace orient {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// StreamOutput as an OutputSink: its own vectors, sized for each batch.
class VectorSink final : public OutputSink {
 public:
  explicit VectorSink(StreamOutput* out) : out_(out) {}
  Buffers Reserve(size_t outputs, int width, bool gimbal_flags, bool timestamps) override {
    out_->values.resize(outputs * width);
    out_->gimbal_lock.assign(outputs, 0);
    out_->timestamps_ns.resize(timestamps ? outputs : 0);
    out_->output_count = static_cast<int>(outputs);
    flag_count_ = gimbal_flags ? outputs : 0;
    flags_ = std::make_unique<bool[]>(flag_count_);
    return {absl::MakeSpan(out_->values), absl::MakeSpan(flags_.get(), flag_count_),
            absl::MakeSpan(out_->timestamps_ns)};
  }
  // The flags as StreamOutput keeps them: a byte each, 0 for an output without flags.
  void Finish() { std::copy(flags_.get(), flags_.get() + flag_count_, out_->gimbal_lock.begin()); }

 private:
  StreamOutput* out_;
  std::unique_ptr<bool[]> flags_;
  size_t flag_count_ = 0;
};

}  // namespace

absl::Status ValidateStreamOptions(const StreamOptions& o) {
  if (!(o.resample_hz >= 0) || o.resample_hz > 1e9) {
    return absl::InvalidArgumentError(
        absl::StrFormat("resample_hz: %g is not 0 (off) or a rate in (0, 1e9] Hz", o.resample_hz));
  }
  if (o.max_gap_ns < 0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("max_gap_ns: %d is not 0 (no limit) or more", o.max_gap_ns));
  }
  return absl::OkStatus();
}

void StreamOutput::Clear() {
  values.clear();
  timestamps_ns.clear();
  gimbal_lock.clear();
  input_status.clear();
  gaps.clear();
  output_count = 0;
}

StreamConverter::StreamConverter(Converter converter, StreamOptions options)
    : converter_(std::move(converter)), options_(options), continuity_(converter_.to()) {}

absl::StatusOr<StreamConverter> StreamConverter::Create(Converter converter,
                                                        StreamOptions options) {
  ORIENT_RETURN_IF_ERROR(ValidateStreamOptions(options));
  return StreamConverter(std::move(converter), options);
}

void StreamConverter::SetConverter(Converter converter) {
  converter_ = std::move(converter);
  continuity_ = Continuity(converter_.to());
  has_anchor_ = false;
}

// t_k = round(k·10⁹/F). long double keeps the 19 digits of an epoch in nanoseconds.
int64_t StreamConverter::GridTime(int64_t k) const {
  return static_cast<int64_t>(
      std::llround(static_cast<long double>(k) * 1e9L / options_.resample_hz));
}

int64_t StreamConverter::FirstGridIndexAtOrAfter(int64_t t) const {
  int64_t k =
      static_cast<int64_t>(std::ceil(static_cast<long double>(t) * options_.resample_hz / 1e9L));
  while (GridTime(k) < t) ++k;
  while (GridTime(k - 1) >= t) --k;
  return k;
}

void StreamConverter::FinishOutput(double* value, const SampleStatus& status,
                                   ConversionSummary* counts) {
  ++counts->samples_out;
  if (!status.ok()) return;
  counts->gimbal_locked += status.gimbal_lock;
  counts->covariances_not_provided += (status.flags & SampleStatus::kCovarianceNotProvided) != 0;
  if (options_.continuous) {  // the orientation's values, at the front of a record
    continuity_.Apply(absl::MakeSpan(value, converter_.output_orientation_width()),
                      status.gimbal_lock);
  }
}

absl::Status StreamConverter::Process(absl::Span<const double> values,
                                      absl::Span<const int64_t> timestamps_ns, OutputSink* sink,
                                      BatchReport* report) {
  ORIENT_ASSIGN_OR_RETURN(const size_t n,
                          converter_.CheckBatch(values.size(), timestamps_ns.size()));
  const bool resampling = options_.resample_hz > 0;
  if (resampling && n > 0 && timestamps_ns.empty()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "timestamps_ns: none for %d samples, but the stream resamples (resample_hz %g) and "
        "needs one timestamp per sample",
        n, options_.resample_hz));
  }
  report->input_status.resize(n);
  report->gaps.clear();
  report->counts = ConversionSummary();
  if (resampling) {
    Resample(values, timestamps_ns, n, sink, report);
  } else {
    ConvertInPlace(values, timestamps_ns, n, sink, report);
  }
  summary_ += report->counts;
  return absl::OkStatus();
}

absl::Status StreamConverter::Process(absl::Span<const double> values,
                                      absl::Span<const int64_t> timestamps_ns, StreamOutput* out) {
  VectorSink sink(out);
  BatchReport report;
  report.input_status = std::move(out->input_status);
  report.gaps = std::move(out->gaps);
  absl::Status s = Process(values, timestamps_ns, &sink, &report);
  out->input_status = std::move(report.input_status);
  out->gaps = std::move(report.gaps);
  if (!s.ok()) {
    out->Clear();
    return s;
  }
  sink.Finish();
  return s;
}

// One output per input, converted straight into the sink in one pass; then the timestamp
// order, gaps and continuity on those outputs.
void StreamConverter::ConvertInPlace(absl::Span<const double> values,
                                     absl::Span<const int64_t> timestamps_ns, size_t n,
                                     OutputSink* sink, BatchReport* report) {
  const int width = converter_.output_width();
  const bool flags = converter_.has_gimbal_flags();
  const bool has_time = !timestamps_ns.empty();
  const OutputSink::Buffers out = sink->Reserve(n, width, flags, has_time);
  SampleStatus* status = report->input_status.data();
  converter_.ConvertChecked(values.data(), n, out.values.data(), status);
  ConversionSummary& counts = report->counts;
  for (size_t i = 0; i < n; ++i) {
    SampleStatus& st = status[i];
    double* value = out.values.data() + i * width;
    if (has_time && st.ok()) {
      const int64_t t = timestamps_ns[i];
      if (has_last_time_ && t <= last_time_ns_) {
        st.error = SampleError::kTimestampOutOfOrder;
        st.detail = static_cast<double>(last_time_ns_ - t);
        st.gimbal_lock = false;
        std::fill(value, value + width, kNaN);
      } else {
        if (has_last_time_ && options_.max_gap_ns > 0 && t - last_time_ns_ > options_.max_gap_ns) {
          report->gaps.push_back({last_time_ns_, t, 0});
          ++counts.gaps;
        }
        last_time_ns_ = t;
        has_last_time_ = true;
      }
    }
    if (!st.ok()) ++counts.errors_by_kind[static_cast<int>(st.error)];
    if (flags) out.gimbal_lock[i] = st.ok() && st.gimbal_lock;
    FinishOutput(value, st, &counts);
  }
  std::copy(timestamps_ns.begin(), timestamps_ns.end(), out.timestamps_ns.begin());
  counts.samples_in = static_cast<int64_t>(n);
}

// Through quaternions: each good input sample completes the grid points before it, by slerp
// from the previous good sample (the anchor); the grid points are then encoded into the sink.
void StreamConverter::Resample(absl::Span<const double> values,
                               absl::Span<const int64_t> timestamps_ns, size_t n, OutputSink* sink,
                               BatchReport* report) {
  SampleStatus* status = report->input_status.data();
  ConversionSummary& counts = report->counts;
  quats_.resize(4 * n);
  converter_.ToQuaternionsChecked(values.data(), n, quats_.data(), status);
  grid_q_.clear();
  grid_items_.clear();
  grid_times_.clear();
  // A record's items are interpolated as input, linearly, between the same two samples.
  const size_t in_width = static_cast<size_t>(converter_.input_width());
  const size_t item_width = static_cast<size_t>(converter_.input_item_width());
  const size_t item_offset = in_width - item_width;
  for (size_t i = 0; i < n; ++i) {
    SampleStatus& st = status[i];
    const int64_t t = timestamps_ns[i];
    if (st.ok() && has_last_time_ && t <= last_time_ns_) {
      st.error = SampleError::kTimestampOutOfOrder;
      st.detail = static_cast<double>(last_time_ns_ - t);
      std::fill(&quats_[4 * i], &quats_[4 * i] + 4, kNaN);
    }
    ++counts.samples_in;
    if (!st.ok()) {
      ++counts.errors_by_kind[static_cast<int>(st.error)];
      continue;
    }
    const double* q = &quats_[4 * i];
    const bool gap =
        has_last_time_ && options_.max_gap_ns > 0 && t - last_time_ns_ > options_.max_gap_ns;
    const int64_t first_at_t = FirstGridIndexAtOrAfter(t);
    if (!has_next_k_) {
      next_k_ = first_at_t;
      has_next_k_ = true;
    }
    const int64_t inside = first_at_t - next_k_;  // grid points strictly before t
    if (has_anchor_ && !gap && inside <= kMaxGridPointsPerInterval) {
      const Quaternion a =
          Quaternion::FromUnitWxyzUnchecked(anchor_q_[0], anchor_q_[1], anchor_q_[2], anchor_q_[3]);
      const Quaternion b = Quaternion::FromUnitWxyzUnchecked(q[0], q[1], q[2], q[3]);
      const double span = static_cast<double>(t - anchor_ns_);
      const double* items = values.data() + i * in_width + item_offset;
      for (; next_k_ < first_at_t; ++next_k_) {
        const int64_t tk = GridTime(next_k_);
        const double f = static_cast<double>(tk - anchor_ns_) / span;
        const Quaternion r = Slerp(a, b, f);
        grid_q_.insert(grid_q_.end(), {r.w(), r.x(), r.y(), r.z()});
        for (size_t k = 0; k < item_width; ++k) {
          grid_items_.push_back(anchor_items_[k] + (items[k] - anchor_items_[k]) * f);
        }
        grid_times_.push_back(tk);
      }
    } else if (inside > 0) {
      // A gap, an interval too long to fill, or no anchor since a spec change.
      if (has_anchor_) {
        report->gaps.push_back({anchor_ns_, t, inside});
        ++counts.gaps;
      }
      counts.skipped_grid_points += inside;
      next_k_ = first_at_t;
    } else if (gap) {
      report->gaps.push_back({anchor_ns_, t, 0});
      ++counts.gaps;
    }
    const double* items = values.data() + i * in_width + item_offset;
    if (GridTime(next_k_) == t) {
      grid_q_.insert(grid_q_.end(), {q[0], q[1], q[2], q[3]});
      grid_items_.insert(grid_items_.end(), items, items + item_width);
      grid_times_.push_back(t);
      ++next_k_;
    }
    anchor_ns_ = t;
    std::copy(q, q + 4, anchor_q_);
    anchor_items_.assign(items, items + item_width);
    has_anchor_ = true;
    last_time_ns_ = t;
    has_last_time_ = true;
  }

  const size_t outputs = grid_times_.size();
  const int width = converter_.output_width();
  const bool flags = converter_.has_gimbal_flags();
  const OutputSink::Buffers out = sink->Reserve(outputs, width, flags, /*timestamps=*/true);
  grid_status_.assign(outputs, SampleStatus());
  if (converter_.is_record()) {
    converter_.FromRecordsChecked(grid_q_.data(), grid_items_.data(), outputs, out.values.data(),
                                  grid_status_.data());
  } else {
    converter_.FromQuaternionsChecked(grid_q_.data(), outputs, out.values.data(),
                                      grid_status_.data());
  }
  for (size_t i = 0; i < outputs; ++i) {
    if (flags) out.gimbal_lock[i] = grid_status_[i].gimbal_lock;
    FinishOutput(out.values.data() + i * width, grid_status_[i], &counts);
  }
  std::copy(grid_times_.begin(), grid_times_.end(), out.timestamps_ns.begin());
}

}  // namespace orient

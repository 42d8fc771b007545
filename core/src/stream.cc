#include "orient/core/stream.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_format.h"
#include "orient/core/slerp.h"

namespace orient {

absl::Status ValidateStreamOptions(const StreamOptions& o) {
  if (!(o.resample_hz >= 0) || o.resample_hz > 1e9) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "resample_hz %g: expected 0 (off) or a rate in (0, 1e9] Hz", o.resample_hz));
  }
  if (o.max_gap_ns < 0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("max_gap_ns %d: expected 0 (no limit) or more", o.max_gap_ns));
  }
  return absl::OkStatus();
}

int64_t StreamSummary::errors() const {
  int64_t n = 0;
  for (int64_t e : errors_by_kind) n += e;
  return n;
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
    : converter_(std::move(converter)),
      options_(options),
      continuity_(converter_.to()) {}

absl::StatusOr<StreamConverter> StreamConverter::Create(Converter converter,
                                                        StreamOptions options) {
  absl::Status s = ValidateStreamOptions(options);
  if (!s.ok()) return s;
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
  int64_t k = static_cast<int64_t>(
      std::ceil(static_cast<long double>(t) * options_.resample_hz / 1e9L));
  while (GridTime(k) < t) ++k;
  while (GridTime(k - 1) >= t) --k;
  return k;
}

absl::StatusOr<size_t> StreamConverter::CheckBatch(
    absl::Span<const double> in, absl::Span<const int64_t> timestamps_ns) const {
  const int width = converter_.input_width();
  if (in.size() % width != 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "expected a multiple of %d values (spec '%s'), got %d", width,
        FormatSpec(converter_.from()), in.size()));
  }
  const size_t n = in.size() / width;
  if (!timestamps_ns.empty() && timestamps_ns.size() != n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "expected %d timestamps (one per sample) or none, got %d", n, timestamps_ns.size()));
  }
  if (options_.resample_hz > 0 && n > 0 && timestamps_ns.empty()) {
    return absl::InvalidArgumentError("resampling needs a timestamp on every sample");
  }
  return n;
}

void StreamConverter::FinishOutput(absl::Span<double> value, const SampleStatus& status) {
  ++summary_.samples_out;
  if (!status.ok()) return;
  summary_.gimbal_locked += status.gimbal_lock;
  if (options_.continuous) continuity_.Apply(value, status.gimbal_lock);
}

absl::Status StreamConverter::ProcessInPlace(absl::Span<const double> in,
                                             absl::Span<const int64_t> timestamps_ns,
                                             absl::Span<double> out,
                                             absl::Span<SampleStatus> status,
                                             std::vector<Gap>* gaps) {
  if (options_.resample_hz > 0) {
    return absl::FailedPreconditionError("ProcessInPlace: the stream resamples; use Process");
  }
  absl::StatusOr<size_t> count = CheckBatch(in, timestamps_ns);
  if (!count.ok()) return count.status();
  const size_t n = *count;
  absl::Status s = converter_.ConvertBatch(in, out, status);
  if (!s.ok()) return s;
  const int width = converter_.output_width();
  const bool has_time = !timestamps_ns.empty();
  for (size_t i = 0; i < n; ++i) {
    SampleStatus& st = status[i];
    if (has_time && st.ok()) {
      const int64_t t = timestamps_ns[i];
      if (has_last_time_ && t <= last_time_ns_) {
        st.error = SampleError::kTimestampOutOfOrder;
        st.detail = static_cast<double>(last_time_ns_ - t);
        st.gimbal_lock = false;
        for (int k = 0; k < width; ++k) {
          out[i * width + k] = std::numeric_limits<double>::quiet_NaN();
        }
      } else {
        if (has_last_time_ && options_.max_gap_ns > 0 && t - last_time_ns_ > options_.max_gap_ns) {
          gaps->push_back({last_time_ns_, t, 0});
          ++summary_.gaps;
        }
        last_time_ns_ = t;
        has_last_time_ = true;
      }
    }
    if (!st.ok()) ++summary_.errors_by_kind[static_cast<int>(st.error)];
    FinishOutput(out.subspan(i * width, width), st);
  }
  summary_.samples_in += static_cast<int64_t>(n);
  return absl::OkStatus();
}

absl::Status StreamConverter::Process(absl::Span<const double> in,
                                      absl::Span<const int64_t> timestamps_ns,
                                      StreamOutput* out) {
  absl::StatusOr<size_t> count = CheckBatch(in, timestamps_ns);
  if (!count.ok()) return count.status();
  const size_t n = *count;
  out->Clear();
  if (options_.resample_hz == 0) {
    // One output per input: one pass, straight into the output.
    out->values.resize(n * converter_.output_width());
    out->input_status.resize(n);
    absl::Status s = ProcessInPlace(in, timestamps_ns, absl::MakeSpan(out->values),
                                    absl::MakeSpan(out->input_status), &out->gaps);
    if (!s.ok()) return s;
    out->timestamps_ns.assign(timestamps_ns.begin(), timestamps_ns.end());
    out->gimbal_lock.resize(n);
    for (size_t i = 0; i < n; ++i) {
      out->gimbal_lock[i] = out->input_status[i].ok() && out->input_status[i].gimbal_lock;
    }
    out->output_count = static_cast<int>(n);
    return absl::OkStatus();
  }

  // Resampling: through quaternions, interpolated onto the grid between the two halves.
  quats_.resize(4 * n);
  status_.resize(n);
  absl::Status s = converter_.ToQuaternions(in, absl::MakeSpan(quats_), absl::MakeSpan(status_));
  if (!s.ok()) return s;
  grid_q_.clear();
  grid_status_.clear();
  for (size_t i = 0; i < n; ++i) {
    SampleStatus& st = status_[i];
    const int64_t t = timestamps_ns[i];
    if (st.ok() && has_last_time_ && t <= last_time_ns_) {
      st.error = SampleError::kTimestampOutOfOrder;
      st.detail = static_cast<double>(last_time_ns_ - t);
      for (int k = 0; k < 4; ++k) quats_[4 * i + k] = std::numeric_limits<double>::quiet_NaN();
    }
    ++summary_.samples_in;
    if (!st.ok()) {
      ++summary_.errors_by_kind[static_cast<int>(st.error)];
      continue;
    }
    const double* q = &quats_[4 * i];
    const bool gap = has_last_time_ && options_.max_gap_ns > 0 &&
                     t - last_time_ns_ > options_.max_gap_ns;
    const int64_t first_at_t = FirstGridIndexAtOrAfter(t);
    if (!has_next_k_) {
      next_k_ = first_at_t;
      has_next_k_ = true;
    }
    const int64_t inside = first_at_t - next_k_;  // grid points strictly before t
    if (has_anchor_ && !gap && inside <= kMaxGridPointsPerInterval) {
      const Quaternion a = Quaternion::FromUnitWxyzUnchecked(anchor_q_[0], anchor_q_[1],
                                                             anchor_q_[2], anchor_q_[3]);
      const Quaternion b = Quaternion::FromUnitWxyzUnchecked(q[0], q[1], q[2], q[3]);
      const double span = static_cast<double>(t - anchor_ns_);
      for (; next_k_ < first_at_t; ++next_k_) {
        const int64_t tk = GridTime(next_k_);
        const Quaternion r = Slerp(a, b, static_cast<double>(tk - anchor_ns_) / span);
        grid_q_.insert(grid_q_.end(), {r.w(), r.x(), r.y(), r.z()});
        out->timestamps_ns.push_back(tk);
      }
    } else if (inside > 0) {
      // A gap, an interval too long to fill, or no anchor since a spec change.
      if (has_anchor_) {
        out->gaps.push_back({anchor_ns_, t, inside});
        ++summary_.gaps;
      }
      summary_.skipped_grid_points += inside;
      next_k_ = first_at_t;
    } else if (gap) {
      out->gaps.push_back({anchor_ns_, t, 0});
      ++summary_.gaps;
    }
    if (GridTime(next_k_) == t) {
      grid_q_.insert(grid_q_.end(), {q[0], q[1], q[2], q[3]});
      out->timestamps_ns.push_back(t);
      ++next_k_;
    }
    anchor_ns_ = t;
    for (int k = 0; k < 4; ++k) anchor_q_[k] = q[k];
    has_anchor_ = true;
    last_time_ns_ = t;
    has_last_time_ = true;
  }
  grid_status_.assign(grid_q_.size() / 4, SampleStatus());

  const size_t outputs = grid_status_.size();
  const int width = converter_.output_width();
  out->values.resize(outputs * width);
  s = converter_.FromQuaternions(grid_q_, absl::MakeSpan(out->values),
                                 absl::MakeSpan(grid_status_));
  if (!s.ok()) return s;
  out->gimbal_lock.resize(outputs);
  for (size_t i = 0; i < outputs; ++i) {
    out->gimbal_lock[i] = grid_status_[i].gimbal_lock;
    FinishOutput(absl::MakeSpan(out->values).subspan(i * width, width), grid_status_[i]);
  }
  out->output_count = static_cast<int>(outputs);
  out->input_status.assign(status_.begin(), status_.end());
  return absl::OkStatus();
}

}  // namespace orient

#include "core/stream.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_format.h"
#include "core/slerp.h"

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

absl::Status StreamConverter::Process(absl::Span<const double> in,
                                      absl::Span<const int64_t> timestamps_ns,
                                      StreamOutput* out) {
  const int width = converter_.input_width();
  if (in.size() % width != 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "expected a multiple of %d values (spec '%s'), got %d", width,
        FormatSpec(converter_.from()), in.size()));
  }
  const size_t n = in.size() / width;
  const bool has_time = !timestamps_ns.empty();
  if (has_time && timestamps_ns.size() != n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "expected %d timestamps (one per sample) or none, got %d", n, timestamps_ns.size()));
  }
  const bool resampling = options_.resample_hz > 0;
  if (resampling && n > 0 && !has_time) {
    return absl::InvalidArgumentError("resampling needs a timestamp on every sample");
  }
  out->Clear();
  quats_.resize(4 * n);
  status_.resize(n);
  absl::Status s = converter_.ToQuaternions(in, absl::MakeSpan(quats_), absl::MakeSpan(status_));
  if (!s.ok()) return s;

  // The quaternions to encode, their timestamps, and their statuses.
  std::vector<double>& q_out = resampling ? grid_q_ : quats_;
  std::vector<SampleStatus>& st_out = resampling ? grid_status_ : status_;
  if (resampling) {
    grid_q_.clear();
    grid_status_.clear();
  }
  for (size_t i = 0; i < n; ++i) {
    SampleStatus& st = status_[i];
    const int64_t t = has_time ? timestamps_ns[i] : 0;
    if (st.ok() && has_time && has_last_time_ && t <= last_time_ns_) {
      st.error = SampleError::kTimestampOutOfOrder;
      st.detail = static_cast<double>(last_time_ns_ - t);
      for (int k = 0; k < 4; ++k) quats_[4 * i + k] = std::numeric_limits<double>::quiet_NaN();
    }
    ++summary_.samples_in;
    if (!st.ok()) {
      ++summary_.errors_by_kind[static_cast<int>(st.error)];
      if (!resampling && has_time) out->timestamps_ns.push_back(t);
      continue;
    }
    const double* q = &quats_[4 * i];
    const bool gap = has_time && has_last_time_ && options_.max_gap_ns > 0 &&
                     t - last_time_ns_ > options_.max_gap_ns;
    if (!resampling) {
      if (gap) {
        out->gaps.push_back({last_time_ns_, t, 0});
        ++summary_.gaps;
      }
      if (has_time) out->timestamps_ns.push_back(t);
    } else {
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
    }
    if (has_time) {
      last_time_ns_ = t;
      has_last_time_ = true;
    }
  }
  if (resampling) grid_status_.assign(grid_q_.size() / 4, SampleStatus());

  const size_t outputs = q_out.size() / 4;
  const int out_width = converter_.output_width();
  out->values.resize(outputs * out_width);
  s = converter_.FromQuaternions(q_out, absl::MakeSpan(out->values), absl::MakeSpan(st_out));
  if (!s.ok()) return s;
  out->gimbal_lock.resize(outputs);
  for (size_t i = 0; i < outputs; ++i) {
    const bool locked = st_out[i].ok() && st_out[i].gimbal_lock;
    out->gimbal_lock[i] = locked;
    if (!st_out[i].ok()) continue;
    summary_.gimbal_locked += locked;
    if (options_.continuous) {
      continuity_.Apply(absl::MakeSpan(out->values).subspan(i * out_width, out_width), locked);
    }
  }
  out->output_count = static_cast<int>(outputs);
  summary_.samples_out += static_cast<int64_t>(outputs);
  out->input_status.assign(status_.begin(), status_.end());
  return absl::OkStatus();
}

}  // namespace orient

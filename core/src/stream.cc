#include "orient/core/stream.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "absl/strings/str_format.h"
#include "internal/derive.h"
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
    out_->derived.clear();
    out_->gimbal_lock.assign(outputs, 0);
    out_->timestamps_ns.resize(timestamps ? outputs : 0);
    out_->output_count = static_cast<int>(outputs);
    flag_count_ = gimbal_flags ? outputs : 0;
    flags_ = std::make_unique<bool[]>(flag_count_);
    return {absl::MakeSpan(out_->values), absl::MakeSpan(flags_.get(), flag_count_),
            absl::MakeSpan(out_->timestamps_ns)};
  }
  // The flags as StreamOutput keeps them: a byte each, 0 for an output without flags.
  absl::Span<DerivedStatus> ReserveDerived(size_t outputs) override {
    out_->derived.resize(outputs);
    return absl::MakeSpan(out_->derived);
  }
  void Finish() { std::copy(flags_.get(), flags_.get() + flag_count_, out_->gimbal_lock.begin()); }

 private:
  StreamOutput* out_;
  std::unique_ptr<bool[]> flags_;
  size_t flag_count_ = 0;
};

}  // namespace

namespace {

constexpr ResampleMethodInfo kResampleMethods[] = {
    {ResampleMethod::kSlerp, "slerp", true,
     "Each grid point interpolated between the two samples that bracket it (slerp; items "
     "linearly)."},
    {ResampleMethod::kMean, "mean", false,
     "Each grid point t_k the chordal L2 mean of the samples in [t_k - P/2, t_k + P/2), "
     "P = 1/resample_hz (items averaged): decimation without aliasing."},
};

}  // namespace

absl::Span<const ResampleMethodInfo> ResampleMethods() { return kResampleMethods; }

std::optional<ResampleMethod> ResampleMethodFromName(absl::string_view name) {
  for (const ResampleMethodInfo& m : kResampleMethods) {
    if (name == m.name) return m.method;
  }
  return std::nullopt;
}

absl::Status ValidateStreamOptions(const StreamOptions& o) {
  if (!(o.resample_hz >= 0) || o.resample_hz > 1e9) {
    return absl::InvalidArgumentError(
        absl::StrFormat("resample_hz: %g is not 0 (off) or a rate in (0, 1e9] Hz", o.resample_hz));
  }
  if (o.max_gap_ns < 0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("max_gap_ns: %d is not 0 (no limit) or more", o.max_gap_ns));
  }
  if (o.resample_method == ResampleMethod::kMean && o.resample_hz == 0) {
    return absl::InvalidArgumentError(
        "resample_method: mean averages onto a grid, which needs resample_hz > 0");
  }
  if (o.resample_method != ResampleMethod::kSlerp && o.resample_method != ResampleMethod::kMean) {
    return absl::InvalidArgumentError(absl::StrFormat("resample_method: %d is not a known value",
                                                      static_cast<int>(o.resample_method)));
  }
  return absl::OkStatus();
}

void StreamOutput::Clear() {
  values.clear();
  timestamps_ns.clear();
  gimbal_lock.clear();
  derived.clear();
  input_status.clear();
  gaps.clear();
  output_count = 0;
}

// The item width of a staged sample: the input's items, and a body rate when derived.
size_t StagedItemWidth(const Converter& c) {
  return static_cast<size_t>(c.input_item_width()) + (c.has_derived() ? 3 : 0);
}

std::vector<std::pair<size_t, size_t>> Covariances(const Converter& c) {
  std::vector<std::pair<size_t, size_t>> out;
  const int orientation = OrientationValueCount(c.from());
  for (const RecordItem& item : RecordItems(c.from())) {
    if (item.kind == ItemKind::kCovariance || item.kind == ItemKind::kCovariance6) {
      out.emplace_back(item.offset - orientation, item.width);
    }
  }
  return out;
}

StreamConverter::StreamConverter(Converter converter, StreamOptions options)
    : converter_(std::move(converter)),
      options_(options),
      continuity_(converter_.to()),
      item_width_(StagedItemWidth(converter_)),
      covariances_(Covariances(converter_)) {}

absl::StatusOr<StreamConverter> StreamConverter::Create(Converter converter,
                                                        StreamOptions options) {
  ORIENT_RETURN_IF_ERROR(ValidateStreamOptions(options));
  return StreamConverter(std::move(converter), options);
}

absl::Status StreamConverter::SetConverter(Converter converter) {
  if (has_pending()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the stream holds an output pending under its specs '", converter_.from_text(), "' -> '",
        converter_.to_text(),
        "' (a derived item waits for the next sample, a mean window for its end): such a "
        "stream keeps its specs; open a new stream for new ones"));
  }
  converter_ = std::move(converter);
  continuity_ = Continuity(converter_.to());
  item_width_ = StagedItemWidth(converter_);
  covariances_ = Covariances(converter_);
  has_anchor_ = false;
  return absl::OkStatus();
}

bool StreamConverter::has_pending() const { return run_count_ > 0 || has_window_; }

bool StreamConverter::staged() const {
  return options_.resample_hz > 0 || converter_.has_derived();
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
  if (finished_) return absl::FailedPreconditionError("the stream has ended (Finish)");
  ORIENT_ASSIGN_OR_RETURN(const size_t n,
                          converter_.CheckBatch(values.size(), timestamps_ns.size()));
  const bool resampling = options_.resample_hz > 0;
  if (resampling && n > 0 && timestamps_ns.empty()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "timestamps_ns: none for %d samples, but the stream resamples (resample_hz %g) and "
        "needs one timestamp per sample",
        n, options_.resample_hz));
  }
  if (converter_.has_derived() && n > 0 && timestamps_ns.empty()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "timestamps_ns: none for %d samples, but to spec '%s' derives an item from the "
        "samples' times and needs one timestamp per sample",
        n, converter_.to_text()));
  }
  report->input_status.resize(n);
  report->gaps.clear();
  report->counts = ConversionSummary();
  if (staged()) {
    ProcessStaged(values, timestamps_ns, n, sink, report);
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

// Staged: every sample decoded to its quaternion in `to`'s frame (items checked), its time
// checked; then derived (one behind) or staged at once; then output.
void StreamConverter::ProcessStaged(absl::Span<const double> values,
                                    absl::Span<const int64_t> timestamps_ns, size_t n,
                                    OutputSink* sink, BatchReport* report) {
  SampleStatus* status = report->input_status.data();
  ConversionSummary& counts = report->counts;
  quats_.resize(4 * n);
  converter_.ToQuaternionsChecked(values.data(), n, quats_.data(), status);
  st_times_.clear(), st_q_.clear(), st_items_.clear(), st_derived_.clear(), st_status_.clear();
  const size_t in_width = static_cast<size_t>(converter_.input_width());
  const size_t offset = in_width - static_cast<size_t>(converter_.input_item_width());
  const bool derived = converter_.has_derived();
  for (size_t i = 0; i < n; ++i) {
    SampleStatus& st = status[i];
    const int64_t t = timestamps_ns.empty() ? 0 : timestamps_ns[i];
    double* q = &quats_[4 * i];
    if (st.ok() && has_last_time_ && t <= last_time_ns_) {
      st.error = SampleError::kTimestampOutOfOrder;
      st.detail = static_cast<double>(last_time_ns_ - t);
      std::fill(q, q + 4, kNaN);
    }
    ++counts.samples_in;
    const double* items = values.data() + i * in_width + offset;
    if (!st.ok()) {
      ++counts.errors_by_kind[static_cast<int>(st.error)];
    } else if (derived && options_.resample_hz <= 0 && has_last_time_ && options_.max_gap_ns > 0 &&
               t - last_time_ns_ > options_.max_gap_ns) {
      report->gaps.push_back({last_time_ns_, t, 0});  // resampling reports its own gaps
      ++counts.gaps;
    }
    if (st.ok()) last_time_ns_ = t, has_last_time_ = true;
    if (derived) {
      Derive(t, q, items, st);
    } else if (st.ok()) {
      StageSample(t, q, items, nullptr, DerivedStatus::kNone, st);
    }
  }
  EmitStaged(/*end=*/false, sink, report);
}

void StreamConverter::StageSample(int64_t t, const double* q, const double* items,
                                  const double* omega, DerivedStatus d, const SampleStatus& st) {
  st_times_.push_back(t);
  st_q_.insert(st_q_.end(), q, q + 4);
  const size_t input_items = static_cast<size_t>(converter_.input_item_width());
  st_items_.insert(st_items_.end(), items, items + input_items);
  if (converter_.has_derived()) {
    for (int c = 0; c < 3; ++c) st_items_.push_back(omega != nullptr ? omega[c] : kNaN);
  }
  st_derived_.push_back(d);
  st_status_.push_back(st);
}

void StreamConverter::StageHeld(const Held& h, const double* omega, DerivedStatus d) {
  StageSample(h.t, h.q, h.items.data(), omega, d, SampleStatus());
}

// Each good sample completes the one before it: its rate needs both neighbours (§9).
void StreamConverter::Derive(int64_t t, const double* q, const double* items,
                             const SampleStatus& st) {
  if (!st.ok()) {
    FlushDerivation(/*end=*/false);  // a neighbour that is bad: no rate
    if (options_.resample_hz <= 0) StageSample(t, q, items, nullptr, DerivedStatus::kNone, st);
    return;
  }
  if (run_count_ > 0 && options_.max_gap_ns > 0 &&
      t - run_[run_count_ - 1].t > options_.max_gap_ns) {
    FlushDerivation(/*end=*/false);  // either side of a gap: no rate
  }
  if (run_count_ > 0) {
    const Held& k = run_[run_count_ - 1];
    double omega[3];
    if (run_count_ >= 2) {
      const Held& before = run_[run_count_ - 2];
      internal::QuadraticRate(k.q, before.q, static_cast<double>(before.t - k.t) * 1e-9, q,
                              static_cast<double>(t - k.t) * 1e-9, omega);
      StageHeld(k, omega, DerivedStatus::kCentred);
    } else {
      StageHeld(k, nullptr, DerivedStatus::kUnavailable);  // the first of its run
    }
  }
  if (run_count_ == 3) {
    std::swap(run_[0], run_[1]);
    std::swap(run_[1], run_[2]);
    run_count_ = 2;
  }
  Held& h = run_[run_count_++];
  h.t = t;
  std::copy(q, q + 4, h.q);
  h.items.assign(items, items + converter_.input_item_width());
}

// Stages the sample still waiting for its successor: at the end of the stream one-sided, from
// its predecessors; otherwise (a gap or a bad sample follows) without a rate.
void StreamConverter::FlushDerivation(bool end) {
  if (run_count_ == 0) return;
  const Held& k = run_[run_count_ - 1];
  double omega[3];
  const auto dt = [&](const Held& h) { return static_cast<double>(h.t - k.t) * 1e-9; };
  if (end && run_count_ >= 3) {
    const Held& a = run_[run_count_ - 2];
    const Held& b = run_[run_count_ - 3];
    internal::QuadraticRate(k.q, a.q, dt(a), b.q, dt(b), omega);
    StageHeld(k, omega, DerivedStatus::kOneSided);
  } else if (end && run_count_ == 2) {
    const Held& a = run_[0];
    internal::LinearRate(k.q, a.q, dt(a), omega);
    StageHeld(k, omega, DerivedStatus::kOneSided);
  } else {
    StageHeld(k, nullptr, DerivedStatus::kUnavailable);
  }
  run_count_ = 0;
}

void StreamConverter::EmitStaged(bool end, OutputSink* sink, BatchReport* report) {
  const size_t n = st_times_.size();
  if (options_.resample_hz <= 0) {
    WriteOutputs(n, st_times_.data(), st_q_.data(), st_items_.data(), st_derived_.data(),
                 st_status_.data(), sink, report);
    return;
  }
  grid_q_.clear(), grid_items_.clear(), grid_times_.clear(), grid_derived_.clear();
  const bool mean = options_.resample_method == ResampleMethod::kMean;
  for (size_t j = 0; j < n; ++j) mean ? Mean(j, report) : Slerp(j, report);
  if (end && mean) CloseWindow();
  grid_status_.assign(grid_times_.size(), SampleStatus());
  WriteOutputs(grid_times_.size(), grid_times_.data(), grid_q_.data(), grid_items_.data(),
               grid_derived_.data(), grid_status_.data(), sink, report);
}

// Between a covariance not provided and any other, the interpolation is not provided.
void StreamConverter::KeepNotProvided(const double* a, const double* b, double* out) const {
  for (const auto& [offset, width] : covariances_) {
    const double* from = a[offset] == -1 ? a : (b[offset] == -1 ? b : nullptr);
    if (from != nullptr) std::copy(from + offset, from + offset + width, out + offset);
  }
}

void StreamConverter::PushGrid(int64_t t, const double* q, const double* items, DerivedStatus d) {
  grid_times_.push_back(t);
  grid_q_.insert(grid_q_.end(), q, q + 4);
  grid_items_.insert(grid_items_.end(), items, items + item_width_);
  grid_derived_.push_back(d);
}

StreamConverter::Staged StreamConverter::StagedAt(size_t j) const {
  const int64_t t = st_times_[j];
  const bool gap =
      has_last_staged_ && options_.max_gap_ns > 0 && t - last_staged_ns_ > options_.max_gap_ns;
  return {t, &st_q_[4 * j], st_items_.data() + j * item_width_, st_derived_[j], gap};
}

// Staged sample j completes the grid points before it, by slerp from the previous one (the
// anchor), its items linearly.
void StreamConverter::Slerp(size_t j, BatchReport* report) {
  ConversionSummary& counts = report->counts;
  const auto [t, q, items, d, gap] = StagedAt(j);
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
    std::vector<double>& lerped = lerped_;
    lerped.resize(item_width_);
    for (; next_k_ < first_at_t; ++next_k_) {
      const int64_t tk = GridTime(next_k_);
      const double f = static_cast<double>(tk - anchor_ns_) / span;
      const Quaternion r = orient::Slerp(a, b, f);
      const double rq[4] = {r.w(), r.x(), r.y(), r.z()};
      for (size_t k = 0; k < item_width_; ++k) {
        lerped[k] = anchor_items_[k] + (items[k] - anchor_items_[k]) * f;
      }
      KeepNotProvided(anchor_items_.data(), items, lerped.data());
      PushGrid(tk, rq, lerped.data(), std::max(anchor_derived_, d));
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
  if (GridTime(next_k_) == t) {
    PushGrid(t, q, items, d);
    ++next_k_;
  }
  anchor_ns_ = t;
  std::copy(q, q + 4, anchor_q_);
  anchor_items_.assign(items, items + item_width_);
  anchor_derived_ = d;
  has_anchor_ = true;
  last_staged_ns_ = t;
  has_last_staged_ = true;
}

// The window of grid point k is [L(k), L(k + 1)), L(k) halfway between t_{k−1} and t_k: the
// windows tile the time line, whatever the rounding of the grid times.
int64_t StreamConverter::WindowStart(int64_t k) const {
  const int64_t a = GridTime(k - 1), b = GridTime(k);
  return b - (b - a) / 2;
}

int64_t StreamConverter::WindowOf(int64_t t) const {
  // Most samples fall in the window of the one before: its bounds are kept.
  if (has_window_bounds_ && t >= window_lo_ && t < window_hi_) return window_bounds_k_;
  int64_t k =
      static_cast<int64_t>(std::llround(static_cast<long double>(t) * options_.resample_hz / 1e9L));
  while (t >= WindowStart(k + 1)) ++k;
  while (t < WindowStart(k)) --k;
  window_bounds_k_ = k;
  window_lo_ = WindowStart(k);
  window_hi_ = WindowStart(k + 1);
  has_window_bounds_ = true;
  return k;
}

// Staged sample j joins the window its time falls in; a sample beyond the open window closes
// it. Empty windows are skipped grid points, and a window never spans a gap.
void StreamConverter::Mean(size_t j, BatchReport* report) {
  ConversionSummary& counts = report->counts;
  const auto [t, q, items, d, gap] = StagedAt(j);
  const int64_t k = WindowOf(t);
  if (!has_next_k_) {
    next_k_ = k;
    has_next_k_ = true;
  }
  if (has_window_ && (k != window_k_ || gap)) CloseWindow();
  const int64_t skipped = std::max<int64_t>(0, k - next_k_);
  if (has_last_staged_ && (gap || skipped > 0)) {
    report->gaps.push_back({last_staged_ns_, t, skipped});
    ++counts.gaps;
    counts.skipped_grid_points += skipped;
  }
  last_staged_ns_ = t;
  has_last_staged_ = true;
  if (k < next_k_) return;  // its window was answered before a gap inside it: not averaged
  next_k_ = k;
  if (!has_window_) {
    has_window_ = true;
    window_k_ = k;
    std::fill(window_m_, window_m_ + 16, 0.0);
    window_items_.assign(item_width_, 0.0);
    std::fill(window_rate_, window_rate_ + 3, 0.0);
    window_count_ = window_rates_ = 0;
    window_covariances_.assign(covariances_.size(), 0);
    window_derived_ = DerivedStatus::kNone;
  }
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) window_m_[4 * r + c] += q[r] * q[c];
  }
  const size_t input_items = static_cast<size_t>(converter_.input_item_width());
  for (size_t c = 0; c < covariances_.size(); ++c) {
    const auto& [offset, width] = covariances_[c];
    double* sum = window_items_.data() + offset;
    if (items[offset] != -1) {
      if (window_covariances_[c]++ == 0) std::fill(sum, sum + width, 0.0);
      for (size_t e = 0; e < width; ++e) sum[e] += items[offset + e];
    } else if (window_covariances_[c] == 0) {
      std::copy(items + offset, items + offset + width, sum);  // not provided, so far
    }
  }
  for (size_t c = 0, next = 0; c < input_items; ++c) {
    if (next < covariances_.size() && c == covariances_[next].first) {
      c += covariances_[next++].second - 1;  // summed above
      continue;
    }
    window_items_[c] += items[c];
  }
  ++window_count_;
  if (converter_.has_derived() && d != DerivedStatus::kUnavailable) {
    for (int c = 0; c < 3; ++c) window_rate_[c] += items[input_items + c];
    ++window_rates_;
    window_derived_ = std::max(window_derived_, d);
  }
}

void StreamConverter::CloseWindow() {
  if (!has_window_) return;
  double q[4];
  internal::ChordalMean(window_m_, q);
  const size_t input_items = static_cast<size_t>(converter_.input_item_width());
  for (size_t c = 0, next = 0; c < input_items; ++c) {
    if (next < covariances_.size() && c == covariances_[next].first) {
      const auto [offset, width] = covariances_[next];
      const int64_t provided = window_covariances_[next++];
      for (size_t e = 0; provided > 0 && e < width; ++e) {
        window_items_[offset + e] /= static_cast<double>(provided);
      }
      c += width - 1;
      continue;
    }
    window_items_[c] /= static_cast<double>(window_count_);
  }
  DerivedStatus d = DerivedStatus::kNone;
  if (converter_.has_derived()) {
    for (int c = 0; c < 3; ++c) {
      window_items_[input_items + c] =
          window_rates_ > 0 ? window_rate_[c] / static_cast<double>(window_rates_) : kNaN;
    }
    d = window_rates_ > 0 ? window_derived_ : DerivedStatus::kUnavailable;
  }
  PushGrid(GridTime(window_k_), q, window_items_.data(), d);
  next_k_ = window_k_ + 1;
  has_window_ = false;
}

// Converts n staged samples or grid points (quaternions in `to`'s frame and items as input)
// into the sink, with their derived items, flags and counts.
void StreamConverter::WriteOutputs(size_t n, const int64_t* times, const double* q,
                                   const double* items, const DerivedStatus* derived,
                                   SampleStatus* status, OutputSink* sink, BatchReport* report) {
  const int width = converter_.output_width();
  const bool flags = converter_.has_gimbal_flags();
  const bool has_derived = converter_.has_derived();
  const OutputSink::Buffers out = sink->Reserve(n, width, flags, /*timestamps=*/true);
  const absl::Span<DerivedStatus> statuses =
      has_derived ? sink->ReserveDerived(n) : absl::Span<DerivedStatus>();
  if (converter_.is_record()) {
    converter_.FromRecordsChecked(q, items, item_width_, n, out.values.data(), status);
  } else {
    converter_.FromQuaternionsChecked(q, n, out.values.data(), status);
  }
  ConversionSummary& counts = report->counts;
  const size_t input_items = static_cast<size_t>(converter_.input_item_width());
  for (size_t i = 0; i < n; ++i) {
    double* value = out.values.data() + i * width;
    const bool ok = status[i].ok();
    if (has_derived) {
      const DerivedStatus d = ok ? derived[i] : DerivedStatus::kUnavailable;
      if (ok && d != DerivedStatus::kUnavailable) {
        converter_.WriteDerivedChecked(items + i * item_width_ + input_items, q + 4 * i, value);
      }
      if (!statuses.empty()) statuses[i] = d;
      counts.derived_one_sided += ok && d == DerivedStatus::kOneSided;
      counts.derived_unavailable += ok && d == DerivedStatus::kUnavailable;
    }
    if (flags) out.gimbal_lock[i] = ok && status[i].gimbal_lock;
    FinishOutput(value, status[i], &counts);
  }
  std::copy(times, times + n, out.timestamps_ns.begin());
}

void StreamConverter::Finish(OutputSink* sink, BatchReport* report) {
  report->input_status.clear();
  report->gaps.clear();
  report->counts = ConversionSummary();
  st_times_.clear(), st_q_.clear(), st_items_.clear(), st_derived_.clear(), st_status_.clear();
  if (!finished_) {
    if (converter_.has_derived()) FlushDerivation(/*end=*/true);
    finished_ = true;
  }
  EmitStaged(/*end=*/true, sink, report);
  summary_ += report->counts;
}

void StreamConverter::Finish(StreamOutput* out) {
  VectorSink sink(out);
  BatchReport report;
  Finish(&sink, &report);
  out->input_status = std::move(report.input_status);
  out->gaps = std::move(report.gaps);
  sink.Finish();
}

}  // namespace orient

#include "orient/core/convert.h"

#include <algorithm>
#include <limits>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "internal/batch.h"
#include "internal/codec.h"
#include "internal/record.h"
#include "orient/base/status_macros.h"

namespace orient {

struct Converter::Impl {
  Impl(Spec from_spec, Spec to_spec, std::optional<FrameChange> frame_change,
       std::optional<internal::RecordPlan> record_plan)
      : from(std::move(from_spec)),
        to(std::move(to_spec)),
        change(std::move(frame_change)),
        record(std::move(record_plan)),
        from_text(FormatSpec(from)),
        to_text(FormatSpec(to)),
        input_names(ValueNames(from)),
        output_names(ValueNames(to)),
        from_layout(internal::MakeLayout(from)),
        to_layout(internal::MakeLayout(to)),
        in_width(ValueCount(from)),
        out_width(ValueCount(to)),
        gimbal_flags(to.has_orientation && HasGimbalFlags(to.representation)),
        // "spec 'quat', values w x y z": every sample message names the order of the values.
        context(absl::StrCat("spec '", from_text, "', values ", absl::StrJoin(input_names, " "))) {}

  Spec from;
  Spec to;
  std::optional<FrameChange> change;           // absent: the identity
  std::optional<internal::RecordPlan> record;  // absent: an orientation alone
  std::string from_text;
  std::string to_text;
  std::vector<std::string> input_names;
  std::vector<std::string> output_names;
  internal::Layout from_layout;
  internal::Layout to_layout;
  int in_width;
  int out_width;
  bool gimbal_flags;
  std::string context;
};

absl::string_view SampleErrorName(SampleError e) {
  switch (e) {
    case SampleError::kNone:
      return "none";
    case SampleError::kNonFinite:
      return "non_finite";
    case SampleError::kQuaternionNormTooSmall:
      return "quaternion_norm_too_small";
    case SampleError::kMatrixNotOrthonormal:
      return "matrix_not_orthonormal";
    case SampleError::kMatrixReflection:
      return "matrix_reflection";
    case SampleError::kMatrixDegenerate:
      return "matrix_degenerate";
    case SampleError::kZeroAxis:
      return "zero_axis";
    case SampleError::kTimestampOutOfOrder:
      return "timestamp_out_of_order";
    case SampleError::kCovarianceNotSymmetric:
      return "covariance_not_symmetric";
    case SampleError::kCovarianceNotPositiveSemidefinite:
      return "covariance_not_positive_semidefinite";
  }
  return "unknown";
}

int64_t ConversionSummary::errors() const {
  int64_t n = 0;
  for (int64_t e : errors_by_kind) n += e;
  return n;
}

ConversionSummary& ConversionSummary::operator+=(const ConversionSummary& o) {
  samples_in += o.samples_in;
  samples_out += o.samples_out;
  for (int k = 0; k < kSampleErrorKinds; ++k) errors_by_kind[k] += o.errors_by_kind[k];
  gimbal_locked += o.gimbal_locked;
  covariances_not_provided += o.covariances_not_provided;
  derived_one_sided += o.derived_one_sided;
  derived_unavailable += o.derived_unavailable;
  gaps += o.gaps;
  skipped_grid_points += o.skipped_grid_points;
  return *this;
}

absl::StatusOr<Converter> Converter::Create(const Spec& from, const Spec& to) {
  absl::Status s = ValidateSpec(from);
  if (!s.ok()) return absl::InvalidArgumentError(absl::StrCat("from spec: ", s.message()));
  s = ValidateSpec(to);
  if (!s.ok()) return absl::InvalidArgumentError(absl::StrCat("to spec: ", s.message()));
  if (from.frame.has_value() != to.frame.has_value()) {
    const Spec& with = from.frame ? from : to;
    const Spec& without = from.frame ? to : from;
    return absl::InvalidArgumentError(
        absl::StrCat("spec '", FormatSpec(with), "' has a frame but '", FormatSpec(without),
                     "' has none: give both sides a frame (e.g. @ned and @ros) or neither"));
  }
  std::optional<FrameChange> change;
  if (from.frame) {
    ORIENT_ASSIGN_OR_RETURN(FrameChange c, FrameChange::Create(*from.frame, *to.frame));
    if (!c.is_identity()) change = c;
  }
  std::optional<internal::RecordPlan> record;
  if (internal::IsRecord(from) || internal::IsRecord(to)) {
    ORIENT_ASSIGN_OR_RETURN(record,
                            internal::MakeRecordPlan(from, to, change ? &*change : nullptr));
  }
  return Converter(std::make_shared<const Impl>(from, to, std::move(change), std::move(record)));
}

absl::StatusOr<Converter> Converter::Create(absl::string_view from, absl::string_view to) {
  ORIENT_ASSIGN_OR_RETURN(Spec f, ParseSpec(from));
  ORIENT_ASSIGN_OR_RETURN(Spec t, ParseSpec(to));
  return Create(f, t);
}

const Spec& Converter::from() const { return impl_->from; }
const Spec& Converter::to() const { return impl_->to; }
const std::string& Converter::from_text() const { return impl_->from_text; }
const std::string& Converter::to_text() const { return impl_->to_text; }
int Converter::input_width() const { return impl_->in_width; }
int Converter::output_width() const { return impl_->out_width; }
const std::vector<std::string>& Converter::input_value_names() const { return impl_->input_names; }
const std::vector<std::string>& Converter::output_value_names() const {
  return impl_->output_names;
}
bool Converter::has_gimbal_flags() const { return impl_->gimbal_flags; }
bool Converter::is_record() const { return impl_->record.has_value(); }
bool Converter::has_derived() const { return impl_->record && !impl_->record->derived.empty(); }

void Converter::WriteDerivedChecked(const double* omega, const double* q, double* out) const {
  const internal::RecordPlan& p = *impl_->record;
  double r[9];
  internal::QuatToMatrix({q[0], q[1], q[2], q[3]}, r);
  internal::WriteDerived(p, omega, r, out + p.out_orientation);
}

absl::Status Converter::RefuseDerived() const {
  if (!has_derived()) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(
      "to spec '", impl_->to_text,
      "' derives an item from a stream's successive orientations and timestamps, which a "
      "batch alone does not have: convert it in a stream"));
}
int Converter::input_item_width() const {
  return impl_->in_width - OrientationValueCount(impl_->from);
}
int Converter::output_orientation_width() const { return OrientationValueCount(impl_->to); }

absl::StatusOr<size_t> Converter::CheckBatch(size_t value_count, size_t timestamp_count) const {
  const size_t k = static_cast<size_t>(impl_->in_width);
  if (value_count % k != 0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("values: %d values are not a whole number of samples of %d (%s)",
                        value_count, k, impl_->context));
  }
  const size_t n = value_count / k;
  if (timestamp_count != 0 && timestamp_count != n) {
    return absl::InvalidArgumentError(
        absl::StrFormat("timestamps_ns: %d timestamps for %d samples; give none or one per sample",
                        timestamp_count, n));
  }
  return n;
}

// Decodes `in` tile by tile into quaternions in `to`'s frame and hands each tile to `sink`
// with its first sample's index and its size. unit = false lets quaternion inputs keep their
// scale, for a scale-free encoder (codec.h EncodeIsScaleFree).
template <typename Sink>
void Converter::DecodeTiles(const double* in, size_t n, SampleStatus* status, bool unit,
                            Sink sink) const {
  const Impl& c = *impl_;
  internal::QuatTile tile;
  for (size_t start = 0; start < n; start += internal::kTile) {
    const int m = static_cast<int>(std::min<size_t>(internal::kTile, n - start));
    internal::DecodeTile(c.from_layout, in + start * c.in_width, m, unit, &tile, &status[start]);
    if (c.change) internal::ChangeFrameTile(c.change->exact(), m, &tile);
    sink(tile, start, m);
  }
}

// Decodes records tile by tile: each orientation gathered, decoded and changed to `to`'s
// frame (the identity in a record without one), then each good sample's items checked.
// Hands each tile to `sink` as DecodeTiles does.
template <typename Sink>
void Converter::DecodeRecordTiles(const double* in, size_t n, SampleStatus* status,
                                  Sink sink) const {
  const Impl& c = *impl_;
  const internal::RecordPlan& p = *c.record;
  internal::QuatTile tile;
  alignas(64) double gathered[internal::kTile * 9];
  for (size_t start = 0; start < n; start += internal::kTile) {
    const int m = static_cast<int>(std::min<size_t>(internal::kTile, n - start));
    const double* rec = in + start * p.in_width;
    SampleStatus* st = status + start;
    if (p.has_orientation) {
      internal::CopyGroups(p.in_orientation, rec, p.in_width, m, gathered, p.in_orientation);
      internal::DecodeTile(c.from_layout, gathered, m, /*unit=*/true, &tile, st);
      if (c.change) internal::ChangeFrameTile(c.change->exact(), m, &tile);
    } else {
      std::fill(st, st + m, SampleStatus());
      std::fill(tile.w, tile.w + m, 1.0);
      std::fill(tile.x, tile.x + m, 0.0);
      std::fill(tile.y, tile.y + m, 0.0);
      std::fill(tile.z, tile.z + m, 0.0);
    }
    internal::CheckItemsTile(p, rec + p.in_orientation, p.in_width, m, st);
    tile.bad = -1;  // the item checks may have rejected samples: EncodeTile reads the statuses
    sink(tile, start, m);
  }
}

// Writes m output records: the tile's orientations encoded, and the items at `items` (from's
// values, `stride` apart) converted by each sample's rotation; a bad sample's are NaN.
void Converter::EncodeRecordTile(const internal::QuatTile& tile, int m, const double* items,
                                 size_t stride, double* out, SampleStatus* st) const {
  const Impl& c = *impl_;
  const internal::RecordPlan& p = *c.record;
  if (p.has_orientation) {
    alignas(64) double encoded[internal::kTile * 9];
    internal::EncodeTile(c.to_layout, tile, m, encoded, st);
    internal::CopyGroups(p.out_orientation, encoded, p.out_orientation, m, out, p.out_width);
  }
  internal::ConvertItemsTile(p, items, stride, tile, m, out + p.out_orientation, p.out_width, st);
  for (int l = 0; l < m; ++l) {
    if (st[l].ok()) continue;
    double* o = out + l * p.out_width + p.out_orientation;
    std::fill(o, o + (p.out_width - p.out_orientation), std::numeric_limits<double>::quiet_NaN());
  }
}

void Converter::ConvertRecordChecked(const double* in, size_t n, double* out,
                                     SampleStatus* status) const {
  const internal::RecordPlan& p = *impl_->record;
  DecodeRecordTiles(in, n, status, [&](const internal::QuatTile& tile, size_t start, int m) {
    EncodeRecordTile(tile, m, in + start * p.in_width + p.in_orientation, p.in_width,
                     out + start * p.out_width, status + start);
  });
}

void Converter::FromRecordsChecked(const double* q, const double* items, size_t stride, size_t n,
                                   double* out, SampleStatus* status) const {
  const internal::RecordPlan& p = *impl_->record;
  internal::QuatTile tile;
  for (size_t start = 0; start < n; start += internal::kTile) {
    const int m = static_cast<int>(std::min<size_t>(internal::kTile, n - start));
    const double* r = q + 4 * start;
    for (int l = 0; l < m; ++l) {
      tile.w[l] = r[4 * l], tile.x[l] = r[4 * l + 1], tile.y[l] = r[4 * l + 2];
      tile.z[l] = r[4 * l + 3];
    }
    tile.bad = -1;
    EncodeRecordTile(tile, m, items + start * stride, stride, out + start * p.out_width,
                     status + start);
  }
}

void Converter::ConvertChecked(const double* in, size_t n, double* out,
                               SampleStatus* status) const {
  const Impl& c = *impl_;
  if (c.record) {
    ConvertRecordChecked(in, n, out, status);
    return;
  }
  DecodeTiles(in, n, status, !internal::EncodeIsScaleFree(c.to_layout),
              [&](const internal::QuatTile& tile, size_t start, int m) {
                internal::EncodeTile(c.to_layout, tile, m, out + start * c.out_width,
                                     &status[start]);
              });
}

void Converter::ToQuaternionsChecked(const double* in, size_t n, double* q,
                                     SampleStatus* status) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (impl_->record) {
    DecodeRecordTiles(in, n, status, [&](const internal::QuatTile& tile, size_t start, int m) {
      double* o = q + 4 * start;
      for (int l = 0; l < m; ++l) {
        const bool ok = status[start + l].ok();
        o[4 * l] = ok ? tile.w[l] : nan;
        o[4 * l + 1] = ok ? tile.x[l] : nan;
        o[4 * l + 2] = ok ? tile.y[l] : nan;
        o[4 * l + 3] = ok ? tile.z[l] : nan;
      }
    });
    return;
  }
  DecodeTiles(in, n, status, /*unit=*/true,
              [&](const internal::QuatTile& tile, size_t start, int m) {
                double* o = q + 4 * start;
                for (int l = 0; l < m; ++l) {
                  const bool ok = status[start + l].ok();
                  o[4 * l] = ok ? tile.w[l] : nan;
                  o[4 * l + 1] = ok ? tile.x[l] : nan;
                  o[4 * l + 2] = ok ? tile.y[l] : nan;
                  o[4 * l + 3] = ok ? tile.z[l] : nan;
                }
              });
}

void Converter::FromQuaternionsChecked(const double* q, size_t n, double* out,
                                       SampleStatus* status) const {
  const Impl& c = *impl_;
  internal::QuatTile tile;
  for (size_t start = 0; start < n; start += internal::kTile) {
    const int m = static_cast<int>(std::min<size_t>(internal::kTile, n - start));
    const double* r = q + 4 * start;
    for (int l = 0; l < m; ++l) {
      tile.w[l] = r[4 * l], tile.x[l] = r[4 * l + 1], tile.y[l] = r[4 * l + 2];
      tile.z[l] = r[4 * l + 3];
    }
    internal::EncodeTile(c.to_layout, tile, m, out + start * c.out_width, &status[start]);
  }
}

absl::Status Converter::Convert(absl::Span<const double> values,
                                absl::Span<const int64_t> timestamps_ns, OutputSink* sink,
                                BatchReport* report) const {
  ORIENT_RETURN_IF_ERROR(RefuseDerived());
  ORIENT_ASSIGN_OR_RETURN(const size_t n, CheckBatch(values.size(), timestamps_ns.size()));
  const bool flags = impl_->gimbal_flags;
  const OutputSink::Buffers out = sink->Reserve(n, impl_->out_width, flags, !timestamps_ns.empty());
  report->input_status.resize(n);
  report->gaps.clear();
  SampleStatus* status = report->input_status.data();
  ConvertChecked(values.data(), n, out.values.data(), status);
  ConversionSummary& counts = report->counts;
  counts = ConversionSummary();
  counts.samples_in = counts.samples_out = static_cast<int64_t>(n);
  for (size_t i = 0; i < n; ++i) {
    const SampleStatus& st = status[i];
    ++counts.errors_by_kind[static_cast<int>(st.error)];  // [kNone] is zeroed below
    counts.gimbal_locked += st.ok() && st.gimbal_lock;
    counts.covariances_not_provided +=
        st.ok() && (st.flags & SampleStatus::kCovarianceNotProvided) != 0;
    if (flags) out.gimbal_lock[i] = st.ok() && st.gimbal_lock;
  }
  counts.errors_by_kind[0] = 0;
  std::copy(timestamps_ns.begin(), timestamps_ns.end(), out.timestamps_ns.begin());
  return absl::OkStatus();
}

absl::Status Converter::ConvertBatch(absl::Span<const double> in, absl::Span<double> out,
                                     absl::Span<SampleStatus> status) const {
  ORIENT_RETURN_IF_ERROR(RefuseDerived());
  ORIENT_ASSIGN_OR_RETURN(const size_t n, CheckBatch(in.size(), 0));
  if (out.size() != n * impl_->out_width || status.size() != n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "output buffers for %d samples need %d values and %d statuses, got %d and %d", n,
        n * impl_->out_width, n, out.size(), status.size()));
  }
  ConvertChecked(in.data(), n, out.data(), status.data());
  return absl::OkStatus();
}

absl::Status Converter::ToQuaternions(absl::Span<const double> in, absl::Span<double> q,
                                      absl::Span<SampleStatus> status) const {
  ORIENT_ASSIGN_OR_RETURN(const size_t n, CheckBatch(in.size(), 0));
  if (q.size() != 4 * n || status.size() != n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "ToQuaternions: %d samples need %d quaternion values and %d statuses, got %d and %d", n,
        4 * n, n, q.size(), status.size()));
  }
  ToQuaternionsChecked(in.data(), n, q.data(), status.data());
  return absl::OkStatus();
}

absl::Status Converter::FromQuaternions(absl::Span<const double> q, absl::Span<double> out,
                                        absl::Span<SampleStatus> status) const {
  if (impl_->record) {
    return absl::FailedPreconditionError(absl::StrCat(
        "FromQuaternions: '", impl_->to_text, "' is a record; its items need their values too"));
  }
  const size_t n = q.size() / 4;
  if (q.size() % 4 != 0 || out.size() != n * impl_->out_width || status.size() != n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "FromQuaternions: %d quaternion values need %d outputs and %d statuses, got %d "
        "and %d",
        q.size(), n * impl_->out_width, n, out.size(), status.size()));
  }
  FromQuaternionsChecked(q.data(), n, out.data(), status.data());
  return absl::OkStatus();
}

absl::StatusOr<Converter::Sample> Converter::ConvertOne(absl::Span<const double> in) const {
  ORIENT_RETURN_IF_ERROR(RefuseDerived());
  if (in.size() != static_cast<size_t>(impl_->in_width)) {
    return absl::InvalidArgumentError(absl::StrFormat("expected %d values (%s), got %d",
                                                      impl_->in_width, impl_->context, in.size()));
  }
  Sample sample;
  sample.values.resize(impl_->out_width);
  SampleStatus st;
  ConvertChecked(in.data(), 1, sample.values.data(), &st);
  if (!st.ok()) return SampleToStatus(st);
  sample.gimbal_lock = st.gimbal_lock;
  return sample;
}

absl::Status Converter::SampleToStatus(const SampleStatus& s) const {
  if (s.ok()) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(internal::SampleErrorText(s, impl_->from), " (", impl_->context, ")"));
}

}  // namespace orient

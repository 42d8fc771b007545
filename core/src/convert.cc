#include "orient/core/convert.h"

#include <algorithm>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "internal/batch.h"
#include "internal/codec.h"
#include "orient/base/status_macros.h"

namespace orient {
namespace {

// "spec 'quat', values w x y z": every sample message names the order of the values.
std::string Context(const Spec& spec) {
  return absl::StrCat("spec '", FormatSpec(spec), "', values ",
                      absl::StrJoin(ValueNames(spec), " "));
}

}  // namespace

absl::string_view SampleErrorName(SampleError e) {
  switch (e) {
    case SampleError::kNone: return "none";
    case SampleError::kNonFinite: return "non_finite";
    case SampleError::kQuaternionNormTooSmall: return "quaternion_norm_too_small";
    case SampleError::kMatrixNotOrthonormal: return "matrix_not_orthonormal";
    case SampleError::kMatrixReflection: return "matrix_reflection";
    case SampleError::kMatrixDegenerate: return "matrix_degenerate";
    case SampleError::kZeroAxis: return "zero_axis";
    case SampleError::kTimestampOutOfOrder: return "timestamp_out_of_order";
  }
  return "unknown";
}

Converter::Converter(Spec from, Spec to, std::optional<FrameChange> change)
    : from_(std::move(from)),
      to_(std::move(to)),
      change_(std::move(change)),
      in_width_(ValueCount(from_)),
      out_width_(ValueCount(to_)) {}

absl::StatusOr<Converter> Converter::Create(const Spec& from, const Spec& to) {
  absl::Status s = ValidateSpec(from);
  if (!s.ok()) return absl::InvalidArgumentError(absl::StrCat("from spec: ", s.message()));
  s = ValidateSpec(to);
  if (!s.ok()) return absl::InvalidArgumentError(absl::StrCat("to spec: ", s.message()));
  if (from.frame.has_value() != to.frame.has_value()) {
    const Spec& with = from.frame ? from : to;
    const Spec& without = from.frame ? to : from;
    return absl::InvalidArgumentError(absl::StrCat(
        "spec '", FormatSpec(with), "' has a frame but '", FormatSpec(without),
        "' has none: give both sides a frame (e.g. @ned and @ros) or neither"));
  }
  std::optional<FrameChange> change;
  if (from.frame) {
    ORIENT_ASSIGN_OR_RETURN(FrameChange c, FrameChange::Create(*from.frame, *to.frame));
    if (!c.is_identity()) change = c;
  }
  return Converter(from, to, std::move(change));
}

absl::StatusOr<Converter> Converter::Create(absl::string_view from, absl::string_view to) {
  ORIENT_ASSIGN_OR_RETURN(Spec f, ParseSpec(from));
  ORIENT_ASSIGN_OR_RETURN(Spec t, ParseSpec(to));
  return Create(f, t);
}

// The checks every batch entry point shares: a whole number of input samples, and outputs of
// `out_per_sample` values and one status per sample. Returns the sample count.
absl::StatusOr<size_t> Converter::CheckSizes(absl::Span<const double> in, size_t out_size,
                                             size_t out_per_sample, size_t status_size) const {
  if (in.size() % in_width_ != 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "expected a multiple of %d values (%s), got %d", in_width_, Context(from_),
        in.size()));
  }
  const size_t n = in.size() / in_width_;
  if (out_size != n * out_per_sample || status_size != n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "output buffers for %d samples need %d values and %d statuses, got %d and %d", n,
        n * out_per_sample, n, out_size, status_size));
  }
  return n;
}

// Decodes `in` tile by tile into quaternions in `to`'s frame and hands each tile to `sink`
// with its first sample's index and its size. unit = false lets quaternion inputs keep their
// scale, for a scale-free encoder (codec.h EncodeIsScaleFree).
template <typename Sink>
void Converter::DecodeTiles(absl::Span<const double> in, size_t n,
                            absl::Span<SampleStatus> status, bool unit, Sink sink) const {
  const internal::Layout from = internal::MakeLayout(from_);
  internal::QuatTile tile;
  for (size_t start = 0; start < n; start += internal::kTile) {
    const int m = static_cast<int>(std::min<size_t>(internal::kTile, n - start));
    internal::DecodeTile(from, in.data() + start * in_width_, m, unit, &tile, &status[start]);
    if (change_) internal::ChangeFrameTile(change_->exact(), m, &tile);
    sink(tile, start, m);
  }
}

absl::Status Converter::ConvertBatch(absl::Span<const double> in, absl::Span<double> out,
                                     absl::Span<SampleStatus> status) const {
  ORIENT_ASSIGN_OR_RETURN(const size_t n,
                          CheckSizes(in, out.size(), out_width_, status.size()));
  const internal::Layout to = internal::MakeLayout(to_);
  DecodeTiles(in, n, status, !internal::EncodeIsScaleFree(to),
              [&](const internal::QuatTile& tile, size_t start, int m) {
    internal::EncodeTile(to, tile, m, out.data() + start * out_width_, &status[start]);
  });
  return absl::OkStatus();
}

absl::Status Converter::ToQuaternions(absl::Span<const double> in, absl::Span<double> q,
                                      absl::Span<SampleStatus> status) const {
  ORIENT_ASSIGN_OR_RETURN(const size_t n, CheckSizes(in, q.size(), 4, status.size()));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DecodeTiles(in, n, status, /*unit=*/true,
              [&](const internal::QuatTile& tile, size_t start, int m) {
    double* o = q.data() + 4 * start;
    for (int l = 0; l < m; ++l) {
      const bool ok = status[start + l].ok();
      o[4 * l] = ok ? tile.w[l] : nan;
      o[4 * l + 1] = ok ? tile.x[l] : nan;
      o[4 * l + 2] = ok ? tile.y[l] : nan;
      o[4 * l + 3] = ok ? tile.z[l] : nan;
    }
  });
  return absl::OkStatus();
}

absl::Status Converter::FromQuaternions(absl::Span<const double> q, absl::Span<double> out,
                                        absl::Span<SampleStatus> status) const {
  const size_t n = q.size() / 4;
  if (q.size() % 4 != 0 || out.size() != n * out_width_ || status.size() != n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "FromQuaternions: %d quaternion values need %d outputs and %d statuses, got %d "
        "and %d",
        q.size(), n * out_width_, n, out.size(), status.size()));
  }
  const internal::Layout to = internal::MakeLayout(to_);
  internal::QuatTile tile;
  for (size_t start = 0; start < n; start += internal::kTile) {
    const int m = static_cast<int>(std::min<size_t>(internal::kTile, n - start));
    const double* r = q.data() + 4 * start;
    for (int l = 0; l < m; ++l) {
      tile.w[l] = r[4 * l], tile.x[l] = r[4 * l + 1], tile.y[l] = r[4 * l + 2];
      tile.z[l] = r[4 * l + 3];
    }
    internal::EncodeTile(to, tile, m, out.data() + start * out_width_, &status[start]);
  }
  return absl::OkStatus();
}

absl::StatusOr<Converter::Sample> Converter::ConvertOne(absl::Span<const double> in) const {
  if (in.size() != static_cast<size_t>(in_width_)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "expected %d values (%s), got %d", in_width_, Context(from_), in.size()));
  }
  Sample sample;
  sample.values.resize(out_width_);
  SampleStatus st;
  ORIENT_RETURN_IF_ERROR(
      ConvertBatch(in, absl::MakeSpan(sample.values), absl::MakeSpan(&st, 1)));
  if (!st.ok()) return SampleToStatus(st);
  sample.gimbal_lock = st.gimbal_lock;
  return sample;
}

absl::Status Converter::SampleToStatus(const SampleStatus& s) const {
  if (s.ok()) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(internal::SampleErrorText(s, from_), " (", Context(from_), ")"));
}

}  // namespace orient

#include "internal/codec.h"

#include <cmath>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "internal/record.h"

namespace orient::internal {

Layout MakeLayout(const Spec& spec) {
  Layout L;
  L.repr = spec.representation;
  L.degrees = spec.unit == AngleUnit::kDegrees;
  L.xyzw = spec.quaternion_order == QuaternionOrder::kXyzw;
  L.colmajor = spec.matrix_order == MatrixOrder::kColMajor;
  L.orthonormalize = spec.orthonormalize;
  L.passive = spec.passive;
  L.width = OrientationValueCount(spec);
  if (spec.representation == Representation::kYpr || spec.representation == Representation::kRpy) {
    L.repr = Representation::kEuler;
    L.axes[0] = 2, L.axes[1] = 1, L.axes[2] = 0;  // intrinsic ZYX
    L.intrinsic = true;
    L.reversed = spec.representation == Representation::kRpy;
  } else if (spec.representation == Representation::kEuler && spec.sequence) {
    for (int i = 0; i < 3; ++i) L.axes[i] = static_cast<int>(spec.sequence->axis(i));
    L.intrinsic = spec.sequence->intrinsic();
  }
  return L;
}

namespace {

// The record item holding value `index`, for the messages of its checks.
RecordItem ItemAt(const Spec& spec, int index) {
  for (const RecordItem& item : RecordItems(spec)) {
    if (index >= item.offset && index < item.offset + item.width) return item;
  }
  return {"?", std::nullopt, index, 1};
}

}  // namespace

std::string SampleErrorText(const SampleStatus& s, const Spec& spec) {
  const bool degrees = spec.unit == AngleUnit::kDegrees;
  switch (s.error) {
    case SampleError::kNone:
      return "ok";
    case SampleError::kNonFinite: {
      const std::vector<std::string> names = ValueNames(spec);
      const std::string name = s.value_index < names.size() ? names[s.value_index] : "?";
      return absl::StrFormat("value %d (%s) is %g: every value must be finite", s.value_index, name,
                             s.detail);
    }
    case SampleError::kQuaternionNormTooSmall:
      return absl::StrFormat("quaternion norm %g is below %g: too small to normalise", s.detail,
                             kMinQuaternionNorm);
    case SampleError::kMatrixNotOrthonormal:
      return absl::StrFormat(
          "matrix is not orthonormal: max |MᵀM − I| = %g exceeds %g (option "
          "'orthonormalize' takes the nearest rotation instead)",
          s.detail, kOrthonormalTolerance);
    case SampleError::kMatrixReflection:
      return absl::StrFormat(
          "matrix has det %g < 0: a reflection, not a rotation (option 'orthonormalize' "
          "takes the nearest rotation instead)",
          s.detail);
    case SampleError::kMatrixDegenerate:
      return "matrix is too degenerate to orthonormalize: its nearest rotation is not unique";
    case SampleError::kZeroAxis:
      return absl::StrFormat(
          "axis-angle has a zero axis with angle %g%s: a non-zero angle "
          "needs a non-zero axis",
          s.detail * (degrees ? kDegPerRad : 1.0), degrees ? " deg" : " rad");
    case SampleError::kTimestampOutOfOrder:
      if (s.detail == 0) {
        return "timestamp equals the previous sample's: timestamps must increase";
      }
      return absl::StrFormat(
          "timestamp is %.0f ns before the previous sample's: timestamps must increase", s.detail);
    case SampleError::kCovarianceNotSymmetric: {
      const RecordItem item = ItemAt(spec, s.value_index);
      const int n = item.width == 36 ? 6 : 3, k = s.value_index - item.offset;
      const std::vector<std::string> names = ValueNames(spec);
      return absl::StrFormat(
          "%s is not symmetric: %s and %s differ by %g of its largest entry, more than %g",
          item.label, names[s.value_index], names[item.offset + (k % n) * n + k / n], s.detail,
          kCovarianceTolerance);
    }
    case SampleError::kCovarianceNotPositiveSemidefinite:
      return absl::StrFormat(
          "%s is not positive semi-definite: its smallest eigenvalue %g is below -%g times its "
          "largest entry",
          ItemAt(spec, s.value_index).label, s.detail, kCovarianceTolerance);
  }
  return "unknown sample error";
}

}  // namespace orient::internal

#include "orient/core/rotation_matrix.h"

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_format.h"
#include "internal/kernels.h"
#include "internal/matrix_check.h"
#include "internal/nearest_rotation.h"

namespace orient {
namespace {

absl::StatusOr<RotationMatrix> FromRowMajorArray(const std::array<double, 9>& m,
                                                 Orthonormalize mode) {
  using internal::MatrixCheck;
  const MatrixCheck check = internal::CheckMatrix(m.data());
  if (check.verdict == MatrixCheck::kNonFinite) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "matrix element %d is %g: every value must be finite", check.index, check.value));
  }
  internal::Quat q;
  if (mode == Orthonormalize::kNearest) {
    if (!internal::NearestRotation(m.data(), &q)) {
      return absl::InvalidArgumentError(
          "matrix is too degenerate to orthonormalize: its nearest rotation is not unique");
    }
  } else if (check.verdict == MatrixCheck::kNotOrthonormal) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "matrix is not orthonormal: max |MᵀM − I| = %g exceeds %g (ask for orthonormalize "
        "to take the nearest rotation)",
        check.value, kOrthonormalTolerance));
  } else if (check.verdict == MatrixCheck::kReflection) {
    return absl::InvalidArgumentError(
        absl::StrFormat("matrix has det %g < 0: a reflection, not a rotation", check.value));
  } else {
    q = internal::MatrixToQuat(m.data());
  }
  return RotationMatrix::FromQuaternion(Quaternion::FromUnitWxyzUnchecked(q.w, q.x, q.y, q.z));
}

}  // namespace

absl::StatusOr<RotationMatrix> RotationMatrix::FromRowMajor(absl::Span<const double> values,
                                                            Orthonormalize mode) {
  if (values.size() != 9) {
    return absl::InvalidArgumentError(
        absl::StrFormat("a rotation matrix needs 9 values, got %d", values.size()));
  }
  std::array<double, 9> m;
  for (int i = 0; i < 9; ++i) m[i] = values[i];
  return FromRowMajorArray(m, mode);
}

absl::StatusOr<RotationMatrix> RotationMatrix::FromColMajor(absl::Span<const double> values,
                                                            Orthonormalize mode) {
  if (values.size() != 9) {
    return absl::InvalidArgumentError(
        absl::StrFormat("a rotation matrix needs 9 values, got %d", values.size()));
  }
  std::array<double, 9> m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[3 * r + c] = values[3 * c + r];
  }
  return FromRowMajorArray(m, mode);
}

RotationMatrix RotationMatrix::FromQuaternion(const Quaternion& q) {
  std::array<double, 9> m;
  internal::QuatToMatrix({q.w(), q.x(), q.y(), q.z()}, m.data());
  return RotationMatrix(m);
}

Quaternion RotationMatrix::ToQuaternion() const {
  const internal::Quat q = internal::MatrixToQuat(m_.data());
  return Quaternion::FromUnitWxyzUnchecked(q.w, q.x, q.y, q.z);
}

std::array<double, 9> RotationMatrix::ColMajor() const {
  std::array<double, 9> c;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) c[3 * k + r] = m_[3 * r + k];
  }
  return c;
}

}  // namespace orient

// RotationMatrix: a proper 3×3 rotation matrix (orthonormal, det +1).
//
//   ORIENT_ASSIGN_OR_RETURN(RotationMatrix m, RotationMatrix::FromRowMajor(values));
//   Quaternion q = m.ToQuaternion();
//
// Conventions: active, body-to-world, v_world = M·v_body (docs/conventions.md §1). Element (r, c)
// is row r, column c, 0-based. The text spec lists r11 r12 r13 r21 … r33 (row-major) unless
// it says `colmajor`.
#ifndef ORIENT_CORE_ROTATION_MATRIX_H_
#define ORIENT_CORE_ROTATION_MATRIX_H_

#include <array>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "orient/core/quaternion.h"

namespace orient {

// A matrix is accepted as a rotation when every element of MᵀM − I is within this.
inline constexpr double kOrthonormalTolerance = 1e-6;

// What to do with a matrix that is not a rotation.
enum class Orthonormalize {
  kReject,   // kInvalidArgument for a matrix not orthonormal within tolerance, or det < 0.
  kNearest,  // Replace it by the nearest rotation (Frobenius norm, as an SVD gives).
};

class RotationMatrix {
 public:
  // The identity.
  RotationMatrix() = default;

  // Returns the rotation with the nine values in row-major (r11 r12 r13 r21 …) or
  // column-major (r11 r21 r31 r12 …) order. Errors (kInvalidArgument): not exactly nine
  // values; a value NaN or infinite; with kReject, not orthonormal within
  // kOrthonormalTolerance or det < 0; with kNearest, a matrix so degenerate that its nearest
  // rotation is not unique. A matrix accepted under kReject is re-orthonormalised to
  // rounding, so the result is always a rotation to machine precision.
  static absl::StatusOr<RotationMatrix> FromRowMajor(absl::Span<const double> values,
                                                     Orthonormalize mode = Orthonormalize::kReject);
  static absl::StatusOr<RotationMatrix> FromColMajor(absl::Span<const double> values,
                                                     Orthonormalize mode = Orthonormalize::kReject);

  // Returns R(q).
  static RotationMatrix FromQuaternion(const Quaternion& q);
  // Returns the canonical quaternion of this rotation.
  Quaternion ToQuaternion() const;

  double operator()(int row, int col) const { return m_[3 * row + col]; }
  std::array<double, 9> RowMajor() const { return m_; }
  std::array<double, 9> ColMajor() const;

 private:
  explicit RotationMatrix(const std::array<double, 9>& row_major) : m_(row_major) {}

  std::array<double, 9> m_ = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major
};

}  // namespace orient

#endif  // ORIENT_CORE_ROTATION_MATRIX_H_

// Whether nine finite-or-not values form a rotation matrix (docs/conventions.md §4).
#ifndef ORIENT_CORE_INTERNAL_MATRIX_CHECK_H_
#define ORIENT_CORE_INTERNAL_MATRIX_CHECK_H_

#include <cmath>

#include "orient/core/rotation_matrix.h"

namespace orient::internal {

struct MatrixCheck {
  enum Verdict { kRotation, kNonFinite, kNotOrthonormal, kReflection };
  Verdict verdict = kRotation;
  int index = 0;     // kNonFinite: the first bad element (row-major)
  double value = 0;  // the bad element, max |MᵀM − I|, or det
};

// Checks the row-major matrix m: finite; every element of MᵀM − I within
// kOrthonormalTolerance; det > 0.
inline MatrixCheck CheckMatrix(const double* m) {
  MatrixCheck r;
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(m[i])) {
      r.verdict = MatrixCheck::kNonFinite, r.index = i, r.value = m[i];
      return r;
    }
  }
  double worst = 0;
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
      const double dot = m[a] * m[b] + m[3 + a] * m[3 + b] + m[6 + a] * m[6 + b];
      worst = std::fmax(worst, std::fabs(dot - (a == b ? 1.0 : 0.0)));
    }
  }
  if (!(worst <= kOrthonormalTolerance)) {  // also catches an overflowed product
    r.verdict = MatrixCheck::kNotOrthonormal, r.value = worst;
    return r;
  }
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  if (det < 0) {
    r.verdict = MatrixCheck::kReflection, r.value = det;
  }
  return r;
}

}  // namespace orient::internal

#endif  // ORIENT_CORE_INTERNAL_MATRIX_CHECK_H_

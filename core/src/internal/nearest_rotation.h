// The nearest rotation to an arbitrary 3×3 matrix, for the `orthonormalize` option.
//
// The rotation R minimising ‖R − M‖_F maximises tr(RᵀM) = qᵀ·K·q, a quadratic form in the
// quaternion q (Davenport's q-method; Bar-Itzhack 2000, "New method for extracting the
// quaternion from a rotation matrix"). So q is the eigenvector of K's largest eigenvalue:
// the same rotation as the SVD route U·diag(1, 1, det UVᵀ)·Vᵀ, found with a 4×4 Jacobi
// eigensolver instead of a 3×3 SVD.
#ifndef ORIENT_CORE_INTERNAL_NEAREST_ROTATION_H_
#define ORIENT_CORE_INTERNAL_NEAREST_ROTATION_H_

#include "internal/kernels.h"

namespace orient::internal {

// Writes the canonical unit quaternion of the rotation nearest to the row-major matrix m
// (finite values). Returns false if that rotation is not unique (the two largest
// eigenvalues of K agree to rounding), as for a zero or rank-one matrix.
bool NearestRotation(const double* m, Quat* q);

}  // namespace orient::internal

#endif  // ORIENT_CORE_INTERNAL_NEAREST_ROTATION_H_

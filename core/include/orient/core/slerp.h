// Spherical linear interpolation between two orientations (Shoemake 1985, "Animating
// Rotation with Quaternion Curves", SIGGRAPH '85).
//
//   Quaternion mid = Slerp(q0, q1, 0.5);  // halfway along the shorter arc
//
// Conventions: quaternions as in quaternion.h. The path is the shorter of the two arcs (q1
// is negated first if q0·q1 < 0), at constant angular speed; Slerp(q0, q1, 0) is q0 and
// Slerp(q0, q1, 1) is ±q1, exactly.
#ifndef ORIENT_CORE_SLERP_H_
#define ORIENT_CORE_SLERP_H_

#include "orient/core/quaternion.h"

namespace orient {

// Returns the rotation a fraction t ∈ [0, 1] of the way from q0 to q1 (t outside [0, 1]
// extrapolates along the same great circle). The sign follows q0's hemisphere.
Quaternion Slerp(const Quaternion& q0, const Quaternion& q1, double t);

}  // namespace orient

#endif  // ORIENT_CORE_SLERP_H_

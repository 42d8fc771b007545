// Axis–angle, rotation vector and modified Rodrigues parameters (MRP).
//
//   ORIENT_ASSIGN_OR_RETURN(Quaternion q, AxisAngle{{0, 0, 2}, M_PI / 2}.ToQuaternion());
//   RotationVector v = RotationVector::FromQuaternion(q);  // {0, 0, π/2}
//
// Conventions (docs/conventions.md §2–§3): angles in radians; a positive angle turns
// counter-clockwise about the axis (right-hand rule), active, body-to-world.
//  - AxisAngle: on input the axis need not be unit (it is normalised); on output the axis is
//    unit, the angle in [0, π], and the identity gives axis (1, 0, 0), angle 0.
//  - RotationVector: axis · angle; on output |v| ∈ [0, π].
//  - Mrp: axis · tan(angle/4); on output the shorter of the two sets, |p| ≤ 1.
#ifndef ORIENT_CORE_AXIS_ANGLE_H_
#define ORIENT_CORE_AXIS_ANGLE_H_

#include <array>

#include "absl/status/statusor.h"
#include "orient/core/quaternion.h"

namespace orient {

struct AxisAngle {
  std::array<double, 3> axis = {1, 0, 0};
  double angle = 0;  // radians

  // Returns the rotation. Errors (kInvalidArgument): a value NaN or infinite; a zero axis
  // with a non-zero angle (a zero axis with a zero angle is the identity).
  absl::StatusOr<Quaternion> ToQuaternion() const;
  static AxisAngle FromQuaternion(const Quaternion& q);
};

struct RotationVector {
  std::array<double, 3> v = {0, 0, 0};  // axis · angle, radians

  // Returns the rotation. Error (kInvalidArgument): a value NaN or infinite.
  absl::StatusOr<Quaternion> ToQuaternion() const;
  static RotationVector FromQuaternion(const Quaternion& q);
};

struct Mrp {
  std::array<double, 3> p = {0, 0, 0};  // axis · tan(angle / 4)

  // Returns the rotation; any finite p is valid (|p| > 1 is the longer set of the same
  // rotation). Error (kInvalidArgument): a value NaN or infinite.
  absl::StatusOr<Quaternion> ToQuaternion() const;
  static Mrp FromQuaternion(const Quaternion& q);
};

}  // namespace orient

#endif  // ORIENT_CORE_AXIS_ANGLE_H_

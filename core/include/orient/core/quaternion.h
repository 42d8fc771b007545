// Quaternion: a unit Hamilton quaternion for an orientation.
//
//   ORIENT_ASSIGN_OR_RETURN(Quaternion q_world_body, Quaternion::FromWxyz(w, x, y, z));
//   std::array<double, 3> v_world = q_world_body.Rotate(v_body);
//
// Conventions (docs/conventions.md §1–§3):
//  - Hamilton product (i·j = k), scalar w = cos(α/2), vector (x, y, z) = sin(α/2)·axis.
//  - Active, body-to-world: v_world = q ⊗ v_body ⊗ q*. A name q_a_b takes b coordinates
//    to a coordinates, so q_world_imu * q_imu_body reads right (inner names cancel).
//  - The order of the four numbers is always named at the call site: FromWxyz (scalar
//    first, the default of our specs) or FromXyzw (scalar last: scipy, ROS messages,
//    Eigen's storage, Unity). There is no constructor of four bare doubles.
//  - A Quaternion object is always unit (to rounding). Canonical() applies the output rule:
//    w ≥ 0, and where w = 0 the first non-zero of x, y, z is positive.
#ifndef ORIENT_CORE_QUATERNION_H_
#define ORIENT_CORE_QUATERNION_H_

#include <array>
#include <string>

#include "absl/status/statusor.h"

namespace orient {

// Quaternions with a norm below this are rejected rather than normalised (docs/conventions.md §4).
inline constexpr double kMinQuaternionNorm = 1e-9;

class Quaternion {
 public:
  // The identity rotation (1, 0, 0, 0).
  Quaternion() = default;

  // Returns the normalised quaternion w + x·i + y·j + z·k. Errors (kInvalidArgument): any
  // value NaN or infinite; norm below kMinQuaternionNorm. The sign is kept as given.
  static absl::StatusOr<Quaternion> FromWxyz(double w, double x, double y, double z);
  // Same, with the scalar given last.
  static absl::StatusOr<Quaternion> FromXyzw(double x, double y, double z, double w);

  // Wraps four values the caller has already checked and normalised (the kernels use
  // this). Passing a non-unit quaternion breaks the class invariant.
  static Quaternion FromUnitWxyzUnchecked(double w, double x, double y, double z) {
    return Quaternion(w, x, y, z);
  }

  double w() const { return w_; }
  double x() const { return x_; }
  double y() const { return y_; }
  double z() const { return z_; }
  std::array<double, 4> wxyz() const { return {w_, x_, y_, z_}; }
  std::array<double, 4> xyzw() const { return {x_, y_, z_, w_}; }

  // Returns q or −q (the same rotation), whichever follows the canonical sign rule.
  Quaternion Canonical() const;
  // Returns the inverse rotation (w, −x, −y, −z).
  Quaternion Conjugate() const { return Quaternion(w_, -x_, -y_, -z_); }
  // Returns the Hamilton product: (a * b) rotates by b first, then by a.
  Quaternion operator*(const Quaternion& b) const;
  // Returns the 4-D dot product (the cosine of half the angle between, up to sign).
  double Dot(const Quaternion& b) const { return w_ * b.w_ + x_ * b.x_ + y_ * b.y_ + z_ * b.z_; }
  // Returns R(q)·v.
  std::array<double, 3> Rotate(const std::array<double, 3>& v) const;

  // "(w, x, y, z) = (…)": always names the order.
  std::string ToString() const;

 private:
  Quaternion(double w, double x, double y, double z) : w_(w), x_(x), y_(y), z_(z) {}

  double w_ = 1.0;
  double x_ = 0.0;
  double y_ = 0.0;
  double z_ = 0.0;
};

// Returns the angle in [0, π] of the rotation that takes a to b (q and −q are equal here).
double AngleBetween(const Quaternion& a, const Quaternion& b);

}  // namespace orient

#endif  // ORIENT_CORE_QUATERNION_H_

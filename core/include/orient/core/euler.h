// Euler and Tait–Bryan angles in all 12 sequences, intrinsic and extrinsic.
//
//   ORIENT_ASSIGN_OR_RETURN(EulerSequence zyx, EulerSequence::Parse("ZYX"));
//   EulerResult e = ToEuler(q, zyx);   // e.angles = {yaw, pitch, roll}, radians
//
// Conventions (docs/conventions.md §2–§3, as scipy's Rotation):
//  - A sequence is three letters of x, y, z with neighbours distinct. UPPERCASE is intrinsic
//    (about the moving body axes), lowercase extrinsic (about the fixed world axes).
//  - Angles are listed in the order the sequence names them. Intrinsic "ZYX" means
//    R = Rz(a1)·Ry(a2)·Rx(a3); extrinsic "xyz" means R = Rz(a3)·Ry(a2)·Rx(a1).
//  - Tait–Bryan sequences (three different axes) have a2 ∈ [−π/2, π/2]; proper Euler
//    sequences (first axis = last) have a2 ∈ [0, π]; a1, a3 ∈ (−π, π] always.
//  - Gimbal lock: when a2 is within kGimbalLockTolerance of a singular value (±π/2 for
//    Tait–Bryan, 0 or π for proper), the third angle is set to 0 and the whole remaining
//    rotation goes into the first, as scipy does, and the result is flagged.
#ifndef ORIENT_CORE_EULER_H_
#define ORIENT_CORE_EULER_H_

#include <array>
#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "orient/core/quaternion.h"

namespace orient {

// The band, in radians of the middle angle, in which a sample counts as gimbal-locked. The
// direct method below keeps full accuracy up to the singularity, so the band only has to
// absorb rounding of the input (~1e-16 rad); inside it the dropped third angle costs at
// most this much accuracy. scipy uses 1e-7.
inline constexpr double kGimbalLockTolerance = 1e-10;

enum class Axis : uint8_t { kX = 0, kY = 1, kZ = 2 };

class EulerSequence {
 public:
  // Parses "ZYX", "xyz", "ZXZ", …: 3 letters, all uppercase (intrinsic) or all lowercase
  // (extrinsic), neighbours distinct. Errors (kInvalidArgument) name the sequence and the
  // offending letter.
  static absl::StatusOr<EulerSequence> Parse(absl::string_view text);
  // Same from axes. Error if two neighbours are equal.
  static absl::StatusOr<EulerSequence> Create(Axis a1, Axis a2, Axis a3, bool intrinsic);

  // The 12 axis orders, intrinsic or extrinsic as asked, in a fixed order: the six
  // Tait–Bryan (XYZ, XZY, YXZ, YZX, ZXY, ZYX), then the six proper (XYX, XZX, YXY, YZY, ZXZ, ZYZ).
  static std::array<EulerSequence, 12> All(bool intrinsic);

  Axis axis(int i) const { return axes_[i]; }
  bool intrinsic() const { return intrinsic_; }
  // True for proper Euler sequences (first axis = last), false for Tait–Bryan.
  bool proper() const { return axes_[0] == axes_[2]; }
  // "ZYX" for intrinsic, "zyx" for extrinsic.
  std::string ToString() const;
  // The rotation the angles stand for: "R = Rz(a1)*Ry(a2)*Rx(a3)" for ZYX,
  // "R = Rz(a3)*Ry(a2)*Rx(a1)" for xyz (Rk(a): the rotation by a about axis k).
  std::string Formula() const;
  // The output range of a2: "[-pi/2, pi/2]" (Tait–Bryan) or "[0, pi]" (proper).
  const char* MiddleAngleRange() const { return proper() ? "[0, pi]" : "[-pi/2, pi/2]"; }

  friend bool operator==(const EulerSequence& a, const EulerSequence& b) {
    return a.axes_ == b.axes_ && a.intrinsic_ == b.intrinsic_;
  }
  friend bool operator!=(const EulerSequence& a, const EulerSequence& b) { return !(a == b); }

 private:
  EulerSequence(std::array<Axis, 3> axes, bool intrinsic) : axes_(axes), intrinsic_(intrinsic) {}

  std::array<Axis, 3> axes_;
  bool intrinsic_;
};

struct EulerResult {
  std::array<double, 3> angles;  // radians, in the order the sequence names them
  bool gimbal_lock = false;      // the middle angle was within kGimbalLockTolerance of singular
};

// Returns the Euler angles of q in `sequence`, by the direct method of Bernardes & Viollet
// (2022, PLOS ONE 17(11): e0276302, "Quaternion to Euler angles conversion: a direct,
// general and computationally efficient method"), not through a matrix, so accuracy holds
// up to the singularity. Ranges and gimbal lock: see the top of this file.
EulerResult ToEuler(const Quaternion& q, const EulerSequence& sequence);

// Returns the quaternion (canonical sign) of the angles a1, a2, a3 (radians, any value) in
// `sequence`. Error (kInvalidArgument) if an angle is NaN or infinite.
absl::StatusOr<Quaternion> FromEuler(const EulerSequence& sequence, double a1, double a2,
                                     double a3);

}  // namespace orient

#endif  // ORIENT_CORE_EULER_H_

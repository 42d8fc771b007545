// Continuity: keeps a stream's successive outputs free of jumps that the representation, not
// the motion, would cause.
//
//   Continuity c(to_spec);
//   c.Apply(values_of_one_sample, gimbal_locked);  // in place, sample after sample
//
// What it changes (docs/conventions.md §3, "continuous"):
//  - quat: each output takes the sign that makes its dot product with the previous output
//    non-negative (no sign flips), instead of the canonical w ≥ 0.
//  - euler, ypr, rpy: each angle is unwrapped against the previous sample (no 2π jumps at
//    ±π), and of the two angle sets of every rotation — (a1, a2, a3) and
//    (a1 + π, π − a2, a3 + π) for Tait–Bryan, (a1 + π, −a2, a3 + π) for proper sequences —
//    the one nearer the previous sample is kept, so a path over the singularity does not
//    flip a1 and a3 by π. Outputs may leave the canonical ranges.
//  - Through gimbal lock (a sample flagged locked), the third angle holds its previous value
//    and the first takes the rest of the rotation, instead of the third jumping to 0.
//  - Other representations pass unchanged (matrices are continuous as they are), and so do a
//    record's items (docs/conventions.md §8): Apply takes the orientation's values alone.
// The first sample, and the first after Reset(), pass unchanged.
#ifndef ORIENT_CORE_CONTINUITY_H_
#define ORIENT_CORE_CONTINUITY_H_

#include <array>

#include "absl/types/span.h"
#include "orient/core/spec.h"

namespace orient {

class Continuity {
 public:
  explicit Continuity(const Spec& to);

  // Adjusts one output orientation (OrientationValueCount(to) values, in to's order and unit)
  // in place.
  void Apply(absl::Span<double> values, bool gimbal_locked);
  // Forgets the previous sample.
  void Reset() { has_previous_ = false; }

 private:
  enum class Kind { kNone, kQuaternion, kEuler };
  void ApplyEuler(double* a, bool gimbal_locked);

  Kind kind_ = Kind::kNone;
  int axes_[3] = {0, 0, 0};
  bool intrinsic_ = true;
  bool proper_ = false;
  bool reversed_ = false;  // rpy lists the sequence's angles last first
  double half_turn_ = 0;   // π or 180, in the spec's unit
  bool degrees_ = false;
  bool has_previous_ = false;
  std::array<double, 4> previous_{};  // in sequence order for Euler
};

}  // namespace orient

#endif  // ORIENT_CORE_CONTINUITY_H_

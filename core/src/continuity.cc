#include "orient/core/continuity.h"

#include <cmath>

#include "internal/codec.h"
#include "internal/kernels.h"

namespace orient {
namespace {

// Returns a + 2·half_turn·k for the integer k that brings it nearest to `near`.
double Unwrap(double a, double near, double half_turn) {
  const double period = 2 * half_turn;
  return a + period * std::round((near - a) / period);
}

double Distance2(const double* a, const double* b) {
  double d = 0;
  for (int i = 0; i < 3; ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
  return d;
}

}  // namespace

Continuity::Continuity(const Spec& to) {
  if (!to.has_orientation) return;  // a record of items alone: nothing to keep continuous
  const internal::Layout L = internal::MakeLayout(to);
  if (L.repr == Representation::kQuaternion) {
    kind_ = Kind::kQuaternion;
  } else if (L.repr == Representation::kEuler) {
    kind_ = Kind::kEuler;
    for (int i = 0; i < 3; ++i) axes_[i] = L.axes[i];
    intrinsic_ = L.intrinsic;
    proper_ = L.axes[0] == L.axes[2];
    reversed_ = L.reversed;
    degrees_ = L.degrees;
    half_turn_ = L.degrees ? 180.0 : internal::kPi;
  }
}

void Continuity::Apply(absl::Span<double> values, bool gimbal_locked) {
  if (kind_ == Kind::kQuaternion) {
    if (has_previous_) {
      double dot = 0;
      for (int i = 0; i < 4; ++i) dot += values[i] * previous_[i];
      if (dot < 0) {
        for (int i = 0; i < 4; ++i) values[i] = -values[i];
      }
    }
    for (int i = 0; i < 4; ++i) previous_[i] = values[i];
    has_previous_ = true;
  } else if (kind_ == Kind::kEuler) {
    double a[3] = {reversed_ ? values[2] : values[0], values[1], reversed_ ? values[0] : values[2]};
    ApplyEuler(a, gimbal_locked);
    values[0] = reversed_ ? a[2] : a[0];
    values[1] = a[1];
    values[2] = reversed_ ? a[0] : a[2];
  }
}

void Continuity::ApplyEuler(double* a, bool gimbal_locked) {
  if (!has_previous_) {
    for (int i = 0; i < 3; ++i) previous_[i] = a[i];
    has_previous_ = true;
    return;
  }
  const double* p = previous_.data();
  if (gimbal_locked) {
    // Only a1 ± a3 is defined here. Hold a3 and give a1 the rest: find the sign that keeps
    // the rotation (which depends on the sequence and the end of the range) by trying both.
    const double to_rad = degrees_ ? internal::kRadPerDeg : 1.0;
    const internal::Quat target = internal::Canonical(internal::EulerToQuat(
        axes_[0], axes_[1], axes_[2], intrinsic_, a[0] * to_rad, a[1] * to_rad, a[2] * to_rad));
    double best[3] = {a[0], a[1], a[2]};
    double best_err = 1e300;
    for (double sign : {1.0, -1.0}) {
      const double c[3] = {a[0] + sign * (a[2] - p[2]), a[1], p[2]};
      const internal::Quat q = internal::EulerToQuat(axes_[0], axes_[1], axes_[2], intrinsic_,
                                                     c[0] * to_rad, c[1] * to_rad, c[2] * to_rad);
      const double dot =
          std::fabs(q.w * target.w + q.x * target.x + q.y * target.y + q.z * target.z);
      const double err = 1 - dot;
      if (err < best_err) {
        best_err = err;
        for (int i = 0; i < 3; ++i) best[i] = c[i];
      }
    }
    for (int i = 0; i < 3; ++i) a[i] = best[i];
    a[0] = Unwrap(a[0], p[0], half_turn_);
    a[1] = Unwrap(a[1], p[1], half_turn_);
  } else {
    // The two angle sets of the rotation, each unwrapped; keep the nearer.
    double s1[3] = {a[0], a[1], a[2]};
    double s2[3] = {a[0] + half_turn_, proper_ ? -a[1] : half_turn_ - a[1], a[2] + half_turn_};
    for (double* s : {s1, s2}) {
      for (int i = 0; i < 3; ++i) s[i] = Unwrap(s[i], p[i], half_turn_);
    }
    const double* best = Distance2(s1, p) <= Distance2(s2, p) ? s1 : s2;
    for (int i = 0; i < 3; ++i) a[i] = best[i];
  }
  for (int i = 0; i < 3; ++i) previous_[i] = a[i];
}

}  // namespace orient

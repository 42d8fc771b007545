#include "orient/core/slerp.h"

#include <cmath>

#include "internal/kernels.h"

namespace orient {
namespace {

// sin(aθ)/sin(θ), accurate as θ → 0 (where it tends to a).
double SinRatio(double a, double theta) {
  if (theta < 1e-4) return a * (1 + (1 - a * a) * theta * theta / 6);
  return std::sin(a * theta) / std::sin(theta);
}

}  // namespace

Quaternion Slerp(const Quaternion& q0, const Quaternion& q1, double t) {
  const double s = q0.Dot(q1) < 0 ? -1.0 : 1.0;
  const double b[4] = {s * q1.w(), s * q1.x(), s * q1.y(), s * q1.z()};
  const double a[4] = {q0.w(), q0.x(), q0.y(), q0.z()};
  // θ, the angle between the two 4-vectors, from |a − b| and |a + b|: accurate at every
  // angle, unlike acos(a·b) near 0.
  const double diff = internal::Norm4(a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]);
  const double sum = internal::Norm4(a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]);
  const double theta = 2 * std::atan2(diff, sum);
  if (t == 0) return q0;
  if (t == 1) return Quaternion::FromUnitWxyzUnchecked(b[0], b[1], b[2], b[3]);
  const double k0 = SinRatio(1 - t, theta), k1 = SinRatio(t, theta);
  internal::Quat r{k0 * a[0] + k1 * b[0], k0 * a[1] + k1 * b[1], k0 * a[2] + k1 * b[2],
                   k0 * a[3] + k1 * b[3]};
  r = internal::Normalized(r, internal::Norm4(r.w, r.x, r.y, r.z));  // rounding only
  return Quaternion::FromUnitWxyzUnchecked(r.w, r.x, r.y, r.z);
}

}  // namespace orient

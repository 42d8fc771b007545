#include "orient/core/quaternion.h"

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_format.h"
#include "internal/kernels.h"

namespace orient {

absl::StatusOr<Quaternion> Quaternion::FromWxyz(double w, double x, double y, double z) {
  if (!std::isfinite(w) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "quaternion (w, x, y, z) = (%g, %g, %g, %g): every value must be finite", w, x, y, z));
  }
  const double norm = internal::Norm4(w, x, y, z);
  if (norm < kMinQuaternionNorm) {
    return absl::InvalidArgumentError(
        absl::StrFormat("quaternion (w, x, y, z) = (%g, %g, %g, %g): norm %g is below %g", w, x, y,
                        z, norm, kMinQuaternionNorm));
  }
  const internal::Quat q = internal::Normalized({w, x, y, z}, norm);
  return Quaternion(q.w, q.x, q.y, q.z);
}

absl::StatusOr<Quaternion> Quaternion::FromXyzw(double x, double y, double z, double w) {
  return FromWxyz(w, x, y, z);
}

Quaternion Quaternion::Canonical() const {
  const internal::Quat q = internal::Canonical({w_, x_, y_, z_});
  return Quaternion(q.w, q.x, q.y, q.z);
}

Quaternion Quaternion::operator*(const Quaternion& b) const {
  const internal::Quat q = internal::Mul({w_, x_, y_, z_}, {b.w_, b.x_, b.y_, b.z_});
  return Quaternion(q.w, q.x, q.y, q.z);
}

std::array<double, 3> Quaternion::Rotate(const std::array<double, 3>& v) const {
  // v' = v + 2w(u × v) + 2u × (u × v), u = (x, y, z).
  const double tx = 2 * (y_ * v[2] - z_ * v[1]);
  const double ty = 2 * (z_ * v[0] - x_ * v[2]);
  const double tz = 2 * (x_ * v[1] - y_ * v[0]);
  return {v[0] + w_ * tx + (y_ * tz - z_ * ty), v[1] + w_ * ty + (z_ * tx - x_ * tz),
          v[2] + w_ * tz + (x_ * ty - y_ * tx)};
}

std::string Quaternion::ToString() const {
  return absl::StrFormat("(w, x, y, z) = (%.17g, %.17g, %.17g, %.17g)", w_, x_, y_, z_);
}

double AngleBetween(const Quaternion& a, const Quaternion& b) {
  // The relative rotation a* ⊗ b; 2·atan2(|v|, |w|) is accurate at every angle.
  const internal::Quat r =
      internal::Mul(internal::Conj({a.w(), a.x(), a.y(), a.z()}), {b.w(), b.x(), b.y(), b.z()});
  const double s = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
  return 2 * std::atan2(s, std::fabs(r.w));
}

}  // namespace orient

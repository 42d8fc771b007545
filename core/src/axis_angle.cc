#include "orient/core/axis_angle.h"

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "internal/codec.h"

namespace orient {
namespace {

using internal::Quat;

absl::Status NonFinite(const char* what, absl::Span<const double> v) {
  return absl::InvalidArgumentError(
      absl::StrFormat("%s (%s): every value must be finite", what, absl::StrJoin(v, ", ")));
}

bool AllFinite(absl::Span<const double> v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

Quaternion Wrap(const Quat& q) {
  const Quat c = internal::Canonical(q);
  return Quaternion::FromUnitWxyzUnchecked(c.w, c.x, c.y, c.z);
}

// Writes q in representation r (radians, active) through the codec's encoder, so the types
// and the batch path share one definition of each output rule.
void EncodeAs(Representation r, const Quaternion& q, double* out) {
  internal::Layout L;
  L.repr = r;
  SampleStatus st;
  internal::Encode(L, internal::Canonical({q.w(), q.x(), q.y(), q.z()}), out, &st);
}

}  // namespace

absl::StatusOr<Quaternion> AxisAngle::ToQuaternion() const {
  const double v[4] = {axis[0], axis[1], axis[2], angle};
  if (!AllFinite(v)) return NonFinite("axis-angle", v);
  Quat q;
  SampleStatus st;
  if (!internal::DecodeAxisAngle(v, angle, &q, &st)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "axis-angle has a zero axis with angle %g: a non-zero angle needs a non-zero axis", angle));
  }
  return Wrap(q);
}

AxisAngle AxisAngle::FromQuaternion(const Quaternion& q) {
  double out[4];
  EncodeAs(Representation::kAxisAngle, q, out);
  return AxisAngle{{out[0], out[1], out[2]}, out[3]};
}

absl::StatusOr<Quaternion> RotationVector::ToQuaternion() const {
  if (!AllFinite(v)) return NonFinite("rotation vector", v);
  return Wrap(internal::RotationVectorToQuat(v[0], v[1], v[2]));
}

RotationVector RotationVector::FromQuaternion(const Quaternion& q) {
  RotationVector r;
  EncodeAs(Representation::kRotationVector, q, r.v.data());
  return r;
}

absl::StatusOr<Quaternion> Mrp::ToQuaternion() const {
  if (!AllFinite(p)) return NonFinite("MRP", p);
  return Wrap(internal::MrpToQuat(p[0], p[1], p[2]));
}

Mrp Mrp::FromQuaternion(const Quaternion& q) {
  Mrp r;
  EncodeAs(Representation::kMrp, q, r.p.data());
  return r;
}

}  // namespace orient

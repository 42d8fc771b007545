// Reading and writing one sample of a spec: values ⇄ a unit quaternion.
//
// A Layout is a Spec flattened once for the hot loop (ypr and rpy become their Euler
// sequence, units become a scale). Decode validates (docs/conventions.md §4) and applies
// `passive`; Encode applies `passive` and the output rules of §3. Neither allocates.
#ifndef ORIENT_CORE_INTERNAL_CODEC_H_
#define ORIENT_CORE_INTERNAL_CODEC_H_

#include <cmath>
#include <string>

#include "internal/kernels.h"
#include "internal/matrix_check.h"
#include "internal/nearest_rotation.h"
#include "orient/core/convert.h"
#include "orient/core/euler.h"
#include "orient/core/spec.h"

namespace orient::internal {

struct Layout {
  Representation repr = Representation::kQuaternion;  // never kYpr or kRpy
  int axes[3] = {0, 0, 0};                            // Euler only
  bool intrinsic = true;
  bool reversed = false;  // rpy: the values list the angles last first
  bool degrees = false;
  bool xyzw = false;
  bool colmajor = false;
  bool orthonormalize = false;
  bool passive = false;
  int width = 4;
};

Layout MakeLayout(const Spec& spec);

// The message for a rejected sample of `spec`, without the spec itself
// ("quaternion norm 3e-12 is below 1e-9: too small to normalise").
std::string SampleErrorText(const SampleStatus& s, const Spec& spec);

inline bool Reject(SampleStatus* st, SampleError e, double detail, int index = 0) {
  st->error = e;
  st->detail = detail;
  st->value_index = static_cast<uint16_t>(index);
  return false;
}

inline double Norm3(double a, double b, double c) { return Norm4(a, b, c, 0); }

// sin(θ/2)/θ, accurate as θ → 0.
inline double HalfSinc(double theta) {
  if (std::fabs(theta) < 1e-3) {
    const double t2 = theta * theta;
    return 0.5 - t2 / 48 + t2 * t2 / 3840;
  }
  return std::sin(theta / 2) / theta;
}

// Whether Encode(L) gives the same values for every positive scale of its quaternion: the
// Euler angles do (atan2 of component pairs), and so does the matrix (QuatToMatrix divides by
// |q|²). For them a quaternion input is not normalised (see DecodeQuaternion), which saves a
// square root, a division and a rounding.
inline bool EncodeIsScaleFree(const Layout& L) {
  return L.repr == Representation::kMatrix || L.repr == Representation::kEuler ||
         L.repr == Representation::kYpr || L.repr == Representation::kRpy;
}

// The norms² a quaternion input may keep for a scale-free encoder: their squares neither
// overflow nor vanish. Below it lies kMinQuaternionNorm², which is rejected.
inline constexpr double kMinRawNorm2 = 1e-17;
inline constexpr double kMaxRawNorm2 = 1e290;

// unit = false: a quaternion whose norm² is within [kMinRawNorm2, kMaxRawNorm2] is returned
// as given, for a scale-free encoder; any other is normalised (or rejected) as with unit.
inline bool DecodeQuaternion(const double* v, bool xyzw, bool unit, Quat* q, SampleStatus* st) {
  const Quat raw = xyzw ? Quat{v[3], v[0], v[1], v[2]} : Quat{v[0], v[1], v[2], v[3]};
  if (!unit) {
    const double n2 = raw.w * raw.w + raw.x * raw.x + raw.y * raw.y + raw.z * raw.z;
    if (n2 >= kMinRawNorm2 && n2 <= kMaxRawNorm2) {
      *q = raw;
      return true;
    }
  }
  const double norm = Norm4(raw.w, raw.x, raw.y, raw.z);
  if (norm < kMinQuaternionNorm) return Reject(st, SampleError::kQuaternionNormTooSmall, norm);
  *q = Normalized(raw, norm);
  return true;
}

inline bool DecodeMatrix(const double* v, bool colmajor, bool orthonormalize, Quat* q,
                         SampleStatus* st) {
  double m[9];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[3 * r + c] = colmajor ? v[3 * c + r] : v[3 * r + c];
  }
  if (orthonormalize) {
    if (!NearestRotation(m, q)) return Reject(st, SampleError::kMatrixDegenerate, 0);
    return true;
  }
  const MatrixCheck check = CheckMatrix(m);
  if (check.verdict == MatrixCheck::kNotOrthonormal) {
    return Reject(st, SampleError::kMatrixNotOrthonormal, check.value);
  }
  if (check.verdict == MatrixCheck::kReflection) {
    return Reject(st, SampleError::kMatrixReflection, check.value);
  }
  *q = MatrixToQuat(m);
  return true;
}

// v = (ax, ay, az, angle), angle in radians.
inline bool DecodeAxisAngle(const double* v, double angle, Quat* q, SampleStatus* st) {
  double a[3] = {v[0], v[1], v[2]};
  double n = Norm3(a[0], a[1], a[2]);
  if (n == 0) {
    if (angle != 0) return Reject(st, SampleError::kZeroAxis, angle);
    *q = {1, 0, 0, 0};
    return true;
  }
  if (!(n > 1e-290 && n < 1e290)) {  // a tiny or huge axis: scale it to its largest value
    const double m = std::fmax(std::fmax(std::fabs(a[0]), std::fabs(a[1])), std::fabs(a[2]));
    for (double& c : a) c /= m;  // so that neither n (huge) nor 1/n (subnormal) overflows
    n = Norm3(a[0], a[1], a[2]);
  }
  const double s = std::sin(angle / 2) / n;
  *q = {std::cos(angle / 2), a[0] * s, a[1] * s, a[2] * s};
  return true;
}

// v = axis · angle in radians.
inline Quat RotationVectorToQuat(double x, double y, double z) {
  const double theta = Norm3(x, y, z);
  if (std::isinf(theta)) {  // finite values whose norm overflows: work with θ/2 (exact halves)
    const double h = Norm3(x / 2, y / 2, z / 2), sh = std::sin(h);
    return {std::cos(h), x / 2 / h * sh, y / 2 / h * sh, z / 2 / h * sh};
  }
  const double s = HalfSinc(theta);
  return {std::cos(theta / 2), x * s, y * s, z * s};
}

inline Quat MrpToQuat(double x, double y, double z) {
  double n2 = x * x + y * y + z * z;
  if (n2 > 1) {  // the shadow set −p/|p|², same rotation, keeps the sums in range
    x = -x / n2, y = -y / n2, z = -z / n2;
    n2 = 1 / n2;
  }
  const double d = 1 / (1 + n2);
  return {(1 - n2) * d, 2 * x * d, 2 * y * d, 2 * z * d};
}

// Reads one sample. Returns false (with st filled) for a bad one. unit = false: see
// DecodeQuaternion.
inline bool Decode(const Layout& L, const double* v, Quat* q, SampleStatus* st, bool unit = true) {
  for (int i = 0; i < L.width; ++i) {
    if (!std::isfinite(v[i])) return Reject(st, SampleError::kNonFinite, v[i], i);
  }
  const double scale = L.degrees ? kRadPerDeg : 1.0;
  switch (L.repr) {
    case Representation::kQuaternion:
      if (!DecodeQuaternion(v, L.xyzw, unit, q, st)) return false;
      break;
    case Representation::kEuler:
    case Representation::kYpr:
    case Representation::kRpy: {
      const double a1 = (L.reversed ? v[2] : v[0]) * scale, a2 = v[1] * scale;
      const double a3 = (L.reversed ? v[0] : v[2]) * scale;
      *q = EulerToQuat(L.axes[0], L.axes[1], L.axes[2], L.intrinsic, a1, a2, a3);
      break;
    }
    case Representation::kMatrix:
      if (!DecodeMatrix(v, L.colmajor, L.orthonormalize, q, st)) return false;
      break;
    case Representation::kAxisAngle:
      if (!DecodeAxisAngle(v, v[3] * scale, q, st)) return false;
      break;
    case Representation::kRotationVector:
      *q = RotationVectorToQuat(v[0] * scale, v[1] * scale, v[2] * scale);
      break;
    case Representation::kMrp:
      *q = MrpToQuat(v[0], v[1], v[2]);
      break;
  }
  if (L.passive) *q = Conj(*q);
  return true;
}

// Returns rad in degrees, clamped to [lo, hi] degrees so that rounding in the unit change
// cannot leave the contract's range.
inline double Degrees(double rad, double lo, double hi) {
  const double d = rad * kDegPerRad;
  return d < lo ? lo : (d > hi ? hi : d);
}

// Writes one sample of q (unit). Sets st->gimbal_lock for Euler outputs.
inline void Encode(const Layout& L, Quat q, double* out, SampleStatus* st) {
  if (L.passive) q = Conj(q);
  q = Canonical(q);
  switch (L.repr) {
    case Representation::kQuaternion:
      if (L.xyzw) {
        out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
      } else {
        out[0] = q.w, out[1] = q.x, out[2] = q.y, out[3] = q.z;
      }
      return;
    case Representation::kEuler:
    case Representation::kYpr:
    case Representation::kRpy: {
      double a[3];
      st->gimbal_lock =
          QuatToEuler(q, L.axes[0], L.axes[1], L.axes[2], L.intrinsic, kGimbalLockTolerance, a);
      if (L.degrees) {
        const bool proper = L.axes[0] == L.axes[2];
        a[0] = Degrees(a[0], -180, 180);
        a[1] = proper ? Degrees(a[1], 0, 180) : Degrees(a[1], -90, 90);
        a[2] = Degrees(a[2], -180, 180);
        if (a[0] == -180) a[0] = 180;  // (−180, 180]: a rounded −180 is the angle 180
        if (a[2] == -180) a[2] = 180;
      }
      out[0] = L.reversed ? a[2] : a[0], out[1] = a[1], out[2] = L.reversed ? a[0] : a[2];
      return;
    }
    case Representation::kMatrix: {
      double m[9];
      QuatToMatrix(q, m);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) out[L.colmajor ? 3 * c + r : 3 * r + c] = m[3 * r + c];
      }
      return;
    }
    case Representation::kAxisAngle: {
      const double s = Norm3(q.x, q.y, q.z);
      if (s == 0) {
        out[0] = 1, out[1] = 0, out[2] = 0, out[3] = 0;
        return;
      }
      if (s < 1e-290) {  // the norm of subnormal values keeps few bits: scale them up first
        const double m = std::fmax(std::fmax(std::fabs(q.x), std::fabs(q.y)), std::fabs(q.z));
        const double n = Norm3(q.x / m, q.y / m, q.z / m);
        out[0] = q.x / m / n, out[1] = q.y / m / n, out[2] = q.z / m / n;
      } else {
        out[0] = q.x / s, out[1] = q.y / s, out[2] = q.z / s;
      }
      const double angle = 2 * std::atan2(s, q.w);
      out[3] = L.degrees ? Degrees(angle, 0, 180) : angle;
      return;
    }
    case Representation::kRotationVector: {
      const double s = Norm3(q.x, q.y, q.z);
      if (s == 0) {
        out[0] = 0, out[1] = 0, out[2] = 0;
        return;
      }
      const double k = 2 * std::atan2(s, q.w) / s * (L.degrees ? kDegPerRad : 1.0);
      out[0] = q.x * k, out[1] = q.y * k, out[2] = q.z * k;
      return;
    }
    case Representation::kMrp: {
      const double d = 1 / (1 + q.w);  // w ≥ 0, so |p| ≤ 1
      out[0] = q.x * d, out[1] = q.y * d, out[2] = q.z * d;
      return;
    }
  }
}

}  // namespace orient::internal

#endif  // ORIENT_CORE_INTERNAL_CODEC_H_

// Scalar kernels on raw doubles: the reference every faster path is held to.
//
// No validation happens here: callers check finiteness, norms and the like first. All
// quaternions are Hamilton (w, x, y, z), active, body-to-world; matrices row-major.
#ifndef ORIENT_CORE_INTERNAL_KERNELS_H_
#define ORIENT_CORE_INTERNAL_KERNELS_H_

#include <cmath>

namespace orient::internal {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kHalfPi = kPi / 2;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;

struct Quat {
  double w, x, y, z;
};

inline Quat Conj(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }

inline Quat Mul(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

// The canonical sign (docs/conventions.md §3): w ≥ 0; where w = 0, the first non-zero of x, y, z
// is positive. −0 counts as 0, so (−0, 0, 1, 0) stays as it is.
inline Quat Canonical(const Quat& q) {
  bool flip;
  if (q.w != 0) {
    flip = q.w < 0;
  } else if (q.x != 0) {
    flip = q.x < 0;
  } else if (q.y != 0) {
    flip = q.y < 0;
  } else {
    flip = q.z < 0;
  }
  Quat r = flip ? Quat{-q.w, -q.x, -q.y, -q.z} : q;
  if (r.w == 0) r.w = 0;  // turns −0 into +0
  return r;
}

// Returns the Euclidean norm of (a, b, c, d) without overflow or needless underflow.
inline double Norm4(double a, double b, double c, double d) {
  double n2 = a * a + b * b + c * c + d * d;
  if (n2 > 1e-290 && n2 < 1e290) return std::sqrt(n2);
  double m =
      std::fmax(std::fmax(std::fabs(a), std::fabs(b)), std::fmax(std::fabs(c), std::fabs(d)));
  if (m == 0) return 0;
  a /= m, b /= m, c /= m, d /= m;
  return m * std::sqrt(a * a + b * b + c * c + d * d);
}

// Returns q / norm for norm = Norm4(q) > 0: a unit quaternion for any finite q.
inline Quat Normalized(const Quat& q, double norm) {
  if (std::isinf(norm)) {  // finite values whose norm overflows (≈ DBL_MAX): halve exactly first
    const Quat h{q.w / 2, q.x / 2, q.y / 2, q.z / 2};
    const double n = Norm4(h.w, h.x, h.y, h.z);
    return {h.w / n, h.x / n, h.y / n, h.z / n};
  }
  double s = 1.0 / norm;
  if (!std::isfinite(s)) {  // norm subnormal: divide instead of scaling
    return {q.w / norm, q.x / norm, q.y / norm, q.z / norm};
  }
  return {q.w * s, q.x * s, q.y * s, q.z * s};
}

// Returns a into (−π, π], for a in (−3π, 3π].
inline double WrapPi(double a) {
  if (a > kPi) a -= 2 * kPi;
  if (a <= -kPi) a += 2 * kPi;
  return a;
}

// Row-major R(q/|q|) for any q with |q|² in [kMinRawNorm2, kMaxRawNorm2] (codec.h): 2/|q|²
// takes the place of the 2 of the unit formula, so a scaled q needs no square root. For a unit q
// (|q|² rounding to 1) the result is the unit formula's, bit for bit.
inline void QuatToMatrix(const Quat& q, double* m) {
  const double s = 2 / (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  const double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  m[0] = 1 - s * (yy + zz);
  m[1] = s * (xy - wz);
  m[2] = s * (xz + wy);
  m[3] = s * (xy + wz);
  m[4] = 1 - s * (xx + zz);
  m[5] = s * (yz - wx);
  m[6] = s * (xz - wy);
  m[7] = s * (yz + wx);
  m[8] = 1 - s * (xx + yy);
}

// The quaternion of a row-major rotation matrix by Shepperd's method (the branch on the
// largest of w², x², y², z² keeps it accurate for every angle); unit, canonical sign.
inline Quat MatrixToQuat(const double* m) {
  const double t = m[0] + m[4] + m[8];
  Quat q;
  if (t >= m[0] && t >= m[4] && t >= m[8]) {
    const double s = 2 * std::sqrt(1 + t);  // 4w
    q = {s / 4, (m[7] - m[5]) / s, (m[2] - m[6]) / s, (m[3] - m[1]) / s};
  } else if (m[0] >= m[4] && m[0] >= m[8]) {
    const double s = 2 * std::sqrt(1 + m[0] - m[4] - m[8]);  // 4x
    q = {(m[7] - m[5]) / s, s / 4, (m[1] + m[3]) / s, (m[2] + m[6]) / s};
  } else if (m[4] >= m[8]) {
    const double s = 2 * std::sqrt(1 - m[0] + m[4] - m[8]);  // 4y
    q = {(m[2] - m[6]) / s, (m[1] + m[3]) / s, s / 4, (m[5] + m[7]) / s};
  } else {
    const double s = 2 * std::sqrt(1 - m[0] - m[4] + m[8]);  // 4z
    q = {(m[3] - m[1]) / s, (m[2] + m[6]) / s, (m[5] + m[7]) / s, s / 4};
  }
  return Canonical(Normalized(q, Norm4(q.w, q.x, q.y, q.z)));
}

inline double Component(const Quat& q, int axis) {
  return axis == 0 ? q.x : (axis == 1 ? q.y : q.z);
}
inline void SetComponent(Quat& q, int axis, double v) {
  (axis == 0 ? q.x : (axis == 1 ? q.y : q.z)) = v;
}

// ε_ijk for distinct axes i, j and k = 3 − i − j: +1 for cyclic (x→y→z), −1 otherwise.
inline int LeviCivita(int i, int j) { return (j - i + 3) % 3 == 1 ? 1 : -1; }

// Euler angles of a unit q for the axes (i, j, k) of a sequence; see euler.h for the
// conventions. Bernardes & Viollet (2022): a Tait–Bryan sequence (i, j, k) becomes the
// proper sequence (i, j, i) after q ⊗ q_j(π/2), since q_j(π/2) carries e_i to −ε·e_k; a
// proper sequence is read off directly as
//   w = cos(b) cos(s), q_i = cos(b) sin(s), q_j = sin(b) cos(d), ε·q_k = sin(b) sin(d)
// with b = a2/2, s = (a1 + a3)/2, d = (a1 − a3)/2. Returns true if gimbal-locked.
inline bool QuatToEuler(const Quat& q, int s1, int s2, int s3, bool intrinsic, double tolerance,
                        double* out) {
  // Extrinsic (s1, s2, s3) with angles (a1, a2, a3) is intrinsic (s3, s2, s1) with
  // angles (a3, a2, a1): work in the intrinsic form.
  const int i = intrinsic ? s1 : s3;
  const int j = s2;
  const int k = intrinsic ? s3 : s1;
  const bool proper = i == k;
  const int third = proper ? 3 - i - j : k;
  const int eps = LeviCivita(i, j);  // ε_(i, j, third)
  const double qi = Component(q, i), qj = Component(q, j), qk = Component(q, third);
  double a, b, c, d;
  if (proper) {
    a = q.w, b = qi, c = qj, d = eps * qk;
  } else {
    a = q.w - qj, b = qi - eps * qk, c = qj + q.w, d = qi + eps * qk;
  }
  const double mid = 2 * std::atan2(std::hypot(c, d), std::hypot(a, b));  // ∈ [0, π]
  const double half_sum = std::atan2(b, a);
  const double half_diff = std::atan2(d, c);
  const bool low = mid <= tolerance;
  const bool high = mid >= kPi - tolerance;
  double first, last;  // of the intrinsic proper form
  if (!low && !high) {
    first = half_sum + half_diff;
    last = half_sum - half_diff;
  } else if (intrinsic) {  // the listed third angle is `last`: zero it
    first = low ? 2 * half_sum : 2 * half_diff;
    last = 0;
  } else {  // the listed third angle is `first`: zero it
    first = 0;
    last = low ? 2 * half_sum : -2 * half_diff;
  }
  double middle = mid;
  if (!proper) {
    middle = mid - kHalfPi;
    last = -eps * last;
  }
  first = WrapPi(first);
  last = WrapPi(last);
  if (first == 0) first = 0;  // no −0 in a zeroed angle
  if (last == 0) last = 0;
  if (intrinsic) {
    out[0] = first, out[1] = middle, out[2] = last;
  } else {
    out[0] = last, out[1] = middle, out[2] = first;
  }
  return low || high;
}

// The quaternion (not yet canonical) of angles a1, a2, a3 (radians) about the axes
// (s1, s2, s3) of a sequence.
inline Quat EulerToQuat(int s1, int s2, int s3, bool intrinsic, double a1, double a2, double a3) {
  const int i = intrinsic ? s1 : s3;
  const int j = s2;
  const int k = intrinsic ? s3 : s1;
  const double alpha = intrinsic ? a1 : a3;
  const double gamma = intrinsic ? a3 : a1;
  const double cb = std::cos(a2 / 2), sb = std::sin(a2 / 2);
  Quat q{0, 0, 0, 0};
  if (i == k) {
    const int third = 3 - i - j;
    const int eps = LeviCivita(i, j);
    // Halves first (exact for normal numbers, so the same bits): the sum of two angles near
    // DBL_MAX would overflow to ±inf.
    const double s = alpha / 2 + gamma / 2, d = alpha / 2 - gamma / 2;
    q.w = cb * std::cos(s);
    SetComponent(q, i, cb * std::sin(s));
    SetComponent(q, j, sb * std::cos(d));
    SetComponent(q, third, eps * sb * std::sin(d));
  } else {
    const int eps = LeviCivita(i, j);
    const double ca = std::cos(alpha / 2), sa = std::sin(alpha / 2);
    const double cg = std::cos(gamma / 2), sg = std::sin(gamma / 2);
    q.w = ca * cb * cg - eps * sa * sb * sg;
    SetComponent(q, i, sa * cb * cg + eps * ca * sb * sg);
    SetComponent(q, j, ca * sb * cg - eps * sa * cb * sg);
    SetComponent(q, k, ca * cb * sg + eps * sa * sb * cg);
  }
  return q;
}

}  // namespace orient::internal

#endif  // ORIENT_CORE_INTERNAL_KERNELS_H_

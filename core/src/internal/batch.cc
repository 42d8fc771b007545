#include "internal/batch.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "internal/matrix_avx512.h"
#include "internal/simd_math.h"

// Flags cross the loops as doubles (0 or 1): a narrower type in a loop of doubles stops GCC
// 12's vectoriser.
// Each hot loop is built three times and picked at run time by the CPU it finds. Results
// are the same bits on all three: no contraction, no reassociation (see simd_math.h).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(ORIENT_NO_TARGET_CLONES)
#define ORIENT_KERNEL __attribute__((target_clones("avx512f", "avx2", "default"), noinline))
#else
#define ORIENT_KERNEL __attribute__((noinline))
#endif

namespace orient::internal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Fast-path range of a quaternion's squared norm, where it may also keep its scale: outside
// it the scalar path decides (rejection near kMinQuaternionNorm², rescaling near overflow).
constexpr double kMinFastNorm2 = kMinRawNorm2;
constexpr double kMaxFastNorm2 = kMaxRawNorm2;

inline bool Finite(double v) { return v - v == 0; }  // false for NaN and ±inf

double* Component(QuatTile* t, int axis) { return axis == 0 ? t->x : (axis == 1 ? t->y : t->z); }
const double* Component(const QuatTile& t, int axis) {
  return axis == 0 ? t.x : (axis == 1 ? t.y : t.z);
}

// ---- decode ------------------------------------------------------------------------------

// The loops are templates on the value layout, so that every offset is a constant the
// vectoriser can group into interleaved loads and stores; each ORIENT_KERNEL below picks
// the instantiation and is what gets built per instruction set.
#define ORIENT_INLINE inline __attribute__((always_inline))

template <bool kXyzw, bool kUnit>
ORIENT_INLINE void DecodeQuat(const double* __restrict in, int n, QuatTile* __restrict t,
                              double* __restrict slow) {
  constexpr int ow = kXyzw ? 3 : 0, ox = kXyzw ? 0 : 1, oy = kXyzw ? 1 : 2, oz = kXyzw ? 2 : 3;
  for (int l = 0; l < n; ++l) {
    const double w = in[4 * l + ow], x = in[4 * l + ox], y = in[4 * l + oy];
    const double z = in[4 * l + oz];
    const double n2 = w * w + x * x + y * y + z * z;
    // n2 is NaN or inf if any value is, and the comparisons are then false.
    const bool ok = (n2 >= kMinFastNorm2) & (n2 <= kMaxFastNorm2);
    if (kUnit) {
      const double s = 1.0 / std::sqrt(ok ? n2 : 1.0);
      t->w[l] = w * s;
      t->x[l] = x * s;
      t->y[l] = y * s;
      t->z[l] = z * s;
    } else {
      t->w[l] = w;
      t->x[l] = x;
      t->y[l] = y;
      t->z[l] = z;
    }
    slow[l] = ok ? 0.0 : 1.0;
  }
}

ORIENT_KERNEL void DecodeQuatLoop(const double* in, int n, bool xyzw, bool unit, QuatTile* t,
                                  double* slow) {
  if (xyzw) {
    unit ? DecodeQuat<true, true>(in, n, t, slow) : DecodeQuat<true, false>(in, n, t, slow);
  } else {
    unit ? DecodeQuat<false, true>(in, n, t, slow) : DecodeQuat<false, false>(in, n, t, slow);
  }
}

// Whether any of n flags (0.0 or 1.0) is set: an integer OR, which vectorises.
typedef uint64_t __attribute__((may_alias)) FlagBits;
ORIENT_KERNEL bool AnySet(const double* flags, int n) {
  const FlagBits* b = reinterpret_cast<const FlagBits*>(flags);
  uint64_t any = 0;
  for (int l = 0; l < n; ++l) any |= b[l];
  return any != 0;
}

// Tait–Bryan (i, j, k) in the intrinsic form; alpha, gamma are the values at offsets oa, og.
template <bool kAlphaFirst>
ORIENT_INLINE void DecodeEulerTaitBryan(const double* __restrict in, int n, double scale,
                                        double eps, double* __restrict qi, double* __restrict qj,
                                        double* __restrict qk, double* __restrict qw,
                                        double* __restrict slow) {
  constexpr int oa = kAlphaFirst ? 0 : 2, og = kAlphaFirst ? 2 : 0;
  for (int l = 0; l < n; ++l) {
    const double ha = in[3 * l + oa] * scale / 2, hb = in[3 * l + 1] * scale / 2;
    const double hg = in[3 * l + og] * scale / 2;
    // One comparison (NaN and ±inf make it false): the vectoriser cannot combine booleans.
    const bool ok = Abs(ha) + Abs(hb) + Abs(hg) < kSinCosMaxArgument;
    double sa, ca, sb, cb, sg, cg;
    SinCos(ok ? ha : 0.0, &sa, &ca);
    SinCos(ok ? hb : 0.0, &sb, &cb);
    SinCos(ok ? hg : 0.0, &sg, &cg);
    qw[l] = ca * cb * cg - eps * sa * sb * sg;
    qi[l] = sa * cb * cg + eps * ca * sb * sg;
    qj[l] = ca * sb * cg - eps * sa * cb * sg;
    qk[l] = ca * cb * sg + eps * sa * sb * cg;
    slow[l] = ok ? 0.0 : 1.0;
  }
}

ORIENT_KERNEL void DecodeEulerTaitBryanLoop(const double* in, int n, bool alpha_first, double scale,
                                            double eps, double* qi, double* qj, double* qk,
                                            double* qw, double* slow) {
  if (alpha_first) {
    DecodeEulerTaitBryan<true>(in, n, scale, eps, qi, qj, qk, qw, slow);
  } else {
    DecodeEulerTaitBryan<false>(in, n, scale, eps, qi, qj, qk, qw, slow);
  }
}

// Proper (i, j, i) in the intrinsic form; q3 is the third axis' component.
template <bool kAlphaFirst>
ORIENT_INLINE void DecodeEulerProper(const double* __restrict in, int n, double scale, double eps,
                                     double* __restrict qi, double* __restrict qj,
                                     double* __restrict q3, double* __restrict qw,
                                     double* __restrict slow) {
  constexpr int oa = kAlphaFirst ? 0 : 2, og = kAlphaFirst ? 2 : 0;
  for (int l = 0; l < n; ++l) {
    const double alpha = in[3 * l + oa] * scale, gamma = in[3 * l + og] * scale;
    const double hb = in[3 * l + 1] * scale / 2;
    const double hs = (alpha + gamma) / 2, hd = (alpha - gamma) / 2;
    const bool ok = Abs(hs) + Abs(hd) + Abs(hb) < kSinCosMaxArgument;
    double ss, cs, sd, cd, sb, cb;
    SinCos(ok ? hs : 0.0, &ss, &cs);
    SinCos(ok ? hd : 0.0, &sd, &cd);
    SinCos(ok ? hb : 0.0, &sb, &cb);
    qw[l] = cb * cs;
    qi[l] = cb * ss;
    qj[l] = sb * cd;
    q3[l] = eps * sb * sd;
    slow[l] = ok ? 0.0 : 1.0;
  }
}

ORIENT_KERNEL void DecodeEulerProperLoop(const double* in, int n, bool alpha_first, double scale,
                                         double eps, double* qi, double* qj, double* q3, double* qw,
                                         double* slow) {
  if (alpha_first) {
    DecodeEulerProper<true>(in, n, scale, eps, qi, qj, q3, qw, slow);
  } else {
    DecodeEulerProper<false>(in, n, scale, eps, qi, qj, q3, qw, slow);
  }
}

// Nine SoA columns of a tile of input matrices, row-major m0 … m8. Reading the sample-major
// (stride 9) layout into them is a scalar loop: GCC 12 cannot vectorise groups of 9 (the
// output side goes through TripleTile instead).
struct MatrixTile {
  alignas(64) double m[9][kTile];
};

template <bool kColMajor>
ORIENT_INLINE void LoadMatrices(const double* __restrict in, int n, MatrixTile* __restrict mt) {
  for (int l = 0; l < n; ++l) {
    const double* v = in + 9 * l;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) mt->m[3 * r + c][l] = kColMajor ? v[3 * c + r] : v[3 * r + c];
    }
  }
}

ORIENT_KERNEL void LoadMatrices(const double* in, int n, bool colmajor, MatrixTile* mt) {
  colmajor ? LoadMatrices<true>(in, n, mt) : LoadMatrices<false>(in, n, mt);
}

// A rotation matrix checked (CheckMatrix) and read by Shepperd's method (MatrixToQuat).
ORIENT_KERNEL void DecodeMatrixLoop(const MatrixTile& __restrict mt, int n, QuatTile* __restrict t,
                                    double* __restrict slow) {
  for (int l = 0; l < n; ++l) {
    const double m0 = mt.m[0][l], m1 = mt.m[1][l], m2 = mt.m[2][l], m3 = mt.m[3][l];
    const double m4 = mt.m[4][l], m5 = mt.m[5][l], m6 = mt.m[6][l], m7 = mt.m[7][l];
    const double m8 = mt.m[8][l];
    const bool finite = Finite(m0) & Finite(m1) & Finite(m2) & Finite(m3) & Finite(m4) &
                        Finite(m5) & Finite(m6) & Finite(m7) & Finite(m8);
    // Every element of MᵀM − I (columns a, b), as CheckMatrix.
    const double e00 = Abs(m0 * m0 + m3 * m3 + m6 * m6 - 1.0);
    const double e01 = Abs(m0 * m1 + m3 * m4 + m6 * m7 - 0.0);
    const double e02 = Abs(m0 * m2 + m3 * m5 + m6 * m8 - 0.0);
    const double e11 = Abs(m1 * m1 + m4 * m4 + m7 * m7 - 1.0);
    const double e12 = Abs(m1 * m2 + m4 * m5 + m7 * m8 - 0.0);
    const double e22 = Abs(m2 * m2 + m5 * m5 + m8 * m8 - 1.0);
    const double worst = Max(Max(Max(e00, e01), Max(e02, e11)), Max(e12, e22));
    const double det =
        m0 * (m4 * m8 - m5 * m7) - m1 * (m3 * m8 - m5 * m6) + m2 * (m3 * m7 - m4 * m6);
    const bool ok = finite & (worst <= kOrthonormalTolerance) & (det >= 0);
    // Shepperd's method as MatrixToQuat: the branch on the largest of w², x², y², z².
    const double tr = m0 + m4 + m8;
    const bool c0 = (tr >= m0) & (tr >= m4) & (tr >= m8);
    const bool c1 = !c0 & (m0 >= m4) & (m0 >= m8);
    const bool c2 = !c0 & !c1 & (m4 >= m8);
    const double rad = c0   ? 1 + tr
                       : c1 ? 1 + m0 - m4 - m8
                       : c2 ? 1 - m0 + m4 - m8
                            : 1 - m0 - m4 + m8;
    const double s = 2 * std::sqrt((ok & (rad > 0)) ? rad : 1.0);  // 4× the largest
    const double big = s / 4;
    const double d0 = (m7 - m5) / s, d1 = (m2 - m6) / s, d2 = (m3 - m1) / s;
    const double s01 = (m1 + m3) / s, s02 = (m2 + m6) / s, s12 = (m5 + m7) / s;
    const double w = c0 ? big : c1 ? d0 : c2 ? d1 : d2;
    const double x = c0 ? d0 : c1 ? big : c2 ? s01 : s02;
    const double y = c0 ? d1 : c1 ? s01 : c2 ? big : s12;
    const double z = c0 ? d2 : c1 ? s02 : c2 ? s12 : big;
    const double inv = 1.0 / std::sqrt(w * w + x * x + y * y + z * z);
    t->w[l] = w * inv;
    t->x[l] = x * inv;
    t->y[l] = y * inv;
    t->z[l] = z * inv;
    slow[l] = ok ? 0.0 : 1.0;
  }
}

ORIENT_KERNEL void ConjugateLoop(int n, QuatTile* __restrict t) {
  for (int l = 0; l < n; ++l) {
    t->x[l] = -t->x[l];
    t->y[l] = -t->y[l];
    t->z[l] = -t->z[l];
  }
}

// ---- frames ------------------------------------------------------------------------------

ORIENT_KERNEL void ChangeFrameLoop(int n, const double* __restrict u0src,
                                   const double* __restrict u1src, const double* __restrict u2src,
                                   double s0, double s1, double s2, double dw, double dx, double dy,
                                   double dz, QuatTile* __restrict out) {
  for (int l = 0; l < n; ++l) {
    const double w = out->w[l];
    const double x = s0 * u0src[l], y = s1 * u1src[l], z = s2 * u2src[l];
    out->w[l] = dw * w - dx * x - dy * y - dz * z;
    out->x[l] = dw * x + dx * w + dy * z - dz * y;
    out->y[l] = dw * y - dx * z + dy * w + dz * x;
    out->z[l] = dw * z + dx * y - dy * x + dz * w;
  }
}

// ---- encode ------------------------------------------------------------------------------

// The canonical sign (codec.h Canonical): w ≥ 0, else the first non-zero of x, y, z > 0.
// Nested selects on single comparisons, which the vectoriser takes.
inline double CanonicalSign(double w, double x, double y, double z) {
  const double sz = z < 0 ? -1.0 : 1.0;
  const double sy = y != 0 ? (y < 0 ? -1.0 : 1.0) : sz;
  const double sx = x != 0 ? (x < 0 ? -1.0 : 1.0) : sy;
  return w != 0 ? (w < 0 ? -1.0 : 1.0) : sx;
}

template <bool kXyzw>
ORIENT_INLINE void EncodeQuat(const QuatTile& __restrict t, int n, double vsign,
                              double* __restrict out) {
  constexpr int ow = kXyzw ? 3 : 0, ox = kXyzw ? 0 : 1, oy = kXyzw ? 1 : 2, oz = kXyzw ? 2 : 3;
  for (int l = 0; l < n; ++l) {
    const double w = t.w[l], x = vsign * t.x[l], y = vsign * t.y[l], z = vsign * t.z[l];
    const double s = CanonicalSign(w, x, y, z);
    const double cw = s * w;
    out[4 * l + ow] = cw == 0 ? 0.0 : cw;  // no −0 in w
    out[4 * l + ox] = s * x;
    out[4 * l + oy] = s * y;
    out[4 * l + oz] = s * z;
  }
}

ORIENT_KERNEL void EncodeQuatLoop(const QuatTile& t, int n, double vsign, bool xyzw, double* out) {
  if (xyzw) {
    EncodeQuat<true>(t, n, vsign, out);
  } else {
    EncodeQuat<false>(t, n, vsign, out);
  }
}

// R(q/|q|) as QuatToMatrix (kernels.h), same operations in the same order; the encoder for
// CPUs without AVX-512F (matrix_avx512.h). The output goes through a TripleTile: the value at
// 9l + 3a + b of the output (a, b = r, c row-major; c, r column-major) is kept at
// t3->c[b][3l + a]. Both this loop and StoreTriples then move groups of three, which GCC
// vectorises; a group of nine (the matrix straight to its place) it does not.
struct TripleTile {
  alignas(64) double c[3][3 * kTile];
};

template <bool kColMajor>
ORIENT_INLINE void EncodeMatrix(const QuatTile& __restrict t, int n, double vsign,
                                TripleTile* __restrict t3) {
  double* __restrict c0 = t3->c[0];
  double* __restrict c1 = t3->c[1];
  double* __restrict c2 = t3->c[2];
  for (int l = 0; l < n; ++l) {
    const double w = t.w[l], x = vsign * t.x[l], y = vsign * t.y[l], z = vsign * t.z[l];
    const double s = 2 / (w * w + x * x + y * y + z * z);
    const double xx = x * x, yy = y * y, zz = z * z;
    const double xy = x * y, xz = x * z, yz = y * z;
    const double wx = w * x, wy = w * y, wz = w * z;
    const double m00 = 1 - s * (yy + zz), m01 = s * (xy - wz), m02 = s * (xz + wy);
    const double m10 = s * (xy + wz), m11 = 1 - s * (xx + zz), m12 = s * (yz - wx);
    const double m20 = s * (xz - wy), m21 = s * (yz + wx), m22 = 1 - s * (xx + yy);
    c0[3 * l] = m00;
    c1[3 * l] = kColMajor ? m10 : m01;
    c2[3 * l] = kColMajor ? m20 : m02;
    c0[3 * l + 1] = kColMajor ? m01 : m10;
    c1[3 * l + 1] = m11;
    c2[3 * l + 1] = kColMajor ? m21 : m12;
    c0[3 * l + 2] = kColMajor ? m02 : m20;
    c1[3 * l + 2] = kColMajor ? m12 : m21;
    c2[3 * l + 2] = m22;
  }
}

ORIENT_KERNEL void EncodeMatrixLoop(const QuatTile& t, int n, double vsign, bool colmajor,
                                    TripleTile* t3) {
  colmajor ? EncodeMatrix<true>(t, n, vsign, t3) : EncodeMatrix<false>(t, n, vsign, t3);
}

ORIENT_KERNEL void StoreTriples(const TripleTile& __restrict t3, int n, double* __restrict out) {
  for (int r = 0; r < 3 * n; ++r) {
    out[3 * r] = t3.c[0][r];
    out[3 * r + 1] = t3.c[1][r];
    out[3 * r + 2] = t3.c[2][r];
  }
}

inline double WrapPiFast(double a) {
  a = a > kPi ? a - 2 * kPi : a;
  return a <= -kPi ? a + 2 * kPi : a;
}

inline double DegreesClamped(double rad, double lo, double hi) {
  const double d = rad * kDegPerRad;
  return d < lo ? lo : (d > hi ? hi : d);
}

struct EulerPlan {
  int i, j, k, third;  // intrinsic-form axes
  double eps;
  bool proper, intrinsic, degrees, reversed;
  double vsign;  // −1 for a passive output
};

// QuatToEuler of kernels.h, lane by lane: the same formulas and the same order of operations,
// with Atan2 of simd_math.h.
template <bool kReversed, bool kProper, bool kIntrinsic>
ORIENT_INLINE void EncodeEuler(const QuatTile& __restrict t, int n, const EulerPlan& p,
                               double* __restrict out, double* __restrict locked_out) {
  const double* __restrict ci = Component(t, p.i);
  const double* __restrict cj = Component(t, p.j);
  const double* __restrict c3 = Component(t, p.third);
  const double eps = p.eps, vs = p.vsign;
  constexpr bool intrinsic = kIntrinsic;
  constexpr int o1 = kReversed ? 2 : 0, o3 = kReversed ? 0 : 2;
  // Locked: the intrinsic form keeps the whole angle in its first (intrinsic sequence) or
  // last (extrinsic) angle; at the high end that angle is ±2Δ.
  const double first_keeps = p.intrinsic ? 1.0 : 0.0, last_keeps = p.intrinsic ? 0.0 : 1.0;
  const double at_high_sign = p.intrinsic ? 2.0 : -2.0;
  // Tait–Bryan: a2 = mid − π/2 and the last angle is −ε times the proper form's.
  const double middle_offset = p.proper ? 0.0 : kHalfPi;
  const double last_scale = p.proper ? 1.0 : -eps;
  for (int l = 0; l < n; ++l) {
    const double w0 = t.w[l], x0 = vs * t.x[l], y0 = vs * t.y[l], z0 = vs * t.z[l];
    const double sg = CanonicalSign(w0, x0, y0, z0);
    const double w = sg * w0;
    const double qi = sg * vs * ci[l], qj = sg * vs * cj[l], qk = sg * vs * c3[l];
    const double a = kProper ? w : w - qj;
    const double b = kProper ? qi : qi - eps * qk;
    const double c = kProper ? qj : qj + w;
    const double d = kProper ? eps * qk : qi + eps * qk;
    const double mid = 2 * Atan2(std::sqrt(c * c + d * d), std::sqrt(a * a + b * b));
    const double half_sum = Atan2(b, a);
    const double half_diff = Atan2(d, c);
    const bool low = mid <= kGimbalLockTolerance;
    const bool high = mid >= kPi - kGimbalLockTolerance;
    // Unlocked: first = Σ + Δ, last = Σ − Δ. Locked: zero the listed third angle (the
    // intrinsic form's last for an intrinsic sequence, its first for an extrinsic one).
    // Every select below has two inputs: GCC 12 will not if-convert wider ones, and the
    // sequence's own choices are loop-invariant factors (exact: 0, ±1, a constant).
    const double lock_value = low ? 2 * half_sum : at_high_sign * half_diff;
    const double locked = low ? 1.0 : (high ? 1.0 : 0.0);
    const double unlocked_first = half_sum + half_diff;
    const double unlocked_last = half_sum - half_diff;
    const double locked_first = first_keeps * lock_value;
    const double locked_last = last_keeps * lock_value;
    double first = locked != 0 ? locked_first : unlocked_first;
    double last = locked != 0 ? locked_last : unlocked_last;
    const double middle_rad = mid - middle_offset;
    last = last_scale * last;
    first = WrapPiFast(first);
    last = WrapPiFast(last);
    first = first == 0 ? 0.0 : first;  // no −0 in a zeroed angle
    last = last == 0 ? 0.0 : last;
    const double r1 = intrinsic ? first : last;
    const double r3 = intrinsic ? last : first;
    out[3 * l + o1] = r1;
    out[3 * l + 1] = middle_rad;
    out[3 * l + o3] = r3;
    locked_out[l] = locked;
  }
}

ORIENT_KERNEL void EncodeEulerLoop(const QuatTile& t, int n, const EulerPlan& p, double* out,
                                   double* locked) {
  if (p.reversed) {
    EncodeEuler<true, false, true>(t, n, p, out, locked);  // rpy: intrinsic ZYX
  } else if (p.proper) {
    if (p.intrinsic) {
      EncodeEuler<false, true, true>(t, n, p, out, locked);
    } else {
      EncodeEuler<false, true, false>(t, n, p, out, locked);
    }
  } else if (p.intrinsic) {
    EncodeEuler<false, false, true>(t, n, p, out, locked);
  } else {
    EncodeEuler<false, false, false>(t, n, p, out, locked);
  }
}

// Radians to degrees in place, clamped into the ranges (first and third (−180, 180], the
// middle [lo, hi]); a rounded −180 is the angle 180.
ORIENT_KERNEL void EulerDegreesLoop(int n, double middle_lo, double middle_hi,
                                    double* __restrict out) {
  for (int l = 0; l < n; ++l) {
    const double d1 = DegreesClamped(out[3 * l], -180, 180);
    const double dm = DegreesClamped(out[3 * l + 1], middle_lo, middle_hi);
    const double d3 = DegreesClamped(out[3 * l + 2], -180, 180);
    out[3 * l] = d1 == -180 ? 180.0 : d1;
    out[3 * l + 1] = dm;
    out[3 * l + 2] = d3 == -180 ? 180.0 : d3;
  }
}

}  // namespace

int DecodeTile(const Layout& L, const double* in, int n, bool unit, QuatTile* t, SampleStatus* st) {
  alignas(64) double slow[kTile];
  bool vector_path = true;
  switch (L.repr) {
    case Representation::kQuaternion:
      DecodeQuatLoop(in, n, L.xyzw, unit, t, slow);
      break;
    case Representation::kEuler:
    case Representation::kYpr:
    case Representation::kRpy: {
      // The intrinsic form (i, j, k) and which listed value is its first (alpha) and last.
      const int i = L.intrinsic ? L.axes[0] : L.axes[2];
      const int j = L.axes[1];
      const int k = L.intrinsic ? L.axes[2] : L.axes[0];
      const bool alpha_first = L.intrinsic != L.reversed;
      const double scale = L.degrees ? kRadPerDeg : 1.0;
      const double eps = LeviCivita(i, j);
      if (i == k) {
        DecodeEulerProperLoop(in, n, alpha_first, scale, eps, Component(t, i), Component(t, j),
                              Component(t, 3 - i - j), t->w, slow);
      } else {
        DecodeEulerTaitBryanLoop(in, n, alpha_first, scale, eps, Component(t, i), Component(t, j),
                                 Component(t, k), t->w, slow);
      }
      break;
    }
    case Representation::kMatrix:
      if (L.orthonormalize) {
        vector_path = false;
      } else {
        MatrixTile mt;
        LoadMatrices(in, n, L.colmajor, &mt);
        DecodeMatrixLoop(mt, n, t, slow);
      }
      break;
    default:
      vector_path = false;
  }
  if (vector_path && L.passive) ConjugateLoop(n, t);
  // SampleStatus() is all zero bits: one memset, where a fill stores field by field.
  static_assert(static_cast<int>(SampleError::kNone) == 0, "a zeroed status must be ok");
  std::memset(static_cast<void*>(st), 0, sizeof(SampleStatus) * n);
  int bad = 0;
  if (!vector_path || AnySet(slow, n)) {
    // The scalar reference takes every lane the fast path left.
    for (int l = 0; l < n; ++l) {
      if (vector_path && slow[l] == 0) continue;
      Quat q;
      if (!Decode(L, in + l * L.width, &q, &st[l], unit)) {
        q = {1, 0, 0, 0};
        ++bad;
      }
      t->w[l] = q.w, t->x[l] = q.x, t->y[l] = q.y, t->z[l] = q.z;
    }
  }
  t->bad = bad;
  return bad;
}

void ChangeFrameTile(const FrameChange::Exact& e, int n, QuatTile* t) {
  // The permuted sources must not alias the outputs: copy the vector part first.
  alignas(64) double v[3][kTile];
  for (int l = 0; l < n; ++l) v[0][l] = t->x[l], v[1][l] = t->y[l], v[2][l] = t->z[l];
  ChangeFrameLoop(n, v[e.perm[0]], v[e.perm[1]], v[e.perm[2]], e.sign[0], e.sign[1], e.sign[2],
                  e.d.w(), e.d.x(), e.d.y(), e.d.z(), t);
}

void EncodeTile(const Layout& L, const QuatTile& t, int n, double* out, SampleStatus* st) {
  const double vsign = L.passive ? -1.0 : 1.0;
  bool encoder_may_fail = false;
  switch (L.repr) {
    case Representation::kQuaternion:
      EncodeQuatLoop(t, n, vsign, L.xyzw, out);
      break;
    case Representation::kMatrix:
      if (HaveMatrixAvx512()) {
        EncodeMatrixAvx512(t, n, vsign, L.colmajor, out);
      } else {
        TripleTile t3;
        EncodeMatrixLoop(t, n, vsign, L.colmajor, &t3);
        StoreTriples(t3, n, out);
      }
      break;
    case Representation::kEuler:
    case Representation::kYpr:
    case Representation::kRpy: {
      EulerPlan p;
      p.i = L.intrinsic ? L.axes[0] : L.axes[2];
      p.j = L.axes[1];
      p.k = L.intrinsic ? L.axes[2] : L.axes[0];
      p.proper = p.i == p.k;
      p.third = p.proper ? 3 - p.i - p.j : p.k;
      p.eps = LeviCivita(p.i, p.j);
      p.intrinsic = L.intrinsic;
      p.degrees = L.degrees;
      p.reversed = L.reversed;
      p.vsign = vsign;
      alignas(64) double locked[kTile];
      EncodeEulerLoop(t, n, p, out, locked);
      if (L.degrees) {
        EulerDegreesLoop(n, p.proper ? 0.0 : -90.0, p.proper ? 180.0 : 90.0, out);
      }
      // Statuses fresh from DecodeTile have every flag clear already.
      if (t.bad < 0 || AnySet(locked, n)) {
        for (int l = 0; l < n; ++l) st[l].gimbal_lock = locked[l] != 0;
      }
      break;
    }
    default:
      encoder_may_fail = true;
      for (int l = 0; l < n; ++l) {
        if (st[l].ok()) Encode(L, {t.w[l], t.x[l], t.y[l], t.z[l]}, out + l * L.width, &st[l]);
      }
  }
  if (t.bad == 0 && !encoder_may_fail) return;
  for (int l = 0; l < n; ++l) {
    if (st[l].ok()) continue;
    st[l].gimbal_lock = false;
    for (int k = 0; k < L.width; ++k) out[l * L.width + k] = kNaN;
  }
}

const char* KernelIsa() {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(ORIENT_NO_TARGET_CLONES)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return "avx512f";
  if (__builtin_cpu_supports("avx2")) return "avx2";
#endif
  return "baseline";
}

}  // namespace orient::internal

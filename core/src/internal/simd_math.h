// Branch-free atan2 and sincos that compilers vectorise: the only transcendental functions
// of the batch kernels (batch.cc). Written lane by lane with selects, no calls, no tables.
//
// Accuracy, checked against glibc by tests/core/simd_math_test.cc and bounded here:
//  - Atan2: the reduced argument |u| ≤ tan(π/16) ≈ 0.199 makes the Taylor series' first
//    dropped term, u²³/23, smaller than 2e-17·|u|; with the one division, and the octant
//    and quadrant offsets formed exactly as hi + lo, the result is within 4.5e-16 rad of the
//    true angle (~1 ulp of π; up to 3 ulp of small results, where absolute errors are tiny).
//  - SinCos: Cody–Waite reduction by π/2 split in three parts (the first two 33-bit, so n·P1
//    and n·P2 are exact for |n| < 2²⁰) leaves |r| ≤ π/4; the Taylor polynomials to r¹⁷ and
//    r¹⁶ drop terms below 1e-19. Exact reduction needs |x| < kSinCosMaxArgument; the caller
//    sends larger arguments to std::sin / std::cos.
// No -ffast-math: IEEE order of operations and no contraction, so every instruction set
// gives the same bits.
#ifndef ORIENT_CORE_INTERNAL_SIMD_MATH_H_
#define ORIENT_CORE_INTERNAL_SIMD_MATH_H_

#include <cmath>

namespace orient::internal {

inline constexpr double kSinCosMaxArgument = 1.0e6;  // |n| = |x|·2/π < 2²⁰

// round-to-nearest-even of |v| < 2⁵¹, without SSE4.1's roundpd (the baseline lacks it).
inline double RoundNearest(double v) {
  constexpr double kMagic = 6755399441055744.0;  // 1.5·2⁵²
  return (v + kMagic) - kMagic;
}

inline double Abs(double v) { return v < 0 ? -v : v; }
inline double Max(double a, double b) { return a > b ? a : b; }
inline double Min(double a, double b) { return a < b ? a : b; }

// atan2(y, x) for finite y, x; atan2(±0, +0) = ±0 and atan2(±0, −0) = ±π, as glibc.
inline double Atan2(double y, double x) {
  constexpr double kTanPi16 = 0.198912367379658;     // interval edges: any value near
  constexpr double kTan3Pi16 = 0.6681786379192989;   // tan(π/16), tan(3π/16) works
  constexpr double kC1 = 0.41421356237309503;        // tan(π/8), rounded
  constexpr double kAtanC1Hi = 0.39269908169872414;  // atan(kC1) = hi + lo
  constexpr double kAtanC1Lo = 3.060132146563891e-18;
  constexpr double kPi4Hi = 0.7853981633974483, kPi4Lo = 3.061616997868383e-17;
  constexpr double kPi2Hi = 1.5707963267948966, kPi2Lo = 6.123233995736766e-17;
  constexpr double kPiHi = 3.141592653589793, kPiLo = 1.2246467991473532e-16;
  const double ax = Abs(x), ay = Abs(y);
  const double mx = Max(ax, ay), mn = Min(ax, ay);
  // t = mn/mx ∈ [0, 1] is the tangent of the angle within the octant; pick the interval
  // without dividing, then atan t = atan c + atan u with u = (mn − c·mx)/(mx + c·mn), one
  // division in all, |u| ≤ tan(π/16). For c = 1 the numerator is exact (Sterbenz).
  const bool k2 = mn > kTan3Pi16 * mx, k1 = mn > kTanPi16 * mx;  // k2 implies k1
  const double c = k2 ? 1.0 : (k1 ? kC1 : 0.0);
  const double off_hi = k2 ? kPi4Hi : (k1 ? kAtanC1Hi : 0.0);
  const double off_lo = k2 ? kPi4Lo : (k1 ? kAtanC1Lo : 0.0);
  const double den = mx + c * mn;
  const double u = (mn - c * mx) / (den > 0 ? den : 1.0);  // 0/1 for atan2(±0, ±0)
  const double u2 = u * u;
  // atan u = u − u³·p, p = 1/3 − u²/5 + … − u¹⁸/21.
  double p = -1.0 / 21;
  p = p * u2 + 1.0 / 19;
  p = p * u2 - 1.0 / 17;
  p = p * u2 + 1.0 / 15;
  p = p * u2 - 1.0 / 13;
  p = p * u2 + 1.0 / 11;
  p = p * u2 - 1.0 / 9;
  p = p * u2 + 1.0 / 7;
  p = p * u2 - 1.0 / 5;
  p = p * u2 + 1.0 / 3;
  const double small = u - u * u2 * p;
  // The angle is B + σ·(atan u) with B = q ± off for the octant:
  //   x ≥ 0, ay ≤ ax: off + atan u        x ≥ 0, ay > ax: π/2 − off − atan u
  //   x < 0, ay ≤ ax: π − off − atan u    x < 0, ay > ax: π/2 + off + atan u
  // B is formed as hi + lo exactly (Fast2Sum, |q| ≥ off), so only the last sum rounds.
  // Selects on single comparisons only: the vectoriser cannot combine booleans here.
  const double x_sign = std::copysign(1.0, x);  // −0 counts as negative, as in glibc
  const bool steep = ay > ax;
  const double sigma = (steep ? -1.0 : 1.0) * x_sign;
  const double q_hi = steep ? kPi2Hi : (x_sign < 0 ? kPiHi : 0.0);
  const double q_lo = steep ? kPi2Lo : (x_sign < 0 ? kPiLo : 0.0);
  const double b_hi = q_hi + sigma * off_hi;
  const double b_lo = ((q_hi - b_hi) + sigma * off_hi) + (q_lo + sigma * off_lo);
  const double r = b_hi + (sigma * small + b_lo);
  return std::copysign(r, y);  // r ≥ 0
}

// sin and cos of |x| < kSinCosMaxArgument.
inline void SinCos(double x, double* s, double* c) {
  constexpr double kTwoOverPi = 0.63661977236758138;
  constexpr double kP1 = 1.5707963267341256;  // π/2 = kP1 + kP2 + kP3
  constexpr double kP2 = 6.077100506303966e-11;
  constexpr double kP3 = 2.0222662487959506e-21;
  const double n = RoundNearest(x * kTwoOverPi);
  const double r = ((x - n * kP1) - n * kP2) - n * kP3;  // |r| ≤ π/4 (+ rounding)
  const double r2 = r * r;
  // sin r = r − r³/3! + … + r¹⁷/17!;  cos r = 1 − r²/2! + … + r¹⁶/16!.
  double ps = 2.8114572543455206e-15;  // 1/17!
  ps = ps * r2 - 7.6471637318198164e-13;
  ps = ps * r2 + 1.6059043836821613e-10;
  ps = ps * r2 - 2.5052108385441720e-08;
  ps = ps * r2 + 2.7557319223985893e-06;
  ps = ps * r2 - 1.9841269841269841e-04;
  ps = ps * r2 + 8.3333333333333333e-03;
  ps = ps * r2 - 1.6666666666666667e-01;
  const double sr = r + r * r2 * ps;
  double pc = 4.7794773323873853e-14;  // 1/16!
  pc = pc * r2 - 1.1470745597729725e-11;
  pc = pc * r2 + 2.0876756987868099e-09;
  pc = pc * r2 - 2.7557319223985891e-07;
  pc = pc * r2 + 2.4801587301587302e-05;
  pc = pc * r2 - 1.3888888888888889e-03;
  pc = pc * r2 + 4.1666666666666667e-02;
  const double cr = (1 - 0.5 * r2) + r2 * r2 * pc;
  // Quadrant n mod 4, as a double: floor(n/4) = round(n/4 − 3/8) for integer n.
  const double q = n - 4 * RoundNearest(n * 0.25 - 0.375);
  // Single comparisons only: GCC 12 cannot vectorise selects on combined booleans.
  const double odd = q >= 2 ? q - 2 : q;  // 1 for quadrants 1 and 3
  const double sv = odd == 1 ? cr : sr, cv = odd == 1 ? sr : cr;
  *s = q >= 2 ? -sv : sv;            // quadrants 2, 3
  *c = Abs(q - 1.5) < 1 ? -cv : cv;  // quadrants 1, 2
}

}  // namespace orient::internal

#endif  // ORIENT_CORE_INTERNAL_SIMD_MATH_H_

#include "internal/derive.h"

#include <cmath>

namespace orient::internal {
namespace {

// q_k⁻¹ ⊗ q_i for unit quaternions.
void Relative(const double* k, const double* i, double* d) {
  const double w = k[0], x = -k[1], y = -k[2], z = -k[3];
  d[0] = w * i[0] - x * i[1] - y * i[2] - z * i[3];
  d[1] = w * i[1] + x * i[0] + y * i[3] - z * i[2];
  d[2] = w * i[2] - x * i[3] + y * i[0] + z * i[1];
  d[3] = w * i[3] + x * i[2] - y * i[1] + z * i[0];
}

}  // namespace

void LogMap(const double* q, double* r) {
  const double sign = q[0] < 0 ? -1.0 : 1.0;  // the shorter arc: w ≥ 0
  const double w = sign * q[0], x = sign * q[1], y = sign * q[2], z = sign * q[3];
  const double s = std::sqrt(x * x + y * y + z * z);
  // angle/s = 2·atan2(s, w)/s. Neighbouring samples of a stream are close, where the series
  // of atan(u)/u in u = s/w is exact to rounding (the first term left out, u¹⁰/11, is below
  // 1e-18 for u < 0.02) and several times cheaper than atan2.
  const double u = w > 0 ? s / w : 1.0;
  double k;
  if (u < 0.02) {
    const double u2 = u * u;
    k = 2 / w * (1 - u2 * (1.0 / 3 - u2 * (1.0 / 5 - u2 * (1.0 / 7 - u2 / 9))));
  } else {
    k = 2 * std::atan2(s, w) / s;
  }
  r[0] = x * k, r[1] = y * k, r[2] = z * k;
}

void QuadraticRate(const double* qk, const double* q1, double t1, const double* q2, double t2,
                   double* omega) {
  double d1[4], d2[4], r1[3], r2[3];
  Relative(qk, q1, d1);
  Relative(qk, q2, d2);
  LogMap(d1, r1);
  LogMap(d2, r2);
  // r(t) = a·t + b·t² through both points: a = (t2²·r1 − t1²·r2) / (t1·t2·(t2 − t1)).
  const double den = t1 * t2 * (t2 - t1);
  for (int c = 0; c < 3; ++c) omega[c] = (t2 * t2 * r1[c] - t1 * t1 * r2[c]) / den;
}

void LinearRate(const double* qk, const double* q1, double t1, double* omega) {
  double d1[4], r1[3];
  Relative(qk, q1, d1);
  LogMap(d1, r1);
  for (int c = 0; c < 3; ++c) omega[c] = r1[c] / t1;
}

void ChordalMean(const double* m, double* q) {
  // Cyclic Jacobi on the 4×4 symmetric matrix, accumulating the eigenvectors in v.
  double a[16], v[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  for (int i = 0; i < 16; ++i) a[i] = m[i];
  for (int sweep = 0; sweep < 64; ++sweep) {
    double off = 0, diag = 0;
    for (int i = 0; i < 4; ++i) {
      diag += a[5 * i] * a[5 * i];
      for (int j = i + 1; j < 4; ++j) off += a[4 * i + j] * a[4 * i + j];
    }
    if (off <= 1e-30 * diag) break;  // off-diagonal entries below 1e-15 of the diagonal
    for (int p = 0; p < 4; ++p) {
      for (int r = p + 1; r < 4; ++r) {
        const double apr = a[4 * p + r];
        if (apr == 0) continue;
        const double theta = (a[5 * r] - a[5 * p]) / (2 * apr);
        // hypot is exact but slow; θ² + 1 cannot overflow below 1e150, and beyond it t ≈ 1/2θ.
        const double at = std::fabs(theta);
        const double t =
            at > 1e150 ? 0.5 / theta : (theta >= 0 ? 1.0 : -1.0) / (at + std::sqrt(at * at + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 4; ++k) {
          const double akp = a[4 * k + p], akr = a[4 * k + r];
          a[4 * k + p] = c * akp - s * akr;
          a[4 * k + r] = s * akp + c * akr;
        }
        for (int k = 0; k < 4; ++k) {
          const double apk = a[4 * p + k], ark = a[4 * r + k];
          a[4 * p + k] = c * apk - s * ark;
          a[4 * r + k] = s * apk + c * ark;
          const double vkp = v[4 * k + p], vkr = v[4 * k + r];
          v[4 * k + p] = c * vkp - s * vkr;
          v[4 * k + r] = s * vkp + c * vkr;
        }
      }
    }
  }
  int best = 0;
  for (int i = 1; i < 4; ++i) {
    if (a[5 * i] > a[5 * best]) best = i;
  }
  double n = 0;
  for (int k = 0; k < 4; ++k) n += v[4 * k + best] * v[4 * k + best];
  const double sign = v[best] < 0 ? -1.0 : 1.0;
  n = std::sqrt(n);
  for (int k = 0; k < 4; ++k) q[k] = sign * v[4 * k + best] / n;
}

}  // namespace orient::internal

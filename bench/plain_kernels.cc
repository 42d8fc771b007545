#include "bench/plain_kernels.h"

#include <cmath>

#include "internal/simd_math.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define ORIENT_BENCH_KERNEL __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define ORIENT_BENCH_KERNEL
#endif

namespace orient::bench {

using internal::Atan2;
using internal::SinCos;

ORIENT_BENCH_KERNEL void PlainQuatToYpr(const double* __restrict q, int n, double* __restrict ypr) {
  for (int i = 0; i < n; ++i) {
    const double w = q[4 * i], x = q[4 * i + 1], y = q[4 * i + 2], z = q[4 * i + 3];
    const double roll = Atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
    double s = 2 * (w * y - z * x);
    s = s > 1 ? 1 : (s < -1 ? -1 : s);
    const double pitch = Atan2(s, std::sqrt(1 - s * s));
    const double yaw = Atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
    ypr[3 * i] = yaw;
    ypr[3 * i + 1] = pitch;
    ypr[3 * i + 2] = roll;
  }
}

ORIENT_BENCH_KERNEL void PlainYprToQuat(const double* __restrict ypr, int n, double* __restrict q) {
  for (int i = 0; i < n; ++i) {
    double sy, cy, sp, cp, sr, cr;
    SinCos(ypr[3 * i] / 2, &sy, &cy);
    SinCos(ypr[3 * i + 1] / 2, &sp, &cp);
    SinCos(ypr[3 * i + 2] / 2, &sr, &cr);
    q[4 * i] = cr * cp * cy + sr * sp * sy;
    q[4 * i + 1] = sr * cp * cy - cr * sp * sy;
    q[4 * i + 2] = cr * sp * cy + sr * cp * sy;
    q[4 * i + 3] = cr * cp * sy - sr * sp * cy;
  }
}

namespace {

// The quaternion part of ned → ros, canonical sign applied (inputs never have w = 0 exactly).
inline void QuatNedToRos(const double* q, double* o) {
  constexpr double s = 0.70710678118654752440;  // 1/√2
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double f = w + z < 0 ? -s : s;
  o[0] = f * (w + z);
  o[1] = f * (x + y);
  o[2] = f * (x - y);
  o[3] = f * (w - z);
}

}  // namespace

ORIENT_BENCH_KERNEL void PlainQuatNedToRos(const double* __restrict q, int n,
                                           double* __restrict out) {
  for (int i = 0; i < n; ++i) QuatNedToRos(q + 4 * i, out + 4 * i);
}

ORIENT_BENCH_KERNEL void PlainImuNedToRos(const double* __restrict in, int n,
                                          double* __restrict out) {
  for (int i = 0; i < n; ++i) {
    const double* a = in + 10 * i;
    double* b = out + 10 * i;
    QuatNedToRos(a, b);
    b[4] = a[4], b[5] = -a[5], b[6] = -a[6];  // angvel:body by C_b
    b[7] = a[7], b[8] = -a[8], b[9] = -a[9];  // vec:body by C_b
  }
}

ORIENT_BENCH_KERNEL void PlainVecBodyToWorld(const double* __restrict in, int n,
                                             double* __restrict out) {
  for (int i = 0; i < n; ++i) {
    const double* a = in + 7 * i;
    double* b = out + 7 * i;
    const double f = a[0] < 0 ? -1.0 : 1.0;
    const double w = a[0], x = a[1], y = a[2], z = a[3];
    b[0] = f * w, b[1] = f * x, b[2] = f * y, b[3] = f * z;
    const double vx = a[4], vy = a[5], vz = a[6];
    // R(q) v for a unit q, row by row.
    b[4] = (1 - 2 * (y * y + z * z)) * vx + 2 * (x * y - w * z) * vy + 2 * (x * z + w * y) * vz;
    b[5] = 2 * (x * y + w * z) * vx + (1 - 2 * (x * x + z * z)) * vy + 2 * (y * z - w * x) * vz;
    b[6] = 2 * (x * z - w * y) * vx + 2 * (y * z + w * x) * vy + (1 - 2 * (x * x + y * y)) * vz;
  }
}

}  // namespace orient::bench

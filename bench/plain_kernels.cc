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

}  // namespace orient::bench

// Plain single-purpose kernels, the "what generality costs" baseline of the core benchmark:
// each hard-codes one conversion (no spec, no validation, no statuses) with the same
// vectorisable atan2 / sincos and the same SoA tile shape as the batch path.
#ifndef ORIENT_BENCH_PLAIN_KERNELS_H_
#define ORIENT_BENCH_PLAIN_KERNELS_H_

namespace orient::bench {

// n unit quaternions (w x y z, packed) to intrinsic ZYX (yaw pitch roll, packed), radians,
// by the seed's formula (docs/conventions.md §6) with pitch = atan2(s, √(1 − s²)).
void PlainQuatToYpr(const double* q, int n, double* ypr);
// n intrinsic ZYX angle triples to quaternions, by the seed's formula.
void PlainYprToQuat(const double* ypr, int n, double* q);

}  // namespace orient::bench

#endif  // ORIENT_BENCH_PLAIN_KERNELS_H_

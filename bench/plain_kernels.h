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

// The record baselines (docs/conventions.md §8), each the straight loop a user would write for
// the one record it serves: inputs are taken as valid (unit quaternions, finite values), and
// the quaternion comes out with w ≥ 0 as Orient writes it.
//
// n unit quaternions from `ned` (world NED, body FRD) to `ros` (world ENU, body FLU):
// q_ros = q(C_w) ⊗ q ⊗ q(C_b)*, which for this pair is (w+z, x+y, x−y, w−z)/√2.
void PlainQuatNedToRos(const double* q, int n, double* out);
// n IMU records `quat+angvel:body+vec:body` (10 values) from `ned` to `ros`: the quaternion
// as above, the angular velocity and the vector by C_b = diag(1, −1, −1) (det 1, so the axial
// one maps alike).
void PlainImuNedToRos(const double* in, int n, double* out);
// n records `quat+vec:body` (7 values) to `quat+vec:world`: v_world = R(q) v_body.
void PlainVecBodyToWorld(const double* in, int n, double* out);

}  // namespace orient::bench

#endif  // ORIENT_BENCH_PLAIN_KERNELS_H_

// Orient's core library: every representation, sequence and frame of docs/conventions.md.
//
//   #include "orient/core/orient.h"
//   ORIENT_ASSIGN_OR_RETURN(orient::Converter c,
//                           orient::Converter::Create("quat@ned", "ypr:deg@ros"));
//
// The one naming rule for frames: q_a_b (or R_a_b) takes coordinates in frame b to frame a,
// so q_world_imu * q_imu_body == q_world_body. Every orientation here is active and
// body-to-world (v_world = R·v_body) unless a spec says `passive`.
#ifndef ORIENT_CORE_ORIENT_H_
#define ORIENT_CORE_ORIENT_H_

#include "orient/base/status_macros.h"
#include "orient/core/axis_angle.h"
#include "orient/core/convert.h"
#include "orient/core/euler.h"
#include "orient/core/frames.h"
#include "orient/core/quaternion.h"
#include "orient/core/rotation_matrix.h"
#include "orient/core/spec.h"

#endif  // ORIENT_CORE_ORIENT_H_

// Detect: which convention a log's orientations are in, from the log itself.
//
//   DetectInput in{/*value_count=*/4, orientation, orientation_ns, accel, imu_ns, gyro};
//   ORIENT_ASSIGN_OR_RETURN(DetectReport r, Detect(in, DetectOptions()));
//   r.verdict == Verdict::kConfident; r.candidates[0].spec == "quat:xyzw"
//
// The method: a body at rest or in steady motion measures a specific force f that points away
// from the ground, so under the right reading of the orientations R(sample)·f is nearly
// constant — one world axis, length g — and under every wrong one it wanders with the attitude.
// Every reading the spec grammar can express for the representation is tried (quaternion
// order, passive, the 24 Euler sequences, rad and deg, matrix order); readings that give the
// same rotation for every sample are one candidate with their equivalent spellings. With a
// gyroscope, the body rate derived from successive orientations must match it too.
//
// What the data cannot tell: a heading (ENU from NWU), the world's handedness or the body's
// forward axis; so candidates carry no frame, only the world's up axis they imply.
// Conventions: accelerations are specific force in m/s² (+g up at rest), gyroscope rates in
// rad/s in the IMU's axes, times in ns on one clock for both streams.
#ifndef ORIENT_CORE_DETECT_H_
#define ORIENT_CORE_DETECT_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "orient/core/spec_catalog.h"

namespace orient {

struct DetectInput {
  int value_count = 4;                   // values per orientation sample
  absl::Span<const double> orientation;  // value_count per sample
  absl::Span<const int64_t> orientation_ns;
  absl::Span<const double> accel;  // 3 per IMU sample, m/s², specific force
  absl::Span<const int64_t> imu_ns;
  absl::Span<const double> gyro;  // empty, or 3 per IMU sample, rad/s
};

enum class AccelUnit : uint8_t { kMetersPerSecond2, kStandardGravity };

struct DetectOptions {
  // The representation as far as the user knows it; absent: every one with value_count values.
  std::optional<Representation> representation;
  // An IMU sample pairs with the orientation sample nearest in time, if within this.
  int64_t pair_tolerance_ns = 10'000'000;
  double gravity = 9.80665;  // m/s²
  // How the input's IMU values are written; Detect brings them to m/s², +g up, and rad/s.
  AccelUnit accel_unit = AccelUnit::kMetersPerSecond2;
  int accel_sign = 1;  // -1: the accelerometer reports +g down at rest (the data cannot tell)
  AngleUnit gyro_unit = AngleUnit::kRadians;
};

enum class Verdict : uint8_t { kConfident, kAmbiguous, kInsufficient, kNoFit };
absl::string_view VerdictName(Verdict v);  // "confident", "ambiguous", "insufficient", "no_fit"

struct DetectCandidate {
  std::string spec;                     // the `from` spec a user would type, without a frame
  std::vector<std::string> equivalent;  // other spellings of the same rotations
  double score = 0;                     // lower is better: residual/g (+ gyro misfit)
  double residual_m_s2 = 0;             // RMS of R·f about its mean
  double gravity_m_s2 = 0;              // |mean of R·f|
  double gyro_rms_rad_s = 0;  // RMS of derived rate − gyroscope about its mean; NaN without one
  std::string world_up;       // "+z", "-y", …: the axis the mean of R·f points along
  std::vector<std::string> consistent_presets;  // presets whose world has that up axis
  std::vector<std::string> notes;  // other conventions this reading describes (JPL, …)
};

struct DetectReport {
  Verdict verdict = Verdict::kInsufficient;
  std::string reason;                       // one sentence: why this verdict
  std::vector<DetectCandidate> candidates;  // best first
  std::vector<std::string> undetermined;    // what the data cannot tell, in words
  int64_t orientation_samples = 0;
  int64_t imu_samples = 0;
  int64_t pairs = 0;      // IMU samples paired with an orientation and used
  int64_t saturated = 0;  // IMU samples left out: an accelerometer axis at its extreme reading
  int64_t rejected = 0;   // IMU samples left out: a value NaN, infinite or beyond 1e6
  double attitude_range_rad = 0;  // the largest rotation from the first sample (best reading)
  int64_t pair_tolerance_ns = 0;  // the tolerance used
  int readings_tried = 0;
};

// Errors (kInvalidArgument): shapes that do not match (values not whole samples, times not one
// per sample, gyroscope not 3 per IMU sample), timestamps that decrease, no representation with
// value_count values or a representation asked with another count, an accel_sign other than
// ±1, a negative pair tolerance, a gravity that is not a positive acceleration.
absl::StatusOr<DetectReport> Detect(const DetectInput& input, const DetectOptions& options);

}  // namespace orient

#endif  // ORIENT_CORE_DETECT_H_

// DetectSession: one Detect call's log, gathered request by request, then detected by the core
// (orient/core/detect.h, docs/conventions.md §10).
//
//   DetectSession session(options.max_detect_samples);
//   ORIENT_RETURN_IF_ERROR(session.Add(request));   // per request, as it is read
//   ORIENT_RETURN_IF_ERROR(session.Answer(&response));  // once, after the client half-closes
//
// Add checks each request as it arrives, so a malformed one ends the call at once with an
// error naming the request (counting from 1) and what was wrong: options on a later request,
// values that are not whole samples, timestamps not one per sample or decreasing across
// requests, gyroscope values on some requests and not on others (kInvalidArgument), more than
// max_samples orientation or IMU samples in the call (kResourceExhausted). The session keeps
// the samples in memory until Answer: a log of N samples of k values holds about
// N·(8k + 8) bytes of orientations and M·56 bytes of IMU samples.
//
// Threads: one call's requests are read one at a time; the session is not shared.
#ifndef ORIENT_SERVER_DETECT_SESSION_H_
#define ORIENT_SERVER_DETECT_SESSION_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "orient/core/detect.h"
#include "orient/v1/detect.pb.h"

namespace orient::server {

class DetectSession {
 public:
  explicit DetectSession(int64_t max_samples) : max_samples_(max_samples) {}

  absl::Status Add(const v1::DetectRequest& request);
  // Runs the core method over every sample added. Errors: kInvalidArgument when no request
  // carried options (an empty call), or the core's own.
  absl::Status Answer(v1::DetectResponse* response) const;

  int64_t requests() const { return requests_; }
  int64_t orientation_samples() const { return static_cast<int64_t>(orientation_ns_.size()); }
  int64_t imu_samples() const { return static_cast<int64_t>(imu_ns_.size()); }

 private:
  absl::Status AddOrientation(const v1::SampleBatch& batch);
  absl::Status AddImu(const v1::ImuBatch& batch);

  const int64_t max_samples_;
  int64_t requests_ = 0;
  std::optional<DetectOptions> options_;  // from the first request
  int value_count_ = 0;
  std::optional<bool> has_gyro_;  // set by the first request with IMU samples
  std::vector<double> orientation_;
  std::vector<int64_t> orientation_ns_;
  std::vector<double> accel_, gyro_;
  std::vector<int64_t> imu_ns_;
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_DETECT_SESSION_H_

// Helpers of the Detect tests (orient/core/detect.h): a log held in memory, Detect run on it
// with a test failure on an error, and the best candidate's spellings.
#ifndef ORIENT_TESTS_CORE_DETECT_TESTING_H_
#define ORIENT_TESTS_CORE_DETECT_TESTING_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "gtest/gtest.h"
#include "orient/core/detect.h"

namespace orient::detect_testing {

struct Log {
  int value_count = 4;
  std::vector<double> orientation;  // value_count per sample
  std::vector<int64_t> orientation_ns;
  std::vector<double> accel, gyro;  // 3 per IMU sample each
  std::vector<int64_t> imu_ns;
};

// Detect on `log`, with its gyroscope or without.
inline DetectReport RunDetect(const Log& log, bool gyro,
                              const DetectOptions& options = DetectOptions()) {
  DetectInput in;
  in.value_count = log.value_count;
  in.orientation = log.orientation;
  in.orientation_ns = log.orientation_ns;
  in.accel = log.accel;
  in.imu_ns = log.imu_ns;
  if (gyro) in.gyro = log.gyro;
  absl::StatusOr<DetectReport> r = Detect(in, options);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *r : DetectReport();
}

// The best candidate's spelling and its equivalents.
inline std::vector<std::string> BestSpellings(const DetectReport& r) {
  std::vector<std::string> s;
  if (r.candidates.empty()) return s;
  s.push_back(r.candidates[0].spec);
  s.insert(s.end(), r.candidates[0].equivalent.begin(), r.candidates[0].equivalent.end());
  return s;
}

}  // namespace orient::detect_testing

#endif  // ORIENT_TESTS_CORE_DETECT_TESTING_H_

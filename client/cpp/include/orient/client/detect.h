// The input of OrientClient::Detect, and how it is cut into the requests of one Detect call
// (docs/conventions.md §10).
//
//   DetectLog log{.value_count = 4, .orientation = q, .orientation_ns = q_ns,
//                 .accel = a, .gyro = w, .imu_ns = imu_ns};
//   ORIENT_ASSIGN_OR_RETURN(DetectRequestSplitter split,
//                           DetectRequestSplitter::Create(options, log, /*batch_size=*/8192));
//   v1::DetectRequest request;
//   while (split.Next(&request)) { … }  // options on the first, samples in time order
//
// Conventions, as the server takes them: orientation samples are value_count values each, in
// the order the representation names them; IMU samples are x, y, z in the IMU's axes, the
// accelerometer specific force (+g up at rest, in DetectOptions.accel_unit), the gyroscope in
// DetectOptions.gyro_unit; timestamps are nanoseconds on one clock for both, not decreasing.
#ifndef ORIENT_CLIENT_CPP_DETECT_H_
#define ORIENT_CLIENT_CPP_DETECT_H_

#include <cstddef>
#include <cstdint>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "orient/v1/detect.pb.h"

namespace orient::client {

// A whole log: N orientation samples and M IMU samples, each kind with its own timestamps.
struct DetectLog {
  int value_count = 4;                       // values per orientation sample
  absl::Span<const double> orientation;      // N·value_count
  absl::Span<const int64_t> orientation_ns;  // N
  absl::Span<const double> accel;            // 3·M
  absl::Span<const double> gyro;             // empty, or 3·M
  absl::Span<const int64_t> imu_ns;          // M
};

// Cuts a log into DetectRequests: the first carries the options (value_count filled in from
// the log when 0), and each holds at most `batch_size` samples of both kinds together, taken
// in time order from the two streams (an orientation before an IMU sample at the same time),
// so that every request spans one stretch of time and the server can pair as it reads. A log
// with no samples gives one request, with the options only.
class DetectRequestSplitter {
 public:
  // Errors (kInvalidArgument): value_count below 1, values that are not whole samples,
  // timestamps not one per sample, a gyroscope that is neither empty nor 3 per IMU sample,
  // options.value_count neither 0 nor the log's, batch_size below 1.
  static absl::StatusOr<DetectRequestSplitter> Create(const v1::DetectOptions& options,
                                                      const DetectLog& log, int batch_size);

  // Fills `request` with the next request; false once every sample has been handed out.
  bool Next(v1::DetectRequest* request);

  // How many requests Next has given.
  int64_t requests() const { return requests_; }

 private:
  DetectRequestSplitter(const v1::DetectOptions& options, const DetectLog& log, int batch_size)
      : options_(options), log_(log), batch_size_(batch_size) {}

  v1::DetectOptions options_;
  DetectLog log_;
  int batch_size_;
  size_t next_orientation_ = 0;  // the next orientation sample to send
  size_t next_imu_ = 0;          // the next IMU sample to send
  int64_t requests_ = 0;
};

}  // namespace orient::client

#endif  // ORIENT_CLIENT_CPP_DETECT_H_

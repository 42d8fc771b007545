#include "orient/server/detect_session.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "orient/base/status_macros.h"
#include "orient/server/proto_convert.h"

namespace orient::server {
namespace {

// A request's error, naming the request: "request 3: imu.accel: …".
absl::Status InRequest(int64_t n, const absl::Status& status) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat("request ", n, ": ", status.message()));
}

// Timestamps that must not decrease, within the batch and after the call's previous ones.
absl::Status CheckOrder(absl::string_view field, const google::protobuf::RepeatedField<int64_t>& t,
                        const std::vector<int64_t>& before) {
  int64_t last = before.empty() ? t.empty() ? 0 : t[0] : before.back();
  for (int i = 0; i < t.size(); ++i) {
    if (t[i] < last) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, "[", i, "]: ", t[i], " ns is before the previous sample's ", last,
                       " ns; send each kind of sample in time order"));
    }
    last = t[i];
  }
  return absl::OkStatus();
}

absl::Status CheckRoom(absl::string_view what, size_t have, int add, int64_t max) {
  if (max > 0 && static_cast<int64_t>(have) + add > max) {
    return absl::ResourceExhaustedError(
        absl::StrCat("more than ", max, " ", what,
                     " samples in one Detect call (--max_detect_samples): "
                     "send a shorter log, e.g. a stretch with motion"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status DetectSession::Add(const v1::DetectRequest& request) {
  ++requests_;
  if (request.has_options()) {
    if (options_.has_value()) {
      return InRequest(requests_,
                       absl::InvalidArgumentError("options: set on the first request only"));
    }
    absl::StatusOr<DetectSetup> setup = DetectOptionsFromProto(request.options());
    if (!setup.ok()) return InRequest(requests_, setup.status());
    options_ = setup->options;
    value_count_ = setup->value_count;
  } else if (!options_.has_value()) {
    return InRequest(requests_,
                     absl::InvalidArgumentError("options: the first request must set them (the "
                                                "representation, or the value count for auto)"));
  }
  ORIENT_RETURN_IF_ERROR(InRequest(requests_, AddOrientation(request.orientation())));
  return InRequest(requests_, AddImu(request.imu()));
}

absl::Status DetectSession::AddOrientation(const v1::SampleBatch& b) {
  const int n = b.timestamps_ns_size();
  if (b.values_size() != n * value_count_) {
    return absl::InvalidArgumentError(absl::StrCat("orientation: ", b.values_size(), " values and ",
                                                   n, " timestamps; each sample is ", value_count_,
                                                   " values and one timestamp"));
  }
  ORIENT_RETURN_IF_ERROR(CheckRoom("orientation", orientation_ns_.size(), n, max_samples_));
  ORIENT_RETURN_IF_ERROR(
      CheckOrder("orientation.timestamps_ns", b.timestamps_ns(), orientation_ns_));
  orientation_.insert(orientation_.end(), b.values().begin(), b.values().end());
  orientation_ns_.insert(orientation_ns_.end(), b.timestamps_ns().begin(), b.timestamps_ns().end());
  return absl::OkStatus();
}

absl::Status DetectSession::AddImu(const v1::ImuBatch& b) {
  const int n = b.timestamps_ns_size();
  if (b.accel_size() != 3 * n) {
    return absl::InvalidArgumentError(absl::StrCat("imu.accel: ", b.accel_size(), " values for ", n,
                                                   " timestamps; give 3 per sample"));
  }
  if (b.gyro_size() != 0 && b.gyro_size() != 3 * n) {
    return absl::InvalidArgumentError(absl::StrCat("imu.gyro: ", b.gyro_size(), " values for ", n,
                                                   " timestamps; give none or 3 per sample"));
  }
  if (n == 0) return absl::OkStatus();
  const bool gyro = b.gyro_size() > 0;
  if (has_gyro_.has_value() && *has_gyro_ != gyro) {
    return absl::InvalidArgumentError(absl::StrCat(
        "imu.gyro: ", gyro ? "given" : "missing", " here but ", gyro ? "missing" : "given",
        " in earlier requests; send it with every IMU sample or with none"));
  }
  has_gyro_ = gyro;
  ORIENT_RETURN_IF_ERROR(CheckRoom("IMU", imu_ns_.size(), n, max_samples_));
  ORIENT_RETURN_IF_ERROR(CheckOrder("imu.timestamps_ns", b.timestamps_ns(), imu_ns_));
  accel_.insert(accel_.end(), b.accel().begin(), b.accel().end());
  gyro_.insert(gyro_.end(), b.gyro().begin(), b.gyro().end());
  imu_ns_.insert(imu_ns_.end(), b.timestamps_ns().begin(), b.timestamps_ns().end());
  return absl::OkStatus();
}

absl::Status DetectSession::Answer(v1::DetectResponse* response) const {
  if (!options_.has_value()) {
    return absl::InvalidArgumentError(
        "no request: send at least one with options and the log's samples");
  }
  DetectInput in;
  in.value_count = value_count_;
  in.orientation = orientation_;
  in.orientation_ns = orientation_ns_;
  in.accel = accel_;
  in.imu_ns = imu_ns_;
  in.gyro = gyro_;
  ORIENT_ASSIGN_OR_RETURN(DetectReport report, Detect(in, *options_));
  FillDetectResponse(report, response);
  return absl::OkStatus();
}

}  // namespace orient::server

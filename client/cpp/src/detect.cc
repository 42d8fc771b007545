// OrientClient::Detect and the DetectRequestSplitter it sends a log with.
#include "orient/client/detect.h"

#include <grpcpp/client_context.h>
#include <grpcpp/support/sync_stream.h>

#include <algorithm>
#include <memory>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "orient/client/orient_client.h"
#include "orient/client/status.h"

namespace orient::client {
namespace {

// kInvalidArgument unless `values` holds `per` values for each of the `times`.
absl::Status CheckShape(absl::string_view what, size_t values, size_t per, size_t times) {
  if (values == per * times) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat("Detect: ", what, " holds ", values,
                                                 " values for ", times, " timestamps (", per,
                                                 " per sample expected)"));
}

// The most bytes one sample can take on the wire: 8 per double, up to 10 for its timestamp
// (a varint), for the larger of an orientation and an IMU sample with gyroscope.
int64_t MaxSampleBytes(int value_count) { return 8 * std::max(value_count, 6) + 10; }

}  // namespace

absl::StatusOr<DetectRequestSplitter> DetectRequestSplitter::Create(
    const v1::DetectOptions& options, const DetectLog& log, int batch_size) {
  if (log.value_count < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("Detect: value_count is ", log.value_count, "; it must be at least 1"));
  }
  if (batch_size < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("Detect: batch_size is ", batch_size, "; it must be at least 1"));
  }
  const size_t k = static_cast<size_t>(log.value_count);
  absl::Status shape =
      CheckShape("orientation", log.orientation.size(), k, log.orientation_ns.size());
  if (shape.ok()) shape = CheckShape("accel", log.accel.size(), 3, log.imu_ns.size());
  if (shape.ok() && !log.gyro.empty()) {
    shape = CheckShape("gyro", log.gyro.size(), 3, log.imu_ns.size());
  }
  if (!shape.ok()) return shape;
  v1::DetectOptions sent = options;
  if (sent.value_count() == 0) {
    sent.set_value_count(static_cast<uint32_t>(log.value_count));
  } else if (sent.value_count() != k) {
    return absl::InvalidArgumentError(absl::StrCat("Detect: options.value_count is ",
                                                   sent.value_count(), " but the log has ",
                                                   log.value_count, " values per sample"));
  }
  return DetectRequestSplitter(sent, log, batch_size);
}

bool DetectRequestSplitter::Next(v1::DetectRequest* request) {
  const size_t n = log_.orientation_ns.size();
  const size_t m = log_.imu_ns.size();
  const bool first = requests_ == 0;
  if (!first && next_orientation_ == n && next_imu_ == m) return false;
  request->Clear();
  if (first) *request->mutable_options() = options_;
  // Merge the two streams by time up to batch_size samples; each stays one contiguous slice.
  size_t i = next_orientation_;
  size_t j = next_imu_;
  for (int taken = 0; taken < batch_size_ && (i < n || j < m); ++taken) {
    if (j == m || (i < n && log_.orientation_ns[i] <= log_.imu_ns[j])) {
      ++i;
    } else {
      ++j;
    }
  }
  const size_t k = static_cast<size_t>(log_.value_count);
  if (i > next_orientation_) {
    v1::SampleBatch* o = request->mutable_orientation();
    o->mutable_values()->Assign(log_.orientation.begin() + next_orientation_ * k,
                                log_.orientation.begin() + i * k);
    o->mutable_timestamps_ns()->Assign(log_.orientation_ns.begin() + next_orientation_,
                                       log_.orientation_ns.begin() + i);
  }
  if (j > next_imu_) {
    v1::ImuBatch* imu = request->mutable_imu();
    imu->mutable_accel()->Assign(log_.accel.begin() + next_imu_ * 3, log_.accel.begin() + j * 3);
    if (!log_.gyro.empty()) {
      imu->mutable_gyro()->Assign(log_.gyro.begin() + next_imu_ * 3, log_.gyro.begin() + j * 3);
    }
    imu->mutable_timestamps_ns()->Assign(log_.imu_ns.begin() + next_imu_, log_.imu_ns.begin() + j);
  }
  next_orientation_ = i;
  next_imu_ = j;
  ++requests_;
  return true;
}

absl::StatusOr<v1::DetectResponse> OrientClient::Detect(const v1::DetectOptions& options,
                                                        const DetectLog& log,
                                                        int batch_size) const {
  // Keep every request within half the message limit, whatever batch_size asks for.
  const int64_t fits = std::max<int64_t>(
      1, options_.max_message_bytes / 2 / MaxSampleBytes(std::max(log.value_count, 1)));
  const int batch = static_cast<int>(std::min<int64_t>(batch_size, fits));
  absl::StatusOr<DetectRequestSplitter> split = DetectRequestSplitter::Create(options, log, batch);
  if (!split.ok()) return split.status();

  grpc::ClientContext context;
  Prepare(&context, options_.stream_timeout);
  v1::DetectResponse response;
  std::unique_ptr<grpc::ClientWriter<v1::DetectRequest>> writer =
      stub_->Detect(&context, &response);
  v1::DetectRequest request;
  bool sent_all = true;
  while (split->Next(&request)) {
    // A failed write means the call has ended (the server refused a request, a deadline, a
    // broken connection): Finish gives the reason.
    if (!writer->Write(request)) {
      sent_all = false;
      break;
    }
  }
  if (sent_all) writer->WritesDone();
  absl::Status status = FromGrpcStatus(writer->Finish());
  if (!status.ok()) return status;
  if (!sent_all) {
    // An answer to part of the log would be an answer about other data.
    return absl::DataLossError(absl::StrCat("Detect: the server ended the call OK at request ",
                                            split->requests(), ", before the whole log was sent"));
  }
  return response;
}

}  // namespace orient::client

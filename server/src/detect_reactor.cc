#include "orient/server/detect_reactor.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "orient/server/log.h"
#include "orient/server/status_mapping.h"

namespace orient::server {

DetectReactor::DetectReactor(grpc::CallbackServerContext* context, v1::DetectResponse* response,
                             const ServiceOptions& options, Shared shared)
    : response_(response),
      shared_(shared),
      id_(shared.registry->NextId()),
      peer_(context->peer()),
      start_(absl::Now()),
      session_(options.max_detect_samples) {
  admitted_ = shared_.registry->TryAdd(this, options.max_streams);
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    last_progress_ = start_;
    if (!admitted_) {
      finish = EndLocked(grpc::Status(
          grpc::StatusCode::RESOURCE_EXHAUSTED,
          absl::StrCat("orientd: too many open streams: the limit is ", options.max_streams,
                       " (--max_streams, ConvertStream and Detect calls alike); close one or "
                       "retry later")));
    } else {
      StartRead(&request_);
    }
  }
  if (finish.has_value()) Finish(*std::move(finish));
}

std::optional<grpc::Status> DetectReactor::EndLocked(grpc::Status status) {
  if (finished_) return std::nullopt;
  finished_ = true;
  code_ = static_cast<absl::StatusCode>(status.error_code());
  message_ = status.error_message();
  return status;
}

void DetectReactor::OnReadDone(bool ok) {
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    if (finished_) return;  // stopped, cancelled or refused while the read was out
    last_progress_ = absl::Now();
    if (!ok) {
      // The client half-closed: answer, off gRPC's threads.
      answering_ = true;
      closed_at_ = last_progress_;
      shared_.workers->Post([this] { Answer(); });
      return;
    }
  }
  // Reading and adding never overlap (one read at a time), so the session needs no lock.
  const absl::Status added = session_.Add(request_);
  {
    absl::MutexLock lock(&mu_);
    if (!added.ok()) {
      finish = EndLocked(ToGrpcStatus(added));
    } else if (!finished_) {
      StartRead(&request_);
    }
  }
  if (finish.has_value()) Finish(*std::move(finish));
}

void DetectReactor::Answer() {
  const absl::Status status = session_.Answer(response_);
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    answering_ = false;
    finish = EndLocked(ToGrpcStatus(status));
  }
  if (status.ok()) {
    shared_.metrics->RecordDetect(session_.orientation_samples(), session_.imu_samples());
  }
  Finish(*std::move(finish));
}

void DetectReactor::Stop(absl::StatusCode code, absl::string_view message) {
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    if (answering_) return;  // no read is out; the answer being computed is still sent
    finish = EndLocked(ToGrpcStatus(absl::Status(code, message)));
  }
  if (finish.has_value()) Finish(*std::move(finish));
}

bool DetectReactor::EndIfIdle(absl::Time now, absl::Duration timeout) {
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    if (finished_ || answering_ || now - last_progress_ < timeout) return false;
    finish = EndLocked(grpc::Status(
        grpc::StatusCode::DEADLINE_EXCEEDED,
        absl::StrCat("orientd: Detect idle: no request read for ", absl::FormatDuration(timeout),
                     " (--stream_idle_timeout); send the log and half-close sooner")));
  }
  if (finish.has_value()) Finish(*std::move(finish));
  return true;
}

void DetectReactor::OnCancel() {
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    if (answering_) return;  // Answer finishes the call; its status no one will read
    finish = EndLocked(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled"));
  }
  if (finish.has_value()) Finish(*std::move(finish));
}

void DetectReactor::OnDone() {
  absl::StatusCode code;
  std::string message;
  {
    absl::MutexLock lock(&mu_);
    code = code_;
    message = message_;
  }
  LogEvent event("detect");
  event.Add("call", id_)
      .Add("peer", peer_)
      .Add("requests", session_.requests())
      .Add("orientation_samples", session_.orientation_samples())
      .Add("imu_samples", session_.imu_samples());
  if (code == absl::StatusCode::kOk) {
    event.Add("verdict", v1::DetectVerdict_Name(response_->verdict()))
        .Add("best", response_->candidates().empty() ? "" : response_->candidates(0).spec())
        .AddSeconds("detect_s", absl::Now() - closed_at_);
  }
  event.Add("status", absl::StatusCodeToString(code))
      .AddSeconds("duration_s", absl::Now() - start_);
  if (code != absl::StatusCode::kOk) event.Add("message", message);
  event.Log();
  shared_.metrics->RecordRpcEnd(
      Rpc::kDetect, code,
      code == absl::StatusCode::kOk ? absl::Now() - closed_at_ : absl::ZeroDuration());
  if (admitted_) shared_.registry->Remove(this);
  delete this;
}

}  // namespace orient::server

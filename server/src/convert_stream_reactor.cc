#include "orient/server/convert_stream_reactor.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "orient/server/batch_policy.h"
#include "orient/server/log.h"
#include "orient/server/status_mapping.h"

namespace orient::server {

ConvertStreamReactor::ConvertStreamReactor(grpc::CallbackServerContext* context,
                                           const ServiceOptions& options, Shared shared)
    : context_(context),
      options_(options),
      shared_(shared),
      id_(shared.registry->NextId()),
      peer_(context->peer()),
      start_(absl::Now()),
      session_(options, shared.cache, id_, peer_) {
  admitted_ = shared_.registry->TryAdd(this, options.max_streams);
  if (!admitted_) {
    // Refused before any read: no reaction can run yet, so Finish needs no lock here.
    grpc::Status refused(
        grpc::StatusCode::RESOURCE_EXHAUSTED,
        absl::StrCat("orientd: too many open streams: the limit is ", options.max_streams,
                     " (--max_streams); close a stream or retry later"));
    {
      absl::MutexLock lock(&mu_);
      finish_called_ = true;
      end_ = refused;
    }
    Finish(refused);
    return;
  }
  shared_.metrics->StreamOpened();
  absl::MutexLock lock(&mu_);
  last_progress_ = start_;
  free_.reserve(kSlots);
  for (Response& slot : slots_) free_.push_back(&slot);
  ContinueLocked();  // the first read; nothing can end the stream before it
}

void ConvertStreamReactor::OnReadDone(bool ok) {
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    reading_ = false;
    const absl::Time now = absl::Now();
    if (ok) last_progress_ = now;
    if (!ok) {
      // The client half-closed (or the call is gone): answer what is queued — and what the
      // stream still holds, in an end-of-stream response — then OK.
      read_closed_ = true;
      flush_pending_ = session_.started() && session_.has_pending();
      EndLocked(grpc::Status::OK);
      finish = ContinueLocked();
    } else if (finish_called_ || cancelled_) {
      // Arrived after the stream was finished: it can no longer be answered.
      return;
    } else {
      converting_ = true;
      read_at_ = now;
      current_ = free_.back();  // a read is only started while a slot is free
      free_.pop_back();
    }
  }
  if (finish.has_value()) {
    Finish(*std::move(finish));
  } else if (ok) {
    // A small batch is converted in this reaction (quicker than any hand-off); a large one
    // goes to a worker and this reaction returns at once (ServiceOptions::inline_samples).
    if (ConvertsInline(request_.batch(), options_)) {
      Process();
    } else {
      shared_.workers->Post([this] { Process(); });
    }
  }
}

void ConvertStreamReactor::Process() {
  Response* response = current_;
  const absl::Status status = session_.Handle(request_, response);
  if (session_.started()) {
    // Per batch, never per sample: the counts the session's core converter kept.
    if (status.ok()) shared_.metrics->RecordBatch(Rpc::kConvertStream, session_.last_batch());
    shared_.metrics->RecordStreamMessage(absl::Now() - read_at_);
  }
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    converting_ = false;
    current_ = nullptr;
    if (status.ok() && !cancelled_ && !write_failed_) {
      ready_[(ready_head_ + ready_count_) % kSlots] = response;
      ++ready_count_;
    } else {
      free_.push_back(response);
      if (!status.ok()) EndLocked(ToGrpcStatus(status));
    }
    finish = ContinueLocked();
  }
  if (finish.has_value()) Finish(*std::move(finish));
}

std::optional<grpc::Status> ConvertStreamReactor::ContinueLocked() {
  if (finish_called_) return std::nullopt;
  if (flush_pending_ && !converting_ && !free_.empty() && !cancelled_ && !write_failed_) {
    // One sample or one window: small enough to convert under the lock.
    flush_pending_ = false;
    Response* response = free_.back();
    free_.pop_back();
    session_.Finish(response);
    shared_.metrics->RecordBatch(Rpc::kConvertStream, session_.last_batch());
    ready_[(ready_head_ + ready_count_) % kSlots] = response;
    ++ready_count_;
  }
  if (cancelled_ || write_failed_) {
    // Nobody will read these: give the slots back (the one being written returns in
    // OnWriteDone).
    const int keep = writing_ ? 1 : 0;
    while (ready_count_ > keep) {
      free_.push_back(ready_[(ready_head_ + ready_count_ - 1) % kSlots]);
      --ready_count_;
    }
  } else if (!writing_ && ready_count_ > 0) {
    writing_ = true;
    // Corked while another answer is already waiting: gRPC may then send both in one go. The
    // last one waiting is written uncorked, so nothing stays buffered.
    grpc::WriteOptions options;
    if (ready_count_ > 1) options.set_buffer_hint();
    StartWrite(ready_[ready_head_], options);
  }
  if (!reading_ && !converting_ && !read_closed_ && !stopped_ && !cancelled_ && !end_.has_value() &&
      !free_.empty()) {
    reading_ = true;
    StartRead(&request_);
  }
  // A read may still be outstanding here (Stop, cancellation): Finish ends it with ok=false.
  if (end_.has_value() && !writing_ && ready_count_ == 0 && !converting_ &&
      (!flush_pending_ || cancelled_ || write_failed_)) {
    finish_called_ = true;
    return *end_;
  }
  return std::nullopt;
}

void ConvertStreamReactor::EndLocked(grpc::Status status) {
  if (!end_.has_value()) end_ = std::move(status);
}

void ConvertStreamReactor::OnWriteDone(bool ok) {
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    writing_ = false;
    free_.push_back(ready_[ready_head_]);
    ready_head_ = (ready_head_ + 1) % kSlots;
    --ready_count_;
    if (ok) {
      ++responses_;
      last_progress_ = absl::Now();
    } else {
      write_failed_ = true;
      EndLocked(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
    }
    finish = ContinueLocked();
  }
  if (finish.has_value()) Finish(*std::move(finish));
}

void ConvertStreamReactor::OnCancel() {
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    cancelled_ = true;
    EndLocked(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled"));
    finish = ContinueLocked();
  }
  if (finish.has_value()) Finish(*std::move(finish));
}

void ConvertStreamReactor::Stop(absl::StatusCode code, absl::string_view message) {
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    stopped_ = true;
    EndLocked(ToGrpcStatus(absl::Status(code, message)));
    finish = ContinueLocked();
  }
  if (finish.has_value()) Finish(*std::move(finish));
}

bool ConvertStreamReactor::EndIfIdle(absl::Time now, absl::Duration timeout) {
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    if (finish_called_ || end_.has_value() || converting_ || now - last_progress_ < timeout) {
      return false;
    }
    EndLocked(grpc::Status(
        grpc::StatusCode::DEADLINE_EXCEEDED,
        absl::StrCat("orientd: stream idle: no request read and no response written for ",
                     absl::FormatDuration(timeout),
                     " (--stream_idle_timeout); every request read was answered; open a new "
                     "stream to continue")));
    if (writing_) {
      // The client stopped reading: the write would never finish, so Finish would wait for
      // ever. Cancelling ends the call; OnCancel and OnWriteDone(false) clean up.
      context_->TryCancel();
      return true;
    }
    stopped_ = true;
    finish = ContinueLocked();
  }
  if (finish.has_value()) Finish(*std::move(finish));
  return true;
}

void ConvertStreamReactor::OnDone() {
  if (!admitted_) {
    LogEvent("stream_refused")
        .Add("stream", id_)
        .Add("peer", peer_)
        .Add("reason", "--max_streams reached")
        .Add("status", "RESOURCE_EXHAUSTED")
        .Log();
    shared_.metrics->RecordRpcEnd(Rpc::kConvertStream, absl::StatusCode::kResourceExhausted,
                                  absl::ZeroDuration());
    delete this;
    return;
  }
  {
    absl::MutexLock lock(&mu_);
    const grpc::Status& end = end_.has_value() ? *end_ : grpc::Status::OK;
    const absl::StatusCode code =
        cancelled_ ? absl::StatusCode::kCancelled : static_cast<absl::StatusCode>(end.error_code());
    if (!session_.started()) {
      LogEvent("stream_start")
          .Add("stream", id_)
          .Add("peer", peer_)
          .Add("note", "no valid first request")
          .Log();
    }
    LogEvent event("stream_end");
    event.Add("stream", id_).Add("peer", peer_);
    session_.AddTo(&event);
    event.Add("responses", responses_)
        .Add("status", absl::StatusCodeToString(code))
        .AddSeconds("duration_s", absl::Now() - start_);
    if (code != absl::StatusCode::kOk && !cancelled_) event.Add("message", end.error_message());
    event.Log();
    shared_.metrics->RecordRpcEnd(Rpc::kConvertStream, code, absl::ZeroDuration());
    shared_.metrics->StreamClosed();
  }
  shared_.registry->Remove(this);
  delete this;
}

}  // namespace orient::server

#include "orient/server/convert_stream_reactor.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "orient/core/spec.h"
#include "orient/server/log.h"
#include "orient/server/status_mapping.h"

namespace orient::server {
namespace {

// "request 7: <message>", same code.
absl::Status ForRequest(uint64_t sequence, const absl::Status& status) {
  return absl::Status(status.code(),
                      absl::StrCat("request sequence ", sequence, ": ", status.message()));
}

// Adds the stream's totals to `event`: samples=… samples_out=… errors=… errors_non_finite=…
// (one key per kind seen) gimbal_locked=… gaps=… skipped_grid_points=….
void AddSummary(const StreamSummary& s, LogEvent* event) {
  event->Add("samples", s.samples_in).Add("samples_out", s.samples_out).Add("errors", s.errors());
  for (int kind = 1; kind < kSampleErrorKinds; ++kind) {
    if (s.errors_by_kind[kind] == 0) continue;
    event->Add(absl::StrCat("errors_", SampleErrorName(static_cast<SampleError>(kind))),
               s.errors_by_kind[kind]);
  }
  event->Add("gimbal_locked", s.gimbal_locked)
      .Add("gaps", s.gaps)
      .Add("skipped_grid_points", s.skipped_grid_points);
}

// The part of `now` not yet in `counted`, per error kind; `counted` becomes `now`.
int64_t TakeNew(const StreamSummary& now, StreamSummary* counted,
                int64_t (&errors_by_kind)[kSampleErrorKinds]) {
  const int64_t samples = now.samples_in - counted->samples_in;
  for (int kind = 0; kind < kSampleErrorKinds; ++kind) {
    errors_by_kind[kind] = now.errors_by_kind[kind] - counted->errors_by_kind[kind];
  }
  *counted = now;
  return samples;
}

}  // namespace

ConvertStreamReactor::ConvertStreamReactor(grpc::CallbackServerContext* context,
                                           const ServiceOptions& options, WorkQueue* workers,
                                           StreamRegistry* registry, Metrics* metrics)
    : context_(context),
      workers_(workers),
      registry_(registry),
      metrics_(metrics),
      id_(registry->NextId()),
      peer_(context->peer()),
      start_(absl::Now()),
      batches_(options),
      inline_limit_(options.inline_samples) {
  admitted_ = registry_->TryAdd(this, options.max_streams);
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
  metrics_->StreamOpened();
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
      // The client half-closed (or the call is gone): answer what is queued, then OK.
      read_closed_ = true;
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
    if (IsSmall(request_.batch(), inline_limit_)) {
      Process();
    } else {
      workers_->Post([this] { Process(); });
    }
  }
}

void ConvertStreamReactor::Process() {
  Response* response = current_;
  absl::Status status = Handle(response);
  if (stream_.has_value()) {
    // Per batch, never per sample: what this request added to the stream's totals.
    int64_t errors_by_kind[kSampleErrorKinds];
    const int64_t samples = TakeNew(stream_->summary(), &counted_, errors_by_kind);
    if (status.ok()) metrics_->RecordBatch(Rpc::kConvertStream, samples, errors_by_kind);
    metrics_->RecordStreamMessage(absl::Now() - read_at_);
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

absl::Status ConvertStreamReactor::Handle(Response* response) {
  ++requests_;
  const Request& req = request_;
  const bool first = !stream_.has_value();
  const bool changes_specs = req.has_from() || req.has_to();
  if (first && !(req.has_from() && req.has_to())) {
    return ForRequest(req.sequence(),
                      absl::InvalidArgumentError(
                          "the first request of a stream must set both from and to"));
  }
  if (!first && req.has_options()) {
    return ForRequest(req.sequence(),
                      absl::InvalidArgumentError(
                          "options: set on a later request; stream options are set on the "
                          "first request only (open a new stream to change them)"));
  }
  if (first && req.has_options()) {
    absl::StatusOr<StreamOptions> o = StreamOptionsFromProto(req.options());
    if (!o.ok()) return ForRequest(req.sequence(), o.status());
    stream_options_ = *o;
  }
  if (changes_specs) {
    // A side not given keeps the spec in force.
    std::optional<Spec> from;
    std::optional<Spec> to;
    if (req.has_from()) {
      absl::StatusOr<Spec> s = SpecFromProto(req.from(), "from");
      if (!s.ok()) return ForRequest(req.sequence(), s.status());
      from = *std::move(s);
    } else {
      from = stream_->converter().from();
    }
    if (req.has_to()) {
      absl::StatusOr<Spec> s = SpecFromProto(req.to(), "to");
      if (!s.ok()) return ForRequest(req.sequence(), s.status());
      to = *std::move(s);
    } else {
      to = stream_->converter().to();
    }
    absl::StatusOr<Converter> c = Converter::Create(*from, *to);
    if (!c.ok()) return ForRequest(req.sequence(), c.status());
    if (first) {
      absl::StatusOr<StreamConverter> s =
          StreamConverter::Create(*std::move(c), stream_options_);
      if (!s.ok()) return ForRequest(req.sequence(), s.status());
      stream_.emplace(*std::move(s));
    } else {
      // Continuity and the interpolation anchor start afresh; timestamp order and the grid
      // position carry on (stream.h).
      stream_->SetConverter(*std::move(c));
      ++spec_changes_;
    }
    from_text_ = FormatSpec(stream_->converter().from());
    to_text_ = FormatSpec(stream_->converter().to());
  }
  if (!req.source_id().empty()) source_id_ = req.source_id();
  if (first) {
    logged_start_ = true;
    LogEvent("stream_start")
        .Add("stream", id_)
        .Add("peer", peer_)
        .Add("from", from_text_)
        .Add("to", to_text_)
        .Add("source_id", source_id_)
        .Add("continuous", stream_options_.continuous)
        .Add("resample_hz", stream_options_.resample_hz)
        .Add("max_gap_ns", stream_options_.max_gap_ns)
        .Log();
  }

  // Fields are set one by one, not by response->Clear(), which would free the result's
  // buffers that the next batch is meant to reuse.
  response->set_sequence(req.sequence());
  if (changes_specs) {
    FillConversionInfo(stream_->converter(), response->mutable_conversion());
  } else {
    response->clear_conversion();
  }
  response->set_source_id(source_id_);
  absl::Status converted = batches_.ConvertStream(&*stream_, req.batch(),
                                                  response->mutable_result(),
                                                  response->mutable_gaps());
  if (!converted.ok()) return ForRequest(req.sequence(), converted);
  FillStreamSummary(stream_->summary(), response->mutable_summary());
  return absl::OkStatus();
}

std::optional<grpc::Status> ConvertStreamReactor::ContinueLocked() {
  if (finish_called_) return std::nullopt;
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
  if (!reading_ && !converting_ && !read_closed_ && !stopped_ && !cancelled_ &&
      !end_.has_value() && !free_.empty()) {
    reading_ = true;
    StartRead(&request_);
  }
  // A read may still be outstanding here (Stop, cancellation): Finish ends it with ok=false.
  if (end_.has_value() && !writing_ && ready_count_ == 0 && !converting_) {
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
    metrics_->RecordRpcEnd(Rpc::kConvertStream, absl::StatusCode::kResourceExhausted,
                           absl::ZeroDuration());
    delete this;
    return;
  }
  {
    absl::MutexLock lock(&mu_);
    const grpc::Status& end = end_.has_value() ? *end_ : grpc::Status::OK;
    const absl::StatusCode code = cancelled_
                                      ? absl::StatusCode::kCancelled
                                      : static_cast<absl::StatusCode>(end.error_code());
    if (!logged_start_) {
      LogEvent("stream_start")
          .Add("stream", id_)
          .Add("peer", peer_)
          .Add("note", "no valid first request")
          .Log();
    }
    LogEvent event("stream_end");
    event.Add("stream", id_)
        .Add("peer", peer_)
        .Add("from", from_text_)
        .Add("to", to_text_)
        .Add("spec_changes", spec_changes_)
        .Add("requests", requests_)
        .Add("responses", responses_);
    AddSummary(stream_.has_value() ? stream_->summary() : StreamSummary(), &event);
    event.Add("status", absl::StatusCodeToString(code))
        .AddSeconds("duration_s", absl::Now() - start_);
    if (code != absl::StatusCode::kOk && !cancelled_) event.Add("message", end.error_message());
    event.Log();
    metrics_->RecordRpcEnd(Rpc::kConvertStream, code, absl::ZeroDuration());
    metrics_->StreamClosed();
  }
  registry_->Remove(this);
  delete this;
}

}  // namespace orient::server

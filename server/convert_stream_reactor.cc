#include "server/convert_stream_reactor.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "core/spec.h"
#include "server/log.h"
#include "server/status_mapping.h"

namespace orient::server {
namespace {

// "request 7: <message>", same code.
absl::Status ForRequest(uint64_t sequence, const absl::Status& status) {
  return absl::Status(status.code(),
                      absl::StrCat("request sequence ", sequence, ": ", status.message()));
}

const char* CodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    default:
      return "OTHER";
  }
}

// "samples_in=… samples_out=… errors=… (non_finite=2 timestamp_out_of_order=1) gimbal_locked=…
// gaps=… skipped_grid_points=…", for the end-of-stream log line.
std::string SummaryText(const StreamSummary& s) {
  std::string kinds;
  for (int kind = 1; kind < kSampleErrorKinds; ++kind) {
    if (s.errors_by_kind[kind] == 0) continue;
    absl::StrAppend(&kinds, kinds.empty() ? "" : " ",
                    SampleErrorName(static_cast<SampleError>(kind)), "=", s.errors_by_kind[kind]);
  }
  return absl::StrFormat(
      "samples_in=%d samples_out=%d errors=%d%s gimbal_locked=%d gaps=%d skipped_grid_points=%d",
      s.samples_in, s.samples_out, s.errors(), kinds.empty() ? "" : absl::StrCat(" (", kinds, ")"),
      s.gimbal_locked, s.gaps, s.skipped_grid_points);
}

}  // namespace

ConvertStreamReactor::ConvertStreamReactor(grpc::CallbackServerContext* context,
                                           const ServiceOptions& options, WorkQueue* workers,
                                           StreamRegistry* registry)
    : workers_(workers),
      registry_(registry),
      id_(registry->NextId()),
      peer_(context->peer()),
      start_(absl::Now()),
      batches_(options) {
  registry_->Add(this);
  absl::MutexLock lock(&mu_);
  free_.reserve(kSlots);
  for (Response& slot : slots_) free_.push_back(&slot);
  ContinueLocked();  // the first read; nothing can end the stream before it
}

void ConvertStreamReactor::OnReadDone(bool ok) {
  std::optional<grpc::Status> finish;
  {
    absl::MutexLock lock(&mu_);
    reading_ = false;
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
      current_ = free_.back();  // a read is only started while a slot is free
      free_.pop_back();
    }
  }
  if (finish.has_value()) {
    Finish(*std::move(finish));
  } else if (ok) {
    // Hand the CPU work to a worker; this reaction returns at once.
    workers_->Post([this] { Process(); });
  }
}

void ConvertStreamReactor::Process() {
  Response* response = current_;
  absl::Status status = Handle(response);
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
    Log("stream %d start peer=%s from=%s to=%s source_id=%s continuous=%d resample_hz=%g "
        "max_gap_ns=%d",
        id_, peer_, from_text_, to_text_, source_id_.empty() ? "-" : source_id_,
        stream_options_.continuous ? 1 : 0, stream_options_.resample_hz,
        stream_options_.max_gap_ns);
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

void ConvertStreamReactor::OnDone() {
  {
    absl::MutexLock lock(&mu_);
    const grpc::Status& end = end_.has_value() ? *end_ : grpc::Status::OK;
    if (!logged_start_) Log("stream %d start peer=%s (no valid first request)", id_, peer_);
    Log("stream %d end peer=%s from=%s to=%s spec_changes=%d requests=%d responses=%d "
        "%s duration=%s status=%s%s%s",
        id_, peer_, from_text_.empty() ? "-" : from_text_, to_text_.empty() ? "-" : to_text_,
        spec_changes_, requests_, responses_,
        stream_.has_value() ? SummaryText(stream_->summary()) : "samples_in=0 samples_out=0",
        absl::FormatDuration(absl::Now() - start_),
        cancelled_ ? "CANCELLED" : CodeName(end.error_code()),
        cancelled_ || end.ok() ? "" : " message=", cancelled_ ? "" : end.error_message());
  }
  registry_->Remove(this);
  delete this;
}

}  // namespace orient::server

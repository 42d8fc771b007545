#include "orient/server/stream_session.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "orient/base/status_macros.h"
#include "orient/server/batch_policy.h"
#include "orient/server/proto_convert.h"

namespace orient::server {
namespace {

// "request sequence 7: <message>", same code.
absl::Status ForRequest(uint64_t sequence, const absl::Status& status) {
  if (status.ok()) return status;
  return absl::Status(status.code(),
                      absl::StrCat("request sequence ", sequence, ": ", status.message()));
}

}  // namespace

StreamSession::StreamSession(const ServiceOptions& options, ConverterCache* cache,
                             int64_t stream_id, std::string peer)
    : options_(options), cache_(cache), id_(stream_id), peer_(std::move(peer)) {}

ConversionSummary StreamSession::summary() const {
  return stream_.has_value() ? stream_->summary() : ConversionSummary();
}

absl::Status StreamSession::HandleSpecs(const v1::ConvertStreamRequest& req) {
  const bool first = !stream_.has_value();
  if (first && !(req.has_from() && req.has_to())) {
    return absl::InvalidArgumentError("the first request of a stream must set both from and to");
  }
  if (!first && req.has_options()) {
    return absl::InvalidArgumentError(
        "options: set on a later request; stream options are set on the first request only "
        "(open a new stream to change them)");
  }
  if (first && req.has_options()) {
    ORIENT_ASSIGN_OR_RETURN(stream_options_, StreamOptionsFromProto(req.options()));
  }
  if (!req.has_from() && !req.has_to()) return absl::OkStatus();
  // A side not given keeps the spec in force.
  ORIENT_ASSIGN_OR_RETURN(
      std::shared_ptr<const ConverterCache::Entry> entry,
      cache_->Get(req.has_from() ? req.from() : from_, req.has_to() ? req.to() : to_));
  if (first) {
    ORIENT_ASSIGN_OR_RETURN(StreamConverter s,
                            StreamConverter::Create(entry->converter, stream_options_));
    stream_.emplace(std::move(s));
  } else {
    ORIENT_RETURN_IF_ERROR(stream_->SetConverter(entry->converter));
    ++spec_changes_;
  }
  entry_ = std::move(entry);
  if (req.has_from()) from_ = req.from();
  if (req.has_to()) to_ = req.to();
  return absl::OkStatus();
}

absl::Status StreamSession::Handle(const v1::ConvertStreamRequest& req,
                                   v1::ConvertStreamResponse* response) {
  ++requests_;
  const bool first = !stream_.has_value();
  ORIENT_RETURN_IF_ERROR(ForRequest(req.sequence(), HandleSpecs(req)));
  if (!req.source_id().empty()) source_id_ = req.source_id();
  if (first) LogStart();

  response->set_sequence(req.sequence());
  response->set_end_of_stream(false);
  if (req.has_from() || req.has_to()) {
    *response->mutable_conversion() = entry_->info;
  } else {
    response->clear_conversion();
  }
  response->set_source_id(source_id_);
  const Converter& converter = stream_->converter();
  v1::BatchResult* result = response->mutable_result();
  ORIENT_RETURN_IF_ERROR(
      ForRequest(req.sequence(), CheckBatchLimit(req.batch(), converter, options_)));
  ResultWriter sink(result);
  ORIENT_RETURN_IF_ERROR(ForRequest(
      req.sequence(),
      WithPath("batch",
               stream_->Process(Values(req.batch()), Timestamps(req.batch()), &sink, &report_))));
  sink.Finish();
  FinishResult(converter, report_, result);
  FillGaps(report_.gaps, response->mutable_gaps());
  FillStreamSummary(stream_->summary(), response->mutable_summary());
  last_sequence_ = req.sequence();
  return ForRequest(req.sequence(), CheckResultSize(*result, options_));
}

bool StreamSession::has_pending() const { return stream_.has_value() && stream_->has_pending(); }

void StreamSession::Finish(v1::ConvertStreamResponse* response) {
  response->set_sequence(last_sequence_);
  response->clear_conversion();
  response->set_source_id(source_id_);
  v1::BatchResult* result = response->mutable_result();
  ResultWriter sink(result);
  stream_->Finish(&sink, &report_);
  sink.Finish();
  FinishResult(stream_->converter(), report_, result);
  FillGaps(report_.gaps, response->mutable_gaps());
  FillStreamSummary(stream_->summary(), response->mutable_summary());
  response->set_end_of_stream(true);
}

void StreamSession::LogStart() const {
  LogEvent("stream_start")
      .Add("stream", id_)
      .Add("peer", peer_)
      .Add("from", stream_->converter().from_text())
      .Add("to", stream_->converter().to_text())
      .Add("source_id", source_id_)
      .Add("continuous", stream_options_.continuous)
      .Add("resample_hz", stream_options_.resample_hz)
      .Add("max_gap_ns", stream_options_.max_gap_ns)
      .Add("resample_method",
           ResampleMethods()[static_cast<int>(stream_options_.resample_method)].name)
      .Log();
}

void StreamSession::AddTo(LogEvent* event) const {
  const ConversionSummary s = summary();
  event->Add("from", stream_.has_value() ? stream_->converter().from_text() : "")
      .Add("to", stream_.has_value() ? stream_->converter().to_text() : "")
      .Add("spec_changes", spec_changes_)
      .Add("requests", requests_)
      .Add("samples", s.samples_in)
      .Add("samples_out", s.samples_out)
      .Add("errors", s.errors());
  for (SampleError kind : kSampleErrors) {
    const int64_t n = s.errors_by_kind[static_cast<int>(kind)];
    if (n > 0) event->Add(absl::StrCat("errors_", SampleErrorName(kind)), n);
  }
  event->Add("gimbal_locked", s.gimbal_locked)
      .Add("gaps", s.gaps)
      .Add("skipped_grid_points", s.skipped_grid_points);
  if (s.covariances_not_provided > 0) {
    event->Add("covariances_not_provided", s.covariances_not_provided);
  }
  if (s.derived_one_sided > 0) event->Add("derived_one_sided", s.derived_one_sided);
  if (s.derived_unavailable > 0) event->Add("derived_unavailable", s.derived_unavailable);
}

}  // namespace orient::server

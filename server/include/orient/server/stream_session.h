// StreamSession: the protocol of one ConvertStream, without gRPC — what each request may set
// and what each response carries. The reactor (convert_stream_reactor.h) moves the messages;
// this class answers them, one at a time, in order.
//
//   StreamSession session(options, &cache, /*stream_id=*/17, peer);
//   absl::Status s = session.Handle(request, &response);   // per request, in order
//   if (s.ok()) metrics.RecordBatch(Rpc::kConvertStream, session.last_batch());
//
// The rules (orient.v1 ConvertStreamRequest):
//  - the first request sets both specs, and may set StreamOptions; later requests may change
//    either spec (continuity and the interpolation anchor start afresh, timestamp order and the
//    resampling grid carry on; stream.h) but never the options;
//  - a non-empty source_id is kept for the responses after it;
//  - every response carries the request's sequence, the ConversionInfo when its request set a
//    spec, the source id, the converted batch, the gaps that ended in it and the stream's
//    running summary.
// An error ends the stream: kInvalidArgument (a bad spec, options or batch) or
// kResourceExhausted (a result over --max_message_bytes), each message starting "request
// sequence N: " and naming the field or word.
#ifndef ORIENT_SERVER_STREAM_SESSION_H_
#define ORIENT_SERVER_STREAM_SESSION_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "orient/core/output.h"
#include "orient/core/stream.h"
#include "orient/server/converter_cache.h"
#include "orient/server/log.h"
#include "orient/server/service_options.h"
#include "orient/v1/convert.pb.h"

namespace orient::server {

class StreamSession {
 public:
  // `cache` must outlive the session. `stream_id` and `peer` name it in the logs.
  StreamSession(const ServiceOptions& options, ConverterCache* cache, int64_t stream_id,
                std::string peer);

  // Answers one request into `response`, whose buffers (and its result's) are reused: fields
  // are set one by one, never by clearing the whole message. Logs stream_start with the
  // first valid request.
  absl::Status Handle(const v1::ConvertStreamRequest& request, v1::ConvertStreamResponse* response);

  // True if the stream holds outputs back (a derived item, mean resampling): after the client
  // half-closes, Finish answers them in one more response.
  bool has_pending() const;
  // The end-of-stream response: the outputs still held, the final summary, end_of_stream set,
  // the last request's sequence. Only after started().
  void Finish(v1::ConvertStreamResponse* response);

  // The counts of the last request's batch (the metrics), and of the whole stream.
  const ConversionSummary& last_batch() const { return report_.counts; }
  ConversionSummary summary() const;

  // True once a first request was valid (and stream_start logged).
  bool started() const { return stream_.has_value(); }
  int64_t requests() const { return requests_; }

  // Adds what the stream_end line says of the session: specs, spec changes, requests and the
  // summary (samples, errors by kind, gimbal_locked, gaps, skipped_grid_points).
  void AddTo(LogEvent* event) const;

 private:
  absl::Status HandleSpecs(const v1::ConvertStreamRequest& request);
  void LogStart() const;

  const ServiceOptions& options_;
  ConverterCache* const cache_;
  const int64_t id_;
  const std::string peer_;

  StreamOptions stream_options_;
  std::optional<StreamConverter> stream_;               // set by the first valid request
  std::shared_ptr<const ConverterCache::Entry> entry_;  // the converter in force
  v1::Spec from_;  // the specs in force, as sent: a request may change one side only
  v1::Spec to_;
  std::string source_id_;
  BatchReport report_;
  int64_t spec_changes_ = 0;
  int64_t requests_ = 0;
  uint64_t last_sequence_ = 0;
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_STREAM_SESSION_H_

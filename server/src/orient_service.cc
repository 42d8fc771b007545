#include "orient/server/orient_service.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include "absl/base/attributes.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"

#include "orient/core/convert.h"
#include "orient/server/log.h"
#include "orient/server/convert_stream_reactor.h"
#include "orient/server/describe.h"
#include "orient/server/log.h"
#include "orient/server/proto_convert.h"
#include "orient/server/status_mapping.h"

namespace orient::server {
namespace {

// The whole of a unary Convert, on a worker thread; an accepted batch is added to `metrics`.
absl::Status ConvertOnce(const v1::ConvertRequest& request, const ServiceOptions& options,
                         v1::ConvertResponse* response, Metrics* metrics) {
  absl::StatusOr<Converter> converter = ConverterFromProto(request.from(), request.to());
  if (!converter.ok()) return converter.status();
  FillConversionInfo(*converter, response->mutable_conversion());
  BatchConverter batches(options);
  absl::Status status = batches.Convert(*converter, request.batch(), response->mutable_result());
  if (!status.ok()) return status;
  response->set_source_id(request.source_id());
  metrics->RecordBatch(Rpc::kConvert, batches.samples(), batches.errors_by_kind());
  return absl::OkStatus();
}

// Logs a call refused for its token: at most one line per 10 s, with the count of the others,
// so that a client retrying a bad token cannot flood the log.
void LogRejected(const std::string& peer, absl::string_view why) {
  ABSL_CONST_INIT static absl::Mutex mu(absl::kConstInit);
  static absl::Time last = absl::InfinitePast();
  static int64_t unlogged = 0;
  const absl::Time now = absl::Now();
  int64_t others = 0;
  {
    absl::MutexLock lock(&mu);
    if (now - last < absl::Seconds(10)) {
      ++unlogged;
      return;
    }
    last = now;
    others = unlogged;
    unlogged = 0;
  }
  Log("auth: refused a call from %s: %s%s", peer, why,
      others > 0 ? absl::StrCat(" (and ", others, " more since the last such line)") : "");
}

// A ConvertStream refused before its first read: finishes at once with `status`.
class RejectedStream final
    : public grpc::ServerBidiReactor<v1::ConvertStreamRequest, v1::ConvertStreamResponse> {
 public:
  explicit RejectedStream(const grpc::Status& status) { Finish(status); }
  void OnDone() override { delete this; }
};

}  // namespace

OrientService::OrientService(const ServiceOptions& options, int worker_threads)
    : options_(options),
      describe_(BuildDescribeResponse(options)),
      workers_(worker_threads) {
  const absl::Duration timeout = options_.stream_idle_timeout;
  if (timeout <= absl::ZeroDuration()) return;
  idle_sweep_ = std::thread([this, timeout] {
    const absl::Duration every =
        std::max(absl::Milliseconds(50), std::min(absl::Seconds(1), timeout / 4));
    while (!stop_idle_sweep_.WaitForNotificationWithTimeout(every)) {
      const int ended = streams_.EndIdle(absl::Now(), timeout);
      if (ended > 0) Log("ended %d idle stream(s) (--stream_idle_timeout=%s)", ended,
                         absl::FormatDuration(timeout));
    }
  });
}

OrientService::~OrientService() {
  stop_idle_sweep_.Notify();
  if (idle_sweep_.joinable()) idle_sweep_.join();
}

absl::Status OrientService::Authenticate(grpc::CallbackServerContext* context) const {
  if (tokens_ == nullptr) return absl::OkStatus();
  absl::Status status = tokens_->Check(context->client_metadata());
  if (!status.ok()) LogRejected(context->peer(), status.message());
  return status;
}

grpc::ServerUnaryReactor* OrientService::Convert(grpc::CallbackServerContext* context,
                                                 const v1::ConvertRequest* request,
                                                 v1::ConvertResponse* response) {
  const absl::Time start = absl::Now();
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  if (absl::Status auth = Authenticate(context); !auth.ok()) {
    metrics_.RecordRpcEnd(Rpc::kConvert, auth.code(), absl::Now() - start);
    reactor->Finish(ToGrpcStatus(auth));
    return reactor;
  }
  // request, response and reactor live until Finish. A small batch is converted here, a large
  // one off gRPC's threads (ServiceOptions::inline_samples).
  auto convert = [this, request, response, reactor, start] {
    const absl::Status status = ConvertOnce(*request, options_, response, &metrics_);
    metrics_.RecordRpcEnd(Rpc::kConvert, status.code(), absl::Now() - start);
    reactor->Finish(ToGrpcStatus(status));
  };
  if (IsSmall(request->batch(), options_.inline_samples)) {
    convert();
  } else {
    workers_.Post(convert);
  }
  return reactor;
}

grpc::ServerBidiReactor<v1::ConvertStreamRequest, v1::ConvertStreamResponse>*
OrientService::ConvertStream(grpc::CallbackServerContext* context) {
  if (absl::Status auth = Authenticate(context); !auth.ok()) {
    return new RejectedStream(ToGrpcStatus(auth));  // deletes itself in OnDone
  }
  // Deletes itself in OnDone.
  return new ConvertStreamReactor(context, options_, &workers_, &streams_, &metrics_);
}

grpc::ServerUnaryReactor* OrientService::Describe(grpc::CallbackServerContext* context,
                                                  const v1::DescribeRequest* /*request*/,
                                                  v1::DescribeResponse* response) {
  const absl::Time start = absl::Now();
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  if (absl::Status auth = Authenticate(context); !auth.ok()) {
    metrics_.RecordRpcEnd(Rpc::kDescribe, auth.code(), absl::Now() - start);
    reactor->Finish(ToGrpcStatus(auth));
    return reactor;
  }
  *response = describe_;
  metrics_.RecordRpcEnd(Rpc::kDescribe, absl::StatusCode::kOk, absl::Now() - start);
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

}  // namespace orient::server

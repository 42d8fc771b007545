#include "orient/server/orient_service.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include "absl/base/attributes.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "orient/server/batch_policy.h"
#include "orient/server/convert_call.h"
#include "orient/server/convert_stream_reactor.h"
#include "orient/server/describe.h"
#include "orient/server/detect_reactor.h"
#include "orient/server/log.h"
#include "orient/server/status_mapping.h"

namespace orient::server {
namespace {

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

// A Detect refused before its first read: finishes at once with `status`.
class RejectedDetect final : public grpc::ServerReadReactor<v1::DetectRequest> {
 public:
  explicit RejectedDetect(const grpc::Status& status) { Finish(status); }
  void OnDone() override { delete this; }
};

}  // namespace

OrientService::OrientService(const ServiceOptions& options, int worker_threads)
    : options_(options),
      describe_(BuildDescribeResponse(options)),
      cache_(static_cast<size_t>(std::max(1, options.converter_cache_entries))),
      workers_(worker_threads) {
  SetMessageAllocatorFor_Convert(&convert_messages_);
  const absl::Duration timeout = options_.stream_idle_timeout;
  if (timeout <= absl::ZeroDuration()) return;
  idle_sweep_ = std::thread([this, timeout] {
    const absl::Duration every =
        std::max(absl::Milliseconds(50), std::min(absl::Seconds(1), timeout / 4));
    while (!stop_idle_sweep_.WaitForNotificationWithTimeout(every)) {
      const int ended = streams_.EndIdle(absl::Now(), timeout);
      if (ended > 0)
        Log("ended %d idle stream(s) (--stream_idle_timeout=%s)", ended,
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

grpc::ServerUnaryReactor* OrientService::RefusedUnary(grpc::CallbackServerContext* context, Rpc rpc,
                                                      absl::Time start) {
  absl::Status auth = Authenticate(context);
  if (auth.ok()) return nullptr;
  metrics_.RecordRpcEnd(rpc, auth.code(), absl::Now() - start);
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(ToGrpcStatus(auth));
  return reactor;
}

grpc::ServerUnaryReactor* OrientService::Convert(grpc::CallbackServerContext* context,
                                                 const v1::ConvertRequest* request,
                                                 v1::ConvertResponse* response) {
  const absl::Time start = absl::Now();
  if (grpc::ServerUnaryReactor* refused = RefusedUnary(context, Rpc::kConvert, start)) {
    return refused;
  }
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  // request, response and reactor live until Finish. A small batch is converted here, a large
  // one off gRPC's threads (ServiceOptions::inline_samples).
  auto convert = [this, request, response, reactor, start] {
    ConversionSummary counts;
    const absl::Status status = ConvertCall(*request, options_, &cache_, response, &counts);
    if (status.ok()) metrics_.RecordBatch(Rpc::kConvert, counts);
    metrics_.RecordRpcEnd(Rpc::kConvert, status.code(), absl::Now() - start);
    reactor->Finish(ToGrpcStatus(status));
  };
  if (ConvertsInline(request->batch(), options_)) {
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
  return new ConvertStreamReactor(context, options_, {&workers_, &streams_, &metrics_, &cache_});
}

grpc::ServerUnaryReactor* OrientService::Describe(grpc::CallbackServerContext* context,
                                                  const v1::DescribeRequest* /*request*/,
                                                  v1::DescribeResponse* response) {
  const absl::Time start = absl::Now();
  if (grpc::ServerUnaryReactor* refused = RefusedUnary(context, Rpc::kDescribe, start)) {
    return refused;
  }
  *response = describe_;
  metrics_.RecordRpcEnd(Rpc::kDescribe, absl::StatusCode::kOk, absl::Now() - start);
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerReadReactor<v1::DetectRequest>* OrientService::Detect(
    grpc::CallbackServerContext* context, v1::DetectResponse* response) {
  if (absl::Status auth = Authenticate(context); !auth.ok()) {
    metrics_.RecordRpcEnd(Rpc::kDetect, auth.code(), absl::ZeroDuration());
    return new RejectedDetect(ToGrpcStatus(auth));  // deletes itself in OnDone
  }
  // Deletes itself in OnDone.
  return new DetectReactor(context, response, options_, {&workers_, &streams_, &metrics_});
}

}  // namespace orient::server

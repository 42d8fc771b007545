// OrientService: the orient.v1.OrientService handlers, on gRPC's callback API.
//
//   OrientService service(options, /*worker_threads=*/4);
//   builder.RegisterService(&service);
//   ...
//   service.StopStreams(absl::StatusCode::kUnavailable, "shutting down");  // end of grace
//
// Each handler is a few lines: it authenticates the call, hands a unary Convert to ConvertCall
// (convert_call.h) — inline for a small batch, on the WorkQueue otherwise — and finishes with
// ToGrpcStatus. A stream is a ConvertStreamReactor, a Detect call a DetectReactor. Both read their
// converters from one ConverterCache. The service must outlive the grpc::Server it is registered
// with (destroy it after Server::Wait returns).
//
// With RequireTokens, every call (Convert, ConvertStream, Describe, Detect) first checks its bearer
// token and fails with UNAUTHENTICATED, converting nothing, when it is missing or wrong. Other
// services on the same server (health, reflection) are not affected.
#ifndef ORIENT_SERVER_ORIENT_SERVICE_H_
#define ORIENT_SERVER_ORIENT_SERVICE_H_

#include <grpcpp/grpcpp.h>

#include <memory>
#include <thread>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/notification.h"
#include "absl/time/time.h"
#include "orient/server/arena_messages.h"
#include "orient/server/converter_cache.h"
#include "orient/server/metrics.h"
#include "orient/server/service_options.h"
#include "orient/server/stream_registry.h"
#include "orient/server/token_auth.h"
#include "orient/server/work_queue.h"
#include "orient/v1/orient_service.grpc.pb.h"

namespace orient::server {

class OrientService final : public v1::OrientService::CallbackService {
 public:
  // `worker_threads`: threads converting batches (at least 1).
  // With options.stream_idle_timeout > 0, a thread ends idle streams (checked several times
  // per timeout, at most once a second); the destructor stops it.
  OrientService(const ServiceOptions& options, int worker_threads);
  ~OrientService() override;

  grpc::ServerUnaryReactor* Convert(grpc::CallbackServerContext* context,
                                    const v1::ConvertRequest* request,
                                    v1::ConvertResponse* response) override;
  grpc::ServerBidiReactor<v1::ConvertStreamRequest, v1::ConvertStreamResponse>* ConvertStream(
      grpc::CallbackServerContext* context) override;
  grpc::ServerUnaryReactor* Describe(grpc::CallbackServerContext* context,
                                     const v1::DescribeRequest* request,
                                     v1::DescribeResponse* response) override;
  grpc::ServerReadReactor<v1::DetectRequest>* Detect(grpc::CallbackServerContext* context,
                                                     v1::DetectResponse* response) override;

  // Waits until every stream has ended or `deadline` passes; true if none is open.
  bool WaitForStreams(absl::Time deadline) { return streams_.WaitUntilEmpty(deadline); }
  // Ends every open stream (ConvertStreamReactor::Stop); returns how many.
  int StopStreams(absl::StatusCode code, absl::string_view message) {
    return streams_.StopAll(code, message);
  }
  int open_streams() { return streams_.size(); }
  // The service's counters, for MetricsServer (metrics.h).
  const Metrics& metrics() const { return metrics_; }

  // Requires one of `tokens` on every call from now on (null: none required). Call before the
  // server starts: the handlers read it without a lock.
  void RequireTokens(std::shared_ptr<const TokenAuth> tokens) { tokens_ = std::move(tokens); }

 private:
  // OK when no token is required or the call carries an accepted one.
  absl::Status Authenticate(grpc::CallbackServerContext* context) const;
  // A unary call refused for its token, finished with UNAUTHENTICATED and counted; null when
  // the call may go on.
  grpc::ServerUnaryReactor* RefusedUnary(grpc::CallbackServerContext* context, Rpc rpc,
                                         absl::Time start);

  const ServiceOptions options_;
  const v1::DescribeResponse describe_;  // built once
  Metrics metrics_;  // before the streams and workers, which record into it until they end
  ConverterCache cache_;
  ArenaMessages<v1::ConvertRequest, v1::ConvertResponse> convert_messages_;  // Convert's
  absl::Notification stop_idle_sweep_;
  std::thread idle_sweep_;  // joined by the destructor, before the members below go
  std::shared_ptr<const TokenAuth> tokens_;  // set before serving; null: no token needed
  // Declared last, destroyed first: the queue's destructor runs the tasks still queued, which
  // may touch the registry.
  StreamRegistry streams_;
  WorkQueue workers_;
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_ORIENT_SERVICE_H_

#include "server/orient_service.h"

#include "absl/time/clock.h"
#include "core/convert.h"
#include "server/convert_stream_reactor.h"
#include "server/describe.h"
#include "server/proto_convert.h"
#include "server/status_mapping.h"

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

}  // namespace

OrientService::OrientService(const ServiceOptions& options, int worker_threads)
    : options_(options),
      describe_(BuildDescribeResponse(options)),
      workers_(worker_threads) {}

grpc::ServerUnaryReactor* OrientService::Convert(grpc::CallbackServerContext* context,
                                                 const v1::ConvertRequest* request,
                                                 v1::ConvertResponse* response) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  const absl::Time start = absl::Now();
  // request, response and reactor live until Finish; the conversion runs off gRPC's threads.
  workers_.Post([this, request, response, reactor, start] {
    const absl::Status status = ConvertOnce(*request, options_, response, &metrics_);
    metrics_.RecordRpcEnd(Rpc::kConvert, status.code(), absl::Now() - start);
    reactor->Finish(ToGrpcStatus(status));
  });
  return reactor;
}

grpc::ServerBidiReactor<v1::ConvertStreamRequest, v1::ConvertStreamResponse>*
OrientService::ConvertStream(grpc::CallbackServerContext* context) {
  // Deletes itself in OnDone.
  return new ConvertStreamReactor(context, options_, &workers_, &streams_, &metrics_);
}

grpc::ServerUnaryReactor* OrientService::Describe(grpc::CallbackServerContext* context,
                                                  const v1::DescribeRequest* /*request*/,
                                                  v1::DescribeResponse* response) {
  const absl::Time start = absl::Now();
  *response = describe_;
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  metrics_.RecordRpcEnd(Rpc::kDescribe, absl::StatusCode::kOk, absl::Now() - start);
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

}  // namespace orient::server

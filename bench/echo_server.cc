// orient_echo: the transport baseline of the load tool. It serves orient.v1.OrientService with
// the same messages as orientd but converts nothing: each ConvertStream request's values come
// back unchanged in a response of the same shape, each Convert likewise. Measured beside
// orientd, it shows what gRPC itself costs on this machine.
//
//   build/bin/orient_echo --listen=127.0.0.1:0   → "orient_echo listening on 127.0.0.1:PORT"
#include <grpcpp/grpcpp.h>
#include <signal.h>

#include <cstdio>
#include <memory>
#include <string>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "orient/server/malloc_tuning.h"
#include "orient/v1/orient_service.grpc.pb.h"

ABSL_FLAG(std::string, listen, "127.0.0.1:0", "Address to listen on (loopback by default).");
ABSL_FLAG(bool, tune_malloc, true, "The same malloc settings as orientd's --tune_malloc.");

namespace {

using orient::v1::ConvertRequest;
using orient::v1::ConvertResponse;
using orient::v1::ConvertStreamRequest;
using orient::v1::ConvertStreamResponse;

// One stream: one read at a time, one write at a time, the response buffer reused; the same
// one-in-flight pattern as orientd's reactor, minus the conversion.
class EchoReactor final
    : public grpc::ServerBidiReactor<ConvertStreamRequest, ConvertStreamResponse> {
 public:
  EchoReactor() { StartRead(&request_); }
  void OnReadDone(bool ok) override {
    if (!ok) {
      Finish(grpc::Status::OK);
      return;
    }
    response_.set_sequence(request_.sequence());
    orient::v1::BatchResult* result = response_.mutable_result();
    result->set_sample_count(static_cast<uint32_t>(request_.batch().values_size() / 4));
    *result->mutable_values() = request_.batch().values();
    StartWrite(&response_);
  }
  void OnWriteDone(bool ok) override {
    if (!ok) {
      Finish(grpc::Status(grpc::StatusCode::UNAVAILABLE, "write failed"));
      return;
    }
    StartRead(&request_);
  }
  void OnDone() override { delete this; }

 private:
  ConvertStreamRequest request_;
  ConvertStreamResponse response_;
};

class EchoService final : public orient::v1::OrientService::CallbackService {
  grpc::ServerUnaryReactor* Convert(grpc::CallbackServerContext* context,
                                    const ConvertRequest* request,
                                    ConvertResponse* response) override {
    orient::v1::BatchResult* result = response->mutable_result();
    result->set_sample_count(static_cast<uint32_t>(request->batch().values_size() / 4));
    *result->mutable_values() = request->batch().values();
    grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
    reactor->Finish(grpc::Status::OK);
    return reactor;
  }
  grpc::ServerBidiReactor<ConvertStreamRequest, ConvertStreamResponse>* ConvertStream(
      grpc::CallbackServerContext*) override {
    return new EchoReactor();
  }
};

}  // namespace

int main(int argc, char** argv) {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  absl::ParseCommandLine(argc, argv);
  if (absl::GetFlag(FLAGS_tune_malloc)) orient::server::TuneMallocForMessages();
  const std::string listen = absl::GetFlag(FLAGS_listen);
  EchoService service;
  int port = 0;
  grpc::ServerBuilder builder;
  builder.AddListeningPort(listen, grpc::InsecureServerCredentials(), &port)
      .SetMaxReceiveMessageSize(16 << 20)
      .SetMaxSendMessageSize(16 << 20)
      .RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (server == nullptr || port == 0) {
    std::fprintf(stderr, "orient_echo: cannot listen on %s\n", listen.c_str());
    return 1;
  }
  std::printf("orient_echo listening on %s:%d\n", listen.substr(0, listen.rfind(':')).c_str(),
              port);
  std::fflush(stdout);
  int sig = 0;
  sigwait(&signals, &sig);
  server->Shutdown();
  return 0;
}

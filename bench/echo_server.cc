// orient_echo: the transport baseline of the load tool. It serves orient.v1.OrientService with
// the same messages as orientd but converts nothing: each ConvertStream request's values come
// back unchanged in a response of the same shape, each Convert likewise. Measured beside
// orientd, it shows what gRPC itself costs on this machine. Its streams read ahead as
// orientd's do (--slots).
//
//   build/bin/orient_echo --listen=127.0.0.1:0   → "orient_echo listening on 127.0.0.1:PORT"
#include <grpcpp/grpcpp.h>
#include <signal.h>

#include <cstdio>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "orient/server/malloc_tuning.h"
#include "orient/v1/orient_service.grpc.pb.h"

ABSL_FLAG(std::string, listen, "127.0.0.1:0", "Address to listen on (loopback by default).");
ABSL_FLAG(bool, tune_malloc, true, "The same malloc settings as orientd's --tune_malloc.");
ABSL_FLAG(int, slots, 3,
          "Response buffers per stream: how far reading may run ahead of writing (3 is "
          "orientd's; orient_load also runs a wider one, the faster baseline).");

namespace {

using orient::v1::ConvertRequest;
using orient::v1::ConvertResponse;
using orient::v1::ConvertStreamRequest;
using orient::v1::ConvertStreamResponse;

// Echoes a request's values into `response`, in a response of the same shape. sample_count
// assumes quaternions (4 values); orient_load counts values, so records need no spec here.
void Echo(const ConvertStreamRequest& request, ConvertStreamResponse* response) {
  response->set_sequence(request.sequence());
  orient::v1::BatchResult* result = response->mutable_result();
  result->set_sample_count(static_cast<uint32_t>(request.batch().values_size() / 4));
  *result->mutable_values() = request.batch().values();
}

// One stream with orientd's flow control (server/src/convert_stream_reactor.cc), minus the
// conversion: --slots response buffers reused for the stream's life; the next read starts
// while a buffer is free, so reading overlaps writing; one write at a time, corked while
// another answer waits. --slots=3 is orientd's kSlots.
class EchoReactor final
    : public grpc::ServerBidiReactor<ConvertStreamRequest, ConvertStreamResponse> {
 public:
  explicit EchoReactor(int slots) : slots_(slots) {
    std::lock_guard<std::mutex> lock(mu_);
    for (ConvertStreamResponse& slot : slots_) free_.push_back(&slot);
    Continue();  // the first read
  }
  void OnReadDone(bool ok) override {
    std::optional<grpc::Status> finish;
    ConvertStreamResponse* response = nullptr;
    {
      std::lock_guard<std::mutex> lock(mu_);
      reading_ = false;
      if (finished_) return;
      if (ok) {
        echoing_ = true;
        response = free_.back();  // a read starts only with one free
        free_.pop_back();
      } else {
        read_closed_ = true;  // the client half-closed: answer what is queued, then OK
        finish = Continue();
      }
    }
    if (response != nullptr) {
      // Outside the lock, as orientd converts: a write may complete meanwhile.
      Echo(request_, response);
      std::lock_guard<std::mutex> lock(mu_);
      echoing_ = false;
      if (write_failed_) {
        free_.push_back(response);
      } else {
        ready_.push_back(response);
      }
      finish = Continue();
    }
    if (finish.has_value()) Finish(*finish);
  }
  void OnWriteDone(bool ok) override {
    std::optional<grpc::Status> finish;
    {
      std::lock_guard<std::mutex> lock(mu_);
      writing_ = false;
      free_.push_back(ready_.front());
      ready_.pop_front();
      if (!ok) write_failed_ = true;
      finish = Continue();
    }
    if (finish.has_value()) Finish(*finish);
  }
  void OnDone() override { delete this; }

 private:
  // Starts what can start; the status to finish with once nothing is left to do.
  std::optional<grpc::Status> Continue() {
    if (finished_) return std::nullopt;
    if (!writing_ && !ready_.empty() && !write_failed_) {
      writing_ = true;
      grpc::WriteOptions options;
      if (ready_.size() > 1) options.set_buffer_hint();
      StartWrite(ready_.front(), options);
    }
    if (!reading_ && !echoing_ && !read_closed_ && !write_failed_ && !free_.empty()) {
      reading_ = true;
      StartRead(&request_);
    }
    if (write_failed_ && !writing_ && !echoing_) {
      finished_ = true;  // an outstanding read ends with ok = false
      return grpc::Status(grpc::StatusCode::UNAVAILABLE, "write failed");
    }
    if (read_closed_ && !writing_ && !echoing_ && ready_.empty()) {
      finished_ = true;
      return grpc::Status::OK;
    }
    return std::nullopt;
  }

  std::mutex mu_;  // the reactions to a read and to a write may run at once
  ConvertStreamRequest request_;
  std::vector<ConvertStreamResponse> slots_;
  std::vector<ConvertStreamResponse*> free_;
  std::deque<ConvertStreamResponse*> ready_;  // echoed, in request order; front being written
  bool reading_ = false, writing_ = false, read_closed_ = false, write_failed_ = false;
  bool echoing_ = false;  // request_ is being copied into a slot
  bool finished_ = false;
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
    return new EchoReactor(slots_);
  }

 public:
  explicit EchoService(int slots) : slots_(slots) {}

 private:
  int slots_;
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
  const int slots = absl::GetFlag(FLAGS_slots);
  if (slots < 1 || slots > 1024) {
    std::fprintf(stderr, "orient_echo: --slots must be in [1, 1024]\n");
    return 2;
  }
  EchoService service(slots);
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

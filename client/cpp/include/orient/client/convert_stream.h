// ConvertStream: one open orient.v1 ConvertStream call, with nothing lost silently.
//
//   std::unique_ptr<ConvertStream> stream = client.OpenStream();
//   v1::ConvertStreamRequest first;
//   first.mutable_from()->set_text("quat@ned");
//   first.mutable_to()->set_text("rpy:deg@ros");
//   first.mutable_batch()->add_values(1); …
//   stream->Send(std::move(first));      // sequence 1
//   stream->CloseSend();
//   v1::ConvertStreamResponse response;
//   while (true) {
//     ORIENT_ASSIGN_OR_RETURN(bool got, stream->Read(&response));
//     if (!got) break;                   // ended OK, every request answered
//     …
//   }
//
// Sequence numbers: Send numbers the requests 1, 2, 3, … itself. Read checks that every
// response answers the oldest unanswered request (same sequence, one result per sample, N·m
// values, N or no gimbal flags, the timestamps it was sent — or, when the first request's
// options resample, output_count grid outputs with M·m values, M or no flags, M timestamps,
// and errors indexing the N inputs), and that a stream which ends OK
// has answered them all: gRPC can end a stream OK with fewer responses than requests when a
// message is corrupted in transit, and this is where that is caught, as kDataLoss.
//
// Streams that hold outputs back (docs/conventions.md §9): with a derived item in `to`
// (DerivesItems) each response carries the outputs of the samples before, with their
// timestamps and one derived status each, so the outputs lag the samples; with
// resample_method MEAN a window is answered once a later sample arrives. Such a stream sends
// one more response after CloseSend, end_of_stream set, with the sequence of the last request,
// sample_count 0 and the outputs still held; Read gives it like any other. A derived stream
// without resampling owes one output per sample sent: one that ends OK owing any is kDataLoss.
//
// Threads: one thread may Send / CloseSend while another Reads (gRPC's rule for a sync
// bidirectional stream); the record of unanswered requests is shared under a lock. The stream
// must outlive both threads' calls. Destroying a stream that has not ended cancels it.
#ifndef ORIENT_CLIENT_CPP_CONVERT_STREAM_H_
#define ORIENT_CLIENT_CPP_CONVERT_STREAM_H_

#include <grpcpp/client_context.h>
#include <grpcpp/support/sync_stream.h>

#include <cstdint>
#include <deque>
#include <memory>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "orient/v1/orient_service.grpc.pb.h"

namespace orient::client {

// True if `info`'s `to` spec (the server's canonical text) has a derived item
// ("angvel:body:derived"): its outputs come one sample behind (docs/conventions.md §9).
bool DerivesItems(const v1::ConversionInfo& info);

class ConvertStream {
 public:
  // Opens the call on `stub` with `context` (its deadline already set). Prefer
  // OrientClient::OpenStream.
  static std::unique_ptr<ConvertStream> Open(std::shared_ptr<v1::OrientService::Stub> stub,
                                             std::unique_ptr<grpc::ClientContext> context);
  ~ConvertStream();

  ConvertStream(const ConvertStream&) = delete;
  ConvertStream& operator=(const ConvertStream&) = delete;

  // Sets `request`'s sequence to the next number (1, 2, 3, …), records what its response must
  // hold, and sends it. Blocks while gRPC's flow control holds the message back. Returns the
  // sequence. Errors: kFailedPrecondition after CloseSend; kUnavailable when the stream is
  // already broken (Read then returns the reason).
  absl::StatusOr<uint64_t> Send(v1::ConvertStreamRequest request);

  // Half-closes the stream: the server answers what it has and ends it. Idempotent. Call it
  // from the thread that Sends.
  void CloseSend();

  // Reads the next response into `response`, checked as above. Returns true with a
  // response, false once the stream has ended OK with every request answered. Errors: the
  // stream's status (the server's kInvalidArgument for a bad spec or batch, kUnavailable,
  // kDeadlineExceeded, kCancelled); kDataLoss for a response missing, out of order or of the
  // wrong size, and for a stream that ended OK with requests unanswered (the message names
  // the first unanswered sequence and how many samples were lost); kInternal for a response
  // that breaks the protocol otherwise (no ConversionInfo after a spec change). After an
  // error or false, the stream has ended and Read returns the same again.
  absl::StatusOr<bool> Read(v1::ConvertStreamResponse* response);

  // Cancels the call: a blocked Send or Read returns, and Read reports kCancelled.
  void Cancel();

  // How many requests were sent, and how many of them answered so far.
  uint64_t sent() const;
  uint64_t answered() const;

 private:
  // What one request's response must hold.
  struct Pending {
    uint64_t sequence;
    uint64_t values;  // the values sent (N·k): N is checked once k is known
    int timestamps;   // the timestamps sent
    bool sets_spec;   // the request set or changed `from` or `to`
    bool resampling;  // the stream resamples: outputs are grid points, not one per sample
  };

  ConvertStream(std::shared_ptr<v1::OrientService::Stub> stub,
                std::unique_ptr<grpc::ClientContext> context);

  // Checks `response` against the oldest pending request, which it then removes.
  absl::Status Check(const v1::ConvertStreamResponse& response);
  // Checks the end-of-stream response: after every request was answered, in a stream that
  // holds outputs back.
  absl::Status CheckEnd(const v1::ConvertStreamResponse& response);
  // Checks a result's outputs: `outputs` of them, each with its values, a derived status in a
  // derived stream and a gimbal flag if any; and `timestamps` timestamps.
  absl::Status CheckOutputs(const v1::BatchResult& result, uint64_t sequence, uint64_t outputs,
                            uint64_t timestamps) const;
  // Ends the call and records `status` as the stream's final answer.
  absl::Status End(absl::Status status);

  std::shared_ptr<v1::OrientService::Stub> stub_;
  std::unique_ptr<grpc::ClientContext> context_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::ConvertStreamRequest, v1::ConvertStreamResponse>>
      call_;

  mutable absl::Mutex mu_;
  std::deque<Pending> pending_ ABSL_GUARDED_BY(mu_);
  uint64_t next_sequence_ ABSL_GUARDED_BY(mu_) = 1;
  uint64_t answered_ ABSL_GUARDED_BY(mu_) = 0;
  bool send_closed_ ABSL_GUARDED_BY(mu_) = false;
  bool resampling_ ABSL_GUARDED_BY(mu_) = false;  // the first request's options.resample_hz > 0
  bool mean_ ABSL_GUARDED_BY(mu_) = false;        // its options.resample_method is MEAN

  // Reader-side state (the Read thread only).
  uint32_t input_width_ = 0;    // k of the conversion in force; 0 before the first
  uint32_t output_width_ = 0;   // m
  bool derives_ = false;        // the conversion in force has a derived item
  uint64_t owed_ = 0;           // derived, not resampling: samples sent whose output is to come
  bool end_of_stream_ = false;  // the end-of-stream response was read
  bool ended_ = false;
  absl::Status final_status_;
};

}  // namespace orient::client

#endif  // ORIENT_CLIENT_CPP_CONVERT_STREAM_H_

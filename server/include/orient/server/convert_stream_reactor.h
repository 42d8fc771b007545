// ConvertStreamReactor: one ConvertStream call, on gRPC's callback API.
//
//   // in OrientService::ConvertStream:
//   return new ConvertStreamReactor(context, options_, {&workers_, &streams_, &metrics_, &cache_});
//
// The pipeline of one stream, one stage at a time per request:
//
//   read request ──► convert (a WorkQueue thread, or inline if small) ──► queue the response ──►
//   write
//
// Ordering: at most one read is outstanding and a read is only started when the previous
// request's conversion is done, so requests are converted one at a time in arrival order; their
// responses enter a FIFO in that order and at most one write is outstanding, taken from its
// front. So responses leave in request order, exactly one per request.
//
// Flow: kSlots response buffers are reused for the life of the stream (their repeated fields
// keep their capacity). A new read starts only while a buffer is free, so a client that reads
// slowly holds the server to kSlots − 1 batches ahead of it (and gRPC's flow control holds the
// client), never to unbounded memory.
//
// This class is flow control only: what a request means and what its response says is the
// StreamSession's (stream_session.h), which the reactor feeds one request at a time.
//
// Ownership: gRPC creates the reactor through OrientService::ConvertStream and never deletes
// it; OnDone, called once after every other reaction, deletes it. The object owns its request
// buffer, the response slots and the StreamSession (the stream's converter, continuity,
// timestamp order, resampling grid and summary — state of this stream alone, never shared).
// It is registered with the StreamRegistry from construction until OnDone, which is what lets
// shutdown reach it.
//
// Threads: reactions (OnReadDone, OnWriteDone, OnCancel) run on gRPC threads, possibly
// concurrently; Process runs on a WorkQueue thread, or inside OnReadDone for a batch of at
// most options.inline_samples; Stop runs on the thread shutting down. All
// state shared between them is under mu_. Stream operations (StartRead, StartWrite) are started
// under mu_ (gRPC never runs a reaction inline in the caller, so this cannot deadlock); Finish
// is called after mu_ is released, as the last thing the calling thread does with the object.
// No callback ever blocks: a conversion in a reaction is a small batch's few µs, larger ones
// run on the WorkQueue, and mu_ only guards bookkeeping.
//
// How the stream ends (the status clients see):
//  - the client half-closes: every response is written, then OK;
//  - a request has a bad spec or a malformed batch: the responses before it are written, then
//    INVALID_ARGUMENT with a message naming the request's sequence and the word or counts;
//  - Stop (shutdown grace over): no new read; what was read is answered, then `code`;
//  - more than options.max_streams open: refused at once with RESOURCE_EXHAUSTED;
//  - no progress for options.stream_idle_timeout (EndIfIdle): as Stop, with DEADLINE_EXCEEDED;
//    a stream stuck writing to a client that does not read is cancelled instead;
//  - the client cancels or a write fails: pending responses are dropped, the call is finished.
#ifndef ORIENT_SERVER_CONVERT_STREAM_REACTOR_H_
#define ORIENT_SERVER_CONVERT_STREAM_REACTOR_H_

#include <grpcpp/grpcpp.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "orient/server/converter_cache.h"
#include "orient/server/metrics.h"
#include "orient/server/service_options.h"
#include "orient/server/stream_registry.h"
#include "orient/server/stream_session.h"
#include "orient/server/work_queue.h"
#include "orient/v1/convert.pb.h"

namespace orient::server {

class ConvertStreamReactor final
    : public grpc::ServerBidiReactor<v1::ConvertStreamRequest, v1::ConvertStreamResponse>,
      public RegisteredCall {
 public:
  // What the reactor shares with the service, which owns all of it and must outlive the call.
  struct Shared {
    WorkQueue* workers;
    StreamRegistry* registry;
    Metrics* metrics;
    ConverterCache* cache;
  };

  // Registers with the registry and starts the first read.
  ConvertStreamReactor(grpc::CallbackServerContext* context, const ServiceOptions& options,
                       Shared shared);

  // Stops the stream: no further read; the request being converted, if any, and every queued
  // response are still written; then the call finishes with `code` and `message`. Safe from
  // any thread, any number of times; a stream already ending keeps its first status.
  void Stop(absl::StatusCode code, absl::string_view message) override;

  // Ends the stream, as Stop with DEADLINE_EXCEEDED, if nothing was read or written since
  // `now - timeout` and no conversion is running; a stream blocked writing to a client that
  // does not read is cancelled. Returns true if it ended the stream. Safe from any thread.
  bool EndIfIdle(absl::Time now, absl::Duration timeout) override;

  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;

 private:
  // Response buffers: one being written, up to kSlots − 1 converted ahead of it.
  static constexpr int kSlots = 3;
  using Request = v1::ConvertStreamRequest;
  using Response = v1::ConvertStreamResponse;

  // Runs on a WorkQueue thread (or inline for a small batch): answers request_ into current_
  // through the session, then queues it.
  void Process();
  // Starts the next read and write that the state allows, and returns the status to Finish
  // with (after mu_ is released) when the stream is over.
  std::optional<grpc::Status> ContinueLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void EndLocked(grpc::Status status) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  // Fixed at construction.
  grpc::CallbackServerContext* const context_;  // valid until OnDone
  const ServiceOptions& options_;               // the service's
  const Shared shared_;
  const int64_t id_;
  const std::string peer_;
  const absl::Time start_;
  bool admitted_ = false;  // registered (under the --max_streams limit); set in the constructor

  // The read-and-convert path. A read and a conversion never overlap (see the top of the
  // file), and each hands over to the next through mu_, so these need no lock of their own.
  Request request_;
  Response* current_ = nullptr;  // the slot Process fills
  absl::Time read_at_;           // when request_ was read, for the per-message latency
  StreamSession session_;

  absl::Mutex mu_;
  std::array<Response, kSlots> slots_;
  std::vector<Response*> free_ ABSL_GUARDED_BY(mu_);  // slots not in use
  // Converted responses in request order: a ring of ready_count_ from ready_head_. The front
  // one is being written when writing_.
  std::array<Response*, kSlots> ready_ ABSL_GUARDED_BY(mu_) = {};
  int ready_head_ ABSL_GUARDED_BY(mu_) = 0;
  int ready_count_ ABSL_GUARDED_BY(mu_) = 0;
  bool reading_ ABSL_GUARDED_BY(mu_) = false;        // a StartRead is outstanding
  bool converting_ ABSL_GUARDED_BY(mu_) = false;     // Process is queued or running
  bool writing_ ABSL_GUARDED_BY(mu_) = false;        // a StartWrite is outstanding
  bool read_closed_ ABSL_GUARDED_BY(mu_) = false;    // the client half-closed (or the read failed)
  bool flush_pending_ ABSL_GUARDED_BY(mu_) = false;  // an end-of-stream response is owed
  bool write_failed_ ABSL_GUARDED_BY(mu_) = false;
  bool cancelled_ ABSL_GUARDED_BY(mu_) = false;
  bool stopped_ ABSL_GUARDED_BY(mu_) = false;
  bool finish_called_ ABSL_GUARDED_BY(mu_) = false;
  std::optional<grpc::Status> end_ ABSL_GUARDED_BY(mu_);  // the status, once decided
  int64_t responses_ ABSL_GUARDED_BY(mu_) = 0;            // written
  absl::Time last_progress_ ABSL_GUARDED_BY(mu_);         // last read or write done
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_CONVERT_STREAM_REACTOR_H_

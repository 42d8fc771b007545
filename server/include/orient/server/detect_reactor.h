// DetectReactor: one Detect call, on gRPC's callback API.
//
//   // in OrientService::Detect:
//   return new DetectReactor(context, response, options_, {&workers_, &streams_, &metrics_});
//
// The call: read request ──► DetectSession::Add (in the reaction: a copy) ──► read the next …
// the client half-closes ──► DetectSession::Answer on a WorkQueue thread (every reading of
// the whole log: up to a second or so for a long one, never on a gRPC thread) ──► Finish.
//
// Ownership and threads as ConvertStreamReactor (convert_stream_reactor.h): gRPC creates it
// through OrientService::Detect, OnDone deletes it; it is registered with the StreamRegistry
// (so counted by --max_streams, stopped at shutdown, ended when idle) from construction to
// OnDone. At most one read is outstanding, and reading and answering never overlap, so the
// session needs no lock; mu_ guards the flags the other threads (Stop, the idle sweep,
// OnCancel) look at. Finish is called once, after mu_ is released.
//
// How the call ends: the answer with OK; INVALID_ARGUMENT or RESOURCE_EXHAUSTED for a bad
// request (at once, without reading further); Stop: at once with its code, unless the answer
// is being computed, which is then still sent; idle for options.stream_idle_timeout:
// DEADLINE_EXCEEDED; more than options.max_streams calls open: RESOURCE_EXHAUSTED at once.
#ifndef ORIENT_SERVER_DETECT_REACTOR_H_
#define ORIENT_SERVER_DETECT_REACTOR_H_

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <optional>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "orient/server/detect_session.h"
#include "orient/server/metrics.h"
#include "orient/server/service_options.h"
#include "orient/server/stream_registry.h"
#include "orient/server/work_queue.h"
#include "orient/v1/detect.pb.h"

namespace orient::server {

class DetectReactor final : public grpc::ServerReadReactor<v1::DetectRequest>,
                            public RegisteredCall {
 public:
  // What the reactor shares with the service, which owns all of it and must outlive the call.
  struct Shared {
    WorkQueue* workers;
    StreamRegistry* registry;
    Metrics* metrics;
  };

  DetectReactor(grpc::CallbackServerContext* context, v1::DetectResponse* response,
                const ServiceOptions& options, Shared shared);

  void Stop(absl::StatusCode code, absl::string_view message) override;
  bool EndIfIdle(absl::Time now, absl::Duration timeout) override;

  void OnReadDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;

 private:
  // On a WorkQueue thread: the answer, then Finish.
  void Answer();
  // Marks the call finished with `status`; returns it for Finish (after mu_ is released), or
  // nothing if the call was finished already.
  std::optional<grpc::Status> EndLocked(grpc::Status status) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  v1::DetectResponse* const response_;  // gRPC's, valid until OnDone
  const Shared shared_;
  const int64_t id_;
  const std::string peer_;
  const absl::Time start_;
  bool admitted_ = false;

  // Read, add, answer: one at a time (see the top of the file).
  v1::DetectRequest request_;
  DetectSession session_;
  absl::Time closed_at_;  // when the client half-closed

  absl::Mutex mu_;
  bool answering_ ABSL_GUARDED_BY(mu_) = false;
  bool finished_ ABSL_GUARDED_BY(mu_) = false;  // Finish called, or about to be
  absl::StatusCode code_ ABSL_GUARDED_BY(mu_) = absl::StatusCode::kOk;
  std::string message_ ABSL_GUARDED_BY(mu_);
  absl::Time last_progress_ ABSL_GUARDED_BY(mu_);
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_DETECT_REACTOR_H_

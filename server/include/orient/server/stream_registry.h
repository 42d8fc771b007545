// StreamRegistry: the open long calls (ConvertStream and Detect reactors), so that shutdown and
// the idle sweep can reach them, and --max_streams can count them.
//
//   registry.TryAdd(reactor, limit); // in the reactor's constructor; false past the limit
//   registry.Remove(reactor);        // in its OnDone, just before `delete this`
//   registry.WaitUntilEmpty(deadline) || registry.StopAll(status);   // at shutdown
//
// Lifetime: a reactor stays registered, so alive, from its constructor until its OnDone takes
// the registry lock to remove itself; StopAll calls into reactors under that lock, so a reactor
// cannot be deleted while it is being stopped. Lock order: registry, then a reactor's own lock.
#ifndef ORIENT_SERVER_STREAM_REGISTRY_H_
#define ORIENT_SERVER_STREAM_REGISTRY_H_

#include <cstdint>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"

namespace orient::server {

// A call the registry can stop. Both methods are safe from any thread, under the registry lock.
class RegisteredCall {
 public:
  // No further read; what was read is answered; then the call finishes with `code`.
  virtual void Stop(absl::StatusCode code, absl::string_view message) = 0;
  // Ends the call, as Stop with DEADLINE_EXCEEDED, if it made no progress since now − timeout;
  // returns whether it did.
  virtual bool EndIfIdle(absl::Time now, absl::Duration timeout) = 0;

 protected:
  ~RegisteredCall() = default;
};

class StreamRegistry {
 public:
  // Registers `reactor` unless `limit` (> 0) calls are open already; returns whether it did.
  bool TryAdd(RegisteredCall* reactor, int limit);
  void Add(RegisteredCall* reactor) { TryAdd(reactor, 0); }
  void Remove(RegisteredCall* reactor);

  // Returns a new stream id (1, 2, …) for the logs.
  int64_t NextId();

  // Waits until no stream is open or `deadline` passes; returns true if none is open.
  bool WaitUntilEmpty(absl::Time deadline);

  // Asks every open stream to stop reading, answer what it has read, and finish with `status`
  // (RegisteredCall::Stop). Returns how many were asked. Does not wait.
  int StopAll(absl::StatusCode code, absl::string_view message);

  // Ends every stream that has made no progress since `now - timeout`
  // (RegisteredCall::EndIfIdle). Returns how many.
  int EndIdle(absl::Time now, absl::Duration timeout);

  int size();

 private:
  absl::Mutex mu_;
  absl::flat_hash_set<RegisteredCall*> open_ ABSL_GUARDED_BY(mu_);
  int64_t next_id_ ABSL_GUARDED_BY(mu_) = 0;
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_STREAM_REGISTRY_H_

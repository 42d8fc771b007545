#include "orient/server/stream_registry.h"

namespace orient::server {

bool StreamRegistry::TryAdd(RegisteredCall* reactor, int limit) {
  absl::MutexLock lock(&mu_);
  if (limit > 0 && static_cast<int>(open_.size()) >= limit) return false;
  open_.insert(reactor);
  return true;
}

void StreamRegistry::Remove(RegisteredCall* reactor) {
  absl::MutexLock lock(&mu_);
  open_.erase(reactor);
}

int64_t StreamRegistry::NextId() {
  absl::MutexLock lock(&mu_);
  return ++next_id_;
}

bool StreamRegistry::WaitUntilEmpty(absl::Time deadline) {
  absl::MutexLock lock(&mu_);
  mu_.AwaitWithDeadline(
      absl::Condition(
          +[](absl::flat_hash_set<RegisteredCall*>* open) { return open->empty(); }, &open_),
      deadline);
  return open_.empty();
}

int StreamRegistry::StopAll(absl::StatusCode code, absl::string_view message) {
  absl::MutexLock lock(&mu_);
  for (RegisteredCall* reactor : open_) reactor->Stop(code, message);
  return static_cast<int>(open_.size());
}

int StreamRegistry::EndIdle(absl::Time now, absl::Duration timeout) {
  absl::MutexLock lock(&mu_);
  int ended = 0;
  for (RegisteredCall* reactor : open_) ended += reactor->EndIfIdle(now, timeout) ? 1 : 0;
  return ended;
}

int StreamRegistry::size() {
  absl::MutexLock lock(&mu_);
  return static_cast<int>(open_.size());
}

}  // namespace orient::server

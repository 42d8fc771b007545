#include "server/stream_registry.h"

#include "server/convert_stream_reactor.h"

namespace orient::server {

void StreamRegistry::Add(ConvertStreamReactor* reactor) {
  absl::MutexLock lock(&mu_);
  open_.insert(reactor);
}

void StreamRegistry::Remove(ConvertStreamReactor* reactor) {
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
          +[](absl::flat_hash_set<ConvertStreamReactor*>* open) { return open->empty(); },
          &open_),
      deadline);
  return open_.empty();
}

int StreamRegistry::StopAll(absl::StatusCode code, absl::string_view message) {
  absl::MutexLock lock(&mu_);
  for (ConvertStreamReactor* reactor : open_) reactor->Stop(code, message);
  return static_cast<int>(open_.size());
}

int StreamRegistry::size() {
  absl::MutexLock lock(&mu_);
  return static_cast<int>(open_.size());
}

}  // namespace orient::server

// WorkQueue: a fixed pool of threads that runs the conversions (the --worker_threads flag).
//
//   WorkQueue workers(4);
//   workers.Post([this] { Process(); });   // returns at once; runs on a pool thread
//
// gRPC's callback threads only move bytes: each handler or reactor posts the CPU work of a
// batch here and returns, so that no gRPC callback ever runs a long conversion. Tasks run in
// the order posted, each exactly once; the destructor runs what is still queued, then joins.
#ifndef ORIENT_SERVER_WORK_QUEUE_H_
#define ORIENT_SERVER_WORK_QUEUE_H_

#include <deque>
#include <functional>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"

namespace orient::server {

class WorkQueue {
 public:
  // Starts `threads` threads (at least 1).
  explicit WorkQueue(int threads);
  ~WorkQueue();

  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  // Queues `task`. Never blocks for long (only on the queue's own lock). A task that
  // captures at most two pointers is stored without allocation (std::function's small buffer).
  void Post(std::function<void()> task);

  int size() const { return static_cast<int>(threads_.size()); }

 private:
  void Loop();

  absl::Mutex mu_;
  std::deque<std::function<void()>> tasks_ ABSL_GUARDED_BY(mu_);
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::vector<std::thread> threads_;
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_WORK_QUEUE_H_

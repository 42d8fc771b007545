// HealthService: grpc.health.v1.Health (Check and Watch) from the protobuf-generated stubs of
// Orient::proto, so that reflection describes it like every other service orientd lists.
// (gRPC's built-in health service is written in upb and has no protobuf descriptor.)
//
//   HealthService health({"", "orient.v1.OrientService"});  // each NOT_SERVING until set
//   builder.RegisterService(&health);
//   health.SetAllServing(true);     // once serving
//   health.SetAllServing(false);    // SIGTERM: watchers hear NOT_SERVING at once
//   health.Shutdown();              // before Server::Shutdown: ends every Watch
//
// Check answers a known service's status, NOT_FOUND for another. Watch sends the status at
// once and again on every change; for an unknown service it sends SERVICE_UNKNOWN and stays
// open, as the protocol asks. After Shutdown every service is NOT_SERVING for good and each
// Watch, open or new, ends with UNAVAILABLE once it has said so: a Watch never holds up the
// server's shutdown. The service must outlive the grpc::Server it is registered with.
#ifndef ORIENT_SERVER_HEALTH_SERVICE_H_
#define ORIENT_SERVER_HEALTH_SERVICE_H_

#include <grpcpp/grpcpp.h>

#include <initializer_list>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/synchronization/mutex.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace orient::server {

class HealthService final : public grpc::health::v1::Health::CallbackService {
 public:
  using ServingStatus = grpc::health::v1::HealthCheckResponse::ServingStatus;

  // `services`: the names Check and Watch know ("" is the server as a whole), NOT_SERVING.
  explicit HealthService(std::initializer_list<std::string> services);
  ~HealthService() override;

  // Sets every known service SERVING or NOT_SERVING (ignored after Shutdown).
  void SetAllServing(bool serving);
  // Every service NOT_SERVING from now on; every Watch ends (UNAVAILABLE) after saying so.
  void Shutdown();

  grpc::ServerUnaryReactor* Check(grpc::CallbackServerContext* context,
                                  const grpc::health::v1::HealthCheckRequest* request,
                                  grpc::health::v1::HealthCheckResponse* response) override;
  grpc::ServerWriteReactor<grpc::health::v1::HealthCheckResponse>* Watch(
      grpc::CallbackServerContext* context,
      const grpc::health::v1::HealthCheckRequest* request) override;

 private:
  class WatchReactor;

  // The status of `service` under mu_: SERVICE_UNKNOWN when it is not known.
  ServingStatus StatusLocked(const std::string& service) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Called by a reactor in its OnDone, before it deletes itself.
  void Forget(WatchReactor* reactor);

  absl::Mutex mu_;
  absl::flat_hash_map<std::string, ServingStatus> statuses_ ABSL_GUARDED_BY(mu_);
  absl::flat_hash_set<WatchReactor*> watchers_ ABSL_GUARDED_BY(mu_);
  bool shut_down_ ABSL_GUARDED_BY(mu_) = false;
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_HEALTH_SERVICE_H_

// Metrics: orientd's Prometheus metrics, and MetricsServer, which serves them over HTTP.
//
//   Metrics metrics;                                   // owned by OrientService
//   metrics.RecordBatch(Rpc::kConvert, report.counts);   // the core's ConversionSummary
//   metrics.RecordRpcEnd(Rpc::kConvert, absl::StatusCode::kOk, latency);
//   absl::StatusOr<std::unique_ptr<MetricsServer>> http =
//       MetricsServer::Start("127.0.0.1:9464", metrics);   // GET /metrics
//
// The service calls these at the end of a call or of a batch, never per sample: every metric
// is one of prometheus-cpp's counters, gauges or histograms (atomics, or one short lock per
// histogram observation), looked up once at construction. The names, types and labels are
// listed in docs/deploy.md. Metrics knows nothing of protobuf or specs: callers hand it the
// core's counts.
#ifndef ORIENT_SERVER_METRICS_H_
#define ORIENT_SERVER_METRICS_H_

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "absl/types/span.h"
#include "orient/core/output.h"

namespace prometheus {
class Counter;
class Exposer;
class Gauge;
class Histogram;
class Registry;
template <typename T>
class Family;
}  // namespace prometheus

namespace orient::server {

// The RPCs of orient.v1.OrientService, as the `method` label spells them.
enum class Rpc { kConvert = 0, kConvertStream, kDescribe, kDetect };
inline constexpr int kRpcCount = 4;
absl::string_view RpcName(Rpc rpc);

class Metrics {
 public:
  Metrics();
  ~Metrics();
  Metrics(const Metrics&) = delete;
  Metrics& operator=(const Metrics&) = delete;

  // One accepted batch (a Convert request, or one request of a stream): its input samples
  // and its rejected samples by kind, from the core's counts of that batch.
  void RecordBatch(Rpc rpc, const ConversionSummary& batch);

  // One message of a ConvertStream: from its read to its response being ready to send.
  void RecordStreamMessage(absl::Duration latency);

  // A call ended with `code`. `latency`: the whole call for unary RPCs (for ConvertStream,
  // whose life is the client's, pass absl::ZeroDuration(): it is not observed).
  void RecordRpcEnd(Rpc rpc, absl::StatusCode code, absl::Duration latency);

  // A Detect call answered, over this many samples of each kind.
  void RecordDetect(int64_t orientation_samples, int64_t imu_samples);

  void StreamOpened();
  void StreamClosed();

  // What MetricsServer serves.
  std::shared_ptr<prometheus::Registry> registry() const { return registry_; }

 private:
  prometheus::Counter& RpcCounter(Rpc rpc, absl::StatusCode code);

  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* rpcs_;
  std::array<prometheus::Counter*, kRpcCount> rpcs_ok_;  // the common case, looked up once
  std::array<prometheus::Counter*, kRpcCount> samples_;
  std::array<prometheus::Counter*, kSampleErrorKinds> sample_errors_;  // [0] unused
  prometheus::Counter* derived_one_sided_ = nullptr;
  prometheus::Counter* derived_unavailable_ = nullptr;
  std::array<prometheus::Histogram*, kRpcCount> batch_samples_;
  std::array<prometheus::Histogram*, kRpcCount> rpc_duration_;  // [kConvertStream] unused
  // Detect calls' samples, the orientation's and the IMU's.
  prometheus::Counter* detect_orientation_samples_ = nullptr;
  prometheus::Counter* detect_imu_samples_ = nullptr;
  prometheus::Histogram* stream_message_duration_;
  prometheus::Gauge* active_streams_;
};

// An HTTP server for Prometheus to scrape: GET /metrics, in the text exposition format.
class MetricsServer {
 public:
  // Listens on `listen`, "HOST:PORT" with a numeric IPv4 host ("127.0.0.1:9464",
  // "0.0.0.0:9464"); port 0 picks a free one (see port()). Errors: kInvalidArgument for a
  // malformed address, kUnavailable when it cannot be bound.
  static absl::StatusOr<std::unique_ptr<MetricsServer>> Start(absl::string_view listen,
                                                              const Metrics& metrics);
  ~MetricsServer();

  // The port bound, and "HOST:PORT" with it.
  int port() const { return port_; }
  const std::string& address() const { return address_; }

 private:
  MetricsServer(std::unique_ptr<prometheus::Exposer> exposer, int port, std::string address);

  std::unique_ptr<prometheus::Exposer> exposer_;
  int port_;
  std::string address_;
};

}  // namespace orient::server

#endif  // ORIENT_SERVER_METRICS_H_

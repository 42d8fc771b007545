#include "orient/server/metrics.h"

#include <arpa/inet.h>
#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <algorithm>
#include <exception>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace orient::server {
namespace {

constexpr Rpc kRpcs[kRpcCount] = {Rpc::kConvert, Rpc::kConvertStream, Rpc::kDescribe, Rpc::kDetect};

// Seconds, from 50 µs (a small batch on an idle server) to 10 s (a full batch queued behind
// others on a busy one).
const prometheus::Histogram::BucketBoundaries& LatencyBuckets() {
  static const auto* const kBuckets = new prometheus::Histogram::BucketBoundaries{
      0.00005, 0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025,
      0.05,    0.1,    0.25,    0.5,    1,     2.5,    5,     10};
  return *kBuckets;
}

// Samples per batch, powers of 4 up to the default --max_batch (65536).
const prometheus::Histogram::BucketBoundaries& BatchBuckets() {
  static const auto* const kBuckets =
      new prometheus::Histogram::BucketBoundaries{1, 4, 16, 64, 256, 1024, 4096, 16384, 65536};
  return *kBuckets;
}

// The canonical gRPC code name, "OK", "INVALID_ARGUMENT", ... (absl and gRPC share the codes).
std::string CodeLabel(absl::StatusCode code) { return absl::StatusCodeToString(code); }

}  // namespace

absl::string_view RpcName(Rpc rpc) {
  switch (rpc) {
    case Rpc::kConvert:
      return "Convert";
    case Rpc::kConvertStream:
      return "ConvertStream";
    case Rpc::kDescribe:
      return "Describe";
    case Rpc::kDetect:
      return "Detect";
  }
  return "unknown";
}

Metrics::Metrics() : registry_(std::make_shared<prometheus::Registry>()) {
  rpcs_ = &prometheus::BuildCounter()
               .Name("orient_rpcs_total")
               .Help("RPCs of orient.v1.OrientService finished, by method and gRPC status code.")
               .Register(*registry_);
  auto& samples = prometheus::BuildCounter()
                      .Name("orient_samples_total")
                      .Help(
                          "Input samples in accepted batches, rejected samples included, by "
                          "method.")
                      .Register(*registry_);
  auto& sample_errors = prometheus::BuildCounter()
                            .Name("orient_sample_errors_total")
                            .Help("Samples rejected (the call goes on), by kind.")
                            .Register(*registry_);
  auto& derived = prometheus::BuildCounter()
                      .Name("orient_derived_outputs_total")
                      .Help(
                          "Stream outputs whose derived items (docs/conventions.md §9) are "
                          "one-sided or could not be computed, by estimate.")
                      .Register(*registry_);
  derived_one_sided_ = &derived.Add({{"estimate", "one_sided"}});
  derived_unavailable_ = &derived.Add({{"estimate", "unavailable"}});
  auto& detect = prometheus::BuildCounter()
                     .Name("orient_detect_samples_total")
                     .Help("Samples of answered Detect calls, by kind (orientation, imu).")
                     .Register(*registry_);
  detect_orientation_samples_ = &detect.Add({{"kind", "orientation"}});
  detect_imu_samples_ = &detect.Add({{"kind", "imu"}});
  auto& batch_samples = prometheus::BuildHistogram()
                            .Name("orient_batch_samples")
                            .Help("Samples per accepted batch, by method.")
                            .Register(*registry_);
  auto& rpc_duration = prometheus::BuildHistogram()
                           .Name("orient_rpc_duration_seconds")
                           .Help(
                               "Unary RPC latency in the server, from the call's arrival to "
                               "its status, and Detect's from the client's half-close, by "
                               "method.")
                           .Register(*registry_);
  auto& message_duration = prometheus::BuildHistogram()
                               .Name("orient_stream_message_duration_seconds")
                               .Help(
                                   "ConvertStream latency per request message in the server, "
                                   "from its read to its response being ready to send.")
                               .Register(*registry_);
  auto& active = prometheus::BuildGauge()
                     .Name("orient_active_streams")
                     .Help("ConvertStream calls open now.")
                     .Register(*registry_);

  for (Rpc rpc : kRpcs) {
    const int i = static_cast<int>(rpc);
    const std::string method(RpcName(rpc));
    rpcs_ok_[i] = &rpcs_->Add({{"method", method}, {"code", CodeLabel(absl::StatusCode::kOk)}});
    const bool converts = rpc == Rpc::kConvert || rpc == Rpc::kConvertStream;
    samples_[i] = converts ? &samples.Add({{"method", method}}) : nullptr;
    batch_samples_[i] =
        converts ? &batch_samples.Add({{"method", method}}, BatchBuckets()) : nullptr;
    rpc_duration_[i] = rpc == Rpc::kConvertStream
                           ? nullptr
                           : &rpc_duration.Add({{"method", method}}, LatencyBuckets());
  }
  sample_errors_[0] = nullptr;
  for (int kind = 1; kind < kSampleErrorKinds; ++kind) {
    sample_errors_[kind] = &sample_errors.Add(
        {{"kind", std::string(SampleErrorName(static_cast<SampleError>(kind)))}});
  }
  stream_message_duration_ = &message_duration.Add({}, LatencyBuckets());
  active_streams_ = &active.Add({});
}

Metrics::~Metrics() = default;

void Metrics::RecordBatch(Rpc rpc, const ConversionSummary& batch) {
  const int i = static_cast<int>(rpc);
  if (samples_[i] == nullptr) return;
  samples_[i]->Increment(static_cast<double>(batch.samples_in));
  batch_samples_[i]->Observe(static_cast<double>(batch.samples_in));
  for (SampleError kind : kSampleErrors) {
    const int64_t n = batch.errors_by_kind[static_cast<int>(kind)];
    if (n > 0) sample_errors_[static_cast<int>(kind)]->Increment(static_cast<double>(n));
  }
  if (batch.derived_one_sided > 0) {
    derived_one_sided_->Increment(static_cast<double>(batch.derived_one_sided));
  }
  if (batch.derived_unavailable > 0) {
    derived_unavailable_->Increment(static_cast<double>(batch.derived_unavailable));
  }
}

void Metrics::RecordStreamMessage(absl::Duration latency) {
  stream_message_duration_->Observe(absl::ToDoubleSeconds(latency));
}

prometheus::Counter& Metrics::RpcCounter(Rpc rpc, absl::StatusCode code) {
  if (code == absl::StatusCode::kOk) return *rpcs_ok_[static_cast<int>(rpc)];
  // Family::Add returns the existing series for labels it already has (under its own lock).
  return rpcs_->Add({{"method", std::string(RpcName(rpc))}, {"code", CodeLabel(code)}});
}

void Metrics::RecordRpcEnd(Rpc rpc, absl::StatusCode code, absl::Duration latency) {
  RpcCounter(rpc, code).Increment();
  prometheus::Histogram* h = rpc_duration_[static_cast<int>(rpc)];
  if (h != nullptr) h->Observe(absl::ToDoubleSeconds(latency));
}

void Metrics::RecordDetect(int64_t orientation_samples, int64_t imu_samples) {
  detect_orientation_samples_->Increment(static_cast<double>(orientation_samples));
  detect_imu_samples_->Increment(static_cast<double>(imu_samples));
}

void Metrics::StreamOpened() { active_streams_->Increment(); }
void Metrics::StreamClosed() { active_streams_->Decrement(); }

MetricsServer::MetricsServer(std::unique_ptr<prometheus::Exposer> exposer, int port,
                             std::string address)
    : exposer_(std::move(exposer)), port_(port), address_(std::move(address)) {}

MetricsServer::~MetricsServer() = default;

absl::StatusOr<std::unique_ptr<MetricsServer>> MetricsServer::Start(absl::string_view listen,
                                                                    const Metrics& metrics) {
  // civetweb takes "IP:PORT" (or a bare port); check here so a typo gets a clear message.
  const size_t colon = listen.rfind(':');
  int port = -1;
  in_addr ip;
  const std::string host(colon == absl::string_view::npos ? "" : listen.substr(0, colon));
  if (colon == absl::string_view::npos || !absl::SimpleAtoi(listen.substr(colon + 1), &port) ||
      port < 0 || port > 65535 || inet_pton(AF_INET, host.c_str(), &ip) != 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("--metrics_listen='", listen,
                     "': expected IPV4:PORT, e.g. 127.0.0.1:9464 or 0.0.0.0:9464 (port 0 picks "
                     "a free port)"));
  }
  std::unique_ptr<prometheus::Exposer> exposer;
  try {
    // Two threads: a scrape is rare and short.
    exposer = std::make_unique<prometheus::Exposer>(std::string(listen), 2);
  } catch (const std::exception& e) {
    // prometheus-cpp reports a failed bind by throwing from civetweb; it stops here.
    return absl::UnavailableError(
        absl::StrCat("--metrics_listen=", listen, ": cannot listen (", e.what(), ")"));
  }
  exposer->RegisterCollectable(metrics.registry());
  const std::vector<int> ports = exposer->GetListeningPorts();
  if (ports.empty()) {
    return absl::UnavailableError(absl::StrCat("--metrics_listen=", listen, ": no port bound"));
  }
  return std::unique_ptr<MetricsServer>(
      new MetricsServer(std::move(exposer), ports[0], absl::StrCat(host, ":", ports[0])));
}

}  // namespace orient::server

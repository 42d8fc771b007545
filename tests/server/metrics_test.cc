// Metrics and MetricsServer (orient/server/metrics.h) without a gRPC server: what the service
// records is what the registry exposes, in Prometheus' text format; the HTTP server's address
// rules.
#include "orient/server/metrics.h"

#include <prometheus/registry.h>
#include <prometheus/text_serializer.h>

#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/convert.h"

namespace orient::server {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string Text(const Metrics& metrics) {
  return prometheus::TextSerializer().Serialize(metrics.registry()->Collect());
}

TEST(Metrics, BatchesAddSamplesErrorsByKindAndSizes) {
  Metrics metrics;
  auto batch = [](int64_t samples, bool errors) {
    ConversionSummary b;
    b.samples_in = samples;
    if (errors) {
      b.errors_by_kind[static_cast<int>(SampleError::kNone)] = 99;  // never counted
      b.errors_by_kind[static_cast<int>(SampleError::kNonFinite)] = 2;
      b.errors_by_kind[static_cast<int>(SampleError::kZeroAxis)] = 1;
    }
    return b;
  };
  metrics.RecordBatch(Rpc::kConvert, batch(10, true));
  metrics.RecordBatch(Rpc::kConvert, batch(5, false));
  metrics.RecordBatch(Rpc::kConvertStream, batch(3, true));
  const std::string text = Text(metrics);
  EXPECT_THAT(text, HasSubstr("orient_samples_total{method=\"Convert\"} 15\n"));
  EXPECT_THAT(text, HasSubstr("orient_samples_total{method=\"ConvertStream\"} 3\n"));
  EXPECT_THAT(text, HasSubstr("orient_sample_errors_total{kind=\"non_finite\"} 4\n"));
  EXPECT_THAT(text, HasSubstr("orient_sample_errors_total{kind=\"zero_axis\"} 2\n"));
  EXPECT_THAT(text, HasSubstr("orient_sample_errors_total{kind=\"matrix_reflection\"} 0\n"));
  EXPECT_THAT(text, Not(HasSubstr("kind=\"none\"")));
  EXPECT_THAT(text, HasSubstr("orient_batch_samples_count{method=\"Convert\"} 2\n"));
  EXPECT_THAT(text, HasSubstr("orient_batch_samples_sum{method=\"Convert\"} 15\n"));
  EXPECT_THAT(text, HasSubstr("orient_batch_samples_bucket{method=\"Convert\",le=\"4\"} 0\n"));
  EXPECT_THAT(text, HasSubstr("orient_batch_samples_bucket{method=\"Convert\",le=\"16\"} 2\n"));
  // Describe has no batches: no sample series of its own.
  EXPECT_THAT(text, Not(HasSubstr("orient_samples_total{method=\"Describe\"}")));
}

TEST(Metrics, CallsAreCountedByMethodAndCode) {
  Metrics metrics;
  metrics.RecordRpcEnd(Rpc::kConvert, absl::StatusCode::kOk, absl::Milliseconds(2));
  metrics.RecordRpcEnd(Rpc::kConvert, absl::StatusCode::kInvalidArgument, absl::Milliseconds(1));
  metrics.RecordRpcEnd(Rpc::kConvert, absl::StatusCode::kInvalidArgument, absl::Milliseconds(1));
  metrics.RecordRpcEnd(Rpc::kConvertStream, absl::StatusCode::kUnavailable, absl::ZeroDuration());
  const std::string text = Text(metrics);
  EXPECT_THAT(text, HasSubstr("orient_rpcs_total{code=\"OK\",method=\"Convert\"} 1\n"));
  EXPECT_THAT(text,
              HasSubstr("orient_rpcs_total{code=\"INVALID_ARGUMENT\",method=\"Convert\"} 2\n"));
  EXPECT_THAT(text,
              HasSubstr("orient_rpcs_total{code=\"UNAVAILABLE\",method=\"ConvertStream\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("orient_rpcs_total{code=\"OK\",method=\"Describe\"} 0\n"));
  EXPECT_THAT(text, HasSubstr("orient_rpc_duration_seconds_count{method=\"Convert\"} 3\n"));
  EXPECT_THAT(text, HasSubstr("orient_rpc_duration_seconds_sum{method=\"Convert\"} 0.004\n"));
  // A stream's life is the client's: no call latency for it, only per message.
  EXPECT_THAT(text, Not(HasSubstr("orient_rpc_duration_seconds_count{method=\"ConvertStream\"}")));
}

TEST(Metrics, ActiveStreamsGoUpAndDown) {
  Metrics metrics;
  metrics.StreamOpened();
  metrics.StreamOpened();
  metrics.StreamClosed();
  metrics.RecordStreamMessage(absl::Microseconds(300));
  const std::string text = Text(metrics);
  EXPECT_THAT(text, HasSubstr("orient_active_streams 1\n"));
  EXPECT_THAT(text, HasSubstr("orient_stream_message_duration_seconds_count 1\n"));
  EXPECT_THAT(text, HasSubstr("orient_stream_message_duration_seconds_bucket{le=\"0.0005\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("orient_stream_message_duration_seconds_bucket{le=\"0.00025\"} 0\n"));
}

TEST(MetricsServer, PortZeroPicksAFreePortAndATakenOneIsUnavailable) {
  Metrics metrics;
  absl::StatusOr<std::unique_ptr<MetricsServer>> first =
      MetricsServer::Start("127.0.0.1:0", metrics);
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_GT((*first)->port(), 0);
  EXPECT_EQ((*first)->address(), absl::StrCat("127.0.0.1:", (*first)->port()));
  absl::StatusOr<std::unique_ptr<MetricsServer>> second =
      MetricsServer::Start((*first)->address(), metrics);
  EXPECT_EQ(second.status().code(), absl::StatusCode::kUnavailable) << second.status();
  EXPECT_THAT(second.status().message(), HasSubstr("cannot listen"));
}

TEST(MetricsServer, MalformedAddressesAreInvalidArgument) {
  Metrics metrics;
  for (const char* bad : {"", "9464", "localhost:9464", "127.0.0.1:", "127.0.0.1:70000",
                          "127.0.0.1:x", "[::1]:9464", "1.2.3:9464"}) {
    absl::StatusOr<std::unique_ptr<MetricsServer>> s = MetricsServer::Start(bad, metrics);
    EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_THAT(s.status().message(), HasSubstr("expected IPV4:PORT")) << bad;
  }
}

}  // namespace
}  // namespace orient::server

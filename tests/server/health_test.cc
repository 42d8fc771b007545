// grpc.health.v1 and server reflection on the real orientd. (tests/reflection describes and
// calls every service through reflection, as a tool does.)
#include <signal.h>

#include <memory>

#include "absl/time/clock.h"
#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "tests/server/orientd_process.h"

namespace orient::server_testing {
namespace {

constexpr int kServing = 1;

TEST(Health, ServingOnceReady) {
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server = OrientdProcess::Start();
  ASSERT_TRUE(server.ok()) << server.status();
  std::shared_ptr<grpc::Channel> channel = (*server)->NewChannel();
  absl::StatusOr<int> overall = CheckHealth(channel.get(), "");
  ASSERT_TRUE(overall.ok()) << overall.status();
  EXPECT_EQ(*overall, kServing);
  absl::StatusOr<int> service = CheckHealth(channel.get(), "orient.v1.OrientService");
  ASSERT_TRUE(service.ok()) << service.status();
  EXPECT_EQ(*service, kServing);
  absl::StatusOr<int> unknown = CheckHealth(channel.get(), "no.such.Service");
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kNotFound);
}

using grpc::health::v1::HealthCheckRequest;
using grpc::health::v1::HealthCheckResponse;

// Watch, as clients balancing with round_robin use it: SERVING at once, NOT_SERVING as soon
// as SIGTERM arrives, then the watch ends (UNAVAILABLE) when the server stops accepting calls,
// so that it does not hold the shutdown: orientd exits well before its grace is over.
TEST(Health, WatchSeesTheShutdownAndEndsWithIt) {
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server =
      OrientdProcess::Start({"--shutdown_delay=1s", "--shutdown_grace=20s"});
  ASSERT_TRUE(server.ok()) << server.status();
  auto stub = grpc::health::v1::Health::NewStub((*server)->NewChannel());
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  HealthCheckRequest request;
  request.set_service("orient.v1.OrientService");
  std::unique_ptr<grpc::ClientReader<HealthCheckResponse>> watch = stub->Watch(&context, request);
  HealthCheckResponse response;
  ASSERT_TRUE(watch->Read(&response));
  EXPECT_EQ(response.status(), HealthCheckResponse::SERVING);

  const absl::Time signalled = absl::Now();
  (*server)->Signal(SIGTERM);
  ASSERT_TRUE(watch->Read(&response));
  EXPECT_EQ(response.status(), HealthCheckResponse::NOT_SERVING);
  EXPECT_FALSE(watch->Read(&response));
  grpc::Status status = watch->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
  absl::StatusOr<int> exit_code = (*server)->WaitForExit(absl::Seconds(15));
  ASSERT_TRUE(exit_code.ok()) << exit_code.status();
  EXPECT_EQ(*exit_code, 0);
  EXPECT_LT(absl::Now() - signalled, absl::Seconds(15)) << "a Watch held the shutdown";
}

TEST(Health, WatchOfAnUnknownServiceSaysSoAndStaysOpen) {
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server = OrientdProcess::Start();
  ASSERT_TRUE(server.ok()) << server.status();
  auto stub = grpc::health::v1::Health::NewStub((*server)->NewChannel());
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(1500));
  HealthCheckRequest request;
  request.set_service("no.such.Service");
  std::unique_ptr<grpc::ClientReader<HealthCheckResponse>> watch = stub->Watch(&context, request);
  HealthCheckResponse response;
  ASSERT_TRUE(watch->Read(&response));
  EXPECT_EQ(response.status(), HealthCheckResponse::SERVICE_UNKNOWN);
  EXPECT_FALSE(watch->Read(&response));
  EXPECT_EQ(watch->Finish().error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
}

TEST(Reflection, ListsTheService) {
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server = OrientdProcess::Start();
  ASSERT_TRUE(server.ok()) << server.status();
  std::shared_ptr<grpc::Channel> channel = (*server)->NewChannel();
  absl::StatusOr<std::vector<std::string>> services = ListServicesByReflection(channel.get());
  ASSERT_TRUE(services.ok()) << services.status();
  EXPECT_THAT(*services, ::testing::Contains("orient.v1.OrientService"));
  EXPECT_THAT(*services, ::testing::Contains("grpc.health.v1.Health"));
}

TEST(Startup, PrintsWhereItListensAndStopsCleanly) {
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server = OrientdProcess::Start();
  ASSERT_TRUE(server.ok()) << server.status();
  EXPECT_THAT((*server)->address(), ::testing::StartsWith("127.0.0.1:"));
  absl::StatusOr<int> exit_code = (*server)->Stop();
  ASSERT_TRUE(exit_code.ok()) << exit_code.status();
  EXPECT_EQ(*exit_code, 0);
}

}  // namespace
}  // namespace orient::server_testing

// grpc.health.v1 and server reflection on the real orientd.
#include <memory>

#include "gmock/gmock.h"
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

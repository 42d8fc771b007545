// TLS and mutual TLS on the real orientd (loopback, certificates made at test time): the fault
// matrix's "a plaintext client against a TLS server" and "a wrong client certificate", each
// followed by a check that the server still serves.
#include <memory>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/security/test_certs.h"
#include "tests/server/orientd_process.h"
#include "tests/server/test_util.h"

namespace orient::security_testing {
namespace {

using server_testing::OrientdProcess;
using ::testing::HasSubstr;

// A handshake that fails ends the call at once (no wait_for_ready); the deadline only bounds
// a hang.
constexpr absl::Duration kCallTimeout = absl::Seconds(15);
constexpr uint64_t kSeed = 20261213;

// One Convert of seeded random quaternions on `channel`; OK only if the values match the core.
grpc::Status ConvertOnce(const std::shared_ptr<grpc::Channel>& channel) {
  auto stub = v1::OrientService::NewStub(channel);
  const std::vector<double> values = server_testing::RandomQuaternions(16, kSeed);
  v1::ConvertRequest request;
  *request.mutable_from() = server_testing::TextSpec("quat@ned");
  *request.mutable_to() = server_testing::TextSpec("ypr:deg@ros");
  request.mutable_batch()->mutable_values()->Assign(values.begin(), values.end());
  grpc::ClientContext context;
  server_testing::SetDeadline(&context, kCallTimeout);
  v1::ConvertResponse response;
  grpc::Status status = stub->Convert(&context, request, &response);
  if (status.ok()) {
    EXPECT_TRUE(server_testing::MatchesReference(
        response.result(), server_testing::ConvertInProcess("quat@ned", "ypr:deg@ros", values), 3,
        true, "tls convert"));
  } else {
    EXPECT_EQ(response.result().values_size(), 0);
  }
  return status;
}

class TlsTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(certs_.error(), "") << "cannot make test certificates"; }

  // orientd with `flags`, whose harness channel uses `credentials`.
  std::unique_ptr<OrientdProcess> Start(const std::vector<std::string>& flags,
                                        std::shared_ptr<grpc::ChannelCredentials> credentials) {
    absl::StatusOr<std::unique_ptr<OrientdProcess>> server =
        OrientdProcess::Start(flags, absl::Seconds(20), std::move(credentials));
    EXPECT_TRUE(server.ok()) << server.status();
    return server.ok() ? *std::move(server) : nullptr;
  }

  const TestCerts& certs_ = TestCerts::Get();
};

TEST_F(TlsTest, ConvertWorksOverTls) {
  auto server = Start(certs_.TlsFlags(), certs_.Credentials());
  ASSERT_NE(server, nullptr);
  grpc::Status status = ConvertOnce(server->NewChannel());
  EXPECT_TRUE(status.ok()) << status.error_message();
  // The health service answers over TLS too.
  absl::StatusOr<int> health = server_testing::CheckHealth(server->NewChannel().get(), "");
  ASSERT_TRUE(health.ok()) << health.status();
  EXPECT_EQ(*health, 1);
}

TEST_F(TlsTest, PlaintextClientAgainstTlsServerIsUnavailableAndServerKeepsServing) {
  auto server = Start(certs_.TlsFlags(), certs_.Credentials());
  ASSERT_NE(server, nullptr);
  for (int attempt = 0; attempt < 3; ++attempt) {
    grpc::Status status = ConvertOnce(server->NewChannel(grpc::InsecureChannelCredentials()));
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
  }
  absl::StatusOr<int> health =
      server_testing::CheckHealth(server->NewChannel(grpc::InsecureChannelCredentials()).get(), "");
  EXPECT_EQ(health.status().code(), absl::StatusCode::kUnavailable) << health.status();
  grpc::Status after = ConvertOnce(server->NewChannel());
  EXPECT_TRUE(after.ok()) << "server stopped serving TLS clients: " << after.error_message();
}

TEST_F(TlsTest, TlsClientAgainstPlaintextServerIsUnavailable) {
  auto server = Start({}, nullptr);
  ASSERT_NE(server, nullptr);
  grpc::Status status = ConvertOnce(server->NewChannel(certs_.Credentials()));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
  EXPECT_TRUE(ConvertOnce(server->NewChannel()).ok());
}

TEST_F(TlsTest, ServerCertificateFromAnotherCaIsRefusedByTheClient) {
  auto server = Start(certs_.TlsFlags(), certs_.Credentials());
  ASSERT_NE(server, nullptr);
  grpc::Status status = ConvertOnce(server->NewChannel(certs_.Credentials("other-ca.crt")));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
  EXPECT_TRUE(ConvertOnce(server->NewChannel()).ok());
}

TEST_F(TlsTest, MutualTlsAcceptsAClientCertificateOfItsCa) {
  auto server = Start(certs_.MutualTlsFlags(), certs_.Credentials("ca.crt", "client"));
  ASSERT_NE(server, nullptr);
  grpc::Status status = ConvertOnce(server->NewChannel());
  EXPECT_TRUE(status.ok()) << status.error_message();
}

TEST_F(TlsTest, MutualTlsWithoutClientCertificateIsUnavailableAndServerKeepsServing) {
  auto server = Start(certs_.MutualTlsFlags(), certs_.Credentials("ca.crt", "client"));
  ASSERT_NE(server, nullptr);
  grpc::Status status = ConvertOnce(server->NewChannel(certs_.Credentials("ca.crt", "")));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
  // Without a certificate not even health answers: the handshake fails before any call.
  absl::StatusOr<int> health =
      server_testing::CheckHealth(server->NewChannel(certs_.Credentials("ca.crt", "")).get(), "");
  EXPECT_EQ(health.status().code(), absl::StatusCode::kUnavailable) << health.status();
  grpc::Status after = ConvertOnce(server->NewChannel());
  EXPECT_TRUE(after.ok()) << after.error_message();
}

TEST_F(TlsTest, MutualTlsWithClientCertificateOfAnotherCaIsUnavailableAndServerKeepsServing) {
  auto server = Start(certs_.MutualTlsFlags(), certs_.Credentials("ca.crt", "client"));
  ASSERT_NE(server, nullptr);
  for (int attempt = 0; attempt < 3; ++attempt) {
    grpc::Status status =
        ConvertOnce(server->NewChannel(certs_.Credentials("ca.crt", "other-client")));
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
  }
  grpc::Status after = ConvertOnce(server->NewChannel());
  EXPECT_TRUE(after.ok()) << after.error_message();
  absl::StatusOr<int> exit_code = server->Stop();
  ASSERT_TRUE(exit_code.ok()) << exit_code.status();
  EXPECT_EQ(*exit_code, 0);
}

}  // namespace
}  // namespace orient::security_testing

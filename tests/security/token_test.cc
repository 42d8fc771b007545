// Bearer tokens on the real orientd (--auth_token_file), over plaintext loopback and over TLS:
// a missing or wrong token gets UNAUTHENTICATED and no conversion; health stays open.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/security/test_certs.h"
#include "tests/server/orientd_process.h"
#include "tests/server/test_util.h"

namespace orient::security_testing {
namespace {

using server_testing::OrientdProcess;
using ::testing::HasSubstr;

constexpr char kToken[] = "s3cret-Token_1";
constexpr char kSecondToken[] = "rotated+token/2==";
constexpr absl::Duration kCallTimeout = absl::Seconds(15);

struct Call {
  grpc::Status status;
  v1::ConvertResponse response;
};

// One Convert (identity quaternion, quat@ned to ypr:deg@ros) with `authorization` metadata
// (none when empty).
Call ConvertWith(v1::OrientService::Stub* stub, const std::string& authorization) {
  v1::ConvertRequest request;
  *request.mutable_from() = server_testing::TextSpec("quat@ned");
  *request.mutable_to() = server_testing::TextSpec("ypr:deg@ros");
  for (double v : {1.0, 0.0, 0.0, 0.0}) request.mutable_batch()->add_values(v);
  grpc::ClientContext context;
  server_testing::SetDeadline(&context, kCallTimeout);
  if (!authorization.empty()) context.AddMetadata("authorization", authorization);
  Call call;
  call.status = stub->Convert(&context, request, &call.response);
  return call;
}

class TokenTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(certs_.error(), "");
    const std::string file = certs_.Write(
        "tokens", absl::StrCat("# accepted tokens\n\n  ", kToken, "  \n", kSecondToken, "\r\n"));
    absl::StatusOr<std::unique_ptr<OrientdProcess>> server =
        OrientdProcess::Start({"--auth_token_file=" + file});
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    stub_ = v1::OrientService::NewStub(server_->NewChannel());
  }

  // Still converting for a client with the right token.
  void ExpectStillServing() {
    Call ok = ConvertWith(stub_.get(), absl::StrCat("Bearer ", kToken));
    EXPECT_TRUE(ok.status.ok()) << ok.status.error_message();
  }

  const TestCerts& certs_ = TestCerts::Get();
  std::unique_ptr<OrientdProcess> server_;
  std::unique_ptr<v1::OrientService::Stub> stub_;
};

TEST_F(TokenTest, RightTokenConverts) {
  for (const std::string& auth :
       {absl::StrCat("Bearer ", kToken), absl::StrCat("Bearer ", kSecondToken),
        absl::StrCat("bearer ", kToken)}) {
    Call call = ConvertWith(stub_.get(), auth);
    ASSERT_TRUE(call.status.ok()) << auth << ": " << call.status.error_message();
    ASSERT_EQ(call.response.result().values_size(), 3);
    EXPECT_NEAR(call.response.result().values(0), 90, 1e-9);
    EXPECT_NEAR(call.response.result().values(1), 0, 1e-9);
    EXPECT_NEAR(call.response.result().values(2), 0, 1e-9);
  }
}

TEST_F(TokenTest, MissingTokenIsUnauthenticated) {
  Call call = ConvertWith(stub_.get(), "");
  EXPECT_EQ(call.status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_THAT(call.status.error_message(), HasSubstr("authorization: Bearer TOKEN"));
  EXPECT_EQ(call.response.result().values_size(), 0);
  EXPECT_FALSE(call.response.has_conversion());
  ExpectStillServing();
}

TEST_F(TokenTest, WrongTokenIsUnauthenticated) {
  for (const std::string& auth :
       {std::string("Bearer wrong"), absl::StrCat("Bearer ", kToken, "x"),
        absl::StrCat("Bearer ", std::string(kToken).substr(1)), std::string("Bearer s"),
        absl::StrCat("Basic ", kToken), std::string(kToken)}) {
    Call call = ConvertWith(stub_.get(), auth);
    EXPECT_EQ(call.status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << auth;
    EXPECT_EQ(call.response.result().values_size(), 0) << auth;
    // The message never echoes what was sent.
    EXPECT_THAT(call.status.error_message(), ::testing::Not(HasSubstr(kToken))) << auth;
  }
  Call wrong = ConvertWith(stub_.get(), "Bearer wrong");
  EXPECT_THAT(wrong.status.error_message(), HasSubstr("not accepted"));
  ExpectStillServing();
}

TEST_F(TokenTest, DescribeNeedsTheToken) {
  v1::DescribeResponse response;
  grpc::ClientContext context;
  server_testing::SetDeadline(&context, kCallTimeout);
  grpc::Status status = stub_->Describe(&context, v1::DescribeRequest(), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(response.representations_size(), 0);

  grpc::ClientContext with_token;
  server_testing::SetDeadline(&with_token, kCallTimeout);
  with_token.AddMetadata("authorization", absl::StrCat("Bearer ", kToken));
  status = stub_->Describe(&with_token, v1::DescribeRequest(), &response);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_GT(response.representations_size(), 0);
}

TEST_F(TokenTest, DetectNeedsTheToken) {
  // A small log: a body turning about x, its accelerometer reading gravity in its axes.
  v1::DetectRequest request;
  request.mutable_options()->set_representation(v1::REPRESENTATION_QUATERNION);
  for (int i = 0; i < 100; ++i) {
    const double a = 0.015 * i;
    const int64_t t = int64_t{i} * 10'000'000;
    request.mutable_orientation()->add_timestamps_ns(t);
    for (double v : {std::cos(a / 2), std::sin(a / 2), 0.0, 0.0}) {
      request.mutable_orientation()->add_values(v);
    }
    request.mutable_imu()->add_timestamps_ns(t);
    for (double v : {0.0, 9.81 * std::sin(a), 9.81 * std::cos(a)})
      request.mutable_imu()->add_accel(v);
  }
  for (bool with_token : {false, true}) {
    grpc::ClientContext context;
    server_testing::SetDeadline(&context, kCallTimeout);
    if (with_token) context.AddMetadata("authorization", absl::StrCat("Bearer ", kToken));
    v1::DetectResponse response;
    auto writer = stub_->Detect(&context, &response);
    writer->Write(request);
    writer->WritesDone();
    const grpc::Status status = writer->Finish();
    if (with_token) {
      EXPECT_TRUE(status.ok()) << status.error_message();
      EXPECT_EQ(response.orientation_samples(), 100u);
    } else {
      EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
      EXPECT_EQ(response.candidates_size(), 0);
    }
  }
}

TEST_F(TokenTest, StreamWithoutTokenEndsUnauthenticatedWithNoAnswer) {
  v1::ConvertStreamRequest request;
  request.set_sequence(1);
  *request.mutable_from() = server_testing::TextSpec("quat");
  *request.mutable_to() = server_testing::TextSpec("rpy");
  for (double v : {1.0, 0.0, 0.0, 0.0}) request.mutable_batch()->add_values(v);
  server_testing::StreamRun run = server_testing::RunStream(stub_.get(), {request, request});
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::UNAUTHENTICATED)
      << run.status.error_message();
  EXPECT_TRUE(run.responses.empty());

  // With the token, the same stream is answered.
  grpc::ClientContext context;
  server_testing::SetDeadline(&context, kCallTimeout);
  context.AddMetadata("authorization", absl::StrCat("Bearer ", kToken));
  auto stream = stub_->ConvertStream(&context);
  ASSERT_TRUE(stream->Write(request));
  stream->WritesDone();
  v1::ConvertStreamResponse response;
  ASSERT_TRUE(stream->Read(&response));
  EXPECT_EQ(response.sequence(), 1u);
  EXPECT_EQ(response.result().values_size(), 3);
  EXPECT_FALSE(stream->Read(&response));
  grpc::Status status = stream->Finish();
  EXPECT_TRUE(status.ok()) << status.error_message();
}

TEST_F(TokenTest, HealthAndReflectionNeedNoToken) {
  std::shared_ptr<grpc::Channel> channel = server_->NewChannel();
  absl::StatusOr<int> overall = server_testing::CheckHealth(channel.get(), "");
  ASSERT_TRUE(overall.ok()) << overall.status();
  EXPECT_EQ(*overall, 1);
  absl::StatusOr<int> service =
      server_testing::CheckHealth(channel.get(), "orient.v1.OrientService");
  ASSERT_TRUE(service.ok()) << service.status();
  EXPECT_EQ(*service, 1);
  // Reflection is open by choice (docs/reliability.md): it tells only the public proto.
  absl::StatusOr<std::vector<std::string>> services =
      server_testing::ListServicesByReflection(channel.get());
  ASSERT_TRUE(services.ok()) << services.status();
  EXPECT_THAT(*services, ::testing::Contains("orient.v1.OrientService"));
}

TEST(TokenOverTls, TokenAndTlsTogether) {
  const TestCerts& certs = TestCerts::Get();
  ASSERT_EQ(certs.error(), "");
  std::vector<std::string> flags = certs.TlsFlags();
  flags.push_back("--auth_token_file=" + certs.Write("tls-tokens", absl::StrCat(kToken, "\n")));
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server =
      OrientdProcess::Start(flags, absl::Seconds(20), certs.Credentials());
  ASSERT_TRUE(server.ok()) << server.status();
  auto stub = v1::OrientService::NewStub((*server)->NewChannel());
  EXPECT_EQ(ConvertWith(stub.get(), "").status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(ConvertWith(stub.get(), "Bearer nope").status.error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  Call ok = ConvertWith(stub.get(), absl::StrCat("Bearer ", kToken));
  EXPECT_TRUE(ok.status.ok()) << ok.status.error_message();
}

}  // namespace
}  // namespace orient::security_testing

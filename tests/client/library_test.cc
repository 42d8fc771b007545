// The C++ client library (OrientClient, ConvertStream) against the real orientd.
#include <cmath>
#include <memory>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/client/orient_client.h"
#include "orient/client/status.h"
#include "tests/client/subprocess.h"
#include "tests/testing/matchers.h"

namespace orient::client_testing {
namespace {

using ::orient::testing::IsOk;
using ::orient::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

class ClientLibraryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<Orientd>> server = Orientd::Start();
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    client::ClientOptions options;
    options.timeout = absl::Seconds(20);
    options.stream_timeout = absl::Seconds(30);
    absl::StatusOr<client::OrientClient> c =
        client::OrientClient::Create(server_->address(), options);
    ASSERT_TRUE(c.ok()) << c.status();
    client_ = std::make_unique<client::OrientClient>(*std::move(c));
  }
  std::unique_ptr<Orientd> server_;
  std::unique_ptr<client::OrientClient> client_;
};

TEST_F(ClientLibraryTest, ConvertReturnsTheServersAnswer) {
  absl::StatusOr<v1::ConvertResponse> r = client_->Convert("quat@ned", "ypr:deg@ros", {1, 0, 0, 0});
  ASSERT_THAT(r.status(), IsOk());
  EXPECT_THAT(r->result().values(), ElementsAre(90, 0, 0));
  EXPECT_EQ(r->conversion().from(), "quat@ned");
  EXPECT_THAT(r->conversion().output_value_names(), ElementsAre("yaw", "pitch", "roll"));
}

TEST_F(ClientLibraryTest, BadSpecIsInvalidArgumentWithTheServersMessage) {
  EXPECT_THAT(client_->Convert("quat:deg", "rpy", {1, 0, 0, 0}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "option 'deg' does not apply"));
}

TEST_F(ClientLibraryTest, BadSampleIsAResultNotAnError) {
  absl::StatusOr<v1::ConvertResponse> r = client_->Convert("quat", "rpy", {1, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_THAT(r.status(), IsOk());
  ASSERT_EQ(r->result().errors_size(), 1);
  EXPECT_EQ(r->result().errors(0).index(), 1u);
  EXPECT_EQ(r->result().errors(0).code(), v1::SAMPLE_ERROR_CODE_QUATERNION_NORM_TOO_SMALL);
  EXPECT_TRUE(std::isnan(r->result().values(3)));
}

TEST_F(ClientLibraryTest, DescribeAndHealth) {
  absl::StatusOr<v1::DescribeResponse> d = client_->Describe();
  ASSERT_THAT(d.status(), IsOk());
  EXPECT_EQ(d->api_version(), "orient.v1");
  EXPECT_EQ(d->representations_size(), 8);
  EXPECT_THAT(client_->Health().status(), IsOk());
  EXPECT_EQ(*client_->Health(), grpc::health::v1::HealthCheckResponse::SERVING);
  EXPECT_EQ(*client_->Health("orient.v1.OrientService"),
            grpc::health::v1::HealthCheckResponse::SERVING);
  EXPECT_THAT(client_->Health("no.such.Service").status(),
              StatusIs(absl::StatusCode::kNotFound, ""));
}

TEST_F(ClientLibraryTest, DeadlineAndUnavailable) {
  client::ClientOptions tight;
  tight.timeout = absl::Nanoseconds(1);
  absl::StatusOr<client::OrientClient> hurried =
      client::OrientClient::Create(server_->address(), tight);
  ASSERT_THAT(hurried.status(), IsOk());
  EXPECT_THAT(hurried->Describe().status(), StatusIs(absl::StatusCode::kDeadlineExceeded, ""));

  client::ClientOptions options;
  options.timeout = absl::Seconds(5);
  absl::StatusOr<client::OrientClient> nowhere =
      client::OrientClient::Create("127.0.0.1:1", options);
  ASSERT_THAT(nowhere.status(), IsOk());
  EXPECT_THAT(nowhere->Describe().status(), StatusIs(absl::StatusCode::kUnavailable, ""));
  EXPECT_THAT(client::OrientClient::Create("").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "empty"));
}

TEST_F(ClientLibraryTest, StreamAnswersInOrderAndFollowsASpecChange) {
  std::unique_ptr<client::ConvertStream> stream = client_->OpenStream();
  v1::ConvertStreamRequest first;
  first.mutable_from()->set_text("quat@ned");
  first.mutable_to()->set_text("ypr:deg@ros");
  first.set_source_id("imu0");
  for (double v : {1.0, 0.0, 0.0, 0.0}) first.mutable_batch()->add_values(v);
  first.mutable_batch()->add_timestamps_ns(123);
  absl::StatusOr<uint64_t> seq = stream->Send(first);
  ASSERT_THAT(seq.status(), IsOk());
  EXPECT_EQ(*seq, 1u);
  v1::ConvertStreamRequest second;
  second.mutable_to()->set_text("quat@ros");
  for (double v : {1.0, 0.0, 0.0, 0.0}) second.mutable_batch()->add_values(v);
  EXPECT_EQ(*stream->Send(second), 2u);
  stream->CloseSend();

  v1::ConvertStreamResponse r;
  ASSERT_THAT(stream->Read(&r).status(), IsOk());
  EXPECT_EQ(r.sequence(), 1u);
  EXPECT_EQ(r.source_id(), "imu0");
  EXPECT_THAT(r.result().values(), ElementsAre(90, 0, 0));
  EXPECT_THAT(r.result().timestamps_ns(), ElementsAre(123));
  absl::StatusOr<bool> got = stream->Read(&r);
  ASSERT_THAT(got.status(), IsOk());
  ASSERT_TRUE(*got);
  EXPECT_EQ(r.sequence(), 2u);
  EXPECT_EQ(r.conversion().to(), "quat@ros");
  EXPECT_EQ(r.result().values_size(), 4);
  EXPECT_NEAR(r.result().values(0), std::sqrt(0.5), 1e-15);
  got = stream->Read(&r);
  ASSERT_THAT(got.status(), IsOk());
  EXPECT_FALSE(*got);
  EXPECT_EQ(stream->sent(), 2u);
  EXPECT_EQ(stream->answered(), 2u);
}

TEST_F(ClientLibraryTest, StreamBadSpecEndsWithTheServersMessage) {
  std::unique_ptr<client::ConvertStream> stream = client_->OpenStream();
  v1::ConvertStreamRequest first;
  first.mutable_from()->set_text("quat:sideways");
  first.mutable_to()->set_text("rpy");
  (void)stream->Send(first);
  stream->CloseSend();
  v1::ConvertStreamResponse r;
  EXPECT_THAT(stream->Read(&r).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "'sideways'"));
  // Ended: the same answer again.
  EXPECT_THAT(stream->Read(&r).status(), StatusIs(absl::StatusCode::kInvalidArgument, ""));
}

TEST_F(ClientLibraryTest, StreamSendAfterCloseIsRefused) {
  std::unique_ptr<client::ConvertStream> stream = client_->OpenStream();
  stream->CloseSend();
  EXPECT_THAT(stream->Send(v1::ConvertStreamRequest()).status(),
              StatusIs(absl::StatusCode::kFailedPrecondition, "after CloseSend"));
}

TEST(FromGrpcStatus, KeepsCodeAndMessage) {
  EXPECT_THAT(client::FromGrpcStatus(grpc::Status::OK), IsOk());
  EXPECT_THAT(client::FromGrpcStatus(grpc::Status(grpc::StatusCode::DATA_LOSS, "gone")),
              StatusIs(absl::StatusCode::kDataLoss, "gone"));
  EXPECT_EQ(client::StatusLine(absl::InvalidArgumentError("bad")), "INVALID_ARGUMENT: bad");
}

}  // namespace
}  // namespace orient::client_testing

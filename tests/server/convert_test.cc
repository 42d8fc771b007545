// Convert (unary) against the real orientd.
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/v1/orient_service.grpc.pb.h"
#include "tests/server/orientd_process.h"
#include "tests/server/test_util.h"

namespace orient::server_testing {
namespace {

using ::testing::HasSubstr;

class ConvertTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<OrientdProcess>> server =
        OrientdProcess::Start({"--max_batch=1000"});
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    stub_ = v1::OrientService::NewStub(server_->NewChannel());
  }

  grpc::Status Convert(const v1::ConvertRequest& request, v1::ConvertResponse* response) {
    grpc::ClientContext context;
    SetDeadline(&context);
    return stub_->Convert(&context, request, response);
  }

  std::unique_ptr<OrientdProcess> server_;
  std::unique_ptr<v1::OrientService::Stub> stub_;
};

TEST_F(ConvertTest, NedLevelNorthIsYawNinetyInRos) {
  // docs/conventions.md §5, worked check: identity in ned is yaw +90° in ros.
  v1::ConvertRequest request;
  *request.mutable_from() = TextSpec("quat@ned");
  *request.mutable_to() = TextSpec("ypr:deg@ros");
  request.mutable_batch()->add_values(1);
  for (int i = 0; i < 3; ++i) request.mutable_batch()->add_values(0);
  v1::ConvertResponse response;
  grpc::Status status = Convert(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(response.result().values_size(), 3);
  EXPECT_NEAR(response.result().values(0), 90.0, 1e-9);
  EXPECT_NEAR(response.result().values(1), 0.0, 1e-9);
  EXPECT_NEAR(response.result().values(2), 0.0, 1e-9);
  EXPECT_EQ(response.result().sample_count(), 1u);
  EXPECT_EQ(response.result().gimbal_lock_size(), 1);
  EXPECT_EQ(response.conversion().input_width(), 4u);
  EXPECT_EQ(response.conversion().output_width(), 3u);
  EXPECT_THAT(response.conversion().output_value_names(),
              ::testing::ElementsAre("yaw", "pitch", "roll"));
}

TEST_F(ConvertTest, RandomBatchMatchesInProcessConverter) {
  const std::vector<double> in = RandomQuaternions(1000, /*seed=*/7);
  v1::ConvertRequest request;
  *request.mutable_from() = TextSpec("quat");
  *request.mutable_to() = TextSpec("euler:zxz:deg");
  request.mutable_batch()->mutable_values()->Add(in.begin(), in.end());
  v1::ConvertResponse response;
  grpc::Status status = Convert(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(MatchesReference(response.result(), ConvertInProcess("quat", "euler:zxz:deg", in), 3,
                               /*gimbal_flags=*/true, "seed 7"));
}

TEST_F(ConvertTest, StructuredSpecEqualsTextSpec) {
  const std::vector<double> in = RandomQuaternions(50, /*seed=*/11);
  v1::ConvertRequest request;
  *request.mutable_from() = TextSpec("quat:xyzw@ros");
  v1::StructuredSpec* to = request.mutable_to()->mutable_structured();
  to->set_representation(v1::REPRESENTATION_EULER);
  to->set_euler_axes(v1::EULER_AXES_ZYX);
  to->set_euler_kind(v1::EULER_KIND_INTRINSIC);
  to->set_unit(v1::ANGLE_UNIT_DEGREES);
  to->set_preset("ned");
  request.mutable_batch()->mutable_values()->Add(in.begin(), in.end());
  v1::ConvertResponse response;
  grpc::Status status = Convert(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.conversion().from(), "quat:xyzw@ros");
  EXPECT_TRUE(MatchesReference(response.result(),
                               ConvertInProcess("quat:xyzw@ros", "euler:ZYX:deg@ned", in), 3, true,
                               "structured"));

  // The same frame given as triads.
  to->mutable_triads()->set_world("NED");
  to->mutable_triads()->set_body("FRD");
  v1::ConvertResponse by_triads;
  status = Convert(request, &by_triads);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(MatchesReference(by_triads.result(),
                               ConvertInProcess("quat:xyzw@ros", "euler:ZYX:deg@ned", in), 3, true,
                               "triads"));
}

TEST_F(ConvertTest, BadSamplesGetErrorsAndTheOthersConvert) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> in = {1,   0,   0, 0, nan, 0, 0, 0, 0.5, 0.5,
                                  0.5, 0.5, 0, 0, 0,   0, 0, 0, 0,   2};
  v1::ConvertRequest request;
  *request.mutable_from() = TextSpec("quat");
  *request.mutable_to() = TextSpec("rotvec");
  request.mutable_batch()->mutable_values()->Add(in.begin(), in.end());
  v1::ConvertResponse response;
  grpc::Status status = Convert(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(MatchesReference(response.result(), ConvertInProcess("quat", "rotvec", in), 3, false,
                               "bad samples"));
  ASSERT_EQ(response.result().errors_size(), 2);
  EXPECT_EQ(response.result().errors(0).index(), 1u);
  EXPECT_EQ(response.result().errors(0).code(), v1::SAMPLE_ERROR_CODE_NON_FINITE);
  EXPECT_EQ(response.result().errors(1).index(), 3u);
  EXPECT_EQ(response.result().errors(1).code(), v1::SAMPLE_ERROR_CODE_QUATERNION_NORM_TOO_SMALL);
  EXPECT_TRUE(std::isnan(response.result().values(3)));
  EXPECT_FALSE(std::isnan(response.result().values(6)));
}

TEST_F(ConvertTest, GimbalLockIsFlagged) {
  v1::ConvertRequest request;
  *request.mutable_from() = TextSpec("ypr:deg");
  *request.mutable_to() = TextSpec("ypr:deg");
  for (double v : {30.0, 90.0, 0.0, 30.0, 10.0, 5.0}) request.mutable_batch()->add_values(v);
  v1::ConvertResponse response;
  grpc::Status status = Convert(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(response.result().gimbal_lock_size(), 2);
  EXPECT_TRUE(response.result().gimbal_lock(0));
  EXPECT_FALSE(response.result().gimbal_lock(1));
  EXPECT_NEAR(response.result().values(2), 0.0, 1e-9);  // third angle set to zero
}

TEST_F(ConvertTest, TimestampsAndSourceIdComeBackUntouched) {
  v1::ConvertRequest request;
  *request.mutable_from() = TextSpec("quat");
  *request.mutable_to() = TextSpec("matrix");
  request.set_source_id("imu-7");
  const std::vector<double> in = RandomQuaternions(3, 3);
  request.mutable_batch()->mutable_values()->Add(in.begin(), in.end());
  for (int64_t t : {int64_t{-5}, int64_t{1700000000000000000}, int64_t{42}}) {
    request.mutable_batch()->add_timestamps_ns(t);
  }
  v1::ConvertResponse response;
  grpc::Status status = Convert(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.source_id(), "imu-7");
  EXPECT_THAT(response.result().timestamps_ns(),
              ::testing::ElementsAre(-5, 1700000000000000000, 42));
  EXPECT_EQ(response.result().values_size(), 27);
}

TEST_F(ConvertTest, MalformedSpecIsInvalidArgumentNamingTheWord) {
  v1::ConvertRequest request;
  *request.mutable_from() = TextSpec("euler:ZYX:degs");
  *request.mutable_to() = TextSpec("quat");
  v1::ConvertResponse response;
  grpc::Status status = Convert(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("degs"));
  EXPECT_THAT(status.error_message(), HasSubstr("from"));

  *request.mutable_from() = TextSpec("quat");
  *request.mutable_to() = TextSpec("quat@nedd");
  status = Convert(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("nedd"));

  request.clear_to();
  status = Convert(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("to"));
}

TEST_F(ConvertTest, MalformedStructuredSpecNamesTheField) {
  v1::ConvertRequest request;
  *request.mutable_to() = TextSpec("quat");
  v1::StructuredSpec* from = request.mutable_from()->mutable_structured();
  from->set_representation(v1::REPRESENTATION_EULER);  // no sequence
  v1::ConvertResponse response;
  grpc::Status status = Convert(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("euler_axes"));

  from->set_representation(v1::REPRESENTATION_QUATERNION);
  from->set_unit(v1::ANGLE_UNIT_DEGREES);
  status = Convert(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("from.structured.unit"));

  from->clear_unit();
  from->mutable_triads()->set_world("NEQ");
  from->mutable_triads()->set_body("FRD");
  *request.mutable_to() = TextSpec("quat@ros");
  status = Convert(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("Q"));
}

TEST_F(ConvertTest, FrameOnOneSideOnlyIsInvalidArgument) {
  v1::ConvertRequest request;
  *request.mutable_from() = TextSpec("quat@ned");
  *request.mutable_to() = TextSpec("quat");
  v1::ConvertResponse response;
  EXPECT_EQ(Convert(request, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(ConvertTest, MalformedBatchesAreInvalidArgumentNamingTheCounts) {
  v1::ConvertRequest request;
  *request.mutable_from() = TextSpec("quat");
  *request.mutable_to() = TextSpec("ypr");
  for (int i = 0; i < 6; ++i) request.mutable_batch()->add_values(0.5);
  v1::ConvertResponse response;
  grpc::Status status = Convert(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("6"));
  EXPECT_THAT(status.error_message(), HasSubstr("4"));

  request.mutable_batch()->clear_values();
  for (int i = 0; i < 8; ++i) request.mutable_batch()->add_values(0.5);
  request.mutable_batch()->add_timestamps_ns(1);
  status = Convert(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("timestamps"));

  // --max_batch=1000 for this server.
  request.mutable_batch()->clear_timestamps_ns();
  const std::vector<double> many = RandomQuaternions(1001, 5);
  request.mutable_batch()->mutable_values()->Add(many.begin(), many.end());
  request.mutable_batch()->mutable_values()->Truncate(4 * 1001);
  status = Convert(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("1000"));
}

TEST_F(ConvertTest, EmptyBatchIsAnEmptyResult) {
  v1::ConvertRequest request;
  *request.mutable_from() = TextSpec("quat");
  *request.mutable_to() = TextSpec("mrp");
  v1::ConvertResponse response;
  grpc::Status status = Convert(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.result().sample_count(), 0u);
  EXPECT_EQ(response.result().values_size(), 0);
  EXPECT_EQ(response.conversion().to(), "mrp");
}

}  // namespace
}  // namespace orient::server_testing

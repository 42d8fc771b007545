// StreamSession (orient/server/stream_session.h): the ConvertStream protocol without gRPC —
// what each request may set, what each response carries, and the errors that end a stream.
#include "orient/server/stream_session.h"

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/server/converter_cache.h"
#include "orient/server/service_options.h"

namespace orient::server {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

v1::ConvertStreamRequest Request(uint64_t sequence, const char* from, const char* to,
                                 std::vector<double> values = {}, std::vector<int64_t> times = {}) {
  v1::ConvertStreamRequest r;
  r.set_sequence(sequence);
  if (from != nullptr) r.mutable_from()->set_text(from);
  if (to != nullptr) r.mutable_to()->set_text(to);
  r.mutable_batch()->mutable_values()->Add(values.begin(), values.end());
  r.mutable_batch()->mutable_timestamps_ns()->Add(times.begin(), times.end());
  return r;
}

class StreamSessionTest : public ::testing::Test {
 protected:
  ServiceOptions options_;
  ConverterCache cache_{16};
  StreamSession session_{options_, &cache_, /*stream_id=*/1, "test"};
  v1::ConvertStreamResponse response_;
};

TEST_F(StreamSessionTest, FirstRequestMustSetBothSpecs) {
  absl::Status s = session_.Handle(Request(3, "quat", nullptr), &response_);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()),
              HasSubstr("request sequence 3: the first request of a stream must set both"));
  EXPECT_FALSE(session_.started());
}

TEST_F(StreamSessionTest, AnswersEachRequestWithItsSequenceConversionAndSummary) {
  ASSERT_TRUE(
      session_.Handle(Request(10, "quat@ned", "ypr:deg@ros", {1, 0, 0, 0}), &response_).ok());
  EXPECT_TRUE(session_.started());
  EXPECT_EQ(response_.sequence(), 10u);
  EXPECT_EQ(response_.conversion().from(), "quat@ned");
  EXPECT_THAT(response_.conversion().output_value_names(), ElementsAre("yaw", "pitch", "roll"));
  ASSERT_EQ(response_.result().values_size(), 3);
  EXPECT_NEAR(response_.result().values(0), 90, 1e-12);  // north-facing in NED: yaw +90 in ROS
  EXPECT_EQ(response_.result().gimbal_lock_size(), 1);
  EXPECT_EQ(response_.summary().samples_in(), 1);

  // A later request without specs: no ConversionInfo, the running summary, this batch's counts.
  ASSERT_TRUE(
      session_.Handle(Request(11, nullptr, nullptr, {1, 0, 0, 0, 0, 0, 0, 0}), &response_).ok());
  EXPECT_EQ(response_.sequence(), 11u);
  EXPECT_FALSE(response_.has_conversion());
  EXPECT_EQ(response_.summary().samples_in(), 3);
  EXPECT_EQ(response_.summary().errors(), 1);
  EXPECT_EQ(session_.last_batch().samples_in, 2);
  EXPECT_EQ(session_.last_batch().errors(), 1);
  ASSERT_EQ(response_.result().errors_size(), 1);
  EXPECT_EQ(response_.result().errors(0).index(), 1u);
  EXPECT_EQ(response_.result().errors(0).code(), v1::SAMPLE_ERROR_CODE_QUATERNION_NORM_TOO_SMALL);
  EXPECT_EQ(session_.requests(), 2);
}

TEST_F(StreamSessionTest, ASpecChangeKeepsTheOtherSide) {
  ASSERT_TRUE(session_.Handle(Request(0, "quat", "ypr:deg"), &response_).ok());
  ASSERT_TRUE(
      session_.Handle(Request(1, "rotvec", nullptr, {0, 0, 3.14159265358979 / 2}), &response_)
          .ok());
  EXPECT_EQ(response_.conversion().from(), "rotvec");
  EXPECT_EQ(response_.conversion().to(), "ypr:deg");
  ASSERT_EQ(response_.result().values_size(), 3);
  EXPECT_NEAR(response_.result().values(0), 90, 1e-9);
  LogEvent event("test");
  session_.AddTo(&event);
  EXPECT_THAT(event.line(), HasSubstr("from=rotvec to=ypr:deg spec_changes=1 requests=2"));
}

TEST_F(StreamSessionTest, OptionsAreForTheFirstRequestOnly) {
  v1::ConvertStreamRequest first = Request(0, "quat", "quat");
  first.mutable_options()->set_resample_hz(-5);
  absl::Status s = session_.Handle(first, &response_);
  EXPECT_THAT(std::string(s.message()),
              HasSubstr("request sequence 0: options.resample_hz: -5 is not 0 (off)"));

  StreamSession other(options_, &cache_, 2, "test");
  ASSERT_TRUE(other.Handle(Request(0, "quat", "quat"), &response_).ok());
  v1::ConvertStreamRequest later = Request(1, nullptr, nullptr);
  later.mutable_options()->set_continuous(true);
  s = other.Handle(later, &response_);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("request sequence 1: options: set on a later"));
}

TEST_F(StreamSessionTest, SourceIdIsKeptUntilChanged) {
  v1::ConvertStreamRequest first = Request(0, "quat", "quat");
  first.set_source_id("imu0");
  ASSERT_TRUE(session_.Handle(first, &response_).ok());
  EXPECT_EQ(response_.source_id(), "imu0");
  ASSERT_TRUE(session_.Handle(Request(1, nullptr, nullptr), &response_).ok());
  EXPECT_EQ(response_.source_id(), "imu0");
}

TEST_F(StreamSessionTest, BatchErrorsNameTheRequestAndTheField) {
  ASSERT_TRUE(session_.Handle(Request(0, "quat", "quat"), &response_).ok());
  absl::Status s = session_.Handle(Request(4, nullptr, nullptr, {1, 0, 0}), &response_);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()),
              HasSubstr("request sequence 4: batch.values: 3 values are not a whole number of "
                        "samples of 4"));
  s = session_.Handle(Request(5, nullptr, nullptr, {1, 0, 0, 0}, {1, 2}), &response_);
  EXPECT_THAT(std::string(s.message()),
              HasSubstr("request sequence 5: batch.timestamps_ns: 2 timestamps for 1 samples"));
  s = session_.Handle(Request(6, "quat", "ypr:degs"), &response_);
  EXPECT_THAT(std::string(s.message()), HasSubstr("request sequence 6: to: spec 'ypr:degs'"));
}

TEST_F(StreamSessionTest, ResamplingStreamsNeedTimestampsAndAnswerGridPoints) {
  v1::ConvertStreamRequest first = Request(0, "quat", "quat");
  first.mutable_options()->set_resample_hz(10);
  ASSERT_TRUE(session_.Handle(first, &response_).ok());
  absl::Status s = session_.Handle(Request(1, nullptr, nullptr, {1, 0, 0, 0}), &response_);
  EXPECT_THAT(std::string(s.message()), HasSubstr("batch.timestamps_ns: none for 1 samples"));

  StreamSession grid(options_, &cache_, 3, "test");
  first = Request(0, "quat", "quat", {1, 0, 0, 0, 1, 0, 0, 0}, {0, 250000000});
  first.mutable_options()->set_resample_hz(10);
  ASSERT_TRUE(grid.Handle(first, &response_).ok());
  EXPECT_EQ(response_.result().sample_count(), 2u);
  EXPECT_EQ(response_.result().output_count(), 3u);
  EXPECT_THAT(response_.result().timestamps_ns(), ElementsAre(0, 100000000, 200000000));
  EXPECT_EQ(response_.summary().samples_out(), 3);
}

TEST_F(StreamSessionTest, ResultsOverTheMessageLimitEndTheStream) {
  options_.max_message_bytes = 2048;
  ASSERT_TRUE(session_.Handle(Request(0, "quat", "matrix"), &response_).ok());
  std::vector<double> q;
  for (int i = 0; i < 40; ++i) q.insert(q.end(), {1, 0, 0, 0});
  absl::Status s = session_.Handle(Request(1, nullptr, nullptr, q), &response_);
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(s.message()), HasSubstr("--max_message_bytes"));
}

}  // namespace
}  // namespace orient::server

// Detect (docs/conventions.md §10) through the real orientd: a real flight streamed in many
// requests gets the core's own answer; every malformed request ends the call with a message
// naming the request and the field; the limits (--max_detect_samples, --max_streams, the idle
// timeout) hold, and the server keeps serving after each.
#include "orient/core/detect.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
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

class DetectTest : public OrientdTest {};

// A log: orientations (w x y z) and IMU samples with their own clocks.
struct Log {
  std::vector<double> q;
  std::vector<int64_t> q_ns;
  std::vector<double> accel, gyro;
  std::vector<int64_t> imu_ns;
};

// EuRoC V1_02: the ground truth's quaternions and the IMU's accelerometer and gyroscope.
const Log& Euroc() {
  static const Log* const log = [] {
    auto* l = new Log;
    const Csv gt = ReadCsv(ORIENT_TEST_EXAMPLE_DATA "/euroc_v102_gt.csv");
    for (size_t i = 0; i < gt.rows.size(); ++i) {
      l->q_ns.push_back(gt.stamps[i]);
      l->q.insert(l->q.end(), gt.rows[i].begin() + 4, gt.rows[i].begin() + 8);
    }
    const Csv imu = ReadCsv(ORIENT_TEST_DATA "/euroc_v102_imu.csv");
    for (size_t i = 0; i < imu.rows.size(); ++i) {
      l->imu_ns.push_back(imu.stamps[i]);
      l->gyro.insert(l->gyro.end(), imu.rows[i].begin() + 1, imu.rows[i].begin() + 4);
      l->accel.insert(l->accel.end(), imu.rows[i].begin() + 4, imu.rows[i].begin() + 7);
    }
    return l;
  }();
  return *log;
}

v1::DetectOptions QuatOptions() {
  v1::DetectOptions o;
  o.set_representation(v1::REPRESENTATION_QUATERNION);
  return o;
}

// The log in requests of at most `per` samples of each kind, interleaved by time; the first
// request carries `options`.
std::vector<v1::DetectRequest> Requests(const Log& log, const v1::DetectOptions& options,
                                        size_t per, int value_count = 4) {
  std::vector<v1::DetectRequest> out;
  size_t i = 0, j = 0;
  const size_t n = log.q_ns.size(), m = log.imu_ns.size();
  while (i < n || j < m || out.empty()) {
    v1::DetectRequest r;
    if (out.empty()) *r.mutable_options() = options;
    const size_t i_end = std::min(n, i + per), j_end = std::min(m, j + per);
    for (; i < i_end; ++i) {
      r.mutable_orientation()->add_timestamps_ns(log.q_ns[i]);
      for (int k = 0; k < value_count; ++k) {
        r.mutable_orientation()->add_values(log.q[value_count * i + k]);
      }
    }
    for (; j < j_end; ++j) {
      r.mutable_imu()->add_timestamps_ns(log.imu_ns[j]);
      for (int k = 0; k < 3; ++k) r.mutable_imu()->add_accel(log.accel[3 * j + k]);
      if (!log.gyro.empty()) {
        for (int k = 0; k < 3; ++k) r.mutable_imu()->add_gyro(log.gyro[3 * j + k]);
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

struct DetectRun {
  grpc::Status status;
  v1::DetectResponse response;
};

DetectRun RunDetect(v1::OrientService::Stub* stub, const std::vector<v1::DetectRequest>& requests) {
  DetectRun run;
  grpc::ClientContext context;
  SetDeadline(&context);
  std::unique_ptr<grpc::ClientWriter<v1::DetectRequest>> writer =
      stub->Detect(&context, &run.response);
  for (const v1::DetectRequest& r : requests) {
    if (!writer->Write(r)) break;  // the server ended the call: Finish says why
  }
  writer->WritesDone();
  run.status = writer->Finish();
  return run;
}

TEST_F(DetectTest, ARealFlightInManyRequestsGetsTheCoresOwnAnswer) {
  const Log& log = Euroc();
  const DetectRun run = RunDetect(stub_.get(), Requests(log, QuatOptions(), 997));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  const v1::DetectResponse& r = run.response;
  EXPECT_EQ(r.verdict(), v1::DETECT_VERDICT_CONFIDENT) << r.reason();
  ASSERT_GT(r.candidates_size(), 1);
  EXPECT_EQ(r.candidates(0).spec(), "quat");
  EXPECT_EQ(r.candidates(0).world_up(), "+z");
  EXPECT_THAT(r.candidates(0).consistent_presets(), testing::Contains("ros"));
  EXPECT_EQ(r.orientation_samples(), log.q_ns.size());
  EXPECT_EQ(r.imu_samples(), log.imu_ns.size());
  EXPECT_EQ(r.readings_tried(), 4u);  // w x y z or x y z w, active or passive
  EXPECT_EQ(r.pair_tolerance_ns(), 10'000'000);

  // The same log in-process, in one piece: the same report, number for number.
  DetectInput in{4, log.q, log.q_ns, log.accel, log.imu_ns, log.gyro};
  DetectOptions options;
  options.representation = Representation::kQuaternion;
  const absl::StatusOr<DetectReport> core = Detect(in, options);
  ASSERT_TRUE(core.ok()) << core.status();
  ASSERT_EQ(static_cast<size_t>(r.candidates_size()), core->candidates.size());
  for (int c = 0; c < r.candidates_size(); ++c) {
    EXPECT_EQ(r.candidates(c).spec(), core->candidates[c].spec);
    EXPECT_DOUBLE_EQ(r.candidates(c).score(), core->candidates[c].score);
    EXPECT_DOUBLE_EQ(r.candidates(c).residual_m_s2(), core->candidates[c].residual_m_s2);
  }
  EXPECT_EQ(r.pairs(), static_cast<uint64_t>(core->pairs));
  EXPECT_EQ(r.reason(), core->reason);
}

TEST_F(DetectTest, OptionsReachTheCore) {
  Log log = Euroc();
  // The accelerometer in g and negated, the gyroscope in deg/s: told so, the same answer.
  for (double& a : log.accel) a = -a / 9.80665;
  for (double& w : log.gyro) w *= 180 / 3.14159265358979323846;
  v1::DetectOptions options = QuatOptions();
  options.set_accel_unit(v1::ACCEL_UNIT_G);
  options.set_accel_sign(-1);
  options.set_gyro_unit(v1::ANGLE_UNIT_DEGREES);
  DetectRun run = RunDetect(stub_.get(), Requests(log, options, 4096));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  EXPECT_EQ(run.response.verdict(), v1::DETECT_VERDICT_CONFIDENT) << run.response.reason();
  EXPECT_EQ(run.response.candidates(0).spec(), "quat");
  EXPECT_NEAR(run.response.candidates(0).gravity_m_s2(), 9.81, 0.3);

  // Not told: a mean specific force near 1 m/s² explains nothing.
  run = RunDetect(stub_.get(), Requests(log, QuatOptions(), 4096));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  EXPECT_EQ(run.response.verdict(), v1::DETECT_VERDICT_NO_FIT) << run.response.reason();

  // Auto from the value count, and a tolerance of its own.
  options = v1::DetectOptions();
  options.set_value_count(4);
  options.set_pair_tolerance_ns(2'000'000);
  run = RunDetect(stub_.get(), Requests(Euroc(), options, 4096));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  EXPECT_EQ(run.response.pair_tolerance_ns(), 2'000'000);
  EXPECT_GT(run.response.readings_tried(), 4u);  // quat and axisangle readings
  EXPECT_EQ(run.response.candidates(0).spec(), "quat");
}

// One malformed request: the call ends with `code`, its message naming `want`.
struct BadCase {
  const char* name;
  std::function<void(std::vector<v1::DetectRequest>*)> spoil;
  const char* want;
};

TEST_F(DetectTest, MalformedRequestsEndTheCallNamingWhatWasWrong) {
  Log small = Euroc();
  small.q.resize(4 * 300);
  small.q_ns.resize(300);
  small.accel.resize(3 * 600);
  small.gyro.resize(3 * 600);
  small.imu_ns.resize(600);
  const std::vector<BadCase> cases = {
      {"no options", [](auto* r) { (*r)[0].clear_options(); }, "request 1: options"},
      {"options twice", [](auto* r) { *(*r)[1].mutable_options() = QuatOptions(); },
       "request 2: options: set on the first request only"},
      {"auto without a count",
       [](auto* r) {
         (*r)[0].mutable_options()->set_representation(v1::REPRESENTATION_UNSPECIFIED);
       },
       "value_count"},
      {"a count the representation does not have",
       [](auto* r) { (*r)[0].mutable_options()->set_value_count(3); },
       "options.value_count: 3 values, but quat holds 4"},
      {"a sign of 2", [](auto* r) { (*r)[0].mutable_options()->set_accel_sign(2); },
       "accel_sign: 2"},
      {"values not whole samples", [](auto* r) { (*r)[1].mutable_orientation()->add_values(1); },
       "request 2: orientation"},
      {"accel not 3 a sample", [](auto* r) { (*r)[2].mutable_imu()->add_accel(1); },
       "request 3: imu.accel"},
      {"gyro on some requests only", [](auto* r) { (*r)[2].mutable_imu()->clear_gyro(); },
       "request 3: imu.gyro: missing here"},
      {"time going back across requests",
       [](auto* r) { (*r)[1].mutable_orientation()->set_timestamps_ns(0, 5); },
       "request 2: orientation.timestamps_ns[0]"},
  };
  for (const BadCase& c : cases) {
    std::vector<v1::DetectRequest> requests = Requests(small, QuatOptions(), 100);
    c.spoil(&requests);
    const DetectRun run = RunDetect(stub_.get(), requests);
    EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.name;
    EXPECT_THAT(run.status.error_message(), HasSubstr(c.want)) << c.name;
  }
  // An empty call, and the server still answers a good one.
  const DetectRun empty = RunDetect(stub_.get(), {});
  EXPECT_EQ(empty.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(empty.status.error_message(), HasSubstr("no request"));
  const DetectRun good = RunDetect(stub_.get(), Requests(small, QuatOptions(), 100));
  ASSERT_TRUE(good.status.ok()) << good.status.error_message();
  EXPECT_EQ(good.response.orientation_samples(), 300u);
}

TEST_F(DetectTest, DescribeListsTheLimit) {
  grpc::ClientContext context;
  SetDeadline(&context);
  v1::DescribeResponse d;
  ASSERT_TRUE(stub_->Describe(&context, v1::DescribeRequest(), &d).ok());
  EXPECT_EQ(d.limits().max_detect_samples(), 1'000'000u);
}

TEST(DetectLimitsTest, MoreSamplesThanTheLimitIsResourceExhausted) {
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server =
      OrientdProcess::Start({"--max_detect_samples=1000"});
  ASSERT_TRUE(server.ok()) << server.status();
  auto stub = v1::OrientService::NewStub((*server)->NewChannel());
  DetectRun run = RunDetect(stub.get(), Requests(Euroc(), QuatOptions(), 400));
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(run.status.error_message(), HasSubstr("--max_detect_samples"));
  Log small = Euroc();
  small.q.resize(4 * 1000);
  small.q_ns.resize(1000);
  small.accel.resize(3 * 1000);
  small.gyro.resize(3 * 1000);
  small.imu_ns.resize(1000);
  run = RunDetect(stub.get(), Requests(small, QuatOptions(), 400));
  EXPECT_TRUE(run.status.ok()) << run.status.error_message();  // exactly at the limit
}

TEST(DetectLimitsTest, DetectCountsAgainstMaxStreamsAndEndsWhenIdle) {
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server =
      OrientdProcess::Start({"--max_streams=1", "--stream_idle_timeout=2s"});
  ASSERT_TRUE(server.ok()) << server.status();
  auto stub = v1::OrientService::NewStub((*server)->NewChannel());
  // An open Detect that sends options and then nothing: it holds the one slot …
  grpc::ClientContext idle_context;
  SetDeadline(&idle_context);
  v1::DetectResponse idle_response;
  auto idle = stub->Detect(&idle_context, &idle_response);
  v1::DetectRequest first;
  *first.mutable_options() = QuatOptions();
  ASSERT_TRUE(idle->Write(first));
  // … so a second call is refused while the first is open (given time to arrive).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const DetectRun second = RunDetect(stub.get(), Requests(Euroc(), QuatOptions(), 4096));
  EXPECT_EQ(second.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(second.status.error_message(), HasSubstr("--max_streams"));
  // … until the idle timeout ends it, naming the flag.
  const grpc::Status ended = idle->Finish();
  EXPECT_EQ(ended.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_THAT(ended.error_message(), HasSubstr("--stream_idle_timeout"));
  // Then the slot is free again.
  bool answered = false;
  for (int attempt = 0; attempt < 50 && !answered; ++attempt) {
    const DetectRun again = RunDetect(stub.get(), Requests(Euroc(), QuatOptions(), 4096));
    answered = again.status.ok();
    if (!answered) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(answered);
}

}  // namespace
}  // namespace orient::server_testing

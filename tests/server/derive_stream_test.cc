// Derived angular velocity and mean resampling (docs/conventions.md §9) through the real orientd:
// outputs one behind, the end-of-stream response, refusals, Describe, and two real flights —
// EuRoC V1_02's ground truth against its own gyroscope, and a PX4 log against its own rates.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/stream.h"
#include "orient/v1/orient_service.grpc.pb.h"
#include "tests/server/orientd_process.h"
#include "tests/server/test_util.h"

namespace orient::server_testing {
namespace {

using ::Eigen::AngleAxisd;
using ::Eigen::Quaterniond;
using ::Eigen::Vector3d;
using ::testing::HasSubstr;

constexpr int64_t kMs = 1000000;

class DeriveStreamTest : public OrientdTest {};

v1::ConvertStreamRequest Request(uint64_t sequence, const std::vector<double>& values,
                                 const std::vector<int64_t>& times, absl::string_view from = "",
                                 absl::string_view to = "") {
  v1::ConvertStreamRequest r;
  r.set_sequence(sequence);
  if (!from.empty()) *r.mutable_from() = TextSpec(from);
  if (!to.empty()) *r.mutable_to() = TextSpec(to);
  r.mutable_batch()->mutable_values()->Add(values.begin(), values.end());
  r.mutable_batch()->mutable_timestamps_ns()->Add(times.begin(), times.end());
  return r;
}

// Requests of `per_batch` samples each, the first with the specs and `options`.
std::vector<v1::ConvertStreamRequest> Requests(const std::vector<double>& values,
                                               const std::vector<int64_t>& times, size_t per_batch,
                                               absl::string_view from, absl::string_view to,
                                               const v1::StreamOptions& options = {}) {
  const size_t width = values.size() / times.size();
  std::vector<v1::ConvertStreamRequest> out;
  for (size_t lo = 0; lo < times.size(); lo += per_batch) {
    const size_t hi = std::min(times.size(), lo + per_batch);
    out.push_back(
        Request(100 + out.size(),
                std::vector<double>(values.begin() + lo * width, values.begin() + hi * width),
                std::vector<int64_t>(times.begin() + lo, times.begin() + hi),
                out.empty() ? from : "", out.empty() ? to : ""));
  }
  *out[0].mutable_options() = options;
  return out;
}

// Every output of a stream run, in order, with each output's response index.
struct Outputs {
  int width = 0;
  std::vector<double> values;
  std::vector<int64_t> times;
  std::vector<v1::DerivedStatus> derived;

  Vector3d Rate(size_t i, int offset) const {
    const double* r = &values[i * width + offset];
    return Vector3d(r[0], r[1], r[2]);
  }
};

Outputs Collect(const StreamRun& run, int width) {
  Outputs o;
  o.width = width;
  for (const v1::ConvertStreamResponse& r : run.responses) {
    const v1::BatchResult& b = r.result();
    EXPECT_EQ(b.values_size(), static_cast<int>(b.output_count()) * width);
    EXPECT_EQ(b.timestamps_ns_size(), static_cast<int>(b.output_count()));
    o.values.insert(o.values.end(), b.values().begin(), b.values().end());
    o.times.insert(o.times.end(), b.timestamps_ns().begin(), b.timestamps_ns().end());
    for (const int d : b.derived_status()) o.derived.push_back(static_cast<v1::DerivedStatus>(d));
  }
  return o;
}

// The in-process core on the same batches, Finish included: what the server must send.
std::vector<double> CoreReference(const std::vector<v1::ConvertStreamRequest>& requests,
                                  absl::string_view from, absl::string_view to,
                                  const StreamOptions& options) {
  absl::StatusOr<Converter> c = Converter::Create(from, to);
  EXPECT_TRUE(c.ok()) << c.status();
  absl::StatusOr<StreamConverter> s = StreamConverter::Create(*c, options);
  EXPECT_TRUE(s.ok()) << s.status();
  std::vector<double> all;
  StreamOutput out;
  for (const v1::ConvertStreamRequest& r : requests) {
    const std::vector<double> v(r.batch().values().begin(), r.batch().values().end());
    const std::vector<int64_t> t(r.batch().timestamps_ns().begin(),
                                 r.batch().timestamps_ns().end());
    EXPECT_TRUE(s->Process(v, t, &out).ok());
    all.insert(all.end(), out.values.begin(), out.values.end());
  }
  s->Finish(&out);
  all.insert(all.end(), out.values.begin(), out.values.end());
  return all;
}

::testing::AssertionResult SameValues(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) {
    return ::testing::AssertionFailure() << a.size() << " values vs " << b.size();
  }
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i]) != std::isnan(b[i]) || std::fabs(a[i] - b[i]) > kValueTolerance) {
      return ::testing::AssertionFailure() << "value " << i << ": " << a[i] << " vs " << b[i];
    }
  }
  return ::testing::AssertionSuccess();
}

// A turn about a precessing axis (constant angular acceleration about x, x turning about z).
Quaterniond Turning(double t) {
  return Quaterniond(AngleAxisd(1.5 * t, Vector3d::UnitZ())) *
         Quaterniond(AngleAxisd(0.5 * t + t * t, Vector3d::UnitX()));
}
Vector3d TurningBodyRate(double t) {
  const Quaterniond rx(AngleAxisd(0.5 * t + t * t, Vector3d::UnitX()));
  return (0.5 + 2 * t) * Vector3d::UnitX() + rx.conjugate() * Vector3d(0, 0, 1.5);
}

void TurningSamples(int n, std::vector<double>* q, std::vector<int64_t>* t) {
  for (int i = 0; i < n; ++i) {
    t->push_back(5000 * kMs + i * 10 * kMs + (i % 2) * 2 * kMs);  // steps of 12 and 8 ms
    const Quaterniond x = Turning(static_cast<double>(t->back()) * 1e-9 - 5);
    q->insert(q->end(), {x.w(), x.x(), x.y(), x.z()});
  }
}

TEST_F(DeriveStreamTest, OutputsComeOneBehindAndTheLastInTheEndOfStreamResponse) {
  std::vector<double> q;
  std::vector<int64_t> t;
  TurningSamples(15, &q, &t);
  const char* kTo = "quat+angvel:body:derived";
  const std::vector<v1::ConvertStreamRequest> requests = Requests(q, t, 5, "quat", kTo);
  const StreamRun run = RunStream(stub_.get(), requests);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), 4u);  // three answers and the end of stream
  const std::vector<int> counts = {4, 5, 5, 1};
  for (size_t r = 0; r < 4; ++r) {
    const v1::ConvertStreamResponse& resp = run.responses[r];
    EXPECT_EQ(resp.result().output_count(), static_cast<uint32_t>(counts[r])) << r;
    EXPECT_EQ(resp.result().derived_status_size(), counts[r]) << r;
    EXPECT_EQ(resp.end_of_stream(), r == 3) << r;
    EXPECT_EQ(resp.sequence(), r < 3 ? 100 + r : 102) << r;  // the end: the last request's
    EXPECT_EQ(resp.result().sample_count(), r < 3 ? 5u : 0u) << r;
  }
  const Outputs o = Collect(run, 7);
  EXPECT_EQ(o.times, t);
  ASSERT_EQ(o.derived.size(), 15u);
  EXPECT_EQ(o.derived.front(), v1::DERIVED_STATUS_UNAVAILABLE);
  EXPECT_EQ(o.derived.back(), v1::DERIVED_STATUS_ONE_SIDED);
  for (size_t i = 1; i + 1 < 15; ++i) {
    EXPECT_EQ(o.derived[i], v1::DERIVED_STATUS_CENTRED) << i;
    EXPECT_LT((o.Rate(i, 4) - TurningBodyRate(static_cast<double>(t[i]) * 1e-9 - 5)).norm(), 1e-3)
        << i;
  }
  EXPECT_TRUE(std::isnan(o.values[4]));
  EXPECT_TRUE(SameValues(o.values, CoreReference(requests, "quat", kTo, {})));
  const v1::StreamSummary& s = run.responses.back().summary();
  EXPECT_EQ(s.samples_in(), 15);
  EXPECT_EQ(s.samples_out(), 15);
  EXPECT_EQ(s.derived_one_sided(), 1);
  EXPECT_EQ(s.derived_unavailable(), 1);
  EXPECT_EQ(run.responses[2].summary().derived_one_sided(), 0);  // not before the end
}

TEST_F(DeriveStreamTest, BadSamplesAndGapsAreFlaggedPerOutput) {
  std::vector<double> q;
  std::vector<int64_t> t;
  TurningSamples(10, &q, &t);
  q[4 * 3] = std::nan("");                            // sample 3
  for (size_t i = 7; i < 10; ++i) t[i] += 200 * kMs;  // a gap before sample 7
  v1::StreamOptions options;
  options.set_max_gap_ns(50 * kMs);
  const StreamRun run = RunStream(
      stub_.get(), Requests(q, t, 4, "quat@ned", "ypr:deg+angvel:world:derived:deg@ros", options));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  const Outputs o = Collect(run, 6);
  EXPECT_EQ(o.times, t);
  using S = v1::DerivedStatus;
  const S u = v1::DERIVED_STATUS_UNAVAILABLE, c = v1::DERIVED_STATUS_CENTRED;
  EXPECT_EQ(o.derived, (std::vector<S>{u, c, u, u, u, c, u, u, c, v1::DERIVED_STATUS_ONE_SIDED}));
  for (int k = 0; k < 6; ++k) EXPECT_TRUE(std::isnan(o.values[3 * 6 + k])) << k;  // the bad row
  EXPECT_EQ(run.responses[0].result().errors_size(), 1);
  int gaps = 0;
  for (const auto& r : run.responses) gaps += r.gaps_size();
  EXPECT_EQ(gaps, 1);
  EXPECT_EQ(run.responses.back().summary().derived_unavailable(), 5);
  EXPECT_EQ(run.responses.back().summary().errors(), 1);
}

TEST_F(DeriveStreamTest, AStreamWithNothingPendingGetsNoExtraResponse) {
  std::vector<double> q;
  std::vector<int64_t> t;
  TurningSamples(12, &q, &t);
  v1::StreamOptions slerp;
  slerp.set_resample_hz(50);
  for (const v1::StreamOptions& options : {v1::StreamOptions(), slerp}) {
    const StreamRun run = RunStream(stub_.get(), Requests(q, t, 4, "quat", "ypr", options));
    ASSERT_TRUE(run.status.ok()) << run.status.error_message();
    ASSERT_EQ(run.responses.size(), 3u) << options.DebugString();
    for (const auto& r : run.responses) {
      EXPECT_FALSE(r.end_of_stream());
      EXPECT_EQ(r.result().derived_status_size(), 0);
    }
  }
}

TEST_F(DeriveStreamTest, MeanResamplingAnswersTheLastWindowAtTheEnd) {
  std::vector<double> q;
  std::vector<int64_t> t;
  TurningSamples(40, &q, &t);  // 5.000 … 5.392 s
  v1::StreamOptions options;
  options.set_resample_hz(20);
  options.set_resample_method(v1::RESAMPLE_METHOD_MEAN);
  const std::vector<v1::ConvertStreamRequest> requests =
      Requests(q, t, 16, "quat", "quat", options);
  const StreamRun run = RunStream(stub_.get(), requests);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), 4u);
  const v1::ConvertStreamResponse& end = run.responses.back();
  EXPECT_TRUE(end.end_of_stream());
  EXPECT_EQ(end.result().output_count(), 1u);
  ASSERT_EQ(end.result().timestamps_ns_size(), 1);
  EXPECT_EQ(end.result().timestamps_ns(0), 5400 * kMs);  // window [5.375, 5.425) s
  const Outputs o = Collect(run, 4);
  std::vector<int64_t> grid;
  for (int64_t k = 100; k <= 108; ++k) grid.push_back(k * 50 * kMs);
  EXPECT_EQ(o.times, grid);
  StreamOptions core;
  core.resample_hz = 20;
  core.resample_method = ResampleMethod::kMean;
  EXPECT_TRUE(SameValues(o.values, CoreReference(requests, "quat", "quat", core)));
  // Each mean lies between its window's samples: near the motion at the grid time.
  for (size_t i = 0; i < grid.size(); ++i) {
    const Quaterniond m(o.values[4 * i], o.values[4 * i + 1], o.values[4 * i + 2],
                        o.values[4 * i + 3]);
    EXPECT_LT(m.angularDistance(Turning(static_cast<double>(grid[i]) * 1e-9 - 5)), 0.06) << i;
  }
  EXPECT_EQ(end.summary().samples_out(), 9);
}

TEST_F(DeriveStreamTest, UnaryConvertRefusesADerivedItem) {
  v1::ConvertRequest request;
  *request.mutable_from() = TextSpec("quat");
  *request.mutable_to() = TextSpec("quat+angvel:body:derived");
  for (const double v : {1.0, 0.0, 0.0, 0.0}) request.mutable_batch()->add_values(v);
  request.mutable_batch()->mutable_timestamps_ns()->Add(1);
  v1::ConvertResponse response;
  grpc::ClientContext context;
  SetDeadline(&context);
  const grpc::Status status = stub_->Convert(&context, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("derived"));
}

TEST_F(DeriveStreamTest, MeanWithoutResampleHzIsRefusedNamingTheOption) {
  v1::StreamOptions options;
  options.set_resample_method(v1::RESAMPLE_METHOD_MEAN);
  const StreamRun run =
      RunStream(stub_.get(), Requests({1, 0, 0, 0}, {1}, 1, "quat", "quat", options));
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("options.resample_method"));
  EXPECT_TRUE(run.responses.empty());
}

TEST_F(DeriveStreamTest, DerivedStreamWithoutTimestampsIsRefused) {
  v1::ConvertStreamRequest r = Request(1, {1, 0, 0, 0}, {}, "quat", "quat+angvel:body:derived");
  const StreamRun run = RunStream(stub_.get(), {r});
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("timestamps_ns"));
}

TEST_F(DeriveStreamTest, DescribeListsResampleMethodsAndTheDerivedOption) {
  v1::DescribeResponse d;
  grpc::ClientContext context;
  SetDeadline(&context);
  ASSERT_TRUE(stub_->Describe(&context, v1::DescribeRequest(), &d).ok());
  ASSERT_EQ(d.resample_methods_size(), 2);
  EXPECT_EQ(d.resample_methods(0).name(), "slerp");
  EXPECT_EQ(d.resample_methods(0).method(), v1::RESAMPLE_METHOD_SLERP);
  EXPECT_TRUE(d.resample_methods(0).is_default());
  EXPECT_EQ(d.resample_methods(1).name(), "mean");
  EXPECT_EQ(d.resample_methods(1).method(), v1::RESAMPLE_METHOD_MEAN);
  EXPECT_FALSE(d.resample_methods(1).is_default());
  EXPECT_FALSE(d.resample_methods(1).description().empty());
  int derivable = 0;
  for (const v1::ItemKindInfo& k : d.item_kinds()) {
    const bool has_option =
        std::find(k.options().begin(), k.options().end(), "derived") != k.options().end();
    EXPECT_EQ(k.derivable(), k.name() == "angvel") << k.name();
    EXPECT_EQ(has_option, k.name() == "angvel") << k.name();
    derivable += k.derivable();
  }
  EXPECT_EQ(derivable, 1);
}

// ---------------------------------------------------------------------------------------
// Real flights.
// ---------------------------------------------------------------------------------------

// Derives body rates from (t, q) through the server: outputs with their status.
Outputs DeriveThroughServer(v1::OrientService::Stub* stub, const std::vector<int64_t>& t,
                            const std::vector<double>& q, absl::string_view from,
                            absl::string_view to) {
  const StreamRun run = RunStream(stub, Requests(q, t, 500, from, to));
  EXPECT_TRUE(run.status.ok()) << run.status.error_message();
  EXPECT_TRUE(!run.responses.empty() && run.responses.back().end_of_stream());
  Outputs o = Collect(run, 7);
  EXPECT_EQ(o.times, t);
  return o;
}

Vector3d Log(const Quaterniond& q) {
  const AngleAxisd a(q.w() < 0 ? Quaterniond(-q.coeffs()) : q);
  return a.angle() * a.axis();
}

// The plain backward difference at each sample (the later one): the usual bug, for contrast.
std::vector<Vector3d> BackwardRates(const std::vector<int64_t>& t, const std::vector<double>& q) {
  std::vector<Vector3d> out(t.size(), Vector3d::Constant(std::nan("")));
  for (size_t i = 1; i < t.size(); ++i) {
    const Quaterniond a(q[4 * i - 4], q[4 * i - 3], q[4 * i - 2], q[4 * i - 1]);
    const Quaterniond b(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]);
    out[i] = Log(a.normalized().conjugate() * b.normalized()) /
             (static_cast<double>(t[i] - t[i - 1]) * 1e-9);
  }
  return out;
}

// RMS per axis of the differences.
Vector3d Rms(const std::vector<Vector3d>& d) {
  Vector3d s = Vector3d::Zero();
  for (const Vector3d& x : d) s += x.cwiseProduct(x);
  return (s / static_cast<double>(d.size())).cwiseSqrt();
}

// Linear interpolation of per-sample rates r (valid from index 1 to n − 2) at time x.
Vector3d RateAt(const std::vector<int64_t>& t, const std::vector<Vector3d>& r, int64_t x) {
  const size_t b = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), x) - t.begin());
  const size_t a = b - 1;
  const double f = static_cast<double>(x - t[a]) / static_cast<double>(t[b] - t[a]);
  return r[a] + f * (r[b] - r[a]);
}

// EuRoC V1_02: q_RS is the IMU (S) to Vicon world (R), scalar first; the body rate derived from
// it, interpolated to the gyroscope's times, against the gyroscope minus the ground truth's own
// bias estimate (b_w_RS_S, IMU axes). Measured: 0.021 / 0.047 / 0.031 rad/s RMS, against a
// backward difference's 0.026 / 0.055 / 0.044 (z turns fastest, to 2.2 rad/s).
TEST_F(DeriveStreamTest, EurocGroundTruthRatesMatchItsGyroscope) {
  const Csv gt = ReadCsv(ORIENT_TEST_EXAMPLE_DATA "/euroc_v102_gt.csv");
  const Csv imu = ReadCsv(ORIENT_TEST_DATA "/euroc_v102_imu.csv");
  ASSERT_EQ(gt.rows.size(), 3340u);
  ASSERT_EQ(imu.rows.size(), 7999u);
  const std::vector<int64_t>& t = gt.stamps;
  std::vector<double> q;
  for (const auto& row : gt.rows) q.insert(q.end(), {row[4], row[5], row[6], row[7]});
  const Outputs o = DeriveThroughServer(stub_.get(), t, q, "quat", "quat+angvel:body:derived");
  ASSERT_EQ(o.derived.size(), t.size());
  std::vector<Vector3d> centred(t.size());
  for (size_t i = 0; i < t.size(); ++i) centred[i] = o.Rate(i, 4);
  const std::vector<Vector3d> backward = BackwardRates(t, q);
  std::vector<Vector3d> dc, db;
  for (size_t j = 0; j < imu.rows.size(); ++j) {
    const int64_t x = imu.stamps[j];
    if (x <= t[1] || x >= t[t.size() - 2]) continue;  // centred rates only
    const Vector3d gyro(imu.rows[j][1], imu.rows[j][2], imu.rows[j][3]);
    const size_t b = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), x) - t.begin());
    const std::vector<double>& g = gt.rows[b - 1];
    const Vector3d measured = gyro - Vector3d(g[11], g[12], g[13]);  // bias: constant here
    dc.push_back(RateAt(t, centred, x) - measured);
    db.push_back(RateAt(t, backward, x) - measured);
  }
  ASSERT_GT(dc.size(), 7700u);  // about 39 s at 200 Hz
  const Vector3d c = Rms(dc), b = Rms(db);
  std::printf(
      "FIGURE euroc centred RMS %.4f %.4f %.4f rad/s, backward %.4f %.4f %.4f rad/s, %zu "
      "gyro samples\n",
      c.x(), c.y(), c.z(), b.x(), b.y(), b.z(), dc.size());
  EXPECT_LT(c.x(), 0.03);
  EXPECT_LT(c.y(), 0.055);
  EXPECT_LT(c.z(), 0.04);
  EXPECT_GT(b.z(), 1.25 * c.z());  // the lag shows on the fastest axis
  for (int k = 0; k < 3; ++k) EXPECT_LT(c[k], b[k]) << k;
}

// PX4: `quat@ned` (FRD body to NED) derived to FRD body rates, against the log's own
// rollspeed/pitchspeed/yawspeed (its filtered gyroscope) at the same times. Measured: 0.0090 /
// 0.0092 / 0.0062 rad/s RMS; the backward difference 0.0139 / 0.0114 / 0.0091.
TEST_F(DeriveStreamTest, Px4DerivedBodyRatesMatchTheLogsOwnRates) {
  const Csv csv = ReadCsv(ORIENT_TEST_EXAMPLE_DATA "/px4_x21_attitude.csv");
  const std::vector<std::vector<double>>& rows = csv.rows;
  ASSERT_EQ(rows.size(), 6461u);
  std::vector<int64_t> t;
  std::vector<double> q;
  for (size_t i = 0; i < rows.size(); ++i) {
    t.push_back(csv.stamps[i] * 1000);  // µs since boot
    q.insert(q.end(), {rows[i][4], rows[i][5], rows[i][6], rows[i][7]});
  }
  const Outputs o =
      DeriveThroughServer(stub_.get(), t, q, "quat@ned", "quat+angvel:body:derived@ned");
  const std::vector<Vector3d> backward = BackwardRates(t, q);
  std::vector<Vector3d> dc, db;
  for (size_t i = 1; i + 1 < t.size(); ++i) {
    EXPECT_EQ(o.derived[i], v1::DERIVED_STATUS_CENTRED) << i;
    const Vector3d logged(rows[i][1], rows[i][2], rows[i][3]);
    dc.push_back(o.Rate(i, 4) - logged);
    db.push_back(backward[i] - logged);
  }
  const Vector3d c = Rms(dc), b = Rms(db);
  std::printf("FIGURE px4 centred RMS %.4f %.4f %.4f rad/s, backward %.4f %.4f %.4f rad/s\n", c.x(),
              c.y(), c.z(), b.x(), b.y(), b.z());
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(c[k], 0.012) << k;
    EXPECT_LT(c[k], b[k]) << k;
  }
}

}  // namespace
}  // namespace orient::server_testing

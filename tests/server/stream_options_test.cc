// ConvertStream's per-stream state against the real orientd: StreamOptions (continuous,
// resample_hz, max_gap_ns), timestamp order, gaps, the running summary, and that two streams'
// state never mixes.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/v1/orient_service.grpc.pb.h"
#include "tests/server/orientd_process.h"
#include "tests/server/test_util.h"

namespace orient::server_testing {
namespace {

using ::testing::HasSubstr;

// Slerp of two samples on one great circle reproduces the analytic rotation to rounding.
constexpr double kExactTolerance = 1e-12;
constexpr double kPi = 3.14159265358979323846;

class StreamOptionsTest : public OrientdTest {};

struct Options {
  bool continuous = false;
  double resample_hz = 0;
  int64_t max_gap_ns = 0;
};

// Options{continuous, resample_hz, max_gap_ns} without C++20's designated initializers.
Options Make(bool continuous, double resample_hz = 0, int64_t max_gap_ns = 0) {
  Options o;
  o.continuous = continuous;
  o.resample_hz = resample_hz;
  o.max_gap_ns = max_gap_ns;
  return o;
}

// A request numbered `sequence` with packed values and timestamps; specs and options only on
// the first.
v1::ConvertStreamRequest Request(uint64_t sequence, const std::vector<double>& values,
                                 const std::vector<int64_t>& times = {},
                                 absl::string_view from = "", absl::string_view to = "",
                                 const Options* options = nullptr) {
  v1::ConvertStreamRequest r;
  r.set_sequence(sequence);
  if (!from.empty()) *r.mutable_from() = TextSpec(from);
  if (!to.empty()) *r.mutable_to() = TextSpec(to);
  if (options != nullptr) {
    r.mutable_options()->set_continuous(options->continuous);
    r.mutable_options()->set_resample_hz(options->resample_hz);
    r.mutable_options()->set_max_gap_ns(options->max_gap_ns);
  }
  r.mutable_batch()->mutable_values()->Add(values.begin(), values.end());
  r.mutable_batch()->mutable_timestamps_ns()->Add(times.begin(), times.end());
  return r;
}

// Splits samples (width values each) into requests of `per` samples.
std::vector<v1::ConvertStreamRequest> Requests(const std::vector<double>& values,
                                               const std::vector<int64_t>& times, int width,
                                               int per, absl::string_view from,
                                               absl::string_view to, const Options& options) {
  std::vector<v1::ConvertStreamRequest> out;
  const int n = static_cast<int>(values.size()) / width;
  for (int start = 0, seq = 1; start < n; start += per, ++seq) {
    const int end = std::min(n, start + per);
    std::vector<double> v(values.begin() + start * width, values.begin() + end * width);
    std::vector<int64_t> t;
    if (!times.empty()) t.assign(times.begin() + start, times.begin() + end);
    out.push_back(start == 0 ? Request(seq, v, t, from, to, &options) : Request(seq, v, t));
  }
  return out;
}

// Every response's values, gimbal flags and timestamps, joined.
struct Joined {
  std::vector<double> values;
  std::vector<bool> gimbal;
  std::vector<int64_t> times;
};
Joined Join(const StreamRun& run) {
  Joined j;
  for (const v1::ConvertStreamResponse& r : run.responses) {
    j.values.insert(j.values.end(), r.result().values().begin(), r.result().values().end());
    j.gimbal.insert(j.gimbal.end(), r.result().gimbal_lock().begin(),
                    r.result().gimbal_lock().end());
    j.times.insert(j.times.end(), r.result().timestamps_ns().begin(),
                   r.result().timestamps_ns().end());
  }
  return j;
}

using Quat = std::array<double, 4>;  // w x y z

Quat Normalized(Quat q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& c : q) c /= n;
  return q;
}

// The rotation angle from a to b, robust for small angles: 2·atan2(|vec(a*·b)|, |w(a*·b)|).
double Angle(const Quat& a, const Quat& b) {
  const double w = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const double x = a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2];
  const double y = a[0] * b[2] + a[1] * b[3] - a[2] * b[0] - a[3] * b[1];
  const double z = a[0] * b[3] - a[1] * b[2] + a[2] * b[1] - a[3] * b[0];
  return 2 * std::atan2(std::sqrt(x * x + y * y + z * z), std::abs(w));
}

Quat At(const std::vector<double>& v, size_t i) {
  return {v[4 * i], v[4 * i + 1], v[4 * i + 2], v[4 * i + 3]};
}

TEST_F(StreamOptionsTest, SignFlippingInputStaysContinuous) {
  // A turn about z through 720°, every other sample sent negated: canonical quaternions flip
  // sign at 180° and with every negated input; continuous ones never do.
  std::vector<double> in;
  constexpr int kN = 400;
  for (int i = 0; i < kN; ++i) {
    const double half = 0.5 * (4 * kPi * i / (kN - 1));
    const double s = i % 2 == 0 ? 1 : -1;
    in.insert(in.end(), {s * std::cos(half), 0, 0, s * std::sin(half)});
  }
  for (bool continuous : {false, true}) {
    SCOPED_TRACE(continuous ? "continuous" : "canonical");
    Options o = Make(continuous, 0, 0);
    StreamRun run = RunStream(stub_.get(), Requests(in, {}, 4, 37, "quat", "quat", o));
    ASSERT_TRUE(run.status.ok()) << run.status.error_message();
    const Joined j = Join(run);
    ASSERT_EQ(j.values.size(), in.size());
    int flips = 0;
    for (int i = 1; i < kN; ++i) {
      const Quat a = At(j.values, i - 1), b = At(j.values, i);
      const double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
      flips += dot < 0;
      if (!continuous) {
        EXPECT_GE(b[0], 0) << "sample " << i;  // canonical: w ≥ 0
      }
    }
    if (continuous) {
      EXPECT_EQ(flips, 0);
    } else {
      EXPECT_GT(flips, 0);
    }
  }
}

TEST_F(StreamOptionsTest, YawSweepingThroughPlusMinus180Unwraps) {
  // Yaw from 150° to 570° (through ±180° twice) in 0.5° steps, pitch 10°, roll −20°.
  std::vector<double> in;
  for (double yaw = 150; yaw <= 570; yaw += 0.5) in.insert(in.end(), {yaw, 10, -20});
  const int n = static_cast<int>(in.size() / 3);
  Options o = Make(true, 0, 0);
  StreamRun run = RunStream(stub_.get(), Requests(in, {}, 3, 100, "ypr:deg", "ypr:deg", o));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  const Joined j = Join(run);
  ASSERT_EQ(j.values.size(), in.size());
  for (int i = 0; i < n; ++i) {
    // The unwrapped yaw is the input yaw itself (the first sample, 150°, is canonical).
    EXPECT_NEAR(j.values[3 * i], in[3 * i], 1e-9) << "sample " << i;
    EXPECT_NEAR(j.values[3 * i + 1], 10, 1e-9) << "sample " << i;
    EXPECT_NEAR(j.values[3 * i + 2], -20, 1e-9) << "sample " << i;
  }
  // Without continuous the same stream stays in (−180, 180] and jumps by 360°.
  StreamRun plain = RunStream(stub_.get(), Requests(in, {}, 3, 100, "ypr:deg", "ypr:deg", {}));
  ASSERT_TRUE(plain.status.ok());
  const Joined p = Join(plain);
  double biggest = 0;
  for (int i = 1; i < n; ++i)
    biggest = std::max(biggest, std::abs(p.values[3 * i] - p.values[3 * (i - 1)]));
  EXPECT_GT(biggest, 359);
}

TEST_F(StreamOptionsTest, StreamThroughGimbalLockHasNoJumps) {
  // Pitch from 80° over 90° to 100° in 1° steps at yaw 30°, roll 10°: the rotation moves
  // smoothly; canonical angles flip yaw and roll by 180° past the lock, continuous ones do not,
  // and the locked sample is flagged (its roll held, yaw taking the rest).
  std::vector<double> in;
  for (int pitch = 80; pitch <= 100; ++pitch) in.insert(in.end(), {30.0, double(pitch), 10.0});
  const int n = static_cast<int>(in.size() / 3);
  Options o = Make(true, 0, 0);
  StreamRun run = RunStream(stub_.get(), Requests(in, {}, 3, 4, "ypr:deg", "ypr:deg", o));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  const Joined j = Join(run);
  ASSERT_EQ(j.gimbal.size(), static_cast<size_t>(n));
  EXPECT_TRUE(j.gimbal[10]);  // pitch exactly 90°
  int locked = 0;
  for (int i = 0; i < n; ++i) locked += j.gimbal[i];
  for (int i = 1; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_LT(std::abs(j.values[3 * i + a] - j.values[3 * (i - 1) + a]), 1.5)
          << "sample " << i << " angle " << a;
    }
  }
  EXPECT_NEAR(j.values[3 * 10 + 2], 10, 1e-6);  // roll held through the lock
  EXPECT_EQ(run.responses.back().summary().gimbal_locked(), locked);

  StreamRun plain = RunStream(stub_.get(), Requests(in, {}, 3, 4, "ypr:deg", "ypr:deg", {}));
  ASSERT_TRUE(plain.status.ok());
  const Joined p = Join(plain);
  EXPECT_GT(std::abs(p.values[3 * 11] - p.values[3 * 9]), 90);  // the canonical flip
}

TEST_F(StreamOptionsTest, ResamplingAConstantRateRotationIsExactOnTheGrid) {
  // q(t) = rotation about a fixed unit axis by ω·t; irregular input times over 2 s, output at
  // 100 Hz: every grid point in range, each equal to the analytic rotation.
  const double axis[3] = {0.48, -0.6, 0.64};
  const double omega = 1.3;  // rad/s
  auto analytic = [&](int64_t t_ns) {
    const double half = 0.5 * omega * (static_cast<double>(t_ns) * 1e-9);
    return Quat{std::cos(half), std::sin(half) * axis[0], std::sin(half) * axis[1],
                std::sin(half) * axis[2]};
  };
  std::vector<double> in;
  std::vector<int64_t> times;
  int64_t t = 3'000'001;  // not on the grid
  uint64_t lcg = 12345;
  while (t < 2'000'000'000) {
    times.push_back(t);
    const Quat q = analytic(t);
    in.insert(in.end(), q.begin(), q.end());
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    t += 3'000'000 + static_cast<int64_t>((lcg >> 33) % 20'000'000);  // 3–23 ms
  }
  Options o = Make(false, 100, 0);
  StreamRun run = RunStream(stub_.get(), Requests(in, times, 4, 16, "quat", "quat", o));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  const Joined j = Join(run);
  ASSERT_EQ(j.values.size(), 4 * j.times.size());
  // Grid: k·10 ms, from the first at or after the first input to the last at or before the
  // last input.
  const int64_t first_k = (times.front() + 9'999'999) / 10'000'000;
  const int64_t last_k = times.back() / 10'000'000;
  ASSERT_EQ(static_cast<int64_t>(j.times.size()), last_k - first_k + 1);
  for (size_t i = 0; i < j.times.size(); ++i) {
    ASSERT_EQ(j.times[i], (first_k + static_cast<int64_t>(i)) * 10'000'000);
    const Quat want = analytic(j.times[i]);
    const Quat got = At(j.values, i);
    const double sign =
        got[0] * want[0] + got[1] * want[1] + got[2] * want[2] + got[3] * want[3] < 0 ? -1 : 1;
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(sign * got[c], want[c], kExactTolerance) << "grid " << j.times[i] << " c " << c;
    }
  }
  int64_t sample_count = 0, output_count = 0;
  for (const auto& r : run.responses) {
    sample_count += r.result().sample_count();
    output_count += r.result().output_count();
    EXPECT_EQ(r.result().output_count(), r.result().timestamps_ns_size());
  }
  EXPECT_EQ(sample_count, static_cast<int64_t>(times.size()));
  EXPECT_EQ(output_count, static_cast<int64_t>(j.times.size()));
  const v1::StreamSummary& s = run.responses.back().summary();
  EXPECT_EQ(s.samples_in(), static_cast<int64_t>(times.size()));
  EXPECT_EQ(s.samples_out(), output_count);
  EXPECT_EQ(s.errors(), 0);
  EXPECT_EQ(s.gaps(), 0);
}

TEST_F(StreamOptionsTest, GapsAndOutOfOrderSamplesAreReportedAndTheStreamGoesOn) {
  // Times (ms): 0 10 20 | 15 (before 20) 20 (equal) 30 | 500 (a gap over 100 ms) 510.
  auto ms = [](int64_t v) { return v * 1'000'000; };
  std::vector<double> id = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  Options o = Make(false, 0, ms(100));
  std::vector<v1::ConvertStreamRequest> requests = {
      Request(1, id, {ms(0), ms(10), ms(20)}, "quat", "ypr", &o),
      Request(2, id, {ms(15), ms(20), ms(30)}),
      Request(3, {1, 0, 0, 0, 1, 0, 0, 0}, {ms(500), ms(510)}),
  };
  StreamRun run = RunStream(stub_.get(), requests);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), 3u);
  const v1::BatchResult& second = run.responses[1].result();
  ASSERT_EQ(second.errors_size(), 2);
  EXPECT_EQ(second.errors(0).index(), 0u);
  EXPECT_EQ(second.errors(0).code(), v1::SAMPLE_ERROR_CODE_TIMESTAMP_OUT_OF_ORDER);
  EXPECT_THAT(second.errors(0).message(), HasSubstr("5000000 ns before"));
  EXPECT_EQ(second.errors(1).index(), 1u);
  EXPECT_EQ(second.errors(1).code(), v1::SAMPLE_ERROR_CODE_TIMESTAMP_OUT_OF_ORDER);
  EXPECT_TRUE(std::isnan(second.values(0)));
  EXPECT_EQ(second.values(6), 0);  // the third sample converted
  EXPECT_THAT(second.timestamps_ns(), ::testing::ElementsAre(ms(15), ms(20), ms(30)));
  EXPECT_EQ(run.responses[0].gaps_size(), 0);
  EXPECT_EQ(run.responses[1].gaps_size(), 0);
  ASSERT_EQ(run.responses[2].gaps_size(), 1);
  EXPECT_EQ(run.responses[2].gaps(0).from_ns(), ms(30));
  EXPECT_EQ(run.responses[2].gaps(0).to_ns(), ms(500));
  EXPECT_EQ(run.responses[2].gaps(0).skipped_grid_points(), 0);
  EXPECT_EQ(run.responses[2].result().errors_size(), 0);
  // The summary: running totals on every response.
  EXPECT_EQ(run.responses[0].summary().samples_in(), 3);
  const v1::StreamSummary& s = run.responses[2].summary();
  EXPECT_EQ(s.samples_in(), 8);
  EXPECT_EQ(s.samples_out(), 8);
  EXPECT_EQ(s.errors(), 2);
  ASSERT_EQ(s.errors_by_code_size(), 1);
  EXPECT_EQ(s.errors_by_code(0).code(), v1::SAMPLE_ERROR_CODE_TIMESTAMP_OUT_OF_ORDER);
  EXPECT_EQ(s.errors_by_code(0).count(), 2);
  EXPECT_EQ(s.gaps(), 1);
}

TEST_F(StreamOptionsTest, ResamplingNeverCrossesAGap) {
  // 100 Hz over inputs at 0..50 ms, then 400..450 ms with max_gap 100 ms: the grid points in
  // (50, 400) ms are skipped and reported, none invented.
  auto ms = [](int64_t v) { return v * 1'000'000; };
  std::vector<double> in;
  std::vector<int64_t> times;
  for (int64_t t : {0, 7, 19, 33, 50, 400, 404, 431, 450}) {
    times.push_back(ms(t));
    in.insert(in.end(), {1, 0, 0, 0});
  }
  Options o = Make(false, 100, ms(100));
  StreamRun run = RunStream(stub_.get(), Requests(in, times, 4, 3, "quat", "quat", o));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  const Joined j = Join(run);
  std::vector<int64_t> want;
  for (int64_t t = 0; t <= 50; t += 10) want.push_back(ms(t));
  for (int64_t t = 400; t <= 450; t += 10) want.push_back(ms(t));
  EXPECT_EQ(j.times, want);
  int gaps = 0;
  for (const auto& r : run.responses) {
    for (const v1::StreamGap& g : r.gaps()) {
      ++gaps;
      EXPECT_EQ(g.from_ns(), ms(50));
      EXPECT_EQ(g.to_ns(), ms(400));
      EXPECT_EQ(g.skipped_grid_points(), 34);  // 60 … 390 ms
    }
  }
  EXPECT_EQ(gaps, 1);
  EXPECT_EQ(run.responses.back().summary().skipped_grid_points(), 34);
  EXPECT_EQ(run.responses.back().summary().samples_out(), static_cast<int64_t>(want.size()));
}

TEST_F(StreamOptionsTest, ResamplingARealLogStaysBetweenTheBracketingSamples) {
  // The PX4 attitude log (client/examples/data), microsecond times, at 100 Hz: every output
  // lies on the shorter arc between the two input samples that bracket it.
  std::ifstream f(std::string(ORIENT_TEST_EXAMPLE_DATA) + "/px4_x21_attitude.csv");
  ASSERT_TRUE(f.good());
  std::string line;
  std::getline(f, line);
  std::vector<double> in;
  std::vector<int64_t> times;
  while (std::getline(f, line)) {
    std::vector<std::string> v = absl::StrSplit(line, ',');
    ASSERT_EQ(v.size(), 8u);
    int64_t us;
    ASSERT_TRUE(absl::SimpleAtoi(v[0], &us));
    times.push_back(us * 1000);
    for (int c = 4; c < 8; ++c) {
      double x;
      ASSERT_TRUE(absl::SimpleAtod(v[c], &x));
      in.push_back(x);
    }
  }
  ASSERT_GT(times.size(), 1000u);
  Options o = Make(false, 100, 0);
  StreamRun run = RunStream(stub_.get(), Requests(in, times, 4, 500, "quat@ned", "quat@ned", o));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  const Joined j = Join(run);
  ASSERT_GT(j.times.size(), 100u);
  size_t b = 0;
  for (size_t i = 0; i < j.times.size(); ++i) {
    const int64_t t = j.times[i];
    ASSERT_EQ(t % 10'000'000, 0);
    while (times[b] < t) ++b;  // the first input at or after t
    const size_t a = times[b] == t ? b : b - 1;
    const Quat qa = Normalized(At(in, a)), qb = Normalized(At(in, b)), qo = At(j.values, i);
    EXPECT_LE(Angle(qa, qo) + Angle(qo, qb), Angle(qa, qb) + 1e-12)
        << "grid " << t << " between inputs " << a << " and " << b;
  }
  EXPECT_EQ(run.responses.back().summary().samples_in(), static_cast<int64_t>(times.size()));
}

TEST_F(StreamOptionsTest, TwoConcurrentStreamsWithDifferentOptionsDoNotMix) {
  // The same yaw sweep through ±180° with irregular times, on two streams at once: one
  // continuous and resampled at 50 Hz, one plain. Each must equal the same stream run alone.
  std::vector<double> in;
  std::vector<int64_t> times;
  for (int i = 0; i < 3000; ++i) {
    in.insert(in.end(), {150.0 + 0.2 * i, 5, -3});
    times.push_back(1'000'000'000 + int64_t{i} * 7'000'000 + (i % 3) * 1'000'000);
  }
  Options a_opt = Make(true, 50);
  Options b_opt{};
  const auto a_req = Requests(in, times, 3, 20, "ypr:deg", "ypr:deg", a_opt);
  const auto b_req = Requests(in, times, 3, 20, "ypr:deg", "ypr:deg", b_opt);
  const Joined a_alone = Join(RunStream(stub_.get(), a_req));
  const Joined b_alone = Join(RunStream(stub_.get(), b_req));
  for (int round = 0; round < 3; ++round) {
    StreamRun a_run, b_run;
    std::thread ta([&] { a_run = RunStream(stub_.get(), a_req); });
    std::thread tb([&] { b_run = RunStream(stub_.get(), b_req); });
    ta.join();
    tb.join();
    ASSERT_TRUE(a_run.status.ok()) << a_run.status.error_message();
    ASSERT_TRUE(b_run.status.ok()) << b_run.status.error_message();
    const Joined a = Join(a_run), b = Join(b_run);
    EXPECT_EQ(a.times, a_alone.times);
    EXPECT_EQ(a.values, a_alone.values);
    EXPECT_EQ(b.times, b_alone.times);
    EXPECT_EQ(b.values, b_alone.values);
    EXPECT_EQ(b.times, times);
    EXPECT_GT(*std::max_element(a.values.begin(), a.values.end()), 180);  // unwrapped
    EXPECT_LE(*std::max_element(b.values.begin(), b.values.end()), 180);  // canonical
  }
}

TEST_F(StreamOptionsTest, SpecChangeKeepsTheGridAndRestartsContinuity) {
  auto ms = [](int64_t v) { return v * 1'000'000; };
  Options o = Make(true, 100, 0);
  std::vector<v1::ConvertStreamRequest> requests = {
      Request(1, {1, 0, 0, 0, 1, 0, 0, 0}, {ms(0), ms(25)}, "quat", "ypr:deg", &o),
      Request(2, {1, 0, 0, 0, 1, 0, 0, 0}, {ms(31), ms(52)}, "", "rpy:deg"),
  };
  StreamRun run = RunStream(stub_.get(), requests);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), 2u);
  EXPECT_THAT(run.responses[0].result().timestamps_ns(), ::testing::ElementsAre(0, ms(10), ms(20)));
  // 30 ms lies before the new conversion's first sample: skipped, not invented, not repeated.
  EXPECT_THAT(run.responses[1].result().timestamps_ns(), ::testing::ElementsAre(ms(40), ms(50)));
  EXPECT_EQ(run.responses[1].conversion().to(), "rpy:deg");
  EXPECT_EQ(run.responses[1].summary().skipped_grid_points(), 1);
}

TEST_F(StreamOptionsTest, BadOptionsEndTheStreamWithInvalidArgument) {
  {
    Options o = Make(false, -5, 0);
    StreamRun run = RunStream(stub_.get(), {Request(1, {1, 0, 0, 0}, {1}, "quat", "quat", &o)});
    EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(run.status.error_message(), HasSubstr("options"));
    EXPECT_THAT(run.status.error_message(), HasSubstr("options.resample_hz: -5 is not 0 (off)"));
  }
  {
    Options o = Make(false, 0, -1);
    StreamRun run = RunStream(stub_.get(), {Request(1, {}, {}, "quat", "quat", &o)});
    EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(run.status.error_message(),
                HasSubstr("options.max_gap_ns: -1 is not 0 (no limit) or more"));
  }
  {
    // Resampling without timestamps names what is missing.
    Options o = Make(false, 10, 0);
    StreamRun run =
        RunStream(stub_.get(), {Request(1, {}, {}, "quat", "quat", &o), Request(2, {1, 0, 0, 0})});
    EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(run.status.error_message(), HasSubstr("request sequence 2"));
    EXPECT_THAT(run.status.error_message(), HasSubstr("batch.timestamps_ns"));
    EXPECT_THAT(run.status.error_message(), HasSubstr("resample"));
    EXPECT_EQ(run.responses.size(), 1u);
  }
  {
    // Options on a later request.
    Options o = Make(true, 0, 0);
    StreamRun run = RunStream(stub_.get(), {Request(1, {1, 0, 0, 0}, {}, "quat", "quat"),
                                            Request(2, {1, 0, 0, 0}, {}, "", "", &o)});
    EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(run.status.error_message(), HasSubstr("first request only"));
    EXPECT_EQ(run.responses.size(), 1u);
  }
}

}  // namespace
}  // namespace orient::server_testing

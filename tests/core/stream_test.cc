// Tests of slerp.h, continuity.h and stream.h: the per-stream state of docs/conventions.md §7.
#include "orient/core/stream.h"

#include <cmath>
#include <memory>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/continuity.h"
#include "orient/core/slerp.h"
#include "tests/testing/matchers.h"
#include "tests/testing/random.h"

namespace orient {
namespace {

using ::orient::testing::IsOk;
using ::orient::testing::kRoundTripTol;
using ::orient::testing::QuatNear;
using ::orient::testing::SeededRandom;
using ::orient::testing::StatusIs;

// Resampling a constant-rate rotation must reproduce it to this (docs/conventions.md §7).
constexpr double kAnalyticTol = 1e-12;
constexpr int64_t kSecond = 1000000000;

Quaternion AboutAxis(double ax, double ay, double az, double angle) {
  const double n = std::sqrt(ax * ax + ay * ay + az * az);
  return *Quaternion::FromWxyz(std::cos(angle / 2), std::sin(angle / 2) * ax / n,
                               std::sin(angle / 2) * ay / n, std::sin(angle / 2) * az / n);
}

Quaternion FromValues(const std::vector<double>& v, size_t sample) {
  return *Quaternion::FromWxyz(v[4 * sample], v[4 * sample + 1], v[4 * sample + 2],
                               v[4 * sample + 3]);
}

StreamOptions Continuous() {
  StreamOptions o;
  o.continuous = true;
  return o;
}
StreamOptions Resampled(double hz, int64_t max_gap_ns = 0) {
  StreamOptions o;
  o.resample_hz = hz;
  o.max_gap_ns = max_gap_ns;
  return o;
}
StreamOptions MaxGap(int64_t max_gap_ns) {
  StreamOptions o;
  o.max_gap_ns = max_gap_ns;
  return o;
}
StreamOptions NegativeRate() {
  StreamOptions o;
  o.resample_hz = -1;
  return o;
}

StreamConverter MakeStream(const char* from, const char* to, StreamOptions options) {
  absl::StatusOr<Converter> c = Converter::Create(from, to);
  EXPECT_THAT(c, IsOk());
  absl::StatusOr<StreamConverter> s = StreamConverter::Create(*c, options);
  EXPECT_THAT(s, IsOk());
  return *std::move(s);
}

TEST(Slerp, EndsAreExact) {
  SeededRandom rng(51);
  for (int i = 0; i < 1000; ++i) {
    const Quaternion a = rng.Rotation(), b = rng.Rotation();
    const Quaternion s0 = Slerp(a, b, 0), s1 = Slerp(a, b, 1);
    EXPECT_EQ(s0.wxyz(), a.wxyz());
    const double sign = a.Dot(b) < 0 ? -1 : 1;
    EXPECT_EQ(s1.w(), sign * b.w());
    EXPECT_EQ(s1.z(), sign * b.z());
  }
}

TEST(Slerp, MidpointIsHalfTheRotation) {
  SeededRandom rng(52);
  for (int i = 0; i < 1000; ++i) {
    const Quaternion a = rng.Rotation(), b = rng.Rotation();
    const Quaternion m = Slerp(a, b, 0.5);
    // Equal angles to both ends, and their sum is the whole angle.
    EXPECT_NEAR(AngleBetween(a, m), AngleBetween(m, b), kRoundTripTol);
    EXPECT_NEAR(AngleBetween(a, m) + AngleBetween(m, b), AngleBetween(a, b), kRoundTripTol);
  }
}

TEST(Slerp, TakesTheShorterArcAndTinyAnglesStayAccurate) {
  const Quaternion a = AboutAxis(0, 0, 1, 0.3);
  const Quaternion b = AboutAxis(0, 0, 1, 0.3 + 1e-9);
  const Quaternion minus_b = Quaternion::FromUnitWxyzUnchecked(-b.w(), -b.x(), -b.y(), -b.z());
  EXPECT_TRUE(QuatNear(Slerp(a, minus_b, 0.25), AboutAxis(0, 0, 1, 0.3 + 0.25e-9), 1e-15));
  EXPECT_GT(Slerp(a, minus_b, 0.25).Dot(a), 0);
}

TEST(Continuity, QuaternionSignFlipsAreRemoved) {
  // Canonical output flips sign when w crosses 0: a rotation about z sweeping through π.
  StreamConverter s = MakeStream("rotvec", "quat", Continuous());
  std::vector<double> in;
  for (int i = 0; i <= 100; ++i) {
    const double angle = 2.5 + 0.02 * i;  // through π at i ≈ 32
    in.insert(in.end(), {0, 0, angle});
  }
  StreamOutput out;
  ASSERT_THAT(s.Process(in, {}, &out), IsOk());
  ASSERT_EQ(out.output_count, 101);
  for (int i = 1; i <= 100; ++i) {
    double dot = 0;
    for (int k = 0; k < 4; ++k) dot += out.values[4 * i + k] * out.values[4 * (i - 1) + k];
    EXPECT_GT(dot, 0) << "sign flip at sample " << i;
    EXPECT_TRUE(QuatNear(FromValues(out.values, i), AboutAxis(0, 0, 1, 2.5 + 0.02 * i), 1e-14));
  }
  // Without `continuous` the canonical rule flips it (the test above can fail).
  StreamConverter plain = MakeStream("rotvec", "quat", {});
  ASSERT_THAT(plain.Process(in, {}, &out), IsOk());
  int flips = 0;
  for (int i = 1; i <= 100; ++i) {
    double dot = 0;
    for (int k = 0; k < 4; ++k) dot += out.values[4 * i + k] * out.values[4 * (i - 1) + k];
    flips += dot < 0;
  }
  EXPECT_EQ(flips, 1);
}

TEST(Continuity, YawThrough180Unwraps) {
  StreamConverter s = MakeStream("ypr:deg", "ypr:deg", Continuous());
  std::vector<double> in;
  for (int i = 0; i < 200; ++i) in.insert(in.end(), {170.0 + i * 0.5, 10, -20});
  StreamOutput out;
  ASSERT_THAT(s.Process(in, {}, &out), IsOk());
  for (int i = 0; i < 200; ++i) {
    EXPECT_NEAR(out.values[3 * i], 170.0 + i * 0.5, 1e-9) << i;
    EXPECT_NEAR(out.values[3 * i + 1], 10, 1e-9);
    EXPECT_NEAR(out.values[3 * i + 2], -20, 1e-9);
  }
}

TEST(Continuity, UnwrapsAcrossBatchesAndResetsOnSpecChange) {
  StreamConverter s = MakeStream("ypr:deg", "ypr:deg", Continuous());
  StreamOutput out;
  ASSERT_THAT(s.Process({179.0, 0, 0}, {}, &out), IsOk());
  ASSERT_THAT(s.Process({-179.0, 0, 0}, {}, &out), IsOk());
  EXPECT_NEAR(out.values[0], 181.0, 1e-9);
  ASSERT_TRUE(s.SetConverter(*Converter::Create("ypr:deg", "ypr:deg")).ok());
  ASSERT_THAT(s.Process({-178.0, 0, 0}, {}, &out), IsOk());
  EXPECT_NEAR(out.values[0], -178.0, 1e-9);  // afresh: canonical again
}

TEST(Continuity, PitchOverTheTopKeepsYawAndRollSteady) {
  // A pitch-up loop: intrinsic ZYX pitch from 80° to 100° (past the singularity at 90°).
  // Canonically yaw and roll jump by 180° at 90°; continuous keeps them and lets pitch pass 90°.
  StreamConverter loop = MakeStream("ypr:deg", "ypr:deg", Continuous());
  std::vector<double> in;
  for (int i = 0; i <= 40; ++i) {
    // Build the true rotation Rz(30)·Ry(80 + i/2)·Rx(10) through the quaternion path.
    const double pitch = 80.0 + i * 0.5;
    const absl::StatusOr<Quaternion> q = FromEuler(*EulerSequence::Parse("ZYX"), 30 * M_PI / 180,
                                                   pitch * M_PI / 180, 10 * M_PI / 180);
    const EulerResult canonical = ToEuler(*q, *EulerSequence::Parse("ZYX"));
    for (double a : canonical.angles) in.push_back(a * 180 / M_PI);
  }
  StreamOutput out;
  ASSERT_THAT(loop.Process(in, {}, &out), IsOk());
  for (int i = 0; i <= 40; ++i) {
    if (out.gimbal_lock[i]) continue;
    EXPECT_NEAR(out.values[3 * i], 30, 1e-6) << "yaw at sample " << i;
    EXPECT_NEAR(out.values[3 * i + 1], 80.0 + i * 0.5, 1e-6) << "pitch at sample " << i;
    EXPECT_NEAR(out.values[3 * i + 2], 10, 1e-6) << "roll at sample " << i;
  }
}

TEST(Continuity, GimbalLockHoldsTheThirdAngle) {
  // Through the lock itself: the third angle keeps its value instead of dropping to 0, and
  // every output is still the input rotation.
  for (bool intrinsic : {true, false}) {
    for (const EulerSequence& seq : EulerSequence::All(intrinsic)) {
      SCOPED_TRACE(seq.ToString());
      const std::string spec = "euler:" + seq.ToString();
      StreamConverter s = MakeStream(spec.c_str(), spec.c_str(), Continuous());
      const double singular = seq.proper() ? 0 : M_PI / 2;
      const double step = seq.proper() ? 1e-3 : -1e-3;
      std::vector<double> in;
      for (int i = -3; i <= 3; ++i) in.insert(in.end(), {0.4, singular + step * std::abs(i), 0.7});
      StreamOutput out;
      ASSERT_THAT(s.Process(in, {}, &out), IsOk());
      ASSERT_TRUE(out.gimbal_lock[3]);
      EXPECT_NEAR(out.values[3 * 3 + 2], out.values[3 * 2 + 2], 1e-9) << "third angle held";
      for (int i = 0; i < 7; ++i) {
        const Quaternion want = *FromEuler(seq, in[3 * i], in[3 * i + 1], in[3 * i + 2]);
        const Quaternion got =
            *FromEuler(seq, out.values[3 * i], out.values[3 * i + 1], out.values[3 * i + 2]);
        EXPECT_TRUE(QuatNear(got, want, 1e-9)) << "sample " << i;
        EXPECT_NEAR(out.values[3 * i + 2], 0.7, 1e-2) << "no jump in the third angle";
      }
    }
  }
}

TEST(StreamTimestamps, PassThroughAndOutOfOrderIsASampleError) {
  StreamConverter s = MakeStream("quat", "quat", {});
  StreamOutput out;
  const std::vector<double> in = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  const std::vector<int64_t> t = {100, 200, 150, 300};
  ASSERT_THAT(s.Process(in, t, &out), IsOk());
  EXPECT_EQ(out.timestamps_ns, t);
  ASSERT_EQ(out.input_status.size(), 4u);
  EXPECT_TRUE(out.input_status[1].ok());
  EXPECT_EQ(out.input_status[2].error, SampleError::kTimestampOutOfOrder);
  EXPECT_TRUE(std::isnan(out.values[8]));
  EXPECT_TRUE(out.input_status[3].ok());  // 300 follows 200, the last good one
  EXPECT_THAT(s.converter().SampleToStatus(out.input_status[2]),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "timestamp is 50 ns before the previous sample's"));
  EXPECT_EQ(s.summary().errors_by_kind[static_cast<int>(SampleError::kTimestampOutOfOrder)], 1);
  // Across batches too.
  ASSERT_THAT(s.Process({1, 0, 0, 0}, std::vector<int64_t>{300}, &out), IsOk());
  EXPECT_EQ(out.input_status[0].error, SampleError::kTimestampOutOfOrder);
}

TEST(StreamTimestamps, GapsAreReported) {
  StreamConverter s = MakeStream("quat", "quat", MaxGap(50));
  StreamOutput out;
  const std::vector<double> in(16, 0.5);
  ASSERT_THAT(s.Process(in, std::vector<int64_t>{0, 40, 200, 240}, &out), IsOk());
  ASSERT_EQ(out.gaps.size(), 1u);
  EXPECT_EQ(out.gaps[0].from_ns, 40);
  EXPECT_EQ(out.gaps[0].to_ns, 200);
  EXPECT_EQ(s.summary().gaps, 1);
  EXPECT_EQ(out.output_count, 4);
}

// An OutputSink over buffers of the test's own, as a server's response would be: records
// what Process asked for.
class SpanSink final : public OutputSink {
 public:
  Buffers Reserve(size_t outputs, int width, bool gimbal_flags, bool timestamps) override {
    ++reserves;
    values.assign(outputs * width, -7);  // every element must be overwritten
    flags.reset(new bool[outputs]);
    times.assign(timestamps ? outputs : 0, -7);
    flag_count = gimbal_flags ? outputs : 0;
    return {absl::MakeSpan(values), absl::MakeSpan(flags.get(), flag_count), absl::MakeSpan(times)};
  }
  int reserves = 0;
  std::vector<double> values;
  std::unique_ptr<bool[]> flags;
  size_t flag_count = 0;
  std::vector<int64_t> times;
};

TEST(StreamSink, MatchesConvertBatchAndKeepsTheStreamRules) {
  // Random Euler angles to matrices, with a NaN sample, one timestamp out of order and a gap:
  // the outputs written into the caller's buffers are ConvertBatch's values for the good
  // samples, with the stream's rules applied.
  SeededRandom rng(7);
  constexpr int kN = 300;  // several tiles and a partial one
  std::vector<double> in(3 * kN);
  std::vector<int64_t> t(kN);
  for (int i = 0; i < kN; ++i) {
    for (int k = 0; k < 3; ++k) in[3 * i + k] = rng.Uniform(-3, 3);
    t[i] = 1000 * i;
  }
  in[3 * 5] = std::nan("");
  t[40] = t[39];                                   // out of order
  for (int i = 200; i < kN; ++i) t[i] += 1000000;  // a 1 ms jump: a gap over 10 µs
  const absl::StatusOr<Converter> c = Converter::Create("euler:ZYX", "matrix");
  ASSERT_THAT(c, IsOk());
  std::vector<double> expected(9 * kN);
  std::vector<SampleStatus> expected_status(kN);
  ASSERT_THAT(c->ConvertBatch(in, absl::MakeSpan(expected), absl::MakeSpan(expected_status)),
              IsOk());

  StreamConverter s = MakeStream("euler:ZYX", "matrix", MaxGap(10000));
  SpanSink sink;
  BatchReport report;
  ASSERT_THAT(s.Process(in, t, &sink, &report), IsOk());
  EXPECT_EQ(sink.reserves, 1);
  EXPECT_EQ(sink.flag_count, 0u);  // a matrix carries no gimbal flag
  EXPECT_EQ(sink.times, t);
  const std::vector<double>& out = sink.values;
  const std::vector<SampleStatus>& status = report.input_status;
  ASSERT_EQ(status.size(), static_cast<size_t>(kN));
  for (int i = 0; i < kN; ++i) {
    if (i == 5 || i == 40) continue;
    ASSERT_TRUE(status[i].ok()) << i;
    for (int k = 0; k < 9; ++k) EXPECT_EQ(out[9 * i + k], expected[9 * i + k]) << i;
  }
  EXPECT_EQ(status[5].error, SampleError::kNonFinite);
  EXPECT_EQ(status[40].error, SampleError::kTimestampOutOfOrder);
  for (int k = 0; k < 9; ++k) EXPECT_TRUE(std::isnan(out[9 * 40 + k]));
  ASSERT_EQ(report.gaps.size(), 1u);
  EXPECT_EQ(report.gaps[0].from_ns, t[199]);
  EXPECT_EQ(report.gaps[0].to_ns, t[200]);
  EXPECT_EQ(report.counts.samples_in, kN);
  EXPECT_EQ(report.counts.errors(), 2);
  EXPECT_EQ(report.counts.errors_by_kind[static_cast<int>(SampleError::kNonFinite)], 1);
  EXPECT_EQ(report.counts.gaps, 1);
  EXPECT_EQ(s.summary().samples_in, kN);
  EXPECT_EQ(s.summary().errors(), 2);

  // Process into a StreamOutput, on a fresh stream, says the same.
  StreamConverter p = MakeStream("euler:ZYX", "matrix", MaxGap(10000));
  StreamOutput po;
  ASSERT_THAT(p.Process(in, t, &po), IsOk());
  ASSERT_EQ(po.values.size(), out.size());
  for (size_t i = 0; i < out.size(); ++i) {
    if (std::isnan(out[i])) {
      EXPECT_TRUE(std::isnan(po.values[i])) << i;
    } else {
      EXPECT_EQ(po.values[i], out[i]) << i;
    }
  }
  EXPECT_EQ(po.timestamps_ns, t);
  ASSERT_EQ(po.gaps.size(), 1u);
}

TEST(StreamSink, ResamplingWritesTheGridPointsWithTheirTimesAndFlags) {
  // 10 Hz from samples at 0 and 250 ms: grid points 0, 100, 200 ms (the last at 250 waits for
  // the next sample), each with its time; ypr outputs carry a gimbal flag each.
  StreamConverter s = MakeStream("quat", "ypr", Resampled(10));
  SpanSink sink;
  BatchReport report;
  const std::vector<double> q = {1, 0, 0, 0, 1, 0, 0, 0};
  ASSERT_THAT(s.Process(q, std::vector<int64_t>{0, 250000000}, &sink, &report), IsOk());
  EXPECT_EQ(sink.reserves, 1);
  EXPECT_EQ(sink.times, (std::vector<int64_t>{0, 100000000, 200000000}));
  EXPECT_EQ(sink.values.size(), 9u);
  EXPECT_EQ(sink.flag_count, 3u);
  for (size_t i = 0; i < sink.flag_count; ++i) EXPECT_FALSE(sink.flags[i]);
  EXPECT_EQ(report.input_status.size(), 2u);
  EXPECT_EQ(report.counts.samples_in, 2);
  EXPECT_EQ(report.counts.samples_out, 3);
  EXPECT_EQ(s.summary().samples_out, 3);
}

TEST(StreamBatch, BadSizesAreRejectedBeforeAnyStateChanges) {
  StreamConverter s = MakeStream("quat", "quat", Resampled(10));
  StreamOutput out;
  EXPECT_THAT(s.Process({1, 0, 0}, {}, &out),
              StatusIs(absl::StatusCode::kInvalidArgument, "whole number of samples of 4"));
  EXPECT_THAT(s.Process({1, 0, 0, 0}, std::vector<int64_t>{1, 2}, &out),
              StatusIs(absl::StatusCode::kInvalidArgument, "timestamps"));
  EXPECT_THAT(s.Process({1, 0, 0, 0}, {}, &out),
              StatusIs(absl::StatusCode::kInvalidArgument, "the stream resamples"));
  EXPECT_EQ(s.summary().samples_in, 0);
  EXPECT_THAT(ValidateStreamOptions(NegativeRate()),
              StatusIs(absl::StatusCode::kInvalidArgument, "resample_hz"));
  EXPECT_THAT(ValidateStreamOptions(MaxGap(-1)),
              StatusIs(absl::StatusCode::kInvalidArgument, "max_gap_ns"));
}

TEST(Resample, ConstantRateRotationIsReproducedOnTheGrid) {
  // ω = 0.7 rad/s about a fixed axis, sampled irregularly; output at exactly 100 Hz.
  const double omega = 0.7;
  StreamConverter s = MakeStream("quat", "quat", Resampled(100));
  SeededRandom rng(53);
  std::vector<double> in;
  std::vector<int64_t> t;
  int64_t now = 1700000000 * kSecond + 3;  // an epoch-sized clock, not on the grid
  for (int i = 0; i < 500; ++i) {
    now += static_cast<int64_t>(rng.Uniform(2e6, 30e6));  // 2–30 ms apart
    t.push_back(now);
    const Quaternion q = AboutAxis(1, 2, 3, omega * ((now % (100 * kSecond)) * 1e-9));
    in.insert(in.end(), {q.w(), q.x(), q.y(), q.z()});
  }
  StreamOutput out;
  ASSERT_THAT(s.Process(in, t, &out), IsOk());
  ASSERT_GT(out.output_count, 500);
  for (int i = 0; i < out.output_count; ++i) {
    const int64_t tk = out.timestamps_ns[i];
    ASSERT_EQ(tk % 10000000, 0) << "grid time " << tk;  // multiples of 10 ms exactly
    if (i > 0) {
      ASSERT_EQ(tk - out.timestamps_ns[i - 1], 10000000);
    }
    ASSERT_GE(tk, t.front());
    ASSERT_LE(tk, t.back());
    const Quaternion want = AboutAxis(1, 2, 3, omega * ((tk % (100 * kSecond)) * 1e-9));
    ASSERT_TRUE(QuatNear(FromValues(out.values, i), want, kAnalyticTol)) << "at " << tk;
  }
  EXPECT_EQ(s.summary().samples_out, out.output_count);
}

TEST(Resample, SplitBatchesGiveTheSameOutputs) {
  SeededRandom rng(54);
  std::vector<double> in;
  std::vector<int64_t> t;
  int64_t now = 0;
  for (int i = 0; i < 300; ++i) {
    now += static_cast<int64_t>(rng.Uniform(1e6, 20e6));
    t.push_back(now);
    const Quaternion q = rng.Rotation();
    in.insert(in.end(), {q.w(), q.x(), q.y(), q.z()});
  }
  StreamConverter whole = MakeStream("quat", "ypr", Resampled(60));
  StreamOutput all;
  ASSERT_THAT(whole.Process(in, t, &all), IsOk());
  StreamConverter parts = MakeStream("quat", "ypr", Resampled(60));
  std::vector<double> values;
  std::vector<int64_t> times;
  for (size_t start = 0; start < t.size(); start += 7) {
    const size_t n = std::min<size_t>(7, t.size() - start);
    StreamOutput out;
    ASSERT_THAT(parts.Process(absl::MakeConstSpan(in).subspan(4 * start, 4 * n),
                              absl::MakeConstSpan(t).subspan(start, n), &out),
                IsOk());
    values.insert(values.end(), out.values.begin(), out.values.end());
    times.insert(times.end(), out.timestamps_ns.begin(), out.timestamps_ns.end());
  }
  EXPECT_EQ(times, all.timestamps_ns);
  EXPECT_EQ(values, all.values);
}

TEST(Resample, NeverAcrossAGap) {
  StreamConverter s = MakeStream("quat", "quat", Resampled(10, kSecond));
  StreamOutput out;
  const std::vector<double> in(16, 0.5);
  // 0 s, 0.5 s, then a 3 s gap, then 3.55 s.
  ASSERT_THAT(
      s.Process(in, std::vector<int64_t>{0, kSecond / 2, 7 * kSecond / 2, 71 * kSecond / 20}, &out),
      IsOk());
  // Grid: 0, 0.1 … 0.5 (6 points); 0.6 … 3.4 are inside the gap (29 points, skipped);
  // 3.5 lands on a sample; 3.55 ends before 3.6.
  ASSERT_EQ(out.gaps.size(), 1u);
  EXPECT_EQ(out.gaps[0].skipped_grid_points, 29);
  EXPECT_EQ(out.output_count, 7);
  EXPECT_EQ(out.timestamps_ns.back(), 7 * kSecond / 2);
  EXPECT_EQ(s.summary().skipped_grid_points, 29);
}

TEST(Resample, OutputStaysBetweenTheBracketingInputs) {
  SeededRandom rng(55);
  StreamConverter s = MakeStream("quat", "quat", Resampled(100));
  std::vector<double> in;
  std::vector<int64_t> t;
  int64_t now = 12345;
  Quaternion q = rng.Rotation();
  for (int i = 0; i < 400; ++i) {
    now += static_cast<int64_t>(rng.Uniform(3e6, 25e6));
    t.push_back(now);
    q = q * AboutAxis(rng.Uniform(-1, 1), rng.Uniform(-1, 1), 1, rng.Uniform(0, 0.2));
    in.insert(in.end(), {q.w(), q.x(), q.y(), q.z()});
  }
  StreamOutput out;
  ASSERT_THAT(s.Process(in, t, &out), IsOk());
  size_t j = 0;
  for (int i = 0; i < out.output_count; ++i) {
    const int64_t tk = out.timestamps_ns[i];
    while (j + 1 < t.size() && t[j + 1] < tk) ++j;
    const Quaternion a = FromValues(in, j), b = FromValues(in, j + 1);
    const Quaternion o = FromValues(out.values, i);
    EXPECT_LE(AngleBetween(a, o) + AngleBetween(o, b), AngleBetween(a, b) + 1e-12);
  }
}

}  // namespace
}  // namespace orient

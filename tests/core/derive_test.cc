// Derived angular velocity (docs/conventions.md §9): StreamConverter with `angvel:AXES:derived`
// against analytic motions computed here with Eigen — its order of accuracy with even and
// PX4-like uneven steps, the half-sample lag of a plain backward difference, frames, units,
// flags, batching and resampling.
#include "internal/derive.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/convert.h"
#include "orient/core/stream.h"
#include "tests/testing/matchers.h"
#include "tests/testing/oracle.h"
#include "tests/testing/random.h"

namespace orient {
namespace {

using ::Eigen::AngleAxisd;
using ::Eigen::Quaterniond;
using ::Eigen::Vector3d;
using ::orient::testing::IsOk;
using ::orient::testing::MakeTestFrame;
using ::orient::testing::SeededRandom;
using ::orient::testing::StatusIs;
using ::orient::testing::TriadMatrix;

constexpr int64_t kMs = 1000000;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A rate that is exact in theory (a quadratic rotation vector) comes out to rounding: the
// rotation vectors are ~1e-2 rad with relative error 1e-16, divided by steps of ~1e-2 s.
constexpr double kExactTol = 1e-9;
// Frame changes and units permute and scale the same numbers: to rounding.
constexpr double kSameTol = 1e-12;

// ---------------------------------------------------------------------------------------
// Analytic motions, in Eigen.
// ---------------------------------------------------------------------------------------

// q(t) = q0 ⊗ Rz(Ω·t) ⊗ Rx(θ(t)), θ = w0·t + α·t²/2: constant angular acceleration about x,
// whose axis precesses about z at Ω (Ω = 0: a fixed axis). Body rate
// ω_b = θ'·x̂ + Rx(θ)ᵀ·Ω·ẑ; world rate R(t)·ω_b.
struct Motion {
  double w0 = 0.5, alpha = 2.0, precession = 0.0;
  Quaterniond q0 = Quaterniond(AngleAxisd(0.7, Vector3d(1, -2, 3).normalized()));

  double Theta(double t) const { return w0 * t + alpha * t * t / 2; }
  Quaterniond Q(double t) const {
    return q0 * Quaterniond(AngleAxisd(precession * t, Vector3d::UnitZ())) *
           Quaterniond(AngleAxisd(Theta(t), Vector3d::UnitX()));
  }
  Vector3d BodyRate(double t) const {
    const Quaterniond rx(AngleAxisd(Theta(t), Vector3d::UnitX()));
    return (w0 + alpha * t) * Vector3d::UnitX() + rx.conjugate() * (precession * Vector3d::UnitZ());
  }
  Vector3d WorldRate(double t) const { return Q(t) * BodyRate(t); }
};

// Sample times in ns: even steps of `step`, or alternating 0.8·step and 1.2·step (PX4's 8 and
// 12 ms at step 10 ms), from t = 0 up to `end`.
std::vector<int64_t> Times(int64_t step, bool uneven, int64_t end) {
  std::vector<int64_t> t = {0};
  while (t.back() < end) {
    const bool short_step = t.size() % 2 == 1;
    t.push_back(t.back() + (uneven ? (short_step ? step * 4 / 5 : step * 6 / 5) : step));
  }
  return t;
}

double Seconds(int64_t ns) { return static_cast<double>(ns) * 1e-9; }

std::vector<double> QuatValues(const Motion& m, const std::vector<int64_t>& times) {
  std::vector<double> v;
  for (const int64_t t : times) {
    const Quaterniond q = m.Q(Seconds(t));
    v.insert(v.end(), {q.w(), q.x(), q.y(), q.z()});
  }
  return v;
}

// The rotation vector of q along the shorter arc.
Vector3d Log(const Quaterniond& q) {
  const AngleAxisd a(q.w() < 0 ? Quaterniond(-q.coeffs()) : q);
  return a.angle() * a.axis();
}

// The plain backward difference, the common bug: log(q_{k−1}⁻¹ q_k) / (t_k − t_{k−1}).
Vector3d BackwardRate(const Quaterniond& prev, double t_prev, const Quaterniond& q, double t) {
  return Log(prev.conjugate() * q) / (t - t_prev);
}

// The centred quadratic estimate of §9, written here from its formula.
Vector3d CentredRate(const Quaterniond& a, double ta, const Quaterniond& k, double tk,
                     const Quaterniond& b, double tb) {
  const double t1 = ta - tk, t2 = tb - tk;
  const Vector3d r1 = Log(k.conjugate() * a), r2 = Log(k.conjugate() * b);
  return (t2 * t2 * r1 - t1 * t1 * r2) / (t1 * t2 * (t2 - t1));
}

// ---------------------------------------------------------------------------------------
// Running a stream.
// ---------------------------------------------------------------------------------------

struct Outputs {
  int width = 0;
  std::vector<double> values;
  std::vector<int64_t> times;
  std::vector<DerivedStatus> derived;
  std::vector<SampleStatus> input_status;
  std::vector<Gap> gaps;
  StreamSummary summary;
  int finish_outputs = 0;  // outputs that came from Finish

  const double* Row(size_t i) const { return &values[i * width]; }
  Vector3d Rate(size_t i, int offset = 4) const {
    return Vector3d(Row(i)[offset], Row(i)[offset + 1], Row(i)[offset + 2]);
  }
  Quaterniond Quat(size_t i) const {
    return Quaterniond(Row(i)[0], Row(i)[1], Row(i)[2], Row(i)[3]);
  }
};

void Append(const StreamOutput& out, Outputs* run) {
  run->values.insert(run->values.end(), out.values.begin(), out.values.end());
  run->times.insert(run->times.end(), out.timestamps_ns.begin(), out.timestamps_ns.end());
  run->derived.insert(run->derived.end(), out.derived.begin(), out.derived.end());
  run->input_status.insert(run->input_status.end(), out.input_status.begin(),
                           out.input_status.end());
  run->gaps.insert(run->gaps.end(), out.gaps.begin(), out.gaps.end());
}

// Converts `values` at `times` in batches that start at `cuts` (sorted, in (0, n)), then
// finishes the stream.
Outputs RunStream(const std::string& from, const std::string& to, StreamOptions options,
                  const std::vector<double>& values, const std::vector<int64_t>& times,
                  const std::vector<size_t>& cuts = {}) {
  Outputs run;
  absl::StatusOr<Converter> c = Converter::Create(from, to);
  EXPECT_THAT(c, IsOk()) << from << " -> " << to;
  if (!c.ok()) return run;
  absl::StatusOr<StreamConverter> s = StreamConverter::Create(*c, options);
  EXPECT_THAT(s, IsOk());
  if (!s.ok()) return run;
  run.width = c->output_width();
  const size_t in_width = static_cast<size_t>(c->input_width());
  std::vector<size_t> bounds = {0};
  bounds.insert(bounds.end(), cuts.begin(), cuts.end());
  bounds.push_back(times.size());
  StreamOutput out;
  for (size_t b = 0; b + 1 < bounds.size(); ++b) {
    const size_t lo = bounds[b], hi = bounds[b + 1];
    EXPECT_THAT(s->Process(absl::MakeConstSpan(values).subspan(lo * in_width, (hi - lo) * in_width),
                           absl::MakeConstSpan(times).subspan(lo, hi - lo), &out),
                IsOk());
    EXPECT_EQ(out.output_count * run.width, static_cast<int>(out.values.size()));
    Append(out, &run);
  }
  EXPECT_TRUE(s->has_pending() || times.empty() || options.resample_hz > 0);
  s->Finish(&out);
  run.finish_outputs = out.output_count;
  Append(out, &run);
  EXPECT_FALSE(s->has_pending());
  run.summary = s->summary();
  return run;
}

// The largest |ω_est − ω_true| over centred outputs in [lo, hi] s, and over all of them.
struct Accuracy {
  double centred = 0;            // the stream's centred estimate
  double backward = 0;           // the backward difference, reported at the later sample
  double backward_midpoint = 0;  // the same, against the truth half a step earlier
};

Accuracy Measure(const Motion& m, int64_t step, bool uneven) {
  const std::vector<int64_t> t = Times(step, uneven, 2000 * kMs);
  const Outputs run = RunStream("quat", "quat+angvel:body:derived", {}, QuatValues(m, t), t);
  Accuracy a;
  EXPECT_EQ(run.times, t);
  for (size_t i = 1; i < t.size(); ++i) {
    const double ti = Seconds(t[i]);
    if (ti < 0.1 || ti > 1.9) continue;  // the same span at every step
    EXPECT_EQ(run.derived[i], DerivedStatus::kCentred) << i;
    a.centred = std::max(a.centred, (run.Rate(i) - m.BodyRate(ti)).norm());
    const double tp = Seconds(t[i - 1]);
    const Vector3d back = BackwardRate(m.Q(tp), tp, m.Q(ti), ti);
    a.backward = std::max(a.backward, (back - m.BodyRate(ti)).norm());
    a.backward_midpoint = std::max(a.backward_midpoint, (back - m.BodyRate((tp + ti) / 2)).norm());
  }
  return a;
}

// Prints a figure for docs/conventions.md §9 (collected into the lead's notes by hand).
void Figure(const std::string& line) { std::printf("FIGURE %s\n", line.c_str()); }

// ---------------------------------------------------------------------------------------
// Accuracy.
// ---------------------------------------------------------------------------------------

// About a fixed axis with constant angular acceleration the rotation vector relative to any
// sample is exactly quadratic in time, so the centred estimate is exact, even steps or not;
// a backward difference is exactly the rate at the midpoint, α·h/2 behind at the later sample.
TEST(DerivedRate, FixedAxisConstantAccelerationIsExactAndBackwardLagsHalfAStep) {
  const Motion m;  // α = 2 rad/s²
  for (const bool uneven : {false, true}) {
    const Accuracy a = Measure(m, 10 * kMs, uneven);
    EXPECT_LT(a.centred, kExactTol) << "uneven " << uneven;
    EXPECT_LT(a.backward_midpoint, kExactTol) << "uneven " << uneven;
    // Even: α·h/2 = 0.01 rad/s; uneven: up to α·12 ms/2 = 0.012 rad/s.
    EXPECT_NEAR(a.backward, m.alpha * (uneven ? 0.012 : 0.010) / 2, 1e-9) << "uneven " << uneven;
    Figure(absl::StrFormat(
        "fixed axis, alpha 2 rad/s^2, %s: centred max error %.2e rad/s, backward %.2e rad/s "
        "(vs truth at the midpoint %.2e)",
        uneven ? "steps 8/12 ms" : "steps 10 ms", a.centred, a.backward, a.backward_midpoint));
  }
}

// About a precessing axis r‴ ≠ 0: the centred error is −(t1·t2/6)·r‴, second order — halving
// the step quarters it, with uneven steps too — while the backward difference's is first order.
TEST(DerivedRate, PrecessingAxisIsSecondOrderWithEvenAndUnevenSteps) {
  Motion m;
  m.precession = 1.5;  // rad/s about z; the body rate reaches about 4.7 rad/s
  for (const bool uneven : {false, true}) {
    const Accuracy coarse = Measure(m, 10 * kMs, uneven);
    const Accuracy fine = Measure(m, 5 * kMs, uneven);
    const Accuracy finer = Measure(m, 2500 * 1000, uneven);
    const double r1 = coarse.centred / fine.centred, r2 = fine.centred / finer.centred;
    EXPECT_NEAR(r1, 4, 0.2) << "uneven " << uneven;
    EXPECT_NEAR(r2, 4, 0.2) << "uneven " << uneven;
    EXPECT_NEAR(coarse.backward / fine.backward, 2, 0.15) << "uneven " << uneven;
    // The lag dominates the backward difference: far worse at the later sample than at the
    // midpoint it actually estimates, and far worse than the centred estimate.
    EXPECT_GT(coarse.backward, 10 * coarse.backward_midpoint);
    EXPECT_GT(coarse.backward, 20 * coarse.centred);
    Figure(absl::StrFormat(
        "precessing axis (alpha 2 rad/s^2, precession 1.5 rad/s), %s: centred max error "
        "%.3e / %.3e / %.3e rad/s at steps h, h/2, h/4 (ratios %.2f, %.2f); backward at the "
        "later sample %.3e / %.3e (ratio %.2f), backward vs midpoint truth %.3e",
        uneven ? "steps 8/12 ms (h = 10 ms mean)" : "steps h = 10 ms", coarse.centred, fine.centred,
        finer.centred, r1, r2, coarse.backward, fine.backward, coarse.backward / fine.backward,
        coarse.backward_midpoint));
  }
}

// The world rate is R·ω_body, against the analytic world rate.
TEST(DerivedRate, WorldRateIsTheBodyRateTurnedByTheSample) {
  Motion m;
  m.precession = 1.5;
  const std::vector<int64_t> t = Times(10 * kMs, /*uneven=*/true, 1000 * kMs);
  const std::vector<double> q = QuatValues(m, t);
  const Outputs body = RunStream("quat", "quat+angvel:body:derived", {}, q, t);
  const Outputs world = RunStream("quat", "quat+w=angvel:world:derived", {}, q, t);
  ASSERT_EQ(world.times.size(), t.size());
  for (size_t i = 1; i + 1 < t.size(); ++i) {
    EXPECT_LT((world.Rate(i) - world.Quat(i) * body.Rate(i)).norm(), kSameTol) << i;
    EXPECT_LT((world.Rate(i) - m.WorldRate(Seconds(t[i]))).norm(), 1e-3) << i;
  }
}

TEST(DerivedRate, DegreesPerSecondAreRadiansScaled) {
  Motion m;
  m.precession = 1.5;
  const std::vector<int64_t> t = Times(10 * kMs, /*uneven=*/false, 300 * kMs);
  const std::vector<double> q = QuatValues(m, t);
  const Outputs rad = RunStream("quat", "ypr:deg+angvel:body:derived", {}, q, t);
  const Outputs deg = RunStream("quat", "ypr:deg+angvel:body:derived:deg", {}, q, t);
  ASSERT_EQ(deg.width, 6);
  ASSERT_EQ(deg.values.size(), rad.values.size());
  for (size_t i = 1; i < t.size(); ++i) {
    EXPECT_LT((deg.Rate(i, 3) - rad.Rate(i, 3) * 180 / M_PI).norm(), 1e-9) << i;
    EXPECT_LT((rad.Rate(i, 3) - m.BodyRate(Seconds(t[i]))).norm(), 2e-3) << i;
  }
}

// Deriving in `to`'s frame equals deriving in ned and then changing frame: body rates by
// det(C_b)·C_b, world rates by det(C_w)·C_w (C from the triads, here), left-handed included.
TEST(DerivedRate, DerivationCommutesWithTheFrameChange) {
  Motion m;
  m.precession = 1.5;
  const std::vector<int64_t> t = Times(10 * kMs, /*uneven=*/true, 300 * kMs);
  const std::vector<double> q = QuatValues(m, t);
  const testing::TestFrame ned = MakeTestFrame("ned");
  for (const char* axes : {"body", "world"}) {
    const std::string item = absl::StrCat("+angvel:", axes, ":derived");
    const Outputs in_ned = RunStream("quat@ned", "quat" + item + "@ned", {}, q, t);
    for (const char* frame : {"ros", "ros_optical", "unity", "unreal", "direct3d", "NWU/FLU"}) {
      SCOPED_TRACE(absl::StrCat(axes, " @", frame));
      const testing::TestFrame to = MakeTestFrame(frame);
      const bool body = std::string(axes) == "body";
      const Eigen::Matrix3d c =
          body ? Eigen::Matrix3d(TriadMatrix(to.body).transpose() * TriadMatrix(ned.body))
               : Eigen::Matrix3d(TriadMatrix(to.world).transpose() * TriadMatrix(ned.world));
      const Outputs there = RunStream("quat@ned", absl::StrCat("quat", item, "@", frame), {}, q, t);
      // Also through the plain record conversion of the ned outputs.
      absl::StatusOr<Converter> change =
          Converter::Create(absl::StrCat("quat+angvel:", axes, "@ned"),
                            absl::StrCat("quat+angvel:", axes, "@", frame));
      ASSERT_THAT(change, IsOk());
      ASSERT_EQ(there.values.size(), in_ned.values.size());
      for (size_t i = 0; i < t.size(); ++i) {
        EXPECT_EQ(there.derived[i], in_ned.derived[i]);
        if (in_ned.derived[i] == DerivedStatus::kUnavailable) {
          EXPECT_TRUE(std::isnan(there.Row(i)[4])) << i;
          continue;
        }
        const Vector3d expected = c.determinant() * c * in_ned.Rate(i);
        EXPECT_LT((there.Rate(i) - expected).norm(), kSameTol) << i;
        absl::StatusOr<Converter::Sample> converted =
            change->ConvertOne(absl::MakeConstSpan(in_ned.Row(i), 7));
        ASSERT_THAT(converted, IsOk());
        for (int k = 0; k < 7; ++k) EXPECT_NEAR(there.Row(i)[k], converted->values[k], kSameTol);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// Flags, counts, batching.
// ---------------------------------------------------------------------------------------

bool AllNaN(const double* v, int n) {
  return std::all_of(v, v + n, [](double x) { return std::isnan(x); });
}

// 12 samples at 10 ms with a bad one (index 4, NaN) and a gap before index 8.
struct Flagged {
  Motion m;
  std::vector<int64_t> t;
  std::vector<double> q;
  static constexpr size_t kBad = 4, kAfterGap = 8;
  Flagged() {
    m.precession = 1.5;
    for (int i = 0; i < 12; ++i) t.push_back(1000 * kMs + 10 * kMs * i + (i >= 8 ? 500 * kMs : 0));
    q = QuatValues(m, t);
    q[4 * kBad + 2] = kNaN;
  }
  static StreamOptions Options() {
    StreamOptions o;
    o.max_gap_ns = 100 * kMs;
    return o;
  }
};

TEST(DerivedRate, FlagsAtTheStartAroundBadSamplesAndGapsAndAtTheEnd) {
  const Flagged f;
  const Outputs run = RunStream("quat", "quat+angvel:body:derived", Flagged::Options(), f.q, f.t);
  ASSERT_EQ(run.times, f.t);  // every sample, the bad one included, in order
  using D = DerivedStatus;
  const std::vector<D> expected = {
      D::kUnavailable,  // the stream's first sample
      D::kCentred,     D::kCentred,
      D::kUnavailable,  // before the bad sample
      D::kUnavailable,  // the bad sample itself
      D::kUnavailable,  // after it: the first of a new run
      D::kCentred,
      D::kUnavailable,  // before the gap
      D::kUnavailable,  // after it
      D::kCentred,     D::kCentred,
      D::kOneSided,  // the last, after Finish
  };
  EXPECT_EQ(run.derived, expected);
  EXPECT_EQ(run.finish_outputs, 1);
  EXPECT_FALSE(run.input_status[Flagged::kBad].ok());
  EXPECT_EQ(run.input_status[Flagged::kBad].error, SampleError::kNonFinite);
  EXPECT_TRUE(AllNaN(run.Row(Flagged::kBad), 7));  // a NaN row, in its place
  for (size_t i = 0; i < f.t.size(); ++i) {
    if (i == Flagged::kBad) continue;
    // The orientation of every good sample is converted, whatever its rate.
    EXPECT_TRUE(testing::QuatNear(run.Quat(i), f.m.Q(Seconds(f.t[i])), 1e-12)) << i;
    if (expected[i] == D::kUnavailable) {
      EXPECT_TRUE(AllNaN(run.Row(i) + 4, 3)) << i;
    } else {
      // One-sided (the quadratic through two predecessors, error (h²/3)·r‴) stays close.
      EXPECT_LT((run.Rate(i) - f.m.BodyRate(Seconds(f.t[i]))).norm(), 5e-3) << i;
    }
  }
  ASSERT_EQ(run.gaps.size(), 1u);
  EXPECT_EQ(run.gaps[0].from_ns, f.t[Flagged::kAfterGap - 1]);
  EXPECT_EQ(run.gaps[0].to_ns, f.t[Flagged::kAfterGap]);
  EXPECT_EQ(run.summary.samples_in, 12);
  EXPECT_EQ(run.summary.samples_out, 12);
  EXPECT_EQ(run.summary.errors(), 1);
  EXPECT_EQ(run.summary.gaps, 1);
  EXPECT_EQ(run.summary.derived_one_sided, 1);
  EXPECT_EQ(run.summary.derived_unavailable, 5);  // good outputs only: not the bad sample
}

// The last sample's one-sided estimate: from two predecessors a quadratic (exact for a fixed
// axis under constant acceleration), from one a linear difference.
TEST(DerivedRate, LastSampleIsOneSidedAndCloseToTruth) {
  const Motion m;  // fixed axis
  const std::vector<int64_t> t = Times(10 * kMs, /*uneven=*/true, 100 * kMs);
  const Outputs run = RunStream("quat", "quat+angvel:body:derived", {}, QuatValues(m, t), t);
  ASSERT_EQ(run.derived.back(), DerivedStatus::kOneSided);
  EXPECT_LT((run.Rate(t.size() - 1) - m.BodyRate(Seconds(t.back()))).norm(), kExactTol);
  const std::vector<int64_t> two = {0, 10 * kMs};
  const Outputs short_run =
      RunStream("quat", "quat+angvel:body:derived", {}, QuatValues(m, two), two);
  ASSERT_EQ(short_run.derived,
            (std::vector<DerivedStatus>{DerivedStatus::kUnavailable, DerivedStatus::kOneSided}));
  // Linear: the rate at the midpoint, α·h/2 behind.
  EXPECT_LT((short_run.Rate(1) - m.BodyRate(0.005)).norm(), kExactTol);
  const std::vector<int64_t> one = {0};
  const Outputs single = RunStream("quat", "quat+angvel:body:derived", {}, QuatValues(m, one), one);
  EXPECT_EQ(single.derived, std::vector<DerivedStatus>{DerivedStatus::kUnavailable});
  EXPECT_EQ(single.finish_outputs, 1);
}

// Equal as streams: bit for bit, NaN where NaN.
::testing::AssertionResult SameRun(const Outputs& a, const Outputs& b) {
  if (a.times != b.times) return ::testing::AssertionFailure() << "times differ";
  if (a.derived != b.derived) return ::testing::AssertionFailure() << "derived status differs";
  if (a.values.size() != b.values.size()) return ::testing::AssertionFailure() << "sizes differ";
  for (size_t i = 0; i < a.values.size(); ++i) {
    const double x = a.values[i], y = b.values[i];
    if (!(x == y || (std::isnan(x) && std::isnan(y)))) {
      return ::testing::AssertionFailure() << "value " << i << ": " << x << " vs " << y;
    }
  }
  if (a.gaps.size() != b.gaps.size()) return ::testing::AssertionFailure() << "gaps differ";
  if (a.summary.derived_unavailable != b.summary.derived_unavailable ||
      a.summary.derived_one_sided != b.summary.derived_one_sided ||
      a.summary.samples_out != b.summary.samples_out) {
    return ::testing::AssertionFailure() << "summaries differ";
  }
  return ::testing::AssertionSuccess();
}

TEST(DerivedRate, BatchesSplitAnywhereGiveTheSameOutputs) {
  const Flagged f;
  for (const double hz : {0.0, 150.0}) {
    StreamOptions o = Flagged::Options();
    o.resample_hz = hz;
    const Outputs whole = RunStream("quat", "rpy+angvel:world:derived", o, f.q, f.t);
    for (size_t cut = 1; cut < f.t.size(); ++cut) {
      EXPECT_TRUE(SameRun(whole, RunStream("quat", "rpy+angvel:world:derived", o, f.q, f.t, {cut})))
          << "cut " << cut << " hz " << hz;
    }
    std::vector<size_t> every;
    for (size_t i = 1; i < f.t.size(); ++i) every.push_back(i);
    EXPECT_TRUE(SameRun(whole, RunStream("quat", "rpy+angvel:world:derived", o, f.q, f.t, every)))
        << "one sample per batch, hz " << hz;
  }
}

// With resampling, the rates are computed at the input samples and interpolated linearly onto
// the grid; the orientation by slerp.
TEST(DerivedRate, ResamplingInterpolatesTheRatesAtTheGridPoints) {
  Motion m;
  m.precession = 1.5;
  const std::vector<int64_t> t = Times(10 * kMs, /*uneven=*/true, 500 * kMs);
  StreamOptions o;
  o.resample_hz = 30;
  const Outputs run = RunStream("quat", "quat+angvel:body:derived", o, QuatValues(m, t), t);
  ASSERT_GT(run.times.size(), 10u);
  for (size_t g = 0; g < run.times.size(); ++g) {
    const int64_t tg = run.times[g];
    const int64_t k = std::llround(static_cast<double>(tg) * 30 / 1e9);
    EXPECT_EQ(tg, std::llround(static_cast<double>(k) * 1e9 / 30)) << "a grid time";
    const size_t b = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), tg) - t.begin());
    ASSERT_GE(b, 1u);
    const size_t a = b - 1;  // t[a] ≤ tg < t[b], or tg is the last sample
    const auto rate_at = [&](size_t i) -> Vector3d {
      if (i == 0 || i + 1 >= t.size()) return Vector3d::Constant(kNaN);
      return CentredRate(m.Q(Seconds(t[i - 1])), Seconds(t[i - 1]), m.Q(Seconds(t[i])),
                         Seconds(t[i]), m.Q(Seconds(t[i + 1])), Seconds(t[i + 1]));
    };
    if (a == 0) {
      EXPECT_EQ(run.derived[g], DerivedStatus::kUnavailable) << g;  // next to the first sample
      continue;
    }
    if (b >= t.size() - 1) continue;  // next to the one-sided last sample
    EXPECT_EQ(run.derived[g], DerivedStatus::kCentred) << g;
    const double f = static_cast<double>(tg - t[a]) / static_cast<double>(t[b] - t[a]);
    const Vector3d expected = rate_at(a) + f * (rate_at(b) - rate_at(a));
    EXPECT_LT((run.Rate(g) - expected).norm(), 1e-9) << g;
    EXPECT_LT((run.Rate(g) - m.BodyRate(Seconds(tg))).norm(), 0.02) << g;  // lerp's own error
    const Quaterniond slerp = m.Q(Seconds(t[a])).slerp(f, m.Q(Seconds(t[b])));
    EXPECT_TRUE(testing::QuatNear(run.Quat(g), slerp, 1e-12)) << g;
  }
}

// With mean resampling each window's rate is the mean of its samples' available rates.
TEST(DerivedRate, MeanResamplingAveragesTheAvailableRates) {
  Motion m;
  m.precession = 1.5;
  const std::vector<int64_t> t = Times(10 * kMs, /*uneven=*/true, 400 * kMs);
  const std::vector<double> q = QuatValues(m, t);
  const Outputs per_sample = RunStream("quat", "quat+angvel:body:derived", {}, q, t);
  StreamOptions o;
  o.resample_hz = 10;
  o.resample_method = ResampleMethod::kMean;
  const Outputs run = RunStream("quat", "quat+angvel:body:derived", o, q, t);
  ASSERT_EQ(run.times, (std::vector<int64_t>{0, 100 * kMs, 200 * kMs, 300 * kMs, 400 * kMs}));
  for (size_t g = 0; g < run.times.size(); ++g) {
    Vector3d sum = Vector3d::Zero();
    int n = 0;
    bool one_sided = false;
    for (size_t i = 0; i < t.size(); ++i) {
      const int64_t lo = run.times[g] - 50 * kMs, hi = run.times[g] + 50 * kMs;
      if (t[i] < lo || t[i] >= hi || per_sample.derived[i] == DerivedStatus::kUnavailable) continue;
      sum += per_sample.Rate(i);
      ++n;
      one_sided |= per_sample.derived[i] == DerivedStatus::kOneSided;
    }
    ASSERT_GT(n, 0);
    EXPECT_LT((run.Rate(g) - sum / n).norm(), 1e-12) << g;
    EXPECT_EQ(run.derived[g], one_sided ? DerivedStatus::kOneSided : DerivedStatus::kCentred) << g;
  }
}

// ---------------------------------------------------------------------------------------
// Refusals.
// ---------------------------------------------------------------------------------------

TEST(DerivedRate, SpecChangeIsRefusedWhileAnOutputIsPending) {
  absl::StatusOr<Converter> c = Converter::Create("quat", "quat+angvel:body:derived");
  ASSERT_THAT(c, IsOk());
  absl::StatusOr<StreamConverter> s = StreamConverter::Create(*c, {});
  ASSERT_THAT(s, IsOk());
  EXPECT_FALSE(s->has_pending());
  absl::StatusOr<Converter> other = Converter::Create("quat", "ypr");
  ASSERT_THAT(other, IsOk());
  StreamOutput out;
  const std::vector<double> q = {1, 0, 0, 0};
  const std::vector<int64_t> t = {5};
  ASSERT_THAT(s->Process(q, t, &out), IsOk());
  EXPECT_EQ(out.output_count, 0);  // held for its successor
  EXPECT_TRUE(s->has_pending());
  EXPECT_THAT(s->SetConverter(*other), StatusIs(absl::StatusCode::kInvalidArgument, "pending"));
  EXPECT_EQ(s->converter().to_text(), "quat+angvel:body:derived");  // unchanged
  // Without a derived item nothing is held: the change goes through.
  absl::StatusOr<StreamConverter> plain = StreamConverter::Create(*other, {});
  ASSERT_THAT(plain, IsOk());
  ASSERT_THAT(plain->Process(q, t, &out), IsOk());
  EXPECT_FALSE(plain->has_pending());
  EXPECT_THAT(plain->SetConverter(*c), IsOk());
}

TEST(DerivedRate, RefusedWithoutTimestamps) {
  absl::StatusOr<Converter> c = Converter::Create("quat", "quat+angvel:world:derived");
  ASSERT_THAT(c, IsOk());
  absl::StatusOr<StreamConverter> s = StreamConverter::Create(*c, {});
  ASSERT_THAT(s, IsOk());
  StreamOutput out;
  const std::vector<double> q = {1, 0, 0, 0, 1, 0, 0, 0};
  EXPECT_THAT(s->Process(q, {}, &out),
              StatusIs(absl::StatusCode::kInvalidArgument, "timestamps_ns"));
  EXPECT_FALSE(s->has_pending());  // nothing was taken
}

TEST(DerivedRate, ConvertAndConvertBatchRefuseADerivedItem) {
  absl::StatusOr<Converter> c = Converter::Create("quat", "quat+angvel:body:derived");
  ASSERT_THAT(c, IsOk());
  EXPECT_TRUE(c->has_derived());
  const std::vector<double> q = {1, 0, 0, 0};
  std::vector<double> out(7);
  std::vector<SampleStatus> status(1);
  EXPECT_THAT(c->ConvertBatch(q, absl::MakeSpan(out), absl::MakeSpan(status)),
              StatusIs(absl::StatusCode::kInvalidArgument));
  StreamOutput sink_out;
  BatchReport report;
  class NullSink final : public OutputSink {
   public:
    Buffers Reserve(size_t outputs, int width, bool, bool) override {
      v_.resize(outputs * width);
      return {absl::MakeSpan(v_), {}, {}};
    }
    std::vector<double> v_;
  } sink;
  EXPECT_THAT(c->Convert(q, {}, &sink, &report), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(c->ConvertOne(q), StatusIs(absl::StatusCode::kInvalidArgument));
  absl::StatusOr<Converter> plain = Converter::Create("quat", "quat+angvel:body");
  EXPECT_FALSE(plain.ok());  // an angvel in `to` alone must be derived
}

// White-box: the core's estimator against the formula written here, on random neighbours.
TEST(DerivedRate, QuadraticRateMatchesTheFormula) {
  SeededRandom rng(91);
  for (int i = 0; i < 1000; ++i) {
    const auto k = rng.RotationWxyz();
    const Quaterniond qk(k[0], k[1], k[2], k[3]);
    const Vector3d w(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(-3, 3));
    const Vector3d v(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(-3, 3));
    const double t1 = -rng.Uniform(0.002, 0.03), t2 = rng.Uniform(0.002, 0.03);
    const Quaterniond q1 = qk * Quaterniond(AngleAxisd((w * t1).norm(), w.normalized())) *
                           Quaterniond(AngleAxisd((v * t1 * t1).norm(), v.normalized()));
    const Quaterniond q2 = qk * Quaterniond(AngleAxisd((w * t2).norm(), w.normalized())) *
                           Quaterniond(AngleAxisd((v * t2 * t2).norm(), v.normalized()));
    const double a[4] = {qk.w(), qk.x(), qk.y(), qk.z()};
    const double b[4] = {-q1.w(), -q1.x(), -q1.y(), -q1.z()};  // either sign
    const double c[4] = {q2.w(), q2.x(), q2.y(), q2.z()};
    double omega[3];
    internal::QuadraticRate(a, b, t1, c, t2, omega);
    const Vector3d expected = CentredRate(q1, t1, qk, 0, q2, t2);
    EXPECT_LT((Vector3d(omega[0], omega[1], omega[2]) - expected).norm(), 1e-9) << i;
  }
}

}  // namespace
}  // namespace orient

// Mean resampling (docs/conventions.md §9): each grid point's chordal L2 mean against an
// independent one — the SVD projection onto SO(3) of the mean rotation matrix (Eigen's
// JacobiSVD), which minimises the same Σ‖R − R_i‖²_F — and the windows: tiling, empty ones,
// gaps, the last one at Finish, items and "not provided" covariances, constant memory.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "Eigen/Eigenvalues"
#include "Eigen/Geometry"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "internal/derive.h"
#include "orient/core/convert.h"
#include "orient/core/stream.h"
#include "tests/testing/matchers.h"
#include "tests/testing/oracle.h"
#include "tests/testing/random.h"

namespace orient {
namespace {

using ::Eigen::AngleAxisd;
using ::Eigen::Matrix3d;
using ::Eigen::Quaterniond;
using ::Eigen::Vector3d;
using ::orient::testing::IsOk;
using ::orient::testing::NearestRotation;
using ::orient::testing::SeededRandom;
using ::orient::testing::StatusIs;

constexpr int64_t kMs = 1000000;
// The mean of well-separated eigenvalues, to rounding (the spreads keep the eigengap ≥ 0.1).
constexpr double kMeanTol = 1e-9;
// An epoch in ns, as EuRoC's: the grid arithmetic must keep its 19 digits.
constexpr int64_t kEpoch = 1403715524922140000;

// The grid and windows of §9, written here: t_k = round(k·10⁹/F), window k is
// [L(k), L(k+1)), L(k) = t_k − (t_k − t_{k−1})/2 in integer ns.
struct Grid {
  double hz;
  int64_t T(int64_t k) const {
    return static_cast<int64_t>(std::llround(static_cast<long double>(k) * 1e9L / hz));
  }
  int64_t L(int64_t k) const { return T(k) - (T(k) - T(k - 1)) / 2; }
  int64_t IndexNear(int64_t t) const {
    return static_cast<int64_t>(std::llround(static_cast<long double>(t) * hz / 1e9L));
  }
};

// One input sample of a `quat+vec:body` record: the vec carries (index, index², 1), so a
// window's mean vec tells which samples it averaged.
struct Sample {
  int64_t t;
  Quaterniond q;
  int index;
};

std::vector<double> RecordValues(const std::vector<Sample>& s, SeededRandom* rng) {
  std::vector<double> v;
  for (const Sample& x : s) {
    const double sign = rng != nullptr ? rng->Sign() : 1.0;  // q and −q: the same rotation
    v.insert(v.end(), {sign * x.q.w(), sign * x.q.x(), sign * x.q.y(), sign * x.q.z(),
                       static_cast<double>(x.index), static_cast<double>(x.index) * x.index, 1});
  }
  return v;
}

std::vector<int64_t> TimesOf(const std::vector<Sample>& s) {
  std::vector<int64_t> t;
  for (const Sample& x : s) t.push_back(x.t);
  return t;
}

struct Outputs {
  std::vector<double> values;  // 7 per output
  std::vector<int64_t> times;
  std::vector<Gap> gaps;
  StreamSummary summary;
  int finish_outputs = 0;
  bool pending_before_finish = false;
};

Outputs RunMean(const std::string& spec, StreamOptions o, const std::vector<double>& values,
                const std::vector<int64_t>& times, size_t batch = 64) {
  Outputs r;
  absl::StatusOr<Converter> c = Converter::Create(spec, spec);
  EXPECT_THAT(c, IsOk());
  o.resample_method = ResampleMethod::kMean;
  absl::StatusOr<StreamConverter> s = StreamConverter::Create(*c, o);
  EXPECT_THAT(s, IsOk());
  if (!c.ok() || !s.ok()) return r;
  const size_t w = static_cast<size_t>(c->input_width());
  StreamOutput out;
  const auto take = [&] {
    r.values.insert(r.values.end(), out.values.begin(), out.values.end());
    r.times.insert(r.times.end(), out.timestamps_ns.begin(), out.timestamps_ns.end());
    r.gaps.insert(r.gaps.end(), out.gaps.begin(), out.gaps.end());
  };
  for (size_t lo = 0; lo < times.size(); lo += batch) {
    const size_t n = std::min(batch, times.size() - lo);
    EXPECT_THAT(s->Process(absl::MakeConstSpan(values).subspan(lo * w, n * w),
                           absl::MakeConstSpan(times).subspan(lo, n), &out),
                IsOk());
    take();
  }
  r.pending_before_finish = s->has_pending();
  s->Finish(&out);
  r.finish_outputs = out.output_count;
  take();
  r.summary = s->summary();
  return r;
}

// The oracle's mean of one window: the nearest rotation to Σ R_i / n (Eigen's SVD), with the
// gap between the two largest eigenvalues of Σ q qᵀ / n (how well defined the mean is).
Quaterniond SvdMean(const std::vector<Sample>& in, double* eigengap) {
  Matrix3d sum = Matrix3d::Zero();
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  for (const Sample& s : in) {
    sum += s.q.toRotationMatrix();
    const Eigen::Vector4d v(s.q.w(), s.q.x(), s.q.y(), s.q.z());
    m += v * v.transpose();
  }
  const Eigen::Vector4d ev =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(m / in.size()).eigenvalues();
  *eigengap = ev[3] - ev[2];
  return Quaterniond(NearestRotation(sum / static_cast<double>(in.size())));
}

Quaterniond OutputQuat(const Outputs& r, size_t i) {
  return Quaterniond(r.values[7 * i], r.values[7 * i + 1], r.values[7 * i + 2],
                     r.values[7 * i + 3]);
}

// Checks every output against the oracle's windows of `in`: the same grid points (windows with
// samples), the mean to kMeanTol, the mean vec (which samples were averaged) exactly.
void ExpectMeans(const Grid& g, const std::vector<Sample>& in, const Outputs& r,
                 double* worst = nullptr) {
  std::vector<std::pair<int64_t, std::vector<Sample>>> windows;
  for (const Sample& s : in) {
    int64_t k = g.IndexNear(s.t);
    while (s.t >= g.L(k + 1)) ++k;
    while (s.t < g.L(k)) --k;
    if (windows.empty() || windows.back().first != k) windows.push_back({k, {}});
    windows.back().second.push_back(s);
  }
  ASSERT_EQ(r.times.size(), windows.size());
  for (size_t i = 0; i < windows.size(); ++i) {
    const std::vector<Sample>& w = windows[i].second;
    EXPECT_EQ(r.times[i], g.T(windows[i].first)) << i;
    double gap = 0;
    const Quaterniond expected = SvdMean(w, &gap);
    ASSERT_GT(gap, 0.1) << "test bug: an ill-defined mean";
    const Quaterniond got = OutputQuat(r, i);
    EXPECT_GE(got.w(), 0) << i;  // canonical
    const double angle = got.angularDistance(expected);
    EXPECT_LT(angle, kMeanTol) << "window " << i << " of " << w.size();
    if (worst != nullptr) *worst = std::max(*worst, angle);
    double index = 0, square = 0;
    for (const Sample& s : w) index += s.index, square += static_cast<double>(s.index) * s.index;
    EXPECT_NEAR(r.values[7 * i + 4], index / w.size(), 1e-9) << i;
    EXPECT_NEAR(r.values[7 * i + 5], square / w.size(), 1e-6) << i;
    EXPECT_NEAR(r.values[7 * i + 6], 1, 1e-12) << i;
  }
}

// Random clusters, one per window: a centre and rotations about it of `spread` rad at most,
// 1–12 samples at random times inside the window (one at its very start when drawn).
std::vector<Sample> Clusters(const Grid& g, int windows, double spread, SeededRandom& rng) {
  std::vector<Sample> out;
  const int64_t k0 = g.IndexNear(kEpoch);
  for (int64_t k = k0; k < k0 + windows; ++k) {
    const auto c = rng.RotationWxyz();
    const Quaterniond centre(c[0], c[1], c[2], c[3]);
    const int64_t lo = g.L(k), hi = g.L(k + 1);
    std::vector<int64_t> t;
    const int n = rng.UniformInt(1, 12);
    if (rng.Coin()) t.push_back(lo);
    if (rng.Coin()) t.push_back(hi - 1);
    while (static_cast<int>(t.size()) < n) {
      t.push_back(lo + static_cast<int64_t>(rng.Uniform(0, static_cast<double>(hi - lo))));
    }
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end()), t.end());
    for (const int64_t ti : t) {
      const auto u = rng.UnitVector();
      const Quaterniond d(AngleAxisd(rng.Uniform(0, spread), Vector3d(u[0], u[1], u[2])));
      out.push_back({ti, centre * d, static_cast<int>(out.size())});
    }
  }
  return out;
}

TEST(MeanResampling, EachWindowIsTheSvdProjectionOfItsMeanRotation) {
  SeededRandom rng(17);
  for (const double hz : {20.0, 30.0}) {  // 30 Hz: grid times rounded
    const Grid g{hz};
    for (const double spread : {0.01, 1.2}) {
      SCOPED_TRACE(::testing::Message() << "hz " << hz << " spread " << spread);
      const std::vector<Sample> in = Clusters(g, 300, spread, rng);
      StreamOptions o;
      o.resample_hz = hz;
      const Outputs r = RunMean("quat+vec:body", o, RecordValues(in, &rng), TimesOf(in));
      double worst = 0;
      ExpectMeans(g, in, r, &worst);
      EXPECT_EQ(r.finish_outputs, 1);
      EXPECT_TRUE(r.pending_before_finish);
      EXPECT_EQ(r.summary.samples_in, static_cast<int64_t>(in.size()));
      EXPECT_EQ(r.summary.samples_out, 300);
      EXPECT_EQ(r.summary.gaps, 0);
      std::printf("FIGURE mean vs SVD projection, %g Hz, spread %g rad: worst %.2e rad\n", hz,
                  spread, worst);
    }
  }
}

// Samples one ns either side of each window boundary and on it: each counted once, in the
// window whose [L(k), L(k+1)) holds it.
TEST(MeanResampling, WindowsTileTimeAtTheirBoundaries) {
  const Grid g{30};
  std::vector<Sample> in;
  const int64_t k0 = g.IndexNear(kEpoch);
  for (int64_t k = k0; k < k0 + 40; ++k) {
    for (const int64_t d : {-1, 0, 1}) {
      in.push_back({g.L(k) + d, Quaterniond(AngleAxisd(0.01 * in.size(), Vector3d::UnitZ())),
                    static_cast<int>(in.size())});
    }
  }
  StreamOptions o;
  o.resample_hz = 30;
  for (const size_t batch : {size_t{1}, size_t{7}, in.size()}) {
    const Outputs r = RunMean("quat+vec:body", o, RecordValues(in, nullptr), TimesOf(in), batch);
    ExpectMeans(g, in, r);
    // The first window holds only L(k0) − 1; each later one L(k) and L(k) + 1 and L(k+1) − 1.
    ASSERT_GE(r.values.size(), 14u);
    EXPECT_EQ(r.values[4], 0);
    EXPECT_EQ(r.values[7 + 4], 2);  // samples 1, 2, 3
  }
}

TEST(MeanResampling, EmptyWindowsAreSkippedGridPointsReportedAsGaps) {
  const Grid g{10};
  std::vector<Sample> in;
  const auto at = [&](int64_t t) {
    in.push_back({t,
                  Quaterniond(AngleAxisd(1e-9 * static_cast<double>(t % kMs), Vector3d::UnitX())),
                  static_cast<int>(in.size())});
  };
  for (int i = 0; i < 10; ++i) at(i * 20 * kMs);              // windows 0, 1, 2
  for (int i = 0; i < 10; ++i) at(600 * kMs + i * 20 * kMs);  // windows 6, 7, 8 (3, 4, 5 empty)
  StreamOptions o;
  o.resample_hz = 10;
  const Outputs r = RunMean("quat+vec:body", o, RecordValues(in, nullptr), TimesOf(in), 3);
  ExpectMeans(g, in, r);
  EXPECT_EQ(r.times,
            (std::vector<int64_t>{0, 100 * kMs, 200 * kMs, 600 * kMs, 700 * kMs, 800 * kMs}));
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_EQ(r.gaps[0].from_ns, 180 * kMs);
  EXPECT_EQ(r.gaps[0].to_ns, 600 * kMs);
  EXPECT_EQ(r.gaps[0].skipped_grid_points, 3);
  EXPECT_EQ(r.summary.skipped_grid_points, 3);
  EXPECT_EQ(r.summary.gaps, 1);
}

// A gap (max_gap_ns) closes the open window: the samples after it in the same window, already
// answered, are not averaged; the next window starts afresh.
TEST(MeanResampling, MaxGapClosesTheWindow) {
  const Grid g{1};
  std::vector<Sample> in, averaged;
  const auto at = [&](int64_t t, bool kept) {
    in.push_back({t, Quaterniond(AngleAxisd(0.02 * in.size(), Vector3d(1, 2, 2).normalized())),
                  static_cast<int>(in.size())});
    if (kept) averaged.push_back(in.back());
  };
  for (const int64_t t : {0, 10, 20}) at(t * kMs, true);
  for (int64_t t = 300; t < 500; t += 50) at(t * kMs, false);  // after a 280 ms gap, window 0
  for (int64_t t = 500; t <= 1500; t += 50) at(t * kMs, true);
  StreamOptions o;
  o.resample_hz = 1;
  o.max_gap_ns = 200 * kMs;
  const Outputs r = RunMean("quat+vec:body", o, RecordValues(in, nullptr), TimesOf(in), 5);
  ExpectMeans(g, averaged, r);
  EXPECT_EQ(r.times, (std::vector<int64_t>{0, 1000 * kMs, 2000 * kMs}));
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_EQ(r.gaps[0].from_ns, 20 * kMs);
  EXPECT_EQ(r.gaps[0].to_ns, 300 * kMs);
  EXPECT_EQ(r.finish_outputs, 1);  // the window at 2 s holds 1.5 s alone
}

TEST(MeanResampling, TheLastWindowComesOutAtFinish) {
  const Grid g{10};
  std::vector<Sample> in;
  for (int i = 0; i < 5; ++i) {
    in.push_back({i * 10 * kMs, Quaterniond(AngleAxisd(0.1 * i, Vector3d::UnitY())), i});
  }
  StreamOptions o;
  o.resample_hz = 10;
  const Outputs r = RunMean("quat+vec:body", o, RecordValues(in, nullptr), TimesOf(in));
  EXPECT_TRUE(r.pending_before_finish);
  EXPECT_EQ(r.finish_outputs, 1);  // all five are in window 0: nothing before Finish
  ExpectMeans(g, in, r);
}

// Items are averaged entry-wise; a covariance "not provided" (first element −1, §8) is not
// averaged with real ones, and a window of only such stays −1.
TEST(MeanResampling, ItemsAveragedAndNotProvidedCovariancesKept) {
  const std::string spec = "quat+angvel:body+cov:body";
  std::vector<double> v;
  std::vector<int64_t> t;
  std::vector<double> not_provided(9, 0);
  not_provided[0] = -1;
  const auto add = [&](int64_t ms, double rate, const std::vector<double>& cov) {
    v.insert(v.end(), {1, 0, 0, 0, rate, 2 * rate, -rate});
    v.insert(v.end(), cov.begin(), cov.end());
    t.push_back(ms * kMs);
  };
  const auto diag = [](double a) { return std::vector<double>{a, 0, 0, 0, 2 * a, 0, 0, 0, 3 * a}; };
  add(0, 1, diag(1));  // window 0: provided ones only
  add(10, 3, diag(3));
  add(100, 5, diag(5));  // window 1: one provided among "not provided"
  add(110, 7, not_provided);
  add(120, 9, not_provided);
  add(200, 1, not_provided);  // window 2: none provided
  add(210, 2, not_provided);
  StreamOptions o;
  o.resample_hz = 10;
  o.resample_method = ResampleMethod::kMean;
  absl::StatusOr<Converter> c = Converter::Create(spec, spec);
  ASSERT_THAT(c, IsOk());
  absl::StatusOr<StreamConverter> s = StreamConverter::Create(*c, o);
  ASSERT_THAT(s, IsOk());
  StreamOutput out, last;
  ASSERT_THAT(s->Process(v, t, &out), IsOk());
  s->Finish(&last);
  ASSERT_EQ(out.output_count, 2);
  ASSERT_EQ(last.output_count, 1);
  std::vector<double> r = out.values;
  r.insert(r.end(), last.values.begin(), last.values.end());
  const auto row = [&](int i) { return &r[16 * i]; };
  EXPECT_EQ(row(0)[4], 2);
  EXPECT_EQ(row(0)[5], 4);
  EXPECT_EQ(row(0)[6], -2);
  EXPECT_EQ(row(0)[7], 2);  // (1 + 3) / 2
  EXPECT_EQ(row(0)[11], 4);
  EXPECT_EQ(row(1)[4], 7);  // every rate averaged
  EXPECT_EQ(row(1)[7], 5);  // the one provided covariance alone
  EXPECT_EQ(row(1)[15], 15);
  EXPECT_EQ(row(2)[4], 1.5);
  EXPECT_EQ(std::vector<double>(row(2) + 7, row(2) + 16), not_provided);
  EXPECT_EQ(s->summary().covariances_not_provided, 1);  // the window of none provided
}

TEST(MeanResampling, RefusedWithoutResampleHz) {
  absl::StatusOr<Converter> c = Converter::Create("quat", "quat");
  ASSERT_THAT(c, IsOk());
  StreamOptions o;
  o.resample_method = ResampleMethod::kMean;
  EXPECT_THAT(StreamConverter::Create(*c, o),
              StatusIs(absl::StatusCode::kInvalidArgument, "resample_method"));
  EXPECT_THAT(ValidateStreamOptions(o),
              StatusIs(absl::StatusCode::kInvalidArgument, "resample_hz"));
  EXPECT_EQ(ResampleMethodFromName("mean"), ResampleMethod::kMean);
  EXPECT_EQ(ResampleMethodFromName("slerp"), ResampleMethod::kSlerp);
  EXPECT_FALSE(ResampleMethodFromName("median").has_value());
  ASSERT_EQ(ResampleMethods().size(), 2u);
  EXPECT_TRUE(ResampleMethods()[0].is_default);
  EXPECT_EQ(std::string(ResampleMethods()[0].name), "slerp");
}

// Resident memory in bytes (Linux), to see that a long stream keeps no per-sample state.
int64_t ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  int64_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * 4096;
}

// A million samples at 1 kHz averaged to 10 Hz: each window's 100 samples of a constant-rate
// turn about z at offsets −50 … +49 ms have, by symmetry, the mean at −0.5 ms; the stream's
// memory stays flat (it would need 56 MB to keep the samples).
TEST(MeanResampling, AMillionSamplesRunInConstantMemory) {
  absl::StatusOr<Converter> c = Converter::Create("quat", "quat");
  ASSERT_THAT(c, IsOk());
  StreamOptions o;
  o.resample_hz = 10;
  o.resample_method = ResampleMethod::kMean;
  absl::StatusOr<StreamConverter> s = StreamConverter::Create(*c, o);
  ASSERT_THAT(s, IsOk());
  constexpr int kBatch = 1000, kBatches = 1000;
  constexpr double kRate = 0.003;  // rad/s: 3 rad in all, within (−π, π)
  std::vector<double> v(4 * kBatch);
  std::vector<int64_t> t(kBatch);
  StreamOutput out;
  int64_t outputs = 0, resident_after_first = 0;
  double worst = 0;
  for (int b = 0; b < kBatches; ++b) {
    for (int i = 0; i < kBatch; ++i) {
      t[i] = kEpoch / kMs * kMs + (int64_t{b} * kBatch + i) * kMs;
      const double angle = kRate * static_cast<double>(t[i] - kEpoch / kMs * kMs) * 1e-9;
      v[4 * i] = std::cos(angle / 2), v[4 * i + 1] = 0, v[4 * i + 2] = 0;
      v[4 * i + 3] = std::sin(angle / 2);
    }
    ASSERT_THAT(s->Process(v, t, &out), IsOk());
    ASSERT_LE(out.output_count, 11);  // a batch is 1 s: 10 windows
    for (int i = 0; i < out.output_count; ++i) {
      if (outputs++ == 0) continue;  // the first window is cut short by the stream's start
      const double centre = static_cast<double>(out.timestamps_ns[i] - kEpoch / kMs * kMs) * 1e-9;
      const double expected = kRate * (centre - 0.0005);
      const double got = 2 * std::atan2(out.values[4 * i + 3], out.values[4 * i]);
      worst = std::max(worst, std::fabs(std::remainder(got - expected, 2 * M_PI)));
    }
    if (b == 0) resident_after_first = ResidentBytes();
  }
  s->Finish(&out);
  outputs += out.output_count;
  EXPECT_EQ(outputs, 10001);  // 1000 s at 10 Hz, both ends' windows included
  EXPECT_EQ(s->summary().samples_in, 1000000);
  EXPECT_LT(worst, 1e-12);
#if !defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer the resident size measures its quarantine of freed blocks, not the
  // stream: there the outputs above are the check.
  EXPECT_LT(ResidentBytes() - resident_after_first, 4 << 20);
#endif
}

// White-box: the core's Jacobi eigensolver against Eigen's, on random sums of outer products.
TEST(MeanResampling, ChordalMeanIsTheLargestEigenvector) {
  SeededRandom rng(23);
  for (int i = 0; i < 2000; ++i) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    const int n = rng.UniformInt(1, 6);
    for (int j = 0; j < n; ++j) {
      const auto q = rng.RotationWxyz();
      const Eigen::Vector4d x(q[0], q[1], q[2], q[3]);
      m += rng.Uniform(0.1, 1) * x * x.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(m);
    const Eigen::Vector4d ev = eig.eigenvalues();
    if (ev[3] - ev[2] < 1e-3) continue;  // no unique mean
    double rm[16], q[4];
    for (int r = 0; r < 4; ++r) {
      for (int k = 0; k < 4; ++k) rm[4 * r + k] = m(r, k);
    }
    internal::ChordalMean(rm, q);
    const Eigen::Vector4d expected = eig.eigenvectors().col(3);
    const Eigen::Vector4d got(q[0], q[1], q[2], q[3]);
    EXPECT_GE(q[0], 0);
    EXPECT_NEAR(got.norm(), 1, 1e-14);
    EXPECT_NEAR(std::fabs(got.dot(expected)), 1, 1e-12) << i;
  }
}

}  // namespace
}  // namespace orient

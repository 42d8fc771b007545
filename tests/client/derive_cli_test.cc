// Derived items and mean resampling (docs/conventions.md §9) through the `orient` CLI: the
// real binary against the real orientd on a free loopback port. A derived body or world rate
// of a rotation at a constant body rate is checked against the rate itself (the estimator is
// exact for it, on uneven steps too), the rows come out one per input row with their own time
// fields although the server answers them one behind, the first rate is NaN and the last is
// one-sided; bad rows blank their neighbours' rates; --resample_method=mean on a real log
// (EuRoC V1_02) is checked against a chordal-mean oracle in Eigen; usage errors exit 2.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "Eigen/Eigenvalues"
#include "Eigen/Geometry"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/cli/exit_codes.h"
#include "tests/client/subprocess.h"

namespace orient::client_testing {
namespace {

using ::orient::cli::kExitBadRows;
using ::orient::cli::kExitOk;
using ::orient::cli::kExitUsage;
using ::testing::HasSubstr;
using ::testing::Not;

// The body rate of the test rotation, rad/s, and its start.
const Eigen::Vector3d kOmegaBody(0.3, -0.5, 0.8);
const Eigen::Quaterniond kStart =
    Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized()));
// The estimator is exact for a constant body rate (r_i = ω·(t_i − t_k) is linear); what is
// left is rounding: 17-digit CSV quaternions and log() of a 10 ms rotation, divided by the
// step, give ~1e-13 rad/s.
constexpr double kRateTol = 1e-9;
constexpr double kQuatTol = 1e-12;
// A mean of 20 quaternions printed with 17 digits and an eigen-solve on each side.
constexpr double kMeanTol = 1e-9;

std::string Fmt(double v) { return absl::StrFormat("%.17g", v); }

// The rotation at constant body rate kOmegaBody, `t` seconds after kStart.
Eigen::Quaterniond At(double t) {
  const double angle = kOmegaBody.norm() * t;
  return kStart * Eigen::Quaterniond(Eigen::AngleAxisd(angle, kOmegaBody.normalized()));
}

// Uneven steps: 10 ms plus 0 to 3 ms, deterministic.
std::vector<int64_t> UnevenTimes(int n) {
  std::vector<int64_t> t = {1'000'000'000};
  for (int k = 1; k < n; ++k) t.push_back(t.back() + 10'000'000 + (k * 37 % 7) * 500'000);
  return t;
}

// "time,w,x,y,z" rows of the rotation at `times` (ns).
std::string RotationCsv(const std::vector<int64_t>& times) {
  std::string s;
  for (int64_t t : times) {
    const Eigen::Quaterniond q = At((t - times[0]) * 1e-9);
    absl::StrAppend(&s, t, ",", Fmt(q.w()), ",", Fmt(q.x()), ",", Fmt(q.y()), ",", Fmt(q.z()),
                    "\n");
  }
  return s;
}

// The data rows of CSV text after `skip_lines`, each field as text.
std::vector<std::vector<std::string>> Fields(const std::string& text, int skip_lines = 0) {
  std::vector<std::vector<std::string>> rows;
  int line = 0;
  for (absl::string_view l : absl::StrSplit(text, '\n', absl::SkipEmpty())) {
    if (line++ < skip_lines) continue;
    rows.push_back(absl::StrSplit(l, ','));
  }
  return rows;
}

double Num(const std::string& field) {
  double v;
  return absl::SimpleAtod(field, &v) ? v : std::nan("");
}

::testing::AssertionResult VecNear(const std::vector<std::string>& row, int first,
                                   const Eigen::Vector3d& want, double tol) {
  for (int j = 0; j < 3; ++j) {
    const double got = Num(row[first + j]);
    if (!(std::abs(got - want[j]) <= tol)) {
      return ::testing::AssertionFailure()
             << "got (" << absl::StrJoin(row.begin() + first, row.begin() + first + 3, ", ")
             << "), want (" << want.transpose() << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult RateIsNan(const std::vector<std::string>& row, int first) {
  for (int j = 0; j < 3; ++j) {
    if (!std::isnan(Num(row[first + j]))) {
      return ::testing::AssertionFailure() << "value " << first + j << " is " << row[first + j];
    }
  }
  return ::testing::AssertionSuccess();
}

// q and −q are the same rotation.
::testing::AssertionResult QuatNear(const std::vector<std::string>& row, int first,
                                    const Eigen::Quaterniond& want, double tol) {
  const Eigen::Vector4d got(Num(row[first]), Num(row[first + 1]), Num(row[first + 2]),
                            Num(row[first + 3]));
  const Eigen::Vector4d w(want.w(), want.x(), want.y(), want.z());
  if ((got - w).norm() <= tol || (got + w).norm() <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got " << got.transpose() << ", want " << w.transpose();
}

class DeriveCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<Orientd>> server = Orientd::Start();
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
  }

  ProcessResult Cli(const std::string& command, const std::vector<std::string>& flags,
                    const std::string& input = "") {
    return RunCli(*server_, command, flags, input);
  }

  ProcessResult Convert(const std::string& to, const std::string& input,
                        std::vector<std::string> flags) {
    flags.insert(flags.begin(), {"--from=quat", "--to=" + to});
    return Cli("convert", flags, input);
  }

  std::unique_ptr<Orientd> server_;
};

TEST_F(DeriveCliTest, BodyRateOfAConstantRateRotationComesOneRowPerInputRow) {
  const std::vector<int64_t> times = UnevenTimes(41);
  // Batches of 5: the outputs, one behind, straddle every batch boundary.
  ProcessResult r = Convert("quat+angvel:body:derived", RotationCsv(times),
                            {"--time_column", "--time_unit=ns", "--batch_size=5"});
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  const auto rows = Fields(r.out);
  ASSERT_EQ(rows.size(), times.size()) << r.out;
  for (size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), 8u) << "row " << k;
    EXPECT_EQ(rows[k][0], absl::StrCat(times[k])) << "row " << k;
    EXPECT_TRUE(QuatNear(rows[k], 1, At((times[k] - times[0]) * 1e-9), kQuatTol)) << "row " << k;
    if (k == 0) {
      EXPECT_TRUE(RateIsNan(rows[k], 5)) << "the stream's first row has no predecessor";
    } else {
      // The last row, one-sided, is exact too (a quadratic through a linear r).
      EXPECT_TRUE(VecNear(rows[k], 5, kOmegaBody, kRateTol)) << "row " << k;
    }
  }
  EXPECT_THAT(r.err,
              HasSubstr("summary: samples_in=41 samples_out=41 errors=0 gimbal_locked=0 gaps=0 "
                        "skipped_grid_points=0 derived_one_sided=1 derived_unavailable=1"));
}

TEST_F(DeriveCliTest, WorldRateInDegreesKeepsTheTimeFieldsAndTheHeader) {
  // Times in ms with decimals: parsed exactly to ns, written back as they came.
  const std::vector<int64_t> times = UnevenTimes(12);
  std::string input = "t_ms,w,x,y,z\n";
  for (const auto& f : Fields(RotationCsv(times))) {
    const int64_t ns = std::stoll(f[0]);
    absl::StrAppend(&input, ns / 1'000'000, ".", absl::StrFormat("%06d", ns % 1'000'000), ",",
                    absl::StrJoin(f.begin() + 1, f.end(), ","), "\n");
  }
  ProcessResult r = Convert("ypr:deg+angvel:world:derived:deg", input,
                            {"--time_column", "--time_unit=ms", "--batch_size=3"});
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_TRUE(absl::StartsWith(r.out, "t_ms,yaw,pitch,roll,angvel1.x,angvel1.y,angvel1.z\n"))
      << r.out;
  const auto in_rows = Fields(input, 1);
  const auto rows = Fields(r.out, 1);
  ASSERT_EQ(rows.size(), times.size()) << r.out;
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k][0], in_rows[k][0]) << "row " << k;
    const Eigen::Matrix3d m = At((times[k] - times[0]) * 1e-9).toRotationMatrix();
    // ypr: R = Rz(yaw)·Ry(pitch)·Rx(roll), away from pitch ±90° here.
    const Eigen::Vector3d ypr(std::atan2(m(1, 0), m(0, 0)), -std::asin(m(2, 0)),
                              std::atan2(m(2, 1), m(2, 2)));
    EXPECT_TRUE(VecNear(rows[k], 1, ypr * 180 / M_PI, 1e-9)) << "row " << k;
    if (k == 0) {
      EXPECT_TRUE(RateIsNan(rows[k], 4));
    } else {
      EXPECT_TRUE(VecNear(rows[k], 4, m * kOmegaBody * 180 / M_PI, kRateTol * 180 / M_PI))
          << "row " << k;
    }
  }
}

TEST_F(DeriveCliTest, ABadRowBlanksTheRatesOnEitherSideAndIsNotWritten) {
  const std::vector<int64_t> times = UnevenTimes(12);
  std::vector<std::string> lines = absl::StrSplit(RotationCsv(times), '\n', absl::SkipEmpty());
  lines[5] = absl::StrCat(times[5], ",nan,0,0,0");  // line 6
  const std::string input = absl::StrJoin(lines, "\n") + "\n";
  ProcessResult r = Convert("quat+angvel:body:derived", input,
                            {"--time_column", "--on_error=skip", "--batch_size=4"});
  EXPECT_EQ(r.exit_code, kExitBadRows) << r.err;
  EXPECT_THAT(r.err, HasSubstr("<stdin>:6: value 0 (w) is nan"));
  const auto rows = Fields(r.out);
  ASSERT_EQ(rows.size(), times.size() - 1) << r.out;
  for (size_t j = 0; j < rows.size(); ++j) {
    const size_t k = j < 5 ? j : j + 1;  // the input row
    EXPECT_EQ(rows[j][0], absl::StrCat(times[k]));
    if (k == 0 || k == 4 || k == 6) {
      EXPECT_TRUE(RateIsNan(rows[j], 5)) << "row " << k;
    } else {
      EXPECT_TRUE(VecNear(rows[j], 5, kOmegaBody, kRateTol)) << "row " << k;
    }
  }
  EXPECT_THAT(r.err, HasSubstr("errors=1 (non_finite=1)"));
  EXPECT_THAT(r.err, HasSubstr("derived_one_sided=1 derived_unavailable=3"));
  EXPECT_THAT(r.err, HasSubstr("skipped 1 bad row, wrote 11"));
}

TEST_F(DeriveCliTest, OnErrorFailWritesEveryRowBeforeTheBadOne) {
  const std::vector<int64_t> times = UnevenTimes(12);
  std::vector<std::string> lines = absl::StrSplit(RotationCsv(times), '\n', absl::SkipEmpty());
  // Rejected here (not sent): line 7 is the stream's last sample, answered at its end,
  // one-sided.
  std::vector<std::string> bad = lines;
  bad[7] = absl::StrCat(times[7], ",1,0,zero,0");
  ProcessResult r = Convert("quat+angvel:body:derived", absl::StrJoin(bad, "\n") + "\n",
                            {"--time_column", "--batch_size=3"});
  EXPECT_EQ(r.exit_code, kExitBadRows) << r.err;
  EXPECT_THAT(r.err, HasSubstr("<stdin>:8: field 4 (y) 'zero' is not a number"));
  EXPECT_THAT(r.err, HasSubstr("stopped at the bad row on line 8 after writing 7 rows"));
  auto rows = Fields(r.out);
  ASSERT_EQ(rows.size(), 7u) << r.out;
  EXPECT_EQ(rows[6][0], absl::StrCat(times[6]));
  EXPECT_TRUE(VecNear(rows[6], 5, kOmegaBody, kRateTol));
  EXPECT_THAT(r.err, HasSubstr("derived_one_sided=1"));
  // Rejected by the server: line 7's successor is bad, so its rate is unavailable.
  bad = lines;
  bad[7] = absl::StrCat(times[7], ",0,0,0,0");
  r = Convert("quat+angvel:body:derived", absl::StrJoin(bad, "\n") + "\n",
              {"--time_column", "--batch_size=3"});
  EXPECT_EQ(r.exit_code, kExitBadRows) << r.err;
  EXPECT_THAT(r.err, HasSubstr("<stdin>:8: "));
  rows = Fields(r.out);
  ASSERT_EQ(rows.size(), 7u) << r.out;
  EXPECT_TRUE(RateIsNan(rows[6], 5));
  EXPECT_TRUE(VecNear(rows[5], 5, kOmegaBody, kRateTol));
}

TEST_F(DeriveCliTest, NoRowsGiveNoOutputAndNoEndOfStreamRows) {
  ProcessResult r = Convert("quat+angvel:body:derived", "", {"--time_column"});
  EXPECT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_THAT(r.err, HasSubstr("samples_in=0 samples_out=0"));
  EXPECT_THAT(r.err, Not(HasSubstr("derived_")));
}

// The quaternion columns (w x y z) and times of EuRoC V1_02's ground truth.
struct Log {
  std::vector<int64_t> times;
  std::vector<Eigen::Vector4d> q;  // w x y z
  std::string csv;                 // "time,w,x,y,z" rows
};

Log ReadEuroc() {
  Log log;
  std::ifstream in(std::string(kExampleDataDir) + "/euroc_v102_gt.csv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = absl::StrSplit(line, ',');
    int64_t t;
    if (f.size() < 8 || !absl::SimpleAtoi(f[0], &t)) continue;
    log.times.push_back(t);
    log.q.emplace_back(Num(f[4]), Num(f[5]), Num(f[6]), Num(f[7]));
    absl::StrAppend(&log.csv, f[0], ",", f[4], ",", f[5], ",", f[6], ",", f[7], "\n");
  }
  return log;
}

// The chordal L2 mean of unit quaternions: the eigenvector of Σ q qᵀ with the largest
// eigenvalue (Markley et al. 2007), w ≥ 0.
Eigen::Quaterniond ChordalMean(const std::vector<Eigen::Vector4d>& qs) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  for (const Eigen::Vector4d& q : qs) {
    const Eigen::Vector4d u = q.normalized();
    m += u * u.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(m);
  Eigen::Vector4d v = solver.eigenvectors().col(3);  // eigenvalues ascend
  if (v[0] < 0) v = -v;
  return Eigen::Quaterniond(v[0], v[1], v[2], v[3]);
}

TEST_F(DeriveCliTest, MeanResamplingOfARealLogIsTheChordalMeanOfEachWindow) {
  const Log log = ReadEuroc();
  ASSERT_GT(log.times.size(), 3000u) << "the EuRoC sample was not found";  // 40 Hz, 83 s
  constexpr int64_t kPeriod = 100'000'000;  // 10 Hz: t_k = k·P, window [t_k − P/2, t_k + P/2)
  ProcessResult r =
      Convert("quat", log.csv, {"--time_column", "--resample_hz=10", "--resample_method=mean"});
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  // The oracle's windows, in order: every sample to the grid point nearest it (ties up).
  std::vector<int64_t> grid;
  std::vector<std::vector<Eigen::Vector4d>> windows;
  for (size_t i = 0; i < log.times.size(); ++i) {
    const int64_t k = (log.times[i] + kPeriod / 2) / kPeriod;  // times are positive
    if (grid.empty() || grid.back() != k * kPeriod) {
      grid.push_back(k * kPeriod);
      windows.emplace_back();
    }
    windows.back().push_back(log.q[i]);
  }
  const auto rows = Fields(r.out);
  ASSERT_EQ(rows.size(), grid.size()) << r.err;  // 40 Hz into 10 Hz: no empty window
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k][0], absl::StrCat(grid[k])) << "row " << k;
    EXPECT_TRUE(QuatNear(rows[k], 1, ChordalMean(windows[k]), kMeanTol)) << "row " << k;
  }
  EXPECT_THAT(r.err, HasSubstr(absl::StrCat("samples_in=", log.times.size(),
                                            " samples_out=", grid.size(), " errors=0")));
  // Slerp at the same grid points differs: point samples of a moving body, not means.
  ProcessResult slerp = Convert("quat", log.csv, {"--time_column", "--resample_hz=10"});
  ASSERT_EQ(slerp.exit_code, kExitOk) << slerp.err;
  EXPECT_NE(slerp.out, r.out);
}

TEST_F(DeriveCliTest, BadResampleMethodsAndDerivedWithoutTimesAreUsageErrors) {
  const std::string input = RotationCsv(UnevenTimes(3));
  ProcessResult r = Convert("quat", input, {"--time_column", "--resample_method=median"});
  EXPECT_EQ(r.exit_code, kExitUsage);
  EXPECT_THAT(r.err, HasSubstr("--resample_method='median' is not one of slerp, mean"));
  EXPECT_EQ(r.out, "");
  // mean needs a grid: the server's INVALID_ARGUMENT, before any row is read.
  r = Convert("quat", input, {"--time_column", "--resample_method=mean"});
  EXPECT_EQ(r.exit_code, kExitUsage);
  EXPECT_THAT(r.err, HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(r.err, HasSubstr("resample_hz"));
  EXPECT_EQ(r.out, "");
  // Rates need times.
  r = Convert("quat+angvel:body:derived", input, {});
  EXPECT_EQ(r.exit_code, kExitUsage);
  EXPECT_THAT(r.err, HasSubstr("needs --time_column"));
  EXPECT_EQ(r.out, "");
  // A derived item anywhere but last is a bad spec.
  r = Convert("angvel:body:derived+quat", input, {"--time_column"});
  EXPECT_EQ(r.exit_code, kExitUsage) << r.err;
}

TEST_F(DeriveCliTest, DescribeListsTheResampleMethods) {
  ProcessResult r = Cli("describe", {});
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Resampling methods (--resample_method, with --resample_hz)"));
  EXPECT_THAT(r.out, HasSubstr("  slerp (default)\n"));
  EXPECT_THAT(r.out, HasSubstr("  mean\n"));
  EXPECT_THAT(r.out, HasSubstr("chordal"));
}

}  // namespace
}  // namespace orient::client_testing

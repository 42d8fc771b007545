// Detect on synthetic logs whose convention and noise are known: a body that turns through
// large attitudes while its accelerometer measures gravity, its orientations written in one
// convention; Detect must name that convention (or an equivalent spelling) first, and must not
// be confident where the data cannot decide.
#include "orient/core/detect.h"

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/convert.h"
#include "tests/core/detect_testing.h"

namespace orient {
namespace {

using ::orient::detect_testing::BestSpellings;
using ::orient::detect_testing::Log;
using ::orient::detect_testing::RunDetect;
using ::testing::Contains;
using ::testing::HasSubstr;

constexpr double kG = 9.80665;

// n samples at 100 Hz of a body turning about a slowly changing axis (`turn` scales the
// attitude change), at rest in an ENU world: specific force Rᵀ·(0, 0, g) plus noise; the
// gyroscope measures the body rate. Orientations written in `spec` (Eigen for the motion,
// the core only to write the values in that convention).
Log MakeLog(const std::string& spec, int n, double turn, double noise, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0, noise);
  Log log;
  const Converter write = *Converter::Create("quat", spec);
  log.value_count = write.output_width();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const double dt = 0.01;
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    const Eigen::Vector3d omega =
        turn * Eigen::Vector3d(std::sin(0.7 * t), std::cos(0.4 * t), 0.5 * std::sin(0.2 * t));
    const Eigen::Vector3d f = q.toRotationMatrix().transpose() * Eigen::Vector3d(0, 0, kG);
    Converter::Sample s = *write.ConvertOne({q.w(), q.x(), q.y(), q.z()});
    log.orientation.insert(log.orientation.end(), s.values.begin(), s.values.end());
    log.orientation_ns.push_back(static_cast<int64_t>(i) * 10'000'000);
    log.imu_ns.push_back(static_cast<int64_t>(i) * 10'000'000 + 1'000'000);
    for (int k = 0; k < 3; ++k) {
      log.accel.push_back(f[k] + gauss(rng));
      log.gyro.push_back(omega[k] + 0.01 * gauss(rng) / std::max(noise, 1e-9));
    }
    const double angle = omega.norm() * dt;
    if (angle > 0) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega / omega.norm()));
    q.normalize();
  }
  return log;
}

class DetectConvention : public ::testing::TestWithParam<const char*> {};

TEST_P(DetectConvention, NamesTheTrueReadingFirstAndConfidently) {
  const std::string spec = GetParam();
  const Log log = MakeLog(spec, 1500, 1.0, 0.05, 11);
  for (bool gyro : {false, true}) {
    SCOPED_TRACE(gyro ? "with gyroscope" : "accelerometer only");
    const DetectReport r = RunDetect(log, gyro);
    EXPECT_EQ(r.verdict, Verdict::kConfident) << r.reason;
    EXPECT_THAT(BestSpellings(r), Contains(spec));
    ASSERT_FALSE(r.candidates.empty());
    EXPECT_EQ(r.candidates[0].world_up, "+z");
    EXPECT_THAT(r.candidates[0].consistent_presets, Contains("ros"));
    EXPECT_NEAR(r.candidates[0].gravity_m_s2, kG, 0.05);
    EXPECT_LT(r.candidates[0].residual_m_s2, 0.2);  // the noise is 0.05 per axis
  }
}

INSTANTIATE_TEST_SUITE_P(Conventions, DetectConvention,
                         ::testing::Values("quat", "quat:xyzw", "quat:passive", "quat:xyzw:passive",
                                           "euler:ZXY:deg", "euler:xyz", "euler:ZYZ:deg:passive",
                                           "matrix", "matrix:colmajor", "rotvec:deg", "mrp:passive",
                                           "ypr:deg"));

TEST(Detect, EquivalentSpellingsAreOneCandidate) {
  const Log log = MakeLog("matrix:colmajor", 800, 1.0, 0.05, 3);
  const DetectReport r = RunDetect(log, false);
  EXPECT_THAT(BestSpellings(r), Contains("matrix:colmajor"));
  EXPECT_THAT(BestSpellings(r), Contains("matrix:passive"));
  const Log ypr = MakeLog("euler:ZYX", 800, 1.0, 0.05, 4);
  const DetectReport y = RunDetect(ypr, false, DetectOptions{Representation::kYpr});
  EXPECT_EQ(y.verdict, Verdict::kConfident) << y.reason;
  EXPECT_THAT(BestSpellings(y), Contains("ypr"));
}

TEST(Detect, ALogThatBarelyTurnsIsInsufficient) {
  const Log log = MakeLog("euler:ZXY:deg", 1500, 0.01, 0.05, 5);
  const DetectReport r = RunDetect(log, false);
  EXPECT_EQ(r.verdict, Verdict::kInsufficient) << r.reason;
}

TEST(Detect, AFewSamplesAreInsufficient) {
  Log log = MakeLog("quat:xyzw", 20, 1.0, 0.05, 6);
  const DetectReport r = RunDetect(log, false);
  EXPECT_EQ(r.verdict, Verdict::kInsufficient) << r.reason;
}

TEST(Detect, AnAccelerometerOfAnotherBodyIsNeverAConfidentAnswer) {
  Log log = MakeLog("quat", 1500, 1.0, 0.05, 7);
  const Log other = MakeLog("quat", 1500, 1.3, 0.05, 8);  // a different motion's IMU
  log.accel = other.accel;
  log.gyro = other.gyro;
  for (bool gyro : {false, true}) {
    const DetectReport r = RunDetect(log, gyro);
    EXPECT_NE(r.verdict, Verdict::kConfident) << r.reason << " best " << r.candidates[0].spec;
  }
}

TEST(Detect, AGyroscopeThatDisagreesIsNoFit) {
  Log log = MakeLog("quat", 1500, 1.0, 0.05, 9);
  for (size_t i = 0; i < log.gyro.size(); i += 3) log.gyro[i] += 1.0;  // 1 rad/s off on x
  EXPECT_EQ(RunDetect(log, true).verdict, Verdict::kNoFit);
  EXPECT_EQ(RunDetect(log, false).verdict, Verdict::kConfident);
}

TEST(Detect, OneGlitchInTheOrientationsDoesNotHideTheAnswer) {
  Log log = MakeLog("quat", 1500, 1.0, 0.05, 10);
  const double glitch[4] = {0.1, -0.7, 0.7, 0.1};  // one sample far from its neighbours
  std::copy(glitch, glitch + 4, &log.orientation[4 * 700]);
  const DetectReport r = RunDetect(log, true);
  EXPECT_EQ(r.verdict, Verdict::kConfident) << r.reason;
  EXPECT_THAT(BestSpellings(r), Contains("quat"));
}

TEST(Detect, AnAccelerometerAtRestIsNotSaturated) {
  // A constant reading repeats its extremes in every sample: no plateau at a range's end.
  Log log = MakeLog("quat", 500, 1.0, 0.0, 11);
  for (size_t i = 0; i < log.accel.size(); i += 3) {
    log.accel[i] = 0.5;
    log.accel[i + 1] = -1.5;
    log.accel[i + 2] = 9.6;
  }
  EXPECT_EQ(RunDetect(log, false).saturated, 0);
}

TEST(Detect, OptionsAndShapesOutOfRangeAreRefused) {
  const Log log = MakeLog("quat", 100, 1.0, 0.05, 12);
  DetectInput in{4, log.orientation, log.orientation_ns, log.accel, log.imu_ns, {}};
  DetectOptions options;
  options.gravity = 0;
  EXPECT_THAT(Detect(in, options).status().message(), HasSubstr("gravity"));
  options = DetectOptions();
  options.representation = Representation::kMatrix;
  EXPECT_THAT(Detect(in, options).status().message(),
              HasSubstr("4 values per sample, but matrix holds 9"));
}

// The rows of a CSV file (a '#' header skipped), as numbers.
std::vector<std::vector<double>> ReadCsv(const std::string& path) {
  std::ifstream file(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(file, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> row;
    std::stringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

// The real EuRoC V1_02 flight: Vicon ground truth (q_RS, IMU to world, scalar first, world z
// up) and the same IMU's accelerometer and gyroscope, written again here in other conventions.
TEST(Detect, TheEurocFlightInEveryConventionWeWriteItIn) {
  const std::string dir = ORIENT_SOURCE_DIR;
  const auto gt = ReadCsv(dir + "/client/examples/data/euroc_v102_gt.csv");
  const auto imu = ReadCsv(dir + "/tests/data/euroc_v102_imu.csv");
  ASSERT_GT(gt.size(), 1000u);
  ASSERT_GT(imu.size(), 1000u);
  for (const char* spec :
       {"quat", "quat:xyzw", "quat:passive", "euler:ZXY:deg", "matrix:colmajor"}) {
    SCOPED_TRACE(spec);
    const Converter write = *Converter::Create("quat", spec);
    Log log;
    log.value_count = write.output_width();
    for (const auto& row : gt) {
      Converter::Sample s = *write.ConvertOne({row[4], row[5], row[6], row[7]});
      log.orientation.insert(log.orientation.end(), s.values.begin(), s.values.end());
      log.orientation_ns.push_back(static_cast<int64_t>(row[0]));
    }
    for (const auto& row : imu) {
      log.imu_ns.push_back(static_cast<int64_t>(row[0]));
      log.gyro.insert(log.gyro.end(), {row[1], row[2], row[3]});
      log.accel.insert(log.accel.end(), {row[4], row[5], row[6]});
    }
    // Accelerometer alone, a multirotor in dynamic flight is no test: its specific force
    // stays along its thrust axis, so a near-identity reading explains it as well as the true
    // one. Detect must then not answer confidently with a wrong reading.
    const DetectReport alone = RunDetect(log, false);
    if (alone.verdict == Verdict::kConfident) {
      EXPECT_THAT(BestSpellings(alone), Contains(spec));
    }
    // The gyroscope decides it: rates derived from the true reading match it.
    const DetectReport r = RunDetect(log, true);
    EXPECT_EQ(r.verdict, Verdict::kConfident) << r.reason;
    EXPECT_THAT(BestSpellings(r), Contains(spec));
    ASSERT_FALSE(r.candidates.empty());
    EXPECT_EQ(r.candidates[0].world_up, "+z");
    EXPECT_LT(r.candidates[0].gyro_rms_rad_s, 0.15);  // its own bias, ~0.08 rad/s, is in it
  }
}

TEST(Detect, ShapesAreChecked) {
  DetectInput in;
  const std::vector<double> v = {1, 0, 0};
  in.orientation = v;
  in.value_count = 4;
  EXPECT_EQ(Detect(in, DetectOptions()).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace orient

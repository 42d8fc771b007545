// Records (docs/conventions.md §8) through the `orient` CLI: the real binary against the real
// orientd on a free loopback port. A record's columns are its whole value list (the
// orientation's, then ITEM.COMPONENT); headers carry those names; bad items are reported by
// line naming the value; the summary counts covariances "not provided"; `orient describe`
// lists the item kinds and the covariance tolerance. Values are checked against the core
// library (the server runs the same core) and, for the gravity case, by hand.
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/cli/exit_codes.h"
#include "orient/core/convert.h"
#include "orient/core/output.h"
#include "orient/core/spec.h"
#include "tests/client/subprocess.h"
#include "tests/testing/random.h"

namespace orient::client_testing {
namespace {

using ::orient::cli::kExitBadRows;
using ::orient::cli::kExitOk;
using ::orient::cli::kExitUsage;
using ::testing::HasSubstr;
using ::testing::Not;

// The CSV carries 17 significant digits, which read back exactly, and the server runs the
// same core: agreement to a few ulps of the value.
constexpr double kCoreTol = 1e-12;

constexpr char kPx4Imu[] = "quat+gyro=angvel:body+accel=vec:body@ned";
constexpr char kRosImuWorld[] = "quat+gyro=angvel:body+accel=vec:world@ros";
constexpr char kRosImuHeader[] = "w,x,y,z,gyro.x,gyro.y,gyro.z,accel.x,accel.y,accel.z";

std::string Fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.17g", v);
  return b;
}

// Packed values as CSV rows of `width`, each after `time + i` when `time` >= 0.
std::string ToCsv(const std::vector<double>& packed, int width, int64_t time = -1) {
  std::string s;
  for (size_t i = 0; i < packed.size(); i += width) {
    if (time >= 0) absl::StrAppend(&s, time + static_cast<int64_t>(i / width), ",");
    for (int j = 0; j < width; ++j) absl::StrAppend(&s, j ? "," : "", Fmt(packed[i + j]));
    s += "\n";
  }
  return s;
}

// The data rows of CSV text (after `skip_lines`), without the first `skip_fields` fields.
std::vector<std::vector<double>> ParseCsv(const std::string& text, int skip_lines,
                                          int skip_fields = 0) {
  std::vector<std::vector<double>> rows;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n', absl::SkipEmpty())) {
    if (line_number++ < skip_lines) continue;
    std::vector<double> row;
    int i = 0;
    for (absl::string_view f : absl::StrSplit(line, ',')) {
      if (i++ < skip_fields) continue;
      double v;
      row.push_back(absl::SimpleAtod(f, &v) ? v : std::nan(""));
    }
    rows.push_back(row);
  }
  return rows;
}

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

std::vector<double> CoreConvert(const std::string& from, const std::string& to,
                                const std::vector<double>& in) {
  absl::StatusOr<Converter> c = Converter::Create(from, to);
  EXPECT_TRUE(c.ok()) << c.status();
  if (!c.ok()) return {};
  const size_t n = in.size() / c->input_width();
  std::vector<double> out(n * c->output_width());
  std::vector<SampleStatus> status(n);
  EXPECT_TRUE(c->ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(status)).ok());
  return out;
}

// Seeded IMU records of kPx4Imu: the level, north-facing vehicle at rest first.
std::vector<double> ImuRecords(int random_count, testing::SeededRandom& rng) {
  std::vector<double> v = {1, 0, 0, 0, 0.01, -0.02, 0.03, 0, 0, -9.81};
  for (int i = 0; i < random_count; ++i) {
    const std::array<double, 4> q = rng.RotationWxyz();
    v.insert(v.end(), q.begin(), q.end());
    for (int j = 0; j < 3; ++j) v.push_back(rng.Uniform(-3, 3));
    for (int j = 0; j < 3; ++j) v.push_back(rng.Uniform(-20, 20));
  }
  return v;
}

class RecordCliTest : public ::testing::Test {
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

  ProcessResult Convert(const std::string& from, const std::string& to, const std::string& input,
                        std::vector<std::string> flags = {}) {
    flags.insert(flags.begin(), {"--from=" + from, "--to=" + to});
    return Cli("convert", flags, input);
  }

  // Checks each data row of `out` (after `skip_lines`, without `skip_fields`) against `want`.
  static void ExpectRows(const std::string& out, int skip_lines, int skip_fields,
                         const std::vector<double>& want, int width) {
    const std::vector<std::vector<double>> got = ParseCsv(out, skip_lines, skip_fields);
    ASSERT_EQ(got.size() * width, want.size()) << out;
    for (size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i].size(), static_cast<size_t>(width)) << "row " << i;
      for (int j = 0; j < width; ++j) {
        const double w = want[i * width + j];
        EXPECT_NEAR(got[i][j], w, kCoreTol * std::max(1.0, std::abs(w)))
            << "row " << i << " value " << j;
      }
    }
  }

  std::unique_ptr<Orientd> server_;
};

TEST_F(RecordCliTest, ImuRecordColumnsConvertWithValueNamesInTheHeader) {
  testing::SeededRandom rng(/*default_seed=*/91);
  const std::vector<double> in = ImuRecords(50, rng);
  const std::string input =
      "timestamp_us,q_w,q_x,q_y,q_z,gx,gy,gz,ax,ay,az\n" + ToCsv(in, 10, /*time=*/1000);
  ProcessResult r = Convert(kPx4Imu, kRosImuWorld, input, {"--time_column"});
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  // The header out: the time field's own name, then the server's value names.
  EXPECT_EQ(FirstLine(r.out), absl::StrCat("timestamp_us,", kRosImuHeader));
  EXPECT_TRUE(absl::StartsWith(r.out.substr(r.out.find('\n') + 1), "1000,")) << r.out;
  ExpectRows(r.out, 1, 1, CoreConvert(kPx4Imu, kRosImuWorld, in), 10);
  // Level and at rest: gravity's reaction, 9.81 up, is +z in the ENU world.
  const std::vector<double> first = ParseCsv(r.out, 1, 1)[0];
  EXPECT_NEAR(first[7], 0, kCoreTol);
  EXPECT_NEAR(first[8], 0, kCoreTol);
  EXPECT_NEAR(first[9], 9.81, kCoreTol * 10);
  EXPECT_THAT(r.err, HasSubstr("summary: samples_in=51 samples_out=51 errors=0"));
  EXPECT_THAT(r.err, Not(HasSubstr("covariances_not_provided")));
}

TEST_F(RecordCliTest, AHeaderOfValueNamesIsRecognisedAndAnswered) {
  // The CLI's own output header, fed back in: recognised as a header (no number in it), and
  // answered with the other side's names.
  testing::SeededRandom rng(/*default_seed=*/92);
  const std::vector<double> ros = CoreConvert(kPx4Imu, kRosImuWorld, ImuRecords(10, rng));
  ProcessResult r = Convert(kRosImuWorld, "rpy:deg+rate=angvel:body:deg+f=vec:world@ned",
                            std::string(kRosImuHeader) + "\n" + ToCsv(ros, 10));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_EQ(FirstLine(r.out), "roll,pitch,yaw,rate.x,rate.y,rate.z,f.x,f.y,f.z");
  ExpectRows(r.out, 1, 0,
             CoreConvert(kRosImuWorld, "rpy:deg+rate=angvel:body:deg+f=vec:world@ned", ros), 9);
  // A '#' header stays commented out in the answer.
  r = Convert(kRosImuWorld, kRosImuWorld, std::string("#") + kRosImuHeader + "\n" + ToCsv(ros, 10));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_EQ(FirstLine(r.out), std::string("#") + kRosImuHeader);
}

TEST_F(RecordCliTest, BadRecordRowsNameTheValueAndTheItem) {
  constexpr char kFrom[] = "quat+gyro=angvel:body+g=cov:body@ned";
  constexpr char kTo[] = "quat+gyro=angvel:body+g=cov:body@ros";
  const std::string good = "1,0,0,0,0.1,0.2,0.3,2,0.5,0,0.5,1,0,0,0,3";
  const std::string input = good + "\n" +                                    // line 1
                            "1,0,0,0,0.1,nan,0.3,2,0.5,0,0.5,1,0,0,0,3\n" +  // gyro.y
                            "1,0,0,0,0.1,0.2,0.3,2,0.6,0,0.5,1,0,0,0,3\n" +  // g.xy ≠ g.yx
                            "1,0,0,0,0.1,0.2,0.3,1,2,0,2,1,0,0,0,1\n" +      // eigenvalue −1
                            "1,0,0,0,0.1,0.2,0.3,2,0.5,0,0.5,1,0,0,0\n" +    // 15 fields
                            good + "\n";
  ProcessResult r = Convert(kFrom, kTo, input, {"--on_error=skip"});
  EXPECT_EQ(r.exit_code, kExitBadRows) << r.err;
  EXPECT_THAT(r.err, HasSubstr("<stdin>:2: value 5 (gyro.y) is nan"));
  EXPECT_THAT(r.err, HasSubstr("<stdin>:3: g is not symmetric: g.xy and g.yx"));
  EXPECT_THAT(r.err, HasSubstr("<stdin>:4: g is not positive semi-definite"));
  EXPECT_THAT(r.err, HasSubstr("<stdin>:5: expected 16 fields (w, x, y, z, gyro.x, gyro.y, "
                               "gyro.z, g.xx, g.xy, g.xz, g.yx, g.yy, g.yz, g.zx, g.zy, g.zz), "
                               "found 15"));
  EXPECT_THAT(r.err, HasSubstr("errors=3 (non_finite=1 covariance_not_symmetric=1 "
                               "covariance_not_positive_semidefinite=1)"));
  EXPECT_THAT(r.err, HasSubstr("skipped 4 bad rows, wrote 2"));
  const std::vector<std::vector<double>> rows = ParseCsv(r.out, 0);
  ASSERT_EQ(rows.size(), 2u) << r.out;
  EXPECT_EQ(rows[0], rows[1]);
}

TEST_F(RecordCliTest, SummaryCountsCovariancesNotProvided) {
  // sensor_msgs/Imu's "not provided": a first element of −1 passes unchanged and is counted.
  const std::string missing = "1,0,0,0,0.1,0.2,0.3,-1,0,0,0,0,0,0,0,0\n";
  const std::string given = "1,0,0,0,0.1,0.2,0.3,1,0,0,0,2,0,0,0,3\n";
  ProcessResult r = Convert("quat+angvel:body+cov:body@ned", "quat+angvel:body+cov:body@ros",
                            missing + given + missing, {"--batch_size=1"});
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_THAT(r.err, HasSubstr("gaps=0 skipped_grid_points=0 covariances_not_provided=2\n"));
  const std::vector<std::vector<double>> rows = ParseCsv(r.out, 0);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(std::vector<double>(rows[0].begin() + 7, rows[0].end()),
            std::vector<double>({-1, 0, 0, 0, 0, 0, 0, 0, 0}));
  // FRD → FLU: C_b = diag(1, −1, −1) leaves a diagonal covariance as it is.
  EXPECT_EQ(std::vector<double>(rows[1].begin() + 7, rows[1].end()),
            std::vector<double>({1, 0, 0, 0, 2, 0, 0, 0, 3}));
}

TEST_F(RecordCliTest, MismatchedRecordSpecsAreAUsageError) {
  ProcessResult r = Convert("quat+vec:body@ned", "quat+angvel:body@ros", "1,0,0,0,1,2,3\n");
  EXPECT_EQ(r.exit_code, kExitUsage);
  EXPECT_THAT(r.err, HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(r.err, HasSubstr("'quat+vec:body@ned'"));
  EXPECT_THAT(r.err, HasSubstr("'quat+angvel:body@ros'"));
  EXPECT_EQ(r.out, "");
}

TEST_F(RecordCliTest, ResampledRecordRowsCarryGridTimes) {
  // Two records 20 ms apart resampled at 100 Hz: the middle row is their average (a turn
  // of 0 here, so the slerp is trivial and the vec is the plain mean).
  const std::string input = "t,w,x,y,z,v.x,v.y,v.z\n0,1,0,0,0,0,0,-10\n20,1,0,0,0,2,4,-20\n";
  ProcessResult r = Convert("quat+v=vec:body@ned", "quat+v=vec:world@ros", input,
                            {"--time_column", "--time_unit=ms", "--resample_hz=100"});
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_EQ(FirstLine(r.out), "t,w,x,y,z,v.x,v.y,v.z");
  const std::vector<std::vector<double>> rows = ParseCsv(r.out, 1);
  ASSERT_EQ(rows.size(), 3u) << r.out;
  const double h = std::sqrt(0.5);
  const std::vector<double> want = {10, h, 0, 0, h, 2, 1, 15};  // v_ENU = (v_E, v_N, −v_D)
  for (int j = 0; j < 8; ++j) EXPECT_NEAR(rows[1][j], want[j], kCoreTol * 20) << j;
}

TEST_F(RecordCliTest, DescribePrintsItemKindsAndTheCovarianceTolerance) {
  ProcessResult r = Cli("describe", {});
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\nRecord items ("));
  EXPECT_THAT(r.out, HasSubstr("  vec        3  values x y z             options: body world\n"));
  EXPECT_THAT(r.out, HasSubstr("  angvel     3  values x y z             options: body world rad "
                               "deg derived (axial)\n"));
  EXPECT_THAT(r.out, HasSubstr("  cov        9  values xx xy ... zz      options: body world\n"));
  EXPECT_THAT(r.out, HasSubstr("  cov6       36 values x_x x_y ... rz_rz options: body world "
                               "(axial)\n"));
  EXPECT_THAT(r.out, HasSubstr(absl::StrCat(
                         "covariances symmetric and positive semi-definite within ",
                         absl::StrFormat("%g", kCovarianceTolerance), " of their largest entry")));
  // Item kinds come after the representations, before the Euler sequences.
  EXPECT_LT(r.out.find("Representations"), r.out.find("Record items"));
  EXPECT_LT(r.out.find("Record items"), r.out.find("Euler sequences"));
}

// ---------------------------------------------------------------------------------------
// The sensor-log sample's IMU mode: the real PX4 IMU into the ROS world.
// ---------------------------------------------------------------------------------------

// The mean specific force of the flight in the ENU world: g up, off by the accelerometer's
// calibration (the whole log gives 9.70 m/s²; 2000 samples, 8 s from the start, near it).
constexpr double kGravity = 9.80665;
constexpr double kGravityTolerance = 0.3;
constexpr double kHorizontalTolerance = 0.1;

// The three numbers of the sample's line "gravity … m/s^2): x +0.006  y -0.006  z +9.702 …".
std::vector<double> GravityLine(const std::string& out) {
  const size_t at = out.find("m/s^2): ", out.find("gravity in the world frame"));
  if (at == std::string::npos) return {};
  const std::vector<std::string> words =
      absl::StrSplit(out.substr(at + 8, out.find('\n', at) - at - 8), ' ', absl::SkipEmpty());
  std::vector<double> v;
  for (size_t i = 0; i + 1 < words.size() && v.size() < 3; i += 2) {
    absl::string_view number = words[i + 1];
    absl::ConsumePrefix(&number, "+");
    double d;
    if (words[i] != std::string(1, "xyz"[v.size()]) || !absl::SimpleAtod(number, &d)) return {};
    v.push_back(d);
  }
  return v;
}

TEST_F(RecordCliTest, SensorLogImuModeFindsGravityUpInTheRosWorld) {
  const std::string out_path = ::testing::TempDir() + "/sensor_log_imu.csv";
  ProcessResult r = RunProcess({kSensorLogPath, "--server=" + server_->address(), "--mode=imu",
                                "--limit=2000", "--imu_output=" + out_path});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_THAT(r.out, Not(HasSubstr("px4_x21_attitude.csv:")));  // the IMU only
  // The first IMU sample falls 40 ms after one attitude sample and 36 ms before the next: dropped.
  EXPECT_THAT(r.out, HasSubstr("px4_x21_sensor_combined.csv: 2000 samples, 1999 joined"));
  EXPECT_THAT(r.out, HasSubstr(absl::StrCat("streamed ", kPx4Imu, " -> ", kRosImuWorld)));
  const std::vector<double> g = GravityLine(r.out);
  ASSERT_EQ(g.size(), 3u) << r.out;
  EXPECT_NEAR(g[0], 0, kHorizontalTolerance) << r.out;
  EXPECT_NEAR(g[1], 0, kHorizontalTolerance) << r.out;
  EXPECT_NEAR(g[2], kGravity, kGravityTolerance) << r.out;
  // Its CSV: the server's value names, one row per joined sample, and the printed mean.
  std::ifstream f(out_path);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(FirstLine(text), absl::StrCat("time_ns,", kRosImuHeader));
  const std::vector<std::vector<double>> rows = ParseCsv(text, 1, 1);
  ASSERT_EQ(rows.size(), 1999u);
  double z = 0;
  for (const std::vector<double>& row : rows) z += row[9];
  EXPECT_NEAR(z / 1999, g[2], 1e-3);  // printed with 3 decimals

  // A mode it does not know is a usage error.
  r = RunProcess({kSensorLogPath, "--server=" + server_->address(), "--mode=gps"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--mode=gps"));
}

}  // namespace
}  // namespace orient::client_testing

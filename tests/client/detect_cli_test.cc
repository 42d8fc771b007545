// `orient detect` (docs/conventions.md §10) through the real binary against the real orientd
// on a free loopback port, on real logs whose conventions are known: PX4 (vehicle_attitude
// quaternions w x y z, FRD body to NED world, and sensor_combined, microsecond times) must come
// out confident `quat` with up −z; EuRoC V1_02 (ground truth and IMU, ns) confident `quat`
// with up +z. The test itself rewrites PX4 into one joined file (the two streams side by side,
// each row blank where a stream has no sample) and into scalar-last quaternions, and checks
// the answer follows; --json parses as JSON with the named fields; bad flags and columns are
// clear usage errors; an accelerometer given the wrong unit is no_fit, never confident.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/cli/exit_codes.h"
#include "tests/client/subprocess.h"

namespace orient::client_testing {
namespace {

using ::google::protobuf::ListValue;
using ::google::protobuf::Struct;
using ::google::protobuf::Value;
using ::orient::cli::kExitBadRows;
using ::orient::cli::kExitOk;
using ::orient::cli::kExitUsage;
using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kPx4Attitude = std::string(kExampleDataDir) + "/px4_x21_attitude.csv";
const std::string kPx4Imu = std::string(kExampleDataDir) + "/px4_x21_sensor_combined.csv";
const std::string kEurocGt = std::string(kExampleDataDir) + "/euroc_v102_gt.csv";
const std::string kEurocImu = std::string(kTestDataDir) + "/euroc_v102_imu.csv";

// The rows of the two PX4 files (header included).
constexpr int kPx4AttitudeRows = 6461;
constexpr int kPx4ImuRows = 17070;

const std::vector<std::string> kPx4Accel = {
    "--accel_columns=accel_x_m_s2,accel_y_m_s2,accel_z_m_s2"};
const std::vector<std::string> kPx4Gyro = {"--gyro_columns=gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s"};

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream out(path, std::ios::trunc);
  out << text;
  EXPECT_TRUE(out.good()) << path;
  return path;
}

int64_t Time(const std::vector<std::string>& fields) {
  int64_t t = 0;
  EXPECT_TRUE(absl::SimpleAtoi(fields[0], &t)) << fields[0];
  return t;
}

// One file holding both PX4 logs: time, q_w..q_z, accel x..z, gyro x..z. The two logs are
// merged by time; a row holds both when their times are equal, otherwise the other log's
// columns are left empty. The values are the files' text, untouched.
std::string JoinedPx4() {
  const std::vector<std::string> att = ReadLines(kPx4Attitude);
  const std::vector<std::string> imu = ReadLines(kPx4Imu);
  std::string out = "time_us,q_w,q_x,q_y,q_z,ax,ay,az,gx,gy,gz\n";
  size_t i = 1, j = 1;
  while (i < att.size() || j < imu.size()) {
    std::vector<std::string> a, m;
    if (i < att.size()) a = absl::StrSplit(att[i], ',');
    if (j < imu.size()) m = absl::StrSplit(imu[j], ',');
    const bool take_a = i < att.size() && (j == imu.size() || Time(a) <= Time(m));
    const bool take_m = j < imu.size() && (i == att.size() || Time(m) <= Time(a));
    const std::string time = take_a ? a[0] : m[0];
    const std::string q = take_a ? absl::StrJoin(a.begin() + 4, a.begin() + 8, ",") : ",,,";
    const std::string f = take_m ? absl::StrJoin({m[4], m[5], m[6]}, ",") : ",,";
    const std::string w = take_m ? absl::StrJoin({m[1], m[2], m[3]}, ",") : ",,";
    absl::StrAppend(&out, time, ",", q, ",", f, ",", w, "\n");
    i += take_a ? 1 : 0;
    j += take_m ? 1 : 0;
  }
  return out;
}

// The PX4 attitude with its quaternions written scalar last (x y z w), columns unnamed.
std::string Px4ScalarLast() {
  const std::vector<std::string> att = ReadLines(kPx4Attitude);
  std::string out = "t,c1,c2,c3,c4\n";
  for (size_t i = 1; i < att.size(); ++i) {
    const std::vector<std::string> a = absl::StrSplit(att[i], ',');
    absl::StrAppend(&out, a[0], ",", a[5], ",", a[6], ",", a[7], ",", a[4], "\n");
  }
  return out;
}

// The text parsed as JSON; a test failure if it is not JSON.
Struct ParseJson(const std::string& text) {
  Struct s;
  const auto status = google::protobuf::util::JsonStringToMessage(text, &s);
  EXPECT_TRUE(status.ok()) << status << "\n" << text;
  return s;
}

const Value& Field(const Struct& s, const std::string& name) {
  static const Value kMissing;
  const auto it = s.fields().find(name);
  if (it == s.fields().end()) {
    ADD_FAILURE() << "no field '" << name << "'";
    return kMissing;
  }
  return it->second;
}

std::vector<std::string> Strings(const Value& v) {
  std::vector<std::string> out;
  for (const Value& item : v.list_value().values()) out.push_back(item.string_value());
  return out;
}

const Struct& FirstCandidate(const Struct& answer) {
  static const Struct kNone;
  const ListValue& c = Field(answer, "candidates").list_value();
  if (c.values_size() == 0) {
    ADD_FAILURE() << "no candidates";
    return kNone;
  }
  return c.values(0).struct_value();
}

class DetectCliTest : public SharedOrientdTest {
 protected:
  static ProcessResult Detect(std::vector<std::string> flags) {
    return RunCli(*server_, "detect", flags);
  }

  // The PX4 logs as they are, with the gyroscope unless `gyro` is false.
  static std::vector<std::string> Px4Flags(bool gyro = true) {
    std::vector<std::string> f = {
        "--orientation=" + kPx4Attitude, "--orientation_columns=q_w,q_x,q_y,q_z",
        "--orientation_time_unit=us", "--imu=" + kPx4Imu, "--imu_time_unit=us"};
    f.insert(f.end(), kPx4Accel.begin(), kPx4Accel.end());
    if (gyro) f.insert(f.end(), kPx4Gyro.begin(), kPx4Gyro.end());
    return f;
  }

  // Runs detect with `flags` and --json; expects exit 0 and returns the parsed answer.
  static Struct DetectJson(std::vector<std::string> flags, std::string* text = nullptr) {
    flags.push_back("--json");
    ProcessResult r = Detect(flags);
    EXPECT_EQ(r.exit_code, kExitOk) << r.err;
    if (text != nullptr) *text = r.out;
    return ParseJson(r.out);
  }
};

TEST_F(DetectCliTest, Px4IsConfidentQuaternionsInAWorldWithUpMinusZ) {
  const Struct answer = DetectJson(Px4Flags());
  EXPECT_EQ(Field(answer, "verdict").string_value(), "confident")
      << Field(answer, "reason").string_value();
  const Struct& best = FirstCandidate(answer);
  EXPECT_EQ(Field(best, "spec").string_value(), "quat");
  EXPECT_EQ(Field(best, "world_up").string_value(), "-z");
  EXPECT_THAT(Strings(Field(best, "consistent_presets")), Contains("ned"));
  // The right reading: R·f has length g and little wander (the log is a real flight).
  EXPECT_NEAR(Field(best, "gravity_m_s2").number_value(), 9.7, 0.3);
  EXPECT_LT(Field(best, "residual_m_s2").number_value(), 1.5);
  EXPECT_TRUE(Field(best, "gyro_rms_rad_s").has_number_value());
  EXPECT_EQ(Field(answer, "orientation_samples").number_value(), kPx4AttitudeRows);
  EXPECT_EQ(Field(answer, "imu_samples").number_value(), kPx4ImuRows);
  EXPECT_GT(Field(answer, "pairs").number_value(), kPx4AttitudeRows / 2);
  EXPECT_GT(Field(answer, "readings_tried").number_value(), 1);
}

TEST_F(DetectCliTest, TheTableLeadsWithTheVerdictThenTheBestCandidate) {
  ProcessResult r = Detect(Px4Flags());
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  const std::vector<std::string> lines = absl::StrSplit(r.out, '\n');
  ASSERT_GT(lines.size(), 5u) << r.out;
  EXPECT_THAT(lines[0], StartsWith("verdict"));
  EXPECT_THAT(lines[0], HasSubstr("confident"));
  EXPECT_THAT(lines[1], StartsWith("reason"));
  bool found = false;
  for (const std::string& line : lines) {
    if (absl::StartsWith(line, "  1  ")) {
      found = true;
      EXPECT_THAT(line, HasSubstr("  quat  ")) << r.out;
      EXPECT_THAT(line, HasSubstr("-z (ned)")) << r.out;
    }
  }
  EXPECT_TRUE(found) << r.out;
  EXPECT_THAT(r.out, HasSubstr("the data cannot tell:\n  - "));
  EXPECT_THAT(r.out, HasSubstr(absl::StrCat(kPx4AttitudeRows, " orientation and ", kPx4ImuRows,
                                            " IMU samples")));
  // Progress on stderr: the rows read from each file.
  EXPECT_THAT(r.err, HasSubstr(absl::StrCat("read ", kPx4AttitudeRows, " orientation samples")));
}

TEST_F(DetectCliTest, EurocIsConfidentQuaternionsInAWorldWithUpPlusZ) {
  // EuRoC's header names carry units ("q_RS_w []", "#timestamp [ns]"): named without them.
  const Struct answer = DetectJson(
      {"--orientation=" + kEurocGt, "--orientation_columns=q_RS_w,q_RS_x,q_RS_y,q_RS_z",
       "--orientation_time=timestamp", "--imu=" + kEurocImu,
       "--accel_columns=a_RS_S_x,a_RS_S_y,a_RS_S_z", "--gyro_columns=w_RS_S_x,w_RS_S_y,w_RS_S_z"});
  EXPECT_EQ(Field(answer, "verdict").string_value(), "confident")
      << Field(answer, "reason").string_value();
  const Struct& best = FirstCandidate(answer);
  EXPECT_EQ(Field(best, "spec").string_value(), "quat");
  EXPECT_EQ(Field(best, "world_up").string_value(), "+z");
  EXPECT_THAT(Strings(Field(best, "consistent_presets")), Contains("ros"));
  EXPECT_NEAR(Field(best, "gravity_m_s2").number_value(), 9.8, 0.3);
  EXPECT_GT(Field(answer, "pairs").number_value(), 1000);
}

TEST_F(DetectCliTest, OneJoinedFileGivesTheSameAnswerAsTheTwoFiles) {
  const std::string joined = WriteTemp("px4_joined.csv", JoinedPx4());
  std::string two_files, one_file;
  DetectJson(Px4Flags(), &two_files);
  // Columns by name and by index (time_us,q_w..q_z,ax..az,gx..gz: the gyroscope is 8..10).
  const Struct answer = DetectJson(
      {"--orientation=" + joined, "--imu=" + joined, "--orientation_columns=q_w,q_x,q_y,q_z",
       "--orientation_time=time_us", "--orientation_time_unit=us", "--accel_columns=ax,ay,az",
       "--gyro_columns=8,9,10", "--imu_time_unit=us"},
      &one_file);
  EXPECT_EQ(Field(answer, "orientation_samples").number_value(), kPx4AttitudeRows);
  EXPECT_EQ(Field(answer, "imu_samples").number_value(), kPx4ImuRows);
  EXPECT_EQ(Field(FirstCandidate(answer), "spec").string_value(), "quat");
  // The same samples at the same times: the same answer, to the last digit.
  EXPECT_EQ(one_file, two_files);
}

TEST_F(DetectCliTest, ScalarLastQuaternionsComeOutAsQuatXyzw) {
  const std::string path = WriteTemp("px4_xyzw.csv", Px4ScalarLast());
  std::vector<std::string> flags = Px4Flags();
  flags[0] = "--orientation=" + path;
  flags[1] = "--orientation_columns=1,2,3,4";
  const Struct answer = DetectJson(flags);
  EXPECT_EQ(Field(answer, "verdict").string_value(), "confident")
      << Field(answer, "reason").string_value();
  const Struct& best = FirstCandidate(answer);
  EXPECT_EQ(Field(best, "spec").string_value(), "quat:xyzw");
  EXPECT_EQ(Field(best, "world_up").string_value(), "-z");
}

TEST_F(DetectCliTest, JsonHasTheNamedFieldsAndNullForAMissingGyroscope) {
  std::string text;
  const Struct answer = DetectJson(Px4Flags(/*gyro=*/false), &text);
  for (const char* name : {"verdict", "reason"}) {
    EXPECT_TRUE(Field(answer, name).has_string_value()) << name;
  }
  for (const char* name : {"candidates", "undetermined"}) {
    EXPECT_TRUE(Field(answer, name).has_list_value()) << name;
  }
  for (const char* name : {"pairs", "saturated", "rejected", "orientation_samples", "imu_samples",
                           "attitude_range_rad", "pair_tolerance_ns", "readings_tried"}) {
    EXPECT_TRUE(Field(answer, name).has_number_value()) << name;
  }
  EXPECT_GT(Field(answer, "undetermined").list_value().values_size(), 0);
  EXPECT_EQ(Field(answer, "pair_tolerance_ns").number_value(), 10e6);  // the server's default
  const ListValue& candidates = Field(answer, "candidates").list_value();
  ASSERT_GT(candidates.values_size(), 1);
  for (const Value& v : candidates.values()) {
    const Struct& c = v.struct_value();
    for (const char* name : {"spec", "world_up"}) {
      EXPECT_TRUE(Field(c, name).has_string_value()) << name;
    }
    for (const char* name : {"equivalent", "consistent_presets", "notes"}) {
      EXPECT_TRUE(Field(c, name).has_list_value()) << name;
    }
    for (const char* name : {"score", "residual_m_s2", "gravity_m_s2"}) {
      EXPECT_TRUE(Field(c, name).has_number_value()) << name;
    }
    // No gyroscope: its misfit is NaN on the wire, null in JSON.
    EXPECT_TRUE(Field(c, "gyro_rms_rad_s").has_null_value()) << text;
  }
  // Best first.
  EXPECT_LE(Field(FirstCandidate(answer), "score").number_value(),
            Field(candidates.values(1).struct_value(), "score").number_value());
  EXPECT_EQ(Field(FirstCandidate(answer), "spec").string_value(), "quat");
}

TEST_F(DetectCliTest, ReprNarrowsTheReadingsTriedAndPairToleranceIsSent) {
  const Struct any = DetectJson(Px4Flags());
  std::vector<std::string> flags = Px4Flags();
  flags.push_back("--repr=quat");
  flags.push_back("--pair_tolerance=3ms");
  const Struct quat = DetectJson(flags);
  EXPECT_LT(Field(quat, "readings_tried").number_value(),
            Field(any, "readings_tried").number_value());
  EXPECT_EQ(Field(quat, "pair_tolerance_ns").number_value(), 3e6);
  EXPECT_LE(Field(quat, "pairs").number_value(), Field(any, "pairs").number_value());
  EXPECT_EQ(Field(FirstCandidate(quat), "spec").string_value(), "quat");
}

TEST_F(DetectCliTest, AnAccelerometerInTheWrongUnitIsNoFitNotConfident) {
  std::vector<std::string> flags = Px4Flags();
  flags.push_back("--accel_unit=g");  // the log is in m/s²: R·f would be 9.8 g long
  const Struct answer = DetectJson(flags);
  EXPECT_EQ(Field(answer, "verdict").string_value(), "no_fit")
      << Field(answer, "reason").string_value();
}

struct UsageCase {
  std::string name;
  std::vector<std::string> change;  // flags replacing (same name) or added to Px4Flags()
  std::vector<std::string> drop;    // flags of Px4Flags() removed, by name
  std::string message;              // in stderr
};

// gtest prints a case by its name.
void PrintTo(const UsageCase& c, std::ostream* os) { *os << c.name; }

class DetectUsageTest : public DetectCliTest, public ::testing::WithParamInterface<UsageCase> {};

TEST_P(DetectUsageTest, IsAClearUsageError) {
  const UsageCase& c = GetParam();
  std::vector<std::string> flags;
  for (const std::string& f : Px4Flags()) {
    const std::string name = f.substr(0, f.find('='));
    bool keep = true;
    for (const std::string& d : c.drop) keep = keep && name != "--" + d;
    for (const std::string& r : c.change) keep = keep && name != r.substr(0, r.find('='));
    if (keep) flags.push_back(f);
  }
  flags.insert(flags.end(), c.change.begin(), c.change.end());
  ProcessResult r = Detect(flags);
  EXPECT_EQ(r.exit_code, kExitUsage) << r.err;
  EXPECT_THAT(r.err, HasSubstr(c.message));
  EXPECT_THAT(r.err, StartsWith("orient detect: "));
  EXPECT_EQ(r.out, "");
}

INSTANTIATE_TEST_SUITE_P(
    Flags, DetectUsageTest,
    ::testing::Values(
        UsageCase{"MissingImu", {}, {"imu"}, "--imu=FILE is required"},
        UsageCase{"UnknownColumn",
                  {"--accel_columns=accel_x_m_s2,accel_y_m_s2,accel_up"},
                  {},
                  "has no column 'accel_up' (its columns: timestamp_us,"},
        UsageCase{"AccelSignTwo", {"--accel_sign=2"}, {}, "--accel_sign='2' is not 1 or -1"},
        UsageCase{"MatrixWithFourColumns",
                  {"--repr=matrix"},
                  {},
                  "--repr=matrix has 9 values per sample"},
        UsageCase{"UnknownRepr", {"--repr=quaternion"}, {}, "--repr='quaternion' is not one of"},
        UsageCase{"TwoAccelColumns",
                  {"--accel_columns=accel_x_m_s2,accel_y_m_s2"},
                  {},
                  "--accel_columns names 2 columns; it needs 3"},
        UsageCase{"IndexPastTheLastColumn",
                  {"--gyro_columns=1,2,30"},
                  {},
                  "--gyro_columns: column 30 is past"},
        UsageCase{"BadTimeUnit", {"--imu_time_unit=sec"}, {}, "--imu_time_unit='sec'"},
        UsageCase{"BadAccelUnit", {"--accel_unit=mg"}, {}, "--accel_unit='mg'"},
        UsageCase{"NegativePairTolerance",
                  {"--pair_tolerance=-1ms"},
                  {},
                  "--pair_tolerance=-1ms must be"},
        UsageCase{
            "MissingFile", {"--imu=/nonexistent/imu.csv"}, {}, "cannot open /nonexistent/imu.csv"}),
    [](const ::testing::TestParamInfo<UsageCase>& param) { return param.param.name; });

TEST_F(DetectCliTest, ABadRowNamesTheFileTheLineAndTheColumn) {
  const std::string path = WriteTemp(
      "bad_row.csv", "t,w,x,y,z,ax,ay,az\n0,1,0,0,0,0,0,9.8\n10000000,1,0,zero,0,0,0,9.8\n");
  ProcessResult r = Detect({"--orientation=" + path, "--imu=" + path,
                            "--orientation_columns=w,x,y,z", "--accel_columns=ax,ay,az"});
  EXPECT_EQ(r.exit_code, kExitBadRows) << r.err;
  EXPECT_THAT(r.err, HasSubstr(path + ":3: y 'zero' is not a number"));
  // Times must not decrease.
  const std::string back =
      WriteTemp("backwards.csv", "t,w,x,y,z,ax,ay,az\n20,1,0,0,0,0,0,9.8\n10,1,0,0,0,0,0,9.8\n");
  r = Detect({"--orientation=" + back, "--imu=" + back, "--orientation_columns=w,x,y,z",
              "--accel_columns=ax,ay,az"});
  EXPECT_EQ(r.exit_code, kExitBadRows) << r.err;
  EXPECT_THAT(r.err, HasSubstr(back + ":3: orientation time t=10 is before the previous"));
}

TEST_F(DetectCliTest, AnUnreachableServerIsAFailure) {
  std::vector<std::string> argv = {kOrientCliPath, "detect", "--server=127.0.0.1:1",
                                   "--stream_timeout=5s"};
  for (const std::string& f : Px4Flags()) argv.push_back(f);
  ProcessResult r = RunProcess(argv);
  EXPECT_EQ(r.exit_code, cli::kExitFailure) << r.err;
  EXPECT_THAT(r.err, HasSubstr("UNAVAILABLE"));
}

}  // namespace
}  // namespace orient::client_testing

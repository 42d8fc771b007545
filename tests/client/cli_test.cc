// End-to-end tests of the `orient` CLI: the real binary against the real orientd on a free
// loopback port, every result compared with the core library's own (orient::Converter).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/convert.h"
#include "orient/core/spec.h"
#include "tests/client/subprocess.h"

namespace orient::client_testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// Elementwise agreement with the core library: the server runs the same core, and the CSV
// carries 17 significant digits, which read back exactly; a few ulps of slack only.
constexpr double kCoreTol = 1e-12;
// The seed of the random rotations (printed with every failure through the test's input).
constexpr unsigned kSeed = 20261213;

std::string Fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.17g", v);
  return b;
}

// Rows of numbers from CSV text (no header).
std::vector<std::vector<double>> ParseCsv(const std::string& text, int skip_fields = 0) {
  std::vector<std::vector<double>> rows;
  for (absl::string_view line : absl::StrSplit(text, '\n', absl::SkipEmpty())) {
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

std::string ToCsv(const std::vector<double>& packed, int width) {
  std::string s;
  for (size_t i = 0; i < packed.size(); i += width) {
    for (int j = 0; j < width; ++j) absl::StrAppend(&s, j ? "," : "", Fmt(packed[i + j]));
    s += "\n";
  }
  return s;
}

// Seeded unit quaternions (w x y z), with the cases chosen on purpose first: the identity,
// half turns about each axis, a tiny rotation, and pitch ±90° (gimbal lock for ZYX).
std::vector<double> SampleQuaternions(int random_count) {
  const double h = std::sqrt(0.5);
  std::vector<double> q = {1, 0,    0, 0, 0, 1, 0, 0, 0, 0, 1,  0, 0,   0,   0,   1,
                           1, 1e-8, 0, 0, h, 0, h, 0, h, 0, -h, 0, 0.5, 0.5, 0.5, 0.5};
  std::mt19937_64 rng(kSeed);
  std::normal_distribution<double> normal;
  for (int i = 0; i < random_count; ++i) {
    double v[4], n = 0;
    for (double& x : v) {
      x = normal(rng);
      n += x * x;
    }
    for (double x : v) q.push_back(x / std::sqrt(n));
  }
  return q;
}

// The core library's answer, packed.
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

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<Orientd>> server = Orientd::Start();
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
  }

  ProcessResult Cli(std::vector<std::string> args, const std::string& input = "") {
    std::vector<std::string> argv = {kOrientCliPath};
    if (!args.empty()) {
      argv.push_back(args[0]);
      argv.push_back("--server=" + server_->address());
      argv.insert(argv.end(), args.begin() + 1, args.end());
    }
    ProcessResult r = RunProcess(argv, input);
    EXPECT_FALSE(r.timed_out) << absl::StrJoin(argv, " ");
    return r;
  }

  ProcessResult Convert(const std::string& from, const std::string& to, const std::string& input,
                        std::vector<std::string> flags = {}) {
    std::vector<std::string> args = {"convert", "--from=" + from, "--to=" + to};
    args.insert(args.end(), flags.begin(), flags.end());
    return Cli(args, input);
  }

  // Checks that the CLI converts `in` (packed values of `from`) exactly as the core does.
  void ExpectMatchesCore(const std::string& from, const std::string& to,
                         const std::vector<double>& in, std::vector<std::string> flags = {}) {
    SCOPED_TRACE(absl::StrCat(from, " -> ", to, " (seed ", kSeed, ")"));
    absl::StatusOr<Spec> from_spec = ParseSpec(from);
    absl::StatusOr<Spec> to_spec = ParseSpec(to);
    ASSERT_TRUE(from_spec.ok() && to_spec.ok());
    const int k = ValueCount(*from_spec), m = ValueCount(*to_spec);
    ProcessResult r = Convert(from, to, ToCsv(in, k), flags);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<double> want = CoreConvert(from, to, in);
    const std::vector<std::vector<double>> got = ParseCsv(r.out);
    ASSERT_EQ(got.size() * m, want.size()) << r.out;
    for (size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i].size(), static_cast<size_t>(m)) << "row " << i + 1;
      for (int j = 0; j < m; ++j) {
        const double w = want[i * m + j];
        EXPECT_NEAR(got[i][j], w, kCoreTol * std::max(1.0, std::abs(w)))
            << "row " << i + 1 << " value " << j << " (" << ValueNames(*to_spec)[j] << ")";
      }
    }
  }

  std::unique_ptr<Orientd> server_;
};

// ---------------------------------------------------------------------------------------
// Every representation and option, in both directions.
// ---------------------------------------------------------------------------------------

class CliSpecTest : public CliTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(CliSpecTest, ConvertsBothWaysAsTheCoreDoes) {
  const std::string spec = GetParam();
  const bool framed = absl::StrContains(spec, "@");
  const std::string quat = framed ? "quat@ros" : "quat";
  const std::vector<double> q = SampleQuaternions(60);
  // quat -> spec, and spec -> quat from the spec's own values (as the core writes them).
  ExpectMatchesCore(quat, spec, q);
  const std::vector<double> values = CoreConvert(quat, spec, q);
  ExpectMatchesCore(spec, quat, values);
  // And to a second, different representation, through a small batch size.
  ExpectMatchesCore(spec, framed ? "rpy:deg@ned" : "matrix:colmajor", values, {"--batch_size=7"});
}

std::vector<std::string> AllSpecs() {
  std::vector<std::string> specs = {
      "quat", "quat:wxyz", "quat:xyzw", "quat:passive", "quat:xyzw:passive", "ypr", "ypr:rad",
      "ypr:deg", "rpy", "rpy:deg", "rpy:deg:passive", "matrix", "matrix:rowmajor",
      "matrix:colmajor", "matrix:colmajor:passive", "axisangle", "axisangle:deg",
      "axisangle:passive", "rotvec", "rotvec:deg", "mrp", "mrp:passive",
      // Frames: every preset and explicit triads, right- and left-handed.
      "quat@ned", "quat:xyzw@unity", "rpy:deg@ros", "ypr:deg@ned", "matrix@ros_optical",
      "euler:YXZ:deg@unity", "quat@unreal", "quat@direct3d", "rotvec@ENU/FLU", "quat@NED/FRD",
      "euler:zyx:deg:passive@ned"};
  for (const char* seq :
       {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"}) {
    std::string lower = seq;
    for (char& c : lower) c = static_cast<char>(c - 'A' + 'a');
    for (const std::string& s : {std::string(seq), lower}) {
      specs.push_back("euler:" + s);
      specs.push_back("euler:" + s + ":deg");
    }
  }
  return specs;
}

std::string SpecTestName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name;
  for (char c : info.param) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  // Upper- and lowercase sequences must stay distinct names.
  return absl::StrCat(name, "_", info.index);
}

INSTANTIATE_TEST_SUITE_P(EverySpec, CliSpecTest, ::testing::ValuesIn(AllSpecs()), SpecTestName);

TEST_F(CliTest, OrthonormalizeAcceptsNearRotationsAsTheCoreDoes) {
  const std::vector<double> q = SampleQuaternions(20);
  std::vector<double> m = CoreConvert("quat", "matrix", q);
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> noise(-1e-3, 1e-3);
  for (double& v : m) v += noise(rng);
  ExpectMatchesCore("matrix:orthonormalize", "quat", m);
  ExpectMatchesCore("matrix:orthonormalize:colmajor", "rpy:deg", m);
}

TEST_F(CliTest, WorkedCaseNedToRos) {
  ProcessResult r = Convert("quat@ned", "ypr:deg@ros", "1,0,0,0\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "90,0,0\n");
}

TEST_F(CliTest, WritesSeventeenSignificantDigits) {
  ProcessResult r = Convert("ypr:deg", "quat", "90,0,0\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<double> want = CoreConvert("ypr:deg", "quat", {90, 0, 0});
  EXPECT_EQ(r.out, absl::StrCat(Fmt(want[0]), ",", Fmt(want[1]), ",", Fmt(want[2]), ",",
                                Fmt(want[3]), "\n"));
  EXPECT_THAT(r.out, HasSubstr("0.70710678118654"));
}

// ---------------------------------------------------------------------------------------
// Headers and the time column.
// ---------------------------------------------------------------------------------------

TEST_F(CliTest, HeaderInGivesTheOutputNamesOut) {
  ProcessResult r = Convert("quat", "rpy:deg", "w,x,y,z\n1,0,0,0\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "roll,pitch,yaw\n0,0,0\n");
  r = Convert("rpy", "matrix:colmajor", "roll, pitch, yaw\n0,0,0\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "r11,r21,r31,r12,r22,r32,r13,r23,r33\n1,0,0,0,1,0,0,0,1\n");
  r = Convert("quat", "quat:xyzw", "w,x,y,z\n1,0,0,0\n");
  EXPECT_EQ(r.out, "x,y,z,w\n0,0,0,1\n");
}

TEST_F(CliTest, NoHeaderInGivesNoHeaderOut) {
  ProcessResult r = Convert("quat", "ypr", "1,0,0,0\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "0,0,0\n");
}

TEST_F(CliTest, HashHeaderKeepsItsHashAndTheTimeName) {
  ProcessResult r = Convert("quat", "ypr", "#q_w,q_x,q_y,q_z\n1,0,0,0\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "#yaw,pitch,roll\n0,0,0\n");
  r = Convert("quat", "ypr", "#timestamp [ns], q_w, q_x, q_y, q_z\n5,1,0,0,0\n", {"--time_column"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "#timestamp [ns],yaw,pitch,roll\n5,0,0,0\n");
}

TEST_F(CliTest, HeaderFlagForcesEitherWay) {
  // --header=no: a non-numeric first line is a bad row, on line 1.
  ProcessResult r = Convert("quat", "ypr", "w,x,y,z\n1,0,0,0\n", {"--header=no"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("<stdin>:1: field 1 (w) 'w' is not a number"));
  EXPECT_EQ(r.out, "");
  // --header=yes: the first line is a header even if numeric.
  r = Convert("quat", "ypr", "1,2,3,4\n1,0,0,0\n", {"--header=yes"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "yaw,pitch,roll\n0,0,0\n");
  r = Convert("quat", "ypr", "", {"--header=maybe"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--header='maybe' is not one of auto, yes, no"));
}

TEST_F(CliTest, TimeColumnPassesThroughUntouched) {
  // A 19-digit nanosecond time (beyond a double's precision), seconds with decimals, text.
  const std::string in =
      "timestamp,q_w,q_x,q_y,q_z\n"
      "1403715524922000001,1,0,0,0\n"
      "1520530308.19000,0.5,0.5,0.5,0.5\n"
      "2026-12-13T16:00:00Z , 0,0,0,1\n";
  ProcessResult r = Convert("quat@ned", "rpy:deg@ros", in, {"--time_column"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> lines = absl::StrSplit(r.out, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 4u) << r.out;
  EXPECT_EQ(lines[0], "timestamp,roll,pitch,yaw");
  EXPECT_TRUE(absl::StartsWith(lines[1], "1403715524922000001,")) << lines[1];
  EXPECT_TRUE(absl::StartsWith(lines[2], "1520530308.19000,")) << lines[2];
  EXPECT_TRUE(absl::StartsWith(lines[3], "2026-12-13T16:00:00Z,")) << lines[3];
  const std::vector<double> want =
      CoreConvert("quat@ned", "rpy:deg@ros", {1, 0, 0, 0, 0.5, 0.5, 0.5, 0.5, 0, 0, 0, 1});
  const std::vector<std::vector<double>> got = ParseCsv(r.out.substr(r.out.find('\n') + 1), 1);
  ASSERT_EQ(got.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(got[i][j], want[i * 3 + j], kCoreTol * 180);
  }
}

TEST_F(CliTest, CrlfAndBlankLinesAreFineAndLinesStillCount) {
  ProcessResult r =
      Convert("quat", "ypr", "w,x,y,z\r\n1,0,0,0\r\n\r\n   \n0,0,0,0\r\n", {"--on_error=skip"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "yaw,pitch,roll\n0,0,0\n");
  EXPECT_THAT(r.err, HasSubstr("<stdin>:5: quaternion norm 0"));
}

// ---------------------------------------------------------------------------------------
// Bad rows: every case, with its line number, in both modes.
// ---------------------------------------------------------------------------------------

struct BadRowCase {
  std::string name;
  std::string from;
  std::string good;  // a good row of this spec
  std::string bad;   // the bad row
  std::string what;  // a part of the message
  bool time_column = false;
};

void PrintTo(const BadRowCase& c, std::ostream* os) {
  *os << c.name << " (" << c.from << ": '" << c.bad << "')";
}

class CliBadRowTest : public CliTest, public ::testing::WithParamInterface<BadRowCase> {};

// The first line of `err` that starts with `prefix`, or "" if none does.
std::string LineStarting(const std::string& err, absl::string_view prefix) {
  for (absl::string_view line : absl::StrSplit(err, '\n')) {
    if (absl::StartsWith(line, prefix)) return std::string(line);
  }
  return "";
}

// Input: good (line 1), blank (2), good (3), bad (4), good (5).
std::string BadRowInput(const BadRowCase& c) {
  return absl::StrCat(c.good, "\n\n", c.good, "\n", c.bad, "\n", c.good, "\n");
}

TEST_P(CliBadRowTest, FailWritesTheRowsBeforeAndStops) {
  const BadRowCase& c = GetParam();
  std::vector<std::string> flags;
  if (c.time_column) flags.push_back("--time_column");
  ProcessResult r = Convert(c.from, "quat", BadRowInput(c), flags);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(LineStarting(r.err, "<stdin>:4: "), HasSubstr(c.what)) << r.err;
  EXPECT_THAT(r.err, HasSubstr("stopped at the bad row on line 4 after writing 2 rows"));
  EXPECT_EQ(ParseCsv(r.out).size(), 2u) << r.out;
}

TEST_P(CliBadRowTest, SkipKeepsTheGoodRowsInOrder) {
  const BadRowCase& c = GetParam();
  std::vector<std::string> flags = {"--on_error=skip"};
  if (c.time_column) flags.push_back("--time_column");
  ProcessResult r = Convert(c.from, "quat", BadRowInput(c), flags);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(LineStarting(r.err, "<stdin>:4: "), HasSubstr(c.what)) << r.err;
  EXPECT_THAT(r.err, HasSubstr("skipped 1 bad row, wrote 3"));
  EXPECT_EQ(ParseCsv(r.out).size(), 3u) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    EveryCase, CliBadRowTest,
    ::testing::Values(
        BadRowCase{"TooFewFields", "quat", "1,0,0,0", "1,0,0",
                   "expected 4 fields (w, x, y, z), found 3"},
        BadRowCase{"TooManyFields", "quat", "1,0,0,0", "1,0,0,0,0",
                   "expected 4 fields (w, x, y, z), found 5"},
        BadRowCase{"EmptyField", "quat", "1,0,0,0", "1,,0,0", "field 2 (x) is empty"},
        BadRowCase{"NotANumber", "rpy", "0,0,0", "0,zero,0",
                   "field 2 (pitch) 'zero' is not a number"},
        BadRowCase{"NaN", "quat", "1,0,0,0", "nan,0,0,0", "value 0 (w) is nan"},
        BadRowCase{"Infinite", "ypr:deg", "0,0,0", "0,inf,0", "value 1 (pitch) is inf"},
        BadRowCase{"ZeroQuaternion", "quat:xyzw", "0,0,0,1", "0,0,0,0", "quaternion norm 0"},
        BadRowCase{"TinyQuaternion", "quat", "1,0,0,0", "1e-12,0,0,0", "below 1e-09"},
        BadRowCase{"MatrixNotOrthonormal", "matrix", "1,0,0,0,1,0,0,0,1", "1,0,0,0,1,0,0,0,2",
                   "matrix is not orthonormal"},
        BadRowCase{"MatrixReflection", "matrix", "1,0,0,0,1,0,0,0,1", "-1,0,0,0,1,0,0,0,1",
                   "reflection"},
        BadRowCase{"MatrixDegenerate", "matrix:orthonormalize", "1,0,0,0,1,0,0,0,1",
                   "0,0,0,0,0,0,0,0,0", "degenerate"},
        BadRowCase{"ZeroAxis", "axisangle", "1,0,0,0", "0,0,0,1", "zero axis"},
        BadRowCase{"EmptyTime", "quat", "7,1,0,0,0", ",1,0,0,0", "field 1 (time) is empty", true},
        BadRowCase{"TimeOnly", "quat", "7,1,0,0,0", "7",
                   "expected 5 fields (time, w, x, y, z), found 1", true}),
    [](const ::testing::TestParamInfo<BadRowCase>& p) { return p.param.name; });

TEST_F(CliTest, SkipReportsEveryBadRowAcrossBatchesInOrder) {
  // 30 rows in batches of 4: bad ones on lines 2, 9, 10, 17 (client- and server-found).
  std::string in;
  std::vector<int> bad_lines = {2, 9, 10, 17};
  for (int line = 1; line <= 30; ++line) {
    if (line == 2 || line == 17) {
      in += "0,0,0,0\n";
    } else if (line == 9) {
      in += "1,2\n";
    } else if (line == 10) {
      in += "1,x,0,0\n";
    } else {
      in += absl::StrCat(line, ",0,0,", line, "\n");  // yaw turns with the line number
    }
  }
  ProcessResult r = Convert("quat", "ypr", in, {"--on_error=skip", "--batch_size=4"});
  EXPECT_EQ(r.exit_code, 1);
  size_t pos = 0;
  for (int line : bad_lines) {
    const size_t at = r.err.find(absl::StrCat("<stdin>:", line, ": "), pos);
    ASSERT_NE(at, std::string::npos) << "line " << line << " in\n" << r.err;
    pos = at;
  }
  EXPECT_THAT(r.err, HasSubstr("skipped 4 bad rows, wrote 26"));
  // The good rows in order: yaw = 2·atan(line) grows with the line.
  const std::vector<std::vector<double>> rows = ParseCsv(r.out);
  ASSERT_EQ(rows.size(), 26u);
  std::vector<double> want_in;
  for (int line = 1; line <= 30; ++line) {
    if (line == 2 || line == 9 || line == 10 || line == 17) continue;
    want_in.insert(want_in.end(), {double(line), 0, 0, double(line)});
  }
  const std::vector<double> want = CoreConvert("quat", "ypr", want_in);
  for (size_t i = 0; i < rows.size(); ++i) EXPECT_NEAR(rows[i][0], want[i * 3], kCoreTol);
}

TEST_F(CliTest, FailStopsAtTheFirstBadRowInALaterBatch) {
  std::string in;
  for (int line = 1; line <= 50; ++line) in += (line == 23 ? "0,0,0,0\n" : "1,0,0,0\n");
  ProcessResult r = Convert("quat", "ypr", in, {"--batch_size=5"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("<stdin>:23: quaternion norm 0"));
  EXPECT_EQ(ParseCsv(r.out).size(), 22u);
}

TEST_F(CliTest, GimbalLockIsNotedNotHidden) {
  ProcessResult r = Convert("ypr:deg", "ypr:deg", "10,90,5\n0,0,0\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("1 row was gimbal-locked"));
  EXPECT_THAT(r.err, HasSubstr("line 1"));
}

// ---------------------------------------------------------------------------------------
// Specs, flags, files, and the other subcommands.
// ---------------------------------------------------------------------------------------

TEST_F(CliTest, BadSpecExitsWithTheServersMessage) {
  ProcessResult r = Convert("quat:deg", "rpy", "1,0,0,0\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(r.err, HasSubstr("option 'deg' does not apply to quat"));
  EXPECT_EQ(r.out, "");
  r = Convert("euler:ZYQ", "quat", "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("'Q'"));
  r = Convert("quat@ned", "rpy", "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("frame"));
}

TEST_F(CliTest, MissingSpecsAndBadFlagsAreUsageErrors) {
  ProcessResult r = Cli({"convert", "--from=quat"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--from and --to are required"));
  r = Cli({"convert", "--from=quat", "--to=rpy", "--on_error=ignore"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--on_error='ignore' is not one of fail, skip"));
  r = Cli({"convert", "--from=quat", "--to=rpy", "--batch_size=0"});
  EXPECT_EQ(r.exit_code, 2);
  r = Cli({"health", "--from=quat"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("flag --from does not apply here"));
  r = Cli({"describe", "extra"});
  EXPECT_EQ(r.exit_code, 2);
  r = Cli({"frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown subcommand 'frobnicate'"));
}

TEST_F(CliTest, InputAndOutputFiles) {
  const std::string dir = ::testing::TempDir();
  const std::string in_path = dir + "/cli_in.csv", out_path = dir + "/cli_out.csv";
  {
    std::ofstream f(in_path);
    f << "w,x,y,z\n1,0,0,0\n0,0,0,0\n";
  }
  ProcessResult r = Cli({"convert", "--from=quat@ned", "--to=ypr:deg@ros", "--input=" + in_path,
                         "--output=" + out_path, "--on_error=skip"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr(in_path + ":3: quaternion norm 0"));
  std::ifstream f(out_path);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "yaw,pitch,roll\n90,0,0\n");
  r = Cli({"convert", "--from=quat", "--to=rpy", "--input=" + dir + "/does_not_exist.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("cannot open --input="));
}

TEST_F(CliTest, LongInputStreamsInManyBatches) {
  const std::vector<double> q = SampleQuaternions(5000);
  ProcessResult r = Convert("quat", "rotvec:deg", ToCsv(q, 4), {"--batch_size=333"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<double> want = CoreConvert("quat", "rotvec:deg", q);
  const std::vector<std::vector<double>> got = ParseCsv(r.out);
  ASSERT_EQ(got.size() * 3, want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    for (int j = 0; j < 3; ++j) ASSERT_NEAR(got[i][j], want[i * 3 + j], kCoreTol * 180);
  }
}

TEST_F(CliTest, BatchLargerThanTheServerAllowsFailsClearly) {
  server_.reset();
  absl::StatusOr<std::unique_ptr<Orientd>> small = Orientd::Start({"--max_batch=10"});
  ASSERT_TRUE(small.ok()) << small.status();
  server_ = *std::move(small);
  std::string in;
  for (int i = 0; i < 30; ++i) in += "1,0,0,0\n";
  ProcessResult r = Convert("quat", "rpy", in, {"--batch_size=20"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(r.err, HasSubstr("rows from line 1 on were not converted"));
  r = Convert("quat", "rpy", in, {"--batch_size=10"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ParseCsv(r.out).size(), 30u);
}

TEST_F(CliTest, UnreachableServerFails) {
  server_.reset();  // nothing listens there any more
  ProcessResult r = RunProcess({kOrientCliPath, "convert", "--server=127.0.0.1:1", "--from=quat",
                                "--to=rpy", "--stream_timeout=10s"},
                               "1,0,0,0\n");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("UNAVAILABLE"));
  r = RunProcess({kOrientCliPath, "health", "--server=127.0.0.1:1", "--timeout=5s"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("UNAVAILABLE"));
}

TEST_F(CliTest, Describe) {
  ProcessResult r = Cli({"describe"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* part :
       {"orientd ", "Representations", "quat ", "w x y z", "xyzw", "euler", "ZYX", "R = Rz(a1)",
        "@ned", "world NED  body FRD", "@unity", "Limits: at most", "at most 4096 streams",
        "idle streams ended after 10m", "detect: at most 1000000 samples of each kind",
        "gimbal lock within"}) {
    EXPECT_THAT(r.out, HasSubstr(part));
  }
  r = Cli({"describe", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"representations\""));
  EXPECT_THAT(r.out, HasSubstr("\"max_batch_samples\""));
}

TEST_F(CliTest, Health) {
  ProcessResult r = Cli({"health"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "SERVING\n");
  r = Cli({"health", "--service=orient.v1.OrientService"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "SERVING\n");
  r = Cli({"health", "--service=no.such.Service"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("NOT_FOUND"));
}

TEST_F(CliTest, HelpForEverySubcommand) {
  for (const char* sub : {"convert", "describe", "health"}) {
    ProcessResult r = RunProcess({kOrientCliPath, sub, "--help"});
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_THAT(r.out, HasSubstr(absl::StrCat("Usage: orient ", sub)));
    EXPECT_THAT(r.out, HasSubstr("Examples:"));
    EXPECT_THAT(r.out, HasSubstr("--server="));
  }
  ProcessResult r = RunProcess({kOrientCliPath, "convert", "--help"});
  for (const char* flag : {"--from=", "--to=", "--time_column=", "--on_error=fail", "--header=auto",
                           "--batch_size=1024"}) {
    EXPECT_THAT(r.out, HasSubstr(flag));
  }
  r = RunProcess({kOrientCliPath, "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("Subcommands:"));
  r = RunProcess({kOrientCliPath});
  EXPECT_EQ(r.exit_code, 2);
}

// ---------------------------------------------------------------------------------------
// The sensor-log sample, on a short input.
// ---------------------------------------------------------------------------------------

TEST_F(CliTest, SensorLogSampleOnTheFirstSamples) {
  const std::string out_path = ::testing::TempDir() + "/sensor_log_ros.csv";
  ProcessResult r = RunProcess({kSensorLogPath, "--server=" + server_->address(), "--limit=300",
                                "--batch_size=64", "--output=" + out_path});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_THAT(r.out, HasSubstr("px4_x21_attitude.csv: 300 samples"));
  EXPECT_THAT(r.out, HasSubstr("0 rejected, 0 gimbal-locked"));
  // The textbook relation ned -> ros, from the server's two answers.
  const size_t at = r.out.find("max deviation ");
  ASSERT_NE(at, std::string::npos) << r.out;
  std::vector<std::string> devs =
      absl::StrSplit(r.out.substr(at + 14, r.out.find(" deg", at) - at - 14), ", ");
  ASSERT_EQ(devs.size(), 3u) << r.out;
  for (const std::string& d : devs) {
    double v;
    ASSERT_TRUE(absl::SimpleAtod(d, &v)) << d;
    EXPECT_LT(v, 1e-9) << r.out;
  }
  // Its CSV agrees with the CLI on the same samples.
  std::ifstream f(out_path);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(absl::StartsWith(text, "time_ns,roll,pitch,yaw\n")) << text.substr(0, 80);
  EXPECT_EQ(ParseCsv(text.substr(text.find('\n') + 1)).size(), 300u);
}

TEST_F(CliTest, SensorLogThroughTheCliMatchesTheCore) {
  // The same log through the CLI: time and quaternion columns of the first 200 rows.
  std::ifstream f(std::string(kExampleDataDir) + "/px4_x21_attitude.csv");
  std::string line, in = "timestamp_us,q_w,q_x,q_y,q_z\n";
  std::vector<double> q;
  std::getline(f, line);
  for (int i = 0; i < 200 && std::getline(f, line); ++i) {
    std::vector<std::string> v = absl::StrSplit(line, ',');
    ASSERT_EQ(v.size(), 8u);
    in += absl::StrCat(v[0], ",", v[4], ",", v[5], ",", v[6], ",", v[7], "\n");
    for (int j = 4; j < 8; ++j) {
      double x;
      ASSERT_TRUE(absl::SimpleAtod(v[j], &x));
      q.push_back(x);
    }
  }
  ProcessResult r = Convert("quat@ned", "rpy:deg@ros", in, {"--time_column"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(absl::StartsWith(r.out, "timestamp_us,roll,pitch,yaw\n112574307,"));
  const std::vector<double> want = CoreConvert("quat@ned", "rpy:deg@ros", q);
  const std::vector<std::vector<double>> got = ParseCsv(r.out.substr(r.out.find('\n') + 1), 1);
  ASSERT_EQ(got.size(), 200u);
  for (size_t i = 0; i < got.size(); ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(got[i][j], want[i * 3 + j], kCoreTol * 180);
  }
}

TEST_F(CliTest, TimeUnitRoundTripsTheTimeColumn) {
  // Without resampling the time text comes back as it went; the timestamps sent are exact.
  const std::string in = "t,q_w,q_x,q_y,q_z\n1520530308.19,1,0,0,0\n1520530308.190000001,1,0,0,0\n";
  ProcessResult r = Convert("quat", "ypr", in, {"--time_column", "--time_unit=s"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,yaw,pitch,roll\n1520530308.19,0,0,0\n1520530308.190000001,0,0,0\n");
  EXPECT_THAT(r.err, HasSubstr("summary: samples_in=2 samples_out=2 errors=0"));
  // Resampled rows carry their grid times in the same unit: ms in, ms out.
  r = Convert("quat", "ypr", "0.5,1,0,0,0\n31.25,1,0,0,0\n",
              {"--time_column", "--time_unit=ms", "--resample_hz=100"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "10,0,0,0\n20,0,0,0\n30,0,0,0\n");
  // A time finer than 1 ns, or not a number, is a bad row naming the unit.
  r = Convert("quat", "ypr", "1.0000000001,1,0,0,0\n", {"--time_column", "--time_unit=s"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("<stdin>:1: field 1 (time): time '1.0000000001' is finer than "
                               "1 ns (--time_unit=s)"));
  r = Convert("quat", "ypr", "1.5,1,0,0,0\n", {"--time_column", "--max_gap=1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("is not an integer number of nanoseconds"));
}

TEST_F(CliTest, ResamplesOntoTheGridWithContinuousYaw) {
  // Yaw turning at 100°/s from 170°, rows at irregular times (ns), out at 20 Hz: every grid row
  // is the analytic yaw, unwrapped through ±180°.
  std::string in = "time,yaw,pitch,roll\n";
  std::vector<int64_t> times;
  for (int64_t t = 3'000'000; t < 1'000'000'000; t += 7'000'000 + (t % 3) * 1'000'000) {
    times.push_back(t);
    absl::StrAppend(&in, t, ",", 170 + 100 * static_cast<double>(t) * 1e-9, ",0,0\n");
  }
  ProcessResult r =
      Convert("ypr:deg", "ypr:deg", in, {"--time_column", "--resample_hz=20", "--continuous"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> lines = absl::StrSplit(r.out, '\n', absl::SkipEmpty());
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "time,yaw,pitch,roll");
  ASSERT_EQ(lines.size(), 1u + (times.back() / 50'000'000));  // 50, 100, … ms
  for (size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> f = absl::StrSplit(lines[i], ',');
    ASSERT_EQ(f.size(), 4u);
    EXPECT_EQ(f[0], absl::StrCat(static_cast<int64_t>(i) * 50'000'000));
    double yaw;
    ASSERT_TRUE(absl::SimpleAtod(f[1], &yaw));
    EXPECT_NEAR(yaw, 170 + 100 * 0.05 * static_cast<double>(i), 1e-9) << lines[i];
  }
  EXPECT_THAT(r.err, HasSubstr(absl::StrCat("summary: samples_in=", times.size(),
                                            " samples_out=", lines.size() - 1, " errors=0")));
}

TEST_F(CliTest, GapsAndOutOfOrderTimesAreReported) {
  const std::string in = "0,1,0,0,0\n10,1,0,0,0\n5,1,0,0,0\n500,1,0,0,0\n";
  ProcessResult r = Convert(
      "quat", "quat", in, {"--time_column", "--time_unit=ms", "--max_gap=0.1", "--on_error=skip"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "0,1,0,0,0\n10,1,0,0,0\n500,1,0,0,0\n");
  EXPECT_THAT(r.err, HasSubstr("<stdin>:3: timestamp is 5000000 ns before the previous"));
  EXPECT_THAT(r.err, HasSubstr("note: gap of 0.49 s from time 10 to 500"));
  EXPECT_THAT(r.err, HasSubstr("summary: samples_in=4 samples_out=4 errors=1 "
                               "(timestamp_out_of_order=1) gimbal_locked=0 gaps=1"));
}

TEST_F(CliTest, StreamFlagsNeedATimeColumn) {
  // Any value given, even one the server would refuse: the layout rule comes first.
  for (const char* flag : {"--resample_hz=10", "--resample_hz=-1", "--max_gap=0.5", "--max_gap=-1",
                           "--time_unit=ms"}) {
    ProcessResult r = Convert("quat", "quat", "1,0,0,0\n", {flag});
    EXPECT_EQ(r.exit_code, 2) << flag;
    EXPECT_THAT(r.err, HasSubstr("--resample_hz, --max_gap and --time_unit need --time_column"))
        << flag;
  }
  ProcessResult r = Convert("quat", "quat", "1,0,0,0\n", {"--time_column", "--time_unit=min"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--time_unit='min' is not one of s, ms, us, ns"));
}

TEST_F(CliTest, StreamOptionRangesAreTheServersToJudge) {
  // The CLI sends the values as given; the server's INVALID_ARGUMENT names the field and the
  // value (its wording is the server's, tested there).
  const std::vector<std::vector<std::string>> cases = {
      {"--resample_hz=-1", "resample_hz", "-1"},
      {"--resample_hz=nan", "resample_hz", "nan"},
      {"--resample_hz=2e9", "resample_hz", "2e+09"},
      {"--max_gap=-0.5", "max_gap_ns", "-500000000"},  // seconds sent as ns
  };
  for (const std::vector<std::string>& c : cases) {
    ProcessResult r = Convert("quat", "quat", "0,1,0,0,0\n", {"--time_column", c[0]});
    EXPECT_EQ(r.exit_code, 2) << c[0] << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr("orient convert: INVALID_ARGUMENT: ")) << c[0];
    EXPECT_THAT(r.err, HasSubstr("options")) << c[0];
    EXPECT_THAT(r.err, HasSubstr(c[1])) << c[0];
    EXPECT_THAT(r.err, HasSubstr(c[2])) << c[0];
    EXPECT_EQ(r.out, "") << c[0];
  }
  // The limits themselves are fine.
  ProcessResult r = Convert("quat", "quat", "0,1,0,0,0\n",
                            {"--time_column", "--resample_hz=1e9", "--max_gap=9e9"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "0,1,0,0,0\n");
}

TEST_F(CliTest, MaxGapWithoutAnInt64NanosecondValueIsAUsageError) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--max_gap=nan", "--max_gap: nan is not a number of seconds"},
      {"--max_gap=1e10", "--max_gap: 1e+10 s is outside the int64 nanosecond range"},
      {"--max_gap=-inf", "--max_gap: -inf s is outside the int64 nanosecond range"},
      // It would round to 0 ns, which means no limit at all.
      {"--max_gap=1e-10", "--max_gap: 1e-10 s is less than 1 ns (0 means no limit)"},
  };
  for (const auto& [flag, message] : cases) {
    ProcessResult r = Convert("quat", "quat", "0,1,0,0,0\n", {"--time_column", flag});
    EXPECT_EQ(r.exit_code, 2) << flag << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr("orient convert: " + message)) << flag;
    EXPECT_EQ(r.out, "") << flag;
  }
}

TEST_F(CliTest, ManyGapsAreNotedTenAtATimeAndCounted) {
  // 15 rows 10 ms apart in one batch, gaps over 5 ms: 14 gaps in one response.
  std::string in;
  for (int i = 0; i < 15; ++i) absl::StrAppend(&in, i * 10, ",1,0,0,0\n");
  ProcessResult r =
      Convert("quat", "quat", in, {"--time_column", "--time_unit=ms", "--max_gap=0.005"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int noted = 0;
  for (absl::string_view line : absl::StrSplit(r.err, '\n')) {
    if (absl::StartsWith(line, "orient convert: note: gap of 0.01 s from time ")) ++noted;
  }
  EXPECT_EQ(noted, 10) << r.err;
  EXPECT_THAT(r.err, HasSubstr("note: gap of 0.01 s from time 0 to 10\n"));
  EXPECT_THAT(r.err, HasSubstr("note: 4 more gaps\n"));
  EXPECT_THAT(r.err, HasSubstr(" gaps=14 "));
}

TEST_F(CliTest, ResamplingStoppedAtABadRowWritesTheGridRowsBeforeIt) {
  // Rows every 10 ms, yaw = t/10 ms in degrees; the row at 500 ms (line 51) is bad. At 20 Hz
  // the grid rows 0 to 450 ms precede it; 500 ms would need the row after it.
  std::string in;
  for (int i = 0; i < 100; ++i) {
    absl::StrAppend(&in, i * 10, ",", i == 50 ? std::string("nan") : absl::StrCat(i), ",0,0\n");
  }
  ProcessResult r =
      Convert("ypr:deg", "ypr:deg", in,
              {"--time_column", "--time_unit=ms", "--resample_hz=20", "--batch_size=7"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("<stdin>:51: value 0 (yaw) is nan"));
  EXPECT_THAT(r.err, HasSubstr("stopped at the bad row on line 51 after writing 10 rows"));
  std::vector<std::string> lines = absl::StrSplit(r.out, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 10u) << r.out;
  for (size_t i = 0; i < lines.size(); ++i) {
    EXPECT_TRUE(absl::StartsWith(lines[i], absl::StrCat(i * 50, ","))) << lines[i];
  }
}

TEST_F(CliTest, GimbalNotesListTheFirstTenLines) {
  std::string in;
  for (int i = 0; i < 12; ++i) in += "10,90,5\n";
  ProcessResult r = Convert("ypr:deg", "ypr:deg", in);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("note: 12 rows were gimbal-locked (third angle set to 0, the "
                               "rotation kept in the first): lines 1, 2, 3, 4, 5, 6, 7, 8, 9, "
                               "10, …\n"));
  r = Convert("ypr:deg", "ypr:deg", "10,90,5\n0,0,0\n1,-90,0\n", {"--continuous"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("note: 2 rows were gimbal-locked (third angle held, the rotation "
                               "kept in the first): lines 1, 3\n"));
}

TEST_F(CliTest, OutputThatCannotBeWrittenFails) {
  ProcessResult r =
      Cli({"convert", "--from=quat", "--to=quat", "--output=/dev/full"}, "1,0,0,0\n2,0,0,0\n");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("orient convert: writing the output failed after 2 rows"));
}

}  // namespace
}  // namespace orient::client_testing

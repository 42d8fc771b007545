// Detect on real flights: the PX4 and EuRoC logs, their orientations written again here (with
// Eigen, the independent oracle) in every convention the spec grammar names, in other worlds
// and other bodies; Detect must name the true reading first, confidently, with the right up
// axis, and must never be confident on a wrong one where the data cannot decide (no attitude
// change, a few samples, an IMU of another body, wrong units, a saturated accelerometer).
// The score's accuracy is checked on a synthetic log whose noise is known.
//
// Every case prints one line `DETECT | log | frame | case | mode | verdict | best (score) |
// runner-up (score)`, so a run is also the report of how the method fares.
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/detect.h"
#include "tests/core/detect_testing.h"

namespace orient {
namespace {

using ::Eigen::AngleAxisd;
using ::Eigen::Matrix3d;
using ::Eigen::Quaterniond;
using ::Eigen::Vector3d;
using ::orient::detect_testing::BestSpellings;
using ::orient::detect_testing::Log;
using ::orient::detect_testing::RunDetect;
using ::testing::Contains;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

// A log as truth: body-to-world rotations with their times, the IMU in the same body.
struct Motion {
  std::string name;
  std::vector<Matrix3d> r;  // body → world
  std::vector<int64_t> t_ns;
  std::vector<Vector3d> accel, gyro;  // specific force m/s², rate rad/s, body axes
  std::vector<int64_t> imu_ns;
  std::string up;  // the world's up axis, "+z"
  // Every how many IMU samples the conventions suite keeps, to hold its run time (each log is
  // detected ~190 times there); the other tests use every sample.
  int imu_step = 1;
};

// The numeric rows of a CSV file; a header line (one not starting with a digit) is skipped.
std::vector<std::vector<double>> ReadCsv(const std::string& path) {
  std::ifstream file(path);
  EXPECT_TRUE(file.good()) << path;
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(file, line)) {
    if (line.empty() || !(std::isdigit(static_cast<unsigned char>(line[0])) || line[0] == '-')) {
      continue;
    }
    std::vector<double> row;
    std::stringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

Matrix3d FromWxyz(double w, double x, double y, double z) {
  return Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

// EuRoC V1_02: Vicon ground truth q_RS (IMU → world, w x y z, world z up), times in ns; the
// IMU file's gyroscope (columns 1–3) and accelerometer (4–6) in the same body.
const Motion& Euroc() {
  static const Motion* m = [] {
    auto* out = new Motion;
    out->name = "euroc";
    out->up = "+z";
    out->imu_step = 3;  // 67 of its 200 Hz
    const std::string dir = ORIENT_SOURCE_DIR;
    for (const auto& row : ReadCsv(dir + "/client/examples/data/euroc_v102_gt.csv")) {
      out->t_ns.push_back(static_cast<int64_t>(row[0]));
      out->r.push_back(FromWxyz(row[4], row[5], row[6], row[7]));
    }
    for (const auto& row : ReadCsv(dir + "/tests/data/euroc_v102_imu.csv")) {
      out->imu_ns.push_back(static_cast<int64_t>(row[0]));
      out->gyro.emplace_back(row[1], row[2], row[3]);
      out->accel.emplace_back(row[4], row[5], row[6]);
    }
    return out;
  }();
  return *m;
}

// PX4 vehicle_attitude (FRD body → NED world, w x y z, times in µs) and sensor_combined
// (gyroscope columns 1–3, accelerometer 4–6, FRD; its accel_timestamp_relative is 0 here).
const Motion& Px4() {
  static const Motion* m = [] {
    auto* out = new Motion;
    out->name = "px4";
    out->up = "-z";
    out->imu_step = 3;  // ~83 of its ~250 Hz
    const std::string dir = ORIENT_SOURCE_DIR;
    for (const auto& row : ReadCsv(dir + "/client/examples/data/px4_x21_attitude.csv")) {
      out->t_ns.push_back(static_cast<int64_t>(row[0]) * 1000);
      out->r.push_back(FromWxyz(row[4], row[5], row[6], row[7]));
    }
    for (const auto& row : ReadCsv(dir + "/client/examples/data/px4_x21_sensor_combined.csv")) {
      out->imu_ns.push_back(static_cast<int64_t>(row[0] + row[7]) * 1000);
      out->gyro.emplace_back(row[1], row[2], row[3]);
      out->accel.emplace_back(row[4], row[5], row[6]);
    }
    return out;
  }();
  return *m;
}

// The same motion in another world: R' = C·R (the IMU is unchanged).
Motion InWorld(const Motion& m, const Matrix3d& c, const std::string& up) {
  Motion out = m;
  for (Matrix3d& r : out.r) r = c * r;
  out.up = up;
  return out;
}

// The same motion with another body: R' = R·B, and the IMU's vectors in the new axes, Bᵀ·v.
Motion InBody(const Motion& m, const Matrix3d& b) {
  Motion out = m;
  for (Matrix3d& r : out.r) r = r * b;
  for (Vector3d& v : out.accel) v = b.transpose() * v;
  for (Vector3d& v : out.gyro) v = b.transpose() * v;
  return out;
}

// The frames each log is tried in: as recorded, another world, another body.
Motion Framed(const std::string& log, const std::string& frame) {
  const Motion& m = log == "euroc" ? Euroc() : Px4();
  if (frame == "world") {
    if (log == "euroc") {
      return InWorld(m, AngleAxisd(kPi, Vector3d::UnitX()).toRotationMatrix(), "-z");  // z down
    }
    Matrix3d ned_to_enu;
    ned_to_enu << 0, 1, 0, 1, 0, 0, 0, 0, -1;
    return InWorld(m, ned_to_enu, "+z");
  }
  if (frame == "body") {
    if (log == "px4") return InBody(m, Vector3d(1, -1, -1).asDiagonal().toDenseMatrix());  // FLU
    return InBody(m, AngleAxisd(0.9, Vector3d(1, -2, 3).normalized()).toRotationMatrix());
  }
  return m;
}

Matrix3d AxisRotation(int axis, double angle) {
  return AngleAxisd(angle, Vector3d::Unit(axis)).toRotationMatrix();
}

// One way of writing an orientation: the spec, its representation, and the writer.
struct Writing {
  std::string spec;    // what the values are in
  std::string expect;  // the reading Detect must name (spec, unless it is another's spelling)
  Representation repr;
  int width;
  std::function<void(const Matrix3d&, double*)> write;
};

void WriteQuat(const Quaterniond& q, bool xyzw, double* out) {
  const double v[4] = {q.w(), q.x(), q.y(), q.z()};
  for (int k = 0; k < 4; ++k) out[k] = xyzw ? v[(k + 1) % 4] : v[k];
}

// The JPL quaternion of the world → body rotation C = Rᵀ: C(q) = (2q₄² − 1)I − 2q₄[q×] + 2qqᵀ
// (Trawny & Roumeliotis 2005), solved here from C and written x y z w as JPL does.
void WriteJpl(const Matrix3d& r, double* out) {
  const Matrix3d c = r.transpose();
  const Quaterniond h(c);  // Hamilton: R_H(h) = C, and C_JPL(q) = R_H(q)ᵀ, so q = h*
  const Quaterniond q = h.conjugate();
  const Vector3d v(q.x(), q.y(), q.z());
  Matrix3d cross;
  cross << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  const Matrix3d back =
      (2 * q.w() * q.w() - 1) * Matrix3d::Identity() - 2 * q.w() * cross + 2 * v * v.transpose();
  EXPECT_LT((back - c).cwiseAbs().maxCoeff(), 1e-12) << "the JPL formula does not give C back";
  out[0] = q.x();
  out[1] = q.y();
  out[2] = q.z();
  out[3] = q.w();
}

// Euler angles of R in the sequence `seq` (3 letters; uppercase intrinsic), by Eigen's
// eulerAngles, re-composed and checked: intrinsic ABC is R = R_A(a1)·R_B(a2)·R_C(a3);
// extrinsic abc is R = R_c(a3)·R_b(a2)·R_a(a1), the intrinsic CBA of the reversed angles.
Vector3d EulerOf(const Matrix3d& r, const std::string& seq) {
  const bool intrinsic = std::isupper(static_cast<unsigned char>(seq[0]));
  int ax[3];
  for (int k = 0; k < 3; ++k) ax[k] = std::tolower(static_cast<unsigned char>(seq[k])) - 'x';
  Vector3d a;
  if (intrinsic) {
    a = r.eulerAngles(ax[0], ax[1], ax[2]);
  } else {
    const Vector3d e = r.eulerAngles(ax[2], ax[1], ax[0]);
    a = Vector3d(e[2], e[1], e[0]);
  }
  const Matrix3d back = intrinsic ? Matrix3d(AxisRotation(ax[0], a[0]) * AxisRotation(ax[1], a[1]) *
                                             AxisRotation(ax[2], a[2]))
                                  : Matrix3d(AxisRotation(ax[2], a[2]) * AxisRotation(ax[1], a[1]) *
                                             AxisRotation(ax[0], a[0]));
  EXPECT_LT((back - r).cwiseAbs().maxCoeff(), 1e-9) << seq << ": angles do not re-compose";
  return a;
}

// The 12 sequences: Tait–Bryan (three axes) and proper (first = last), neighbours distinct.
std::vector<std::string> Sequences(bool intrinsic) {
  std::vector<std::string> out;
  for (char a : {'x', 'y', 'z'}) {
    for (char b : {'x', 'y', 'z'}) {
      for (char c : {'x', 'y', 'z'}) {
        if (a == b || b == c) continue;
        std::string s = {a, b, c};
        if (intrinsic) std::transform(s.begin(), s.end(), s.begin(), ::toupper);
        out.push_back(s);
      }
    }
  }
  return out;
}

std::vector<Writing> QuatAndMatrixWritings() {
  std::vector<Writing> w;
  for (bool xyzw : {false, true}) {
    for (bool passive : {false, true}) {
      std::string spec = std::string("quat") + (xyzw ? ":xyzw" : "") + (passive ? ":passive" : "");
      w.push_back({spec, spec, Representation::kQuaternion, 4,
                   [xyzw, passive](const Matrix3d& r, double* out) {
                     const Quaterniond q(r);
                     WriteQuat(passive ? q.conjugate() : q, xyzw, out);
                   }});
    }
  }
  w.push_back({"jpl", "quat:xyzw", Representation::kQuaternion, 4, WriteJpl});
  // q and −q are one rotation; logs flip between them (a filter's output, a sign convention
  // of w ≥ 0 near w = 0). Flipped here at pseudo-random samples, a function of R alone.
  w.push_back({"quat, random signs", "quat", Representation::kQuaternion, 4,
               [](const Matrix3d& r, double* out) {
                 const Quaterniond q(r);
                 const double s = std::sin(1e4 * (r(0, 1) + r(2, 0))) < 0 ? -1.0 : 1.0;
                 WriteQuat(Quaterniond(s * q.coeffs()), false, out);
               }});
  for (bool col : {false, true}) {
    const std::string spec = col ? "matrix:colmajor" : "matrix";
    w.push_back({spec, spec, Representation::kMatrix, 9, [col](const Matrix3d& r, double* out) {
                   for (int i = 0; i < 3; ++i) {
                     for (int j = 0; j < 3; ++j) out[3 * i + j] = col ? r(j, i) : r(i, j);
                   }
                 }});
  }
  return w;
}

std::vector<Writing> EulerWritings() {
  std::vector<Writing> w;
  for (bool intrinsic : {true, false}) {
    for (const std::string& seq : Sequences(intrinsic)) {
      for (bool deg : {false, true}) {
        const std::string spec = "euler:" + seq + (deg ? ":deg" : "");
        w.push_back(
            {spec, spec, Representation::kEuler, 3, [seq, deg](const Matrix3d& r, double* out) {
               const Vector3d a = EulerOf(r, seq) * (deg ? kDeg : 1.0);
               for (int k = 0; k < 3; ++k) out[k] = a[k];
             }});
      }
    }
  }
  w.push_back({"ypr:deg", "ypr:deg", Representation::kYpr, 3, [](const Matrix3d& r, double* out) {
                 const Vector3d a = EulerOf(r, "ZYX") * kDeg;
                 for (int k = 0; k < 3; ++k) out[k] = a[k];
               }});
  w.push_back({"rpy", "rpy", Representation::kRpy, 3, [](const Matrix3d& r, double* out) {
                 const Vector3d a = EulerOf(r, "ZYX");
                 for (int k = 0; k < 3; ++k) out[k] = a[2 - k];
               }});
  return w;
}

std::vector<Writing> VectorWritings() {
  std::vector<Writing> w;
  for (bool deg : {false, true}) {
    const std::string unit = deg ? ":deg" : "";
    w.push_back({"rotvec" + unit, "rotvec" + unit, Representation::kRotationVector, 3,
                 [deg](const Matrix3d& r, double* out) {
                   const AngleAxisd aa(r);
                   const Vector3d v = aa.axis() * aa.angle() * (deg ? kDeg : 1.0);
                   for (int k = 0; k < 3; ++k) out[k] = v[k];
                 }});
    w.push_back({"axisangle" + unit, "axisangle" + unit, Representation::kAxisAngle, 4,
                 [deg](const Matrix3d& r, double* out) {
                   const AngleAxisd aa(r);
                   for (int k = 0; k < 3; ++k) out[k] = aa.axis()[k];
                   out[3] = aa.angle() * (deg ? kDeg : 1.0);
                 }});
  }
  w.push_back({"rotvec:passive", "rotvec:passive", Representation::kRotationVector, 3,
               [](const Matrix3d& r, double* out) {
                 const AngleAxisd aa(Matrix3d(r.transpose()));
                 for (int k = 0; k < 3; ++k) out[k] = aa.axis()[k] * aa.angle();
               }});
  w.push_back({"mrp", "mrp", Representation::kMrp, 3, [](const Matrix3d& r, double* out) {
                 const AngleAxisd aa(r);  // angle in [0, π]: |p| ≤ 1
                 const Vector3d p = aa.axis() * std::tan(aa.angle() / 4);
                 for (int k = 0; k < 3; ++k) out[k] = p[k];
               }});
  return w;
}

std::vector<Writing> AllWritings() {
  std::vector<Writing> w = QuatAndMatrixWritings();
  for (auto* more : {&EulerWritings, &VectorWritings}) {
    for (Writing& x : more()) w.push_back(std::move(x));
  }
  return w;
}

// The readings the grammar can express with a representation (the count Detect must try).
int ReadingsOf(Representation r) {
  switch (r) {
    case Representation::kQuaternion:
      return 4;  // wxyz/xyzw × active/passive
    case Representation::kEuler:
      return 96;  // 24 sequences × rad/deg × active/passive
    case Representation::kMatrix:
    case Representation::kYpr:
    case Representation::kRpy:
    case Representation::kAxisAngle:
    case Representation::kRotationVector:
      return 4;  // two orders or two units, × active/passive
    case Representation::kMrp:
      return 2;
  }
  return 0;
}

int ReadingsWithWidth(int width) {
  int n = 0;
  for (Representation r :
       {Representation::kQuaternion, Representation::kEuler, Representation::kYpr,
        Representation::kRpy, Representation::kMatrix, Representation::kAxisAngle,
        Representation::kRotationVector, Representation::kMrp}) {
    const int w = r == Representation::kQuaternion || r == Representation::kAxisAngle ? 4
                  : r == Representation::kMatrix                                      ? 9
                                                                                      : 3;
    if (w == width) n += ReadingsOf(r);
  }
  return n;
}

// A log as Detect takes it: the orientations written one way, the IMU's values flat.
Log Written(const Motion& m, const Writing& w, int imu_step = 1) {
  Log log;
  log.value_count = w.width;
  log.orientation.resize(m.r.size() * static_cast<size_t>(w.width));
  for (size_t i = 0; i < m.r.size(); ++i) w.write(m.r[i], &log.orientation[i * w.width]);
  log.orientation_ns = m.t_ns;
  for (size_t j = 0; j < m.imu_ns.size(); j += static_cast<size_t>(imu_step)) {
    log.imu_ns.push_back(m.imu_ns[j]);
    log.accel.insert(log.accel.end(), m.accel[j].data(), m.accel[j].data() + 3);
    log.gyro.insert(log.gyro.end(), m.gyro[j].data(), m.gyro[j].data() + 3);
  }
  return log;
}

bool NamesFirst(const DetectReport& r, const std::string& spec) {
  const std::vector<std::string> s = BestSpellings(r);
  return std::find(s.begin(), s.end(), spec) != s.end();
}

// One line of the run's report, and the same text for failure messages.
std::string Describe(const DetectReport& r) {
  char buf[512];
  const auto cand = [&](size_t i) -> std::string {
    if (i >= r.candidates.size()) return "-";
    const DetectCandidate& c = r.candidates[i];
    char b[200];
    std::snprintf(b, sizeof b, "%s up %s (score %.4g, resid %.3g, gyro %.3g, g %.3g)",
                  c.spec.c_str(), c.world_up.c_str(), c.score, c.residual_m_s2, c.gyro_rms_rad_s,
                  c.gravity_m_s2);
    return b;
  };
  std::snprintf(buf, sizeof buf, "%s | %s | %s | pairs %lld sat %lld tried %d | %s",
                std::string(VerdictName(r.verdict)).c_str(), cand(0).c_str(), cand(1).c_str(),
                static_cast<long long>(r.pairs), static_cast<long long>(r.saturated),
                r.readings_tried, r.reason.c_str());
  return buf;
}

void Report(const std::string& what, const DetectReport& r) {
  std::printf("DETECT | %s | %s\n", what.c_str(), Describe(r).c_str());
}

DetectOptions WithRepresentation(std::optional<Representation> r) {
  DetectOptions o;
  o.representation = r;
  return o;
}

// Every writing of one log in one frame: with the gyroscope Detect must name the true reading
// first, confidently, with the world's up axis, whether told the representation or not;
// without it (a multirotor's specific force stays along its thrust axis, so the accelerometer
// alone may not decide) it must not be confident on a wrong one.
class RealLog : public ::testing::TestWithParam<std::tuple<const char*, const char*>> {};

TEST_P(RealLog, NamesTheTrueReadingInEveryConvention) {
  const std::string log_name = std::get<0>(GetParam()), frame = std::get<1>(GetParam());
  const Motion m = Framed(log_name, frame);
  ASSERT_GT(m.r.size(), 1000u);
  ASSERT_GT(m.imu_ns.size(), 1000u);
  for (const Writing& w : AllWritings()) {
    SCOPED_TRACE(w.spec);
    const Log log = Written(m, w, m.imu_step);
    const std::string what = log_name + " | " + frame + " | " + w.spec;
    for (bool told : {true, false}) {
      SCOPED_TRACE(told ? "representation given" : "auto");
      const DetectReport r =
          RunDetect(log, true, WithRepresentation(told ? std::optional(w.repr) : std::nullopt));
      Report(what + (told ? " | given+gyro" : " | auto+gyro"), r);
      EXPECT_EQ(r.verdict, Verdict::kConfident) << Describe(r);
      EXPECT_TRUE(NamesFirst(r, w.expect)) << "expected " << w.expect << ": " << Describe(r);
      ASSERT_FALSE(r.candidates.empty());
      EXPECT_EQ(r.candidates[0].world_up, m.up) << Describe(r);
      EXPECT_EQ(r.readings_tried, told ? ReadingsOf(w.repr) : ReadingsWithWidth(w.width));
      if (w.spec == "jpl") {
        EXPECT_THAT(r.candidates[0].notes, Contains(::testing::HasSubstr("JPL")))
            << "the Hamilton reading of a JPL quaternion should say so";
      }
    }
    const DetectReport alone = RunDetect(log, false, WithRepresentation(w.repr));
    Report(what + " | given, accel only", alone);
    if (alone.verdict == Verdict::kConfident) {
      EXPECT_TRUE(NamesFirst(alone, w.expect)) << "confident and wrong: " << Describe(alone);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Logs, RealLog,
                         ::testing::Combine(::testing::Values("euroc", "px4"),
                                            ::testing::Values("recorded", "world", "body")),
                         [](const auto& p) {
                           return std::string(std::get<0>(p.param)) + "_" + std::get<1>(p.param);
                         });

// The writings the negative cases use: a quaternion, and Euler angles whose representation
// Detect is told or must find (3 values: euler, ypr, rpy, rotvec, mrp).
struct Told {
  const char* spec;
  bool auto_repr;
};
constexpr Told kNegativeWritings[] = {
    {"quat", false}, {"euler:ZYX:deg", false}, {"euler:ZYX:deg", true}};

Writing WritingNamed(const std::string& spec) {
  for (Writing& w : AllWritings()) {
    if (w.spec == spec) return w;
  }
  ADD_FAILURE() << "no writing " << spec;
  return {};
}

DetectOptions OptionsFor(const Writing& w, bool auto_repr) {
  return WithRepresentation(auto_repr ? std::nullopt : std::optional(w.repr));
}

std::string Mode(bool auto_repr, bool gyro) {
  return std::string(auto_repr ? "auto" : "given") + (gyro ? "+gyro" : ", accel only");
}

// A case Detect must not decide: any verdict but `confident`, and with it one of `allowed`.
void ExpectUndecided(const std::string& what, const Log& log, const Writing& w, bool auto_repr,
                     const std::vector<Verdict>& allowed, DetectOptions options) {
  for (bool gyro : {true, false}) {
    const DetectReport r = RunDetect(log, gyro, options);
    Report(what + " | " + w.spec + " | " + Mode(auto_repr, gyro), r);
    EXPECT_NE(r.verdict, Verdict::kConfident) << what << ", " << w.spec << ": " << Describe(r);
    EXPECT_THAT(allowed, Contains(r.verdict)) << what << ", " << w.spec << ": " << Describe(r);
  }
}

// A case the data decides: the true reading first, confidently, with the world's up axis.
void ExpectTrue(const std::string& what, const Log& log, const Writing& w, bool auto_repr,
                const std::string& up, DetectOptions options) {
  for (bool gyro : {true, false}) {
    const DetectReport r = RunDetect(log, gyro, options);
    Report(what + " | " + w.spec + " | " + Mode(auto_repr, gyro), r);
    if (!gyro && r.verdict != Verdict::kConfident) continue;  // the accelerometer alone may not
    EXPECT_EQ(r.verdict, Verdict::kConfident) << what << ": " << Describe(r);
    EXPECT_TRUE(NamesFirst(r, w.expect))
        << what << ", expected " << w.expect << ": " << Describe(r);
    if (!r.candidates.empty()) {
      EXPECT_EQ(r.candidates[0].world_up, up) << what;
    }
  }
}

// One real log, as recorded, spoiled or shifted one way per test.
class RealLogCase : public ::testing::TestWithParam<const char*> {
 protected:
  const Motion& motion() const { return std::string(GetParam()) == "euroc" ? Euroc() : Px4(); }
};

TEST_P(RealLogCase, NoAttitudeChangeIsInsufficient) {
  Motion still = motion();
  std::fill(still.r.begin(), still.r.end(), still.r.front());  // the real IMU, one attitude
  for (const Told& t : kNegativeWritings) {
    const Writing w = WritingNamed(t.spec);
    ExpectUndecided(std::string(GetParam()) + " | no attitude change", Written(still, w), w,
                    t.auto_repr, {Verdict::kInsufficient}, OptionsFor(w, t.auto_repr));
  }
}

// The first `n` orientation samples and the IMU samples of the same span.
Motion Shortened(const Motion& m, size_t n) {
  Motion out = m;
  out.r.resize(n);
  out.t_ns.resize(n);
  out.accel.clear();
  out.gyro.clear();
  out.imu_ns.clear();
  for (size_t j = 0; j < m.imu_ns.size(); ++j) {
    if (m.imu_ns[j] < m.t_ns.front() || m.imu_ns[j] > out.t_ns.back()) continue;
    out.imu_ns.push_back(m.imu_ns[j]);
    out.accel.push_back(m.accel[j]);
    out.gyro.push_back(m.gyro[j]);
  }
  return out;
}

TEST_P(RealLogCase, AFewSamplesAreInsufficient) {
  const Motion few = Shortened(motion(), 5);
  for (const Told& t : kNegativeWritings) {
    const Writing w = WritingNamed(t.spec);
    ExpectUndecided(std::string(GetParam()) + " | 5 samples", Written(few, w), w, t.auto_repr,
                    {Verdict::kInsufficient}, OptionsFor(w, t.auto_repr));
  }
}

// An IMU mounted at 90° to the orientation's body (about x, and about z), orientations
// unchanged: no reading makes both R·f constant and the rates agree. (About y it would not be
// a test: for any q, (z, −w, −x, −y) = a·q·b with b a quarter turn about y, so reading the
// quaternions as quat:xyzw:passive explains such an IMU exactly, in a world whose up is +x.)
TEST_P(RealLogCase, AnImuOfAnotherBodyIsNeverConfident) {
  for (int axis : {0, 2}) {
    Motion other = motion();
    const Matrix3d b = AxisRotation(axis, kPi / 2);
    for (Vector3d& v : other.accel) v = b.transpose() * v;
    for (Vector3d& v : other.gyro) v = b.transpose() * v;
    const std::string what =
        std::string(GetParam()) + " | IMU at 90 deg about " + std::string(1, "xyz"[axis]);
    for (const Told& t : kNegativeWritings) {
      const Writing w = WritingNamed(t.spec);
      ExpectUndecided(what, Written(other, w), w, t.auto_repr,
                      {Verdict::kNoFit, Verdict::kAmbiguous}, OptionsFor(w, t.auto_repr));
    }
  }
}

TEST_P(RealLogCase, AccelerationInGTakenForMetersPerSecond2IsNoFit) {
  Motion in_g = motion();
  for (Vector3d& v : in_g.accel) v /= 9.80665;
  for (const Told& t : kNegativeWritings) {
    const Writing w = WritingNamed(t.spec);
    const Log log = Written(in_g, w);
    const std::string what = std::string(GetParam()) + " | accel in g";
    ExpectUndecided(what + " as m/s2", log, w, t.auto_repr, {Verdict::kNoFit},
                    OptionsFor(w, t.auto_repr));
    DetectOptions told = OptionsFor(w, t.auto_repr);
    told.accel_unit = AccelUnit::kStandardGravity;
    ExpectTrue(what + ", accel_unit g", log, w, t.auto_repr, motion().up, told);
  }
}

// The accelerometer clipped at ±limit on every axis; the report counts the clipped samples.
Motion Clipped(const Motion& m, double limit) {
  Motion out = m;
  for (Vector3d& v : out.accel) v = v.cwiseMax(-limit).cwiseMin(limit);
  return out;
}

TEST_P(RealLogCase, ASaturatedAccelerometerIsCountedAndNeverAConfidentWrongAnswer) {
  const Motion clipped = Clipped(motion(), 2.0);
  for (const Told& t : kNegativeWritings) {
    const Writing w = WritingNamed(t.spec);
    for (bool gyro : {true, false}) {
      const DetectReport r = RunDetect(Written(clipped, w), gyro, OptionsFor(w, t.auto_repr));
      Report(std::string(GetParam()) + " | accel clipped at 2 m/s2 | " + w.spec + " | " +
                 Mode(t.auto_repr, gyro),
             r);
      EXPECT_GT(r.saturated, 0) << Describe(r);
      if (r.verdict == Verdict::kConfident) {
        EXPECT_TRUE(NamesFirst(r, w.expect)) << "confident and wrong: " << Describe(r);
        EXPECT_EQ(r.candidates[0].world_up, motion().up) << Describe(r);
      }
    }
  }
}

// Clipped at the 98th percentile of each sample's largest axis: the peaks saturate, and the
// other 98% of the flight still decides.
TEST_P(RealLogCase, AccelerometerPeaksClippedStillDecide) {
  std::vector<double> peak;
  for (const Vector3d& v : motion().accel) peak.push_back(v.cwiseAbs().maxCoeff());
  std::nth_element(peak.begin(), peak.begin() + peak.size() * 98 / 100, peak.end());
  const double limit = peak[peak.size() * 98 / 100];
  const Motion clipped = Clipped(motion(), limit);
  for (const Told& t : kNegativeWritings) {
    const Writing w = WritingNamed(t.spec);
    const DetectReport r = RunDetect(Written(clipped, w), true, OptionsFor(w, t.auto_repr));
    char what[96];
    std::snprintf(what, sizeof what, "%s | accel clipped at %.2f m/s2 | %s | %s", GetParam(), limit,
                  w.spec.c_str(), Mode(t.auto_repr, true).c_str());
    Report(what, r);
    EXPECT_GT(r.saturated, 0) << Describe(r);
    EXPECT_EQ(r.verdict, Verdict::kConfident) << Describe(r);
    EXPECT_TRUE(NamesFirst(r, w.expect)) << Describe(r);
  }
}

// accel_sign = −1 for an API that reports +g down; gyro_unit = deg for rates in deg/s.
TEST_P(RealLogCase, UnitAndSignOptionsBringTheImuBack) {
  Motion flipped = motion(), deg = motion();
  for (Vector3d& v : flipped.accel) v = -v;
  for (Vector3d& v : deg.gyro) v *= kDeg;
  for (const Told& t : kNegativeWritings) {
    const Writing w = WritingNamed(t.spec);
    const std::string log_name = GetParam();
    DetectOptions sign = OptionsFor(w, t.auto_repr);
    sign.accel_sign = -1;
    ExpectTrue(log_name + " | accel +g down, accel_sign -1", Written(flipped, w), w, t.auto_repr,
               motion().up, sign);
    // Without it the data cannot tell: the same reading, with the opposite up axis.
    const std::string opposite = std::string(motion().up[0] == '+' ? "-" : "+") + motion().up[1];
    ExpectTrue(log_name + " | accel +g down, no accel_sign", Written(flipped, w), w, t.auto_repr,
               opposite, OptionsFor(w, t.auto_repr));
    DetectOptions unit = OptionsFor(w, t.auto_repr);
    unit.gyro_unit = AngleUnit::kDegrees;
    ExpectTrue(log_name + " | gyro in deg/s, gyro_unit deg", Written(deg, w), w, t.auto_repr,
               motion().up, unit);
    const DetectReport r = RunDetect(Written(deg, w), true, OptionsFor(w, t.auto_repr));
    Report(log_name + " | gyro in deg/s as rad/s | " + w.spec + " | " + Mode(t.auto_repr, true), r);
    EXPECT_EQ(r.verdict, Verdict::kNoFit) << Describe(r);
  }
}

// Logs as they come: orientations at a quarter of their rate (PX4 ~23 Hz, EuRoC 10 Hz), and an
// IMU clock 8 ms ahead of or behind the orientations' (within the pairing tolerance). The
// readings differ as much as before; only the true one's misfit grows a little.
TEST_P(RealLogCase, SparseOrientationsAndAClockOffsetStillDecide) {
  Motion sparse = motion();
  sparse.r.clear();
  sparse.t_ns.clear();
  for (size_t i = 0; i < motion().r.size(); i += 4) {
    sparse.r.push_back(motion().r[i]);
    sparse.t_ns.push_back(motion().t_ns[i]);
  }
  for (const Told& t : kNegativeWritings) {
    const Writing w = WritingNamed(t.spec);
    ExpectTrue(std::string(GetParam()) + " | orientations at 1/4 rate", Written(sparse, w), w,
               t.auto_repr, motion().up, OptionsFor(w, t.auto_repr));
    for (int64_t offset_ms : {-8, 8}) {
      Motion shifted = motion();
      for (int64_t& ns : shifted.imu_ns) ns += offset_ms * 1'000'000;
      ExpectTrue(std::string(GetParam()) + " | IMU clock " + std::to_string(offset_ms) + " ms",
                 Written(shifted, w), w, t.auto_repr, motion().up, OptionsFor(w, t.auto_repr));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Logs, RealLogCase, ::testing::Values("euroc", "px4"));

// The score's accuracy where the truth is known: a body turning through large attitudes
// (intrinsic ZYX angles, smooth in time, so its body rate is exact by a central difference),
// at rest in a z-up world; the accelerometer measures Rᵀ·(0, 0, g) plus white noise of σ per
// axis, sampled at the orientations' own times. Then R·f − mean is R·noise, whose RMS length is
// σ·√3; the gyroscope's noise of σ_g per axis gives a misfit of σ_g·√3 likewise.
Matrix3d SyntheticAttitude(double t) {
  return (AngleAxisd(1.5 * std::sin(0.3 * t), Vector3d::UnitZ()) *
          AngleAxisd(0.6 * std::sin(0.5 * t + 1), Vector3d::UnitY()) *
          AngleAxisd(1.0 * std::sin(0.7 * t + 2), Vector3d::UnitX()))
      .toRotationMatrix();
}

Vector3d SyntheticRate(double t) {
  const double h = 1e-6;  // ω× = Rᵀ·Ṙ, Ṙ by a central difference
  const Matrix3d w = SyntheticAttitude(t).transpose() *
                     (SyntheticAttitude(t + h) - SyntheticAttitude(t - h)) / (2 * h);
  return Vector3d(w(2, 1) - w(1, 2), w(0, 2) - w(2, 0), w(1, 0) - w(0, 1)) / 2;
}

TEST(DetectAccuracy, TheResidualIsTheInjectedNoise) {
  const Writing w = WritingNamed("quat");
  for (double sigma : {0.02, 0.1, 0.4}) {
    Motion m;
    m.up = "+z";
    std::mt19937_64 rng(17);
    std::normal_distribution<double> accel_noise(0, sigma), gyro_noise(0, 0.02);
    for (int i = 0; i < 4000; ++i) {
      const double t = 0.01 * i;
      m.r.push_back(SyntheticAttitude(t));
      m.t_ns.push_back(static_cast<int64_t>(i) * 10'000'000);
      m.imu_ns.push_back(m.t_ns.back());
      const Vector3d noise(accel_noise(rng), accel_noise(rng), accel_noise(rng));
      m.accel.push_back(m.r.back().transpose() * Vector3d(0, 0, 9.80665) + noise);
      m.gyro.push_back(SyntheticRate(t) +
                       Vector3d(gyro_noise(rng), gyro_noise(rng), gyro_noise(rng)));
    }
    const Log log = Written(m, w);
    for (bool gyro : {false, true}) {
      SCOPED_TRACE(testing::Message() << "sigma " << sigma << (gyro ? ", with gyro" : ""));
      const DetectReport r = RunDetect(log, gyro, WithRepresentation(w.repr));
      Report("synthetic | sigma " + std::to_string(sigma) + " | quat | " + Mode(false, gyro), r);
      ASSERT_EQ(r.verdict, Verdict::kConfident) << Describe(r);
      ASSERT_TRUE(NamesFirst(r, "quat")) << Describe(r);
      const DetectCandidate& c = r.candidates[0];
      EXPECT_NEAR(c.residual_m_s2, sigma * std::sqrt(3.0), 0.1 * sigma * std::sqrt(3.0));
      EXPECT_NEAR(c.gravity_m_s2, 9.80665, 0.01 + 3 * sigma / std::sqrt(4000.0));
      EXPECT_EQ(c.world_up, "+z");
      if (gyro) {
        EXPECT_NEAR(c.gyro_rms_rad_s, 0.02 * std::sqrt(3.0), 0.1 * 0.02 * std::sqrt(3.0));
        EXPECT_NEAR(c.score, c.residual_m_s2 / 9.80665 + c.gyro_rms_rad_s, 1e-12);
      } else {
        EXPECT_TRUE(std::isnan(c.gyro_rms_rad_s));
        EXPECT_NEAR(c.score, c.residual_m_s2 / 9.80665, 1e-12);
      }
    }
  }
}

}  // namespace
}  // namespace orient

// Tests for orient/core/frames.h (docs/conventions.md §5): triads, presets, the frame change
// R_b = C_w·R_a·C_bᵀ against an oracle computed from the letters, worked cases (ned → ros,
// Unity, Unreal, a handedness flip) and that every frame change is a proper rotation.
#include "orient/core/frames.h"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "Eigen/Geometry"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/convert.h"
#include "tests/testing/matchers.h"
#include "tests/testing/oracle.h"
#include "tests/testing/random.h"

namespace orient {
namespace {

using ::orient::testing::AllBodyTriads;
using ::orient::testing::ArrayNear;
using ::orient::testing::Describe;
using ::orient::testing::EigenToRowMajor;
using ::orient::testing::FrameChangeOracle;
using ::orient::testing::Handedness;
using ::orient::testing::InvalidArgumentQuoting;
using ::orient::testing::IsCanonicalUnitQuaternion;
using ::orient::testing::IsOk;
using ::orient::testing::IsProperRotation;
using ::orient::testing::kElementTol;
using ::orient::testing::kOracleTol;
using ::orient::testing::kRoundTripTol;
using ::orient::testing::MakeTestFrame;
using ::orient::testing::QuatNear;
using ::orient::testing::RowMajorToEigen;
using ::orient::testing::SeededRandom;
using ::orient::testing::StatusIs;
using ::orient::testing::TestFrame;
using ::orient::testing::TestPreset;
using ::orient::testing::TestPresets;
using ::orient::testing::ToEigen;
using ::orient::testing::ToOrient;
using ::orient::testing::TriadMatrix;
using ::orient::testing::WithCompassAliases;
using ::testing::HasSubstr;

// Outputs in degrees carry the radian rounding times 180/π.
constexpr double kDegTol = testing::kRoundTripTol * testing::kDegreesPerRadianBound;
// Random rotations per pair of frames.
constexpr int kRotationsPerFramePair = 50;
// Random pairs of arbitrary-triad frames.
constexpr int kRandomFramePairs = 500;

SignedPermutation ToSignedPermutation(const Eigen::Matrix3d& m) {
  SignedPermutation p;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p[3 * r + c] = static_cast<int>(std::lround(m(r, c)));
  return p;
}

Frame MustParseFrame(const std::string& text) {
  absl::StatusOr<Frame> f = Frame::Parse(text);
  EXPECT_THAT(f, IsOk()) << text;
  return f.ok() ? *f : *Frame::Parse("ros");
}

FrameChange MustCreateChange(const std::string& a, const std::string& b) {
  absl::StatusOr<FrameChange> c = FrameChange::Create(MustParseFrame(a), MustParseFrame(b));
  EXPECT_THAT(c, IsOk()) << a << " -> " << b;
  return c.ok() ? *c : *FrameChange::Create(*Frame::Parse("ros"), *Frame::Parse("ros"));
}

std::vector<double> MustConvert(const std::string& from, const std::string& to,
                                const std::vector<double>& in) {
  absl::StatusOr<Converter> c = Converter::Create(from, to);
  EXPECT_THAT(c, IsOk()) << from << " -> " << to;
  if (!c.ok()) return {};
  absl::StatusOr<Converter::Sample> s = c->ConvertOne(in);
  EXPECT_THAT(s, IsOk()) << from << " -> " << to;
  return s.ok() ? s->values : std::vector<double>{};
}

// The values of one output sample as an array (a failure if the count is wrong).
template <size_t N>
std::array<double, N> A(const std::vector<double>& v) {
  std::array<double, N> a;
  a.fill(std::nan(""));
  EXPECT_EQ(v.size(), N);
  for (size_t i = 0; i < N && i < v.size(); ++i) a[i] = v[i];
  return a;
}

// A random frame "WORLD/BODY" of one handedness, the world side sometimes with compass
// aliases.
std::string RandomFrame(SeededRandom& rng) {
  const std::vector<std::string> triads = AllBodyTriads();
  const std::string world = triads[rng.UniformInt(0, 47)];
  std::string body;
  do {
    body = triads[rng.UniformInt(0, 47)];
  } while (Handedness(body) != Handedness(world));
  return (rng.Coin() ? WithCompassAliases(world) : world) + "/" + body;
}

std::vector<std::string> AllPresetNames() {
  std::vector<std::string> out;
  for (const TestPreset& p : TestPresets()) out.push_back(p.name);
  return out;
}

// Where the body's +x, +y, +z point, in world coordinates: the columns of R.
std::array<double, 9> MatrixFromBodyAxes(const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                                         const Eigen::Vector3d& z) {
  Eigen::Matrix3d m;
  m.col(0) = x;
  m.col(1) = y;
  m.col(2) = z;
  return EigenToRowMajor(m);
}

// --------------------------------- Triad --------------------------------------------------

TEST(TriadParse, AcceptsEveryTriadWithItsMatrixAndHandedness) {
  const std::vector<std::string> triads = AllBodyTriads();
  ASSERT_EQ(triads.size(), 48u);
  for (const std::string& t : triads) {
    SCOPED_TRACE(t);
    for (bool world : {true, false}) {
      absl::StatusOr<Triad> triad = Triad::Parse(t, world);
      ASSERT_THAT(triad, IsOk());
      EXPECT_EQ(triad->letters(), t);
      EXPECT_EQ(triad->Matrix(), ToSignedPermutation(TriadMatrix(t)));
      EXPECT_EQ(triad->Handedness(), Handedness(t));
    }
  }
}

TEST(TriadParse, ReadsDirections) {
  absl::StatusOr<Triad> ned = Triad::Parse("NED", true);
  ASSERT_THAT(ned, IsOk());
  EXPECT_EQ(ned->direction(0), Direction::kForward);
  EXPECT_EQ(ned->direction(1), Direction::kRight);
  EXPECT_EQ(ned->direction(2), Direction::kDown);
  absl::StatusOr<Triad> blu = Triad::Parse("BLU", false);
  ASSERT_THAT(blu, IsOk());
  EXPECT_EQ(blu->direction(0), Direction::kBack);
  EXPECT_EQ(blu->direction(1), Direction::kLeft);
  EXPECT_EQ(blu->direction(2), Direction::kUp);
}

TEST(TriadParse, WorldAcceptsCompassAliasesAndKeepsThem) {
  for (const std::string& t : AllBodyTriads()) {
    const std::string compass = WithCompassAliases(t);
    absl::StatusOr<Triad> triad = Triad::Parse(compass, true);
    ASSERT_THAT(triad, IsOk()) << compass;
    EXPECT_EQ(triad->letters(), compass);
    EXPECT_EQ(triad->Matrix(), ToSignedPermutation(TriadMatrix(t))) << compass;
  }
}

TEST(TriadParse, BodyRejectsCompassAliases) {
  EXPECT_THAT(Triad::Parse("NWU", false), InvalidArgumentQuoting("N"));
  EXPECT_THAT(Triad::Parse("FRD", true), IsOk());
  EXPECT_THAT(Triad::Parse("FSU", false), InvalidArgumentQuoting("S"));
}

TEST(TriadParse, RejectsUnknownLetterNamingIt) {
  EXPECT_THAT(Triad::Parse("FLX", false), InvalidArgumentQuoting("X"));
  EXPECT_THAT(Triad::Parse("QED", true), InvalidArgumentQuoting("Q"));
  EXPECT_THAT(Triad::Parse("flu", false), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(TriadParse, RejectsTwoLettersFromOnePairNamingTheTriad) {
  for (const char* bad : {"FBU", "FFU", "LRU", "UDF", "NSU"}) {
    EXPECT_THAT(Triad::Parse(bad, true), InvalidArgumentQuoting(bad));
  }
}

TEST(TriadParse, RejectsWrongLength) {
  for (const char* bad : {"FL", "FLUD", ""}) {
    EXPECT_THAT(Triad::Parse(bad, false), StatusIs(absl::StatusCode::kInvalidArgument)) << bad;
  }
}

// --------------------------------- Frame and presets --------------------------------------

TEST(Presets, ListTheContractsTableInOrder) {
  const absl::Span<const PresetInfo> presets = Presets();
  ASSERT_EQ(presets.size(), TestPresets().size());
  for (size_t i = 0; i < presets.size(); ++i) {
    EXPECT_STREQ(presets[i].name, TestPresets()[i].name);
    EXPECT_STREQ(presets[i].world, TestPresets()[i].world) << presets[i].name;
    EXPECT_STREQ(presets[i].body, TestPresets()[i].body) << presets[i].name;
    EXPECT_NE(presets[i].used_by, nullptr);
    if (presets[i].used_by != nullptr) {
      EXPECT_STRNE(presets[i].used_by, "");
    }
  }
}

TEST(FrameParse, ReadsEveryPreset) {
  for (const TestPreset& p : TestPresets()) {
    SCOPED_TRACE(p.name);
    absl::StatusOr<Frame> f = Frame::Parse(p.name);
    ASSERT_THAT(f, IsOk());
    EXPECT_EQ(f->world().letters(), p.world);
    EXPECT_EQ(f->body().letters(), p.body);
    EXPECT_EQ(f->preset(), p.name);
    EXPECT_EQ(f->ToString(), p.name);
  }
}

TEST(FrameParse, ReadsTriads) {
  absl::StatusOr<Frame> f = Frame::Parse("NED/FRD");
  ASSERT_THAT(f, IsOk());
  EXPECT_EQ(f->world().letters(), "NED");
  EXPECT_EQ(f->body().letters(), "FRD");
  EXPECT_EQ(f->preset(), "");
  EXPECT_EQ(f->ToString(), "NED/FRD");
}

TEST(FrameParse, RejectsUnknownPresetNamingIt) {
  EXPECT_THAT(Frame::Parse("enu_flu"), InvalidArgumentQuoting("enu_flu"));
  EXPECT_THAT(Frame::Parse("unity3d"), InvalidArgumentQuoting("unity3d"));
}

TEST(FrameParse, RejectsBadLetterNamingIt) {
  EXPECT_THAT(Frame::Parse("NEX/FRD"), InvalidArgumentQuoting("X"));
  EXPECT_THAT(Frame::Parse("NED/FRZ"), InvalidArgumentQuoting("Z"));
  EXPECT_THAT(Frame::Parse("NED/NED"), InvalidArgumentQuoting("N"));  // no compass on body
}

TEST(FrameParse, RejectsMalformedText) {
  for (const char* bad : {"", "/", "NED/", "/FRD", "NED/FRD/FLU"}) {
    EXPECT_THAT(Frame::Parse(bad), StatusIs(absl::StatusCode::kInvalidArgument)) << bad;
  }
}

// A rotation between a right- and a left-handed triad would be a reflection.
TEST(FrameParse, RejectsWorldAndBodyOfDifferentHandedness) {
  EXPECT_THAT(Frame::Parse("ENU/FRU"), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(Frame::Parse("EUN/FLU"), StatusIs(absl::StatusCode::kInvalidArgument));
  absl::StatusOr<Triad> enu = Triad::Parse("ENU", true);
  absl::StatusOr<Triad> fru = Triad::Parse("FRU", false);
  ASSERT_THAT(enu, IsOk());
  ASSERT_THAT(fru, IsOk());
  EXPECT_THAT(Frame::FromTriads(*enu, *fru), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(FrameFromTriads, BuildsTheFrame) {
  absl::StatusOr<Frame> f =
      Frame::FromTriads(*Triad::Parse("NEU", true), *Triad::Parse("FRU", false));
  ASSERT_THAT(f, IsOk());
  EXPECT_EQ(f->ToString(), "NEU/FRU");
}

// --------------------------------- FrameChange --------------------------------------------

TEST(FrameChangeCreate, ChangesOfBasisMatchTheLetters) {
  for (const std::string& a : AllPresetNames()) {
    for (const std::string& b : AllPresetNames()) {
      SCOPED_TRACE(a + " -> " + b);
      const TestFrame fa = MakeTestFrame(a), fb = MakeTestFrame(b);
      const FrameChange c = MustCreateChange(a, b);
      EXPECT_EQ(c.world_change(),
                ToSignedPermutation(TriadMatrix(fb.world).transpose() * TriadMatrix(fa.world)));
      EXPECT_EQ(c.body_change(),
                ToSignedPermutation(TriadMatrix(fb.body).transpose() * TriadMatrix(fa.body)));
    }
  }
}

TEST(FrameChangeCreate, SameAxesIsIdentity) {
  const std::pair<const char*, const char*> same[] = {
      {"ros", "ros"},        {"ros", "ENU/FLU"},         {"ned", "NED/FRD"},
      {"unity", "direct3d"}, {"NED/FRD", "FRD/FRD"},     {"ENU/FLU", "RFU/FLU"},
      {"unreal", "NEU/FRU"}, {"ros_optical", "ENU/RDF"},
  };
  for (const auto& [a, b] : same) {
    const FrameChange c = MustCreateChange(a, b);
    EXPECT_TRUE(c.is_identity()) << a << " -> " << b;
  }
  EXPECT_FALSE(MustCreateChange("ned", "ros").is_identity());
}

TEST(FrameChangeApply, AgreesWithOracleForEveryPresetPair) {
  SeededRandom rng(501);
  for (const std::string& a : AllPresetNames()) {
    for (const std::string& b : AllPresetNames()) {
      SCOPED_TRACE(a + " -> " + b);
      const FrameChange c = MustCreateChange(a, b);
      for (int i = 0; i < kRotationsPerFramePair; ++i) {
        const Quaternion q = rng.Rotation();
        const Eigen::Matrix3d expected =
            FrameChangeOracle(MakeTestFrame(a), MakeTestFrame(b), ToEigen(q).toRotationMatrix());
        ASSERT_TRUE(IsProperRotation(EigenToRowMajor(expected))) << "test bug";
        ASSERT_TRUE(QuatNear(c.Apply(q), Eigen::Quaterniond(expected), kOracleTol))
            << "q_a = " << Describe(q);
      }
    }
  }
}

TEST(FrameChangeApply, AgreesWithOracleForRandomTriads) {
  SeededRandom rng(502);
  for (int k = 0; k < kRandomFramePairs; ++k) {
    const std::string a = RandomFrame(rng), b = RandomFrame(rng);
    SCOPED_TRACE(a + " -> " + b);
    const FrameChange c = MustCreateChange(a, b);
    for (int i = 0; i < 10; ++i) {
      const Quaternion q = rng.Rotation();
      const Eigen::Matrix3d expected =
          FrameChangeOracle(MakeTestFrame(a), MakeTestFrame(b), ToEigen(q).toRotationMatrix());
      ASSERT_TRUE(QuatNear(c.Apply(q), Eigen::Quaterniond(expected), kOracleTol))
          << "q_a = " << Describe(q);
    }
  }
}

// One change of basis C on both sides: v' = det(C)·C·v, w unchanged (docs/conventions.md §5).
TEST(FrameChangeApply, SingleChangeOfBasisMapsVectorPartByDetTimesC) {
  SeededRandom rng(503);
  for (const std::string& t : AllBodyTriads()) {
    SCOPED_TRACE("FLU/FLU -> " + t + "/" + t);
    const FrameChange c = MustCreateChange("FLU/FLU", t + "/" + t);
    const Eigen::Matrix3d cm = TriadMatrix(t).transpose();
    const double det = cm.determinant();
    for (int i = 0; i < kRotationsPerFramePair; ++i) {
      const Quaternion q = rng.Rotation();
      const Eigen::Vector3d v = det * cm * Eigen::Vector3d(q.x(), q.y(), q.z());
      const Quaternion expected = Quaternion::FromUnitWxyzUnchecked(q.w(), v.x(), v.y(), v.z());
      const Quaternion got = c.Apply(q);
      ASSERT_TRUE(QuatNear(got, expected, kOracleTol)) << "q = " << Describe(q);
      ASSERT_NEAR(std::abs(got.w()), std::abs(q.w()), kElementTol) << "w changed";
    }
  }
}

TEST(FrameChangeApply, RoundTripIsIdentity) {
  SeededRandom rng(504);
  for (int k = 0; k < 100; ++k) {
    const std::string a = RandomFrame(rng), b = RandomFrame(rng);
    const FrameChange there = MustCreateChange(a, b), back = MustCreateChange(b, a);
    for (int i = 0; i < 10; ++i) {
      const Quaternion q = rng.Rotation();
      ASSERT_TRUE(QuatNear(back.Apply(there.Apply(q)), q, kRoundTripTol)) << a << " <-> " << b;
    }
  }
}

// ---------------------------------- Worked cases (through the text specs) -----------------

// docs/conventions.md §5: a vehicle level and facing north has the identity in ned; in ros it is
// yaw +90°, written canonical (MAVROS writes it with w < 0).
TEST(FrameWorkedCase, NedIdentityIsYaw90InRos) {
  EXPECT_TRUE(
      ArrayNear(A<3>(MustConvert("quat@ned", "ypr:deg@ros", {1, 0, 0, 0})), {90, 0, 0}, kDegTol));
  const std::array<double, 4> q = A<4>(MustConvert("quat@ned", "quat@ros", {1, 0, 0, 0}));
  EXPECT_TRUE(ArrayNear(q, {std::sqrt(0.5), 0, 0, std::sqrt(0.5)}, kElementTol));
  EXPECT_TRUE(IsCanonicalUnitQuaternion(q));
  // Same, in MAVROS's scalar-last message order.
  EXPECT_TRUE(ArrayNear(A<4>(MustConvert("quat@ned", "quat:xyzw@ros", {1, 0, 0, 0})),
                        {0, 0, std::sqrt(0.5), std::sqrt(0.5)}, kElementTol));
  // And back.
  EXPECT_TRUE(ArrayNear(A<4>(MustConvert("ypr:deg@ros", "quat@ned", {90, 0, 0})), {1, 0, 0, 0},
                        kElementTol));
}

// ROS facing east (identity in ENU/FLU) seen by its camera (ENU/RDF): the optical z looks
// east (1,0,0), x right = south (0,−1,0), y down (0,0,−1): the well-known optical rotation
// (x, y, z, w) = (−½, ½, −½, ½).
TEST(FrameWorkedCase, RosIdentityInRosOptical) {
  const std::array<double, 9> got =
      A<9>(MustConvert("quat@ros", "matrix@ros_optical", {1, 0, 0, 0}));
  EXPECT_TRUE(ArrayNear(got, MatrixFromBodyAxes({0, -1, 0}, {0, 0, -1}, {1, 0, 0}), kElementTol));
  EXPECT_TRUE(ArrayNear(A<4>(MustConvert("quat@ros", "quat:xyzw@ros_optical", {1, 0, 0, 0})),
                        {-0.5, 0.5, -0.5, 0.5}, kElementTol));
}

// Unity (EUN/RUF, left-handed, y up, z north). A ROS vehicle with the identity faces east,
// left = north, up = up. In Unity's world axes (x east, y up, z north) its body axes RUF
// are: +x (right) = south = (0, 0, −1); +y (up) = (0, 1, 0); +z (forward) = east = (1, 0, 0).
// Those columns are Ry(+90°): Unity's Quaternion.Euler(0, 90, 0), whose forward is +x.
TEST(FrameWorkedCase, RosIdentityIsYaw90AboutUpInUnity) {
  const std::array<double, 9> got = A<9>(MustConvert("quat@ros", "matrix@unity", {1, 0, 0, 0}));
  EXPECT_TRUE(ArrayNear(got, MatrixFromBodyAxes({0, 0, -1}, {0, 1, 0}, {1, 0, 0}), kElementTol));
  EXPECT_TRUE(ArrayNear(A<4>(MustConvert("quat@ros", "quat:xyzw@unity", {1, 0, 0, 0})),
                        {0, std::sqrt(0.5), 0, std::sqrt(0.5)}, kElementTol));
}

// The identity in Unity faces north (+z) with right = east; in ROS (ENU/FLU) that is
// forward = north (0,1,0), left = west (−1,0,0), up (0,0,1): yaw +90°.
TEST(FrameWorkedCase, UnityIdentityIsYaw90InRos) {
  EXPECT_TRUE(
      ArrayNear(A<3>(MustConvert("quat@unity", "ypr:deg@ros", {1, 0, 0, 0})), {90, 0, 0}, kDegTol));
}

// A ROS vehicle facing east, nose up 30° (pitch −30° about its left axis, REP 103). In
// Unity (x east, y up, z north): forward = (cos30, sin30, 0), right = south = (0, 0, −1),
// body up = (−sin30, cos30, 0).
TEST(FrameWorkedCase, RosNoseUpInUnity) {
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  const std::array<double, 9> got = A<9>(MustConvert("ypr:deg@ros", "matrix@unity", {0, -30, 0}));
  EXPECT_TRUE(ArrayNear(got, MatrixFromBodyAxes({0, 0, -1}, {-s, c, 0}, {c, s, 0}), kElementTol));
}

// Unreal (NEU/FRU, left-handed, z up). A ROS vehicle with the identity faces east: in NEU
// forward = (0, 1, 0), right = south = (−1, 0, 0), up (0, 0, 1): Rz(+90°), i.e. Unreal's
// yaw 90 (turning from north towards east).
TEST(FrameWorkedCase, RosIdentityIsYaw90InUnreal) {
  const std::array<double, 9> got = A<9>(MustConvert("quat@ros", "matrix@unreal", {1, 0, 0, 0}));
  EXPECT_TRUE(ArrayNear(got, MatrixFromBodyAxes({0, 1, 0}, {-1, 0, 0}, {0, 0, 1}), kElementTol));
}

// NED/FRD and NEU/FRU share x north/forward and y east/right: a heading of 30° east of
// north in ned is forward (cos30, sin30, 0), right (−sin30, cos30, 0), up (0, 0, 1) in
// Unreal, i.e. Rz(+30°): ypr 30 in both.
TEST(FrameWorkedCase, NedHeadingIsTheSameYawInUnreal) {
  EXPECT_TRUE(ArrayNear(A<4>(MustConvert("quat@ned", "quat@unreal", {1, 0, 0, 0})), {1, 0, 0, 0},
                        kElementTol));
  EXPECT_TRUE(ArrayNear(A<3>(MustConvert("ypr:deg@ned", "ypr:deg@unreal", {30, 0, 0})), {30, 0, 0},
                        kDegTol));
}

// ROS nose up 30° facing east, in Unreal: forward = (0, cos30, sin30), right = (−1, 0, 0),
// up = (0, −sin30, cos30): Rz(90°)·Ry(−30°), ypr (90, −30, 0).
TEST(FrameWorkedCase, RosNoseUpInUnreal) {
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  const std::array<double, 9> got = A<9>(MustConvert("ypr:deg@ros", "matrix@unreal", {0, -30, 0}));
  EXPECT_TRUE(ArrayNear(got, MatrixFromBodyAxes({0, c, s}, {-1, 0, 0}, {0, -s, c}), kElementTol));
  EXPECT_TRUE(ArrayNear(A<3>(MustConvert("ypr:deg@ros", "ypr:deg@unreal", {0, -30, 0})),
                        {90, -30, 0}, kDegTol));
}

// A handedness flip: NWU/FLU (right-handed) to NEU/FRU (its mirror in y). A left turn of
// 30° (yaw +30° in NWU/FLU) points forward at cos30·N + sin30·W = (cos30, −sin30, 0) in NEU,
// right = (sin30, cos30, 0), up (0, 0, 1): Rz(−30°). A mirror flips the sign of yaw.
TEST(FrameWorkedCase, HandednessFlipNegatesYaw) {
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  const std::array<double, 9> got =
      A<9>(MustConvert("ypr:deg@NWU/FLU", "matrix@NEU/FRU", {30, 0, 0}));
  EXPECT_TRUE(ArrayNear(got, MatrixFromBodyAxes({c, -s, 0}, {s, c, 0}, {0, 0, 1}), kElementTol));
  EXPECT_TRUE(IsProperRotation(got));
  EXPECT_TRUE(ArrayNear(A<3>(MustConvert("ypr:deg@NWU/FLU", "ypr:deg@NEU/FRU", {30, 0, 0})),
                        {-30, 0, 0}, kDegTol));
}

// ---------------------------------- Every frame change is a proper rotation ---------------

TEST(FrameConversion, EveryPresetPairGivesProperRotationMatchingOracle) {
  SeededRandom rng(505);
  for (const std::string& a : AllPresetNames()) {
    for (const std::string& b : AllPresetNames()) {
      SCOPED_TRACE(a + " -> " + b);
      absl::StatusOr<Converter> c = Converter::Create("quat@" + a, "matrix@" + b);
      ASSERT_THAT(c, IsOk());
      for (int i = 0; i < kRotationsPerFramePair; ++i) {
        const Quaternion q = rng.Rotation();
        absl::StatusOr<Converter::Sample> s = c->ConvertOne(q.wxyz());
        ASSERT_THAT(s, IsOk());
        ASSERT_EQ(s->values.size(), 9u);
        std::array<double, 9> m;
        std::copy(s->values.begin(), s->values.end(), m.begin());
        ASSERT_TRUE(IsProperRotation(m)) << "q_a = " << Describe(q);
        const Eigen::Matrix3d expected =
            FrameChangeOracle(MakeTestFrame(a), MakeTestFrame(b), ToEigen(q).toRotationMatrix());
        ASSERT_TRUE(ArrayNear(m, EigenToRowMajor(expected), kElementTol)) << Describe(q);
      }
    }
  }
}

TEST(FrameConversion, RandomTriadsGiveProperRotationMatchingOracle) {
  SeededRandom rng(506);
  for (int k = 0; k < kRandomFramePairs; ++k) {
    const std::string a = RandomFrame(rng), b = RandomFrame(rng);
    SCOPED_TRACE(a + " -> " + b);
    absl::StatusOr<Converter> c = Converter::Create("quat@" + a, "matrix@" + b);
    ASSERT_THAT(c, IsOk());
    for (int i = 0; i < 10; ++i) {
      const Quaternion q = rng.Rotation();
      absl::StatusOr<Converter::Sample> s = c->ConvertOne(q.wxyz());
      ASSERT_THAT(s, IsOk());
      std::array<double, 9> m;
      std::copy(s->values.begin(), s->values.end(), m.begin());
      ASSERT_TRUE(IsProperRotation(m)) << "q_a = " << Describe(q);
      const Eigen::Matrix3d expected =
          FrameChangeOracle(MakeTestFrame(a), MakeTestFrame(b), ToEigen(q).toRotationMatrix());
      ASSERT_TRUE(ArrayNear(m, EigenToRowMajor(expected), kElementTol)) << Describe(q);
    }
  }
}

// Explicit triads equal to a preset convert exactly as the preset does.
TEST(FrameConversion, ExplicitTriadsMatchPresets) {
  SeededRandom rng(507);
  for (const TestPreset& a : TestPresets()) {
    for (const TestPreset& b : TestPresets()) {
      const std::string ta = std::string(a.world) + "/" + a.body;
      const std::string tb = std::string(b.world) + "/" + b.body;
      absl::StatusOr<Converter> preset =
          Converter::Create(std::string("quat@") + a.name, std::string("quat@") + b.name);
      absl::StatusOr<Converter> triads = Converter::Create("quat@" + ta, "quat@" + tb);
      ASSERT_THAT(preset, IsOk());
      ASSERT_THAT(triads, IsOk());
      for (int i = 0; i < 20; ++i) {
        const Quaternion q = rng.Rotation();
        absl::StatusOr<Converter::Sample> p = preset->ConvertOne(q.wxyz());
        absl::StatusOr<Converter::Sample> t = triads->ConvertOne(q.wxyz());
        ASSERT_THAT(p, IsOk());
        ASSERT_THAT(t, IsOk());
        ASSERT_EQ(p->values, t->values) << a.name << " -> " << b.name;
      }
    }
  }
}

// The world's compass aliases mean F B R L: NED/FRD is FRD/FRD, ENU/FLU is RFU/FLU.
TEST(FrameConversion, CompassAliasesMeanForwardBackRightLeft) {
  SeededRandom rng(508);
  const std::pair<const char*, const char*> same[] = {
      {"NED/FRD", "FRD/FRD"}, {"ENU/FLU", "RFU/FLU"}, {"SEU/FLU", "BRU/FLU"}};
  for (const auto& [a, b] : same) {
    for (int i = 0; i < 50; ++i) {
      const Quaternion q = rng.Rotation().Canonical();
      const std::vector<double> out = MustConvert(
          std::string("quat@") + a, std::string("quat@") + b, {q.w(), q.x(), q.y(), q.z()});
      ASSERT_EQ(out.size(), 4u);
      ASSERT_TRUE(ArrayNear(A<4>(out), q.wxyz(), kElementTol)) << a << " -> " << b;
    }
  }
}

TEST(FrameConversion, FrameOnOneSideOnlyIsAnError) {
  EXPECT_THAT(Converter::Create("quat@ned", "quat"),
              StatusIs(absl::StatusCode::kInvalidArgument, "frame"));
  EXPECT_THAT(Converter::Create("quat", "ypr@ros"),
              StatusIs(absl::StatusCode::kInvalidArgument, "frame"));
}

TEST(FrameConversion, MismatchedHandednessIsAnError) {
  EXPECT_THAT(Converter::Create("quat@ENU/FRU", "quat@ros"),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(Converter::Create("quat@ros", "quat@NEU/FLU"),
              StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(FrameConversion, UnknownPresetIsAnErrorNamingIt) {
  EXPECT_THAT(Converter::Create("quat@rviz", "quat@ros"), InvalidArgumentQuoting("rviz"));
}

}  // namespace
}  // namespace orient

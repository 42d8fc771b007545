// Tests for orient/core/euler.h: the 12 sequences intrinsic and extrinsic against Eigen (AngleAxis
// products and eulerAngles), canonical ranges at their edges, gimbal lock exactly at, inside
// the band of, and just off the singularity, and the seed's formula (docs/conventions.md §6).
#include "orient/core/euler.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "Eigen/Geometry"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/matchers.h"
#include "tests/testing/oracle.h"
#include "tests/testing/random.h"

namespace orient {
namespace {

using ::orient::testing::AllTestSequences;
using ::orient::testing::AngleNear;
using ::orient::testing::Describe;
using ::orient::testing::EigenEulerAngles;
using ::orient::testing::EulerOracle;
using ::orient::testing::InCanonicalRange;
using ::orient::testing::InvalidArgumentQuoting;
using ::orient::testing::IsCanonicalUnitQuaternion;
using ::orient::testing::IsOk;
using ::orient::testing::kAngleTol;
using ::orient::testing::kGimbalLockedRotationTol;
using ::orient::testing::kInsideBandOffset;
using ::orient::testing::kJustOutsideBandOffset;
using ::orient::testing::kMiddleAngleTol;
using ::orient::testing::kNearSingularOffset;
using ::orient::testing::kOracleTol;
using ::orient::testing::kRandomSamples;
using ::orient::testing::kRoundTripTol;
using ::orient::testing::ParseTestSequence;
using ::orient::testing::QuatNear;
using ::orient::testing::QuotesWord;
using ::orient::testing::SeededRandom;
using ::orient::testing::SequenceNames;
using ::orient::testing::StatusIs;
using ::orient::testing::StatusMatches;
using ::orient::testing::TestSequence;
using ::orient::testing::ToEigen;
using ::orient::testing::ToOrient;
using ::testing::AllOf;

// Samples per gimbal-lock case (each singular value, each sequence).
constexpr int kLockSamples = 200;
// Random middle angles are kept this far from singular values where angles are compared
// directly (see kAngleTol).
constexpr double kSingularMargin = 1e-2;
// Exact half-turn inputs give exact outputs; an angle this close to ±π counts as ±π.
constexpr double kHalfTurnSlack = 1e-12;

// ---------------------------------------------------------------------------------------
// EulerSequence.
// ---------------------------------------------------------------------------------------

TEST(EulerSequenceParse, AcceptsAll24Sequences) {
  for (const TestSequence& t : AllTestSequences()) {
    SCOPED_TRACE(t.name);
    absl::StatusOr<EulerSequence> s = EulerSequence::Parse(t.name);
    ASSERT_THAT(s, IsOk());
    for (int i = 0; i < 3; ++i) EXPECT_EQ(static_cast<int>(s->axis(i)), t.axes[i]);
    EXPECT_EQ(s->intrinsic(), t.intrinsic);
    EXPECT_EQ(s->proper(), t.proper());
    EXPECT_EQ(s->ToString(), t.name);
  }
}

TEST(EulerSequenceParse, UppercaseIsIntrinsicLowercaseExtrinsic) {
  absl::StatusOr<EulerSequence> upper = EulerSequence::Parse("ZYX");
  absl::StatusOr<EulerSequence> lower = EulerSequence::Parse("zyx");
  ASSERT_THAT(upper, IsOk());
  ASSERT_THAT(lower, IsOk());
  EXPECT_TRUE(upper->intrinsic());
  EXPECT_FALSE(lower->intrinsic());
  EXPECT_NE(*upper, *lower);
}

TEST(EulerSequenceParse, RejectsLetterOutsideXyzNamingSequenceAndLetter) {
  EXPECT_THAT(
      EulerSequence::Parse("ZYQ"),
      StatusMatches(absl::StatusCode::kInvalidArgument, AllOf(QuotesWord("ZYQ"), QuotesWord("Q"))));
  EXPECT_THAT(EulerSequence::Parse("abc"), InvalidArgumentQuoting("abc"));
}

TEST(EulerSequenceParse, RejectsEqualNeighbours) {
  for (const char* bad : {"ZZX", "XYY", "zzx", "XXX"}) {
    EXPECT_THAT(EulerSequence::Parse(bad), InvalidArgumentQuoting(bad));
  }
}

TEST(EulerSequenceParse, RejectsMixedCase) {
  for (const char* bad : {"ZyX", "zYx", "Zyx"}) {
    EXPECT_THAT(EulerSequence::Parse(bad), InvalidArgumentQuoting(bad));
  }
}

TEST(EulerSequenceParse, RejectsWrongLength) {
  for (const char* bad : {"ZY", "ZYXZ", "Z"}) {
    EXPECT_THAT(EulerSequence::Parse(bad), InvalidArgumentQuoting(bad));
  }
  EXPECT_THAT(EulerSequence::Parse(""), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(EulerSequenceCreate, MatchesParse) {
  absl::StatusOr<EulerSequence> c = EulerSequence::Create(Axis::kZ, Axis::kY, Axis::kX, true);
  ASSERT_THAT(c, IsOk());
  EXPECT_EQ(*c, *EulerSequence::Parse("ZYX"));
  absl::StatusOr<EulerSequence> e = EulerSequence::Create(Axis::kX, Axis::kZ, Axis::kX, false);
  ASSERT_THAT(e, IsOk());
  EXPECT_EQ(*e, *EulerSequence::Parse("xzx"));
}

TEST(EulerSequenceCreate, RejectsEqualNeighbours) {
  EXPECT_THAT(EulerSequence::Create(Axis::kZ, Axis::kZ, Axis::kX, true),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(EulerSequence::Create(Axis::kX, Axis::kY, Axis::kY, false),
              StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(EulerSequenceAll, ListsTheDocumentedOrder) {
  for (bool intrinsic : {true, false}) {
    const std::array<EulerSequence, 12> all = EulerSequence::All(intrinsic);
    for (int i = 0; i < 12; ++i) {
      std::string name = SequenceNames()[i];
      if (!intrinsic) name = testing::Lowercase(name);
      EXPECT_EQ(all[i], *EulerSequence::Parse(name)) << "index " << i << ": " << name;
      EXPECT_EQ(all[i].proper(), i >= 6) << name;
    }
  }
}

// The locked band is 1e-10 rad (docs/conventions.md §3, "Why the gimbal-lock band is 1e-10 rad").
TEST(GimbalLockTolerance, IsAtMostTheIssuesBand) {
  EXPECT_GT(kGimbalLockTolerance, 0);
  EXPECT_LE(kGimbalLockTolerance, 1e-10);
}

TEST(FromEuler, RejectsNaNAndInfinity) {
  const EulerSequence zyx = *EulerSequence::Parse("ZYX");
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    EXPECT_THAT(FromEuler(zyx, bad, 0, 0), StatusIs(absl::StatusCode::kInvalidArgument));
    EXPECT_THAT(FromEuler(zyx, 0, bad, 0), StatusIs(absl::StatusCode::kInvalidArgument));
    EXPECT_THAT(FromEuler(zyx, 0, 0, bad), StatusIs(absl::StatusCode::kInvalidArgument));
  }
}

// ---------------------------------------------------------------------------------------
// Every sequence, intrinsic and extrinsic (TEST_P over EulerSequence::All).
// ---------------------------------------------------------------------------------------

struct SequenceCase {
  EulerSequence sequence;  // from EulerSequence::All
  TestSequence truth;      // the same sequence as the test reads its name
};

std::vector<SequenceCase> AllSequenceCases() {
  std::vector<SequenceCase> out;
  const std::vector<TestSequence> truth = AllTestSequences();
  int i = 0;
  for (bool intrinsic : {true, false}) {
    for (const EulerSequence& s : EulerSequence::All(intrinsic)) out.push_back({s, truth[i++]});
  }
  return out;
}

void PrintTo(const SequenceCase& c, std::ostream* os) { *os << c.truth.name; }

class EulerSequenceTest : public ::testing::TestWithParam<SequenceCase> {
 protected:
  void SetUp() override {
    // EulerSequenceAll.ListsTheDocumentedOrder pins the order; here we only make sure the
    // oracle (truth) describes the same sequence as the one under test.
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(static_cast<int>(seq().axis(i)), truth().axes[i])
          << "EulerSequence::All is not in the documented order";
    }
    ASSERT_EQ(seq().intrinsic(), truth().intrinsic);
  }
  const EulerSequence& seq() const { return GetParam().sequence; }
  const TestSequence& truth() const { return GetParam().truth; }
  bool proper() const { return truth().proper(); }

  // The middle angle's singular values: ±π/2 (Tait–Bryan), 0 and π (proper).
  std::vector<double> SingularValues() const {
    return proper() ? std::vector<double>{0.0, M_PI} : std::vector<double>{M_PI / 2, -M_PI / 2};
  }
  // A middle angle `offset` from `singular`, on the side inside the canonical range.
  double Off(double singular, double offset) const {
    const double inward = singular > 1 ? -1 : (singular < -1 ? 1 : (singular == 0 ? 1 : -1));
    return singular + inward * offset;
  }

  Quaternion MustFromEuler(const std::array<double, 3>& a) const {
    absl::StatusOr<Quaternion> q = FromEuler(seq(), a[0], a[1], a[2]);
    EXPECT_THAT(q, IsOk());
    return q.ok() ? *q : Quaternion();
  }

  // Random angles in the canonical ranges, the middle one kept `margin` from singular.
  std::array<double, 3> CanonicalAngles(SeededRandom& rng, double margin) const {
    const double lo = proper() ? margin : -M_PI / 2 + margin;
    const double hi = proper() ? M_PI - margin : M_PI / 2 - margin;
    return {rng.Uniform(-M_PI, M_PI), rng.Uniform(lo, hi), rng.Uniform(-M_PI, M_PI)};
  }
};

INSTANTIATE_TEST_SUITE_P(AllSequences, EulerSequenceTest, ::testing::ValuesIn(AllSequenceCases()),
                         [](const ::testing::TestParamInfo<SequenceCase>& param_info) {
                           return std::string(param_info.param.truth.intrinsic ? "Intrinsic_"
                                                                               : "Extrinsic_") +
                                  param_info.param.truth.name;
                         });

TEST_P(EulerSequenceTest, FromEulerAgreesWithAngleAxisProducts) {
  SeededRandom rng(301);
  for (int i = 0; i < kRandomSamples; ++i) {
    // Any angle values are accepted, not only canonical ones.
    const std::array<double, 3> a = {rng.Uniform(-7, 7), rng.Uniform(-7, 7), rng.Uniform(-7, 7)};
    const Quaternion q = MustFromEuler(a);
    ASSERT_TRUE(QuatNear(q, EulerOracle(truth(), a), kOracleTol)) << "angles " << Describe(a);
    ASSERT_TRUE(IsCanonicalUnitQuaternion(q)) << "angles " << Describe(a);
  }
}

TEST_P(EulerSequenceTest, ToEulerRoundTripsRandomRotations) {
  SeededRandom rng(302);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation();
    const EulerResult e = ToEuler(q, seq());
    ASSERT_TRUE(InCanonicalRange(proper(), e.angles)) << "q = " << Describe(q);
    ASSERT_TRUE(QuatNear(EulerOracle(truth(), e.angles), q, kRoundTripTol))
        << "angles " << Describe(e.angles);
    ASSERT_TRUE(QuatNear(MustFromEuler(e.angles), q, kRoundTripTol))
        << "angles " << Describe(e.angles);
  }
}

// Away from singularities the canonical angles are unique, so they can be compared.
TEST_P(EulerSequenceTest, ToEulerRecoversCanonicalAngles) {
  SeededRandom rng(303);
  for (int i = 0; i < kRandomSamples; ++i) {
    const std::array<double, 3> a = CanonicalAngles(rng, kSingularMargin);
    const EulerResult e = ToEuler(ToOrient(EulerOracle(truth(), a)), seq());
    ASSERT_FALSE(e.gimbal_lock) << Describe(a);
    ASSERT_TRUE(AngleNear(e.angles[0], a[0], kAngleTol)) << "a1 of " << Describe(a);
    ASSERT_NEAR(e.angles[1], a[1], kAngleTol) << "a2 of " << Describe(a);
    ASSERT_TRUE(AngleNear(e.angles[2], a[2], kAngleTol)) << "a3 of " << Describe(a);
  }
}

// Eigen's eulerAngles (its own ranges): our FromEuler of its angles gives the matrix back,
// and our ToEuler's angles give the same rotation as its angles.
TEST_P(EulerSequenceTest, AgreesWithEigenEulerAnglesAsRotations) {
  SeededRandom rng(304);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Eigen::Quaterniond q = ToEigen(rng.Rotation());
    const Eigen::Matrix3d m = q.toRotationMatrix();
    const std::array<double, 3> eigen_angles = EigenEulerAngles(truth(), m);
    ASSERT_TRUE(QuatNear(MustFromEuler(eigen_angles), q, kOracleTol))
        << "Eigen's angles " << Describe(eigen_angles);
    const EulerResult e = ToEuler(ToOrient(q), seq());
    ASSERT_TRUE(
        QuatNear(EulerOracle(truth(), e.angles), EulerOracle(truth(), eigen_angles), kOracleTol))
        << "ours " << Describe(e.angles) << ", Eigen's " << Describe(eigen_angles);
  }
}

TEST_P(EulerSequenceTest, NegatedQuaternionGivesTheSameAngles) {
  SeededRandom rng(305);
  for (int i = 0; i < kRandomSamples; ++i) {
    const std::array<double, 3> a = CanonicalAngles(rng, kSingularMargin);
    const Quaternion q = ToOrient(EulerOracle(truth(), a));
    const Quaternion m = Quaternion::FromUnitWxyzUnchecked(-q.w(), -q.x(), -q.y(), -q.z());
    const EulerResult eq = ToEuler(q, seq()), em = ToEuler(m, seq());
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(AngleNear(eq.angles[k], em.angles[k], kAngleTol));
  }
}

TEST_P(EulerSequenceTest, IdentityGivesZeroAngles) {
  for (const Quaternion& q :
       {Quaternion(), Quaternion::FromUnitWxyzUnchecked(-1, 0, 0, 0)}) {  // w = ±1
    const EulerResult e = ToEuler(q, seq());
    EXPECT_TRUE(testing::ArrayNear(e.angles, {0, 0, 0}, kRoundTripTol)) << Describe(q);
    // For proper sequences the identity is at a2 = 0: locked.
    EXPECT_EQ(e.gimbal_lock, proper()) << Describe(q);
  }
}

// Gimbal lock exactly at the singular value: flagged, third angle exactly 0, rotation kept.
TEST_P(EulerSequenceTest, GimbalLockSetsThirdAngleToZero) {
  SeededRandom rng(306);
  for (double singular : SingularValues()) {
    SCOPED_TRACE(::testing::Message() << "middle angle " << singular);
    for (int i = 0; i < kLockSamples; ++i) {
      const std::array<double, 3> a = {rng.Uniform(-M_PI, M_PI), singular,
                                       rng.Uniform(-M_PI, M_PI)};
      for (const Quaternion& q : {ToOrient(EulerOracle(truth(), a)), MustFromEuler(a)}) {
        const EulerResult e = ToEuler(q, seq());
        ASSERT_TRUE(e.gimbal_lock)
            << "not flagged: angles in " << Describe(a) << ", out " << Describe(e.angles);
        ASSERT_EQ(e.angles[2], 0.0) << "angles in " << Describe(a);
        ASSERT_TRUE(InCanonicalRange(proper(), e.angles));
        ASSERT_NEAR(e.angles[1], singular, kGimbalLockTolerance);
        // The whole rotation went into the first angle.
        ASSERT_TRUE(QuatNear(EulerOracle(truth(), e.angles), q, kGimbalLockedRotationTol))
            << "angles in " << Describe(a) << ", out " << Describe(e.angles);
      }
    }
  }
}

// Inside the band (a tenth of kGimbalLockTolerance from singular) the sample is locked.
TEST_P(EulerSequenceTest, GimbalLockInsideBandIsFlagged) {
  SeededRandom rng(307);
  for (double singular : SingularValues()) {
    SCOPED_TRACE(::testing::Message() << "middle angle " << singular);
    for (int i = 0; i < kLockSamples; ++i) {
      const std::array<double, 3> a = {rng.Uniform(-M_PI, M_PI), Off(singular, kInsideBandOffset),
                                       rng.Uniform(-M_PI, M_PI)};
      const Quaternion q = ToOrient(EulerOracle(truth(), a));
      const EulerResult e = ToEuler(q, seq());
      ASSERT_TRUE(e.gimbal_lock) << "angles in " << Describe(a);
      ASSERT_EQ(e.angles[2], 0.0);
      ASSERT_TRUE(QuatNear(EulerOracle(truth(), e.angles), q, kGimbalLockedRotationTol));
    }
  }
}

// 1e-8 rad off (100 times the band) is not locked; scipy's 1e-7 band would lock it.
TEST_P(EulerSequenceTest, JustOutsideBandIsNotFlagged) {
  SeededRandom rng(308);
  for (double singular : SingularValues()) {
    SCOPED_TRACE(::testing::Message() << "middle angle " << singular);
    for (int i = 0; i < kLockSamples; ++i) {
      const std::array<double, 3> a = {rng.Uniform(-M_PI, M_PI),
                                       Off(singular, kJustOutsideBandOffset),
                                       rng.Uniform(-M_PI, M_PI)};
      const Quaternion q = ToOrient(EulerOracle(truth(), a));
      const EulerResult e = ToEuler(q, seq());
      ASSERT_FALSE(e.gimbal_lock) << "angles in " << Describe(a);
      ASSERT_TRUE(QuatNear(EulerOracle(truth(), e.angles), q, kRoundTripTol))
          << "angles in " << Describe(a) << ", out " << Describe(e.angles);
    }
  }
}

// docs/conventions.md §3: 1e-6 rad off the singularity is not locked and round-trips to 1e-12, and
// the middle angle itself is accurate (the direct method is well conditioned there).
TEST_P(EulerSequenceTest, NearGimbalLockRoundTripsToRounding) {
  SeededRandom rng(309);
  for (double singular : SingularValues()) {
    SCOPED_TRACE(::testing::Message() << "middle angle " << singular);
    for (int i = 0; i < kLockSamples; ++i) {
      const std::array<double, 3> a = {rng.Uniform(-M_PI, M_PI), Off(singular, kNearSingularOffset),
                                       rng.Uniform(-M_PI, M_PI)};
      for (const Quaternion& q : {ToOrient(EulerOracle(truth(), a)), MustFromEuler(a)}) {
        const EulerResult e = ToEuler(q, seq());
        ASSERT_FALSE(e.gimbal_lock) << "angles in " << Describe(a);
        ASSERT_TRUE(InCanonicalRange(proper(), e.angles));
        ASSERT_NEAR(e.angles[1], a[1], kMiddleAngleTol) << "angles in " << Describe(a);
        ASSERT_TRUE(QuatNear(EulerOracle(truth(), e.angles), q, kRoundTripTol))
            << "angles in " << Describe(a) << ", out " << Describe(e.angles);
        ASSERT_TRUE(QuatNear(MustFromEuler(e.angles), q, kRoundTripTol))
            << "angles in " << Describe(a) << ", out " << Describe(e.angles);
      }
    }
  }
}

// Exact half turns about each coordinate axis, with every pattern of signed zeros and both
// quaternion signs: the output is canonical, and an angle of ±π always comes out as +π.
TEST_P(EulerSequenceTest, HalfTurnsGivePlusPiNeverMinusPi) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int zeros = 0; zeros < 16; ++zeros) {
      for (double sign : {1.0, -1.0}) {
        std::array<double, 4> wxyz;
        for (int k = 0; k < 4; ++k) wxyz[k] = (zeros >> k) & 1 ? -0.0 : 0.0;
        wxyz[1 + axis] = sign;
        const Quaternion q = Quaternion::FromUnitWxyzUnchecked(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
        SCOPED_TRACE(Describe(q));
        const EulerResult e = ToEuler(q, seq());
        ASSERT_TRUE(InCanonicalRange(proper(), e.angles)) << Describe(e.angles);
        for (int k : {0, 2}) {
          ASSERT_FALSE(e.angles[k] < -M_PI + kHalfTurnSlack)
              << "a" << k + 1 << " is −π in " << Describe(e.angles);
        }
        ASSERT_EQ(e.gimbal_lock, proper()) << Describe(e.angles);
        ASSERT_TRUE(QuatNear(EulerOracle(truth(), e.angles), q, kRoundTripTol))
            << Describe(e.angles);
      }
    }
  }
}

// An input angle of −π comes out in (−π, π], i.e. as π to rounding (the exact case, where
// the output is ±π exactly, is HalfTurnsGivePlusPiNeverMinusPi).
TEST_P(EulerSequenceTest, MinusPiInputComesOutInHalfOpenRange) {
  const double a2 = proper() ? 1.0 : 0.5;  // far from singular
  for (const std::array<double, 3>& a :
       {std::array<double, 3>{-M_PI, a2, 0.25}, std::array<double, 3>{0.25, a2, -M_PI}}) {
    const EulerResult e = ToEuler(MustFromEuler(a), seq());
    SCOPED_TRACE(Describe(e.angles));
    ASSERT_TRUE(InCanonicalRange(proper(), e.angles));
    ASSERT_TRUE(testing::AngleNear(e.angles[0], a[0], kAngleTol));
    ASSERT_TRUE(testing::AngleNear(e.angles[2], a[2], kAngleTol));
    ASSERT_NEAR(e.angles[1], a2, kAngleTol);
  }
}

// The edges of the middle angle's range are reached (and not exceeded) by its extremes.
TEST_P(EulerSequenceTest, MiddleAngleReachesItsRangeEdges) {
  for (double singular : SingularValues()) {
    const EulerResult e = ToEuler(MustFromEuler({0.4, singular, 0}), seq());
    EXPECT_TRUE(InCanonicalRange(proper(), e.angles)) << Describe(e.angles);
    EXPECT_NEAR(e.angles[1], singular, kGimbalLockTolerance);
  }
}

// ---------------------------------------------------------------------------------------
// Fixed cases for intrinsic ZYX (yaw, pitch, roll).
// ---------------------------------------------------------------------------------------

TEST(ToEuler, YawHalfTurnIsPlusPi) {
  const EulerSequence zyx = *EulerSequence::Parse("ZYX");
  for (double z : {1.0, -1.0}) {
    const EulerResult e = ToEuler(Quaternion::FromUnitWxyzUnchecked(0, 0, 0, z), zyx);
    EXPECT_TRUE(testing::ArrayNear(e.angles, {M_PI, 0, 0}, kRoundTripTol)) << Describe(e.angles);
    EXPECT_FALSE(e.gimbal_lock);
  }
  const EulerResult roll = ToEuler(Quaternion::FromUnitWxyzUnchecked(0, 1, 0, 0), zyx);
  EXPECT_TRUE(testing::ArrayNear(roll.angles, {0, 0, M_PI}, kRoundTripTol))
      << Describe(roll.angles);
}

TEST(ToEuler, PitchQuarterTurnLocksIntoYaw) {
  const EulerSequence zyx = *EulerSequence::Parse("ZYX");
  // Rz(0.3)·Ry(π/2)·Rx(0.2) = Rz(0.1)·Ry(π/2): yaw − roll goes into yaw.
  const EulerResult e =
      ToEuler(ToOrient(EulerOracle(ParseTestSequence("ZYX"), 0.3, M_PI / 2, 0.2)), zyx);
  EXPECT_TRUE(e.gimbal_lock);
  EXPECT_EQ(e.angles[2], 0.0);
  EXPECT_NEAR(e.angles[0], 0.1, kGimbalLockedRotationTol);
  EXPECT_NEAR(e.angles[1], M_PI / 2, kGimbalLockTolerance);
}

// ---------------------------------------------------------------------------------------
// The seed's formula (docs/conventions.md §6): rpy, intrinsic ZYX, both directions.
// ---------------------------------------------------------------------------------------

// w, x, y, z of roll φ, pitch θ, yaw ψ, exactly as §6 writes it.
std::array<double, 4> SeedFormulaQuaternion(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

// roll, pitch, yaw of a unit quaternion, exactly as §6 writes it (asin clamped).
std::array<double, 3> SeedFormulaAngles(const Quaternion& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  return {roll, pitch, yaw};
}

struct SeedVector {
  std::array<double, 3> rpy_deg;
  std::array<double, 4> wxyz;  // the formula's value, to 17 digits
};

// Computed once from §6 with 17 significant digits (also scipy's
// Rotation.from_euler("ZYX", [yaw, pitch, roll], degrees=True) up to sign).
const SeedVector kSeedVectors[] = {
    {{10, 20, 30},
     {0.95154852464378847, 0.038134576474850149, 0.18930785741199999, 0.23929833774473031}},
    {{-45, 60, 135},
     {0.12940952255126048, -0.55360317934095893, -0.1294095225512604, 0.81242222444347978}},
    {{170, -80, -170},
     {0.64372388381475865, 0.010701662255269688, -0.76510816899075873, -0.010701662255269674}},
    {{90, 45, -90},
     {0.27059805007309856, 0.65328148243818829, -0.27059805007309834, -0.65328148243818829}},
};

double Rad(double deg) { return deg * M_PI / 180; }

TEST(SeedFormula, FromEulerMatchesTestVectors) {
  const EulerSequence zyx = *EulerSequence::Parse("ZYX");
  for (const SeedVector& v : kSeedVectors) {
    SCOPED_TRACE(Describe(v.rpy_deg));
    const double roll = Rad(v.rpy_deg[0]), pitch = Rad(v.rpy_deg[1]), yaw = Rad(v.rpy_deg[2]);
    absl::StatusOr<Quaternion> q = FromEuler(zyx, yaw, pitch, roll);  // ZYX lists yaw first
    ASSERT_THAT(q, IsOk());
    // These vectors all have w > 0, so the canonical quaternion equals them componentwise.
    EXPECT_TRUE(testing::QuatComponentsNear(
        *q, Quaternion::FromUnitWxyzUnchecked(v.wxyz[0], v.wxyz[1], v.wxyz[2], v.wxyz[3]),
        testing::kElementTol));
  }
}

TEST(SeedFormula, ToEulerMatchesTestVectors) {
  const EulerSequence zyx = *EulerSequence::Parse("ZYX");
  for (const SeedVector& v : kSeedVectors) {
    SCOPED_TRACE(Describe(v.rpy_deg));
    const EulerResult e =
        ToEuler(Quaternion::FromUnitWxyzUnchecked(v.wxyz[0], v.wxyz[1], v.wxyz[2], v.wxyz[3]), zyx);
    EXPECT_NEAR(e.angles[0], Rad(v.rpy_deg[2]), kAngleTol);  // yaw
    EXPECT_NEAR(e.angles[1], Rad(v.rpy_deg[1]), kAngleTol);  // pitch
    EXPECT_NEAR(e.angles[2], Rad(v.rpy_deg[0]), kAngleTol);  // roll
  }
}

TEST(SeedFormula, QuaternionDirectionAgreesOnRandomAngles) {
  const EulerSequence zyx = *EulerSequence::Parse("ZYX");
  SeededRandom rng(310);
  for (int i = 0; i < kRandomSamples; ++i) {
    const double roll = rng.Uniform(-M_PI, M_PI), pitch = rng.Uniform(-M_PI / 2, M_PI / 2),
                 yaw = rng.Uniform(-M_PI, M_PI);
    const std::array<double, 4> f = SeedFormulaQuaternion(roll, pitch, yaw);
    absl::StatusOr<Quaternion> q = FromEuler(zyx, yaw, pitch, roll);
    ASSERT_THAT(q, IsOk());
    ASSERT_TRUE(QuatNear(*q, Quaternion::FromUnitWxyzUnchecked(f[0], f[1], f[2], f[3]), kOracleTol))
        << "rpy " << roll << " " << pitch << " " << yaw;
  }
}

// Compared as angles where the formula's asin is well conditioned (|pitch| ≤ 80°).
TEST(SeedFormula, AnglesDirectionAgreesOnRandomRotations) {
  const EulerSequence zyx = *EulerSequence::Parse("ZYX");
  SeededRandom rng(311);
  int checked = 0;
  while (checked < kRandomSamples) {
    const Quaternion q = rng.Rotation().Canonical();
    const std::array<double, 3> f = SeedFormulaAngles(q);
    if (std::abs(f[1]) > Rad(80)) continue;
    ++checked;
    const EulerResult e = ToEuler(q, zyx);
    ASSERT_TRUE(AngleNear(e.angles[0], f[2], kAngleTol)) << "yaw of " << Describe(q);
    ASSERT_NEAR(e.angles[1], f[1], kAngleTol) << "pitch of " << Describe(q);
    ASSERT_TRUE(AngleNear(e.angles[2], f[0], kAngleTol)) << "roll of " << Describe(q);
  }
}

}  // namespace
}  // namespace orient

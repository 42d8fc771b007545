// Tests for orient/core/quaternion.h: construction and validation (docs/conventions.md §4), the
// canonical sign (§3), the Hamilton product and rotation of vectors against Eigen.
#include "orient/core/quaternion.h"

#include <array>
#include <cmath>
#include <limits>

#include "Eigen/Geometry"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/matchers.h"
#include "tests/testing/oracle.h"
#include "tests/testing/random.h"

namespace orient {
namespace {

using ::orient::testing::Describe;
using ::orient::testing::IsCanonicalUnitQuaternion;
using ::orient::testing::IsOk;
using ::orient::testing::kElementTol;
using ::orient::testing::kOracleTol;
using ::orient::testing::kRandomSamples;
using ::orient::testing::kUnitTol;
using ::orient::testing::QuatComponentsNear;
using ::orient::testing::QuatNear;
using ::orient::testing::SeededRandom;
using ::orient::testing::StatusIs;
using ::orient::testing::ToEigen;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Quaternion Q(double w, double x, double y, double z) {
  absl::StatusOr<Quaternion> q = Quaternion::FromWxyz(w, x, y, z);
  EXPECT_THAT(q, IsOk());
  return q.ok() ? *q : Quaternion();
}

Quaternion AboutZ(double angle) { return Q(std::cos(angle / 2), 0, 0, std::sin(angle / 2)); }

TEST(Quaternion, DefaultIsIdentity) {
  const Quaternion q;
  EXPECT_EQ(q.wxyz(), (std::array<double, 4>{1, 0, 0, 0}));
}

TEST(QuaternionFromWxyz, NormalisesAndKeepsOrder) {
  absl::StatusOr<Quaternion> q = Quaternion::FromWxyz(1, 2, 3, 4);
  ASSERT_THAT(q, IsOk());
  const double n = std::sqrt(30.0);
  EXPECT_TRUE(QuatComponentsNear(*q, Quaternion::FromUnitWxyzUnchecked(1 / n, 2 / n, 3 / n, 4 / n),
                                 kElementTol));
}

TEST(QuaternionFromWxyz, KeepsTheSignAsGiven) {
  absl::StatusOr<Quaternion> q = Quaternion::FromWxyz(-2, 0, 0, 0);
  ASSERT_THAT(q, IsOk());
  EXPECT_EQ(q->w(), -1.0);
  absl::StatusOr<Quaternion> r = Quaternion::FromWxyz(-0.5, 0.5, -0.5, 0.5);
  ASSERT_THAT(r, IsOk());
  EXPECT_TRUE(
      QuatComponentsNear(*r, Quaternion::FromUnitWxyzUnchecked(-0.5, 0.5, -0.5, 0.5), kElementTol));
}

TEST(QuaternionFromXyzw, TakesTheScalarLast) {
  absl::StatusOr<Quaternion> q = Quaternion::FromXyzw(1, 2, 3, 4);
  ASSERT_THAT(q, IsOk());
  const double n = std::sqrt(30.0);
  EXPECT_NEAR(q->w(), 4 / n, kElementTol);
  EXPECT_NEAR(q->x(), 1 / n, kElementTol);
  EXPECT_NEAR(q->y(), 2 / n, kElementTol);
  EXPECT_NEAR(q->z(), 3 / n, kElementTol);
  EXPECT_TRUE(testing::ArrayNear(q->xyzw(), {1 / n, 2 / n, 3 / n, 4 / n}, kElementTol));
  EXPECT_TRUE(testing::ArrayNear(q->wxyz(), {4 / n, 1 / n, 2 / n, 3 / n}, kElementTol));
}

TEST(QuaternionFromWxyz, RejectsNaNAndInfinityInEveryPosition) {
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int i = 0; i < 4; ++i) {
      std::array<double, 4> v = {0.5, 0.5, 0.5, 0.5};
      v[i] = bad;
      SCOPED_TRACE(Describe(v));
      EXPECT_THAT(Quaternion::FromWxyz(v[0], v[1], v[2], v[3]),
                  StatusIs(absl::StatusCode::kInvalidArgument));
      EXPECT_THAT(Quaternion::FromXyzw(v[0], v[1], v[2], v[3]),
                  StatusIs(absl::StatusCode::kInvalidArgument));
    }
  }
}

TEST(QuaternionFromWxyz, RejectsNormBelowMinimumNamingTheNorm) {
  EXPECT_THAT(Quaternion::FromWxyz(0, 0, 0, 0),
              StatusIs(absl::StatusCode::kInvalidArgument, "norm"));
  EXPECT_THAT(Quaternion::FromWxyz(5e-10, 0, 0, 0),
              StatusIs(absl::StatusCode::kInvalidArgument, "norm"));
  EXPECT_THAT(Quaternion::FromXyzw(0, 3e-10, 0, 4e-10),
              StatusIs(absl::StatusCode::kInvalidArgument, "norm"));
  EXPECT_THAT(Quaternion::FromWxyz(1e-200, -1e-200, 0, 0),
              StatusIs(absl::StatusCode::kInvalidArgument, "norm"));
}

TEST(QuaternionFromWxyz, NormalisesSmallNormAboveMinimum) {
  EXPECT_EQ(kMinQuaternionNorm, 1e-9);  // docs/conventions.md §4
  absl::StatusOr<Quaternion> q = Quaternion::FromWxyz(1e-8, 0, 0, 0);
  ASSERT_THAT(q, IsOk());
  EXPECT_TRUE(QuatComponentsNear(*q, Quaternion(), kElementTol));
  absl::StatusOr<Quaternion> r = Quaternion::FromWxyz(0, 6e-9, 0, -8e-9);
  ASSERT_THAT(r, IsOk());
  EXPECT_TRUE(
      QuatComponentsNear(*r, Quaternion::FromUnitWxyzUnchecked(0, 0.6, 0, -0.8), kElementTol));
}

// §4: "any other finite quaternion is normalised", including ones whose squared norm
// overflows a double.
TEST(QuaternionFromWxyz, NormalisesLargeFiniteValues) {
  absl::StatusOr<Quaternion> q = Quaternion::FromWxyz(3e200, 0, 4e200, 0);
  ASSERT_THAT(q, IsOk());
  EXPECT_TRUE(
      QuatComponentsNear(*q, Quaternion::FromUnitWxyzUnchecked(0.6, 0, 0.8, 0), kElementTol));
}

TEST(QuaternionCanonical, FlipsNegativeScalar) {
  EXPECT_TRUE(QuatComponentsNear(Q(-1, 0, 0, 0).Canonical(), Q(1, 0, 0, 0), 0));
  EXPECT_TRUE(QuatComponentsNear(Q(-0.5, 0.5, -0.5, 0.5).Canonical(), Q(0.5, -0.5, 0.5, -0.5), 0));
}

TEST(QuaternionCanonical, KeepsPositiveScalar) {
  EXPECT_TRUE(
      QuatComponentsNear(Q(0.5, -0.5, -0.5, -0.5).Canonical(), Q(0.5, -0.5, -0.5, -0.5), 0));
}

TEST(QuaternionCanonical, ZeroScalarMakesFirstNonZeroVectorComponentPositive) {
  EXPECT_TRUE(QuatComponentsNear(Q(0, -1, 0, 0).Canonical(), Q(0, 1, 0, 0), 0));
  EXPECT_TRUE(QuatComponentsNear(Q(0, 0, -1, 0).Canonical(), Q(0, 0, 1, 0), 0));
  EXPECT_TRUE(QuatComponentsNear(Q(0, 0, 0, -1).Canonical(), Q(0, 0, 0, 1), 0));
  EXPECT_TRUE(QuatComponentsNear(Q(0, -0.6, 0.8, 0).Canonical(), Q(0, 0.6, -0.8, 0), 0));
  EXPECT_TRUE(QuatComponentsNear(Q(0, 0.6, -0.8, 0).Canonical(), Q(0, 0.6, -0.8, 0), 0));
  EXPECT_TRUE(QuatComponentsNear(Q(0, 0, -0.6, 0.8).Canonical(), Q(0, 0, 0.6, -0.8), 0));
}

// Signed zeros: −0 is zero, so the first *non-zero* component decides.
TEST(QuaternionCanonical, NegativeZerosAreSkippedWhenChoosingTheSign) {
  const Quaternion q = Quaternion::FromUnitWxyzUnchecked(-0.0, -0.0, -0.6, 0.8);
  const Quaternion c = q.Canonical();
  EXPECT_TRUE(IsCanonicalUnitQuaternion(c)) << Describe(c);
  EXPECT_TRUE(QuatNear(c, q, 0));
  EXPECT_EQ(c.y(), 0.6);
  EXPECT_EQ(c.z(), -0.8);
}

TEST(QuaternionCanonical, RandomQuaternionsBecomeCanonicalAndKeepTheirRotation) {
  SeededRandom rng(101);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation();
    const Quaternion c = q.Canonical();
    ASSERT_TRUE(IsCanonicalUnitQuaternion(c)) << "input " << Describe(q);
    ASSERT_TRUE(QuatNear(c, q, 0)) << "Canonical() changed the rotation";
    ASSERT_TRUE(std::abs(c.w()) == std::abs(q.w()));
  }
}

TEST(QuaternionConjugate, IsTheInverse) {
  SeededRandom rng(102);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation();
    ASSERT_TRUE(QuatNear(q * q.Conjugate(), Quaternion(), kOracleTol));
    ASSERT_TRUE(QuatComponentsNear(
        q.Conjugate(), Quaternion::FromUnitWxyzUnchecked(q.w(), -q.x(), -q.y(), -q.z()), 0));
  }
}

// Hamilton convention: i·j = k, j·k = i, k·i = j, and i·j = −j·i.
TEST(QuaternionProduct, FollowsHamiltonConvention) {
  const Quaternion i = Q(0, 1, 0, 0), j = Q(0, 0, 1, 0), k = Q(0, 0, 0, 1);
  EXPECT_TRUE(QuatComponentsNear(i * j, k, kElementTol));
  EXPECT_TRUE(QuatComponentsNear(j * k, i, kElementTol));
  EXPECT_TRUE(QuatComponentsNear(k * i, j, kElementTol));
  EXPECT_TRUE(QuatComponentsNear(j * i, Q(0, 0, 0, -1), kElementTol));
  EXPECT_TRUE(QuatComponentsNear(i * i, Q(-1, 0, 0, 0), kElementTol));
}

TEST(QuaternionProduct, AgreesWithEigen) {
  SeededRandom rng(103);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion a = rng.Rotation(), b = rng.Rotation();
    const Eigen::Quaterniond e = ToEigen(a) * ToEigen(b);
    const Quaternion p = a * b;
    // Components, not only rotations: the product has a definite sign.
    ASSERT_TRUE(QuatComponentsNear(p, Quaternion::FromUnitWxyzUnchecked(e.w(), e.x(), e.y(), e.z()),
                                   kElementTol));
  }
}

// (a * b) rotates by b first, then by a: q_world_imu * q_imu_body = q_world_body.
TEST(QuaternionProduct, RotatesByRightFactorFirst) {
  SeededRandom rng(104);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion a = rng.Rotation(), b = rng.Rotation();
    const std::array<double, 3> v = rng.UnitVector();
    ASSERT_TRUE(testing::ArrayNear((a * b).Rotate(v), a.Rotate(b.Rotate(v)), kElementTol));
  }
}

// Active, body-to-world: a +90° turn about z takes body x to world y.
TEST(QuaternionRotate, QuarterTurnAboutZTakesXToY) {
  const Quaternion q = AboutZ(M_PI / 2);
  EXPECT_TRUE(testing::ArrayNear(q.Rotate({1, 0, 0}), {0, 1, 0}, kElementTol));
  EXPECT_TRUE(testing::ArrayNear(q.Rotate({0, 1, 0}), {-1, 0, 0}, kElementTol));
  EXPECT_TRUE(testing::ArrayNear(q.Rotate({0, 0, 1}), {0, 0, 1}, kElementTol));
}

TEST(QuaternionRotate, AgreesWithEigen) {
  SeededRandom rng(105);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation();
    const std::array<double, 3> v = rng.UnitVector();
    const Eigen::Vector3d e = ToEigen(q) * Eigen::Vector3d(v[0], v[1], v[2]);
    ASSERT_TRUE(testing::ArrayNear(q.Rotate(v), {e.x(), e.y(), e.z()}, kElementTol));
    // −q is the same rotation.
    const Quaternion m = Quaternion::FromUnitWxyzUnchecked(-q.w(), -q.x(), -q.y(), -q.z());
    ASSERT_TRUE(testing::ArrayNear(m.Rotate(v), {e.x(), e.y(), e.z()}, kElementTol));
  }
}

TEST(QuaternionDot, IsTheFourDimensionalDotProduct) {
  const Quaternion a = Q(1, 2, 3, 4), b = Q(-2, 1, 0.5, 3);
  const double expected =
      (1 * -2 + 2 * 1 + 3 * 0.5 + 4 * 3) / (std::sqrt(30.0) * std::sqrt(4 + 1 + 0.25 + 9));
  EXPECT_NEAR(a.Dot(b), expected, kElementTol);
}

TEST(QuaternionToString, NamesTheOrder) {
  EXPECT_THAT(Q(1, 0, 0, 0).ToString(), HasSubstr("(w, x, y, z)"));
}

TEST(AngleBetween, IsZeroForQAndMinusQ) {
  SeededRandom rng(106);
  for (int i = 0; i < 100; ++i) {
    const Quaternion q = rng.Rotation();
    const Quaternion m = Quaternion::FromUnitWxyzUnchecked(-q.w(), -q.x(), -q.y(), -q.z());
    ASSERT_NEAR(AngleBetween(q, m), 0, kOracleTol);
    ASSERT_NEAR(AngleBetween(q, q), 0, kOracleTol);
  }
}

TEST(AngleBetween, IsTheAngleOfTheRelativeRotationInZeroToPi) {
  for (double angle : {0.1, 1.0, M_PI / 2, 2.5, M_PI - 1e-6, M_PI}) {
    SCOPED_TRACE(angle);
    EXPECT_NEAR(AngleBetween(Quaternion(), AboutZ(angle)), angle, kOracleTol);
    EXPECT_NEAR(AngleBetween(AboutZ(0.3), AboutZ(0.3 + angle)), angle, kOracleTol);
  }
  // 3π/2 one way is π/2 the other way.
  EXPECT_NEAR(AngleBetween(Quaternion(), AboutZ(1.5 * M_PI)), M_PI / 2, kOracleTol);
  EXPECT_NEAR(AngleBetween(Quaternion(), AboutZ(-0.7)), 0.7, kOracleTol);
}

// STYLE.md's edge case "1e-8 rotations": an acos of the dot product would return 0 here
// (cos(5e-9) rounds to 1); the angle must be resolved to rounding.
TEST(AngleBetween, ResolvesTinyRotations) {
  for (double angle : {1e-8, 1e-12}) {
    SCOPED_TRACE(angle);
    const Quaternion q =
        Quaternion::FromUnitWxyzUnchecked(std::cos(angle / 2), 0, std::sin(angle / 2), 0);
    EXPECT_NEAR(AngleBetween(Quaternion(), q), angle, angle * 1e-6);
  }
}

}  // namespace
}  // namespace orient

// Tests for orient/core/axis_angle.h: axis–angle, rotation vector and MRP against Eigen's
// AngleAxis, their output ranges (docs/conventions.md §3) and their invalid inputs (§4).
#include "orient/core/axis_angle.h"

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

using ::orient::testing::ArrayNear;
using ::orient::testing::Describe;
using ::orient::testing::IsOk;
using ::orient::testing::kElementTol;
using ::orient::testing::kOracleTol;
using ::orient::testing::kRandomSamples;
using ::orient::testing::kRoundTripTol;
using ::orient::testing::kUnitTol;
using ::orient::testing::QuatNear;
using ::orient::testing::SeededRandom;
using ::orient::testing::StatusIs;
using ::orient::testing::ToEigen;
using ::orient::testing::ToOrient;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// A tiny rotation keeps its relative accuracy (STYLE.md's "1e-8 rotations").
constexpr double kTinyAngle = 1e-8;
constexpr double kTinyRelativeTol = 1e-9;

Eigen::Vector3d V(const std::array<double, 3>& a) { return Eigen::Vector3d(a[0], a[1], a[2]); }

double Norm(const std::array<double, 3>& a) { return V(a).norm(); }

Quaternion Must(const absl::StatusOr<Quaternion>& q) {
  EXPECT_THAT(q, IsOk());
  return q.ok() ? *q : Quaternion();
}

// ------------------------------- AxisAngle ------------------------------------------------

TEST(AxisAngleToQuaternion, AgreesWithEigenAngleAxis) {
  SeededRandom rng(401);
  for (int i = 0; i < kRandomSamples; ++i) {
    std::array<double, 3> axis = rng.UnitVector();
    const double scale = rng.Uniform(0.01, 100);  // the axis need not be unit
    for (double& c : axis) c *= scale;
    const double angle = rng.Uniform(-2 * M_PI, 2 * M_PI);
    const Quaternion q = Must(AxisAngle{axis, angle}.ToQuaternion());
    ASSERT_TRUE(
        QuatNear(q, Eigen::Quaterniond(Eigen::AngleAxisd(angle, V(axis).normalized())), kOracleTol))
        << "axis " << Describe(axis) << " angle " << angle;
  }
}

TEST(AxisAngleToQuaternion, NormalisesTheAxis) {
  const Quaternion q = Must(AxisAngle{{0, 0, 2}, M_PI / 2}.ToQuaternion());
  EXPECT_TRUE(QuatNear(q, Quaternion::FromUnitWxyzUnchecked(std::sqrt(0.5), 0, 0, std::sqrt(0.5)),
                       kOracleTol));
}

// "The axis need not be unit": any non-zero finite length, even one whose square under- or
// overflows a double.
TEST(AxisAngleToQuaternion, AcceptsAnyNonZeroFiniteAxisLength) {
  const Eigen::Quaterniond about_x(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond about_xy(Eigen::AngleAxisd(1.0, Eigen::Vector3d(1, 1, 0).normalized()));
  EXPECT_TRUE(QuatNear(Must(AxisAngle{{1e-170, 0, 0}, 1.0}.ToQuaternion()), about_x, kOracleTol));
  EXPECT_TRUE(
      QuatNear(Must(AxisAngle{{1e300, 1e300, 0}, 1.0}.ToQuaternion()), about_xy, kOracleTol));
}

TEST(AxisAngleToQuaternion, ZeroAxisWithNonZeroAngleIsAnError) {
  for (double angle : {0.5, -1e-3, M_PI}) {
    EXPECT_THAT(AxisAngle({{0, 0, 0}, angle}).ToQuaternion(),
                StatusIs(absl::StatusCode::kInvalidArgument, "axis"))
        << angle;
  }
}

TEST(AxisAngleToQuaternion, ZeroAxisWithZeroAngleIsIdentity) {
  const Quaternion q = Must(AxisAngle{{0, 0, 0}, 0}.ToQuaternion());
  EXPECT_TRUE(QuatNear(q, Quaternion(), 0));
}

TEST(AxisAngleToQuaternion, RejectsNaNAndInfinity) {
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int i = 0; i < 4; ++i) {
      std::array<double, 4> v = {0, 0, 1, 0.5};
      v[i] = bad;
      SCOPED_TRACE(Describe(v));
      EXPECT_THAT(AxisAngle({{v[0], v[1], v[2]}, v[3]}).ToQuaternion(),
                  StatusIs(absl::StatusCode::kInvalidArgument));
    }
  }
}

TEST(AxisAngleFromQuaternion, AgreesWithEigenAndIsInRange) {
  SeededRandom rng(402);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation();
    const AxisAngle a = AxisAngle::FromQuaternion(q);
    ASSERT_NEAR(Norm(a.axis), 1, kUnitTol) << Describe(a.axis);
    ASSERT_GE(a.angle, 0);
    ASSERT_LE(a.angle, M_PI);
    ASSERT_TRUE(
        QuatNear(Eigen::Quaterniond(Eigen::AngleAxisd(a.angle, V(a.axis))), q, kRoundTripTol));
    const Eigen::AngleAxisd e(ToEigen(q));  // Eigen's angle is in [0, π] too
    ASSERT_NEAR(a.angle, e.angle(), kOracleTol);
    ASSERT_TRUE(ArrayNear(a.axis, {e.axis().x(), e.axis().y(), e.axis().z()}, kOracleTol));
  }
}

TEST(AxisAngleFromQuaternion, IdentityGivesAxisXAngleZero) {
  for (const Quaternion& q : {Quaternion(), Quaternion::FromUnitWxyzUnchecked(-1, 0, 0, 0)}) {
    const AxisAngle a = AxisAngle::FromQuaternion(q);
    EXPECT_EQ(a.axis, (std::array<double, 3>{1, 0, 0})) << Describe(q);
    EXPECT_EQ(a.angle, 0.0) << Describe(q);
  }
}

TEST(AxisAngleFromQuaternion, TinyRotationKeepsRelativeAccuracy) {
  SeededRandom rng(403);
  for (int i = 0; i < 200; ++i) {
    const std::array<double, 3> axis = rng.UnitVector();
    const Quaternion q = ToOrient(Eigen::Quaterniond(Eigen::AngleAxisd(kTinyAngle, V(axis))));
    const AxisAngle a = AxisAngle::FromQuaternion(q);
    ASSERT_NEAR(a.angle, kTinyAngle, kTinyAngle * kTinyRelativeTol);
    ASSERT_TRUE(ArrayNear(a.axis, axis, kElementTol));
  }
}

TEST(AxisAngleFromQuaternion, HalfTurnHasAnglePi) {
  SeededRandom rng(404);
  for (int i = 0; i < 200; ++i) {
    const std::array<double, 3> axis = rng.UnitVector();
    const AxisAngle a =
        AxisAngle::FromQuaternion(Quaternion::FromUnitWxyzUnchecked(0, axis[0], axis[1], axis[2]));
    ASSERT_NEAR(a.angle, M_PI, kElementTol);
    ASSERT_LE(a.angle, M_PI);
    ASSERT_NEAR(std::abs(V(a.axis).dot(V(axis))), 1, kElementTol);
  }
}

// An angle above π comes out as the shorter turn about the opposite axis.
TEST(AxisAngleFromQuaternion, LongTurnComesOutAsShortTurnAboutOppositeAxis) {
  const Quaternion q = Must(AxisAngle{{0, 1, 0}, 1.5 * M_PI}.ToQuaternion());
  const AxisAngle a = AxisAngle::FromQuaternion(q);
  EXPECT_NEAR(a.angle, M_PI / 2, kOracleTol);
  EXPECT_TRUE(ArrayNear(a.axis, {0, -1, 0}, kOracleTol));
}

TEST(AxisAngle, RoundTripsRandomRotations) {
  SeededRandom rng(405);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation();
    ASSERT_TRUE(QuatNear(Must(AxisAngle::FromQuaternion(q).ToQuaternion()), q, kRoundTripTol));
  }
}

// ------------------------------- RotationVector -------------------------------------------

TEST(RotationVectorToQuaternion, AgreesWithEigenAngleAxis) {
  SeededRandom rng(406);
  for (int i = 0; i < kRandomSamples; ++i) {
    const std::array<double, 3> axis = rng.UnitVector();
    const double angle = rng.Uniform(0, 3 * M_PI);  // |v| > π is accepted too
    const std::array<double, 3> v = {axis[0] * angle, axis[1] * angle, axis[2] * angle};
    const Quaternion q = Must(RotationVector{v}.ToQuaternion());
    ASSERT_TRUE(QuatNear(q, Eigen::Quaterniond(Eigen::AngleAxisd(angle, V(axis))), kOracleTol))
        << Describe(v);
  }
}

TEST(RotationVectorToQuaternion, ZeroIsIdentity) {
  EXPECT_TRUE(QuatNear(Must(RotationVector{{0, 0, 0}}.ToQuaternion()), Quaternion(), 0));
}

TEST(RotationVectorToQuaternion, TinyVectorKeepsRelativeAccuracy) {
  const Quaternion q = Must(RotationVector{{0, 0, kTinyAngle}}.ToQuaternion());
  EXPECT_NEAR(q.z(), kTinyAngle / 2, kTinyAngle * kTinyRelativeTol);
  EXPECT_NEAR(AngleBetween(q, Quaternion()), kTinyAngle, kTinyAngle * kTinyRelativeTol);
}

TEST(RotationVectorToQuaternion, RejectsNaNAndInfinity) {
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int i = 0; i < 3; ++i) {
      std::array<double, 3> v = {0.1, 0.2, 0.3};
      v[i] = bad;
      EXPECT_THAT(RotationVector{v}.ToQuaternion(), StatusIs(absl::StatusCode::kInvalidArgument))
          << Describe(v);
    }
  }
}

TEST(RotationVectorFromQuaternion, IsAxisTimesAngleInRange) {
  SeededRandom rng(407);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation();
    const RotationVector r = RotationVector::FromQuaternion(q);
    ASSERT_LE(Norm(r.v), M_PI);
    const Eigen::AngleAxisd e(ToEigen(q));
    const Eigen::Vector3d expected = e.axis() * e.angle();
    ASSERT_TRUE(ArrayNear(r.v, {expected.x(), expected.y(), expected.z()}, kOracleTol));
    ASSERT_TRUE(QuatNear(Must(r.ToQuaternion()), q, kRoundTripTol));
  }
}

TEST(RotationVectorFromQuaternion, IdentityIsZero) {
  for (const Quaternion& q : {Quaternion(), Quaternion::FromUnitWxyzUnchecked(-1, 0, 0, 0)}) {
    EXPECT_EQ(Norm(RotationVector::FromQuaternion(q).v), 0.0) << Describe(q);
  }
}

TEST(RotationVectorFromQuaternion, TinyRotationKeepsRelativeAccuracy) {
  const Quaternion q =
      Quaternion::FromUnitWxyzUnchecked(std::cos(kTinyAngle / 2), 0, std::sin(kTinyAngle / 2), 0);
  const RotationVector r = RotationVector::FromQuaternion(q);
  EXPECT_NEAR(r.v[1], kTinyAngle, kTinyAngle * kTinyRelativeTol);
  EXPECT_EQ(r.v[0], 0.0);
  EXPECT_EQ(r.v[2], 0.0);
}

TEST(RotationVectorFromQuaternion, HalfTurnHasLengthPi) {
  const RotationVector r =
      RotationVector::FromQuaternion(Quaternion::FromUnitWxyzUnchecked(0, 0, 0, -1));
  EXPECT_NEAR(Norm(r.v), M_PI, kElementTol);
  EXPECT_LE(Norm(r.v), M_PI * (1 + kUnitTol));
  EXPECT_NEAR(std::abs(r.v[2]), M_PI, kElementTol);
}

// ------------------------------- Mrp ------------------------------------------------------

TEST(MrpToQuaternion, AgreesWithAxisTimesTanQuarterAngle) {
  SeededRandom rng(408);
  for (int i = 0; i < kRandomSamples; ++i) {
    const std::array<double, 3> axis = rng.UnitVector();
    const double angle = rng.Uniform(0, 2 * M_PI - 1e-3);
    const double t = std::tan(angle / 4);
    const Mrp p{{axis[0] * t, axis[1] * t, axis[2] * t}};
    ASSERT_TRUE(QuatNear(Must(p.ToQuaternion()),
                         Eigen::Quaterniond(Eigen::AngleAxisd(angle, V(axis))), kOracleTol))
        << Describe(p.p);
  }
}

// −p/|p|² (the longer set, |p| > 1) is the same rotation.
TEST(MrpToQuaternion, ShadowSetIsTheSameRotation) {
  SeededRandom rng(409);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Mrp p = Mrp::FromQuaternion(rng.Rotation());
    const double n2 = Norm(p.p) * Norm(p.p);
    if (n2 == 0) continue;
    const Mrp shadow{{-p.p[0] / n2, -p.p[1] / n2, -p.p[2] / n2}};
    ASSERT_TRUE(QuatNear(Must(shadow.ToQuaternion()), Must(p.ToQuaternion()), kRoundTripTol));
  }
}

// "Any finite p is valid": a very long p is a turn of nearly 2π, i.e. nearly the identity.
TEST(MrpToQuaternion, AnyFiniteVectorIsValid) {
  EXPECT_TRUE(QuatNear(Must(Mrp{{1e200, 0, 0}}.ToQuaternion()), Quaternion(), kOracleTol));
  // 4·atan(1e10) = 2π − 4e-10: a rotation of 4e-10 rad about −x.
  const Quaternion q = Must(Mrp{{1e10, 0, 0}}.ToQuaternion());
  EXPECT_TRUE(QuatNear(q, Eigen::Quaterniond(Eigen::AngleAxisd(4e-10, -Eigen::Vector3d::UnitX())),
                       kOracleTol));
}

TEST(MrpToQuaternion, ZeroIsIdentity) {
  EXPECT_TRUE(QuatNear(Must(Mrp{{0, 0, 0}}.ToQuaternion()), Quaternion(), 0));
}

TEST(MrpToQuaternion, RejectsNaNAndInfinity) {
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int i = 0; i < 3; ++i) {
      std::array<double, 3> v = {0.1, 0.2, 0.3};
      v[i] = bad;
      EXPECT_THAT(Mrp{v}.ToQuaternion(), StatusIs(absl::StatusCode::kInvalidArgument))
          << Describe(v);
    }
  }
}

TEST(MrpFromQuaternion, IsTheShorterSet) {
  SeededRandom rng(410);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation();  // either sign
    const Mrp p = Mrp::FromQuaternion(q);
    ASSERT_LE(Norm(p.p), 1 + kUnitTol) << Describe(p.p);
    const Eigen::AngleAxisd e(ToEigen(q));  // angle in [0, π]
    const Eigen::Vector3d expected = e.axis() * std::tan(e.angle() / 4);
    ASSERT_TRUE(ArrayNear(p.p, {expected.x(), expected.y(), expected.z()}, kOracleTol));
    ASSERT_TRUE(QuatNear(Must(p.ToQuaternion()), q, kRoundTripTol));
  }
}

TEST(MrpFromQuaternion, HalfTurnHasUnitLength) {
  const Mrp p = Mrp::FromQuaternion(Quaternion::FromUnitWxyzUnchecked(0, 0.6, 0, 0.8));
  EXPECT_NEAR(Norm(p.p), 1, kElementTol);
  EXPECT_LE(Norm(p.p), 1 + kUnitTol);
}

TEST(MrpFromQuaternion, IdentityIsZero) {
  for (const Quaternion& q : {Quaternion(), Quaternion::FromUnitWxyzUnchecked(-1, 0, 0, 0)}) {
    EXPECT_EQ(Norm(Mrp::FromQuaternion(q).p), 0.0) << Describe(q);
  }
}

}  // namespace
}  // namespace orient

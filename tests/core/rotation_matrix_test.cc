// Tests for orient/core/rotation_matrix.h: quaternion <-> matrix against Eigen, row- and
// column-major order, validation (docs/conventions.md §4) and the nearest rotation by SVD.
#include "orient/core/rotation_matrix.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "Eigen/Geometry"
#include "Eigen/SVD"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/matchers.h"
#include "tests/testing/oracle.h"
#include "tests/testing/random.h"

namespace orient {
namespace {

using ::orient::testing::ArrayNear;
using ::orient::testing::Describe;
using ::orient::testing::EigenToRowMajor;
using ::orient::testing::IsCanonicalUnitQuaternion;
using ::orient::testing::IsOk;
using ::orient::testing::IsProperRotation;
using ::orient::testing::kElementTol;
using ::orient::testing::kOracleTol;
using ::orient::testing::kRandomSamples;
using ::orient::testing::NearestRotation;
using ::orient::testing::QuatNear;
using ::orient::testing::RowMajorToEigen;
using ::orient::testing::SeededRandom;
using ::orient::testing::StatusIs;
using ::orient::testing::ToEigen;
using ::orient::testing::ToOrient;

// Conditioning of the nearest rotation: an SVD-based result moves by ~ε/gap, where gap is
// σ2 + det·σ3; random samples are kept to gap ≥ 0.1, so 1e-12 holds with a margin.
constexpr double kNearestRotationTol = 1e-12;
constexpr double kMinSingularGap = 0.1;

// A deviation from orthonormality safely inside / outside kOrthonormalTolerance (1e-6): a
// column scaled by (1 + s) makes that diagonal element of MᵀM − I equal 2s + s².
constexpr double kAcceptedScale = 2e-7;  // MᵀM − I ≈ 4e-7
constexpr double kRejectedScale = 1e-6;  // MᵀM − I ≈ 2e-6
// How far an accepted, slightly non-orthonormal matrix may move when re-orthonormalised:
// the header does not fix the method, so allow the acceptance tolerance itself.
constexpr double kReorthonormalisedTol = kOrthonormalTolerance;

std::array<double, 9> Transposed(const std::array<double, 9>& m) {
  return {m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]};
}

TEST(RotationMatrix, DefaultIsIdentity) {
  const RotationMatrix m;
  EXPECT_EQ(m.RowMajor(), (std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1}));
}

TEST(RotationMatrixFromQuaternion, AgreesWithEigen) {
  SeededRandom rng(201);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation();
    const RotationMatrix m = RotationMatrix::FromQuaternion(q);
    ASSERT_TRUE(
        ArrayNear(m.RowMajor(), EigenToRowMajor(ToEigen(q).toRotationMatrix()), kElementTol))
        << "q = " << Describe(q);
    ASSERT_TRUE(IsProperRotation(m.RowMajor()));
  }
}

// v_world = M·v_body: a +90° turn about z has columns (0,1,0), (−1,0,0), (0,0,1).
TEST(RotationMatrixFromQuaternion, QuarterTurnAboutZ) {
  const Quaternion q = Quaternion::FromUnitWxyzUnchecked(std::sqrt(0.5), 0, 0, std::sqrt(0.5));
  EXPECT_TRUE(ArrayNear(RotationMatrix::FromQuaternion(q).RowMajor(), {0, -1, 0, 1, 0, 0, 0, 0, 1},
                        kElementTol));
}

TEST(RotationMatrixToQuaternion, AgreesWithEigenAndIsCanonical) {
  SeededRandom rng(202);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Eigen::Quaterniond e(ToEigen(rng.Rotation()));
    const std::array<double, 9> values = EigenToRowMajor(e.toRotationMatrix());
    absl::StatusOr<RotationMatrix> m = RotationMatrix::FromRowMajor(values);
    ASSERT_THAT(m, IsOk());
    const Quaternion q = m->ToQuaternion();
    ASSERT_TRUE(QuatNear(q, Eigen::Quaterniond(RowMajorToEigen(values)), kOracleTol));
    ASSERT_TRUE(IsCanonicalUnitQuaternion(q));
  }
}

// Near a half turn the trace is −1 and w ≈ 0: a trace-only formula loses accuracy there.
TEST(RotationMatrixToQuaternion, AccurateNearHalfTurn) {
  SeededRandom rng(203);
  for (double off : {0.0, 1e-12, 1e-8, 1e-4}) {
    for (int i = 0; i < 200; ++i) {
      const std::array<double, 3> axis = rng.UnitVector();
      const Eigen::Quaterniond e(Eigen::AngleAxisd(M_PI - off, Eigen::Vector3d(axis.data())));
      const std::array<double, 9> values = EigenToRowMajor(e.toRotationMatrix());
      absl::StatusOr<RotationMatrix> m = RotationMatrix::FromRowMajor(values);
      ASSERT_THAT(m, IsOk());
      const Quaternion q = m->ToQuaternion();
      ASSERT_TRUE(QuatNear(q, e, kOracleTol)) << "off " << off;
      ASSERT_TRUE(IsCanonicalUnitQuaternion(q));
    }
  }
}

TEST(RotationMatrixToQuaternion, HalfTurnsAboutAxesAreExactAndCanonical) {
  struct Case {
    std::array<double, 9> m;
    std::array<double, 4> wxyz;
  };
  const Case cases[] = {
      {{1, 0, 0, 0, -1, 0, 0, 0, -1}, {0, 1, 0, 0}},
      {{-1, 0, 0, 0, 1, 0, 0, 0, -1}, {0, 0, 1, 0}},
      {{-1, 0, 0, 0, -1, 0, 0, 0, 1}, {0, 0, 0, 1}},
      {{1, 0, 0, 0, 1, 0, 0, 0, 1}, {1, 0, 0, 0}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(Describe(c.m));
    absl::StatusOr<RotationMatrix> m = RotationMatrix::FromRowMajor(c.m);
    ASSERT_THAT(m, IsOk());
    EXPECT_TRUE(ArrayNear(m->ToQuaternion().wxyz(), c.wxyz, kElementTol));
    EXPECT_TRUE(IsCanonicalUnitQuaternion(m->ToQuaternion()));
  }
}

TEST(RotationMatrixFromRowMajor, ElementRowColumnIsValueThreeRowPlusColumn) {
  const Eigen::Matrix3d e =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const std::array<double, 9> values = EigenToRowMajor(e);
  absl::StatusOr<RotationMatrix> m = RotationMatrix::FromRowMajor(values);
  ASSERT_THAT(m, IsOk());
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR((*m)(r, c), e(r, c), kElementTol) << r << c;
  }
  EXPECT_TRUE(ArrayNear(m->RowMajor(), values, kElementTol));
  EXPECT_TRUE(ArrayNear(m->ColMajor(), Transposed(values), kElementTol));
}

TEST(RotationMatrixFromColMajor, ReadsColumnsFirst) {
  SeededRandom rng(204);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation();
    const std::array<double, 9> row_major = EigenToRowMajor(ToEigen(q).toRotationMatrix());
    absl::StatusOr<RotationMatrix> m = RotationMatrix::FromColMajor(Transposed(row_major));
    ASSERT_THAT(m, IsOk());
    ASSERT_TRUE(ArrayNear(m->RowMajor(), row_major, kElementTol));
    ASSERT_TRUE(QuatNear(m->ToQuaternion(), q, kOracleTol));
  }
}

TEST(RotationMatrixFromRowMajor, RejectsWrongCount) {
  const std::vector<double> eight = {1, 0, 0, 0, 1, 0, 0, 0};
  const std::vector<double> ten = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  EXPECT_THAT(RotationMatrix::FromRowMajor(eight), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(RotationMatrix::FromRowMajor(ten), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(RotationMatrix::FromColMajor(eight), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(RotationMatrix::FromRowMajor(eight, Orthonormalize::kNearest),
              StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(RotationMatrixFromRowMajor, RejectsNaNAndInfinityInEveryPosition) {
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    for (int i = 0; i < 9; ++i) {
      std::array<double, 9> v = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      v[i] = bad;
      SCOPED_TRACE(Describe(v));
      EXPECT_THAT(RotationMatrix::FromRowMajor(v), StatusIs(absl::StatusCode::kInvalidArgument));
      EXPECT_THAT(RotationMatrix::FromRowMajor(v, Orthonormalize::kNearest),
                  StatusIs(absl::StatusCode::kInvalidArgument));
    }
  }
}

TEST(RotationMatrixFromRowMajor, RejectsNotOrthonormalBeyondTolerance) {
  EXPECT_EQ(kOrthonormalTolerance, 1e-6);  // docs/conventions.md §4
  SeededRandom rng(205);
  for (int i = 0; i < 200; ++i) {
    Eigen::Matrix3d e = ToEigen(rng.Rotation()).toRotationMatrix();
    e.col(rng.UniformInt(0, 2)) *= 1 + kRejectedScale;
    EXPECT_THAT(RotationMatrix::FromRowMajor(EigenToRowMajor(e)),
                StatusIs(absl::StatusCode::kInvalidArgument));
  }
  EXPECT_THAT(RotationMatrix::FromRowMajor(std::array<double, 9>{1, 0, 0, 0, 2, 0, 0, 0, 1}),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(RotationMatrix::FromRowMajor(std::array<double, 9>{0, 0, 0, 0, 0, 0, 0, 0, 0}),
              StatusIs(absl::StatusCode::kInvalidArgument));
}

// Within tolerance the matrix is accepted and re-orthonormalised to rounding.
TEST(RotationMatrixFromRowMajor, AcceptsSmallDeviationAndReorthonormalises) {
  SeededRandom rng(206);
  for (int i = 0; i < 200; ++i) {
    const Quaternion q = rng.Rotation();
    Eigen::Matrix3d e = ToEigen(q).toRotationMatrix();
    e.col(rng.UniformInt(0, 2)) *= 1 + kAcceptedScale;
    absl::StatusOr<RotationMatrix> m = RotationMatrix::FromRowMajor(EigenToRowMajor(e));
    ASSERT_THAT(m, IsOk());
    ASSERT_TRUE(IsProperRotation(m->RowMajor()));
    // Scaling a column is a symmetric stretch in body axes: its nearest rotation is q.
    ASSERT_TRUE(QuatNear(m->ToQuaternion(), q, kReorthonormalisedTol));
  }
}

TEST(RotationMatrixFromRowMajor, RejectsReflection) {
  SeededRandom rng(207);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d e = -ToEigen(rng.Rotation()).toRotationMatrix();  // det −1
    EXPECT_THAT(RotationMatrix::FromRowMajor(EigenToRowMajor(e)),
                StatusIs(absl::StatusCode::kInvalidArgument));
  }
  EXPECT_THAT(RotationMatrix::FromRowMajor(std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, -1}),
              StatusIs(absl::StatusCode::kInvalidArgument));
}

// kNearest: U·diag(1, 1, det(UVᵀ))·Vᵀ (Eigen's JacobiSVD), as scipy's from_matrix.
TEST(RotationMatrixNearest, AgreesWithSvdOracle) {
  SeededRandom rng(208);
  int checked = 0;
  while (checked < kRandomSamples) {
    Eigen::Matrix3d a;
    for (int k = 0; k < 9; ++k) a(k / 3, k % 3) = rng.Uniform(-1, 1);
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(a);
    const Eigen::Vector3d s = svd.singularValues();
    const double det_sign = a.determinant() < 0 ? -1 : 1;
    if (s[1] + det_sign * s[2] < kMinSingularGap) continue;  // ill-conditioned: skip
    ++checked;
    const std::array<double, 9> values = EigenToRowMajor(a);
    absl::StatusOr<RotationMatrix> m =
        RotationMatrix::FromRowMajor(values, Orthonormalize::kNearest);
    ASSERT_THAT(m, IsOk()) << Describe(values);
    ASSERT_TRUE(IsProperRotation(m->RowMajor()));
    ASSERT_TRUE(ArrayNear(m->RowMajor(), EigenToRowMajor(NearestRotation(a)), kNearestRotationTol))
        << "input " << Describe(values) << " det " << a.determinant();
    absl::StatusOr<RotationMatrix> c =
        RotationMatrix::FromColMajor(Transposed(values), Orthonormalize::kNearest);
    ASSERT_THAT(c, IsOk());
    ASSERT_TRUE(ArrayNear(c->RowMajor(), m->RowMajor(), kNearestRotationTol));
  }
}

// A reflection that is not orthonormal (distinct singular values) has a unique nearest
// rotation. A = U·diag(3, 2, −1)·Vᵀ has the SVD U·diag(3, 2, 1)·(V·diag(1, 1, −1))ᵀ with
// det(U·V_svdᵀ) = −1, so its nearest rotation is U·diag(1, 1, −1)·V_svdᵀ = U·Vᵀ.
TEST(RotationMatrixNearest, AcceptsNonOrthonormalReflection) {
  SeededRandom rng(209);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d u = ToEigen(rng.Rotation()).toRotationMatrix();
    const Eigen::Matrix3d v = ToEigen(rng.Rotation()).toRotationMatrix();
    const Eigen::Matrix3d a = u * Eigen::Vector3d(3, 2, -1).asDiagonal() * v.transpose();
    ASSERT_LT(a.determinant(), 0);
    EXPECT_THAT(RotationMatrix::FromRowMajor(EigenToRowMajor(a)),
                StatusIs(absl::StatusCode::kInvalidArgument));
    absl::StatusOr<RotationMatrix> m =
        RotationMatrix::FromRowMajor(EigenToRowMajor(a), Orthonormalize::kNearest);
    ASSERT_THAT(m, IsOk());
    const Eigen::Matrix3d expected = u * v.transpose();
    ASSERT_TRUE(ArrayNear(EigenToRowMajor(NearestRotation(a)), EigenToRowMajor(expected),
                          kNearestRotationTol))
        << "test bug: the SVD oracle disagrees with the closed form";
    ASSERT_TRUE(ArrayNear(m->RowMajor(), EigenToRowMajor(expected), kNearestRotationTol));
  }
}

// R·S with S symmetric positive definite: the nearest rotation is R (polar decomposition).
TEST(RotationMatrixNearest, RecoversRotationFromStretchedMatrix) {
  SeededRandom rng(210);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation();
    Eigen::Matrix3d b;
    for (int k = 0; k < 9; ++k) b(k / 3, k % 3) = rng.Uniform(-0.3, 0.3);
    const Eigen::Matrix3d spd = Eigen::Matrix3d::Identity() + 0.5 * (b + b.transpose());
    const Eigen::Matrix3d a = ToEigen(q).toRotationMatrix() * spd;
    absl::StatusOr<RotationMatrix> m =
        RotationMatrix::FromRowMajor(EigenToRowMajor(a), Orthonormalize::kNearest);
    ASSERT_THAT(m, IsOk());
    ASSERT_TRUE(QuatNear(m->ToQuaternion(), q, kNearestRotationTol));
  }
}

// The nearest rotation of c·R (c > 0) is R, unique, whatever the scale (scipy's from_matrix
// is scale-invariant too). Checks every scale and reports the first bad sample of each.
void CheckNearestIgnoresScale(const std::vector<double>& scales, uint64_t seed) {
  SeededRandom rng(seed);
  for (double scale : scales) {
    for (int i = 0; i < 50; ++i) {
      const Quaternion q = rng.Rotation();
      std::array<double, 9> m = RotationMatrix::FromQuaternion(q).RowMajor();
      for (double& v : m) v *= scale;
      absl::StatusOr<RotationMatrix> r = RotationMatrix::FromRowMajor(m, Orthonormalize::kNearest);
      if (!r.ok()) {
        ADD_FAILURE() << "scale " << scale << ": " << r.status() << " for q = " << Describe(q);
        break;
      }
      const ::testing::AssertionResult near = QuatNear(r->ToQuaternion(), q, kNearestRotationTol);
      if (!near) {
        ADD_FAILURE() << "scale " << scale << ": " << near.message();
        break;
      }
    }
  }
}

TEST(RotationMatrixNearest, IgnoresModerateScale) {
  CheckNearestIgnoresScale({1e-100, 1e-3, 0.5, 1e3, 1e100}, 213);
}

// A silent wrong answer here breaks §4 ("a clear error, never a silent guess").
TEST(RotationMatrixNearest, IgnoresExtremeScale) {
  CheckNearestIgnoresScale({1e-300, 1e-200, 1e200, 1e300}, 214);
}

TEST(RotationMatrixNearest, KeepsARotation) {
  SeededRandom rng(211);
  for (int i = 0; i < 200; ++i) {
    const Quaternion q = rng.Rotation();
    absl::StatusOr<RotationMatrix> m = RotationMatrix::FromRowMajor(
        RotationMatrix::FromQuaternion(q).RowMajor(), Orthonormalize::kNearest);
    ASSERT_THAT(m, IsOk());
    ASSERT_TRUE(QuatNear(m->ToQuaternion(), q, kOracleTol));
  }
}

// Nearest rotation not unique: rank below 2, or an orthonormal reflection (σ2 = σ3).
TEST(RotationMatrixNearest, RejectsDegenerateMatrix) {
  const std::array<double, 9> zero = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  const std::array<double, 9> rank_one = {1, 2, 3, 2, 4, 6, 3, 6, 9};
  const std::array<double, 9> mirror = {1, 0, 0, 0, 1, 0, 0, 0, -1};
  for (const auto& m : {zero, rank_one, mirror}) {
    SCOPED_TRACE(Describe(m));
    EXPECT_THAT(RotationMatrix::FromRowMajor(m, Orthonormalize::kNearest),
                StatusIs(absl::StatusCode::kInvalidArgument));
  }
}

TEST(RotationMatrix, RoundTripThroughQuaternion) {
  SeededRandom rng(212);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation();
    const RotationMatrix m = RotationMatrix::FromQuaternion(q);
    ASSERT_TRUE(QuatNear(m.ToQuaternion(), q, testing::kRoundTripTol));
    absl::StatusOr<RotationMatrix> back = RotationMatrix::FromRowMajor(m.RowMajor());
    ASSERT_THAT(back, IsOk());
    ASSERT_TRUE(ArrayNear(back->RowMajor(), m.RowMajor(), kElementTol));
  }
}

}  // namespace
}  // namespace orient

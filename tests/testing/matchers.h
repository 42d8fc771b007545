// Test helpers shared by every core test: Status matchers, named tolerances, and rotation
// comparisons that return ::testing::AssertionResult.
//
//   EXPECT_THAT(Quaternion::FromWxyz(0, 0, 0, 0),
//               StatusIs(absl::StatusCode::kInvalidArgument, "norm"));
//   EXPECT_TRUE(QuatNear(q_out, q_in, kRoundTripTol));
//
// Bookworm's Abseil 20220623 ships no Status test matchers, so IsOk / StatusIs live here.
// The rotation comparisons compute the angle between two rotations themselves (not with the
// code under test) by an atan2 formula that resolves angles down to ~1e-16 rad: an acos of
// the dot product could not check a 1e-12 round trip, since acos(1 − ε) ≈ √(2ε) ≈ 1.5e-8.
#ifndef ORIENT_TESTS_TESTING_MATCHERS_H_
#define ORIENT_TESTS_TESTING_MATCHERS_H_

#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <type_traits>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/euler.h"
#include "orient/core/quaternion.h"

namespace orient::testing {

// ---------------------------------------------------------------------------------------
// Tolerances. Every comparison in the core tests uses one of these, never a bare number.
// ---------------------------------------------------------------------------------------

// Rotation-angle error (rad) allowed for a round trip through any pair of representations,
// and for a sample 1e-6 rad off gimbal lock (docs/conventions.md §3: it round-trips to better
// than 1e-12 rad). Double rounding alone gives ~1e-15, so this leaves a few hundred ulps.
inline constexpr double kRoundTripTol = 1e-12;

// Rotation-angle error (rad) allowed against Eigen, the independent oracle: both sides
// round differently, a few ulps each.
inline constexpr double kOracleTol = 1e-12;

// Elementwise error allowed on O(1) values (matrix elements, quaternion components) that
// both sides compute with a few dozen flops.
inline constexpr double kElementTol = 1e-14;

// "To rounding" (docs/conventions.md §3): |‖q‖ − 1|, every element of MᵀM − I and |det M − 1|
// of an output. A normalised double vector is unit to ~2 ulps (4e-16).
inline constexpr double kUnitTol = 1e-14;

// Direct comparison of Euler angles (rad), used only away from singularities (the middle
// angle at least 1e-2 from its singular values): there the angles are conditioned ~1/δ,
// so rounding of 1e-15 grows at most to ~1e-13.
inline constexpr double kAngleTol = 1e-10;

// Accuracy of the middle angle near gimbal lock. The direct method of Bernardes & Viollet
// computes it by atan2 of two hypotenuses, well conditioned everywhere (docs/conventions.md §3).
inline constexpr double kMiddleAngleTol = 1e-12;

// Rotation error allowed for a gimbal-locked result: euler.h promises that inside the band
// the dropped third angle costs at most kGimbalLockTolerance, plus rounding.
inline constexpr double kGimbalLockedRotationTol = kGimbalLockTolerance + kRoundTripTol;

// Distances from a singular middle angle (rad) used by the gimbal-lock tests.
inline constexpr double kNearSingularOffset = 1e-6;     // must not lock; round trip 1e-12
inline constexpr double kJustOutsideBandOffset = 1e-8;  // 100 × the band: must not lock
inline constexpr double kInsideBandOffset = kGimbalLockTolerance / 10;  // must lock

// Errors in degrees are the radian errors times 180/π (~57.3); round to 100.
inline constexpr double kDegreesPerRadianBound = 100;

// ---------------------------------------------------------------------------------------
// Status matchers.
// ---------------------------------------------------------------------------------------
namespace internal {

inline const absl::Status& GetStatus(const absl::Status& s) { return s; }
template <typename T>
const absl::Status& GetStatus(const absl::StatusOr<T>& s) {
  return s.status();
}

class IsOkImpl {
 public:
  template <typename T>
  bool MatchAndExplain(const T& value, ::testing::MatchResultListener* listener) const {
    const absl::Status& s = GetStatus(value);
    if (!s.ok()) *listener << "whose status is " << s;
    return s.ok();
  }
  void DescribeTo(std::ostream* os) const { *os << "is OK"; }
  void DescribeNegationTo(std::ostream* os) const { *os << "is not OK"; }
};

class StatusIsImpl {
 public:
  StatusIsImpl(absl::StatusCode code, ::testing::Matcher<const std::string&> message)
      : code_(code), message_(std::move(message)) {}

  template <typename T>
  bool MatchAndExplain(const T& value, ::testing::MatchResultListener* listener) const {
    const absl::Status& s = GetStatus(value);
    *listener << "whose status is " << s;
    if (s.code() != code_) return false;
    const std::string message(s.message());
    ::testing::StringMatchResultListener inner;
    if (!message_.MatchAndExplain(message, &inner)) {
      *listener << ", whose message does not match";
      if (!inner.str().empty()) *listener << " (" << inner.str() << ")";
      return false;
    }
    return true;
  }
  void DescribeTo(std::ostream* os) const {
    *os << "has code " << absl::StatusCodeToString(code_) << " and a message that ";
    message_.DescribeTo(os);
  }
  void DescribeNegationTo(std::ostream* os) const {
    *os << "does not have code " << absl::StatusCodeToString(code_) << " or a message that ";
    message_.DescribeTo(os);
  }

 private:
  absl::StatusCode code_;
  ::testing::Matcher<const std::string&> message_;
};

}  // namespace internal

// Matches an OK absl::Status or absl::StatusOr<T>.
inline ::testing::PolymorphicMatcher<internal::IsOkImpl> IsOk() {
  return ::testing::MakePolymorphicMatcher(internal::IsOkImpl());
}

// Matches a Status / StatusOr with this code whose message contains `substring`.
inline ::testing::PolymorphicMatcher<internal::StatusIsImpl> StatusIs(
    absl::StatusCode code, absl::string_view substring = "") {
  return ::testing::MakePolymorphicMatcher(
      internal::StatusIsImpl(code, ::testing::HasSubstr(std::string(substring))));
}

// Same, with any matcher for the message: StatusMatches(code, AllOf(HasSubstr(..), ..)).
inline ::testing::PolymorphicMatcher<internal::StatusIsImpl> StatusMatches(
    absl::StatusCode code, ::testing::Matcher<const std::string&> message) {
  return ::testing::MakePolymorphicMatcher(internal::StatusIsImpl(code, std::move(message)));
}

// Matches a message that quotes `word` ('word', "word" or `word`), as the contract's
// "errors name the offending word" asks (STYLE.md: "euler sequence 'ZYQ': letter 'Q' ...").
inline ::testing::Matcher<const std::string&> QuotesWord(absl::string_view word) {
  const std::string w(word);
  return ::testing::AnyOf(::testing::HasSubstr("'" + w + "'"),
                          ::testing::HasSubstr("\"" + w + "\""),
                          ::testing::HasSubstr("`" + w + "`"));
}

// kInvalidArgument whose message quotes `word`.
inline ::testing::PolymorphicMatcher<internal::StatusIsImpl> InvalidArgumentQuoting(
    absl::string_view word) {
  return StatusMatches(absl::StatusCode::kInvalidArgument, QuotesWord(word));
}

// ---------------------------------------------------------------------------------------
// Rotation comparisons. q and −q are the same rotation everywhere here.
// ---------------------------------------------------------------------------------------

// "(w, x, y, z) = (…)" with 17 significant digits, computed here (not by the code under test).
inline std::string Describe(const Quaternion& q) {
  return absl::StrFormat("(w, x, y, z) = (%.17g, %.17g, %.17g, %.17g)", q.w(), q.x(), q.y(), q.z());
}

template <size_t N>
std::string Describe(const std::array<double, N>& a) {
  std::string out = "(";
  for (size_t i = 0; i < N; ++i)
    absl::StrAppend(&out, i ? ", " : "", absl::StrFormat("%.17g", a[i]));
  return out + ")";
}

// Returns the angle in [0, π] of the rotation from a to b, the quaternions taken as given
// (normalised here): 2·atan2(|vec(a*·b)|, |w(a*·b)|), accurate to ~1e-16 at every angle.
inline double RotationAngleBetween(const std::array<double, 4>& a_wxyz,
                                   const std::array<double, 4>& b_wxyz) {
  auto normalised = [](const std::array<double, 4>& q) {
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    return std::array<double, 4>{q[0] / n, q[1] / n, q[2] / n, q[3] / n};
  };
  const auto a = normalised(a_wxyz);
  const auto b = normalised(b_wxyz);
  // d = conj(a) ⊗ b: w = aw·bw + av·bv, v = aw·bv − bw·av − av × bv.
  const double dw = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const double dx = a[0] * b[1] - b[0] * a[1] - (a[2] * b[3] - a[3] * b[2]);
  const double dy = a[0] * b[2] - b[0] * a[2] - (a[3] * b[1] - a[1] * b[3]);
  const double dz = a[0] * b[3] - b[0] * a[3] - (a[1] * b[2] - a[2] * b[1]);
  return 2 * std::atan2(std::sqrt(dx * dx + dy * dy + dz * dz), std::abs(dw));
}

inline double RotationAngleBetween(const Quaternion& a, const Quaternion& b) {
  return RotationAngleBetween(a.wxyz(), b.wxyz());
}

// Succeeds when a and b are the same rotation to `tol` rad (q and −q are equal); prints both.
inline ::testing::AssertionResult QuatNear(const Quaternion& a, const Quaternion& b, double tol) {
  const double angle = RotationAngleBetween(a, b);
  if (angle <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rotations differ by " << absl::StrFormat("%.6g", angle) << " rad (tolerance " << tol
         << ")\n  a = " << Describe(a) << "\n  b = " << Describe(b);
}

// Succeeds when q and expected have the same four components to `tol` (the sign matters).
inline ::testing::AssertionResult QuatComponentsNear(const Quaternion& q,
                                                     const Quaternion& expected, double tol) {
  const auto a = q.wxyz();
  const auto b = expected.wxyz();
  for (int i = 0; i < 4; ++i) {
    if (!(std::abs(a[i] - b[i]) <= tol)) {
      return ::testing::AssertionFailure()
             << "component "
             << "wxyz"[i] << " differs by " << std::abs(a[i] - b[i]) << " (tolerance " << tol
             << ")\n  got      " << Describe(q) << "\n  expected " << Describe(expected);
    }
  }
  return ::testing::AssertionSuccess();
}

// Succeeds when q is unit to kUnitTol and follows the canonical sign of docs/conventions.md §3:
// w ≥ 0, and where w = 0 the first non-zero of x, y, z is positive.
inline ::testing::AssertionResult IsCanonicalUnitQuaternion(const std::array<double, 4>& wxyz) {
  const double n =
      std::sqrt(wxyz[0] * wxyz[0] + wxyz[1] * wxyz[1] + wxyz[2] * wxyz[2] + wxyz[3] * wxyz[3]);
  if (!(std::abs(n - 1) <= kUnitTol)) {
    return ::testing::AssertionFailure() << "quaternion (w, x, y, z) = " << Describe(wxyz)
                                         << " has norm " << absl::StrFormat("%.17g", n);
  }
  if (!(wxyz[0] >= 0)) {
    return ::testing::AssertionFailure()
           << "quaternion (w, x, y, z) = " << Describe(wxyz) << " has w < 0";
  }
  if (wxyz[0] == 0) {
    for (int i = 1; i < 4; ++i) {
      if (wxyz[i] == 0) continue;
      if (wxyz[i] > 0) break;
      return ::testing::AssertionFailure()
             << "quaternion (w, x, y, z) = " << Describe(wxyz)
             << " has w = 0 and its first non-zero of x, y, z negative";
    }
  }
  return ::testing::AssertionSuccess();
}

inline ::testing::AssertionResult IsCanonicalUnitQuaternion(const Quaternion& q) {
  return IsCanonicalUnitQuaternion(q.wxyz());
}

// Succeeds when the row-major matrix is orthonormal and has det +1, to `tol`.
inline ::testing::AssertionResult IsProperRotation(const std::array<double, 9>& m,
                                                   double tol = kUnitTol) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double dot = 0;
      for (int k = 0; k < 3; ++k) dot += m[3 * k + i] * m[3 * k + j];
      const double err = dot - (i == j ? 1.0 : 0.0);
      if (!(std::abs(err) <= tol)) {
        return ::testing::AssertionFailure()
               << "matrix (row-major) " << Describe(m) << ": element (" << i << ", " << j
               << ") of MᵀM − I is " << err << " (tolerance " << tol << ")";
      }
    }
  }
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  if (!(std::abs(det - 1) <= tol)) {
    return ::testing::AssertionFailure()
           << "matrix (row-major) " << Describe(m) << " has det " << det;
  }
  return ::testing::AssertionSuccess();
}

// Succeeds when every element of a and b agrees to `tol`.
template <size_t N>
::testing::AssertionResult ArrayNear(const std::array<double, N>& a, const std::array<double, N>& b,
                                     double tol) {
  for (size_t i = 0; i < N; ++i) {
    if (!(std::abs(a[i] - b[i]) <= tol)) {
      return ::testing::AssertionFailure()
             << "element " << i << " differs by " << std::abs(a[i] - b[i]) << " (tolerance " << tol
             << ")\n  got      " << Describe(a) << "\n  expected " << Describe(b);
    }
  }
  return ::testing::AssertionSuccess();
}

// Returns a − b wrapped into (−π, π].
inline double WrappedDifference(double a, double b) {
  double d = std::remainder(a - b, 2 * M_PI);
  if (d <= -M_PI) d += 2 * M_PI;
  return d;
}

// Succeeds when the angles agree modulo 2π to `tol` rad.
inline ::testing::AssertionResult AngleNear(double a, double b, double tol) {
  const double d = std::abs(WrappedDifference(a, b));
  if (d <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << absl::StrFormat(
             "angles %.17g and %.17g differ by %.6g rad modulo 2π (tolerance %g)", a, b, d, tol);
}

}  // namespace orient::testing

#endif  // ORIENT_TESTS_TESTING_MATCHERS_H_

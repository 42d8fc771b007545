// The independent oracle: what every spec, Euler sequence and frame of docs/conventions.md means,
// computed here with Eigen 3.4 and nothing from core/ beyond the Quaternion value type.
//
//   TestSpec spec = ParseTestSpec("euler:zxz:deg:passive");
//   Eigen::Quaterniond q = Decode(spec, values);          // the rotation the values mean
//   Encode(spec, q, rng, values);                          // some valid values for q
//   EXPECT_TRUE(IsCanonicalOutput(spec, values));          // docs/conventions.md §3
//
// Eigen's Quaterniond constructor takes (w, x, y, z) but coeffs() stores (x, y, z, w); only
// w(), x(), y(), z() are used here. Eigen's rotations are active (v' = R·v), Hamilton.
#ifndef ORIENT_TESTS_TESTING_ORACLE_H_
#define ORIENT_TESTS_TESTING_ORACLE_H_

#include <array>
#include <cctype>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "Eigen/Geometry"
#include "Eigen/SVD"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "gtest/gtest.h"
#include "orient/core/quaternion.h"
#include "tests/testing/matchers.h"
#include "tests/testing/random.h"

namespace orient::testing {

// ---------------------------------------------------------------------------------------
// Eigen <-> orient.
// ---------------------------------------------------------------------------------------

inline Eigen::Quaterniond ToEigen(const Quaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());  // Eigen: w first in the constructor
}

inline Quaternion ToOrient(const Eigen::Quaterniond& e) {
  const Eigen::Quaterniond n = e.normalized();
  return Quaternion::FromUnitWxyzUnchecked(n.w(), n.x(), n.y(), n.z());
}

inline Eigen::Matrix3d RowMajorToEigen(const std::array<double, 9>& m) {
  Eigen::Matrix3d e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m[3 * r + c];
  return e;
}

inline std::array<double, 9> EigenToRowMajor(const Eigen::Matrix3d& e) {
  std::array<double, 9> m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[3 * r + c] = e(r, c);
  return m;
}

inline ::testing::AssertionResult QuatNear(const Eigen::Quaterniond& a, const Quaternion& b,
                                           double tol) {
  return QuatNear(ToOrient(a), b, tol);
}
inline ::testing::AssertionResult QuatNear(const Quaternion& a, const Eigen::Quaterniond& b,
                                           double tol) {
  return QuatNear(a, ToOrient(b), tol);
}
inline ::testing::AssertionResult QuatNear(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                                           double tol) {
  return QuatNear(ToOrient(a), ToOrient(b), tol);
}

// The nearest rotation in the Frobenius norm, U·diag(1, 1, det(UVᵀ))·Vᵀ (scipy's from_matrix
// and orthonormalize, docs/conventions.md §4), by Eigen's JacobiSVD.
inline Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d u = svd.matrixU();
  const Eigen::Matrix3d v = svd.matrixV();
  Eigen::Vector3d d(1, 1, (u * v.transpose()).determinant() < 0 ? -1 : 1);
  return u * d.asDiagonal() * v.transpose();
}

// ---------------------------------------------------------------------------------------
// Euler sequences, parsed here from their names (not by the code under test).
// ---------------------------------------------------------------------------------------

struct TestSequence {
  std::string name;           // "ZYX" (intrinsic) or "zyx" (extrinsic)
  std::array<int, 3> axes{};  // 0 = x, 1 = y, 2 = z
  bool intrinsic = true;
  bool proper() const { return axes[0] == axes[2]; }
};

inline void PrintTo(const TestSequence& s, std::ostream* os) { *os << s.name; }

// `name` must be a valid sequence.
inline TestSequence ParseTestSequence(const std::string& name) {
  TestSequence s;
  s.name = name;
  s.intrinsic = std::isupper(static_cast<unsigned char>(name[0])) != 0;
  for (int i = 0; i < 3; ++i) s.axes[i] = std::tolower(static_cast<unsigned char>(name[i])) - 'x';
  return s;
}

// The documented order of EulerSequence::All: six Tait–Bryan then six proper.
inline const std::array<const char*, 12>& SequenceNames() {
  static const std::array<const char*, 12> kNames = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX",
                                                     "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"};
  return kNames;
}

inline std::string Lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// All 24: the 12 intrinsic in documented order, then the 12 extrinsic.
inline std::vector<TestSequence> AllTestSequences() {
  std::vector<TestSequence> out;
  for (const char* n : SequenceNames()) out.push_back(ParseTestSequence(n));
  for (const char* n : SequenceNames()) out.push_back(ParseTestSequence(Lowercase(n)));
  return out;
}

inline Eigen::Quaterniond ElementaryRotation(int axis, double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)));
}

// docs/conventions.md §2: intrinsic ABC is R = R_A(a1)·R_B(a2)·R_C(a3); extrinsic abc is
// R = R_C(a3)·R_B(a2)·R_A(a1).
inline Eigen::Quaterniond EulerOracle(const TestSequence& s, double a1, double a2, double a3) {
  const Eigen::Quaterniond r1 = ElementaryRotation(s.axes[0], a1);
  const Eigen::Quaterniond r2 = ElementaryRotation(s.axes[1], a2);
  const Eigen::Quaterniond r3 = ElementaryRotation(s.axes[2], a3);
  return s.intrinsic ? r1 * r2 * r3 : r3 * r2 * r1;
}

inline Eigen::Quaterniond EulerOracle(const TestSequence& s, const std::array<double, 3>& a) {
  return EulerOracle(s, a[0], a[1], a[2]);
}

// Some angles (Eigen's eulerAngles, its own ranges) whose rotation in `s` is m. Eigen's
// eulerAngles(i, j, k) is intrinsic; extrinsic abc is intrinsic CBA with the angles reversed.
inline std::array<double, 3> EigenEulerAngles(const TestSequence& s, const Eigen::Matrix3d& m) {
  if (s.intrinsic) {
    const Eigen::Vector3d e = m.eulerAngles(s.axes[0], s.axes[1], s.axes[2]);
    return {e[0], e[1], e[2]};
  }
  const Eigen::Vector3d e = m.eulerAngles(s.axes[2], s.axes[1], s.axes[0]);
  return {e[2], e[1], e[0]};
}

// Succeeds when the angles are in the canonical ranges of docs/conventions.md §3, `half_turn`
// being π (radians) or 180 (degrees): a1, a3 ∈ (−½turn, ½turn]; a2 ∈ [−¼turn, ¼turn] for
// Tait–Bryan, [0, ½turn] for proper.
inline ::testing::AssertionResult InCanonicalRange(bool proper, const std::array<double, 3>& a,
                                                   double half_turn = M_PI) {
  auto fail = [&](const std::string& what) {
    return ::testing::AssertionFailure()
           << what << " out of its canonical range in " << Describe(a)
           << (proper ? " (proper sequence)" : " (Tait–Bryan sequence)");
  };
  if (!(a[0] > -half_turn && a[0] <= half_turn)) return fail("a1");
  if (!(a[2] > -half_turn && a[2] <= half_turn)) return fail("a3");
  if (proper) {
    if (!(a[1] >= 0 && a[1] <= half_turn)) return fail("a2");
  } else {
    if (!(a[1] >= -half_turn / 2 && a[1] <= half_turn / 2)) return fail("a2");
  }
  return ::testing::AssertionSuccess();
}

// ---------------------------------------------------------------------------------------
// Frames (docs/conventions.md §5), computed here from the letters.
// ---------------------------------------------------------------------------------------

// The reference (forward, left, up) coordinates of a direction letter; compass aliases
// N S E W are F B R L.
inline Eigen::Vector3d DirectionVector(char letter) {
  switch (letter) {
    case 'F':
    case 'N':
      return {1, 0, 0};
    case 'B':
    case 'S':
      return {-1, 0, 0};
    case 'L':
    case 'W':
      return {0, 1, 0};
    case 'R':
    case 'E':
      return {0, -1, 0};
    case 'U':
      return {0, 0, 1};
    case 'D':
      return {0, 0, -1};
  }
  ADD_FAILURE() << "test bug: direction letter '" << letter << "'";
  return {0, 0, 0};
}

// T: columns are the reference coordinates of the triad's +x, +y, +z (v_ref = T·v_triad).
inline Eigen::Matrix3d TriadMatrix(const std::string& letters) {
  Eigen::Matrix3d t;
  for (int i = 0; i < 3; ++i) t.col(i) = DirectionVector(letters[i]);
  return t;
}

struct TestFrame {
  std::string text;   // as written in a spec: "ned" or "NED/FRD"
  std::string world;  // "NED"
  std::string body;   // "FRD"
};

struct TestPreset {
  const char* name;
  const char* world;
  const char* body;
};

// The preset table of docs/conventions.md §5, in its order.
inline const std::vector<TestPreset>& TestPresets() {
  static const std::vector<TestPreset> kPresets = {
      {"ros", "ENU", "FLU"},   {"ned", "NED", "FRD"},    {"ros_optical", "ENU", "RDF"},
      {"unity", "EUN", "RUF"}, {"unreal", "NEU", "FRU"}, {"direct3d", "EUN", "RUF"},
  };
  return kPresets;
}

inline TestFrame MakeTestFrame(const std::string& text) {
  for (const TestPreset& p : TestPresets()) {
    if (text == p.name) return {text, p.world, p.body};
  }
  const auto slash = text.find('/');
  return {text, text.substr(0, slash), text.substr(slash + 1)};
}

// R_b = C_w·R_a·C_bᵀ with C = T_bᵀ·T_a on each side (docs/conventions.md §5).
inline Eigen::Matrix3d FrameChangeOracle(const TestFrame& a, const TestFrame& b,
                                         const Eigen::Matrix3d& r_a) {
  const Eigen::Matrix3d c_w = TriadMatrix(b.world).transpose() * TriadMatrix(a.world);
  const Eigen::Matrix3d c_b = TriadMatrix(b.body).transpose() * TriadMatrix(a.body);
  return c_w * r_a * c_b.transpose();
}

// Every triad: one letter from each of F/B, L/R, U/D in any order (48, half left-handed).
inline std::vector<std::string> AllBodyTriads() {
  const std::array<std::array<char, 2>, 3> pairs = {{{'F', 'B'}, {'L', 'R'}, {'U', 'D'}}};
  const std::array<std::array<int, 3>, 6> perms = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  std::vector<std::string> out;
  for (const auto& p : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      std::string t(3, ' ');
      for (int i = 0; i < 3; ++i) t[i] = pairs[p[i]][(signs >> i) & 1];
      out.push_back(t);
    }
  }
  return out;
}

// The same triad written with the world's compass aliases (F→N, B→S, R→E, L→W).
inline std::string WithCompassAliases(std::string t) {
  for (char& c : t) {
    switch (c) {
      case 'F':
        c = 'N';
        break;
      case 'B':
        c = 'S';
        break;
      case 'R':
        c = 'E';
        break;
      case 'L':
        c = 'W';
        break;
      default:
        break;
    }
  }
  return t;
}

inline int Handedness(const std::string& triad) {
  return TriadMatrix(triad).determinant() > 0 ? 1 : -1;
}

// ---------------------------------------------------------------------------------------
// Specs (docs/conventions.md §2), parsed here from valid text.
// ---------------------------------------------------------------------------------------

enum class TestRep { kQuat, kEuler, kYpr, kRpy, kMatrix, kAxisAngle, kRotvec, kMrp };

struct TestSpec {
  TestRep rep = TestRep::kQuat;
  std::string sequence;  // kEuler only
  bool deg = false;
  bool xyzw = false;
  bool colmajor = false;
  bool orthonormalize = false;
  bool passive = false;
  std::string frame;  // "" for none

  bool HasAngle() const {
    return rep == TestRep::kEuler || rep == TestRep::kYpr || rep == TestRep::kRpy ||
           rep == TestRep::kAxisAngle || rep == TestRep::kRotvec;
  }
  int Count() const {
    switch (rep) {
      case TestRep::kQuat:
        return 4;
      case TestRep::kMatrix:
        return 9;
      case TestRep::kAxisAngle:
        return 4;
      default:
        return 3;
    }
  }
  // The Euler sequence behind euler / ypr / rpy (ypr and rpy are intrinsic ZYX).
  TestSequence Sequence() const {
    return ParseTestSequence(rep == TestRep::kEuler ? sequence : "ZYX");
  }
  // The canonical text (spec.h: defaults omitted; sequence, unit, order, orthonormalize,
  // passive; then the frame).
  std::string Text() const {
    static const char* kNames[] = {"quat",   "euler",     "ypr",    "rpy",
                                   "matrix", "axisangle", "rotvec", "mrp"};
    std::string t = kNames[static_cast<int>(rep)];
    if (rep == TestRep::kEuler) absl::StrAppend(&t, ":", sequence);
    if (deg) absl::StrAppend(&t, ":deg");
    if (xyzw) absl::StrAppend(&t, ":xyzw");
    if (colmajor) absl::StrAppend(&t, ":colmajor");
    if (orthonormalize) absl::StrAppend(&t, ":orthonormalize");
    if (passive) absl::StrAppend(&t, ":passive");
    if (!frame.empty()) absl::StrAppend(&t, "@", frame);
    return t;
  }
};

// Parses a valid spec text; the default words (rad, wxyz, rowmajor) are accepted.
inline TestSpec ParseTestSpec(const std::string& text) {
  TestSpec s;
  std::string body = text;
  const auto at = text.find('@');
  if (at != std::string::npos) {
    s.frame = text.substr(at + 1);
    body = text.substr(0, at);
  }
  std::vector<std::string> words = absl::StrSplit(body, ':');
  const std::string& r = words[0];
  size_t first_option = 1;
  if (r == "quat")
    s.rep = TestRep::kQuat;
  else if (r == "euler") {
    s.rep = TestRep::kEuler;
    s.sequence = words[1];
    first_option = 2;
  } else if (r == "ypr")
    s.rep = TestRep::kYpr;
  else if (r == "rpy")
    s.rep = TestRep::kRpy;
  else if (r == "matrix")
    s.rep = TestRep::kMatrix;
  else if (r == "axisangle")
    s.rep = TestRep::kAxisAngle;
  else if (r == "rotvec")
    s.rep = TestRep::kRotvec;
  else if (r == "mrp")
    s.rep = TestRep::kMrp;
  else
    ADD_FAILURE() << "test bug: representation '" << r << "'";
  for (size_t i = first_option; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (w == "deg")
      s.deg = true;
    else if (w == "xyzw")
      s.xyzw = true;
    else if (w == "colmajor")
      s.colmajor = true;
    else if (w == "orthonormalize")
      s.orthonormalize = true;
    else if (w == "passive")
      s.passive = true;
    else if (w != "rad" && w != "wxyz" && w != "rowmajor")
      ADD_FAILURE() << "test bug: " << w;
  }
  return s;
}

inline double AngleScale(const TestSpec& s) { return s.deg ? M_PI / 180 : 1.0; }

// The rotation (active, body-to-world, in the spec's own frame) that `v` means.
inline Eigen::Quaterniond Decode(const TestSpec& s, const double* v) {
  const double k = AngleScale(s);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  switch (s.rep) {
    case TestRep::kQuat:
      q = s.xyzw ? Eigen::Quaterniond(v[3], v[0], v[1], v[2])
                 : Eigen::Quaterniond(v[0], v[1], v[2], v[3]);
      q.normalize();
      break;
    case TestRep::kEuler:
    case TestRep::kYpr:
      q = EulerOracle(s.Sequence(), v[0] * k, v[1] * k, v[2] * k);
      break;
    case TestRep::kRpy:  // roll pitch yaw: intrinsic ZYX listed roll first
      q = EulerOracle(s.Sequence(), v[2] * k, v[1] * k, v[0] * k);
      break;
    case TestRep::kMatrix: {
      Eigen::Matrix3d m;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m(r, c) = s.colmajor ? v[3 * c + r] : v[3 * r + c];
      q = Eigen::Quaterniond(s.orthonormalize ? NearestRotation(m) : m);
      q.normalize();
      break;
    }
    case TestRep::kAxisAngle: {
      const Eigen::Vector3d axis(v[0], v[1], v[2]);
      if (axis.norm() > 0) q = Eigen::AngleAxisd(v[3] * k, axis.normalized());
      break;
    }
    case TestRep::kRotvec: {
      const Eigen::Vector3d r = Eigen::Vector3d(v[0], v[1], v[2]) * k;
      if (r.norm() > 0) q = Eigen::AngleAxisd(r.norm(), r.normalized());
      break;
    }
    case TestRep::kMrp: {
      const Eigen::Vector3d p(v[0], v[1], v[2]);
      if (p.norm() > 0) q = Eigen::AngleAxisd(4 * std::atan(p.norm()), p.normalized());
      break;
    }
  }
  return s.passive ? q.conjugate() : q;
}

inline Eigen::Quaterniond Decode(const TestSpec& s, const std::vector<double>& v) {
  return Decode(s, v.data());
}

// Writes s.Count() valid values meaning q, deliberately not canonical where the spec allows
// (either quaternion sign and a non-unit norm, angles off by 2π, non-unit axes, the longer
// MRP set, a rotation vector longer than π, a non-orthonormal matrix under orthonormalize).
inline void Encode(const TestSpec& s, Eigen::Quaterniond q, SeededRandom& rng, double* out) {
  if (s.passive) q = q.conjugate();
  const double k = AngleScale(s);
  switch (s.rep) {
    case TestRep::kQuat: {
      const double f = rng.Sign() * rng.Uniform(0.5, 2.0);
      if (s.xyzw) {
        out[0] = f * q.x();
        out[1] = f * q.y();
        out[2] = f * q.z();
        out[3] = f * q.w();
      } else {
        out[0] = f * q.w();
        out[1] = f * q.x();
        out[2] = f * q.y();
        out[3] = f * q.z();
      }
      break;
    }
    case TestRep::kEuler:
    case TestRep::kYpr:
    case TestRep::kRpy: {
      std::array<double, 3> a = EigenEulerAngles(s.Sequence(), q.toRotationMatrix());
      for (double& x : a) x += 2 * M_PI * rng.UniformInt(-1, 1);
      if (s.rep == TestRep::kRpy) std::swap(a[0], a[2]);
      for (int i = 0; i < 3; ++i) out[i] = a[i] / k;
      break;
    }
    case TestRep::kMatrix: {
      Eigen::Matrix3d m = q.toRotationMatrix();
      if (s.orthonormalize) {
        // R·S with S symmetric positive definite: its nearest rotation is R (polar form).
        Eigen::Matrix3d a;
        for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = rng.Uniform(-0.15, 0.15);
        const Eigen::Matrix3d spd = Eigen::Matrix3d::Identity() + 0.5 * (a + a.transpose());
        m = m * spd;
      }
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) (s.colmajor ? out[3 * c + r] : out[3 * r + c]) = m(r, c);
      break;
    }
    case TestRep::kAxisAngle: {
      const Eigen::AngleAxisd aa(q);
      Eigen::Vector3d axis = aa.axis() * rng.Uniform(0.1, 10);
      double angle = aa.angle();
      switch (rng.UniformInt(0, 2)) {
        case 0:
          break;
        case 1:
          axis = -axis;
          angle = -angle;
          break;
        case 2:
          angle -= 2 * M_PI;
          break;
      }
      out[0] = axis.x();
      out[1] = axis.y();
      out[2] = axis.z();
      out[3] = angle / k;
      break;
    }
    case TestRep::kRotvec: {
      const Eigen::AngleAxisd aa(q);
      double angle = aa.angle();
      if (angle > 0 && rng.Coin()) angle -= 2 * M_PI;  // |v| > π, same rotation
      const Eigen::Vector3d r = aa.axis() * angle / k;
      out[0] = r.x();
      out[1] = r.y();
      out[2] = r.z();
      break;
    }
    case TestRep::kMrp: {
      const Eigen::AngleAxisd aa(q);
      Eigen::Vector3d p = aa.axis() * std::tan(aa.angle() / 4);
      if (p.norm() > 0 && rng.Coin()) p = -p / p.squaredNorm();  // the longer set
      out[0] = p.x();
      out[1] = p.y();
      out[2] = p.z();
      break;
    }
  }
}

inline std::vector<double> Encode(const TestSpec& s, const Eigen::Quaterniond& q,
                                  SeededRandom& rng) {
  std::vector<double> v(s.Count());
  Encode(s, q, rng, v.data());
  return v;
}

// Succeeds when the output values follow docs/conventions.md §3 for their spec.
inline ::testing::AssertionResult IsCanonicalOutput(const TestSpec& s, const double* v) {
  const double half_turn = s.deg ? 180.0 : M_PI;
  switch (s.rep) {
    case TestRep::kQuat:
      return IsCanonicalUnitQuaternion(s.xyzw ? std::array<double, 4>{v[3], v[0], v[1], v[2]}
                                              : std::array<double, 4>{v[0], v[1], v[2], v[3]});
    case TestRep::kEuler:
    case TestRep::kYpr:
      return InCanonicalRange(s.Sequence().proper(), {v[0], v[1], v[2]}, half_turn);
    case TestRep::kRpy:
      return InCanonicalRange(false, {v[2], v[1], v[0]}, half_turn);
    case TestRep::kMatrix: {
      std::array<double, 9> m;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m[3 * r + c] = s.colmajor ? v[3 * c + r] : v[3 * r + c];
      return IsProperRotation(m);
    }
    case TestRep::kAxisAngle: {
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!(std::abs(n - 1) <= kUnitTol))
        return ::testing::AssertionFailure() << "axis of norm " << n;
      if (!(v[3] >= 0 && v[3] <= half_turn))
        return ::testing::AssertionFailure()
               << "angle " << v[3] << " outside [0, " << half_turn << "]";
      if (v[3] == 0 && !(v[0] == 1 && v[1] == 0 && v[2] == 0))
        return ::testing::AssertionFailure() << "the identity's axis is not (1, 0, 0)";
      return ::testing::AssertionSuccess();
    }
    case TestRep::kRotvec: {
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!(n <= half_turn * (1 + kUnitTol)))
        return ::testing::AssertionFailure() << "rotation vector of length " << n;
      return ::testing::AssertionSuccess();
    }
    case TestRep::kMrp: {
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!(n <= 1 + kUnitTol))
        return ::testing::AssertionFailure() << "MRP of length " << n << " (the longer set)";
      return ::testing::AssertionSuccess();
    }
  }
  return ::testing::AssertionFailure() << "test bug: representation";
}

inline ::testing::AssertionResult IsCanonicalOutput(const TestSpec& s,
                                                    const std::vector<double>& v) {
  return IsCanonicalOutput(s, v.data());
}

}  // namespace orient::testing

#endif  // ORIENT_TESTS_TESTING_ORACLE_H_

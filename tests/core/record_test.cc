// Tests for converting records (docs/conventions.md §8) through Converter and StreamConverter:
// vec, angvel, cov and cov6 items under every preset frame change and re-expressed between
// body and world axes by the sample's own rotation, against an oracle built here from the
// triad letters with Eigen; bad items (non-finite, asymmetric, not PSD) and their messages;
// covariances not provided (−1); mismatched item lists; continuity and resampling of records.
#include "internal/record.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "Eigen/Dense"
#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/convert.h"
#include "orient/core/frames.h"
#include "orient/core/output.h"
#include "orient/core/spec.h"
#include "orient/core/stream.h"
#include "tests/testing/matchers.h"
#include "tests/testing/oracle.h"
#include "tests/testing/random.h"

namespace orient {
namespace {

using ::orient::testing::Decode;
using ::orient::testing::Encode;
using ::orient::testing::FrameChangeOracle;
using ::orient::testing::IsOk;
using ::orient::testing::MakeTestFrame;
using ::orient::testing::ParseTestSpec;
using ::orient::testing::QuatNear;
using ::orient::testing::SeededRandom;
using ::orient::testing::StatusIs;
using ::orient::testing::StatusMatches;
using ::orient::testing::TestFrame;
using ::orient::testing::TestSpec;
using ::orient::testing::TriadMatrix;
using ::testing::AllOf;
using ::testing::HasSubstr;

// Items against the oracle: relative to the item's largest expected entry (or 1), both sides
// rounding a few dozen flops of O(1) values.
constexpr double kItemTol = 1e-12;
// Eigenvalues of an output covariance may dip below zero by rounding of the congruence.
constexpr double kEigenTol = 1e-12;
// Samples per frame pair or per representation pair.
constexpr int kSamples = 25;
constexpr double kDegPerRad = 180 / M_PI;

// ------------------------------------ The oracle ------------------------------------------

enum class Kind { kVec, kAngvel, kCov, kCov6 };

// One item as the test reads its text.
struct TItem {
  Kind kind;
  bool world;
  bool deg = false;
  int Width() const { return kind == Kind::kCov ? 9 : kind == Kind::kCov6 ? 36 : 3; }
};

// A record's text split by the test: orientation text ("" for none), items, frame text.
struct TRecord {
  std::string orientation;
  std::vector<TItem> items;
  std::string frame;

  int OrientationWidth() const {
    return orientation.empty() ? 0 : ParseTestSpec(orientation).Count();
  }
  int Width() const {
    int n = OrientationWidth();
    for (const TItem& it : items) n += it.Width();
    return n;
  }
};

TRecord ReadRecord(const std::string& text) {
  TRecord r;
  std::string body = text;
  if (const size_t at = text.find('@'); at != std::string::npos) {
    r.frame = text.substr(at + 1);
    body = text.substr(0, at);
  }
  for (std::string part : std::vector<std::string>(absl::StrSplit(body, '+'))) {
    if (const size_t eq = part.find('='); eq != std::string::npos) part = part.substr(eq + 1);
    const std::vector<std::string> w = absl::StrSplit(part, ':');
    TItem it{Kind::kVec, false};
    if (w[0] == "vec") {
      it.kind = Kind::kVec;
    } else if (w[0] == "angvel") {
      it.kind = Kind::kAngvel;
    } else if (w[0] == "cov") {
      it.kind = Kind::kCov;
    } else if (w[0] == "cov6") {
      it.kind = Kind::kCov6;
    } else {
      r.orientation = part;
      continue;
    }
    it.world = w[1] == "world";
    it.deg = w.size() > 2 && w[2] == "deg";
    r.items.push_back(it);
  }
  return r;
}

// C = T_bᵀ·T_a from the triad letters (docs/conventions.md §5); identity without frames.
struct Changes {
  Eigen::Matrix3d world = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d body = Eigen::Matrix3d::Identity();
};

Changes ChangesOf(const std::string& from_frame, const std::string& to_frame) {
  Changes c;
  if (from_frame.empty()) return c;
  const TestFrame a = MakeTestFrame(from_frame), b = MakeTestFrame(to_frame);
  c.world = TriadMatrix(b.world).transpose() * TriadMatrix(a.world);
  c.body = TriadMatrix(b.body).transpose() * TriadMatrix(a.body);
  return c;
}

Eigen::MatrixXd Read(const double* v, int n) {
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = v[n * i + j];
  return m;
}

Eigen::MatrixXd BlockDiag(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(6, 6);
  m.topLeftCorner(3, 3) = a;
  m.bottomRightCorner(3, 3) = b;
  return m;
}

// The items of one output record, from the input's items (values after the orientation):
// axis change C (det·C for axial parts), unit factor, then R or Rᵀ for a changed axes word,
// with R the active rotation in `to`'s frame. Everything as whole matrices, by Eigen.
std::vector<double> ExpectedItems(const TRecord& from, const TRecord& to, const double* in,
                                  const Eigen::Matrix3d& r) {
  const Changes ch = ChangesOf(from.frame, to.frame);
  std::vector<double> out;
  for (size_t i = 0; i < from.items.size(); ++i) {
    const TItem& f = from.items[i];
    const TItem& t = to.items[i];
    const Eigen::Matrix3d c = f.world ? ch.world : ch.body;
    const double det = c.determinant();
    // The re-expression: R to world, Rᵀ to body, none if the axes word stays.
    const Eigen::Matrix3d m = f.world == t.world ? Eigen::Matrix3d::Identity()
                              : t.world          ? r
                                                 : Eigen::Matrix3d(r.transpose());
    if (f.kind == Kind::kVec || f.kind == Kind::kAngvel) {
      const Eigen::Vector3d v(in[0], in[1], in[2]);
      double k = 1;
      if (f.kind == Kind::kAngvel)
        k = det * (f.deg == t.deg ? 1 : t.deg ? kDegPerRad : 1 / kDegPerRad);
      const Eigen::Vector3d u = m * (k * c * v);
      out.insert(out.end(), {u.x(), u.y(), u.z()});
    } else if (in[0] == -1) {
      out.insert(out.end(), in, in + f.Width());
    } else if (f.kind == Kind::kCov) {
      const TItem& fb = from.items[i - 1];
      const TItem& tb = to.items[i - 1];
      const double k = fb.kind != Kind::kAngvel || fb.deg == tb.deg ? 1
                       : tb.deg                                     ? kDegPerRad
                                                                    : 1 / kDegPerRad;
      const Eigen::Matrix3d s = Read(in, 3);
      const Eigen::Matrix3d o = m * (k * k * c * s * c.transpose()) * m.transpose();
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) out.push_back(o(a, b));
    } else {
      const Eigen::MatrixXd cc = BlockDiag(c, det * c), mm = BlockDiag(m, m);
      const Eigen::MatrixXd o = mm * cc * Read(in, 6) * cc.transpose() * mm.transpose();
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) out.push_back(o(a, b));
    }
    in += f.Width();
  }
  return out;
}

// A random SPD n×n matrix, row-major, of entries about `scale`.
void RandomSpd(SeededRandom& rng, int n, double scale, double* out) {
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = rng.Uniform(-1, 1);
  const Eigen::MatrixXd s = scale * (a * a.transpose() + 0.01 * Eigen::MatrixXd::Identity(n, n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out[n * i + j] = s(i, j);
}

// Random items for a record: vectors of entries up to 10, covariances SPD.
void RandomItems(SeededRandom& rng, const TRecord& rec, double* out) {
  for (const TItem& it : rec.items) {
    if (it.kind == Kind::kVec || it.kind == Kind::kAngvel) {
      for (int k = 0; k < 3; ++k) out[k] = rng.Uniform(-10, 10);
    } else {
      RandomSpd(rng, it.kind == Kind::kCov ? 3 : 6, rng.Uniform(0.01, 5), out);
    }
    out += it.Width();
  }
}

// Succeeds when each item of got is within kItemTol of want relative to its largest entry;
// every covariance exactly symmetric, and PSD unless `psd` is false or it was not provided.
::testing::AssertionResult ItemsNear(const TRecord& rec, const double* got,
                                     const std::vector<double>& want, bool psd = true) {
  size_t at = 0;
  for (size_t i = 0; i < rec.items.size(); ++i) {
    const int w = rec.items[i].Width();
    double largest = 1;
    for (int k = 0; k < w; ++k) largest = std::max(largest, std::fabs(want[at + k]));
    for (int k = 0; k < w; ++k) {
      if (!(std::fabs(got[at + k] - want[at + k]) <= kItemTol * largest)) {
        return ::testing::AssertionFailure() << "item " << i << " value " << k << ": got "
                                             << absl::StrFormat("%.17g", got[at + k]) << ", want "
                                             << absl::StrFormat("%.17g", want[at + k]);
      }
    }
    if (w >= 9 && got[at] != -1) {
      const int n = w == 9 ? 3 : 6;
      const Eigen::MatrixXd m = Read(got + at, n);
      if (m != m.transpose()) {
        return ::testing::AssertionFailure() << "item " << i << " is not exactly symmetric";
      }
      const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues()(0);
      if (psd && smallest < -kEigenTol * largest) {
        return ::testing::AssertionFailure()
               << "item " << i << " has eigenvalue " << smallest << " below zero";
      }
    }
    at += w;
  }
  return ::testing::AssertionSuccess();
}

// The active rotation in `to`'s frame of the rotation q (active, in from's frame).
Eigen::Matrix3d RotationInTo(const TRecord& from, const TRecord& to, const Eigen::Quaterniond& q) {
  if (from.frame.empty()) return q.toRotationMatrix();
  return FrameChangeOracle(MakeTestFrame(from.frame), MakeTestFrame(to.frame),
                           q.toRotationMatrix());
}

// Converts kSamples random records from `from` to `to` and checks every output against the
// oracle: the orientation (to kOracleTol) and the items.
void CheckAgainstOracle(const std::string& from_text, const std::string& to_text,
                        SeededRandom& rng) {
  SCOPED_TRACE(absl::StrCat(from_text, " -> ", to_text));
  absl::StatusOr<Converter> c = Converter::Create(from_text, to_text);
  ASSERT_THAT(c, IsOk());
  const TRecord from = ReadRecord(from_text), to = ReadRecord(to_text);
  ASSERT_EQ(c->input_width(), from.Width());
  ASSERT_EQ(c->output_width(), to.Width());
  const int fo = from.OrientationWidth(), to_o = to.OrientationWidth();
  std::vector<double> in(kSamples * from.Width());
  std::vector<Eigen::Quaterniond> qs;
  for (int s = 0; s < kSamples; ++s) {
    double* v = &in[s * from.Width()];
    const Eigen::Quaterniond q = testing::ToEigen(rng.Rotation());
    if (fo > 0) Encode(ParseTestSpec(from.orientation), q, rng, v);
    qs.push_back(fo > 0 ? Decode(ParseTestSpec(from.orientation), v) : q);
    RandomItems(rng, from, v + fo);
  }
  std::vector<double> out(kSamples * to.Width());
  std::vector<SampleStatus> st(kSamples);
  ASSERT_THAT(c->ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(st)), IsOk());
  for (int s = 0; s < kSamples; ++s) {
    SCOPED_TRACE(absl::StrCat("sample ", s));
    ASSERT_TRUE(st[s].ok()) << c->SampleToStatus(st[s]);
    const Eigen::Matrix3d r = fo > 0 ? RotationInTo(from, to, qs[s]) : Eigen::Matrix3d::Identity();
    const double* o = &out[s * to.Width()];
    if (to_o > 0) {
      ASSERT_TRUE(QuatNear(Decode(ParseTestSpec(to.orientation), o), Eigen::Quaterniond(r),
                           testing::kOracleTol));
    }
    ASSERT_TRUE(ItemsNear(to, o + to_o, ExpectedItems(from, to, &in[s * from.Width() + fo], r)));
  }
}

// Every kind in both axes, each cov after its vector.
std::string AllKinds(const std::string& orientation, const std::string& frame) {
  std::string s =
      absl::StrCat(orientation.empty() ? "" : orientation + "+",
                   "vw=vec:world+cov:world+vb=vec:body+cov:body+aw=angvel:world+cov:world+"
                   "ab=angvel:body:deg+cov:body+cov6:world+cov6:body");
  return frame.empty() ? s : absl::StrCat(s, "@", frame);
}

// ------------------------------------ Frame changes ---------------------------------------

TEST(RecordFrameChange, EveryItemKindUnderEveryPresetPair) {
  SeededRandom rng(801);
  ASSERT_EQ(Presets().size(), testing::TestPresets().size());
  for (size_t i = 0; i < Presets().size(); ++i) {
    // The test's table, which its oracle reads, is the core's.
    ASSERT_STREQ(Presets()[i].world, testing::TestPresets()[i].world);
    ASSERT_STREQ(Presets()[i].body, testing::TestPresets()[i].body);
  }
  for (const PresetInfo& a : Presets()) {
    for (const PresetInfo& b : Presets()) {
      CheckAgainstOracle(AllKinds("quat", a.name), AllKinds("ypr:deg", b.name), rng);
      CheckAgainstOracle(AllKinds("", a.name), AllKinds("", b.name), rng);
    }
  }
}

TEST(RecordFrameChange, AnAngularVelocityFlipsIntoALeftHandedFrame) {
  // ros (right-handed) to unity (left-handed): C_b maps FLU to RUF with det −1.
  const Changes ch = ChangesOf("ros", "unity");
  ASSERT_EQ(ch.body.determinant(), -1);
  absl::StatusOr<Converter> c =
      Converter::Create("vec:body+angvel:body@ros", "vec:body+angvel:body@unity");
  ASSERT_THAT(c, IsOk());
  absl::StatusOr<Converter::Sample> s = c->ConvertOne({1, 2, 3, 1, 2, 3});
  ASSERT_THAT(s, IsOk());
  const Eigen::Vector3d v = ch.body * Eigen::Vector3d(1, 2, 3);
  EXPECT_THAT(s->values, ::testing::ElementsAre(v.x(), v.y(), v.z(), -v.x(), -v.y(), -v.z()));
}

TEST(RecordFrameChange, MavrosFixedCases) {
  // NED → ENU world vector (x, y, z) → (y, x, −z); FRD → FLU body vector (x, −y, −z).
  absl::StatusOr<Converter> c =
      Converter::Create("quat+vec:world+vec:body@ned", "quat+vec:world+vec:body@ros");
  ASSERT_THAT(c, IsOk());
  absl::StatusOr<Converter::Sample> s = c->ConvertOne({1, 0, 0, 0, 1, 2, 3, 4, 5, 6});
  ASSERT_THAT(s, IsOk());
  EXPECT_THAT(std::vector<double>(s->values.begin() + 4, s->values.end()),
              ::testing::ElementsAre(2, 1, -3, 4, -5, -6));
  // A covariance with distinct variances: North's and East's swap.
  c = Converter::Create("vec:world+cov:world@ned", "vec:world+cov:world@ros");
  ASSERT_THAT(c, IsOk());
  s = c->ConvertOne({0, 0, 0, 1, 0.1, 0.2, 0.1, 2, 0.3, 0.2, 0.3, 3});
  ASSERT_THAT(s, IsOk());
  EXPECT_THAT(std::vector<double>(s->values.begin() + 3, s->values.end()),
              ::testing::ElementsAre(2, 0.1, -0.3, 0.1, 1, -0.2, -0.3, -0.2, 3));
  // Body angular rates FRD → FLU: (p, q, r) → (p, −q, −r), right-handed both.
  c = Converter::Create("angvel:body@ned", "angvel:body@ros");
  ASSERT_THAT(c, IsOk());
  s = c->ConvertOne({0.1, 0.2, 0.3});
  ASSERT_THAT(s, IsOk());
  EXPECT_THAT(s->values, ::testing::ElementsAre(0.1, -0.2, -0.3));
}

TEST(RecordFrameChange, UnityYawRightIsANegativeRosYawRateAndAPositionKeepsItsDirection) {
  // Unity body RUF: +y is up. Yawing right about up is +y in Unity's left-handed axes.
  absl::StatusOr<Converter> c =
      Converter::Create("quat+angvel:body+vec:world@unity", "quat+angvel:body+vec:world@ros");
  ASSERT_THAT(c, IsOk());
  // Unity world EUN: (east 1, up 2, north 3) is ENU (1, 3, 2).
  absl::StatusOr<Converter::Sample> s = c->ConvertOne({1, 0, 0, 0, 0, 0.5, 0, 1, 2, 3});
  ASSERT_THAT(s, IsOk());
  EXPECT_THAT(std::vector<double>(s->values.begin() + 4, s->values.end()),
              ::testing::ElementsAre(0, 0, -0.5, 1, 3, 2));
}

// ------------------------------------ Re-expression ---------------------------------------

TEST(RecordReexpress, BodyAndWorldByTheSamplesRotationInEveryRepresentation) {
  SeededRandom rng(802);
  const char* const reprs[] = {"quat",
                               "ypr:deg",
                               "matrix",
                               "rotvec",
                               "quat:passive",
                               "ypr:deg:passive",
                               "matrix:colmajor:passive",
                               "euler:xyz:deg",
                               "mrp",
                               "axisangle:deg",
                               "rotvec:passive"};
  const char* const frames[][2] = {{"", ""},         {"ned", "ned"},   {"ned", "ros"},
                                   {"ros", "unity"}, {"unity", "ned"}, {"NED/FLU", "EUN/RUF"}};
  const std::string body =
      "v=vec:body+cov:body+w=angvel:body+cov:body+a=angvel:body:deg+cov:body+cov6:body";
  const std::string world =
      "v=vec:world+cov:world+w=angvel:world:deg+cov:world+a=angvel:world+cov:world+cov6:world";
  for (const char* from_r : reprs) {
    for (const char* to_r : {"quat", "matrix:passive", "ypr:deg", "rotvec:deg:passive"}) {
      for (const auto& f : frames) {
        auto at = [](const char* fr) { return *fr ? absl::StrCat("@", fr) : std::string(); };
        const std::string fa = at(f[0]), fb = at(f[1]);
        CheckAgainstOracle(absl::StrCat(from_r, "+", body, fa), absl::StrCat(to_r, "+", world, fb),
                           rng);
        CheckAgainstOracle(absl::StrCat(from_r, "+", world, fa), absl::StrCat(to_r, "+", body, fb),
                           rng);
      }
    }
  }
}

TEST(RecordReexpress, MixesReexpressedAndKeptItems) {
  SeededRandom rng(803);
  CheckAgainstOracle("quat+vec:body+vec:world+cov6:body+angvel:world+cov:world@ned",
                     "quat+vec:world+vec:world+cov6:world+angvel:body+cov:body@ros", rng);
}

// Applies c to in (n samples) and returns the outputs; fails the test on a bad sample.
std::vector<double> MustConvert(const Converter& c, const std::vector<double>& in) {
  const size_t n = in.size() / c.input_width();
  std::vector<double> out(n * c.output_width());
  std::vector<SampleStatus> st(n);
  EXPECT_THAT(c.ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(st)), IsOk());
  for (const SampleStatus& s : st) EXPECT_TRUE(s.ok()) << c.SampleToStatus(s);
  return out;
}

// Converts a → b → a and compares the items of the round trip with the input's.
void CheckRoundTrip(const std::string& a, const std::string& b, SeededRandom& rng) {
  SCOPED_TRACE(absl::StrCat(a, " -> ", b, " -> back"));
  absl::StatusOr<Converter> there = Converter::Create(a, b);
  absl::StatusOr<Converter> back = Converter::Create(b, a);
  ASSERT_THAT(there, IsOk());
  ASSERT_THAT(back, IsOk());
  const TRecord ra = ReadRecord(a);
  const int w = ra.Width(), o = ra.OrientationWidth();
  std::vector<double> in(kSamples * w);
  for (int s = 0; s < kSamples; ++s) {
    if (o > 0)
      Encode(ParseTestSpec(ra.orientation), testing::ToEigen(rng.Rotation()), rng, &in[s * w]);
    RandomItems(rng, ra, &in[s * w + o]);
  }
  const std::vector<double> again = MustConvert(*back, MustConvert(*there, in));
  for (int s = 0; s < kSamples; ++s) {
    SCOPED_TRACE(absl::StrCat("sample ", s));
    if (o > 0) {
      ASSERT_TRUE(QuatNear(Decode(ParseTestSpec(ra.orientation), &again[s * w]),
                           Decode(ParseTestSpec(ra.orientation), &in[s * w]),
                           testing::kRoundTripTol));
    }
    ASSERT_TRUE(ItemsNear(ra, &again[s * w + o],
                          std::vector<double>(in.begin() + s * w + o, in.begin() + (s + 1) * w)));
  }
}

TEST(RecordRoundTrip, BodyToWorldAndBack) {
  SeededRandom rng(804);
  for (const char* r : {"quat", "ypr:deg", "matrix", "rotvec:passive", "euler:ZXZ:deg"}) {
    CheckRoundTrip(absl::StrCat(r, "+vec:body+cov:body+angvel:body:deg+cov:body+cov6:body@ned"),
                   "quat+vec:world+cov:world+angvel:world+cov:world+cov6:world@ros", rng);
  }
}

TEST(RecordRoundTrip, EveryPresetToEveryPresetAndBack) {
  SeededRandom rng(805);
  for (const PresetInfo& a : Presets()) {
    for (const PresetInfo& b : Presets()) {
      CheckRoundTrip(AllKinds("quat", a.name), AllKinds("matrix", b.name), rng);
      CheckRoundTrip(AllKinds("", a.name), AllKinds("", b.name), rng);
    }
  }
}

// ------------------------------------ Units -----------------------------------------------

TEST(RecordUnits, AngularVelocityRadToDegScalesItsCovarianceByTheFactorSquared) {
  absl::StatusOr<Converter> c =
      Converter::Create("angvel:body+cov:body+cov6:body", "angvel:body:deg+cov:body+cov6:body");
  ASSERT_THAT(c, IsOk());
  SeededRandom rng(806);
  std::vector<double> in(3 + 9 + 36);
  for (int k = 0; k < 3; ++k) in[k] = rng.Uniform(-3, 3);
  RandomSpd(rng, 3, 1, &in[3]);
  RandomSpd(rng, 6, 1, &in[12]);
  absl::StatusOr<Converter::Sample> s = c->ConvertOne(in);
  ASSERT_THAT(s, IsOk());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s->values[k], in[k] * kDegPerRad, 1e-13 * kDegPerRad);
  for (int k = 3; k < 12; ++k) {
    EXPECT_NEAR(s->values[k], in[k] * kDegPerRad * kDegPerRad, 1e-12 * kDegPerRad * kDegPerRad);
  }
  // cov6's rotations are always rad: untouched.
  for (int k = 12; k < 48; ++k) EXPECT_EQ(s->values[k], in[k]);
  // And back.
  SeededRandom rng2(807);
  CheckRoundTrip("angvel:world:deg+cov:world", "angvel:world+cov:world", rng2);
  CheckAgainstOracle("quat+angvel:body:deg+cov:body", "quat+angvel:world+cov:world", rng2);
}

// ------------------------------------ Bad input -------------------------------------------

constexpr char kBadFrom[] = "quat+gyro=angvel:body+gc=cov:body+accel=vec:world+cov6:world@ned";
constexpr char kBadTo[] = "quat+g=angvel:world+cov:world+a=vec:world+cov6:world@ros";

// The value names of kBadFrom, by the contract.
std::vector<std::string> BadFromNames() {
  std::vector<std::string> names = {"w", "x", "y", "z"};
  for (const char* c : {"x", "y", "z"}) names.push_back(absl::StrCat("gyro.", c));
  const char* axes[] = {"x", "y", "z", "rx", "ry", "rz"};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) names.push_back(absl::StrCat("gc.", axes[r], axes[k]));
  for (const char* c : {"x", "y", "z"}) names.push_back(absl::StrCat("accel.", c));
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < 6; ++k) names.push_back(absl::StrCat("cov6_1.", axes[r], "_", axes[k]));
  return names;
}

std::vector<double> GoodBadFromSample(SeededRandom& rng) {
  std::vector<double> v = {0.5, 0.5, -0.5, 0.5};
  const TRecord r = ReadRecord(kBadFrom);
  v.resize(r.Width());
  RandomItems(rng, r, &v[4]);
  return v;
}

TEST(RecordBadInput, ANonFiniteValueInAnyItemIsNamed) {
  absl::StatusOr<Converter> c = Converter::Create(kBadFrom, kBadTo);
  ASSERT_THAT(c, IsOk());
  SeededRandom rng(808);
  const std::vector<std::string> names = BadFromNames();
  ASSERT_EQ(static_cast<int>(names.size()), c->input_width());
  const double bad[] = {std::nan(""), INFINITY, -INFINITY};
  for (int k = 4; k < c->input_width(); ++k) {
    SCOPED_TRACE(names[k]);
    // The bad sample between two good ones.
    std::vector<double> in;
    for (int s = 0; s < 3; ++s) {
      const std::vector<double> v = GoodBadFromSample(rng);
      in.insert(in.end(), v.begin(), v.end());
    }
    in[c->input_width() + k] = bad[k % 3];
    std::vector<double> out(3 * c->output_width());
    std::vector<SampleStatus> st(3);
    ASSERT_THAT(c->ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(st)), IsOk());
    EXPECT_TRUE(st[0].ok());
    EXPECT_TRUE(st[2].ok());
    ASSERT_EQ(st[1].error, SampleError::kNonFinite);
    EXPECT_EQ(st[1].value_index, k);
    EXPECT_THAT(c->SampleToStatus(st[1]),
                StatusIs(absl::StatusCode::kInvalidArgument, absl::StrCat("(", names[k], ")")));
    for (int j = 0; j < c->output_width(); ++j) EXPECT_TRUE(std::isnan(out[c->output_width() + j]));
  }
}

// Converts one sample of kBadFrom and returns its status.
SampleStatus StatusOf(const Converter& c, const std::vector<double>& v) {
  std::vector<double> out(c.output_width());
  std::vector<SampleStatus> st(1);
  EXPECT_THAT(c.ConvertBatch(v, absl::MakeSpan(out), absl::MakeSpan(st)), IsOk());
  if (!st[0].ok()) {
    for (double x : out) EXPECT_TRUE(std::isnan(x));
  }
  return st[0];
}

TEST(RecordBadInput, AnAsymmetricCovarianceIsRejectedAtItsUpperElement) {
  absl::StatusOr<Converter> c = Converter::Create(kBadFrom, kBadTo);
  ASSERT_THAT(c, IsOk());
  SeededRandom rng(809);
  const int cov = 7, cov6 = 19;  // offsets of gc and cov6_1 in the record
  // (offset, row, column, size): which element to disturb.
  const struct {
    int offset, i, j, n;
    const char* upper;
    const char* lower;
  } cases[] = {{cov, 0, 1, 3, "gc.xy", "gc.yx"},
               {cov, 2, 1, 3, "gc.yz", "gc.zy"},
               {cov6, 1, 4, 6, "cov6_1.y_ry", "cov6_1.ry_y"},
               {cov6, 5, 0, 6, "cov6_1.x_rz", "cov6_1.rz_x"}};
  for (const auto& t : cases) {
    SCOPED_TRACE(t.upper);
    std::vector<double> v = GoodBadFromSample(rng);
    double largest = 0;
    for (int k = 0; k < t.n * t.n; ++k) largest = std::max(largest, std::fabs(v[t.offset + k]));
    // Within the tolerance (relative to the largest entry): accepted.
    v[t.offset + t.i * t.n + t.j] += 0.5 * kCovarianceTolerance * largest;
    EXPECT_TRUE(StatusOf(*c, v).ok());
    v[t.offset + t.i * t.n + t.j] += 2 * kCovarianceTolerance * largest;
    const SampleStatus st = StatusOf(*c, v);
    ASSERT_EQ(st.error, SampleError::kCovarianceNotSymmetric);
    EXPECT_EQ(st.value_index, t.offset + std::min(t.i, t.j) * t.n + std::max(t.i, t.j));
    EXPECT_NEAR(st.detail, 2.5 * kCovarianceTolerance, 0.1 * kCovarianceTolerance);
    EXPECT_THAT(c->SampleToStatus(st),
                StatusMatches(
                    absl::StatusCode::kInvalidArgument,
                    AllOf(HasSubstr("is not symmetric"), HasSubstr(t.upper), HasSubstr(t.lower))));
  }
}

TEST(RecordBadInput, ACovarianceNotPositiveSemidefiniteIsRejectedAtItsFirstValue) {
  absl::StatusOr<Converter> c = Converter::Create(kBadFrom, kBadTo);
  ASSERT_THAT(c, IsOk());
  SeededRandom rng(810);
  for (const auto& [offset, n, label] : {std::tuple<int, int, const char*>{7, 3, "gc"},
                                         std::tuple<int, int, const char*>{19, 6, "cov6_1"}}) {
    SCOPED_TRACE(label);
    for (double eigen : {-0.5 * kCovarianceTolerance, -2 * kCovarianceTolerance, -0.3}) {
      SCOPED_TRACE(eigen);
      // Q·diag(0, 1, 2, …)·Qᵀ scaled to a largest entry of 1, then `eigen` along the first
      // column of Q: its smallest eigenvalue is `eigen`, its largest entry 1 + O(eigen).
      Eigen::MatrixXd a(n, n);
      for (int i = 0; i < n * n; ++i) a(i / n, i % n) = rng.Uniform(-1, 1);
      const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
      Eigen::VectorXd d(n);
      for (int i = 0; i < n; ++i) d(i) = i;
      Eigen::MatrixXd s = q * d.asDiagonal() * q.transpose();
      s /= s.cwiseAbs().maxCoeff();
      s += eigen * q.col(0) * q.col(0).transpose();
      s = (0.5 * (s + s.transpose())).eval();
      std::vector<double> v = GoodBadFromSample(rng);
      for (int i = 0; i < n * n; ++i) v[offset + i] = s(i / n, i % n);
      const SampleStatus st = StatusOf(*c, v);
      if (eigen > -kCovarianceTolerance) {
        EXPECT_TRUE(st.ok()) << c->SampleToStatus(st);
        continue;
      }
      ASSERT_EQ(st.error, SampleError::kCovarianceNotPositiveSemidefinite);
      EXPECT_EQ(st.value_index, offset);
      EXPECT_NEAR(st.detail, eigen, 1e-12);
      EXPECT_THAT(c->SampleToStatus(st),
                  StatusMatches(absl::StatusCode::kInvalidArgument,
                                AllOf(HasSubstr(label), HasSubstr("not positive semi-definite"))));
    }
  }
}

// Collects a batch's outputs in vectors of its own.
class VectorSink : public OutputSink {
 public:
  Buffers Reserve(size_t outputs, int width, bool gimbal_flags, bool timestamps) override {
    values.assign(outputs * width, 0);
    gimbal.reset(new bool[outputs]);
    times.assign(timestamps ? outputs : 0, 0);
    return {absl::MakeSpan(values), absl::MakeSpan(gimbal.get(), gimbal_flags ? outputs : 0),
            absl::MakeSpan(times)};
  }
  std::vector<double> values;
  std::unique_ptr<bool[]> gimbal;
  std::vector<int64_t> times;
};

TEST(RecordBadInput, ACovarianceNotProvidedPassesUnchangedAndIsCounted) {
  absl::StatusOr<Converter> c = Converter::Create(kBadFrom, kBadTo);
  ASSERT_THAT(c, IsOk());
  SeededRandom rng(811);
  std::vector<double> a = GoodBadFromSample(rng), b = GoodBadFromSample(rng);
  // −1 then anything (here not even symmetric): not provided.
  b[7] = -1;
  b[8] = 42;
  b[19] = -1;
  b[20] = -7;
  std::vector<double> in = a;
  in.insert(in.end(), b.begin(), b.end());
  VectorSink sink;
  BatchReport report;
  ASSERT_THAT(c->Convert(in, {}, &sink, &report), IsOk());
  ASSERT_EQ(report.input_status.size(), 2u);
  EXPECT_TRUE(report.input_status[0].ok());
  EXPECT_EQ(report.input_status[0].flags & SampleStatus::kCovarianceNotProvided, 0);
  ASSERT_TRUE(report.input_status[1].ok()) << c->SampleToStatus(report.input_status[1]);
  EXPECT_NE(report.input_status[1].flags & SampleStatus::kCovarianceNotProvided, 0);
  EXPECT_EQ(report.counts.covariances_not_provided, 1);
  const int w = c->output_width();
  for (int k = 0; k < 9; ++k) EXPECT_EQ(sink.values[w + 7 + k], b[7 + k]);
  for (int k = 0; k < 36; ++k) EXPECT_EQ(sink.values[w + 19 + k], b[19 + k]);
  // The other items still change frame.
  const TRecord from = ReadRecord(kBadFrom), to = ReadRecord(kBadTo);
  const Eigen::Matrix3d r = RotationInTo(from, to, Decode(ParseTestSpec("quat"), b.data()));
  EXPECT_TRUE(ItemsNear(to, &sink.values[w + 4], ExpectedItems(from, to, &b[4], r)));
}

TEST(RecordBadInput, AnAllZeroCovariancePassesAsZeros) {
  absl::StatusOr<Converter> c = Converter::Create(kBadFrom, kBadTo);
  ASSERT_THAT(c, IsOk());
  SeededRandom rng(812);
  std::vector<double> v = GoodBadFromSample(rng);
  std::fill(v.begin() + 7, v.begin() + 16, 0.0);
  std::fill(v.begin() + 19, v.end(), 0.0);
  absl::StatusOr<Converter::Sample> s = c->ConvertOne(v);
  ASSERT_THAT(s, IsOk());
  for (int k = 7; k < 16; ++k) EXPECT_EQ(s->values[k], 0.0);
  for (int k = 19; k < c->output_width(); ++k) EXPECT_EQ(s->values[k], 0.0);
}

TEST(RecordBadInput, NeighboursOfABadSampleAreConvertedExactly) {
  absl::StatusOr<Converter> c = Converter::Create(kBadFrom, kBadTo);
  ASSERT_THAT(c, IsOk());
  SeededRandom rng(813);
  // 40 samples (more than a tile), every seventh bad in some way.
  const int n = 40, w = c->input_width(), ow = c->output_width();
  std::vector<double> in;
  for (int s = 0; s < n; ++s) {
    std::vector<double> v = GoodBadFromSample(rng);
    if (s % 7 == 3) v[8] += 1;                                    // asymmetric
    if (s % 7 == 5) v[19] = -v[19] - 1;                           // negative variance
    if (s % 7 == 6 && s % 2 == 0) v[0] = v[1] = v[2] = v[3] = 0;  // quaternion
    in.insert(in.end(), v.begin(), v.end());
  }
  std::vector<double> out(n * ow);
  std::vector<SampleStatus> st(n);
  ASSERT_THAT(c->ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(st)), IsOk());
  for (int s = 0; s < n; ++s) {
    SCOPED_TRACE(s);
    absl::StatusOr<Converter::Sample> one = c->ConvertOne(absl::MakeConstSpan(&in[s * w], w));
    ASSERT_EQ(one.ok(), st[s].ok());
    if (s % 7 == 3) {
      EXPECT_EQ(st[s].error, SampleError::kCovarianceNotSymmetric);
    }
    if (s % 7 == 5) {
      EXPECT_EQ(st[s].error, SampleError::kCovarianceNotPositiveSemidefinite);
    }
    if (!one.ok()) continue;
    for (int k = 0; k < ow; ++k) ASSERT_EQ(out[s * ow + k], one->values[k]) << k;
  }
}

TEST(RecordBadInput, MismatchedItemListsNameBothSpecs) {
  const std::pair<const char*, const char*> cases[] = {
      {"quat+vec:body", "quat+angvel:body"},         // kind
      {"quat+vec:body+cov:body", "quat+vec:body"},   // count
      {"quat+vec:body", "vec:body"},                 // orientation presence
      {"vec:world@ned", "quat+vec:world@ros"},       // the other way
      {"quat+cov6:body", "quat+vec:body+cov:body"},  // kind and count
      {"quat", "quat+vec:body"},                     // an orientation alone
  };
  for (const auto& [from, to] : cases) {
    SCOPED_TRACE(absl::StrCat(from, " -> ", to));
    absl::StatusOr<Spec> f = ParseSpec(from), t = ParseSpec(to);
    ASSERT_THAT(f, IsOk());
    ASSERT_THAT(t, IsOk());
    EXPECT_THAT(Converter::Create(from, to),
                StatusMatches(absl::StatusCode::kInvalidArgument,
                              AllOf(HasSubstr(absl::StrCat("'", FormatSpec(*f), "'")),
                                    HasSubstr(absl::StrCat("'", FormatSpec(*t), "'")))));
  }
  // Names may differ.
  EXPECT_THAT(Converter::Create("quat+a=vec:body", "quat+b=vec:body"), IsOk());
}

TEST(RecordBadInput, ReexpressingWithoutAnOrientationIsRefused) {
  EXPECT_THAT(
      Converter::Create("vec:body+cov:body@ned", "vec:world+cov:world@ros"),
      StatusMatches(absl::StatusCode::kInvalidArgument,
                    AllOf(HasSubstr("'vec:body+cov:body@ned'"),
                          HasSubstr("'vec:world+cov:world@ros'"), HasSubstr("no orientation"))));
  // The axes kept: a frame change alone is fine.
  EXPECT_THAT(Converter::Create("vec:body+cov:body@ned", "vec:body+cov:body@ros"), IsOk());
}

// ------------------------------------ SmallestEigenvalue ----------------------------------

TEST(SmallestEigenvalue, MatchesEigenForRandomSymmetricMatrices) {
  SeededRandom rng(814);
  for (int n : {3, 6}) {
    for (int trial = 0; trial < 500; ++trial) {
      Eigen::MatrixXd a(n, n);
      for (int i = 0; i < n * n; ++i) a(i / n, i % n) = rng.Uniform(-2, 2);
      Eigen::MatrixXd s = a + a.transpose();
      if (trial % 3 == 1) s = a * a.transpose();  // PSD
      if (trial % 3 == 2) {                       // rank-deficient: a zero eigenvalue
        Eigen::MatrixXd b = a;
        b.col(0).setZero();
        s = b * b.transpose();
      }
      std::vector<double> m(n * n);
      for (int i = 0; i < n * n; ++i) m[i] = s(i / n, i % n);
      const double want = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s).eigenvalues()(0);
      const double scale = s.cwiseAbs().maxCoeff();
      ASSERT_NEAR(internal::SmallestEigenvalue(m.data(), n), want, 1e-12 * scale)
          << "n " << n << " trial " << trial;
    }
  }
  // Diagonal, and reading the upper triangle only.
  const double d[9] = {3, 0, 0, 99, -2, 0, 99, 99, 5};
  EXPECT_EQ(internal::SmallestEigenvalue(d, 3), -2);
}

// ------------------------------------ Records without an orientation ----------------------

TEST(RecordWithoutOrientation, ChangesFrameOnly) {
  SeededRandom rng(815);
  CheckAgainstOracle("vec:world+cov:world+angvel:body+cov:body+cov6:body@ned",
                     "vec:world+cov:world+angvel:body:deg+cov:body+cov6:body@unity", rng);
  absl::StatusOr<Converter> c = Converter::Create("vec:world@ned", "vec:world@ros");
  ASSERT_THAT(c, IsOk());
  EXPECT_TRUE(c->is_record());
  EXPECT_EQ(c->output_orientation_width(), 0);
  EXPECT_FALSE(c->has_gimbal_flags());
  absl::StatusOr<Converter::Sample> s = c->ConvertOne({1, 2, 3});
  ASSERT_THAT(s, IsOk());
  EXPECT_THAT(s->values, ::testing::ElementsAre(2, 1, -3));
}

// ------------------------------------ Streams ---------------------------------------------

TEST(RecordStream, ContinuityUnflipsTheQuaternionAndLeavesItemsAlone) {
  const std::string from = "quat+vec:body+cov:body@ned", to = "quat+vec:world+cov:world@ros";
  absl::StatusOr<Converter> c = Converter::Create(from, to);
  ASSERT_THAT(c, IsOk());
  StreamOptions options;
  options.continuous = true;
  absl::StatusOr<StreamConverter> stream = StreamConverter::Create(*c, options);
  ASSERT_THAT(stream, IsOk());
  SeededRandom rng(816);
  // A slow rotation about an axis through 2π: its canonical output flips sign midway.
  const int n = 64, w = c->input_width(), ow = c->output_width();
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  std::vector<double> in;
  for (int s = 0; s < n; ++s) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(2 * M_PI * s / (n - 1) * 1.5, axis));
    std::vector<double> v = {q.w(), q.x(), q.y(), q.z()};
    v.resize(w);
    RandomItems(rng, ReadRecord(from), &v[4]);
    in.insert(in.end(), v.begin(), v.end());
  }
  StreamOutput out;
  ASSERT_THAT(stream->Process(in, {}, &out), IsOk());
  ASSERT_EQ(out.output_count, n);
  const std::vector<double> plain = MustConvert(*c, in);
  bool flipped = false;
  for (int s = 0; s < n; ++s) {
    SCOPED_TRACE(s);
    const double* o = &out.values[s * ow];
    const double* p = &plain[s * ow];
    if (s > 0) {
      const double* prev = &out.values[(s - 1) * ow];
      EXPECT_GE(o[0] * prev[0] + o[1] * prev[1] + o[2] * prev[2] + o[3] * prev[3], 0);
    }
    flipped = flipped || o[0] != p[0];
    for (int k = 0; k < 4; ++k) EXPECT_EQ(std::fabs(o[k]), std::fabs(p[k]));
    for (int k = 4; k < ow; ++k) ASSERT_EQ(o[k], p[k]) << k;
  }
  EXPECT_TRUE(flipped) << "the test's path never needed a sign flip";
}

// The shortest-arc slerp of two unit quaternions, written here (Shoemake 1985).
Eigen::Quaterniond OracleSlerp(Eigen::Quaterniond a, Eigen::Quaterniond b, double t) {
  if (a.dot(b) < 0) b.coeffs() = -b.coeffs();
  const double angle = std::acos(std::min(1.0, a.dot(b)));
  if (angle < 1e-9) return a;
  const double sa = std::sin(angle);
  Eigen::Quaterniond r;
  r.coeffs() = std::sin((1 - t) * angle) / sa * a.coeffs() + std::sin(t * angle) / sa * b.coeffs();
  return r;
}

TEST(RecordStream, ResamplingInterpolatesItemsAndReexpressesWithTheSlerpedOrientation) {
  const std::string from = "quat+v=vec:body+cov:body+angvel:body+cov6:body@ned";
  const std::string to = "quat+v=vec:world+cov:world+angvel:world:deg+cov6:world@ros";
  absl::StatusOr<Converter> c = Converter::Create(from, to);
  ASSERT_THAT(c, IsOk());
  StreamOptions options;
  options.resample_hz = 10;  // grid every 100 ms
  options.max_gap_ns = 400'000'000;
  absl::StatusOr<StreamConverter> stream = StreamConverter::Create(*c, options);
  ASSERT_THAT(stream, IsOk());
  SeededRandom rng(817);
  const TRecord rf = ReadRecord(from), rt = ReadRecord(to);
  const int w = c->input_width(), ow = c->output_width();
  // Samples at 30, 170, 290 ms, then a gap to 1010 ms and one more at 1130 ms.
  const std::vector<int64_t> times = {30'000'000, 170'000'000, 290'000'000, 1'010'000'000,
                                      1'130'000'000};
  std::vector<double> in;
  std::vector<Eigen::Quaterniond> qs;
  for (size_t s = 0; s < times.size(); ++s) {
    const Eigen::Quaterniond q = testing::ToEigen(rng.Rotation());
    qs.push_back(q);
    std::vector<double> v = {q.w(), q.x(), q.y(), q.z()};
    v.resize(w);
    RandomItems(rng, rf, &v[4]);
    in.insert(in.end(), v.begin(), v.end());
  }
  StreamOutput out;
  ASSERT_THAT(stream->Process(in, times, &out), IsOk());
  // Grid points 100 and 200 ms (between samples 0, 1 and 1, 2), then 1100 ms; 300 … 1000 ms
  // lie in the gap and are skipped.
  ASSERT_EQ(out.output_count, 3);
  EXPECT_THAT(out.timestamps_ns, ::testing::ElementsAre(100'000'000, 200'000'000, 1'100'000'000));
  ASSERT_EQ(out.gaps.size(), 1u);
  EXPECT_EQ(out.gaps[0].from_ns, 290'000'000);
  EXPECT_EQ(out.gaps[0].to_ns, 1'010'000'000);
  EXPECT_EQ(out.gaps[0].skipped_grid_points, 8);
  const int brackets[] = {0, 1, 3};
  for (int g = 0; g < 3; ++g) {
    SCOPED_TRACE(absl::StrCat("grid point ", out.timestamps_ns[g]));
    const int a = brackets[g], b = a + 1;
    const double f = static_cast<double>(out.timestamps_ns[g] - times[a]) / (times[b] - times[a]);
    // The orientation: slerp in the `to` frame between the two samples' rotations there.
    const Eigen::Quaterniond qa(RotationInTo(rf, rt, qs[a])), qb(RotationInTo(rf, rt, qs[b]));
    const Eigen::Quaterniond q = OracleSlerp(qa, qb, f);
    const double* o = &out.values[g * ow];
    ASSERT_TRUE(QuatNear(Decode(ParseTestSpec("quat"), o), q, 1e-12));
    // The items: lerped as input, then converted with the slerped rotation.
    std::vector<double> items(w - 4);
    for (int k = 4; k < w; ++k) items[k - 4] = in[a * w + k] + (in[b * w + k] - in[a * w + k]) * f;
    ASSERT_TRUE(ItemsNear(rt, o + 4, ExpectedItems(rf, rt, items.data(), q.toRotationMatrix())));
  }
  EXPECT_EQ(stream->summary().gaps, 1);
  EXPECT_EQ(stream->summary().skipped_grid_points, 8);
}

TEST(RecordStream, AStreamCountsCovariancesNotProvided) {
  absl::StatusOr<Converter> c = Converter::Create("vec:body+cov:body", "vec:body+cov:body");
  ASSERT_THAT(c, IsOk());
  absl::StatusOr<StreamConverter> stream = StreamConverter::Create(*c, StreamOptions());
  ASSERT_THAT(stream, IsOk());
  StreamOutput out;
  const std::vector<double> in = {1, 2, 3, -1, 0, 0, 0, 0, 0, 0, 0, 0,
                                  1, 2, 3, 1,  0, 0, 0, 1, 0, 0, 0, 1};
  ASSERT_THAT(stream->Process(in, {}, &out), IsOk());
  EXPECT_EQ(stream->summary().covariances_not_provided, 1);
  EXPECT_EQ(stream->summary().errors(), 0);
}

// A grid point between a sample whose covariance is not provided (−1) and one whose
// covariance is: the lerp of the two is neither −1 nor a covariance the sample gave. It must
// come out as not provided (−1, flagged), never as the blend.
TEST(RecordStream, ResamplingAcrossACovarianceNotProvidedKeepsItNotProvided) {
  absl::StatusOr<Converter> c =
      Converter::Create("quat+vec:body+cov:body", "quat+vec:body+cov:body");
  ASSERT_THAT(c, IsOk());
  StreamOptions options;
  options.resample_hz = 10;
  absl::StatusOr<StreamConverter> stream = StreamConverter::Create(*c, options);
  ASSERT_THAT(stream, IsOk());
  const std::vector<double> in = {1, 0, 0, 0, 1, 2, 3, -1, 0, 0, 0, 0, 0, 0, 0, 0,
                                  1, 0, 0, 0, 1, 2, 3, 4,  0, 0, 0, 4, 0, 0, 0, 4};
  StreamOutput out;
  ASSERT_THAT(stream->Process(in, {50'000'000, 150'000'000}, &out), IsOk());
  ASSERT_EQ(out.output_count, 1);
  const double* cov = &out.values[7];
  EXPECT_EQ(cov[0], -1) << "the grid point's covariance is a blend of −1 and a real one: "
                        << absl::StrJoin(std::vector<double>(cov, cov + 9), " ");
}

}  // namespace
}  // namespace orient

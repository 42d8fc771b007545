// Tests for orient/core/convert.h, the batch API through text specs: round trips between every pair
// of representations and options on seeded random rotations (every Euler sequence with
// TEST_P), the meaning of each option, gimbal-lock flags, and every invalid input of
// docs/conventions.md §4 with its per-sample error, message and unaffected neighbours.
#include "orient/core/convert.h"

#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "Eigen/Geometry"
#include "absl/strings/str_join.h"
#include "absl/types/span.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/rotation_matrix.h"
#include "tests/testing/matchers.h"
#include "tests/testing/oracle.h"
#include "tests/testing/random.h"

namespace orient {
namespace {

using ::orient::testing::AllTestSequences;
using ::orient::testing::ArrayNear;
using ::orient::testing::Decode;
using ::orient::testing::Describe;
using ::orient::testing::EigenToRowMajor;
using ::orient::testing::Encode;
using ::orient::testing::EulerOracle;
using ::orient::testing::FrameChangeOracle;
using ::orient::testing::InvalidArgumentQuoting;
using ::orient::testing::IsCanonicalOutput;
using ::orient::testing::IsOk;
using ::orient::testing::kElementTol;
using ::orient::testing::kGimbalLockedRotationTol;
using ::orient::testing::kNearSingularOffset;
using ::orient::testing::kRandomSamples;
using ::orient::testing::kRoundTripTol;
using ::orient::testing::MakeTestFrame;
using ::orient::testing::ParseTestSpec;
using ::orient::testing::QuatNear;
using ::orient::testing::SeededRandom;
using ::orient::testing::StatusIs;
using ::orient::testing::StatusMatches;
using ::orient::testing::TestSequence;
using ::orient::testing::TestSpec;
using ::orient::testing::ToEigen;
using ::orient::testing::ToOrient;
using ::testing::AllOf;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Outputs in degrees carry the radian rounding times 180/π.
constexpr double kDegTol = kRoundTripTol * testing::kDegreesPerRadianBound;
// Samples per pair of specs in the all-pairs sweeps (kRandomSamples for the main pairs).
constexpr int kSamplesPerPair = 100;

// Every representation and option, without frames (frames_test covers those, and a few
// pairs below mix them in).
const std::vector<std::string>& OptionSpecs() {
  static const std::vector<std::string> kSpecs = {
      "quat",
      "quat:xyzw",
      "quat:passive",
      "quat:xyzw:passive",
      "matrix",
      "matrix:colmajor",
      "matrix:orthonormalize",
      "matrix:colmajor:orthonormalize:passive",
      "matrix:passive",
      "axisangle",
      "axisangle:deg",
      "axisangle:passive",
      "rotvec",
      "rotvec:deg",
      "rotvec:deg:passive",
      "mrp",
      "mrp:passive",
      "ypr",
      "ypr:deg",
      "ypr:passive",
      "rpy",
      "rpy:deg",
      "rpy:deg:passive",
      "euler:ZXZ",
      "euler:xyz:deg",
  };
  return kSpecs;
}

Converter MustCreate(const std::string& from, const std::string& to) {
  absl::StatusOr<Converter> c = Converter::Create(from, to);
  EXPECT_THAT(c, IsOk()) << from << " -> " << to;
  return c.ok() ? *std::move(c) : *Converter::Create("quat", "quat");
}

struct Batch {
  std::vector<double> out;
  std::vector<SampleStatus> status;
};

Batch RunBatch(const Converter& c, const std::vector<double>& in) {
  const size_t n = in.size() / c.input_width();
  Batch b{std::vector<double>(n * c.output_width()), std::vector<SampleStatus>(n)};
  EXPECT_THAT(c.ConvertBatch(in, absl::MakeSpan(b.out), absl::MakeSpan(b.status)), IsOk());
  return b;
}

// The values of one sample as an array (a failure if the count is wrong).
template <size_t N>
std::array<double, N> A(const std::vector<double>& v) {
  std::array<double, N> a;
  a.fill(kNaN);
  EXPECT_EQ(v.size(), N);
  for (size_t i = 0; i < N && i < v.size(); ++i) a[i] = v[i];
  return a;
}

// The rotation the `to` values must mean for a sample whose rotation in `from` is q.
Eigen::Quaterniond ExpectedInTo(const TestSpec& from, const TestSpec& to,
                                const Eigen::Quaterniond& q) {
  if (from.frame.empty()) return q;
  return Eigen::Quaterniond(
      FrameChangeOracle(MakeTestFrame(from.frame), MakeTestFrame(to.frame), q.toRotationMatrix()));
}

// Converts n random rotations from → to in one batch and checks every output against the
// oracle: same rotation to kRoundTripTol and canonical (docs/conventions.md §3).
void CheckPair(const std::string& from, const std::string& to, int n, SeededRandom& rng) {
  SCOPED_TRACE(from + " -> " + to);
  const TestSpec f = ParseTestSpec(from), t = ParseTestSpec(to);
  absl::StatusOr<Converter> c = Converter::Create(from, to);
  ASSERT_THAT(c, IsOk());
  ASSERT_EQ(c->input_width(), f.Count());
  ASSERT_EQ(c->output_width(), t.Count());
  std::vector<Eigen::Quaterniond> truth(n);
  std::vector<double> in(n * f.Count());
  for (int i = 0; i < n; ++i) {
    truth[i] = ToEigen(rng.Rotation());
    Encode(f, truth[i], rng, &in[i * f.Count()]);
  }
  const Batch b = RunBatch(*c, in);
  for (int i = 0; i < n; ++i) {
    const double* out = &b.out[i * t.Count()];
    const std::vector<double> in_i(in.begin() + i * f.Count(), in.begin() + (i + 1) * f.Count());
    ASSERT_TRUE(b.status[i].ok()) << "sample " << i
                                  << " rejected: " << c->SampleToStatus(b.status[i]);
    ASSERT_TRUE(QuatNear(Decode(t, out), ExpectedInTo(f, t, truth[i]), kRoundTripTol))
        << "sample " << i << ", input " << absl::StrJoin(in_i, " ");
    ASSERT_TRUE(IsCanonicalOutput(t, out)) << "sample " << i;
  }
}

// --------------------------------- Creation -----------------------------------------------

TEST(ConverterCreate, ExposesSpecsAndWidths) {
  const Converter c = MustCreate("quat:xyzw@ned", "matrix:colmajor@ros");
  EXPECT_EQ(c.input_width(), 4);
  EXPECT_EQ(c.output_width(), 9);
  EXPECT_EQ(c.from().representation, Representation::kQuaternion);
  EXPECT_EQ(c.from().quaternion_order, QuaternionOrder::kXyzw);
  EXPECT_EQ(c.to().matrix_order, MatrixOrder::kColMajor);
  EXPECT_EQ(FormatSpec(c.to()), "matrix:colmajor@ros");
}

TEST(ConverterCreate, AcceptsStructuredSpecs) {
  absl::StatusOr<Spec> from = ParseSpec("ypr:deg");
  absl::StatusOr<Spec> to = ParseSpec("axisangle");
  ASSERT_THAT(from, IsOk());
  ASSERT_THAT(to, IsOk());
  absl::StatusOr<Converter> c = Converter::Create(*from, *to);
  ASSERT_THAT(c, IsOk());
  EXPECT_EQ(c->input_width(), 3);
  EXPECT_EQ(c->output_width(), 4);
}

TEST(ConverterCreate, RejectsInvalidStructuredSpec) {
  Spec bad;
  bad.representation = Representation::kEuler;  // no sequence
  EXPECT_THAT(Converter::Create(bad, Spec()), StatusIs(absl::StatusCode::kInvalidArgument));
  Spec deg_quat;
  deg_quat.unit = AngleUnit::kDegrees;
  EXPECT_THAT(Converter::Create(Spec(), deg_quat), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(ConverterCreate, RejectsBadTextSpecNamingTheWord) {
  EXPECT_THAT(Converter::Create("euler:ZYQ", "quat"), InvalidArgumentQuoting("ZYQ"));
  EXPECT_THAT(Converter::Create("quat", "ypr:grad"), InvalidArgumentQuoting("grad"));
  EXPECT_THAT(Converter::Create("quat@ned", "quat@nwu"), InvalidArgumentQuoting("nwu"));
}

TEST(ConverterCreate, RejectsFrameOnOneSideOnly) {
  EXPECT_THAT(Converter::Create("quat@ned", "quat"),
              StatusIs(absl::StatusCode::kInvalidArgument, "frame"));
  EXPECT_THAT(Converter::Create("quat", "matrix@NED/FRD"),
              StatusIs(absl::StatusCode::kInvalidArgument, "frame"));
}

// --------------------------------- Round trips --------------------------------------------

TEST(ConvertBatch, QuaternionToEveryRepresentationAndBack) {
  SeededRandom rng(601);
  for (const std::string& spec : OptionSpecs()) {
    CheckPair("quat", spec, kRandomSamples, rng);
    CheckPair(spec, "quat", kRandomSamples, rng);
  }
}

TEST(ConvertBatch, EveryPairOfRepresentationsAndOptions) {
  SeededRandom rng(602);
  for (const std::string& from : OptionSpecs()) {
    for (const std::string& to : OptionSpecs()) CheckPair(from, to, kSamplesPerPair, rng);
  }
}

// A → B → A gives the rotation back (compared as rotations, not values).
TEST(ConvertBatch, RoundTripThroughEveryPairKeepsTheRotation) {
  SeededRandom rng(603);
  for (const std::string& a : OptionSpecs()) {
    for (const std::string& b : OptionSpecs()) {
      SCOPED_TRACE(a + " -> " + b + " -> " + a);
      const TestSpec ta = ParseTestSpec(a);
      const Converter there = MustCreate(a, b), back = MustCreate(b, a);
      std::vector<Eigen::Quaterniond> truth(kSamplesPerPair);
      std::vector<double> in(kSamplesPerPair * ta.Count());
      for (int i = 0; i < kSamplesPerPair; ++i) {
        truth[i] = ToEigen(rng.Rotation());
        Encode(ta, truth[i], rng, &in[i * ta.Count()]);
      }
      const Batch mid = RunBatch(there, in);
      const Batch end = RunBatch(back, mid.out);
      for (int i = 0; i < kSamplesPerPair; ++i) {
        ASSERT_TRUE(end.status[i].ok());
        ASSERT_TRUE(QuatNear(Decode(ta, &end.out[i * ta.Count()]), truth[i], kRoundTripTol))
            << "sample " << i;
      }
    }
  }
}

TEST(ConvertBatch, FramesWithOptions) {
  SeededRandom rng(604);
  const std::pair<const char*, const char*> pairs[] = {
      {"quat:passive@ned", "euler:zxz:deg@unity"},
      {"matrix:colmajor@ros_optical", "rpy:deg:passive@unreal"},
      {"axisangle:deg@NWU/FLU", "quat:xyzw@NEU/FRU"},
      {"mrp:passive@direct3d", "rotvec@ros"},
      {"ypr:deg@ros", "matrix:orthonormalize:passive@ned"},
  };
  for (const auto& [from, to] : pairs) {
    CheckPair(from, to, kRandomSamples, rng);
    CheckPair(to, from, kRandomSamples, rng);
  }
}

// --------------------------------- Every Euler sequence -----------------------------------

class ConvertEulerTest : public ::testing::TestWithParam<TestSequence> {
 protected:
  std::string Spec(const std::string& options = "") const {
    return "euler:" + GetParam().name + options;
  }
};

INSTANTIATE_TEST_SUITE_P(AllSequences, ConvertEulerTest, ::testing::ValuesIn(AllTestSequences()),
                         [](const ::testing::TestParamInfo<TestSequence>& param_info) {
                           return std::string(param_info.param.intrinsic ? "Intrinsic_"
                                                                         : "Extrinsic_") +
                                  param_info.param.name;
                         });

TEST_P(ConvertEulerTest, QuaternionRoundTripsInEveryUnitAndDirection) {
  SeededRandom rng(611);
  for (const char* options : {"", ":rad", ":deg", ":passive", ":deg:passive", ":passive:deg"}) {
    CheckPair("quat", Spec(options), kRandomSamples, rng);
    CheckPair(Spec(options), "quat", kRandomSamples, rng);
  }
}

TEST_P(ConvertEulerTest, EveryOtherRepresentationAndOption) {
  SeededRandom rng(612);
  for (const std::string& other : OptionSpecs()) {
    CheckPair(Spec(":deg"), other, kSamplesPerPair, rng);
    CheckPair(other, Spec(":passive"), kSamplesPerPair, rng);
  }
}

TEST_P(ConvertEulerTest, EveryOtherSequence) {
  SeededRandom rng(613);
  for (const TestSequence& other : AllTestSequences()) {
    CheckPair(Spec(), "euler:" + other.name, kSamplesPerPair, rng);
    CheckPair("euler:" + other.name + ":deg", Spec(":deg"), kSamplesPerPair, rng);
  }
}

// Gimbal lock through the batch API: flagged in SampleStatus, third angle 0, rotation kept;
// the neighbours 1e-6 off are not flagged and round-trip to 1e-12.
TEST_P(ConvertEulerTest, GimbalLockIsFlaggedPerSample) {
  const TestSequence& s = GetParam();
  const std::vector<double> singular =
      s.proper() ? std::vector<double>{0, M_PI} : std::vector<double>{M_PI / 2, -M_PI / 2};
  const Converter c = MustCreate("quat", Spec());
  SeededRandom rng(614);
  for (double a2 : singular) {
    const double inward = (a2 > 1) ? -1 : 1;  // towards the inside of the range
    std::vector<double> in;
    std::vector<Eigen::Quaterniond> truth;
    for (int i = 0; i < 100; ++i) {
      for (double off : {0.0, kNearSingularOffset}) {
        const Eigen::Quaterniond q =
            EulerOracle(s, rng.Uniform(-M_PI, M_PI), a2 + inward * off, rng.Uniform(-M_PI, M_PI));
        truth.push_back(q);
        in.insert(in.end(), {q.w(), q.x(), q.y(), q.z()});
      }
    }
    const Batch b = RunBatch(c, in);
    for (size_t i = 0; i < truth.size(); ++i) {
      const bool locked = i % 2 == 0;
      SCOPED_TRACE(::testing::Message() << "a2 " << a2 << (locked ? " exactly" : " + 1e-6"));
      ASSERT_TRUE(b.status[i].ok());
      ASSERT_EQ(b.status[i].gimbal_lock, locked) << "sample " << i;
      const std::array<double, 3> out = {b.out[3 * i], b.out[3 * i + 1], b.out[3 * i + 2]};
      if (locked) {
        ASSERT_EQ(out[2], 0.0);
      }
      ASSERT_TRUE(QuatNear(EulerOracle(s, out), truth[i],
                           locked ? kGimbalLockedRotationTol : kRoundTripTol))
          << Describe(out);
    }
  }
}

TEST_P(ConvertEulerTest, GimbalLockIsReportedByConvertOneAndOnlyForEulerOutputs) {
  const TestSequence& s = GetParam();
  const double a2 = s.proper() ? M_PI : M_PI / 2;
  const Eigen::Quaterniond q = EulerOracle(s, 0.3, a2, -0.2);
  absl::StatusOr<Converter::Sample> euler =
      MustCreate("quat", Spec(":deg")).ConvertOne(std::vector<double>{q.w(), q.x(), q.y(), q.z()});
  ASSERT_THAT(euler, IsOk());
  EXPECT_TRUE(euler->gimbal_lock);
  EXPECT_EQ(euler->values[2], 0.0);
  absl::StatusOr<Converter::Sample> matrix =
      MustCreate(Spec(), "matrix").ConvertOne(std::vector<double>{0.3, a2, -0.2});
  ASSERT_THAT(matrix, IsOk());
  EXPECT_FALSE(matrix->gimbal_lock);
}

// Eigen's eulerAngles as the oracle for matrix → euler: our angles and Eigen's (in its own
// ranges) are the same rotation, and that rotation is the input matrix.
TEST_P(ConvertEulerTest, MatrixToEulerAgreesWithEigenEulerAngles) {
  const TestSequence& s = GetParam();
  const Converter c = MustCreate("matrix", Spec());
  SeededRandom rng(615);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Eigen::Quaterniond q = ToEigen(rng.Rotation());
    const Eigen::Matrix3d m = q.toRotationMatrix();
    const std::array<double, 9> values = EigenToRowMajor(m);
    absl::StatusOr<Converter::Sample> out = c.ConvertOne(values);
    ASSERT_THAT(out, IsOk());
    const std::array<double, 3> ours = A<3>(out->values);
    const std::array<double, 3> eigen = testing::EigenEulerAngles(s, m);
    ASSERT_TRUE(QuatNear(EulerOracle(s, ours), EulerOracle(s, eigen), kRoundTripTol))
        << "ours " << Describe(ours) << ", Eigen's " << Describe(eigen);
    ASSERT_TRUE(QuatNear(EulerOracle(s, ours), Eigen::Quaterniond(m), kRoundTripTol));
  }
}

// --------------------------------- Meaning of each option ---------------------------------

std::vector<double> MustConvertOne(const std::string& from, const std::string& to,
                                   const std::vector<double>& in) {
  absl::StatusOr<Converter::Sample> s = MustCreate(from, to).ConvertOne(in);
  EXPECT_THAT(s, IsOk()) << from << " -> " << to;
  return s.ok() ? s->values : std::vector<double>(ParseTestSpec(to).Count(), kNaN);
}

TEST(ConvertOptions, XyzwIsScalarLast) {
  const double h = std::sqrt(0.5);
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("quat", "quat:xyzw", {h, 0, h, 0})), {0, h, 0, h},
                        kElementTol));
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("quat:xyzw", "quat", {0, 0, h, h})), {h, 0, 0, h},
                        kElementTol));
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("quat:wxyz", "quat", {h, 0, 0, h})), {h, 0, 0, h},
                        kElementTol));
}

TEST(ConvertOptions, ColmajorIsTheTranspose) {
  const std::vector<double> rz90 = {0, -1, 0, 1, 0, 0, 0, 0, 1};  // row-major Rz(+90°)
  EXPECT_TRUE(ArrayNear(A<9>(MustConvertOne("matrix", "matrix:colmajor", rz90)),
                        {0, 1, 0, -1, 0, 0, 0, 0, 1}, kElementTol));
  const double h = std::sqrt(0.5);
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("matrix", "quat", rz90)), {h, 0, 0, h}, kElementTol));
  EXPECT_TRUE(
      ArrayNear(A<4>(MustConvertOne("matrix:colmajor", "quat", rz90)), {h, 0, 0, -h}, kElementTol));
  EXPECT_TRUE(
      ArrayNear(A<4>(MustConvertOne("matrix:rowmajor", "quat", rz90)), {h, 0, 0, h}, kElementTol));
}

// passive is the inverse, Rᵀ (world-to-body).
TEST(ConvertOptions, PassiveIsTheInverse) {
  SeededRandom rng(621);
  for (int i = 0; i < kRandomSamples; ++i) {
    const Quaternion q = rng.Rotation().Canonical();
    const std::array<double, 4> p =
        A<4>(MustConvertOne("quat", "quat:passive", {q.w(), q.x(), q.y(), q.z()}));
    ASSERT_TRUE(ArrayNear(p, q.Conjugate().wxyz(), kElementTol)) << Describe(q);
  }
  const double h = std::sqrt(0.5);
  EXPECT_TRUE(ArrayNear(A<3>(MustConvertOne("quat", "ypr:deg:passive", {h, 0, 0, h})), {-90, 0, 0},
                        kDegTol));
}

TEST(ConvertOptions, DegreesAreRadiansTimes180OverPi) {
  SeededRandom rng(622);
  for (int i = 0; i < kRandomSamples; ++i) {
    const std::vector<double> a = {rng.Uniform(-M_PI, M_PI), rng.Uniform(-1.5, 1.5),
                                   rng.Uniform(-M_PI, M_PI)};
    const std::array<double, 3> d = A<3>(MustConvertOne("ypr", "ypr:deg", a));
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(d[k], a[k] * 180 / M_PI, kDegTol);
  }
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("axisangle:deg", "axisangle", {0, 0, 3, 90})),
                        {0, 0, 1, M_PI / 2}, kElementTol));
  EXPECT_TRUE(ArrayNear(A<3>(MustConvertOne("rotvec:deg", "rotvec", {0, 90, 0})), {0, M_PI / 2, 0},
                        kElementTol));
}

// ypr is euler:ZYX; rpy is the same angles listed roll first, which is also extrinsic xyz.
TEST(ConvertOptions, YprAndRpyAreAliasesOfZyx) {
  SeededRandom rng(623);
  for (int i = 0; i < kRandomSamples; ++i) {
    const double yaw = rng.Uniform(-3, 3), pitch = rng.Uniform(-1.5, 1.5),
                 roll = rng.Uniform(-3, 3);
    const std::vector<double> ypr = {yaw, pitch, roll}, rpy = {roll, pitch, yaw};
    ASSERT_TRUE(ArrayNear(A<3>(MustConvertOne("ypr", "euler:ZYX", ypr)), A<3>(ypr), kRoundTripTol));
    ASSERT_TRUE(ArrayNear(A<3>(MustConvertOne("rpy", "ypr", rpy)), A<3>(ypr), kRoundTripTol));
    ASSERT_TRUE(ArrayNear(A<3>(MustConvertOne("ypr", "rpy", ypr)), A<3>(rpy), kRoundTripTol));
    ASSERT_TRUE(ArrayNear(A<3>(MustConvertOne("rpy", "euler:xyz", rpy)), A<3>(rpy), kRoundTripTol));
  }
}

// docs/conventions.md §6 through the text spec: rpy:deg 10 20 30.
TEST(ConvertOptions, RpyMatchesTheSeedFormulaVector) {
  const std::array<double, 4> expected = {0.95154852464378847, 0.038134576474850149,
                                          0.18930785741199999, 0.23929833774473031};
  EXPECT_TRUE(
      ArrayNear(A<4>(MustConvertOne("rpy:deg", "quat", {10, 20, 30})), expected, kElementTol));
  const std::vector<double> q(expected.begin(), expected.end());
  EXPECT_TRUE(ArrayNear(A<3>(MustConvertOne("quat", "rpy:deg", q)), {10, 20, 30}, kDegTol));
  EXPECT_TRUE(ArrayNear(A<3>(MustConvertOne("quat", "ypr:deg", q)), {30, 20, 10}, kDegTol));
}

// --------------------------------- Canonical outputs at the edges -------------------------

TEST(ConvertCanonical, HalfTurnQuaternionHasFirstNonZeroPositive) {
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("quat", "quat", {0, 0, -1, 0})), {0, 0, 1, 0}, 0));
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("quat", "quat", {0, -0.6, 0.8, 0})), {0, 0.6, -0.8, 0},
                        kElementTol));
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("matrix", "quat", {-1, 0, 0, 0, -1, 0, 0, 0, 1})),
                        {0, 0, 0, 1}, kElementTol));
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("quat", "quat:xyzw", {-1, 0, 0, 0})), {0, 0, 0, 1}, 0));
}

TEST(ConvertCanonical, YawHalfTurnIsPlus180) {
  for (const std::vector<double>& q :
       {std::vector<double>{0, 0, 0, 1}, std::vector<double>{0, 0, 0, -1},
        std::vector<double>{-0.0, -0.0, 0.0, 1}, std::vector<double>{0.0, 0.0, -0.0, -1}}) {
    SCOPED_TRACE(absl::StrJoin(q, " "));
    const std::array<double, 3> v = A<3>(MustConvertOne("quat", "ypr:deg", q));
    EXPECT_TRUE(ArrayNear(v, {180, 0, 0}, kDegTol)) << Describe(v);
    EXPECT_LE(v[0], 180.0);
  }
  // An input of −180 comes out in (−180, 180], i.e. as 180 to rounding.
  const std::array<double, 3> v = A<3>(MustConvertOne("ypr:deg", "ypr:deg", {-180, 10, 20}));
  EXPECT_GT(v[0], -180.0);
  EXPECT_LE(v[0], 180.0);
  EXPECT_TRUE(testing::AngleNear(v[0] * M_PI / 180, M_PI, kRoundTripTol)) << Describe(v);
  EXPECT_NEAR(v[1], 10, kDegTol);
  EXPECT_NEAR(v[2], 20, kDegTol);
}

TEST(ConvertCanonical, IdentityAxisAngleIsAxisXAngleZero) {
  for (const char* from : {"quat", "ypr", "rotvec", "mrp"}) {
    const TestSpec f = ParseTestSpec(from);
    std::vector<double> identity(f.Count(), 0);
    if (f.rep == testing::TestRep::kQuat) identity[0] = 1;
    EXPECT_EQ(A<4>(MustConvertOne(from, "axisangle", identity)),
              (std::array<double, 4>{1, 0, 0, 0}))
        << from;
    EXPECT_EQ(A<4>(MustConvertOne(from, "axisangle:deg", identity)),
              (std::array<double, 4>{1, 0, 0, 0}))
        << from;
  }
}

// --------------------------------- Invalid samples (docs/conventions.md §4) --------------------

struct BadSample {
  std::string spec;
  std::vector<double> values;
  SampleError error;
  ::testing::Matcher<const std::string&> message;  // what was wrong
};

// The value order as the message must name it ("w x y z", "x y z w", …).
std::string ValueOrder(const std::string& spec) {
  absl::StatusOr<Spec> s = ParseSpec(spec);
  EXPECT_THAT(s, IsOk());
  return s.ok() ? absl::StrJoin(ValueNames(*s), " ") : "";
}

// Puts a bad sample between two good ones in one batch: the bad one gets its error, NaN
// outputs and a message naming the spec, the value order and the fault; the good ones come
// back correct (docs/conventions.md §4).
void CheckBadSample(const BadSample& bad, SeededRandom& rng) {
  SCOPED_TRACE(bad.spec + " [" + absl::StrJoin(bad.values, " ") + "]");
  const TestSpec f = ParseTestSpec(bad.spec);
  const TestSpec t = ParseTestSpec("quat");
  const Converter c = MustCreate(bad.spec, "quat");
  ASSERT_EQ(static_cast<int>(bad.values.size()), f.Count()) << "test bug";
  const Eigen::Quaterniond before = ToEigen(rng.Rotation()), after = ToEigen(rng.Rotation());
  std::vector<double> in = Encode(f, before, rng);
  in.insert(in.end(), bad.values.begin(), bad.values.end());
  const std::vector<double> good2 = Encode(f, after, rng);
  in.insert(in.end(), good2.begin(), good2.end());

  const Batch b = RunBatch(c, in);
  ASSERT_EQ(b.status.size(), 3u);
  EXPECT_TRUE(b.status[0].ok());
  EXPECT_TRUE(b.status[2].ok());
  EXPECT_TRUE(QuatNear(Decode(t, &b.out[0]), before, kRoundTripTol)) << "sample before";
  EXPECT_TRUE(QuatNear(Decode(t, &b.out[8]), after, kRoundTripTol)) << "sample after";

  EXPECT_EQ(b.status[1].error, bad.error) << "got " << SampleErrorName(b.status[1].error)
                                          << ", expected " << SampleErrorName(bad.error);
  for (int k = 4; k < 8; ++k) EXPECT_TRUE(std::isnan(b.out[k])) << "output " << k - 4;
  EXPECT_THAT(c.SampleToStatus(b.status[1]), StatusMatches(absl::StatusCode::kInvalidArgument,
                                                           AllOf(bad.message, HasSubstr(bad.spec),
                                                                 HasSubstr(ValueOrder(bad.spec)))));
  EXPECT_THAT(c.SampleToStatus(b.status[0]), IsOk());

  // ConvertOne reports the same error as a status.
  const absl::StatusOr<Converter::Sample> one = c.ConvertOne(bad.values);
  const absl::Status expected = c.SampleToStatus(b.status[1]);
  EXPECT_THAT(one, StatusIs(absl::StatusCode::kInvalidArgument, std::string(expected.message())));
}

const ::testing::Matcher<const std::string&> kNonFiniteMessage =
    ContainsRegex("NaN|nan|finite|inf");

TEST(ConvertInvalid, NaNOrInfinityAnywhereIsAnErrorForThatSample) {
  SeededRandom rng(631);
  for (const char* spec :
       {"quat", "quat:xyzw", "ypr:deg", "euler:zxz", "rpy", "matrix", "matrix:orthonormalize",
        "matrix:colmajor", "axisangle:deg", "rotvec", "mrp:passive"}) {
    const TestSpec f = ParseTestSpec(spec);
    for (double bad : {kNaN, kInf, -kInf}) {
      for (int i = 0; i < f.Count(); ++i) {
        std::vector<double> values = Encode(f, ToEigen(rng.Rotation()), rng);
        values[i] = bad;
        CheckBadSample({spec, values, SampleError::kNonFinite, kNonFiniteMessage}, rng);
        // Which value was bad, and the bad value itself.
        const Converter c = MustCreate(spec, "ypr");
        std::vector<SampleStatus> status(1);
        std::vector<double> out(3);
        ASSERT_THAT(c.ConvertBatch(values, absl::MakeSpan(out), absl::MakeSpan(status)), IsOk());
        EXPECT_EQ(status[0].error, SampleError::kNonFinite);
        EXPECT_EQ(status[0].value_index, i) << spec;
        if (std::isnan(bad)) {
          EXPECT_TRUE(std::isnan(status[0].detail)) << status[0].detail;
        } else {
          EXPECT_EQ(status[0].detail, bad);
        }
      }
    }
  }
}

// The first bad value is the one reported.
TEST(ConvertInvalid, NonFiniteReportsTheFirstBadValue) {
  const Converter c = MustCreate("matrix", "quat");
  std::vector<SampleStatus> status(1);
  std::vector<double> out(4);
  ASSERT_THAT(c.ConvertBatch(std::vector<double>{1, 0, 0, 0, kInf, 0, kNaN, 0, 1},
                             absl::MakeSpan(out), absl::MakeSpan(status)),
              IsOk());
  EXPECT_EQ(status[0].error, SampleError::kNonFinite);
  EXPECT_EQ(status[0].value_index, 4);
}

TEST(ConvertInvalid, QuaternionNormBelowMinimumIsAnError) {
  SeededRandom rng(632);
  const auto norm_message = AllOf(HasSubstr("norm"), ContainsRegex("1e-0?9"));
  for (const std::vector<double>& v :
       {std::vector<double>{0, 0, 0, 0}, std::vector<double>{5e-10, 0, 0, 0},
        std::vector<double>{0, 3e-10, 0, -4e-10}}) {
    CheckBadSample({"quat", v, SampleError::kQuaternionNormTooSmall, norm_message}, rng);
    CheckBadSample({"quat:xyzw", v, SampleError::kQuaternionNormTooSmall, norm_message}, rng);
  }
  const Converter c = MustCreate("quat", "quat");
  std::vector<SampleStatus> status(1);
  std::vector<double> out(4);
  ASSERT_THAT(c.ConvertBatch(std::vector<double>{0, 3e-10, 0, -4e-10}, absl::MakeSpan(out),
                             absl::MakeSpan(status)),
              IsOk());
  EXPECT_NEAR(status[0].detail, 5e-10, 1e-20) << "detail is the norm";
}

TEST(ConvertInvalid, QuaternionNormJustAboveMinimumIsNormalised) {
  EXPECT_TRUE(
      ArrayNear(A<4>(MustConvertOne("quat", "quat", {1e-8, 0, 0, 0})), {1, 0, 0, 0}, kElementTol));
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("quat", "quat", {0, 0, 6e-9, 8e-9})), {0, 0, 0.6, 0.8},
                        kElementTol));
  EXPECT_TRUE(
      ArrayNear(A<4>(MustConvertOne("quat", "quat", {-4, 0, 0, 0})), {1, 0, 0, 0}, kElementTol));
}

// §4: "any other finite quaternion is normalised"; axis–angle axes need not be unit; any
// finite MRP is valid. The batch path must not overflow on squares of large values.
TEST(ConvertInvalid, ExtremeFiniteValuesAreAccepted) {
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("quat", "quat", {3e200, 0, 4e200, 0})),
                        {0.6, 0, 0.8, 0}, kElementTol));
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("quat:xyzw", "quat", {0, 4e200, 0, -3e200})),
                        {0.6, 0, -0.8, 0}, kElementTol));
  const double h = std::sqrt(0.5);
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("axisangle:deg", "quat", {0, 0, 1e300, 90})),
                        {h, 0, 0, h}, kElementTol));
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("axisangle:deg", "quat", {0, 0, 1e-170, 90})),
                        {h, 0, 0, h}, kElementTol));
  EXPECT_TRUE(
      ArrayNear(A<4>(MustConvertOne("mrp", "quat", {0, 1e200, 0})), {1, 0, 0, 0}, kElementTol));
}

TEST(ConvertInvalid, MatrixNotOrthonormalIsAnErrorUnlessOrthonormalize) {
  SeededRandom rng(633);
  const auto message = HasSubstr("orthonormal");
  const std::vector<double> stretched = {1, 0, 0, 0, 1.00001, 0, 0, 0, 1};
  const std::vector<double> sheared = {1, 0.01, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<double> zero(9, 0.0);
  for (const auto& m : {stretched, sheared, zero}) {
    CheckBadSample({"matrix", m, SampleError::kMatrixNotOrthonormal, message}, rng);
    CheckBadSample({"matrix:colmajor", m, SampleError::kMatrixNotOrthonormal, message}, rng);
  }
  // The error is beyond the tolerance, and reported.
  const Converter c = MustCreate("matrix", "quat");
  std::vector<SampleStatus> status(1);
  std::vector<double> out(4);
  ASSERT_THAT(c.ConvertBatch(stretched, absl::MakeSpan(out), absl::MakeSpan(status)), IsOk());
  EXPECT_GT(status[0].detail, kOrthonormalTolerance);
  // With orthonormalize: the nearest rotation (here the identity).
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("matrix:orthonormalize", "quat", stretched)),
                        {1, 0, 0, 0}, kElementTol));
  const Eigen::Matrix3d sheared_e = testing::RowMajorToEigen(A<9>(sheared));
  EXPECT_TRUE(QuatNear(
      Decode(ParseTestSpec("quat"), MustConvertOne("matrix:orthonormalize", "quat", sheared)),
      Eigen::Quaterniond(testing::NearestRotation(sheared_e)), kRoundTripTol));
}

TEST(ConvertInvalid, MatrixWithinToleranceIsAccepted) {
  // Diagonal element of MᵀM − I: (1 + 2e-7)² − 1 ≈ 4e-7 < 1e-6.
  const std::array<double, 9> m =
      A<9>(MustConvertOne("matrix", "matrix", {1, 0, 0, 0, 1 + 2e-7, 0, 0, 0, 1}));
  EXPECT_TRUE(testing::IsProperRotation(m));
}

TEST(ConvertInvalid, MatrixReflectionIsAnErrorUnlessOrthonormalize) {
  SeededRandom rng(634);
  const auto message = ContainsRegex("det|reflection");
  const std::vector<double> mirror_z = {1, 0, 0, 0, 1, 0, 0, 0, -1};
  const std::vector<double> minus_identity = {-1, 0, 0, 0, -1, 0, 0, 0, -1};
  for (const auto& m : {mirror_z, minus_identity}) {
    CheckBadSample({"matrix", m, SampleError::kMatrixReflection, message}, rng);
  }
  const Converter c = MustCreate("matrix", "quat");
  std::vector<SampleStatus> status(1);
  std::vector<double> out(4);
  ASSERT_THAT(c.ConvertBatch(minus_identity, absl::MakeSpan(out), absl::MakeSpan(status)), IsOk());
  EXPECT_NEAR(status[0].detail, -1, kElementTol) << "detail is the determinant";

  // A reflection with distinct singular values has a unique nearest rotation: accepted.
  const Eigen::Matrix3d u =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d v =
      Eigen::AngleAxisd(-1.1, Eigen::Vector3d(-2, 1, 0.5).normalized()).toRotationMatrix();
  const Eigen::Matrix3d a = u * Eigen::Vector3d(3, 2, -1).asDiagonal() * v.transpose();
  const std::array<double, 9> av = EigenToRowMajor(a);
  const std::vector<double> values(av.begin(), av.end());
  {
    // Both not orthonormal and det < 0: either error will do.
    const Converter reject = MustCreate("matrix", "quat");
    ASSERT_THAT(reject.ConvertBatch(values, absl::MakeSpan(out), absl::MakeSpan(status)), IsOk());
    EXPECT_THAT(status[0].error, ::testing::AnyOf(SampleError::kMatrixNotOrthonormal,
                                                  SampleError::kMatrixReflection));
  }
  EXPECT_TRUE(QuatNear(
      Decode(ParseTestSpec("quat"), MustConvertOne("matrix:orthonormalize", "quat", values)),
      Eigen::Quaterniond(Eigen::Matrix3d(u * v.transpose())), kRoundTripTol));
}

// orthonormalize through the batch path: c·R gives R for any scale c > 0.
TEST(ConvertInvalid, OrthonormalizeIgnoresScale) {
  SeededRandom rng(638);
  const Converter c = MustCreate("matrix:orthonormalize", "quat");
  for (double scale : {1e-300, 1e-200, 1e-100, 1e-3, 1e3, 1e100, 1e200, 1e300}) {
    const Quaternion q = rng.Rotation();
    std::array<double, 9> m = EigenToRowMajor(ToEigen(q).toRotationMatrix());
    for (double& v : m) v *= scale;
    absl::StatusOr<Converter::Sample> s = c.ConvertOne(m);
    ASSERT_THAT(s, IsOk()) << "scale " << scale;
    EXPECT_TRUE(QuatNear(Decode(ParseTestSpec("quat"), s->values), ToEigen(q), kRoundTripTol))
        << "scale " << scale;
  }
}

// orthonormalize cannot choose when the nearest rotation is not unique.
TEST(ConvertInvalid, DegenerateMatrixUnderOrthonormalizeIsAnError) {
  SeededRandom rng(635);
  const std::vector<double> zero(9, 0.0);
  const std::vector<double> rank_one = {1, 2, 3, 2, 4, 6, 3, 6, 9};
  for (const auto& m : {zero, rank_one}) {
    CheckBadSample({"matrix:orthonormalize", m, SampleError::kMatrixDegenerate,
                    ::testing::A<const std::string&>()},
                   rng);
  }
}

TEST(ConvertInvalid, ZeroAxisWithNonZeroAngleIsAnError) {
  SeededRandom rng(636);
  for (const char* spec : {"axisangle", "axisangle:deg", "axisangle:passive"}) {
    CheckBadSample({spec, {0, 0, 0, 0.5}, SampleError::kZeroAxis, HasSubstr("axis")}, rng);
    CheckBadSample({spec, {0, 0, 0, -90}, SampleError::kZeroAxis, HasSubstr("axis")}, rng);
  }
}

TEST(ConvertInvalid, ZeroAxisWithZeroAngleIsIdentity) {
  EXPECT_TRUE(ArrayNear(A<4>(MustConvertOne("axisangle", "quat", {0, 0, 0, 0})), {1, 0, 0, 0}, 0));
  EXPECT_TRUE(
      ArrayNear(A<4>(MustConvertOne("axisangle:deg", "quat", {0, 0, 0, 0})), {1, 0, 0, 0}, 0));
}

TEST(ConvertInvalid, BadSamplesInALongBatchLeaveTheOthersCorrect) {
  SeededRandom rng(637);
  const TestSpec f = ParseTestSpec("quat:xyzw");
  const Converter c = MustCreate("quat:xyzw", "ypr:deg");
  const TestSpec t = ParseTestSpec("ypr:deg");
  std::vector<double> in;
  std::vector<Eigen::Quaterniond> truth;
  for (int i = 0; i < kRandomSamples; ++i) {
    truth.push_back(ToEigen(rng.Rotation()));
    const std::vector<double> v = Encode(f, truth.back(), rng);
    in.insert(in.end(), v.begin(), v.end());
  }
  for (int i = 7; i < kRandomSamples; i += 13) in[4 * i + i % 4] = (i % 2) ? kNaN : -kInf;
  for (int i = 11; i < kRandomSamples; i += 29)
    std::fill(in.begin() + 4 * i, in.begin() + 4 * i + 4, 0.0);
  const Batch b = RunBatch(c, in);
  for (int i = 0; i < kRandomSamples; ++i) {
    const bool zero = i >= 11 && (i - 11) % 29 == 0;
    const bool nonfinite = i >= 7 && (i - 7) % 13 == 0;
    if (zero) {  // written after the non-finite values, so it wins
      ASSERT_EQ(b.status[i].error, SampleError::kQuaternionNormTooSmall) << i;
    } else if (nonfinite) {
      ASSERT_EQ(b.status[i].error, SampleError::kNonFinite) << i;
      ASSERT_EQ(b.status[i].value_index, i % 4) << i;
    } else {
      ASSERT_TRUE(b.status[i].ok()) << i;
      ASSERT_TRUE(QuatNear(Decode(t, &b.out[3 * i]), truth[i], kRoundTripTol)) << i;
    }
  }
}

// --------------------------------- The two halves of ConvertBatch -----------------------

TEST(ConvertHalves, ToQuaternionsThenFromQuaternionsIsConvertBatch) {
  SeededRandom rng(641);
  const std::pair<const char*, const char*> pairs[] = {
      {"ypr:deg@ned", "matrix:passive@ros"},
      {"quat:xyzw", "euler:zxz:deg"},
      {"axisangle@NWU/FLU", "rpy:passive@NEU/FRU"},
      {"mrp", "quat:xyzw:passive"},
  };
  for (const auto& [from, to] : pairs) {
    SCOPED_TRACE(std::string(from) + " -> " + to);
    const TestSpec f = ParseTestSpec(from), t = ParseTestSpec(to);
    const Converter c = MustCreate(from, to);
    const int n = 200;
    std::vector<double> in;
    std::vector<Eigen::Quaterniond> truth;
    for (int i = 0; i < n; ++i) {
      truth.push_back(ToEigen(rng.Rotation()));
      const std::vector<double> v = Encode(f, truth.back(), rng);
      in.insert(in.end(), v.begin(), v.end());
    }
    std::fill(in.begin() + f.Count() * 5, in.begin() + f.Count() * 6, kNaN);  // one bad sample
    const Batch whole = RunBatch(c, in);

    std::vector<double> q(4 * n), out(n * t.Count());
    std::vector<SampleStatus> status(n);
    ASSERT_THAT(c.ToQuaternions(in, absl::MakeSpan(q), absl::MakeSpan(status)), IsOk());
    for (int i = 0; i < n; ++i) {
      if (i == 5) {
        EXPECT_EQ(status[i].error, SampleError::kNonFinite);
        for (int k = 0; k < 4; ++k) EXPECT_TRUE(std::isnan(q[4 * i + k]));
        continue;
      }
      ASSERT_TRUE(status[i].ok()) << i;
      // The active rotation in `to`'s frame, before `to`'s passive.
      TestSpec t_active = t;
      t_active.passive = false;
      const Eigen::Quaterniond expected = ExpectedInTo(f, t_active, truth[i]);
      const Quaternion got =
          Quaternion::FromUnitWxyzUnchecked(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]);
      ASSERT_NEAR(std::sqrt(got.Dot(got)), 1, testing::kUnitTol) << i;
      ASSERT_TRUE(QuatNear(got, expected, kRoundTripTol)) << i;
    }
    ASSERT_THAT(c.FromQuaternions(q, absl::MakeSpan(out), absl::MakeSpan(status)), IsOk());
    EXPECT_EQ(status[5].error, SampleError::kNonFinite) << "the error is kept";
    for (int k = 0; k < t.Count(); ++k) EXPECT_TRUE(std::isnan(out[5 * t.Count() + k]));
    for (int i = 0; i < n; ++i) {
      if (i == 5) continue;
      ASSERT_TRUE(status[i].ok()) << i;
      EXPECT_EQ(status[i].gimbal_lock, whole.status[i].gimbal_lock) << i;
      // To rounding, relative to the value: the halves normalise a quaternion input, which
      // the whole batch skips for a scale-free (Euler) output.
      for (int k = 0; k < t.Count(); ++k) {
        const double want = whole.out[i * t.Count() + k];
        ASSERT_NEAR(out[i * t.Count() + k], want, kElementTol * std::fmax(1, std::fabs(want)))
            << "sample " << i << " value " << k;
      }
    }
  }
}

TEST(ConvertHalves, SizesAreChecked) {
  const Converter c = MustCreate("ypr", "matrix");
  const std::vector<double> in = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};  // two samples
  std::vector<double> q(8), short_q(4), out(18);
  std::vector<SampleStatus> status(2);
  EXPECT_THAT(c.ToQuaternions(in, absl::MakeSpan(short_q), absl::MakeSpan(status)),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(
      c.ToQuaternions(std::vector<double>(5, 0.1), absl::MakeSpan(q), absl::MakeSpan(status)),
      StatusIs(absl::StatusCode::kInvalidArgument));
  ASSERT_THAT(c.ToQuaternions(in, absl::MakeSpan(q), absl::MakeSpan(status)), IsOk());
  std::vector<double> short_out(9);
  EXPECT_THAT(c.FromQuaternions(q, absl::MakeSpan(short_out), absl::MakeSpan(status)),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(c.FromQuaternions(q, absl::MakeSpan(out), absl::MakeSpan(status)), IsOk());
}

// --------------------------------- Batch sizes --------------------------------------------

TEST(ConvertBatchSize, InputNotAMultipleOfWidthNamesBothCounts) {
  const Converter c = MustCreate("quat", "ypr");
  std::vector<double> out(3);
  std::vector<SampleStatus> status(1);
  const std::vector<double> in(7, 0.5);
  EXPECT_THAT(
      c.ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(status)),
      StatusMatches(absl::StatusCode::kInvalidArgument, AllOf(HasSubstr("4"), HasSubstr("7"))));
}

TEST(ConvertBatchSize, WrongOutputOrStatusSizeIsAnError) {
  const Converter c = MustCreate("quat", "matrix");
  const std::vector<double> in = {1, 0, 0, 0, 1, 0, 0, 0};  // two samples
  std::vector<double> out(18), short_out(9);
  std::vector<SampleStatus> status(2), short_status(1);
  EXPECT_THAT(c.ConvertBatch(in, absl::MakeSpan(short_out), absl::MakeSpan(status)),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(c.ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(short_status)),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(c.ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(status)), IsOk());
}

TEST(ConvertBatchSize, EmptyBatchIsOk) {
  const Converter c = MustCreate("quat", "matrix");
  std::vector<double> in, out;
  std::vector<SampleStatus> status;
  EXPECT_THAT(c.ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(status)), IsOk());
}

TEST(ConvertOne, WrongCountNamesExpectedAndGiven) {
  EXPECT_THAT(
      MustCreate("ypr", "quat").ConvertOne(std::vector<double>{1, 2, 3, 4, 5}),
      StatusMatches(absl::StatusCode::kInvalidArgument, AllOf(HasSubstr("3"), HasSubstr("5"))));
  EXPECT_THAT(
      MustCreate("matrix", "quat").ConvertOne(std::vector<double>{1, 0, 0, 0, 1, 0, 0}),
      StatusMatches(absl::StatusCode::kInvalidArgument, AllOf(HasSubstr("9"), HasSubstr("7"))));
}

// --------------------------------- Names --------------------------------------------------

TEST(SampleErrorName, IsStableSnakeCaseAndDistinct) {
  EXPECT_EQ(SampleErrorName(SampleError::kNonFinite), "non_finite");
  std::set<std::string> names = {std::string(SampleErrorName(SampleError::kNone))};
  for (SampleError e : kSampleErrors) {
    const std::string name(SampleErrorName(e));
    EXPECT_THAT(name, ::testing::MatchesRegex("[a-z]+(_[a-z]+)*"));
    EXPECT_NE(name, "unknown");
    names.insert(name);
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(kSampleErrorKinds));
}

}  // namespace
}  // namespace orient

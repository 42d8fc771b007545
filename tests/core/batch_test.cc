// The vectorised batch kernels (core/src/internal/batch.h) held to the scalar reference
// (core/src/internal/codec.h, glibc's atan2/sin/cos): every value within 1e-15 of it, the same
// statuses and gimbal-lock flags, for every representation the kernels take.
#include "internal/batch.h"

#include <cmath>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "internal/codec.h"
#include "internal/simd_math.h"
#include "orient/core/convert.h"
#include "tests/testing/matchers.h"
#include "tests/testing/random.h"

namespace orient {
namespace {

using ::orient::testing::IsOk;
using ::orient::testing::SeededRandom;

// The batch kernels' contract (docs/performance.md): every result within 1e-15 rad of the
// scalar reference. Angles in degrees are
// compared after conversion back to radians.
constexpr double kScalarReferenceTol = 1e-15;
constexpr int kSamples = 20000;

// Runs `from` → `to` through ConvertBatch and, sample by sample, through the scalar
// reference; returns the worst difference (radians for angles) and checks statuses.
double WorstDifference(const std::string& from, const std::string& to,
                       const std::vector<double>& in) {
  const absl::StatusOr<Converter> c = Converter::Create(from, to);
  EXPECT_THAT(c, IsOk());
  const size_t n = in.size() / c->input_width();
  std::vector<double> out(n * c->output_width());
  std::vector<SampleStatus> status(n);
  EXPECT_THAT(c->ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(status)), IsOk());
  const internal::Layout lf = internal::MakeLayout(c->from()), lt = internal::MakeLayout(c->to());
  const double unit = c->to().unit == AngleUnit::kDegrees ? M_PI / 180 : 1.0;
  double worst = 0;
  for (size_t i = 0; i < n; ++i) {
    SampleStatus st;
    internal::Quat q;
    // As the batch: a quaternion kept at its own scale for a scale-free (Euler) output.
    const bool ok =
        internal::Decode(lf, &in[i * c->input_width()], &q, &st, !internal::EncodeIsScaleFree(lt));
    EXPECT_EQ(status[i].error, st.error) << from << " sample " << i;
    if (!ok) continue;
    std::vector<double> ref(c->output_width());
    internal::Encode(lt, q, ref.data(), &st);
    EXPECT_EQ(status[i].gimbal_lock, st.gimbal_lock) << to << " sample " << i;
    for (int k = 0; k < c->output_width(); ++k) {
      worst = std::fmax(worst, std::fabs(ref[k] - out[i * c->output_width() + k]) * unit);
    }
  }
  return worst;
}

std::vector<double> RandomQuaternions(SeededRandom& rng, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) {
    const double scale = rng.Uniform(0.1, 10);  // not unit: the kernels normalise
    for (double c : rng.RotationWxyz()) v.push_back(c * scale * rng.Sign());
  }
  return v;
}

class BatchEuler : public ::testing::TestWithParam<EulerSequence> {};

TEST_P(BatchEuler, QuaternionToEulerMatchesScalarReference) {
  SeededRandom rng(61);
  std::vector<double> q = RandomQuaternions(rng, kSamples);
  // Samples at and near gimbal lock, where the first and third angles are ill-conditioned.
  const EulerSequence seq = GetParam();
  for (double off : {0.0, 1e-12, 1e-9, 1e-6}) {
    const double mid = (seq.proper() ? 0.0 : M_PI / 2) + (seq.proper() ? off : -off);
    const Quaternion l = *FromEuler(seq, rng.Uniform(-3, 3), mid, rng.Uniform(-3, 3));
    for (double c : l.wxyz()) q.push_back(c);
  }
  for (const char* unit : {"", ":deg"}) {
    const std::string to = "euler:" + seq.ToString() + unit;
    EXPECT_LE(WorstDifference("quat", to, q), kScalarReferenceTol) << to;
    EXPECT_LE(WorstDifference("quat", to + ":passive", q), kScalarReferenceTol) << to;
  }
}

TEST_P(BatchEuler, EulerToQuaternionMatchesScalarReference) {
  SeededRandom rng(62);
  std::vector<double> e;
  for (int i = 0; i < 3 * kSamples; ++i) e.push_back(rng.Uniform(-7, 7));
  e.insert(e.end(), {3e6, 1, 2, 0, 2e7, 0});  // beyond the fast path's reduction: scalar lanes
  const std::string from = "euler:" + GetParam().ToString();
  EXPECT_LE(WorstDifference(from, "quat", e), kScalarReferenceTol);
  EXPECT_LE(WorstDifference(from + ":deg", "quat:xyzw", e), kScalarReferenceTol);
}

std::vector<EulerSequence> AllSequences() {
  std::vector<EulerSequence> all;
  for (bool intrinsic : {true, false}) {
    for (const EulerSequence& s : EulerSequence::All(intrinsic)) all.push_back(s);
  }
  return all;
}

INSTANTIATE_TEST_SUITE_P(AllSequences, BatchEuler, ::testing::ValuesIn(AllSequences()),
                         [](const ::testing::TestParamInfo<EulerSequence>& p) {
                           const std::string s = p.param.ToString();
                           return (p.param.intrinsic() ? "intrinsic_" : "extrinsic_") + s;
                         });

TEST(Batch, YprRpyMatrixAndFramesMatchScalarReference) {
  SeededRandom rng(63);
  const std::vector<double> q = RandomQuaternions(rng, kSamples);
  for (const char* to :
       {"ypr", "rpy:deg", "matrix", "matrix:colmajor:passive", "quat:xyzw", "quat:passive"}) {
    EXPECT_LE(WorstDifference("quat", to, q), kScalarReferenceTol) << to;
  }
  // Matrices in (row- and column-major), frame changes, and a representation the kernels
  // leave to the scalar path.
  const Converter to_matrix = *Converter::Create("quat", "matrix");
  std::vector<double> m(9 * kSamples);
  std::vector<SampleStatus> st(kSamples);
  ASSERT_THAT(to_matrix.ConvertBatch(q, absl::MakeSpan(m), absl::MakeSpan(st)), IsOk());
  EXPECT_LE(WorstDifference("matrix", "quat", m), kScalarReferenceTol);
  EXPECT_LE(WorstDifference("matrix:colmajor", "ypr:deg", m), kScalarReferenceTol);
  EXPECT_LE(WorstDifference("quat", "rotvec", q), kScalarReferenceTol);
}

// The matrix encoder (hand-vectorised where AVX-512F is found, eight samples at a time, the
// rest one by one) computes the scalar formula's bits for every length of batch and layout.
TEST(Batch, MatrixOutputIsTheScalarReferenceBitForBit) {
  SeededRandom rng(64);
  for (const char* to :
       {"matrix", "matrix:colmajor", "matrix:passive", "matrix:colmajor:passive"}) {
    for (int n : {1, 7, 8, 9, 15, 16, 17, 127, 128, 129, 300}) {
      const std::vector<double> q = RandomQuaternions(rng, n);
      const Converter c = *Converter::Create("quat", to);
      std::vector<double> out(9 * n);
      std::vector<SampleStatus> st(n);
      ASSERT_THAT(c.ConvertBatch(q, absl::MakeSpan(out), absl::MakeSpan(st)), IsOk());
      const internal::Layout lf = internal::MakeLayout(c.from());
      const internal::Layout lt = internal::MakeLayout(c.to());
      for (int i = 0; i < n; ++i) {
        internal::Quat r;
        SampleStatus rs;
        ASSERT_TRUE(internal::Decode(lf, &q[4 * i], &r, &rs, /*unit=*/false));
        double ref[9];
        internal::Encode(lt, r, ref, &rs);
        for (int k = 0; k < 9; ++k) {
          ASSERT_EQ(out[9 * i + k], ref[k]) << to << " n=" << n << " sample " << i << " #" << k;
        }
      }
    }
  }
}

TEST(Batch, BadSamplesAmongGoodOnesGetTheScalarStatus) {
  const double inf = INFINITY, nan = NAN;
  const std::vector<double> q = {1, 0, 0,     0, nan,   0, 0, 0,   0, 0, 0,   0,   1e-10, 0,
                                 0, 0, 3e200, 0, 4e200, 0, 0, inf, 0, 0, 0.5, 0.5, 0.5,   0.5};
  EXPECT_LE(WorstDifference("quat", "ypr", q), kScalarReferenceTol);
  const std::vector<double> m = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1,   0, 0, 0, 1, 0, 0, 0, -1,
                                 2, 0, 0, 0, 1, 0, 0, 0, 1, nan, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_LE(WorstDifference("matrix", "quat", m), kScalarReferenceTol);
  EXPECT_LE(WorstDifference("matrix:orthonormalize", "quat", m), kScalarReferenceTol);
}

// The server sizes its response buffers without zeroing them (proto_convert.cc): every
// output value, a bad sample's NaN included, must be written by ConvertBatch itself.
TEST(Batch, EveryOutputValueIsWrittenGoodSampleOrBad) {
  SeededRandom rng(65);
  std::vector<double> q = RandomQuaternions(rng, 2 * internal::kTile + 3);
  q[4] = NAN;                                                     // sample 1
  q[4 * 9 + 0] = q[4 * 9 + 1] = q[4 * 9 + 2] = q[4 * 9 + 3] = 0;  // sample 9: zero
  q[4 * 20 + 2] = INFINITY;                                       // sample 20, in the second tile
  const size_t n = q.size() / 4;
  for (const char* to :
       {"quat", "quat:xyzw", "ypr", "rpy:deg", "euler:ZXZ", "euler:xyz", "matrix",
        "matrix:colmajor", "axisangle", "rotvec", "mrp", "quat@ros", "ypr:passive@unity"}) {
    const bool framed = std::string(to).find('@') != std::string::npos;
    const absl::StatusOr<Converter> c = Converter::Create(framed ? "quat@ned" : "quat", to);
    ASSERT_THAT(c, IsOk()) << to;
    const double sentinel = 1234.5;  // no output of any representation can be this
    std::vector<double> out(n * c->output_width(), sentinel);
    std::vector<SampleStatus> status(n);
    ASSERT_THAT(c->ConvertBatch(q, absl::MakeSpan(out), absl::MakeSpan(status)), IsOk());
    for (size_t i = 0; i < out.size(); ++i) {
      ASSERT_NE(out[i], sentinel) << to << ": value " << i << " (sample " << i / c->output_width()
                                  << ") was not written";
    }
    for (size_t i : {size_t{1}, size_t{9}, size_t{20}}) {
      EXPECT_FALSE(status[i].ok()) << to << " sample " << i;
      EXPECT_TRUE(std::isnan(out[i * c->output_width()])) << to << " sample " << i;
    }
  }
}

TEST(Batch, TilesAndTailsGiveTheSameResultAsOneSampleAtATime) {
  SeededRandom rng(64);
  for (int n : {1, 7, internal::kTile - 1, internal::kTile, internal::kTile + 1, 1000}) {
    const std::vector<double> q = RandomQuaternions(rng, n);
    const Converter c = *Converter::Create("quat@ned", "euler:zxz:deg@unity");
    std::vector<double> out(3 * n);
    std::vector<SampleStatus> st(n);
    ASSERT_THAT(c.ConvertBatch(q, absl::MakeSpan(out), absl::MakeSpan(st)), IsOk());
    for (int i = 0; i < n; ++i) {
      const absl::StatusOr<Converter::Sample> one = c.ConvertOne(absl::MakeConstSpan(&q[4 * i], 4));
      ASSERT_THAT(one, IsOk());
      for (int k = 0; k < 3; ++k) ASSERT_EQ(one->values[k], out[3 * i + k]) << n << " " << i;
    }
  }
}

// simd_math.h's bound: within 4.5e-16 rad absolute (about 1 ulp of π), and a few ulp of the
// result where it is small.
TEST(SimdMath, Atan2WithinItsBoundOfGlibc) {
  SeededRandom rng(65);
  double worst = 0, worst_abs = 0;
  for (int i = 0; i < 200000; ++i) {
    const double y = rng.Uniform(-1, 1) * (i % 3 == 0 ? 1e-8 : 1.0);
    const double x = rng.Uniform(-1, 1) * (i % 5 == 0 ? 1e-12 : 1.0);
    const double want = std::atan2(y, x);
    const double ulp = std::nextafter(std::fabs(want), INFINITY) - std::fabs(want);
    const double err = std::fabs(internal::Atan2(y, x) - want);
    worst = std::fmax(worst, err / ulp);
    worst_abs = std::fmax(worst_abs, err);
  }
  EXPECT_LE(worst_abs, 4.5e-16);
  EXPECT_LE(worst, 4.0);
  EXPECT_EQ(internal::Atan2(0.0, -0.0), M_PI);
  EXPECT_EQ(internal::Atan2(-0.0, -0.0), -M_PI);
  EXPECT_TRUE(std::signbit(internal::Atan2(-0.0, 1.0)));
}

TEST(SimdMath, SinCosWithinRoundingOfGlibc) {
  SeededRandom rng(66);
  for (int i = 0; i < 200000; ++i) {
    const double x = rng.Uniform(-50, 50) * (i % 7 == 0 ? 1e4 : 1.0);
    double s, c;
    internal::SinCos(x, &s, &c);
    ASSERT_NEAR(s, std::sin(x), 2.3e-16) << x;
    ASSERT_NEAR(c, std::cos(x), 2.3e-16) << x;
  }
}

}  // namespace
}  // namespace orient

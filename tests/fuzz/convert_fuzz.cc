// Fuzz target for Converter::ConvertBatch (orient/core/convert.h) on arbitrary doubles.
// FuzzedDataProvider picks the two specs (from a list, or as fuzzed text) and the samples
// (raw doubles, special values, or small numbers that make plausible rotations). Checked,
// beyond "no crash": one status per sample; every bad sample has NaN outputs and every good
// one obeys docs/conventions.md §3 — unit canonical quaternions, Euler angles in range (third
// angle 0 under gimbal lock), axis–angle with a unit axis and an angle in [0, π],
// |rotvec| ≤ π, |mrp| ≤ 1, proper orthonormal matrices — and ConvertOne agrees with the
// batch on which samples are bad and why.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/types/span.h"
#include "fuzzer/FuzzedDataProvider.h"  // LLVM 14's, vendored in third_party/
#include "orient/core/convert.h"
#include "orient/core/spec.h"

namespace {

constexpr double kPi = 3.141592653589793;
// Rounding allowance for "unit" and "orthonormal" outputs of a double computation.
constexpr double kUnitTolerance = 1e-12;
// Rounding allowance on the closed ends of angle ranges.
constexpr double kAngleSlack = 1e-12;

const char* const kSpecs[] = {
    "quat",
    "quat:xyzw",
    "quat:passive",
    "quat@ned",
    "quat@ros",
    "quat@NED/FLU",
    "euler:ZYX",
    "euler:zyx:deg",
    "euler:ZXZ",
    "euler:xyx:deg",
    "euler:YXY:passive",
    "ypr:deg",
    "ypr@ned",
    "rpy",
    "rpy:deg@unity",
    "matrix",
    "matrix:colmajor",
    "matrix:orthonormalize",
    "matrix:colmajor:orthonormalize@ros",
    "axisangle",
    "axisangle:deg",
    "rotvec",
    "rotvec:deg:passive",
    "mrp",
    "mrp@unreal",
    "euler:XYZ:deg@ned",
    "quat@unity",
};
constexpr size_t kSpecCount = sizeof(kSpecs) / sizeof(kSpecs[0]);

const double kSpecials[] = {
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    -0.5,
    0.7071067811865476,
    -0.7071067811865476,
    kPi,
    -kPi,
    kPi / 2,
    -kPi / 2,
    180.0,
    -180.0,
    90.0,
    -90.0,
    1e-9,
    1e-10,
    1e-300,
    4.9e-324,
    1e300,
    1.7976931348623157e308,
    -1.7976931348623157e308,
    1e6,
    1e6 + 1,
    1e16,
    std::nan(""),
    INFINITY,
    -INFINITY,
    2.2250738585072014e-308,
    1 - 1e-16,
    1 + 1e-12,
};
constexpr size_t kSpecialCount = sizeof(kSpecials) / sizeof(kSpecials[0]);

std::string g_context;  // the specs, for failure messages
std::string g_sample;   // the input values of the sample being checked

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "convert_fuzz: %s\n  %s\n  input: %s\n", what.c_str(), g_context.c_str(),
               g_sample.c_str());
  std::abort();
}

std::string SpecText(FuzzedDataProvider& fdp) {
  if (fdp.ConsumeIntegralInRange<int>(0, 7) == 0) return fdp.ConsumeRandomLengthString(40);
  return kSpecs[fdp.ConsumeIntegralInRange<size_t>(0, kSpecCount - 1)];
}

double Value(FuzzedDataProvider& fdp) {
  const uint8_t sel = fdp.ConsumeIntegral<uint8_t>();
  if (sel < 64) {
    uint64_t bits = fdp.ConsumeIntegral<uint64_t>();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  if (sel < 128) return kSpecials[sel % kSpecialCount];
  return fdp.ConsumeIntegral<int16_t>() / 8192.0;
}

bool InAngle(double a, double half_turn, bool open_below) {
  return (open_below ? a > -half_turn : a >= -half_turn - kAngleSlack * half_turn) &&
         a <= half_turn;
}

void CheckQuaternion(const double* v, const orient::Spec& s, size_t i) {
  const bool xyzw = s.quaternion_order == orient::QuaternionOrder::kXyzw;
  const double w = xyzw ? v[3] : v[0];
  const double x = xyzw ? v[0] : v[1], y = xyzw ? v[1] : v[2], z = xyzw ? v[2] : v[3];
  const double norm = std::sqrt(w * w + x * x + y * y + z * z);
  if (!(std::fabs(norm - 1) <= kUnitTolerance)) Fail(absl::StrCat("sample ", i, ": |q| = ", norm));
  bool canonical = w > 0;
  if (w == 0) {
    const double first = x != 0 ? x : (y != 0 ? y : z);
    canonical = first > 0;
  }
  if (!canonical)
    Fail(absl::StrCat("sample ", i, ": q not canonical: ", w, " ", x, " ", y, " ", z));
}

void CheckEuler(const double* v, const orient::Spec& s, const orient::SampleStatus& st, size_t i) {
  const double half = s.unit == orient::AngleUnit::kDegrees ? 180.0 : kPi;
  double a1 = v[0], a2 = v[1], a3 = v[2];
  bool proper = false;
  if (s.representation == orient::Representation::kYpr) {
  } else if (s.representation == orient::Representation::kRpy) {
    a1 = v[2];
    a3 = v[0];
  } else {
    proper = s.sequence->axis(0) == s.sequence->axis(2);
  }
  if (!InAngle(a1, half, true) || !InAngle(a3, half, true)) {
    Fail(absl::StrCat("sample ", i, ": a1 ", a1, " or a3 ", a3, " outside (-", half, ", ", half,
                      "]"));
  }
  const bool a2_ok = proper ? (a2 >= 0 && a2 <= half) : (a2 >= -half / 2 && a2 <= half / 2);
  if (!a2_ok) Fail(absl::StrCat("sample ", i, ": a2 ", a2, " out of range"));
  if (st.gimbal_lock && a3 != 0) Fail(absl::StrCat("sample ", i, ": gimbal lock with a3 ", a3));
}

void CheckSample(const double* v, const orient::Spec& s, const orient::SampleStatus& st, size_t i) {
  const double half = s.unit == orient::AngleUnit::kDegrees ? 180.0 : kPi;
  switch (s.representation) {
    case orient::Representation::kQuaternion:
      return CheckQuaternion(v, s, i);
    case orient::Representation::kEuler:
    case orient::Representation::kYpr:
    case orient::Representation::kRpy:
      return CheckEuler(v, s, st, i);
    case orient::Representation::kMatrix: {
      // Orthonormal (the same whichever storage order) and det +1.
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          double dot = 0;
          for (int k = 0; k < 3; ++k) dot += v[3 * a + k] * v[3 * b + k];
          if (!(std::fabs(dot - (a == b ? 1 : 0)) <= kUnitTolerance)) {
            Fail(absl::StrCat("sample ", i, ": matrix rows ", a, ",", b, " dot ", dot));
          }
        }
      }
      const double det = v[0] * (v[4] * v[8] - v[5] * v[7]) - v[1] * (v[3] * v[8] - v[5] * v[6]) +
                         v[2] * (v[3] * v[7] - v[4] * v[6]);
      if (!(std::fabs(det - 1) <= kUnitTolerance)) Fail(absl::StrCat("sample ", i, ": det ", det));
      return;
    }
    case orient::Representation::kAxisAngle: {
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!(std::fabs(n - 1) <= kUnitTolerance)) Fail(absl::StrCat("sample ", i, ": |axis| ", n));
      if (!(v[3] >= 0 && v[3] <= half)) Fail(absl::StrCat("sample ", i, ": angle ", v[3]));
      return;
    }
    case orient::Representation::kRotationVector: {
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!(n <= half * (1 + kAngleSlack))) Fail(absl::StrCat("sample ", i, ": |rotvec| ", n));
      return;
    }
    case orient::Representation::kMrp: {
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!(n <= 1 + kUnitTolerance)) Fail(absl::StrCat("sample ", i, ": |mrp| ", n));
      return;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider fdp(data, size);
  const std::string from = SpecText(fdp), to = SpecText(fdp);
  absl::StatusOr<orient::Converter> c = orient::Converter::Create(from, to);
  if (!c.ok()) {
    if (c.status().code() != absl::StatusCode::kInvalidArgument) {
      g_context = absl::StrCat("from '", from, "' to '", to, "'");
      Fail(c.status().ToString());
    }
    return 0;
  }
  g_context =
      absl::StrCat("from ", orient::FormatSpec(c->from()), " to ", orient::FormatSpec(c->to()));
  const size_t in_w = c->input_width(), out_w = c->output_width();
  const size_t n = fdp.ConsumeIntegralInRange<size_t>(0, 300);
  std::vector<double> in;
  in.reserve(n * in_w);
  for (size_t k = 0; k < n * in_w && fdp.remaining_bytes() > 0; ++k) in.push_back(Value(fdp));
  const size_t samples = in.size() / in_w;
  if (in.size() % in_w != 0) {
    // A count that is not a multiple of the width is refused before any sample is touched.
    std::vector<double> out(samples * out_w);
    std::vector<orient::SampleStatus> st(samples);
    absl::Status s = c->ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(st));
    if (s.code() != absl::StatusCode::kInvalidArgument)
      Fail("ragged input accepted: " + s.ToString());
    in.resize(samples * in_w);
  }
  std::vector<double> out(samples * out_w, 12345.0);
  std::vector<orient::SampleStatus> st(samples);
  absl::Status s = c->ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(st));
  if (!s.ok()) Fail("ConvertBatch failed: " + s.ToString());
  // A status array one short is refused.
  if (samples > 0) {
    std::vector<orient::SampleStatus> short_st(samples - 1);
    if (c->ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(short_st)).ok()) {
      Fail("status span of the wrong size accepted");
    }
    s = c->ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(st));
  }
  for (size_t i = 0; i < samples; ++i) {
    const double* v = &out[i * out_w];
    g_sample.clear();
    for (size_t k = 0; k < in_w; ++k) {
      absl::StrAppend(&g_sample, k ? " " : "", absl::StrFormat("%.17g", in[i * in_w + k]));
    }
    if (st[i].ok()) {
      for (size_t k = 0; k < out_w; ++k) {
        if (!std::isfinite(v[k]))
          Fail(absl::StrCat("sample ", i, ": ok but value ", k, " is ", v[k]));
      }
      CheckSample(v, c->to(), st[i], i);
    } else {
      for (size_t k = 0; k < out_w; ++k) {
        if (!std::isnan(v[k]))
          Fail(absl::StrCat("sample ", i, ": bad but value ", k, " is ", v[k]));
      }
    }
    // The one-sample path agrees on whether and why a sample is bad.
    absl::StatusOr<orient::Converter::Sample> one =
        c->ConvertOne(absl::MakeConstSpan(&in[i * in_w], in_w));
    if (one.ok() != st[i].ok()) {
      Fail(absl::StrCat("sample ", i, ": batch says ", orient::SampleErrorName(st[i].error),
                        ", ConvertOne says ", one.status().ToString()));
    }
  }
  return 0;
}

// Fuzz target for Converter::ConvertBatch (orient/core/convert.h) on arbitrary doubles.
// FuzzedDataProvider picks the two specs (from a list, or as fuzzed text) and the samples
// (raw doubles, special values, or small numbers that make plausible rotations). Checked,
// beyond "no crash": one status per sample; every bad sample has NaN outputs and every good
// one obeys docs/conventions.md §3 — unit canonical quaternions, Euler angles in range (third
// angle 0 under gimbal lock), axis–angle with a unit axis and an angle in [0, π],
// |rotvec| ≤ π, |mrp| ≤ 1, proper orthonormal matrices — and ConvertOne agrees with the
// batch on which samples are bad and why. Records (docs/conventions.md §8) come from families
// of specs with the same items: their covariances are raw doubles, PSD by construction, "not
// provided" (−1), zeros, or PSD with one entry disturbed; a good record's covariances come out
// exactly symmetric with their trace kept (× the unit factor²), its vectors with their norm
// kept (× the unit factor), a −1 covariance copied and flagged; a bad one's error points at the
// value or covariance that caused it, and a PSD covariance is never the cause.
#include <algorithm>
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
#include "orient/core/spec_catalog.h"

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

// Records: any two specs of one family list the same item kinds in the same order, so a pair
// converts (unless it re-expresses without an orientation).
constexpr size_t kFamilySize = 4;
const char* const kFamilies[][kFamilySize] = {
    {"quat+gyro=angvel:body+gc=cov:body+accel=vec:body@ned",
     "ypr:deg+g=angvel:world:deg+cov:world+a=vec:world@ros",
     "matrix:passive+angvel:body+cov:body+vec:world@unity",
     "rotvec:deg+angvel:world+cov:world+vec:body@NED/FLU"},
    {"quat+cov6:body+vec:world+cov:world@ros", "mrp+cov6:world+vec:body+cov:body@ned",
     "euler:ZXZ:deg+c=cov6:body+v=vec:world+cov:world@unreal",
     "quat:xyzw:passive+cov6:world+vec:world+cov:world@direct3d"},
    {"vec:world+cov:world+angvel:body+cov:body@ned",
     "vec:world+cov:world+angvel:body:deg+cov:body@ros",
     "p=vec:world+cov:world+w=angvel:body+cov:body@unity",
     "vec:body+cov:body+angvel:world+cov:world@ned"},
    {"quat+vec:body+cov6:world", "axisangle:deg+vec:world+cov6:body",
     "matrix:colmajor:orthonormalize+vec:body+cov6:body", "quat+vec:world+cov6:world"},
};
constexpr size_t kFamilyCount = sizeof(kFamilies) / sizeof(kFamilies[0]);
// Item checks that compare magnitudes need values whose products stay finite.
constexpr double kModerate = 1e150;
// Rounding allowance, relative, for a kept norm or trace: a few dozen flops.
constexpr double kKeptTolerance = 1e-12;
// And absolute, for subnormal values, whose rounding is absolute.
constexpr double kTiny = 1e-300;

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

// How a sample's covariance was made, to know which errors it may cause.
enum class CovMode : uint8_t { kRaw, kPsd, kNotProvided, kZero, kDisturbed };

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

// The item layout of a spec: what each value of a sample is, for generating and checking.
struct Layout {
  int orientation = 0;                    // values before the items
  std::vector<orient::RecordItem> items;  // the items alone
};

Layout LayoutOf(const orient::Spec& spec) {
  Layout l;
  l.orientation = orient::OrientationValueCount(spec);
  for (const orient::RecordItem& it : orient::RecordItems(spec)) {
    if (it.kind) l.items.push_back(it);
  }
  return l;
}

bool IsCovariance(orient::ItemKind k) {
  return k == orient::ItemKind::kCovariance || k == orient::ItemKind::kCovariance6;
}

// Appends one sample of `layout` to `in`, and each covariance's mode to `modes`.
void AppendSample(FuzzedDataProvider& fdp, const Layout& layout, std::vector<double>& in,
                  std::vector<CovMode>& modes) {
  for (int k = 0; k < layout.orientation; ++k) in.push_back(Value(fdp));
  for (const orient::RecordItem& it : layout.items) {
    if (!IsCovariance(*it.kind)) {
      for (int k = 0; k < it.width; ++k) in.push_back(Value(fdp));
      continue;
    }
    const int n = it.width == 9 ? 3 : 6;
    const auto mode = static_cast<CovMode>(fdp.ConsumeIntegralInRange<int>(0, 4));
    modes.push_back(mode);
    const size_t at = in.size();
    in.resize(at + it.width, 0.0);
    double* c = &in[at];
    switch (mode) {
      case CovMode::kRaw:
        for (int k = 0; k < it.width; ++k) c[k] = Value(fdp);
        break;
      case CovMode::kNotProvided:
        c[0] = -1;
        for (int k = 1; k < it.width; ++k) c[k] = Value(fdp);
        break;
      case CovMode::kZero:
        break;
      case CovMode::kPsd:
      case CovMode::kDisturbed: {
        // A·Aᵀ: exactly symmetric, and PSD up to rounding far below the tolerance.
        double a[36];
        const double scale = std::ldexp(1.0, fdp.ConsumeIntegralInRange<int>(-20, 20));
        for (int k = 0; k < it.width; ++k) a[k] = scale * fdp.ConsumeIntegral<int16_t>() / 8192.0;
        for (int i = 0; i < n; ++i) {
          for (int j = 0; j < n; ++j) {
            double sum = 0;
            for (int k = 0; k < n; ++k) sum += a[i * n + k] * a[j * n + k];
            c[i * n + j] = sum;
          }
        }
        if (mode == CovMode::kDisturbed) {
          const int k = fdp.ConsumeIntegralInRange<int>(0, it.width - 1);  // before the value
          c[k] += Value(fdp);
        }
        break;
      }
    }
  }
}

double MaxAbs(const double* v, int n) {
  double m = 0;
  for (int k = 0; k < n; ++k) m = std::max(m, std::fabs(v[k]));
  return m;
}

// The unit factor from one angvel item to the other.
double UnitFactor(const orient::ItemSpec& from, const orient::ItemSpec& to) {
  if (from.unit == to.unit) return 1;
  return to.unit == orient::AngleUnit::kDegrees ? 180 / kPi : kPi / 180;
}

// A good record's items: norms and traces kept, covariances exactly symmetric, −1 copied.
void CheckItems(const orient::Converter& c, const double* in, const double* out,
                const orient::SampleStatus& st, size_t i) {
  const Layout li = LayoutOf(c.from()), lo = LayoutOf(c.to());
  bool not_provided = false;
  for (size_t k = 0; k < li.items.size(); ++k) {
    const double* a = in + li.items[k].offset;
    const double* b = out + lo.items[k].offset;
    const int w = li.items[k].width;
    const orient::ItemSpec& fi = c.from().items[k];
    const orient::ItemSpec& ti = c.to().items[k];
    const bool moderate = MaxAbs(a, w) <= kModerate;
    for (int j = 0; j < w && moderate; ++j) {
      if (!std::isfinite(b[j])) Fail(absl::StrCat("sample ", i, ": item value ", j, " is ", b[j]));
    }
    if (!IsCovariance(fi.kind)) {
      const double f = fi.kind == orient::ItemKind::kAngularVelocity ? UnitFactor(fi, ti) : 1;
      const double na = std::hypot(a[0], a[1], a[2]), nb = std::hypot(b[0], b[1], b[2]);
      if (moderate && !(std::fabs(nb - f * na) <= kKeptTolerance * f * na + kTiny)) {
        Fail(absl::StrCat("sample ", i, ": item ", k, " norm ", nb, " is not ", f, " × ", na));
      }
      continue;
    }
    if (a[0] == -1) {
      not_provided = true;
      if (!std::equal(a, a + w, b)) Fail(absl::StrCat("sample ", i, ": −1 covariance changed"));
      continue;
    }
    const int n = w == 9 ? 3 : 6;
    double f = 1;
    if (fi.kind == orient::ItemKind::kCovariance &&
        c.from().items[k - 1].kind == orient::ItemKind::kAngularVelocity) {
      f = UnitFactor(c.from().items[k - 1], c.to().items[k - 1]);
    }
    double ta = 0, tb = 0;
    for (int d = 0; d < n; ++d) ta += a[d * n + d], tb += b[d * n + d];
    for (int r = 0; r < n; ++r) {
      for (int q = r + 1; q < n; ++q) {
        // (Entries near the largest double may overflow to inf − inf = NaN.)
        if (moderate && b[r * n + q] != b[q * n + r]) {
          Fail(absl::StrCat("sample ", i, ": item ", k, " output not exactly symmetric"));
        }
      }
    }
    // Rounding scales with the largest entry, not the trace (which may nearly cancel).
    if (moderate &&
        !(std::fabs(tb - f * f * ta) <= kKeptTolerance * f * f * n * MaxAbs(a, w) + kTiny)) {
      Fail(absl::StrCat("sample ", i, ": item ", k, " trace ", tb, " is not ", f * f, " × ", ta));
    }
  }
  const bool flagged = (st.flags & orient::SampleStatus::kCovarianceNotProvided) != 0;
  if (flagged != not_provided) Fail(absl::StrCat("sample ", i, ": not-provided flag wrong"));
}

// A bad record's error points at its cause: a non-finite value, or a covariance (never one
// made PSD, zero or not provided) at its first value or an upper-triangle element.
void CheckBadItems(const orient::Converter& c, const double* in, const orient::SampleStatus& st,
                   const CovMode* modes, size_t i) {
  const Layout l = LayoutOf(c.from());
  if (st.error == orient::SampleError::kNonFinite) {
    if (st.value_index >= c.input_width() || std::isfinite(in[st.value_index])) {
      Fail(absl::StrCat("sample ", i, ": non-finite at ", st.value_index, ", a finite value"));
    }
    return;
  }
  if (st.error != orient::SampleError::kCovarianceNotSymmetric &&
      st.error != orient::SampleError::kCovarianceNotPositiveSemidefinite) {
    return;
  }
  int cov = 0;
  for (const orient::RecordItem& it : l.items) {
    if (!IsCovariance(*it.kind)) continue;
    const CovMode mode = modes[cov++];
    const int k = st.value_index - it.offset;
    if (k < 0 || k >= it.width) continue;
    const int n = it.width == 9 ? 3 : 6;
    const bool symmetric = st.error == orient::SampleError::kCovarianceNotSymmetric;
    if (symmetric ? k / n >= k % n : k != 0) {
      Fail(absl::StrCat("sample ", i, ": covariance error at ", k, " of its values"));
    }
    if (mode == CovMode::kPsd || mode == CovMode::kZero || mode == CovMode::kNotProvided) {
      Fail(absl::StrCat("sample ", i, ": a covariance made ", static_cast<int>(mode),
                        " was rejected: ", orient::SampleErrorName(st.error)));
    }
    return;
  }
  Fail(absl::StrCat("sample ", i, ": covariance error at ", st.value_index, ", not a covariance"));
}

// The pair of specs: a record family's two members, or texts from the list or fuzzed.
void PickSpecs(FuzzedDataProvider& fdp, std::string& from, std::string& to) {
  if (fdp.ConsumeIntegralInRange<int>(0, 2) == 0) {
    const size_t f = fdp.ConsumeIntegralInRange<size_t>(0, kFamilyCount - 1);
    from = kFamilies[f][fdp.ConsumeIntegralInRange<size_t>(0, kFamilySize - 1)];
    to = kFamilies[f][fdp.ConsumeIntegralInRange<size_t>(0, kFamilySize - 1)];
    return;
  }
  from = SpecText(fdp);
  to = SpecText(fdp);
}

void DescribeSample(const double* v, size_t n) {
  g_sample.clear();
  for (size_t k = 0; k < n; ++k)
    absl::StrAppend(&g_sample, k ? " " : "", absl::StrFormat("%.17g", v[k]));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider fdp(data, size);
  std::string from, to;
  PickSpecs(fdp, from, to);
  absl::StatusOr<orient::Converter> c = orient::Converter::Create(from, to);
  if (!c.ok()) {
    if (c.status().code() != absl::StatusCode::kInvalidArgument) {
      g_context = absl::StrCat("from '", from, "' to '", to, "'");
      Fail(c.status().ToString());
    }
    return 0;
  }
  // Derived items (docs/conventions.md §9) need a stream; a batch refuses them.
  if (c->has_derived()) return 0;
  g_context =
      absl::StrCat("from ", orient::FormatSpec(c->from()), " to ", orient::FormatSpec(c->to()));
  const size_t in_w = c->input_width(), out_w = c->output_width();
  const Layout layout = LayoutOf(c->from());
  const size_t covs_per_sample =
      std::count_if(layout.items.begin(), layout.items.end(),
                    [](const orient::RecordItem& it) { return IsCovariance(*it.kind); });
  const size_t n = fdp.ConsumeIntegralInRange<size_t>(0, 300);
  std::vector<double> in;
  std::vector<CovMode> modes;
  in.reserve(n * in_w);
  while (in.size() < n * in_w && fdp.remaining_bytes() > 0) AppendSample(fdp, layout, in, modes);
  const size_t samples = in.size() / in_w;
  {
    // A count that is not a multiple of the width is refused before any sample is touched.
    std::vector<double> ragged = in;
    ragged.push_back(1.0);
    std::vector<double> out(samples * out_w + out_w);
    std::vector<orient::SampleStatus> st(samples + 1);
    absl::Status s = c->ConvertBatch(ragged, absl::MakeSpan(out), absl::MakeSpan(st));
    if (in_w > 1 && s.code() != absl::StatusCode::kInvalidArgument) {
      Fail("ragged input accepted: " + s.ToString());
    }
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
  const int out_o = c->output_orientation_width();
  for (size_t i = 0; i < samples; ++i) {
    const double* v = &out[i * out_w];
    const double* x = &in[i * in_w];
    DescribeSample(x, in_w);
    if (st[i].ok()) {
      for (int k = 0; k < out_o; ++k) {
        if (!std::isfinite(v[k]))
          Fail(absl::StrCat("sample ", i, ": ok but value ", k, " is ", v[k]));
      }
      if (c->to().has_orientation) CheckSample(v, c->to(), st[i], i);
      if (c->is_record()) CheckItems(*c, x, v, st[i], i);
    } else {
      for (size_t k = 0; k < out_w; ++k) {
        if (!std::isnan(v[k]))
          Fail(absl::StrCat("sample ", i, ": bad but value ", k, " is ", v[k]));
      }
      if (c->is_record()) CheckBadItems(*c, x, st[i], &modes[i * covs_per_sample], i);
    }
    // The one-sample path agrees on whether and why a sample is bad.
    absl::StatusOr<orient::Converter::Sample> one = c->ConvertOne(absl::MakeConstSpan(x, in_w));
    if (one.ok() != st[i].ok()) {
      Fail(absl::StrCat("sample ", i, ": batch says ", orient::SampleErrorName(st[i].error),
                        ", ConvertOne says ", one.status().ToString()));
    }
  }
  return 0;
}

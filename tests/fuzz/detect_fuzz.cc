// Fuzz target for Detect (orient/core/detect.h, docs/conventions.md §10). FuzzedDataProvider
// builds one DetectInput and DetectOptions: either a synthetic log — a body turning under a
// world spin and a body spin, written in one of 20 conventions through Converter, with the
// IMU it would carry (maybe in other units than declared, mounted otherwise, biased, clipped,
// shaken) — or raw values (raw doubles, special values, small numbers), 0–128 orientation and
// 0–128 IMU samples either way; then values and timestamps overwritten with NaN, ±inf, huge,
// zero, int64 extremes, equal or decreasing times, accelerometer plateaus, and shapes broken
// (counts off by one, gyroscope of the wrong length). Options: any value count or
// representation, accel_sign ±1 or invalid, pair tolerances negative to INT64_MAX.
// Checked, beyond "no crash, no hang" (and, under the sanitizers, no undefined behaviour): an
// input the header calls bad is refused with kInvalidArgument and a message, and any other is
// answered; an answer echoes its sample counts and tolerance, tries the documented number of
// readings, has one of the four verdicts with a reason, pairs + saturated + rejected within
// the IMU samples and rejected only samples with a NaN, infinite or huge value, candidates
// unless insufficient (always insufficient under 50 pairs), scores that are numbers, best
// first, and in a confident or ambiguous answer within the thresholds of §10; every spelling
// parses, has no frame, the asked representation and value count, and appears once; world_up
// is an axis and consistent_presets are exactly the presets with that up axis.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/types/span.h"
#include "fuzzer/FuzzedDataProvider.h"  // LLVM 14's, vendored in third_party/
#include "orient/core/convert.h"
#include "orient/core/detect.h"
#include "orient/core/frames.h"
#include "orient/core/spec.h"
#include "orient/core/spec_catalog.h"

namespace {

using orient::Representation;

constexpr double kPi = 3.141592653589793;
constexpr double kG = 9.80665;
// Per stream: enough for a verdict (50 pairs), few enough that the 110 readings of a log of
// three values take a few milliseconds under ASan.
constexpr int kMaxSamples = 128;
constexpr int64_t kI64Min = std::numeric_limits<int64_t>::min();
constexpr int64_t kI64Max = std::numeric_limits<int64_t>::max();
// §10's verdict thresholds, which a confident or ambiguous answer must be within.
constexpr int64_t kMinPairs = 50;
constexpr double kMaxResidual = 0.25;  // × g
constexpr double kConfidentRatio = 2, kConfidentRatioAccelOnly = 3;

// The conventions a synthetic log is written in (from Hamilton w x y z, body to world).
const char* const kTruths[] = {
    "quat",
    "quat:xyzw",
    "quat:passive",
    "quat:xyzw:passive",
    "euler:ZYX",
    "euler:ZYX:deg",
    "euler:xyz",
    "euler:ZXZ:deg",
    "euler:YXY:passive",
    "ypr:deg",
    "rpy",
    "matrix",
    "matrix:colmajor",
    "matrix:passive",
    "axisangle",
    "axisangle:deg",
    "rotvec",
    "rotvec:deg:passive",
    "mrp",
    "mrp:passive",
};
constexpr size_t kTruthCount = sizeof(kTruths) / sizeof(kTruths[0]);

const double kSpecials[] = {
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    kG,
    -kG,
    kPi,
    1e-300,
    4.9e-324,
    1e300,
    -1e300,
    1.7976931348623157e308,
    -1.7976931348623157e308,
    1e16,
    std::nan(""),
    INFINITY,
    -INFINITY,
    2.2250738585072014e-308,
    180.0,
};
constexpr size_t kSpecialCount = sizeof(kSpecials) / sizeof(kSpecials[0]);

struct Case {
  int value_count = 4;
  std::optional<Representation> representation;
  std::vector<double> orientation, accel, gyro;
  std::vector<int64_t> orientation_ns, imu_ns;
  orient::DetectOptions options;
  bool representation_mismatch = false;  // asked representation's count ≠ value_count
};

std::string g_context;  // what the case was made of, for failure messages

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "detect_fuzz: %s\n  case: %s\n", what.c_str(), g_context.c_str());
  std::abort();
}

// A value: raw bits (any double, NaN payloads and subnormals included), a special value, or a
// small number (±32 in steps of 1/1024).
double Value(FuzzedDataProvider& fdp) {
  const uint8_t sel = fdp.ConsumeIntegral<uint8_t>();
  if (sel < 32) {
    const uint64_t bits = fdp.ConsumeIntegral<uint64_t>();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  if (sel < 96) return kSpecials[sel % kSpecialCount];
  return fdp.ConsumeIntegral<int16_t>() / 1024.0;
}

// ---- a synthetic trajectory: q(t) = exp(a·t) ⊗ q0 ⊗ exp(b·t), Hamilton, body to world ----

struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};

Quat Mul(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

Quat Exp(const double* rate, double t) {
  const double n = std::sqrt(rate[0] * rate[0] + rate[1] * rate[1] + rate[2] * rate[2]);
  if (n == 0) return {};
  const double half = n * t / 2, s = std::sin(half) / n;
  return {std::cos(half), s * rate[0], s * rate[1], s * rate[2]};
}

// R(q)ᵀ·v when `transpose`, else R(q)·v.
void Rotate(const Quat& q, const double* v, bool transpose, double* out) {
  const double r[9] = {1 - 2 * (q.y * q.y + q.z * q.z), 2 * (q.x * q.y - q.w * q.z),
                       2 * (q.x * q.z + q.w * q.y),     2 * (q.x * q.y + q.w * q.z),
                       1 - 2 * (q.x * q.x + q.z * q.z), 2 * (q.y * q.z - q.w * q.x),
                       2 * (q.x * q.z - q.w * q.y),     2 * (q.y * q.z + q.w * q.x),
                       1 - 2 * (q.x * q.x + q.y * q.y)};
  for (int k = 0; k < 3; ++k) {
    out[k] = transpose ? r[k] * v[0] + r[3 + k] * v[1] + r[6 + k] * v[2]
                       : r[3 * k] * v[0] + r[3 * k + 1] * v[1] + r[3 * k + 2] * v[2];
  }
}

struct Trajectory {
  Quat q0;
  double a[3] = {0, 0, 0}, b[3] = {0, 0, 0};  // rad/s: world spin, body spin
  double up[3] = {0, 0, 1};
  Quat mount;  // the IMU's axes in the body's
  double bias[3] = {0, 0, 0};
  double clip = 0;   // m/s²: the accelerometer clips at ±clip (0: never)
  double shake = 0;  // m/s²: the body's own accelerations, per sample
  bool gyro = true;
  double accel_scale = 1, gyro_scale = 1;  // from m/s² (+g up) and rad/s to what is written
};

Quat Attitude(const Trajectory& tr, double t) {
  return Mul(Mul(Exp(tr.a, t), tr.q0), Exp(tr.b, t));
}

// Seconds from t0, as the log's own clock says (wrapping like the sensor's counter would).
double Seconds(int64_t t, int64_t t0) {
  return static_cast<double>(
             static_cast<int64_t>(static_cast<uint64_t>(t) - static_cast<uint64_t>(t0))) *
         1e-9;
}

// ---- decoding ----

// A clock, start + i·dt in wrapping arithmetic: common rates and starts (the int64 extremes
// among them) or fuzzed ones; dt 0 gives equal times, −1 and wrapping ones decreasing times.
std::vector<int64_t> Times(FuzzedDataProvider& fdp, int count) {
  const int64_t dts[] = {5'000'000, 10'000'000, 2'500'000, 20'000'000, 0, 1, -1, kI64Max / 64};
  int64_t dt = dts[fdp.ConsumeIntegralInRange<int>(0, 7)];
  if (fdp.ConsumeIntegralInRange<int>(0, 7) == 0) dt = fdp.ConsumeIntegral<uint32_t>();
  const uint64_t span = static_cast<uint64_t>(dt) * static_cast<uint64_t>(count);
  const int64_t starts[] = {0,
                            1'700'000'000'000'000'000,
                            kI64Min,
                            static_cast<int64_t>(static_cast<uint64_t>(kI64Max) - span),
                            -1'000'000'000,
                            0};
  int64_t start = starts[fdp.ConsumeIntegralInRange<int>(0, 5)];
  if (fdp.ConsumeIntegralInRange<int>(0, 7) == 0) start = fdp.ConsumeIntegral<int64_t>();
  std::vector<int64_t> t(count);
  for (int i = 0; i < count; ++i) {
    t[i] = static_cast<int64_t>(static_cast<uint64_t>(start) +
                                static_cast<uint64_t>(dt) * static_cast<uint64_t>(i));
  }
  return t;
}

// The IMU's clock: the orientation's, shifted, faster, or a stream of its own.
std::vector<int64_t> ImuTimes(FuzzedDataProvider& fdp, const std::vector<int64_t>& o, int m) {
  const int mode = fdp.ConsumeIntegralInRange<int>(0, 3);
  if (mode == 3 || o.size() < 2) return Times(fdp, m);
  const uint64_t o0 = static_cast<uint64_t>(o[0]);
  const uint64_t dt = static_cast<uint64_t>(o[1]) - o0;
  uint64_t start = o0, step = dt;
  if (mode == 1) start += static_cast<uint64_t>(fdp.ConsumeIntegral<int32_t>());
  if (mode == 2) step = dt / static_cast<uint64_t>(fdp.ConsumeIntegralInRange<int>(1, 8));
  std::vector<int64_t> t(m);
  for (int i = 0; i < m; ++i) t[i] = static_cast<int64_t>(start + step * static_cast<uint64_t>(i));
  return t;
}

// Options: mostly valid ones, sometimes what detect.h refuses (accel_sign 0, ±2, any int;
// negative tolerances) or accepts at its extremes (tolerance 0, INT64_MAX).
void DecodeOptions(FuzzedDataProvider& fdp, orient::DetectOptions* o) {
  o->accel_unit = fdp.ConsumeBool() ? orient::AccelUnit::kStandardGravity
                                    : orient::AccelUnit::kMetersPerSecond2;
  const int signs[] = {1, 1, 1, 1, 1, 1, 1, 1, -1, -1, -1, -1, 0, 2, -2};
  const int s = fdp.ConsumeIntegralInRange<int>(0, 15);
  o->accel_sign = s < 15 ? signs[s] : fdp.ConsumeIntegral<int32_t>();  // INT_MIN, INT_MAX, …
  o->gyro_unit = fdp.ConsumeBool() ? orient::AngleUnit::kDegrees : orient::AngleUnit::kRadians;
  const int64_t tolerances[] = {10'000'000,    10'000'000, 0,  1,      2'500'000,
                                1'000'000'000, kI64Max,    -1, kI64Min};
  const int t = fdp.ConsumeIntegralInRange<int>(0, 9);
  o->pair_tolerance_ns = t < 9 ? tolerances[t] : fdp.ConsumeIntegral<int64_t>();
}

// A turning body and the IMU it carries, written as the options and `lies` say.
void DecodeTrajectory(FuzzedDataProvider& fdp, const orient::DetectOptions& o, Trajectory* tr) {
  tr->q0 = {fdp.ConsumeIntegral<int8_t>() / 64.0, fdp.ConsumeIntegral<int8_t>() / 64.0,
            fdp.ConsumeIntegral<int8_t>() / 64.0, fdp.ConsumeIntegral<int8_t>() / 64.0};
  const double n = std::sqrt(tr->q0.w * tr->q0.w + tr->q0.x * tr->q0.x + tr->q0.y * tr->q0.y +
                             tr->q0.z * tr->q0.z);
  tr->q0 = n == 0 ? Quat() : Quat{tr->q0.w / n, tr->q0.x / n, tr->q0.y / n, tr->q0.z / n};
  for (double& v : tr->a) v = fdp.ConsumeIntegral<int8_t>() / 32.0;
  for (double& v : tr->b) v = fdp.ConsumeIntegral<int8_t>() / 32.0;
  const int up = fdp.ConsumeIntegralInRange<int>(0, 5);
  tr->up[0] = tr->up[1] = tr->up[2] = 0;
  tr->up[up / 2] = up % 2 ? -1 : 1;
  const uint8_t lies = fdp.ConsumeIntegral<uint8_t>();
  const bool in_g = (o.accel_unit == orient::AccelUnit::kStandardGravity) != ((lies & 1) != 0);
  const int sign = (o.accel_sign == -1) != ((lies & 2) != 0) ? -1 : 1;
  const bool in_deg = (o.gyro_unit == orient::AngleUnit::kDegrees) != ((lies & 4) != 0);
  tr->accel_scale = sign * (in_g ? 1 / kG : 1.0);
  tr->gyro_scale = in_deg ? 180 / kPi : 1.0;
  if (lies & 8) {
    // Mounted a quarter turn about y, or 120° about the diagonal (axes x→y→z→x).
    tr->mount =
        fdp.ConsumeBool() ? Quat{std::sqrt(0.5), 0, std::sqrt(0.5), 0} : Quat{0.5, 0.5, 0.5, 0.5};
  }
  tr->gyro = (lies & 16) == 0;
  if (lies & 32) {
    for (double& v : tr->bias) v = fdp.ConsumeIntegral<int8_t>() / 128.0;
  }
  if (lies & 64) tr->clip = 1 + fdp.ConsumeIntegral<uint8_t>() / 16.0;
  if (lies & 128) tr->shake = fdp.ConsumeIntegral<uint8_t>() / 32.0;
}

// The orientations of a synthetic log in kTruths[truth], and its IMU samples.
void Synthesize(FuzzedDataProvider& fdp, const Trajectory& tr, size_t truth, Case* c) {
  const int64_t t0 = c->orientation_ns.empty() ? 0 : c->orientation_ns[0];
  std::vector<double> q;
  for (int64_t t : c->orientation_ns) {
    const Quat a = Attitude(tr, Seconds(t, t0));
    q.insert(q.end(), {a.w, a.x, a.y, a.z});
  }
  absl::StatusOr<orient::Converter> conv = orient::Converter::Create("quat", kTruths[truth]);
  if (!conv.ok()) Fail("truth spec: " + conv.status().ToString());
  const size_t n = c->orientation_ns.size();
  c->orientation.assign(n * conv->output_width(), 0.0);
  std::vector<orient::SampleStatus> st(n);
  if (!conv->ConvertBatch(q, absl::MakeSpan(c->orientation), absl::MakeSpan(st)).ok()) {
    Fail("writing the synthetic log failed");
  }
  for (int64_t t : c->imu_ns) {
    const double s = Seconds(t, t0);
    const Quat body = Attitude(tr, s);
    double world[3], f[3], f_imu[3], w[3], w_imu[3], spun[3];
    for (int k = 0; k < 3; ++k) {
      world[k] = kG * tr.up[k] + (tr.shake ? tr.shake * fdp.ConsumeIntegral<int8_t>() / 128 : 0);
    }
    Rotate(body, world, true, f);
    Rotate(tr.mount, f, true, f_imu);
    for (int k = 0; k < 3; ++k) {
      double v = f_imu[k] * tr.accel_scale;
      if (tr.clip > 0) v = std::clamp(v, -tr.clip, tr.clip);
      c->accel.push_back(v);
    }
    if (!tr.gyro) continue;
    // Body rate: (q0 ⊗ exp(b·t))ᵀ·a + b.
    Rotate(Mul(tr.q0, Exp(tr.b, s)), tr.a, true, spun);
    for (int k = 0; k < 3; ++k) w[k] = spun[k] + tr.b[k];
    Rotate(tr.mount, w, true, w_imu);
    for (int k = 0; k < 3; ++k) c->gyro.push_back((w_imu[k] + tr.bias[k]) * tr.gyro_scale);
  }
}

// Raw values: whatever the bytes say, zeros once they run out.
void RawValues(FuzzedDataProvider& fdp, Case* c, int width) {
  c->orientation.resize(c->orientation_ns.size() * width);
  for (double& v : c->orientation) v = Value(fdp);
  c->accel.resize(3 * c->imu_ns.size());
  for (double& v : c->accel) v = Value(fdp);
  if (fdp.ConsumeBool()) {
    c->gyro.resize(c->accel.size());
    for (double& v : c->gyro) v = Value(fdp);
  }
}

int64_t TimeValue(FuzzedDataProvider& fdp, const std::vector<int64_t>& t, size_t i) {
  const int64_t prev = i > 0 ? t[i - 1] : 0;
  switch (fdp.ConsumeIntegralInRange<int>(0, 5)) {
    case 0:
      return kI64Min;
    case 1:
      return kI64Max;
    case 2:
      return prev;  // equal to the one before
    case 3:
      return static_cast<int64_t>(static_cast<uint64_t>(prev) - 1);  // decreasing
    case 4:
      return 0;
    default:
      return fdp.ConsumeIntegral<int64_t>();
  }
}

// Overwrites values and times: single ones with special values, or a run of one accelerometer
// axis with one value (a plateau, as a clipping sensor gives).
void Corrupt(FuzzedDataProvider& fdp, Case* c) {
  const int count = fdp.ConsumeIntegralInRange<int>(0, 15);
  for (int k = 0; k < count; ++k) {
    // 0: an orientation value, 1: accel, 2: gyro, 3: an orientation time, 4: an IMU time,
    // 5: a plateau.
    const int what = fdp.ConsumeIntegralInRange<int>(0, 5);
    std::vector<double>* d = what == 0 ? &c->orientation : what == 2 ? &c->gyro : &c->accel;
    std::vector<int64_t>* t = what == 3 ? &c->orientation_ns : &c->imu_ns;
    const size_t size = what == 3 || what == 4 ? t->size() : d->size();
    if (size == 0) continue;
    const size_t i = fdp.ConsumeIntegralInRange<size_t>(0, size - 1);
    if (what == 3 || what == 4) {
      (*t)[i] = TimeValue(fdp, *t, i);
    } else if (what == 5) {
      const size_t axis = i % 3;
      const double v = Value(fdp);
      const size_t run = fdp.ConsumeIntegralInRange<size_t>(1, 64);
      for (size_t j = i - axis; j < d->size() && j < i - axis + 3 * run; j += 3) (*d)[j + axis] = v;
    } else {
      (*d)[i] = Value(fdp);
    }
  }
}

// Shapes the header calls bad: a count off by one (or a sample of three), a gyroscope of
// another length, the value count changed.
void BreakShapes(FuzzedDataProvider& fdp, Case* c) {
  const uint8_t faults =
      fdp.ConsumeIntegralInRange<uint8_t>(0, 3) == 0 ? fdp.ConsumeIntegral<uint8_t>() : 0;
  auto resize = [&](auto& v) {
    const int delta = fdp.ConsumeIntegralInRange<int>(-3, 3);
    v.resize(static_cast<size_t>(std::max<int64_t>(0, static_cast<int64_t>(v.size()) + delta)));
  };
  if (faults & 1) c->value_count = fdp.ConsumeIntegralInRange<int>(-1, 12);
  if (faults & 2) resize(c->orientation);
  if (faults & 4) resize(c->orientation_ns);
  if (faults & 8) resize(c->accel);
  if (faults & 16) resize(c->gyro);
  if (faults & 32) resize(c->imu_ns);
  if (faults & 64) c->gyro.resize(c->gyro.size() / 2);
  if (faults & 128) {
    for (auto* t : {&c->orientation_ns, &c->imu_ns}) {
      if (t->size() >= 2) std::swap((*t)[0], (*t)[t->size() - 1]);
    }
  }
}

Case Decode(FuzzedDataProvider& fdp) {
  Case c;
  DecodeOptions(fdp, &c.options);
  const bool synthetic = fdp.ConsumeIntegralInRange<int>(0, 3) != 0;
  size_t truth = 0;
  int width;
  if (synthetic) {
    truth = fdp.ConsumeIntegralInRange<size_t>(0, kTruthCount - 1);
    width = orient::ValueCount(*orient::ParseSpec(kTruths[truth]));
  } else {
    width = fdp.ConsumeIntegralInRange<int>(1, 12);
  }
  c.value_count = width;
  // The representation asked: none (auto), the log's own (synthetic), or any.
  const int asked = fdp.ConsumeIntegralInRange<int>(0, 9);
  if (asked == 1 && synthetic) {
    c.representation = orient::ParseSpec(kTruths[truth])->representation;
  } else if (asked >= 2) {
    c.representation = orient::AllRepresentations()[asked - 2];
  }
  const int n = fdp.ConsumeIntegralInRange<int>(0, kMaxSamples);
  const int m = fdp.ConsumeIntegralInRange<int>(0, kMaxSamples);
  c.orientation_ns = Times(fdp, n);
  c.imu_ns = ImuTimes(fdp, c.orientation_ns, m);
  if (synthetic) {
    Trajectory tr;
    DecodeTrajectory(fdp, c.options, &tr);
    Synthesize(fdp, tr, truth, &c);
  } else {
    RawValues(fdp, &c, width);
  }
  Corrupt(fdp, &c);
  BreakShapes(fdp, &c);
  c.options.representation = c.representation;
  c.representation_mismatch =
      c.representation && orient::InfoOf(*c.representation).value_count != c.value_count;
  g_context =
      absl::StrCat(synthetic ? absl::StrCat("synthetic ", kTruths[truth]) : "raw", ", value_count ",
                   c.value_count, ", representation ",
                   c.representation ? orient::RepresentationName(*c.representation) : "auto", ", ",
                   c.orientation_ns.size(), " orientations, ", c.imu_ns.size(), " IMU samples",
                   c.gyro.empty() ? "" : " with gyro", ", accel_sign ", c.options.accel_sign,
                   ", tolerance ", c.options.pair_tolerance_ns);
  return c;
}

// ---- checks ----

// Whether the header's error list covers the case.
bool IsBad(const Case& c) {
  const size_t vc = c.value_count > 0 ? static_cast<size_t>(c.value_count) : 0;
  if (vc == 0 || c.orientation.size() % vc != 0 ||
      c.orientation.size() / vc != c.orientation_ns.size()) {
    return true;
  }
  if (c.accel.size() != 3 * c.imu_ns.size()) return true;
  if (!c.gyro.empty() && c.gyro.size() != c.accel.size()) return true;
  if (!std::is_sorted(c.orientation_ns.begin(), c.orientation_ns.end()) ||
      !std::is_sorted(c.imu_ns.begin(), c.imu_ns.end())) {
    return true;
  }
  if (!c.representation && vc != 3 && vc != 4 && vc != 9) return true;
  return (c.options.accel_sign != 1 && c.options.accel_sign != -1) ||
         c.options.pair_tolerance_ns < 0;
}

// IMU samples with a value NaN, infinite or beyond 1e6 once in m/s² and rad/s: the most that
// may be rejected (counted generously at the bound, where rounding of the units may differ).
int64_t UnusableImuSamples(const Case& c) {
  const orient::DetectOptions& o = c.options;
  const double a = o.accel_sign * (o.accel_unit == orient::AccelUnit::kStandardGravity ? kG : 1.0);
  const double w = o.gyro_unit == orient::AngleUnit::kDegrees ? kPi / 180 : 1.0;
  const double bound = 1e6 * (1 - 1e-9);
  int64_t n = 0;
  for (size_t i = 0; i < c.imu_ns.size(); ++i) {
    bool unusable = false;
    for (int k = 0; k < 3; ++k) {
      unusable = unusable || !(std::fabs(a * c.accel[3 * i + k]) <= bound) ||
                 (!c.gyro.empty() && !(std::fabs(w * c.gyro[3 * i + k]) <= bound));
    }
    n += unusable ? 1 : 0;
  }
  return n;
}

// §10: 4 readings for quat, 96 for euler, 4 for matrix, 110 for auto with 3 values, …
int ExpectedReadings(const Case& c) {
  if (!c.representation) return c.value_count == 3 ? 110 : c.value_count == 4 ? 8 : 4;
  switch (*c.representation) {
    case Representation::kEuler:
      return 96;
    case Representation::kMrp:
      return 2;
    default:
      return 4;
  }
}

std::vector<std::string> PresetsWithUp(const std::string& up) {
  std::vector<std::string> out;
  for (const orient::PresetInfo& p : orient::Presets()) {
    const int k = up[1] - 'x';
    if (p.world[k] == (up[0] == '+' ? 'U' : 'D')) out.push_back(p.name);
  }
  return out;
}

// A spelling parses, without a frame, as the asked representation with value_count values.
void CheckSpelling(const Case& c, const std::string& text, std::set<std::string>* seen) {
  absl::StatusOr<orient::Spec> s = orient::ParseSpec(text);
  if (!s.ok()) Fail(absl::StrCat("candidate '", text, "' does not parse: ", s.status().ToString()));
  if (s->frame) Fail(absl::StrCat("candidate '", text, "' carries a frame"));
  if (c.representation && s->representation != *c.representation) {
    Fail(absl::StrCat("candidate '", text, "' is not the asked representation"));
  }
  if (orient::ValueCount(*s) != c.value_count) {
    Fail(absl::StrCat("candidate '", text, "' holds ", orient::ValueCount(*s), " values"));
  }
  if (!seen->insert(orient::FormatSpec(*s)).second) {
    Fail(absl::StrCat("reading '", text, "' listed twice"));
  }
}

void CheckCandidate(const Case& c, const orient::DetectCandidate& d, std::set<std::string>* seen) {
  CheckSpelling(c, d.spec, seen);
  for (const std::string& e : d.equivalent) CheckSpelling(c, e, seen);
  const std::string& up = d.world_up;
  if (up.size() != 2 || (up[0] != '+' && up[0] != '-') || up[1] < 'x' || up[1] > 'z') {
    Fail(absl::StrCat("candidate '", d.spec, "': world_up '", up, "'"));
  }
  if (d.consistent_presets != PresetsWithUp(up)) {
    Fail(absl::StrCat("candidate '", d.spec, "': consistent_presets are not those with ", up));
  }
  // NaN may stand for "not computable" (a misfit without a gyroscope); a number is never
  // negative.
  if (d.residual_m_s2 < 0 || d.gravity_m_s2 < 0 || d.gyro_rms_rad_s < 0 || d.score < 0) {
    Fail(absl::StrCat("candidate '", d.spec, "': a negative score, residual, gravity or misfit"));
  }
  if (c.gyro.empty() && !std::isnan(d.gyro_rms_rad_s)) {
    Fail(absl::StrCat("candidate '", d.spec, "': gyro_rms ", d.gyro_rms_rad_s, " without gyro"));
  }
}

// Best first: every score a number (a NaN has no place in an order, and would decide nothing),
// none below the one before it.
void CheckOrder(const std::vector<orient::DetectCandidate>& cs) {
  for (size_t i = 0; i < cs.size(); ++i) {
    if (std::isnan(cs[i].score)) Fail(absl::StrCat("NaN score for '", cs[i].spec, "'"));
    if (i == 0) continue;
    const double a = cs[i - 1].score, b = cs[i].score;
    if (b < a) {
      Fail(absl::StrCat("candidates out of order: '", cs[i - 1].spec, "' ", a, " before '",
                        cs[i].spec, "' ", b));
    }
  }
}

// A confident or ambiguous answer rests on numbers within §10's thresholds.
void CheckDecided(const orient::DetectReport& r, double g) {
  const orient::DetectCandidate& best = r.candidates[0];
  if (!(best.residual_m_s2 <= kMaxResidual * g) ||
      !(std::fabs(best.gravity_m_s2 - g) <= kMaxResidual * g)) {
    Fail(absl::StrCat(orient::VerdictName(r.verdict), " with the best '", best.spec,
                      "' at residual ", best.residual_m_s2, ", gravity ", best.gravity_m_s2));
  }
  if (r.verdict == orient::Verdict::kConfident && r.candidates.size() > 1) {
    const double ratio =
        std::isnan(best.gyro_rms_rad_s) ? kConfidentRatioAccelOnly : kConfidentRatio;
    if (!(r.candidates[1].score >= ratio * best.score)) {
      Fail(absl::StrCat("confident, but '", r.candidates[1].spec, "' scores ",
                        r.candidates[1].score, " against the best's ", best.score));
    }
  }
}

void CheckReport(const Case& c, const orient::DetectReport& r) {
  const int v = static_cast<int>(r.verdict);
  if (v < 0 || v > 3) Fail(absl::StrCat("verdict ", v));
  if (r.reason.empty()) Fail("empty reason");
  if (r.undetermined.empty()) Fail("nothing undetermined");
  if (r.orientation_samples != static_cast<int64_t>(c.orientation_ns.size()) ||
      r.imu_samples != static_cast<int64_t>(c.imu_ns.size()) ||
      r.pair_tolerance_ns != c.options.pair_tolerance_ns) {
    Fail("sample counts or tolerance not echoed");
  }
  if (r.readings_tried <= 0 || r.readings_tried != ExpectedReadings(c)) {
    Fail(absl::StrCat(r.readings_tried, " readings tried, not ", ExpectedReadings(c)));
  }
  if (r.pairs < 0 || r.saturated < 0 || r.rejected < 0 ||
      r.pairs + r.saturated + r.rejected > r.imu_samples) {
    Fail(absl::StrCat(r.pairs, " pairs + ", r.saturated, " saturated + ", r.rejected,
                      " rejected of ", r.imu_samples));
  }
  if (r.rejected > UnusableImuSamples(c)) {
    Fail(absl::StrCat(r.rejected, " rejected, but only ", UnusableImuSamples(c),
                      " IMU samples hold a value NaN, infinite or beyond 1e6"));
  }
  const bool insufficient = r.verdict == orient::Verdict::kInsufficient;
  if (r.candidates.empty() && !insufficient) Fail("no candidates, not insufficient");
  if (r.pairs < kMinPairs && !insufficient) Fail(absl::StrCat(r.pairs, " pairs, not insufficient"));
  if (!(r.attitude_range_rad >= 0 && r.attitude_range_rad <= kPi * (1 + 1e-12))) {
    Fail(absl::StrCat("attitude_range_rad ", r.attitude_range_rad));
  }
  std::set<std::string> seen;
  for (const orient::DetectCandidate& d : r.candidates) CheckCandidate(c, d, &seen);
  if (static_cast<int>(seen.size()) > r.readings_tried) Fail("more spellings than readings");
  CheckOrder(r.candidates);
  if (r.verdict == orient::Verdict::kConfident || r.verdict == orient::Verdict::kAmbiguous) {
    CheckDecided(r, c.options.gravity);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider fdp(data, size);
  const Case c = Decode(fdp);
  orient::DetectInput in;
  in.value_count = c.value_count;
  in.orientation = c.orientation;
  in.orientation_ns = c.orientation_ns;
  in.accel = c.accel;
  in.imu_ns = c.imu_ns;
  in.gyro = c.gyro;
  const absl::StatusOr<orient::DetectReport> r = orient::Detect(in, c.options);
  const bool bad = IsBad(c);
  if (!r.ok()) {
    if (r.status().code() != absl::StatusCode::kInvalidArgument || r.status().message().empty()) {
      Fail("error is not kInvalidArgument with a message: " + r.status().ToString());
    }
    // A representation asked with another value count is not in the header's list either way.
    if (!bad && !c.representation_mismatch) Fail("a good input refused: " + r.status().ToString());
    return 0;
  }
  if (bad) Fail("a bad input answered");
  CheckReport(c, *r);
  return 0;
}

#include "orient/core/detect.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "internal/derive.h"
#include "internal/kernels.h"
#include "orient/base/status_macros.h"
#include "orient/core/convert.h"
#include "orient/core/frames.h"
#include "orient/core/spec.h"

namespace orient {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kStandardGravityM_S2 = 9.80665;
constexpr int kFingerprintSamples = 256;  // samples compared to tell equivalent readings apart
constexpr size_t kGyroPairs = 20000;      // pairs the gyroscope misfit is taken over, at most

// The verdict's thresholds (docs/conventions.md §10).
constexpr int64_t kMinPairs = 50;       // fewer paired samples: insufficient
constexpr double kMinRange = 0.2;       // rad: a log that turns less cannot decide
constexpr double kMaxResidual = 0.25;   // × g: more wander, or a mean further off g, fits not
constexpr double kMaxGyroMisfit = 0.3;  // rad/s
// × the gyroscope's own RMS rate: a misfit this large is a gyroscope that disagrees, however
// slowly the log turns (judged when the gyroscope turns at least kMinGyroSignal).
constexpr double kMaxGyroShare = 0.5;
constexpr double kMinGyroSignal = 0.05;  // rad/s
// rad/s: a constant difference this large is no bias but a gyroscope that disagrees (a real
// one's bias is a few hundredths: EuRoC's ADIS16448 0.08 rad/s).
constexpr double kMaxGyroBias = 0.2;
// The runner-up's score over the best's for a confident answer: with a gyroscope, and without
// (the accelerometer alone leaves the body's own accelerations in every reading's residual).
constexpr double kConfidentRatio = 2;
constexpr double kConfidentRatioAccelOnly = 3;

// Every reading the grammar can express for the representations asked about.
std::vector<Spec> Readings(const std::optional<Representation>& asked, int value_count) {
  std::vector<Spec> out;
  for (const RepresentationInfo& info : RepresentationCatalog()) {
    const Representation r = info.representation;
    if (asked ? r != *asked : info.value_count != value_count) continue;
    std::vector<std::optional<EulerSequence>> sequences = {std::nullopt};
    if (info.sequence == SequenceRule::kRequired) {
      sequences.clear();
      for (bool intrinsic : {true, false}) {
        for (const EulerSequence& s : EulerSequence::All(intrinsic)) sequences.push_back(s);
      }
    }
    for (const auto& sequence : sequences) {
      for (AngleUnit unit : {AngleUnit::kRadians, AngleUnit::kDegrees}) {
        if (unit == AngleUnit::kDegrees && !HasAngle(r)) continue;
        for (QuaternionOrder order : {QuaternionOrder::kWxyz, QuaternionOrder::kXyzw}) {
          if (order == QuaternionOrder::kXyzw && r != Representation::kQuaternion) continue;
          for (MatrixOrder morder : {MatrixOrder::kRowMajor, MatrixOrder::kColMajor}) {
            if (morder == MatrixOrder::kColMajor && r != Representation::kMatrix) continue;
            for (bool passive : {false, true}) {
              Spec s;
              s.representation = r;
              s.sequence = sequence;
              s.unit = unit;
              s.quaternion_order = order;
              s.matrix_order = morder;
              s.passive = passive;
              out.push_back(s);
            }
          }
        }
      }
    }
  }
  return out;
}

struct Pair {
  size_t orientation;  // index of the orientation sample
  size_t imu;          // index of the IMU sample
};

// |a − b| in ns, exact over the whole int64 range (the difference may not fit an int64).
uint64_t Distance(int64_t a, int64_t b) {
  return a >= b ? static_cast<uint64_t>(a) - static_cast<uint64_t>(b)
                : static_cast<uint64_t>(b) - static_cast<uint64_t>(a);
}

// b − a in seconds, whatever the two times.
double Seconds(int64_t a, int64_t b) {
  const double d = static_cast<double>(Distance(a, b)) * 1e-9;
  return b >= a ? d : -d;
}

// Each IMU sample with the orientation sample nearest in time, if within the tolerance.
std::vector<Pair> PairByTime(absl::Span<const int64_t> o, absl::Span<const int64_t> imu,
                             int64_t tolerance) {
  std::vector<Pair> pairs;
  if (o.empty()) return pairs;
  size_t i = 0;
  for (size_t j = 0; j < imu.size(); ++j) {
    while (i + 1 < o.size() && Distance(o[i + 1], imu[j]) <= Distance(o[i], imu[j])) ++i;
    if (Distance(o[i], imu[j]) <= static_cast<uint64_t>(tolerance)) pairs.push_back({i, j});
  }
  return pairs;
}

// An IMU sample whose values no sensor gives: NaN, infinite, or beyond kMaxImuValue (m/s² or
// rad/s), where the squares of the fit would overflow.
constexpr double kMaxImuValue = 1e6;
bool Unusable(absl::Span<const double> values, size_t i) {
  if (values.empty()) return false;
  for (int k = 0; k < 3; ++k) {
    if (!(std::fabs(values[3 * i + k]) <= kMaxImuValue)) return true;
  }
  return false;
}

// One reading's fit: R·f about its mean, and the derived rate against the gyroscope.
struct Fit {
  Spec spec;
  std::string text;
  bool usable = false;
  double residual = 0, gravity = 0, gyro_rms = kNaN, score = 0, range = 0;
  double gyro_signal = kNaN;  // the gyroscope's own RMS rate over the pairs compared
  double gyro_bias = kNaN;    // the length of the mean difference, taken out of gyro_rms
  double mean[3] = {0, 0, 0};
  std::vector<double> fingerprint;  // quaternions (canonical sign) of spread samples
};

void Rotate(const double* q, const double* v, double* out) {
  double r[9];
  internal::QuatToMatrix({q[0], q[1], q[2], q[3]}, r);
  for (int k = 0; k < 3; ++k) out[k] = r[3 * k] * v[0] + r[3 * k + 1] * v[1] + r[3 * k + 2] * v[2];
}

// The gyroscope against the rates derived from the orientations (§9's centred estimate): the
// RMS of their difference after its mean is taken out, so a constant gyroscope bias does not
// count against the right reading; and the RMS of the gyroscope's own rates over the same pairs.
// Both over the pairs but the kGyroTrim share that differ most, so that one glitch in the
// orientations (a sample far off its neighbours) cannot turn a fit into a misfit.
struct GyroFit {
  double misfit = kNaN;
  double signal = kNaN;
  double bias = kNaN;  // |mean difference|
};
constexpr double kGyroTrim = 0.01;
GyroFit FitGyro(const std::vector<double>& q, const std::vector<SampleStatus>& st,
                const DetectInput& in, const std::vector<Pair>& pairs, std::vector<double>* d,
                std::vector<double>* e2) {
  d->clear();  // per pair: the difference (3), the gyroscope's rate (3), |difference|²
  // Every pair of a short log, evenly spread ones of a long log: the RMS of kGyroPairs
  // differences is as telling, and the rate estimate is the costliest step per reading.
  const size_t stride = std::max<size_t>(1, (pairs.size() + kGyroPairs - 1) / kGyroPairs);
  for (size_t j = 0; j < pairs.size(); j += stride) {
    const Pair& p = pairs[j];
    const size_t i = p.orientation;
    if (i == 0 || i + 1 >= st.size() || !st[i - 1].ok() || !st[i].ok() || !st[i + 1].ok()) {
      continue;
    }
    const double t1 = Seconds(in.orientation_ns[i], in.orientation_ns[i - 1]);
    const double t2 = Seconds(in.orientation_ns[i], in.orientation_ns[i + 1]);
    if (!(t1 < 0 && t2 > 0)) continue;
    double omega[3];
    internal::QuadraticRate(&q[4 * i], &q[4 * (i - 1)], t1, &q[4 * (i + 1)], t2, omega);
    const double* w = &in.gyro[3 * p.imu];
    const double e[3] = {omega[0] - w[0], omega[1] - w[1], omega[2] - w[2]};
    d->insert(d->end(),
              {e[0], e[1], e[2], w[0], w[1], w[2], e[0] * e[0] + e[1] * e[1] + e[2] * e[2]});
  }
  GyroFit fit;
  const size_t n = d->size() / 7;
  if (n == 0) return fit;
  // The largest |difference|² kept.
  e2->resize(n);
  for (size_t i = 0; i < n; ++i) (*e2)[i] = (*d)[7 * i + 6];
  const size_t keep = n - static_cast<size_t>(kGyroTrim * static_cast<double>(n));
  std::nth_element(e2->begin(), e2->begin() + (keep - 1), e2->end());
  const double limit = (*e2)[keep - 1];
  double sum[3] = {0, 0, 0}, sum2 = 0, signal2 = 0;
  size_t m = 0;
  for (size_t i = 0; i < n && m < keep; ++i) {
    const double* r = &(*d)[7 * i];
    if (!(r[6] <= limit)) continue;
    for (int k = 0; k < 3; ++k) {
      sum[k] += r[k];
      signal2 += r[3 + k] * r[3 + k];
    }
    sum2 += r[6];
    ++m;
  }
  const double c = static_cast<double>(m);
  const double bias2 = (sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]) / (c * c);
  fit.misfit = std::sqrt(std::max(0.0, sum2 / c - bias2));
  fit.bias = std::sqrt(bias2);
  fit.signal = std::sqrt(signal2 / c);
  return fit;
}

// Buffers every reading reuses: a long log's are megabytes, and fresh ones per reading cost
// more in page faults than the arithmetic.
struct Workspace {
  std::vector<double> q;
  std::vector<SampleStatus> status;
  std::vector<double> world;    // R·f of each usable pair
  std::vector<double> gyro;     // FitGyro's per-pair values
  std::vector<double> gyro_e2;  // and their |difference|², partly sorted
};

// The mean and RMS spread of R·f over the pairs whose orientation converted.
void FitGravity(const DetectInput& in, const std::vector<Pair>& pairs, Workspace* ws, Fit* fit) {
  ws->world.clear();
  for (const Pair& p : pairs) {
    if (!ws->status[p.orientation].ok()) continue;
    double w[3];
    Rotate(&ws->q[4 * p.orientation], &in.accel[3 * p.imu], w);
    ws->world.insert(ws->world.end(), w, w + 3);
    for (int k = 0; k < 3; ++k) fit->mean[k] += w[k];
  }
  const size_t m = ws->world.size() / 3;
  if (m == 0) return;
  for (double& c : fit->mean) c /= static_cast<double>(m);
  double ss = 0;
  for (size_t i = 0; i < m; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double d = ws->world[3 * i + k] - fit->mean[k];
      ss += d * d;
    }
  }
  fit->residual = std::sqrt(ss / static_cast<double>(m));
  fit->gravity = std::sqrt(fit->mean[0] * fit->mean[0] + fit->mean[1] * fit->mean[1] +
                           fit->mean[2] * fit->mean[2]);
}

// The attitude range from the first good sample, and the fingerprint of spread samples.
void FitRange(const Workspace& ws, Fit* fit) {
  const size_t n = ws.status.size();
  size_t first = 0;
  while (first < n && !ws.status[first].ok()) ++first;
  const size_t step = std::max<size_t>(1, n / kFingerprintSamples);
  double min_dot = 1;
  for (size_t i = first; i < n; ++i) {
    if (!ws.status[i].ok()) continue;
    const double* a = &ws.q[4 * first];
    const double* b = &ws.q[4 * i];
    min_dot = std::min(min_dot, std::fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]));
    if ((i - first) % step == 0) {
      const double s = b[0] < 0 ? -1.0 : 1.0;
      for (int k = 0; k < 4; ++k) fit->fingerprint.push_back(s * b[k]);
    }
  }
  fit->range = 2 * std::acos(std::min(1.0, min_dot));
}

Fit FitReading(const Spec& spec, const DetectInput& in, const std::vector<Pair>& pairs, double g,
               Workspace* ws) {
  Fit fit;
  fit.spec = spec;
  fit.text = FormatSpec(spec);
  absl::StatusOr<Converter> c = Converter::Create(spec, Spec());
  const size_t n = in.orientation.size() / static_cast<size_t>(in.value_count);
  ws->q.resize(4 * n);
  ws->status.resize(n);
  if (!c.ok() ||
      !c->ConvertBatch(in.orientation, absl::MakeSpan(ws->q), absl::MakeSpan(ws->status)).ok()) {
    return fit;
  }
  FitGravity(in, pairs, ws, &fit);
  const size_t m = ws->world.size() / 3;
  if (m < pairs.size() * 9 / 10 || m == 0) return fit;  // most samples unreadable this way
  fit.score = fit.residual / g;
  if (!in.gyro.empty()) {
    const GyroFit gyro = FitGyro(ws->q, ws->status, in, pairs, &ws->gyro, &ws->gyro_e2);
    fit.gyro_rms = gyro.misfit;
    fit.gyro_signal = gyro.signal;
    fit.gyro_bias = gyro.bias;
    if (!std::isnan(fit.gyro_rms)) fit.score += fit.gyro_rms;  // rad/s: comparable weight
  }
  FitRange(*ws, &fit);
  fit.usable = std::isfinite(fit.score) && std::isfinite(fit.gravity);
  return fit;
}

bool SameRotations(const Fit& a, const Fit& b) {
  if (a.fingerprint.size() != b.fingerprint.size()) return false;
  for (size_t i = 0; i < a.fingerprint.size(); i += 4) {
    double dot = 0;
    for (int k = 0; k < 4; ++k) dot += a.fingerprint[i + k] * b.fingerprint[i + k];
    if (std::fabs(dot) < 1 - 1e-9) return false;
  }
  return std::fabs(a.residual - b.residual) <= 1e-9 * (1 + a.residual);
}

std::string UpAxis(const double* m) {
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::fabs(m[i]) > std::fabs(m[k])) k = i;
  }
  return absl::StrCat(m[k] >= 0 ? "+" : "-", std::string(1, static_cast<char>('x' + k)));
}

// A JPL quaternion (scalar last) is C(q) = R_Hamilton(q)ᵀ for the same four numbers, so one of
// the world-to-body rotation reads as Hamilton body-to-world (docs/conventions.md §10).
std::vector<std::string> Notes(const Spec& s) {
  if (s.representation != Representation::kQuaternion ||
      s.quaternion_order != QuaternionOrder::kXyzw) {
    return {};
  }
  return {s.passive ? "JPL quaternion (x y z w) of the body-to-world rotation"
                    : "JPL quaternion (x y z w) of the world-to-body rotation"};
}

// The presets whose world triad has `up` as its up axis.
std::vector<std::string> PresetsWithUp(const std::string& up) {
  std::vector<std::string> out;
  for (const PresetInfo& p : Presets()) {
    for (int k = 0; k < 3; ++k) {
      const char c = p.world[k];
      const std::string axis = std::string(1, static_cast<char>('x' + k));
      if ((c == 'U' && up == "+" + axis) || (c == 'D' && up == "-" + axis)) out.push_back(p.name);
    }
  }
  return out;
}

absl::Status CheckOptions(const DetectOptions& o) {
  if (o.accel_sign != 1 && o.accel_sign != -1) {
    return absl::InvalidArgumentError(
        absl::StrCat("accel_sign: ", o.accel_sign, " is neither 1 nor -1"));
  }
  if (o.pair_tolerance_ns < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("pair tolerance: ", o.pair_tolerance_ns, " ns is negative"));
  }
  if (!(o.gravity > 0 && o.gravity < kMaxImuValue)) {
    return absl::InvalidArgumentError(
        absl::StrCat("gravity: ", o.gravity, " m/s^2 is not a positive acceleration"));
  }
  return absl::OkStatus();
}

// The IMU in m/s² (+g up) and rad/s, whatever units the input is in: copies only of what
// needs scaling, pointed to by `in`.
struct ScaledImu {
  std::vector<double> accel, gyro;
};
void ScaleImu(const DetectOptions& o, DetectInput* in, ScaledImu* out) {
  const double a =
      o.accel_sign * (o.accel_unit == AccelUnit::kStandardGravity ? kStandardGravityM_S2 : 1.0);
  const double w = o.gyro_unit == AngleUnit::kDegrees ? internal::kRadPerDeg : 1.0;
  if (a != 1) {
    out->accel.reserve(in->accel.size());
    for (double v : in->accel) out->accel.push_back(a * v);
    in->accel = out->accel;
  }
  if (w != 1) {
    out->gyro.reserve(in->gyro.size());
    for (double v : in->gyro) out->gyro.push_back(w * v);
    in->gyro = out->gyro;
  }
}

// Which IMU samples sit at a clipped accelerometer reading: an axis's largest (or smallest)
// value repeated exactly in at least kSaturatedShare of the samples (and kSaturatedMin) is a
// plateau, the sign of a sensor at the end of its range; such samples measure less than the
// true force and are left out (docs/conventions.md §10).
constexpr double kSaturatedShare = 0.005;
constexpr int64_t kSaturatedMin = 5;
constexpr double kSaturatedFloor = 1.0;  // m/s²: plateaus nearer zero are quantisation
// m/s²: an axis whose readings span less (at rest, or constant) repeats its extremes as a
// quantised sensor does, not as one at the end of its range.
constexpr double kSaturatedSpread = 1.0;
std::vector<bool> Saturated(absl::Span<const double> accel) {
  const size_t m = accel.size() / 3;
  std::vector<bool> out(m, false);
  if (m == 0) return out;
  for (int k = 0; k < 3; ++k) {
    double hi = -std::numeric_limits<double>::infinity(), lo = -hi;
    for (size_t i = 0; i < m; ++i) {
      const double v = accel[3 * i + k];
      if (!(std::fabs(v) <= kMaxImuValue)) continue;  // rejected, not a plateau
      hi = std::max(hi, v);
      lo = std::min(lo, v);
    }
    if (!(hi - lo >= kSaturatedSpread)) continue;  // an axis that barely moves: no plateau
    for (double edge : {hi, lo}) {
      if (!(std::fabs(edge) >= kSaturatedFloor)) continue;
      int64_t count = 0;
      for (size_t i = 0; i < m; ++i) count += accel[3 * i + k] == edge ? 1 : 0;
      const double need = std::max<double>(kSaturatedMin, kSaturatedShare * static_cast<double>(m));
      if (static_cast<double>(count) < need) continue;
      for (size_t i = 0; i < m; ++i) {
        if (accel[3 * i + k] == edge) out[i] = true;
      }
    }
  }
  return out;
}

absl::Status CheckShapes(const DetectInput& in) {
  if (in.value_count <= 0 || in.orientation.size() % static_cast<size_t>(in.value_count) != 0 ||
      in.orientation.size() / static_cast<size_t>(in.value_count) != in.orientation_ns.size()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "orientation: %d values are not one sample of %d per timestamp (%d timestamps)",
        in.orientation.size(), in.value_count, in.orientation_ns.size()));
  }
  if (in.accel.size() != 3 * in.imu_ns.size()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "accel: %d values are not 3 per IMU timestamp (%d)", in.accel.size(), in.imu_ns.size()));
  }
  if (!in.gyro.empty() && in.gyro.size() != in.accel.size()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("gyro: %d values for %d IMU samples; give none or 3 per sample",
                        in.gyro.size(), in.imu_ns.size()));
  }
  for (absl::Span<const int64_t> t : {in.orientation_ns, in.imu_ns}) {
    if (!std::is_sorted(t.begin(), t.end())) {
      return absl::InvalidArgumentError("timestamps must not decrease within each stream");
    }
  }
  return absl::OkStatus();
}

// Readings that give the same rotation for every sample: one candidate, its best spelling first.
struct Group {
  Fit best;
  std::vector<Spec> others;
};

std::vector<Group> GroupSameRotations(std::vector<Fit> ranked) {
  std::vector<Group> groups;
  for (Fit& f : ranked) {
    size_t g = 0;
    while (g < groups.size() && !SameRotations(groups[g].best, f)) ++g;
    if (g < groups.size()) {
      groups[g].others.push_back(f.spec);
    } else {
      groups.push_back({std::move(f), {}});
    }
  }
  return groups;
}

DetectCandidate ToCandidate(Group g) {
  DetectCandidate c;
  c.spec = g.best.text;
  c.score = g.best.score;
  c.residual_m_s2 = g.best.residual;
  c.gravity_m_s2 = g.best.gravity;
  c.gyro_rms_rad_s = g.best.gyro_rms;
  c.world_up = UpAxis(g.best.mean);
  c.consistent_presets = PresetsWithUp(c.world_up);
  c.notes = Notes(g.best.spec);
  for (const Spec& s : g.others) {
    c.equivalent.push_back(FormatSpec(s));
    for (std::string& n : Notes(s)) c.notes.push_back(std::move(n));
  }
  return c;
}

// Whether the best reading's gyroscope misfit says the gyroscope disagrees with it: over the
// absolute bound, or a large share of a gyroscope that turns.
bool GyroDisagrees(const Fit& f) {
  if (std::isnan(f.gyro_rms)) return false;
  return f.gyro_rms > kMaxGyroMisfit || f.gyro_bias > kMaxGyroBias ||
         (f.gyro_signal >= kMinGyroSignal && f.gyro_rms > kMaxGyroShare * f.gyro_signal);
}

// Why no reading fits, with a hint when the mean looks like a unit mix-up.
std::string NoFitReason(const Fit& best, double g) {
  std::string hint;
  if (std::fabs(best.gravity - 1) < 0.25) {
    hint = "; a mean near 1 suggests an accelerometer in g (accel_unit g)";
  } else if (std::fabs(best.gravity - g * g) < 0.25 * g * g) {
    hint = "; a mean near g^2 suggests m/s^2 read as g";
  } else if (GyroDisagrees(best)) {
    hint =
        "; the gyroscope disagrees with every reading (deg/s read as rad/s, or an IMU on "
        "another body?)";
  }
  return absl::StrFormat(
      "no reading explains the data: the best, '%s', leaves %.2f m/s^2 of wander and a mean of "
      "%.2f m/s^2 (g = %.2f)%s%s",
      best.text, best.residual, best.gravity, g,
      std::isnan(best.gyro_rms)
          ? ""
          : absl::StrFormat(
                ", gyroscope misfit %.3f rad/s (and a constant %.3f rad/s) against its own %.3f "
                "rad/s RMS",
                best.gyro_rms, best.gyro_bias, best.gyro_signal),
      hint);
}

// "'a', 'b' and 'c'": the candidates scoring under `limit` (at most four, then a count).
std::string Within(const std::vector<Group>& groups, double limit) {
  std::vector<std::string> names;
  size_t n = 0;
  while (n < groups.size() && groups[n].best.score < limit) ++n;
  for (size_t i = 0; i < std::min<size_t>(n, 4); ++i) {
    names.push_back(absl::StrCat("'", groups[i].best.text, "'"));
  }
  if (n > 4) names.push_back(absl::StrCat(n - 4, " more"));
  std::string out = names[0];
  for (size_t i = 1; i < names.size(); ++i) {
    out += absl::StrCat(i + 1 == names.size() ? " and " : ", ", names[i]);
  }
  return out;
}

// The verdict from the ranked candidates (docs/conventions.md §10). A log whose values do not
// change is constant under every reading. When the best reading barely turns a log that others
// turn, either the log barely turns (degrees read as radians turn it, and fit far worse) or the
// best is a degenerate reading (a quaternion's values read as an axis and an angle in degrees)
// that explains a specific force held along one body axis as well as the true reading does.
void Judge(const std::vector<Group>& groups, double g, DetectReport* r) {
  const Fit& best = groups.front().best;
  const Fit* second = groups.size() > 1 ? &groups[1].best : nullptr;
  const Fit* turning = nullptr;  // the best reading that turns the log
  const double ratio = std::isnan(best.gyro_rms) ? kConfidentRatioAccelOnly : kConfidentRatio;
  double max_range = 0;
  for (const Group& group : groups) {
    max_range = std::max(max_range, group.best.range);
    if (turning == nullptr && group.best.range >= kMinRange) turning = &group.best;
  }
  if (r->pairs < kMinPairs) {
    r->verdict = Verdict::kInsufficient;
    r->reason = absl::StrCat("only ", r->pairs, " IMU samples pair with an orientation",
                             r->saturated > 0 ? absl::StrCat(" once the ", r->saturated,
                                                             " with a saturated accelerometer "
                                                             "axis are left out")
                                              : "");
  } else if (max_range < kMinRange) {
    r->verdict = Verdict::kInsufficient;
    r->reason = absl::StrFormat(
        "the attitude changes by %.1f deg at most under any reading: every reading explains a "
        "log that barely turns",
        max_range * internal::kDegPerRad);
  } else if (best.residual > kMaxResidual * g || std::fabs(best.gravity - g) > kMaxResidual * g ||
             GyroDisagrees(best)) {
    r->verdict = Verdict::kNoFit;
    r->reason = NoFitReason(best, g);
  } else if (best.range < kMinRange && turning->score >= ratio * best.score) {
    r->verdict = Verdict::kInsufficient;
    r->reason = absl::StrFormat(
        "the readings that fit barely turn the body (%.1f deg under the best, '%s'): every one "
        "of them explains a log that barely turns",
        best.range * internal::kDegPerRad, best.text);
  } else if (best.range < kMinRange) {
    r->verdict = Verdict::kAmbiguous;
    r->reason = absl::StrFormat(
        "the best reading, '%s', barely turns the body (%.1f deg), which explains any specific "
        "force that stays along one body axis; '%s' turns it and fits %.2f times worse%s",
        best.text, best.range * internal::kDegPerRad, turning->text,
        turning->score / std::max(best.score, 1e-300),
        std::isnan(best.gyro_rms) ? ": a gyroscope would decide" : "");
  } else if (second != nullptr && second->score < ratio * best.score) {
    r->verdict = Verdict::kAmbiguous;
    r->reason = absl::StrCat(Within(groups, ratio * best.score), " fit within ", ratio,
                             "x of each other: the log cannot tell them apart",
                             std::isnan(best.gyro_rms) ? " (a gyroscope may)" : "");
  } else {
    r->verdict = Verdict::kConfident;
    r->reason = second == nullptr ? "only one reading fits"
                                  : absl::StrFormat("the next reading fits %.1f times worse",
                                                    second->score / std::max(best.score, 1e-300));
  }
}

}  // namespace

absl::string_view VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kConfident:
      return "confident";
    case Verdict::kAmbiguous:
      return "ambiguous";
    case Verdict::kInsufficient:
      return "insufficient";
    case Verdict::kNoFit:
      return "no_fit";
  }
  return "unknown";
}

absl::StatusOr<DetectReport> Detect(const DetectInput& input, const DetectOptions& options) {
  ORIENT_RETURN_IF_ERROR(CheckShapes(input));
  ORIENT_RETURN_IF_ERROR(CheckOptions(options));
  if (options.representation.has_value() &&
      InfoOf(*options.representation).value_count != input.value_count) {
    return absl::InvalidArgumentError(absl::StrCat("orientation: ", input.value_count,
                                                   " values per sample, but ",
                                                   InfoOf(*options.representation).name, " holds ",
                                                   InfoOf(*options.representation).value_count));
  }
  const std::vector<Spec> readings = Readings(options.representation, input.value_count);
  if (readings.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("no representation holds ", input.value_count,
                                                   " values (", RepresentationNames(), ")"));
  }
  DetectInput in = input;
  ScaledImu scaled;
  ScaleImu(options, &in, &scaled);
  DetectReport report;
  report.orientation_samples = static_cast<int64_t>(in.orientation_ns.size());
  report.imu_samples = static_cast<int64_t>(in.imu_ns.size());
  report.pair_tolerance_ns = options.pair_tolerance_ns;
  report.readings_tried = static_cast<int>(readings.size());
  report.undetermined = {
      "the heading: which horizontal direction the world's axes point (ENU and NWU alike)",
      "the world's handedness", "the body's forward axis"};
  const std::vector<bool> saturated = Saturated(in.accel);
  std::vector<Pair> pairs;
  for (const Pair& p : PairByTime(in.orientation_ns, in.imu_ns, options.pair_tolerance_ns)) {
    if (Unusable(in.accel, p.imu) || Unusable(in.gyro, p.imu)) {
      ++report.rejected;
    } else if (saturated[p.imu]) {
      ++report.saturated;
    } else {
      pairs.push_back(p);
    }
  }
  report.pairs = static_cast<int64_t>(pairs.size());
  std::vector<Fit> fits;
  Workspace ws;
  for (const Spec& s : readings) {
    Fit f = FitReading(s, in, pairs, options.gravity, &ws);
    if (f.usable) fits.push_back(std::move(f));
  }
  if (fits.empty()) {
    report.verdict = Verdict::kInsufficient;
    report.reason = report.saturated > 0 && pairs.empty()
                        ? "every paired IMU sample has a saturated accelerometer axis"
                        : "no reading converts the orientations, or no IMU sample pairs with one";
    return report;
  }
  std::stable_sort(fits.begin(), fits.end(),
                   [](const Fit& a, const Fit& b) { return a.score < b.score; });
  std::vector<Group> groups = GroupSameRotations(std::move(fits));
  report.attitude_range_rad = groups.front().best.range;
  Judge(groups, options.gravity, &report);
  for (Group& g : groups) report.candidates.push_back(ToCandidate(std::move(g)));
  if (report.candidates[0].consistent_presets.empty()) {
    report.candidates[0].notes.push_back(
        "no preset's world has this up axis: a world of your own, or an IMU mounted otherwise "
        "than the orientation's body (docs/conventions.md §10)");
  }
  return report;
}

}  // namespace orient

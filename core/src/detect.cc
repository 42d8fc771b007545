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
constexpr int kFingerprintSamples = 256;  // samples compared to tell equivalent readings apart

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

// Each IMU sample with the orientation sample nearest in time, if within the tolerance.
std::vector<Pair> PairByTime(absl::Span<const int64_t> o, absl::Span<const int64_t> imu,
                             int64_t tolerance) {
  std::vector<Pair> pairs;
  if (o.empty()) return pairs;
  size_t i = 0;
  for (size_t j = 0; j < imu.size(); ++j) {
    while (i + 1 < o.size() && std::llabs(o[i + 1] - imu[j]) <= std::llabs(o[i] - imu[j])) ++i;
    if (std::llabs(o[i] - imu[j]) <= tolerance) pairs.push_back({i, j});
  }
  return pairs;
}

// One reading's fit: R·f about its mean, and the derived rate against the gyroscope.
struct Fit {
  Spec spec;
  std::string text;
  bool usable = false;
  double residual = 0, gravity = 0, gyro_rms = kNaN, score = 0, range = 0;
  double mean[3] = {0, 0, 0};
  std::vector<double> fingerprint;  // quaternions (canonical sign) of spread samples
};

void Rotate(const double* q, const double* v, double* out) {
  double r[9];
  internal::QuatToMatrix({q[0], q[1], q[2], q[3]}, r);
  for (int k = 0; k < 3; ++k) out[k] = r[3 * k] * v[0] + r[3 * k + 1] * v[1] + r[3 * k + 2] * v[2];
}

double GyroMisfit(const std::vector<double>& q, const std::vector<SampleStatus>& st,
                  const DetectInput& in, const std::vector<Pair>& pairs) {
  double sum = 0;
  int64_t n = 0;
  for (const Pair& p : pairs) {
    const size_t i = p.orientation;
    if (i == 0 || i + 1 >= st.size() || !st[i - 1].ok() || !st[i].ok() || !st[i + 1].ok()) {
      continue;
    }
    const double t1 = static_cast<double>(in.orientation_ns[i - 1] - in.orientation_ns[i]) * 1e-9;
    const double t2 = static_cast<double>(in.orientation_ns[i + 1] - in.orientation_ns[i]) * 1e-9;
    if (!(t1 < 0 && t2 > 0)) continue;
    double omega[3];
    internal::QuadraticRate(&q[4 * i], &q[4 * (i - 1)], t1, &q[4 * (i + 1)], t2, omega);
    for (int k = 0; k < 3; ++k) {
      const double d = omega[k] - in.gyro[3 * p.imu + k];
      sum += d * d;
    }
    ++n;
  }
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : kNaN;
}

Fit FitReading(const Spec& spec, const DetectInput& in, const std::vector<Pair>& pairs, double g) {
  Fit fit;
  fit.spec = spec;
  fit.text = FormatSpec(spec);
  absl::StatusOr<Converter> c = Converter::Create(spec, Spec());
  const size_t n = in.orientation.size() / static_cast<size_t>(in.value_count);
  std::vector<double> q(4 * n);
  std::vector<SampleStatus> st(n);
  if (!c.ok() || !c->ConvertBatch(in.orientation, absl::MakeSpan(q), absl::MakeSpan(st)).ok()) {
    return fit;
  }
  std::vector<double> fw;
  fw.reserve(3 * pairs.size());
  for (const Pair& p : pairs) {
    if (!st[p.orientation].ok()) continue;
    double w[3];
    Rotate(&q[4 * p.orientation], &in.accel[3 * p.imu], w);
    fw.insert(fw.end(), w, w + 3);
  }
  const size_t m = fw.size() / 3;
  if (m < pairs.size() * 9 / 10 || m == 0) return fit;  // most samples unreadable this way
  for (size_t i = 0; i < m; ++i) {
    for (int k = 0; k < 3; ++k) fit.mean[k] += fw[3 * i + k] / static_cast<double>(m);
  }
  double ss = 0;
  for (size_t i = 0; i < m; ++i) {
    for (int k = 0; k < 3; ++k) ss += (fw[3 * i + k] - fit.mean[k]) * (fw[3 * i + k] - fit.mean[k]);
  }
  fit.residual = std::sqrt(ss / static_cast<double>(m));
  fit.gravity =
      std::sqrt(fit.mean[0] * fit.mean[0] + fit.mean[1] * fit.mean[1] + fit.mean[2] * fit.mean[2]);
  fit.score = fit.residual / g;
  if (!in.gyro.empty()) {
    fit.gyro_rms = GyroMisfit(q, st, in, pairs);
    if (!std::isnan(fit.gyro_rms)) fit.score += fit.gyro_rms;  // rad/s: comparable weight
  }
  size_t first = 0;
  while (first < n && !st[first].ok()) ++first;
  const size_t step = std::max<size_t>(1, n / kFingerprintSamples);
  for (size_t i = first; i < n; ++i) {
    if (!st[i].ok()) continue;
    const double* a = &q[4 * first];
    const double* b = &q[4 * i];
    const double dot = std::fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
    fit.range = std::max(fit.range, 2 * std::acos(std::min(1.0, dot)));
    if ((i - first) % step == 0) {
      const double s = b[0] < 0 ? -1.0 : 1.0;
      for (int k = 0; k < 4; ++k) fit.fingerprint.push_back(s * b[k]);
    }
  }
  fit.usable = true;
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

// The verdict from the ranked fits (see the header).
void Judge(const std::vector<Fit>& groups, double g, DetectReport* r) {
  const Fit& best = groups.front();
  const Fit* second = groups.size() > 1 ? &groups[1] : nullptr;
  if (r->pairs < 50) {
    r->verdict = Verdict::kInsufficient;
    r->reason = absl::StrCat("only ", r->pairs, " IMU samples pair with an orientation");
  } else if (best.range < 0.2) {
    r->verdict = Verdict::kInsufficient;
    r->reason = absl::StrFormat(
        "the attitude changes by %.1f deg at most: every reading explains a log that barely "
        "turns",
        best.range * internal::kDegPerRad);
  } else if (best.residual > 0.25 * g || std::fabs(best.gravity - g) > 0.25 * g ||
             (!std::isnan(best.gyro_rms) && best.gyro_rms > 0.3)) {
    r->verdict = Verdict::kNoFit;
    r->reason = absl::StrFormat(
        "no reading explains the data: the best leaves %.2f m/s^2 of wander and a mean of %.2f "
        "m/s^2 (g = %.2f)%s",
        best.residual, best.gravity, g,
        std::isnan(best.gyro_rms)
            ? ""
            : absl::StrFormat(", gyroscope misfit %.3f rad/s", best.gyro_rms));
  } else if (second != nullptr && second->score < 2 * best.score) {
    r->verdict = Verdict::kAmbiguous;
    r->reason = absl::StrCat("'", best.text, "' and '", second->text,
                             "' fit almost equally well: the log cannot tell them apart");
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

absl::StatusOr<DetectReport> Detect(const DetectInput& in, const DetectOptions& options) {
  ORIENT_RETURN_IF_ERROR(CheckShapes(in));
  const std::vector<Spec> readings = Readings(options.representation, in.value_count);
  if (readings.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("no representation holds ", in.value_count,
                                                   " values (", RepresentationNames(), ")"));
  }
  DetectReport report;
  report.undetermined = {
      "the heading: which horizontal direction the world's axes point (ENU and NWU alike)",
      "the world's handedness", "the body's forward axis"};
  const std::vector<Pair> pairs =
      PairByTime(in.orientation_ns, in.imu_ns, options.pair_tolerance_ns);
  report.pairs = static_cast<int64_t>(pairs.size());
  std::vector<Fit> fits;
  for (const Spec& s : readings) {
    Fit f = FitReading(s, in, pairs, options.gravity);
    if (f.usable) fits.push_back(std::move(f));
  }
  if (fits.empty()) {
    report.verdict = Verdict::kInsufficient;
    report.reason = "no reading converts the orientations, or no IMU sample pairs with one";
    return report;
  }
  std::stable_sort(fits.begin(), fits.end(),
                   [](const Fit& a, const Fit& b) { return a.score < b.score; });
  std::vector<Fit> groups;
  std::vector<std::vector<std::string>> spellings;
  for (Fit& f : fits) {
    size_t g = 0;
    while (g < groups.size() && !SameRotations(groups[g], f)) ++g;
    if (g < groups.size()) {
      spellings[g].push_back(f.text);
      continue;
    }
    groups.push_back(std::move(f));
    spellings.emplace_back();
  }
  report.attitude_range_rad = groups.front().range;
  Judge(groups, options.gravity, &report);
  for (size_t g = 0; g < groups.size(); ++g) {
    DetectCandidate c;
    c.spec = groups[g].text;
    c.equivalent = std::move(spellings[g]);
    c.score = groups[g].score;
    c.residual_m_s2 = groups[g].residual;
    c.gravity_m_s2 = groups[g].gravity;
    c.gyro_rms_rad_s = groups[g].gyro_rms;
    c.world_up = UpAxis(groups[g].mean);
    c.consistent_presets = PresetsWithUp(c.world_up);
    report.candidates.push_back(std::move(c));
  }
  return report;
}

}  // namespace orient

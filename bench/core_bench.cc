// The core benchmark: each conversion through Orient's batch API (BM_Orient_*), through
// Eigen 3.4's own route (BM_Eigen_*), and, where it applies, through a plain hard-coded
// vectorised formula (BM_Plain_*), over the same 4,096 random samples per iteration
// (ORIENT_BENCH_BATCH=N in the environment for another size: bench/scipy_compare.py takes
// 1,000,000). Results are items (samples) per second; docs/performance.md holds the tables.
//
// Records (docs/conventions.md §8): an IMU record ned → ros beside the orientation alone and
// its plain loop (and with its two covariances, as sensor_msgs/Imu carries them), a vector
// re-expressed body → world, and a vector alone through a frame change and through the identity
// beside a memcpy of the same bytes. Before any timing, main checks that each plain kernel computes
// what Orient does (so a wrong baseline fails `make test`).
//
// Detect (BM_Detect_*): whole calls on one 100,000-sample log with a gyroscope, beside one
// ConvertBatch of the same samples (BM_DetectBaseline_*), in wall time; each Detect row first
// checks that Detect names the log's true convention, confidently.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bench/plain_kernels.h"
#include "internal/batch.h"
#include "orient/core/convert.h"
#include "orient/core/detect.h"
#include "orient/core/stream.h"

namespace {

int BatchFromEnvironment() {
  const char* n = std::getenv("ORIENT_BENCH_BATCH");
  const int batch = n != nullptr ? std::atoi(n) : 4096;
  return batch > 0 ? batch : 4096;
}

const int kBatch = BatchFromEnvironment();

std::vector<double> RandomQuaternions(int n) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g;
  std::vector<double> q(4 * n);
  for (int i = 0; i < n; ++i) {
    double v[4] = {g(rng), g(rng), g(rng), g(rng)};
    const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
    for (int k = 0; k < 4; ++k) q[4 * i + k] = v[k] / norm;
  }
  return q;
}

// The same rotations in another spec, converted once by Orient itself.
std::vector<double> Inputs(const std::string& spec) {
  const std::vector<double> q = RandomQuaternions(kBatch);
  if (spec == "quat") return q;
  const std::string frame = spec.find('@') != std::string::npos ? spec.substr(spec.find('@')) : "";
  const orient::Converter c = *orient::Converter::Create("quat" + frame, spec);
  std::vector<double> out(kBatch * c.output_width());
  std::vector<orient::SampleStatus> st(kBatch);
  (void)c.ConvertBatch(q, absl::MakeSpan(out), absl::MakeSpan(st));
  return out;
}

// kBatch records: a random rotation (unless `with_quat` is false), then `extra` normal values
// (the records' vectors and angular velocities).
std::vector<double> RecordInputs(bool with_quat, int extra) {
  const std::vector<double> q = RandomQuaternions(kBatch);
  std::mt19937_64 rng(43);
  std::normal_distribution<double> g;
  const int width = (with_quat ? 4 : 0) + extra;
  std::vector<double> in(static_cast<size_t>(width) * kBatch);
  for (int i = 0; i < kBatch; ++i) {
    double* r = &in[static_cast<size_t>(width) * i];
    if (with_quat) std::copy(&q[4 * i], &q[4 * i] + 4, r);
    for (int k = with_quat ? 4 : 0; k < width; ++k) r[k] = g(rng);
  }
  return in;
}

// The record specs measured, with their inputs.
const char kImuNed[] = "quat+angvel:body+vec:body@ned";
const char kImuRos[] = "quat+angvel:body+vec:body@ros";
std::vector<double> ImuInputs() { return RecordInputs(true, 6); }
std::vector<double> QuatVecInputs() { return RecordInputs(true, 3); }
std::vector<double> VecInputs() { return RecordInputs(false, 3); }

// sensor_msgs/Imu in full: each 3-vector followed by its covariance.
const char kImuCovNed[] = "quat+angvel:body+cov:body+vec:body+cov:body@ned";
const char kImuCovRos[] = "quat+angvel:body+cov:body+vec:body+cov:body@ros";

// kBatch such records (28 values), each covariance L·Lᵀ for a random L (positive definite).
std::vector<double> ImuCovInputs() {
  const std::vector<double> q = RandomQuaternions(kBatch);
  std::mt19937_64 rng(44);
  std::normal_distribution<double> g;
  std::vector<double> in(28 * static_cast<size_t>(kBatch));
  for (int i = 0; i < kBatch; ++i) {
    double* r = &in[28 * static_cast<size_t>(i)];
    std::copy(&q[4 * i], &q[4 * i] + 4, r);
    for (int at : {4, 16}) {
      for (int k = 0; k < 3; ++k) r[at + k] = g(rng);
      double l[9];
      for (double& v : l) v = g(rng);
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          r[at + 3 + 3 * a + b] =
              l[3 * a] * l[3 * b] + l[3 * a + 1] * l[3 * b + 1] + l[3 * a + 2] * l[3 * b + 2];
        }
      }
    }
  }
  return in;
}

void RunOrientOn(benchmark::State& state, const std::string& from, const std::string& to,
                 const std::vector<double>& in) {
  const orient::Converter c = *orient::Converter::Create(from, to);
  std::vector<double> out(kBatch * c.output_width());
  std::vector<orient::SampleStatus> st(kBatch);
  // Good samples only: a rejected one would time the error path instead.
  (void)c.ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(st));
  for (const orient::SampleStatus& s : st) {
    if (!s.ok()) {
      state.SkipWithError("an input sample was rejected");
      return;
    }
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(st)));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
  state.SetLabel(orient::internal::KernelIsa());
}

void RunOrient(benchmark::State& state, const std::string& from, const std::string& to) {
  RunOrientOn(state, from, to, Inputs(from));
}

// A plain kernel `f` over `in`, `out_width` values a sample out.
template <typename Kernel>
void RunPlain(benchmark::State& state, Kernel f, const std::vector<double>& in, int out_width) {
  std::vector<double> out(static_cast<size_t>(out_width) * kBatch);
  for (auto _ : state) {
    f(in.data(), kBatch, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

// Eigen's quaternions: the constructor takes w first; storage is x y z w.
Eigen::Quaterniond EigenQuat(const double* wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

void BM_Orient_QuatToEulerZYX(benchmark::State& s) { RunOrient(s, "quat", "euler:ZYX"); }
void BM_Orient_QuatToEulerZXZ(benchmark::State& s) { RunOrient(s, "quat", "euler:ZXZ"); }
void BM_Orient_EulerZYXToQuat(benchmark::State& s) { RunOrient(s, "euler:ZYX", "quat"); }
void BM_Orient_QuatToMatrix(benchmark::State& s) { RunOrient(s, "quat", "matrix"); }
void BM_Orient_MatrixToQuat(benchmark::State& s) { RunOrient(s, "matrix", "quat"); }
void BM_Orient_FrameNedToRos(benchmark::State& s) { RunOrient(s, "quat@ned", "quat@ros"); }

// Every sequence, intrinsic and extrinsic: quaternion → Euler.
void BM_Orient_QuatToEuler(benchmark::State& state) {
  const auto seqs = orient::EulerSequence::All(state.range(1) != 0);
  const std::string to = "euler:" + seqs[state.range(0)].ToString();
  RunOrient(state, "quat", to);
  state.SetLabel(to + " " + orient::internal::KernelIsa());
}

void BM_Eigen_QuatToEulerZYX(benchmark::State& state) {
  const std::vector<double> q = Inputs("quat");
  std::vector<double> out(3 * kBatch);
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) {
      const Eigen::Vector3d e = EigenQuat(&q[4 * i]).toRotationMatrix().eulerAngles(2, 1, 0);
      out[3 * i] = e[0], out[3 * i + 1] = e[1], out[3 * i + 2] = e[2];
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

void BM_Eigen_QuatToEulerZXZ(benchmark::State& state) {
  const std::vector<double> q = Inputs("quat");
  std::vector<double> out(3 * kBatch);
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) {
      const Eigen::Vector3d e = EigenQuat(&q[4 * i]).toRotationMatrix().eulerAngles(2, 0, 2);
      out[3 * i] = e[0], out[3 * i + 1] = e[1], out[3 * i + 2] = e[2];
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

void BM_Eigen_EulerZYXToQuat(benchmark::State& state) {
  const std::vector<double> e = Inputs("euler:ZYX");
  std::vector<double> out(4 * kBatch);
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) {
      const Eigen::Quaterniond q = Eigen::AngleAxisd(e[3 * i], Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(e[3 * i + 1], Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(e[3 * i + 2], Eigen::Vector3d::UnitX());
      out[4 * i] = q.w(), out[4 * i + 1] = q.x(), out[4 * i + 2] = q.y(), out[4 * i + 3] = q.z();
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

void BM_Eigen_QuatToMatrix(benchmark::State& state) {
  const std::vector<double> q = Inputs("quat");
  std::vector<double> out(9 * kBatch);
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) {
      // Row-major output, as Orient's default.
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> m(&out[9 * i]);
      m = EigenQuat(&q[4 * i]).toRotationMatrix();
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

void BM_Eigen_MatrixToQuat(benchmark::State& state) {
  const std::vector<double> m = Inputs("matrix");
  std::vector<double> out(4 * kBatch);
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) {
      const Eigen::Quaterniond q(Eigen::Matrix3d(
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&m[9 * i])));
      out[4 * i] = q.w(), out[4 * i + 1] = q.x(), out[4 * i + 2] = q.y(), out[4 * i + 3] = q.z();
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

// ned → ros as Eigen users write it: q_ros = q_NED_to_ENU * q_ned * q_FRD_to_FLU.
void BM_Eigen_FrameNedToRos(benchmark::State& state) {
  const std::vector<double> q = Inputs("quat@ned");
  const Eigen::Matrix3d cw = (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();
  const Eigen::Matrix3d cb = Eigen::Vector3d(1, -1, -1).asDiagonal();
  std::vector<double> out(4 * kBatch);
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) {
      const Eigen::Matrix3d r = cw * EigenQuat(&q[4 * i]).toRotationMatrix() * cb.transpose();
      const Eigen::Quaterniond o(r);
      out[4 * i] = o.w(), out[4 * i + 1] = o.x(), out[4 * i + 2] = o.y(), out[4 * i + 3] = o.z();
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

void BM_Plain_QuatToEulerZYX(benchmark::State& state) {
  const std::vector<double> q = Inputs("quat");
  std::vector<double> out(3 * kBatch);
  for (auto _ : state) {
    orient::bench::PlainQuatToYpr(q.data(), kBatch, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

void BM_Plain_EulerZYXToQuat(benchmark::State& state) {
  const std::vector<double> e = Inputs("euler:ZYX");
  std::vector<double> out(4 * kBatch);
  for (auto _ : state) {
    orient::bench::PlainYprToQuat(e.data(), kBatch, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

// Records. The orientation-only row beside them is BM_Orient_FrameNedToRos.
void BM_Orient_ImuNedToRos(benchmark::State& s) { RunOrientOn(s, kImuNed, kImuRos, ImuInputs()); }
void BM_Orient_ImuCovNedToRos(benchmark::State& s) {
  RunOrientOn(s, kImuCovNed, kImuCovRos, ImuCovInputs());
}
void BM_Plain_ImuNedToRos(benchmark::State& s) {
  RunPlain(s, orient::bench::PlainImuNedToRos, ImuInputs(), 10);
}
void BM_Plain_FrameNedToRos(benchmark::State& s) {
  RunPlain(s, orient::bench::PlainQuatNedToRos, Inputs("quat@ned"), 4);
}
void BM_Orient_VecBodyToWorld(benchmark::State& s) {
  RunOrientOn(s, "quat+vec:body", "quat+vec:world", QuatVecInputs());
}
void BM_Plain_VecBodyToWorld(benchmark::State& s) {
  RunPlain(s, orient::bench::PlainVecBodyToWorld, QuatVecInputs(), 7);
}
// A vector alone: a signed permutation (ned → ros), the identity, and a memcpy of its bytes.
void BM_Orient_VecNedToRos(benchmark::State& s) {
  RunOrientOn(s, "vec:body@ned", "vec:body@ros", VecInputs());
}
void BM_Orient_VecIdentity(benchmark::State& s) {
  RunOrientOn(s, "vec:body@ned", "vec:body@ned", VecInputs());
}
void BM_Memcpy_Vec(benchmark::State& s) {
  RunPlain(
      s, [](const double* in, int n, double* out) { std::memcpy(out, in, sizeof(double) * 3 * n); },
      VecInputs(), 3);
}

// The largest difference between Orient's output and a plain kernel's on the same records.
template <typename Kernel>
double PlainError(const char* from, const char* to, const std::vector<double>& in, Kernel f) {
  const orient::Converter c = *orient::Converter::Create(from, to);
  const int n = std::min<int>(4096, static_cast<int>(in.size() / c.input_width()));
  std::vector<double> want(static_cast<size_t>(n) * c.output_width()), got(want.size());
  std::vector<orient::SampleStatus> st(n);
  const absl::Span<const double> first(in.data(), static_cast<size_t>(n) * c.input_width());
  if (!c.ConvertBatch(first, absl::MakeSpan(want), absl::MakeSpan(st)).ok()) return 1e300;
  f(in.data(), n, got.data());
  double worst = 0;
  for (size_t k = 0; k < want.size(); ++k) worst = std::max(worst, std::fabs(want[k] - got[k]));
  return worst;
}

// Each record baseline computes what Orient does, to rounding (unit inputs, so 1e-12).
bool PlainKernelsAgree() {
  const double errors[] = {
      PlainError("quat@ned", "quat@ros", Inputs("quat@ned"), orient::bench::PlainQuatNedToRos),
      PlainError(kImuNed, kImuRos, ImuInputs(), orient::bench::PlainImuNedToRos),
      PlainError("quat+vec:body", "quat+vec:world", QuatVecInputs(),
                 orient::bench::PlainVecBodyToWorld)};
  bool ok = true;
  for (double e : errors) {
    if (!(e < 1e-12)) {
      std::fprintf(stderr, "orient_core_bench: a plain kernel differs from Orient by %g\n", e);
      ok = false;
    }
  }
  return ok;
}

// Streams (docs/conventions.md §9): the same quaternions through a StreamConverter, batch
// after batch at 100 Hz, plain, with a derived body rate, and resampled. Derivation is held to
// the plain stream's cost; the mean resampler to a cost per input sample that does not grow
// with the window (arg: input samples per window).
void RunStream(benchmark::State& state, const char* to, orient::StreamOptions options) {
  const orient::Converter c = *orient::Converter::Create("quat", to);
  orient::StreamConverter stream = *orient::StreamConverter::Create(c, options);
  const std::vector<double> in = Inputs("quat");
  std::vector<int64_t> times(kBatch);
  int64_t t = 1'000'000'000;
  orient::StreamOutput out;
  for (auto _ : state) {
    for (int64_t& ti : times) ti = t += 10'000'000;  // 100 Hz
    benchmark::DoNotOptimize(stream.Process(in, times, &out));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}
void BM_Stream_Plain(benchmark::State& s) { RunStream(s, "quat", {}); }
void BM_Stream_Derived(benchmark::State& s) { RunStream(s, "quat+angvel:body:derived", {}); }
void BM_Stream_DerivedWorldDeg(benchmark::State& s) {
  RunStream(s, "ypr:deg+angvel:world:derived:deg", {});
}
void BM_Stream_PlainYprDeg(benchmark::State& s) { RunStream(s, "ypr:deg", {}); }
void BM_Stream_Slerp(benchmark::State& s) {
  orient::StreamOptions o;
  o.resample_hz = 100.0 / static_cast<double>(s.range(0));
  RunStream(s, "quat", o);
}
void BM_Stream_Mean(benchmark::State& s) {
  orient::StreamOptions o;
  o.resample_hz = 100.0 / static_cast<double>(s.range(0));
  o.resample_method = orient::ResampleMethod::kMean;
  RunStream(s, "quat", o);
}

// Detect (orient/core/detect.h) on a 100,000-sample log: a body turning through large attitudes
// at 100 Hz, at rest in a z-up world, its accelerometer Rᵀ·(0, 0, g) and its gyroscope the body
// rate, on the orientations' own timestamps; the orientations written in the spec measured.
// Its baseline is one ConvertBatch of the same 100,000 values to quaternions, which is what
// each reading Detect tries starts with; docs/performance.md divides by it.
constexpr int kDetectSamples = 100'000;

struct DetectLog {
  std::vector<double> quat, accel, gyro;
  std::vector<int64_t> ns;
};

const DetectLog& DetectMotion() {
  static const DetectLog* log = [] {
    auto* out = new DetectLog;
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    const double dt = 0.01;
    for (int i = 0; i < kDetectSamples; ++i) {
      const double t = i * dt;
      const Eigen::Vector3d omega(std::sin(0.7 * t), std::cos(0.4 * t), 0.5 * std::sin(0.2 * t));
      const Eigen::Vector3d f = q.toRotationMatrix().transpose() * Eigen::Vector3d(0, 0, 9.80665);
      out->quat.insert(out->quat.end(), {q.w(), q.x(), q.y(), q.z()});
      out->accel.insert(out->accel.end(), {f.x(), f.y(), f.z()});
      out->gyro.insert(out->gyro.end(), {omega.x(), omega.y(), omega.z()});
      out->ns.push_back(static_cast<int64_t>(i) * 10'000'000);
      q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(omega.norm() * dt, omega.normalized())))
              .normalized();
    }
    return out;
  }();
  return *log;
}

// The log's orientations in `spec`, converted once by Orient.
std::vector<double> DetectValues(const std::string& spec, int* width) {
  const orient::Converter c = *orient::Converter::Create("quat", spec);
  *width = c.output_width();
  std::vector<double> out(static_cast<size_t>(kDetectSamples) * c.output_width());
  std::vector<orient::SampleStatus> st(kDetectSamples);
  (void)c.ConvertBatch(DetectMotion().quat, absl::MakeSpan(out), absl::MakeSpan(st));
  return out;
}

// Detect with the representation given (or, if absent, found from the value count); the run
// fails unless Detect names `spec` first, confidently, so that no error path is timed.
void RunDetect(benchmark::State& state, const std::string& spec,
               std::optional<orient::Representation> representation) {
  int width = 0;
  const std::vector<double> values = DetectValues(spec, &width);
  const DetectLog& log = DetectMotion();
  orient::DetectInput in{width, values, log.ns, log.accel, log.ns, log.gyro};
  orient::DetectOptions options;
  options.representation = representation;
  const absl::StatusOr<orient::DetectReport> check = orient::Detect(in, options);
  if (!check.ok() || check->verdict != orient::Verdict::kConfident || check->candidates.empty()) {
    state.SkipWithError("Detect did not answer confidently");
    return;
  }
  const orient::DetectCandidate& best = check->candidates[0];
  if (best.spec != spec &&
      std::find(best.equivalent.begin(), best.equivalent.end(), spec) == best.equivalent.end()) {
    state.SkipWithError(("Detect named " + best.spec + ", not " + spec).c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(orient::Detect(in, options));
  state.SetItemsProcessed(state.iterations() * kDetectSamples);
  state.counters["readings"] = check->readings_tried;
}

// One ConvertBatch of the same values to quaternions: the cost of one reading's conversion.
void RunDetectBaseline(benchmark::State& state, const std::string& spec) {
  int width = 0;
  const std::vector<double> values = DetectValues(spec, &width);
  const orient::Converter c = *orient::Converter::Create(spec, "quat");
  std::vector<double> out(4 * static_cast<size_t>(kDetectSamples));
  std::vector<orient::SampleStatus> st(kDetectSamples);
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.ConvertBatch(values, absl::MakeSpan(out), absl::MakeSpan(st)));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kDetectSamples);
}

void BM_Detect_Quat(benchmark::State& s) {
  RunDetect(s, "quat:xyzw", orient::Representation::kQuaternion);
}
void BM_Detect_Matrix(benchmark::State& s) {
  RunDetect(s, "matrix:colmajor", orient::Representation::kMatrix);
}
void BM_Detect_Euler(benchmark::State& s) {
  RunDetect(s, "euler:ZXY:deg", orient::Representation::kEuler);
}
void BM_Detect_Auto3(benchmark::State& s) { RunDetect(s, "euler:ZXY:deg", std::nullopt); }
void BM_DetectBaseline_QuatConvertBatch(benchmark::State& s) { RunDetectBaseline(s, "quat:xyzw"); }
void BM_DetectBaseline_MatrixConvertBatch(benchmark::State& s) {
  RunDetectBaseline(s, "matrix:colmajor");
}
void BM_DetectBaseline_EulerConvertBatch(benchmark::State& s) {
  RunDetectBaseline(s, "euler:ZXY:deg");
}

BENCHMARK(BM_Orient_QuatToEulerZYX);
BENCHMARK(BM_Eigen_QuatToEulerZYX);
BENCHMARK(BM_Plain_QuatToEulerZYX);
BENCHMARK(BM_Orient_QuatToEulerZXZ);
BENCHMARK(BM_Eigen_QuatToEulerZXZ);
BENCHMARK(BM_Orient_EulerZYXToQuat);
BENCHMARK(BM_Eigen_EulerZYXToQuat);
BENCHMARK(BM_Plain_EulerZYXToQuat);
BENCHMARK(BM_Orient_QuatToMatrix);
BENCHMARK(BM_Eigen_QuatToMatrix);
BENCHMARK(BM_Orient_MatrixToQuat);
BENCHMARK(BM_Eigen_MatrixToQuat);
BENCHMARK(BM_Orient_FrameNedToRos);
BENCHMARK(BM_Eigen_FrameNedToRos);
BENCHMARK(BM_Plain_FrameNedToRos);
BENCHMARK(BM_Orient_ImuNedToRos);
BENCHMARK(BM_Plain_ImuNedToRos);
BENCHMARK(BM_Orient_ImuCovNedToRos);
BENCHMARK(BM_Orient_VecBodyToWorld);
BENCHMARK(BM_Plain_VecBodyToWorld);
BENCHMARK(BM_Orient_VecNedToRos);
BENCHMARK(BM_Orient_VecIdentity);
BENCHMARK(BM_Memcpy_Vec);
BENCHMARK(BM_Stream_Plain);
BENCHMARK(BM_Stream_Derived);
BENCHMARK(BM_Stream_PlainYprDeg);
BENCHMARK(BM_Stream_DerivedWorldDeg);
BENCHMARK(BM_Stream_Slerp)->Arg(10)->Arg(100);
BENCHMARK(BM_Stream_Mean)->Arg(10)->Arg(100);
BENCHMARK(BM_Orient_QuatToEuler)->ArgsProduct({benchmark::CreateDenseRange(0, 11, 1), {1, 0}});
// Whole calls on a 100,000-sample log, in wall time (what a user waits for).
BENCHMARK(BM_DetectBaseline_QuatConvertBatch)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DetectBaseline_MatrixConvertBatch)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DetectBaseline_EulerConvertBatch)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Detect_Quat)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Detect_Matrix)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Detect_Euler)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Detect_Auto3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (!PlainKernelsAgree()) return 1;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

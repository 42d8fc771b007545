// The core benchmark: each conversion through Orient's batch API (BM_Orient_*), through
// Eigen 3.4's own route (BM_Eigen_*), and, where it applies, through a plain hard-coded
// vectorised formula (BM_Plain_*), over the same 4,096 random samples per iteration
// (ORIENT_BENCH_BATCH=N in the environment for another size: bench/scipy_compare.py takes
// 1,000,000). Results are items (samples) per second; docs/performance.md holds the tables.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "bench/plain_kernels.h"
#include "internal/batch.h"
#include "orient/core/convert.h"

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

void RunOrient(benchmark::State& state, const std::string& from, const std::string& to) {
  const orient::Converter c = *orient::Converter::Create(from, to);
  const std::vector<double> in = Inputs(from);
  std::vector<double> out(kBatch * c.output_width());
  std::vector<orient::SampleStatus> st(kBatch);
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.ConvertBatch(in, absl::MakeSpan(out), absl::MakeSpan(st)));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
  state.SetLabel(orient::internal::KernelIsa());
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
BENCHMARK(BM_Orient_QuatToEuler)->ArgsProduct({benchmark::CreateDenseRange(0, 11, 1), {1, 0}});

}  // namespace

BENCHMARK_MAIN();

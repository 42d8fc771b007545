// orient_soak: bounded load and soak on loopback. Starts its own orientd on 127.0.0.1:0 (or
// uses --server), then for --seconds runs --streams ConvertStreams (each a ping-pong of small
// batches, a new stream every --stream_requests requests) and --unary_clients threads of
// small Convert calls, while it samples orientd's RSS (/proc/PID/status VmRSS) every
// --sample_interval. It prints one JSON object: throughput, p50/p99 latency, errors, RSS at
// the end of the warm-up, its maximum after it and at the end; --rss_csv writes the samples.
//
//   build/bin/orient_soak --seconds=600 --streams=16 --unary_clients=4 --rss_csv=rss.csv
//   build/bin/orient_soak --seconds=20 --check     # exit 1 on any error or RSS growth
//
// --check fails on any call error, on a response that does not answer its request, or when
// RSS after the warm-up (the first quarter, at least 3 s) exceeds its value at the warm-up's
// end by more than --max_rss_growth_mib. No timing is checked.
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/synchronization/mutex.h"
#include "bench/server_process.h"
#include "orient/v1/orient_service.grpc.pb.h"

ABSL_FLAG(std::string, orientd, ORIENT_SOAK_ORIENTD, "Path of the orientd binary to start.");
ABSL_FLAG(std::string, server, "",
          "Use this running orientd (HOST:PORT) instead; RSS then "
          "needs --server_pid.");
ABSL_FLAG(int, server_pid, 0, "With --server: its pid, for the RSS samples.");
ABSL_FLAG(double, seconds, 20, "How long the load runs.");
ABSL_FLAG(int, streams, 8, "Concurrent ConvertStreams.");
ABSL_FLAG(int, stream_requests, 1000, "Requests per stream before it is closed and reopened.");
ABSL_FLAG(int, unary_clients, 4, "Threads of unary Convert calls.");
ABSL_FLAG(int, batch, 16, "Samples per request.");
ABSL_FLAG(double, sample_interval, 1.0, "Seconds between RSS samples.");
ABSL_FLAG(std::string, rss_csv, "", "Write the RSS samples here: seconds,rss_bytes.");
ABSL_FLAG(bool, check, false, "Exit 1 on any error or RSS growth past the bound.");
ABSL_FLAG(double, max_rss_growth_mib, 64, "--check: RSS growth allowed after the warm-up.");

namespace {

using Clock = std::chrono::steady_clock;
using orient::v1::ConvertRequest;
using orient::v1::ConvertResponse;
using orient::v1::ConvertStreamRequest;
using orient::v1::ConvertStreamResponse;
using orient::v1::OrientService;

int64_t RssBytes(pid_t pid) {
  std::ifstream in(absl::StrCat("/proc/", pid, "/status"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) != 0) continue;
    std::istringstream fields(line.substr(6));
    int64_t kb = -1;
    fields >> kb;
    return kb * 1024;
  }
  return -1;
}

// Latencies in microseconds, per thread, merged at the end.
struct Stats {
  std::vector<double> latency_us;
  int64_t calls = 0;
  int64_t samples = 0;
  int64_t errors = 0;
  std::string first_error;

  void Error(const std::string& what) {
    if (errors++ == 0) first_error = what;
  }
};

double Percentile(std::vector<double>* v, double p) {
  if (v->empty()) return 0;
  const size_t k = std::min(v->size() - 1, static_cast<size_t>(p * static_cast<double>(v->size())));
  std::nth_element(v->begin(), v->begin() + static_cast<std::ptrdiff_t>(k), v->end());
  return (*v)[k];
}

std::vector<double> Quaternions(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<double> v(4 * static_cast<size_t>(n));
  for (double& x : v) x = g(rng);
  return v;
}

double Micros(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

std::chrono::system_clock::time_point Backstop(double seconds) {
  return std::chrono::system_clock::now() + std::chrono::seconds(60) +
         std::chrono::duration_cast<std::chrono::system_clock::duration>(
             std::chrono::duration<double>(seconds));
}

// Ping-pong streams: write one request, read its answer, check its sequence and size.
void RunStreams(OrientService::Stub* stub, int batch, int per_stream, double seconds,
                Clock::time_point stop, uint64_t seed, Stats* stats) {
  const std::vector<double> q = Quaternions(batch, seed);
  while (Clock::now() < stop) {
    grpc::ClientContext context;
    context.set_deadline(Backstop(seconds));
    auto stream = stub->ConvertStream(&context);
    ConvertStreamRequest request;
    ConvertStreamResponse response;
    bool broken = false;
    for (int i = 1; i <= per_stream && Clock::now() < stop; ++i) {
      request.set_sequence(static_cast<uint64_t>(i));
      if (i == 1) {
        request.mutable_from()->set_text("quat@ned");
        request.mutable_to()->set_text("ypr:deg@ros");
      } else {
        request.clear_from();
        request.clear_to();
      }
      request.mutable_batch()->mutable_values()->Assign(q.begin(), q.end());
      const Clock::time_point t0 = Clock::now();
      if (!stream->Write(request) || !stream->Read(&response)) {
        broken = true;
        break;
      }
      stats->latency_us.push_back(Micros(Clock::now() - t0));
      ++stats->calls;
      if (response.sequence() != static_cast<uint64_t>(i) ||
          response.result().sample_count() != static_cast<uint32_t>(batch) ||
          response.result().values_size() != 3 * batch) {
        stats->Error(absl::StrCat("stream response ", response.sequence(), " for request ", i,
                                  " with ", response.result().values_size(), " values"));
      }
      stats->samples += batch;
    }
    stream->WritesDone();
    if (!broken) {
      while (stream->Read(&response)) stats->Error("a response after the last request");
    }
    grpc::Status status = stream->Finish();
    if (!status.ok()) {
      stats->Error(absl::StrCat("stream: ", status.error_code(), " ", status.error_message()));
    } else if (broken) {
      stats->Error("stream ended OK with a request unanswered");
    }
  }
}

void RunUnary(OrientService::Stub* stub, int batch, double seconds, Clock::time_point stop,
              uint64_t seed, Stats* stats) {
  const std::vector<double> q = Quaternions(batch, seed);
  ConvertRequest request;
  request.mutable_from()->set_text("quat@ned");
  request.mutable_to()->set_text("matrix@ros");
  request.mutable_batch()->mutable_values()->Assign(q.begin(), q.end());
  ConvertResponse response;
  while (Clock::now() < stop) {
    grpc::ClientContext context;
    context.set_deadline(Backstop(seconds));
    const Clock::time_point t0 = Clock::now();
    grpc::Status status = stub->Convert(&context, request, &response);
    stats->latency_us.push_back(Micros(Clock::now() - t0));
    ++stats->calls;
    if (!status.ok()) {
      stats->Error(absl::StrCat("unary: ", status.error_code(), " ", status.error_message()));
    } else if (response.result().values_size() != 9 * batch) {
      stats->Error("unary: a short answer");
    } else {
      stats->samples += batch;
    }
  }
}

Stats Merge(std::vector<Stats>* all) {
  Stats m;
  for (Stats& s : *all) {
    m.latency_us.insert(m.latency_us.end(), s.latency_us.begin(), s.latency_us.end());
    m.calls += s.calls;
    m.samples += s.samples;
    if (s.errors > 0 && m.errors == 0) m.first_error = s.first_error;
    m.errors += s.errors;
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage("Bounded load and soak of orientd on loopback.");
  absl::ParseCommandLine(argc, argv);
  const double seconds = absl::GetFlag(FLAGS_seconds);
  const int streams = absl::GetFlag(FLAGS_streams);
  const int unary_clients = absl::GetFlag(FLAGS_unary_clients);
  const int batch = std::max(1, absl::GetFlag(FLAGS_batch));
  const double interval = std::max(0.05, absl::GetFlag(FLAGS_sample_interval));
  if (seconds <= 0 || seconds > 24 * 3600 || streams < 0 || unary_clients < 0 ||
      streams + unary_clients == 0) {
    std::fprintf(stderr, "orient_soak: need 0 < --seconds <= 86400 and some load\n");
    return 2;
  }

  std::unique_ptr<orient::bench::ServerProcess> own;
  std::string address = absl::GetFlag(FLAGS_server);
  pid_t pid = absl::GetFlag(FLAGS_server_pid);
  if (address.empty()) {
    own = std::make_unique<orient::bench::ServerProcess>(absl::GetFlag(FLAGS_orientd),
                                                         std::vector<std::string>{});
    address = own->address();
    pid = own->pid();
    if (address.empty()) {
      std::fprintf(stderr, "orient_soak: orientd did not start\n");
      return 1;
    }
  }

  // A few channels, so that the load spreads over connections as real clients' would.
  std::vector<std::unique_ptr<OrientService::Stub>> stubs;
  for (int c = 0; c < 4; ++c) {
    grpc::ChannelArguments args;
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    stubs.push_back(OrientService::NewStub(
        grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args)));
  }

  const Clock::time_point start = Clock::now();
  const Clock::time_point stop =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  std::vector<Stats> stream_stats(static_cast<size_t>(streams));
  std::vector<Stats> unary_stats(static_cast<size_t>(unary_clients));
  std::vector<std::thread> threads;
  for (int s = 0; s < streams; ++s) {
    threads.emplace_back(RunStreams, stubs[static_cast<size_t>(s) % stubs.size()].get(), batch,
                         std::max(1, absl::GetFlag(FLAGS_stream_requests)), seconds, stop, 100 + s,
                         &stream_stats[static_cast<size_t>(s)]);
  }
  for (int u = 0; u < unary_clients; ++u) {
    threads.emplace_back(RunUnary, stubs[static_cast<size_t>(u + 1) % stubs.size()].get(), batch,
                         seconds, stop, 200 + u, &unary_stats[static_cast<size_t>(u)]);
  }

  // RSS samples, on this thread.
  std::vector<std::pair<double, int64_t>> rss;
  const double warmup = std::max(3.0, seconds / 4);
  while (Clock::now() < stop) {
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    if (pid > 0) rss.emplace_back(t, RssBytes(pid));
    std::this_thread::sleep_for(std::chrono::duration<double>(interval));
  }
  for (std::thread& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  if (pid > 0) rss.emplace_back(elapsed, RssBytes(pid));

  int64_t rss_warm = -1, rss_max_after = -1, rss_first = -1, rss_last = -1;
  for (const auto& [t, bytes] : rss) {
    if (rss_first < 0) rss_first = bytes;
    rss_last = bytes;
    if (t <= warmup)
      rss_warm = bytes;
    else
      rss_max_after = std::max(rss_max_after, bytes);
  }
  if (rss_warm < 0) rss_warm = rss_first;

  const std::string csv = absl::GetFlag(FLAGS_rss_csv);
  if (!csv.empty()) {
    std::ofstream out(csv);
    out << "seconds,rss_bytes\n";
    for (const auto& [t, bytes] : rss) out << absl::StrFormat("%.1f,%d\n", t, bytes);
  }

  Stats st = Merge(&stream_stats);
  Stats un = Merge(&unary_stats);
  const double mib = 1048576.0;
  absl::PrintF(
      "{\"seconds\":%.1f,\"streams\":%d,\"unary_clients\":%d,\"batch\":%d,"
      "\"stream\":{\"requests\":%d,\"requests_per_s\":%.0f,\"samples_per_s\":%.0f,"
      "\"p50_us\":%.0f,\"p99_us\":%.0f,\"errors\":%d},"
      "\"unary\":{\"calls\":%d,\"calls_per_s\":%.0f,\"samples_per_s\":%.0f,"
      "\"p50_us\":%.0f,\"p99_us\":%.0f,\"errors\":%d},"
      "\"rss_mib\":{\"first\":%.1f,\"after_warmup\":%.1f,\"max_after_warmup\":%.1f,"
      "\"last\":%.1f,\"samples\":%d}}\n",
      elapsed, streams, unary_clients, batch, st.calls, st.calls / elapsed, st.samples / elapsed,
      Percentile(&st.latency_us, 0.5), Percentile(&st.latency_us, 0.99), st.errors, un.calls,
      un.calls / elapsed, un.samples / elapsed, Percentile(&un.latency_us, 0.5),
      Percentile(&un.latency_us, 0.99), un.errors, rss_first / mib, rss_warm / mib,
      rss_max_after / mib, rss_last / mib, static_cast<int>(rss.size()));
  std::fflush(stdout);
  if (st.errors > 0)
    std::fprintf(stderr, "orient_soak: first stream error: %s\n", st.first_error.c_str());
  if (un.errors > 0)
    std::fprintf(stderr, "orient_soak: first unary error: %s\n", un.first_error.c_str());

  if (!absl::GetFlag(FLAGS_check)) return 0;
  bool ok = true;
  if (st.errors + un.errors > 0) {
    std::fprintf(stderr, "orient_soak: FAIL: %d errors\n", static_cast<int>(st.errors + un.errors));
    ok = false;
  }
  if (st.calls + un.calls == 0) {
    std::fprintf(stderr, "orient_soak: FAIL: no call completed\n");
    ok = false;
  }
  const double growth = (rss_max_after - rss_warm) / mib;
  if (pid > 0 && rss_max_after > 0 && growth > absl::GetFlag(FLAGS_max_rss_growth_mib)) {
    std::fprintf(stderr, "orient_soak: FAIL: RSS grew %.1f MiB after the warm-up (bound %.0f)\n",
                 growth, absl::GetFlag(FLAGS_max_rss_growth_mib));
    ok = false;
  }
  return ok ? 0 : 1;
}

// orient_load: the service benchmark. Starts orientd and the echo baseline (orient_echo, the
// same messages with nothing converted) on loopback ports of their own, and measures both
// alternately, A B A B, in the same run:
//   stream    batches of B samples over K concurrent ConvertStreams, pipelined: samples/s
//   pingpong  one stream, one message in flight: latency p50 and p99 (the two servers take
//             turns message by message)
//   unary     K threads of Convert calls: calls/s and samples/s
// Each conversion is quat@ned → quat@ros, so requests and responses have the same size on
// both servers. Every loop is bounded by --seconds and talks to 127.0.0.1 only.
//
//   build/bin/orient_load                         # the whole matrix, a table
//   build/bin/orient_load --batch=256 --streams=8 --seconds=3 --json

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "bench/server_process.h"
#include "orient/v1/orient_service.grpc.pb.h"
#include "server/malloc_tuning.h"

ABSL_FLAG(std::string, orientd, ORIENT_LOAD_ORIENTD, "Path of the orientd binary.");
ABSL_FLAG(std::string, echo, ORIENT_LOAD_ECHO, "Path of the orient_echo baseline binary.");
ABSL_FLAG(int, batch, 0, "Samples per message; 0 runs 1, 16, 256 and 4096.");
ABSL_FLAG(int, streams, 0, "Concurrent streams (or unary threads); 0 runs 1 and 8.");
ABSL_FLAG(double, seconds, 2.0, "Length of each measurement, per server and round.");
ABSL_FLAG(int, rounds, 2,
          "A B rounds per measurement; the best of them counts for each server (the VM's "
          "noise moves single rounds by tens of percent).");
ABSL_FLAG(std::string, modes, "stream,pingpong,unary", "Which measurements, comma-separated.");
ABSL_FLAG(bool, json, false, "One JSON object per measurement instead of a table.");
ABSL_FLAG(bool, tune_malloc, true,
          "The malloc settings of server/malloc_tuning.h in this client and both servers "
          "(false: glibc's defaults in all three).");

namespace {

using Clock = std::chrono::steady_clock;
using orient::v1::ConvertRequest;
using orient::v1::ConvertResponse;
using orient::v1::ConvertStreamRequest;
using orient::v1::ConvertStreamResponse;
using orient::v1::OrientService;

Clock::duration Span(double seconds) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

// A backstop deadline well past the measurement (gRPC wants the system clock).
std::chrono::system_clock::time_point Deadline(double seconds) {
  return std::chrono::system_clock::now() + std::chrono::seconds(30) +
         std::chrono::duration_cast<std::chrono::system_clock::duration>(
             std::chrono::duration<double>(seconds));
}

struct Result {
  double samples_per_s = 0;
  double p50_us = 0, p99_us = 0;
};

std::vector<double> RandomQuaternions(int n) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  std::vector<double> v(4 * n);
  for (double& x : v) x = g(rng);
  return v;
}

void FillRequest(const std::vector<double>& values, ConvertStreamRequest* r) {
  r->mutable_batch()->mutable_values()->Assign(values.begin(), values.end());
}

void SetSpecs(ConvertStreamRequest* r) {
  r->mutable_from()->set_text("quat@ned");
  r->mutable_to()->set_text("quat@ros");
}

std::shared_ptr<grpc::Channel> Connect(const std::string& address) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(16 << 20);
  args.SetMaxSendMessageSize(16 << 20);
  auto channel = grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
  // Connected before any clock starts: the handshake is not what is measured.
  channel->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(30));
  return channel;
}

// K pipelined streams: a writer thread per stream sends until the time is up; the stream's
// reader counts the samples that come back.
Result Stream(const std::string& address, int batch, int streams, double seconds) {
  const auto channel = Connect(address);
  const std::vector<double> values = RandomQuaternions(batch);
  std::atomic<int64_t> received{0};
  const auto start = Clock::now();
  const Clock::time_point stop = start + Span(seconds);
  std::vector<std::thread> threads;
  for (int s = 0; s < streams; ++s) {
    threads.emplace_back([&] {
      auto stub = OrientService::NewStub(channel);
      grpc::ClientContext context;
      context.set_deadline(Deadline(seconds));
      auto rw = stub->ConvertStream(&context);
      std::thread writer([&] {
        ConvertStreamRequest request;
        FillRequest(values, &request);
        SetSpecs(&request);
        // At least one request, however late the thread starts (a tiny --seconds in a test).
        for (uint64_t seq = 1; seq == 1 || Clock::now() < stop; ++seq) {
          request.set_sequence(seq);
          if (!rw->Write(request)) break;
          if (seq == 1) request.clear_from(), request.clear_to();
        }
        rw->WritesDone();
      });
      ConvertStreamResponse response;
      int64_t mine = 0;
      while (rw->Read(&response)) mine += response.result().sample_count();
      writer.join();
      rw->Finish();
      received += mine;
    });
  }
  for (std::thread& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  return {received.load() / elapsed, 0, 0};
}

// p50 and p99 of `latencies_us` (sorted here) into `r`.
void SetPercentiles(std::vector<double>* latencies_us, Result* r) {
  if (latencies_us->empty()) return;
  std::sort(latencies_us->begin(), latencies_us->end());
  const size_t n = latencies_us->size();
  r->p50_us = (*latencies_us)[n / 2];
  r->p99_us = (*latencies_us)[std::min(n - 1, n * 99 / 100)];
}

// One message in flight on one stream to each server, taking turns message by message: both
// see the same moments of the machine's noise, which moves a p50 of tens of microseconds by
// a fifth between runs on this VM. Returns {orientd, echo}.
std::pair<Result, Result> PingPong(const std::string& orient_address,
                                   const std::string& echo_address, int batch, double seconds) {
  struct Side {
    std::unique_ptr<OrientService::Stub> stub;
    grpc::ClientContext context;
    std::unique_ptr<grpc::ClientReaderWriter<ConvertStreamRequest, ConvertStreamResponse>> rw;
    std::vector<double> latencies_us;
    int64_t samples = 0;
    bool ok = true;
  };
  const std::vector<double> values = RandomQuaternions(batch);
  Side sides[2];
  const std::string* addresses[2] = {&orient_address, &echo_address};
  for (int i = 0; i < 2; ++i) {
    sides[i].stub = OrientService::NewStub(Connect(*addresses[i]));
    sides[i].context.set_deadline(Deadline(seconds));
    sides[i].rw = sides[i].stub->ConvertStream(&sides[i].context);
  }
  ConvertStreamRequest request;
  FillRequest(values, &request);
  ConvertStreamResponse response;
  const auto start = Clock::now();
  const Clock::time_point stop = start + Span(seconds);
  for (uint64_t seq = 1; seq == 1 || (Clock::now() < stop && seq <= 10000000); ++seq) {
    if (seq == 1) SetSpecs(&request);
    request.set_sequence(seq);
    for (Side& side : sides) {
      if (!side.ok) continue;
      const auto t0 = Clock::now();
      side.ok = side.rw->Write(request) && side.rw->Read(&response);
      if (!side.ok) continue;
      side.latencies_us.push_back(
          std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      side.samples += response.result().sample_count();
    }
    if (seq == 1) request.clear_from(), request.clear_to();
    if (!sides[0].ok && !sides[1].ok) break;
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  Result results[2];
  for (int i = 0; i < 2; ++i) {
    sides[i].rw->WritesDone();
    sides[i].rw->Finish();
    results[i].samples_per_s = sides[i].samples / elapsed;
    SetPercentiles(&sides[i].latencies_us, &results[i]);
  }
  return {results[0], results[1]};
}

// K threads of unary calls.
Result Unary(const std::string& address, int batch, int threads_n, double seconds) {
  const auto channel = Connect(address);
  const std::vector<double> values = RandomQuaternions(batch);
  std::atomic<int64_t> samples{0};
  const auto start = Clock::now();
  const Clock::time_point stop = start + Span(seconds);
  std::vector<std::thread> threads;
  for (int t = 0; t < threads_n; ++t) {
    threads.emplace_back([&] {
      auto stub = OrientService::NewStub(channel);
      ConvertRequest request;
      request.mutable_from()->set_text("quat@ned");
      request.mutable_to()->set_text("quat@ros");
      request.mutable_batch()->mutable_values()->Assign(values.begin(), values.end());
      ConvertResponse response;
      int64_t mine = 0;
      do {  // at least one call
        grpc::ClientContext context;
        context.set_deadline(Deadline(seconds));
        if (!stub->Convert(&context, request, &response).ok()) break;
        mine += response.result().sample_count();
      } while (Clock::now() < stop);
      samples += mine;
    });
  }
  for (std::thread& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  return {samples.load() / elapsed, 0, 0};
}

Result Measure(const std::string& mode, const std::string& address, int batch, int streams,
               double seconds) {
  if (mode == "unary") return Unary(address, batch, streams, seconds);
  return Stream(address, batch, streams, seconds);
}

// The better of two rounds: more throughput; for ping-pong the lower p50 (with its p99).
// A round that got nothing back has no p50: it never wins.
Result Best(const Result& a, const Result& b, bool latency) {
  if (a.samples_per_s == 0 || b.samples_per_s == 0) return a.samples_per_s > 0 ? a : b;
  if (latency) return a.p50_us <= b.p50_us ? a : b;
  return a.samples_per_s >= b.samples_per_s ? a : b;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "Measures orientd against an echo baseline on loopback (stream, pingpong, unary).\n"
      "  orient_load --batch=256 --streams=8 --seconds=3 --json");
  absl::ParseCommandLine(argc, argv);
  const double seconds = absl::GetFlag(FLAGS_seconds);
  if (!(seconds > 0 && seconds <= 600)) {
    std::fprintf(stderr, "orient_load: --seconds must be in (0, 600]\n");
    return 2;
  }
  const int rounds = absl::GetFlag(FLAGS_rounds);
  if (rounds < 1 || rounds > 100) {
    std::fprintf(stderr, "orient_load: --rounds must be in [1, 100]\n");
    return 2;
  }
  std::vector<int> batches = {1, 16, 256, 4096}, streams = {1, 8};
  if (absl::GetFlag(FLAGS_batch) > 0) batches = {absl::GetFlag(FLAGS_batch)};
  if (absl::GetFlag(FLAGS_streams) > 0) streams = {absl::GetFlag(FLAGS_streams)};
  const bool json = absl::GetFlag(FLAGS_json);
  const bool tune_malloc = absl::GetFlag(FLAGS_tune_malloc);
  if (tune_malloc) orient::server::TuneMallocForMessages();

  const std::vector<std::string> malloc_flag = {tune_malloc ? "--tune_malloc=true"
                                                           : "--tune_malloc=false"};
  orient::bench::ServerProcess orient(absl::GetFlag(FLAGS_orientd), malloc_flag);
  orient::bench::ServerProcess echo(absl::GetFlag(FLAGS_echo), malloc_flag);
  if (orient.address().empty() || echo.address().empty()) {
    std::fprintf(stderr, "orient_load: could not start %s and %s\n",
                 absl::GetFlag(FLAGS_orientd).c_str(), absl::GetFlag(FLAGS_echo).c_str());
    return 1;
  }
  if (!json) {
    std::printf("%-9s %6s %7s %16s %16s %7s %18s %18s %9s\n", "mode", "batch", "streams",
                "orient samples/s", "echo samples/s", "ratio", "orient p50/p99 us",
                "echo p50/p99 us", "p50 ratio");
  }
  int failures = 0;
  for (const absl::string_view mode : absl::StrSplit(absl::GetFlag(FLAGS_modes), ',')) {
    const std::string m(mode);
    for (int b : batches) {
      for (int k : (m == "pingpong" ? std::vector<int>{1} : streams)) {
        // A B A B …: the same conditions for both, round after round (ping-pong takes turns
        // message by message within each round).
        const bool latency = m == "pingpong";
        Result a, e;
        for (int r = 0; r < rounds; ++r) {
          Result round_a, round_e;
          if (latency) {
            std::tie(round_a, round_e) = PingPong(orient.address(), echo.address(), b, seconds);
          } else {
            round_a = Measure(m, orient.address(), b, k, seconds);
            round_e = Measure(m, echo.address(), b, k, seconds);
          }
          a = r == 0 ? round_a : Best(a, round_a, latency);
          e = r == 0 ? round_e : Best(e, round_e, latency);
        }
        if (a.samples_per_s == 0 || e.samples_per_s == 0) ++failures;
        const double ratio = e.samples_per_s > 0 ? a.samples_per_s / e.samples_per_s : 0;
        // Latency: orientd's p50 over echo's (the goal is at most 1.15); 0 without latencies.
        const double p50_ratio = e.p50_us > 0 ? a.p50_us / e.p50_us : 0;
        if (json) {
          std::printf(
              "{\"mode\": \"%s\", \"batch\": %d, \"streams\": %d, \"orient_samples_per_s\": "
              "%.0f, \"echo_samples_per_s\": %.0f, \"ratio\": %.3f, \"orient_p50_us\": %.1f, "
              "\"orient_p99_us\": %.1f, \"echo_p50_us\": %.1f, \"echo_p99_us\": %.1f, "
              "\"p50_ratio\": %.3f}\n",
              m.c_str(), b, k, a.samples_per_s, e.samples_per_s, ratio, a.p50_us, a.p99_us, e.p50_us,
              e.p99_us, p50_ratio);
        } else {
          std::printf("%-9s %6d %7d %16.0f %16.0f %7.3f %8.1f/%-9.1f %8.1f/%-9.1f %9.3f\n",
                      m.c_str(), b, k, a.samples_per_s, e.samples_per_s, ratio, a.p50_us,
                      a.p99_us, e.p50_us, e.p99_us, p50_ratio);
        }
        std::fflush(stdout);
      }
    }
  }
  if (failures > 0) std::fprintf(stderr, "orient_load: %d measurements got nothing back\n", failures);
  return failures > 0 ? 1 : 0;
}

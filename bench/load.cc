// orient_load: the service benchmark. Starts orientd and the echo baselines (orient_echo, the
// same messages with nothing converted; one per --echo_slots) on loopback ports of their own,
// and measures them alternately, A B then B A, round after round in the same run (--rounds;
// medians reported, each ratio the median of the rounds' own ratios):
//   stream    batches of B samples over K concurrent ConvertStreams, pipelined: samples/s
//   pingpong  one stream, one message in flight: latency p50 and p99 (the two servers take
//             turns message by message)
//   unary     K threads of Convert calls: calls/s and samples/s
// Each conversion is quat@ned → quat@ros (--record=quat, 4 values a sample) or an IMU record
// quat+angvel:body+vec:body@ned → @ros (--record=imu, 10 values), or a stream deriving a body
// rate, quat → quat+angvel:body:derived (--record=derived, timestamped, streams only; its
// outputs come one behind and the last in the end-of-stream response), so requests and responses
// have the same size on every server. Streams are compared with the faster echo of each round:
// orientd's read-ahead (--slots=3) and a wider one (64) are both run, since which is faster
// depends on the machine; ping-pong (one message in flight) and unary calls do not use it and
// run the first echo only. Every loop is bounded by --seconds and talks to 127.0.0.1 only.
//
//   build/bin/orient_load                         # the whole matrix, a table
//   build/bin/orient_load --batch=256 --streams=8 --seconds=3 --json
//   build/bin/orient_load --record=imu --modes=stream --rounds=5

#include <grpcpp/grpcpp.h>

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

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "bench/server_process.h"
#include "orient/server/malloc_tuning.h"
#include "orient/v1/orient_service.grpc.pb.h"

ABSL_FLAG(std::string, orientd, ORIENT_LOAD_ORIENTD, "Path of the orientd binary.");
ABSL_FLAG(std::string, echo, ORIENT_LOAD_ECHO, "Path of the orient_echo baseline binary.");
ABSL_FLAG(std::string, echo_slots, "3,64",
          "One echo per entry, each with that --slots (read-ahead); streams are compared with "
          "the faster of them in each round, ping-pong and unary with the first. Empty: one "
          "--echo started without --slots (another orientd as the baseline, say).");
ABSL_FLAG(std::string, record, "quat",
          "What a sample is: quat (quat@ned → quat@ros, 4 values), imu "
          "(quat+angvel:body+vec:body@ned → @ros, 10 values) or derived (quat → "
          "quat+angvel:body:derived, timestamped; --modes=stream only).");
ABSL_FLAG(int, batch, 0, "Samples per message; 0 runs 1, 16, 256 and 4096.");
ABSL_FLAG(int, streams, 0, "Concurrent streams (or unary threads); 0 runs 1 and 8.");
ABSL_FLAG(double, seconds, 2.0, "Length of each measurement, per server and round.");
ABSL_FLAG(int, rounds, 3,
          "Rounds per measurement, each measuring both servers (A B, then B A, …); the figures "
          "are medians over the rounds and the ratios medians of each round's own ratio (the "
          "VM's noise moves single rounds by tens of percent).");
ABSL_FLAG(std::string, modes, "stream,pingpong,unary", "Which measurements, comma-separated.");
ABSL_FLAG(bool, json, false, "One JSON object per measurement instead of a table.");
ABSL_FLAG(bool, verbose, false, "Each round's figures on stderr as well.");
ABSL_FLAG(bool, tune_malloc, true,
          "The malloc settings of orient/server/malloc_tuning.h in this client and both servers "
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

// What is converted: both specs and the values a sample (the same on both sides).
struct Workload {
  std::string from, to;
  int width = 4;       // values a sample in
  bool timed = false;  // requests carry timestamps (a derived stream needs them)
};

Workload WorkloadNamed(const std::string& record) {
  if (record == "imu") {
    return {"quat+angvel:body+vec:body@ned", "quat+angvel:body+vec:body@ros", 10};
  }
  if (record == "derived") return {"quat", "quat+angvel:body:derived", 4, true};
  return {"quat@ned", "quat@ros", 4};
}

// n samples of random normal values (orientd normalises the quaternions).
std::vector<double> RandomValues(const Workload& w, int n) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  std::vector<double> v(static_cast<size_t>(w.width) * n);
  for (double& x : v) x = g(rng);
  return v;
}

void FillRequest(const std::vector<double>& values, ConvertStreamRequest* r) {
  r->mutable_batch()->mutable_values()->Assign(values.begin(), values.end());
}

void SetSpecs(const Workload& w, ConvertStreamRequest* r) {
  r->mutable_from()->set_text(w.from);
  r->mutable_to()->set_text(w.to);
}

// Samples in a result: orientd's output_count, or for the echo (which leaves it 0 and echoes the
// input) its values; the echo's sample_count assumes quaternions.
int64_t SamplesIn(const Workload& w, const orient::v1::BatchResult& r) {
  return r.output_count() > 0 ? r.output_count() : r.values_size() / w.width;
}

// Timestamps for the next batch of a timed workload, 10 ms apart across the whole stream.
void NextTimes(const Workload& w, int batch, int64_t* t, ConvertStreamRequest* r) {
  if (!w.timed) return;
  auto* times = r->mutable_batch()->mutable_timestamps_ns();
  times->Resize(batch, 0);
  for (int i = 0; i < batch; ++i) times->Set(i, *t += 10'000'000);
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
Result Stream(const Workload& w, const std::string& address, int batch, int streams,
              double seconds) {
  const auto channel = Connect(address);
  const std::vector<double> values = RandomValues(w, batch);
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
        SetSpecs(w, &request);
        // At least one request, however late the thread starts (a tiny --seconds in a test).
        int64_t t = 0;
        for (uint64_t seq = 1; seq == 1 || Clock::now() < stop; ++seq) {
          request.set_sequence(seq);
          NextTimes(w, batch, &t, &request);
          if (!rw->Write(request)) break;
          if (seq == 1) request.clear_from(), request.clear_to();
        }
        rw->WritesDone();
      });
      ConvertStreamResponse response;
      int64_t mine = 0;
      while (rw->Read(&response)) mine += SamplesIn(w, response.result());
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
std::pair<Result, Result> PingPong(const Workload& w, const std::string& orient_address,
                                   const std::string& echo_address, int batch, double seconds) {
  struct Side {
    std::unique_ptr<OrientService::Stub> stub;
    grpc::ClientContext context;
    std::unique_ptr<grpc::ClientReaderWriter<ConvertStreamRequest, ConvertStreamResponse>> rw;
    std::vector<double> latencies_us;
    int64_t samples = 0;
    bool ok = true;
  };
  const std::vector<double> values = RandomValues(w, batch);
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
    if (seq == 1) SetSpecs(w, &request);
    request.set_sequence(seq);
    for (Side& side : sides) {
      if (!side.ok) continue;
      const auto t0 = Clock::now();
      side.ok = side.rw->Write(request) && side.rw->Read(&response);
      if (!side.ok) continue;
      side.latencies_us.push_back(
          std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      side.samples += SamplesIn(w, response.result());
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
Result Unary(const Workload& w, const std::string& address, int batch, int threads_n,
             double seconds) {
  const auto channel = Connect(address);
  const std::vector<double> values = RandomValues(w, batch);
  std::atomic<int64_t> samples{0};
  const auto start = Clock::now();
  const Clock::time_point stop = start + Span(seconds);
  std::vector<std::thread> threads;
  for (int t = 0; t < threads_n; ++t) {
    threads.emplace_back([&] {
      auto stub = OrientService::NewStub(channel);
      ConvertRequest request;
      request.mutable_from()->set_text(w.from);
      request.mutable_to()->set_text(w.to);
      request.mutable_batch()->mutable_values()->Assign(values.begin(), values.end());
      ConvertResponse response;
      int64_t mine = 0;
      do {  // at least one call
        grpc::ClientContext context;
        context.set_deadline(Deadline(seconds));
        if (!stub->Convert(&context, request, &response).ok()) break;
        mine += SamplesIn(w, response.result());
      } while (Clock::now() < stop);
      samples += mine;
    });
  }
  for (std::thread& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  return {samples.load() / elapsed, 0, 0};
}

Result Measure(const Workload& w, const std::string& mode, const std::string& address, int batch,
               int streams, double seconds) {
  if (mode == "unary") return Unary(w, address, batch, streams, seconds);
  return Stream(w, address, batch, streams, seconds);
}

// The median of `v` (the mean of the middle two for an even count); 0 if empty.
double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

// What the rounds of one measurement give: each figure the median over the rounds, and the
// ratios the medians of each round's own ratio, since the two servers of one round share its
// moment of the machine's noise (single rounds here move by a factor of two at B = 4096,
// K = 8, for both servers alike).
struct Summary {
  Result orient, echo;
  double ratio = 0, p50_ratio = 0;
  bool failed = false;  // a round got nothing back from one of the servers
};

Summary Summarize(const std::vector<Result>& a, const std::vector<Result>& e) {
  Summary out;
  std::vector<double> a_rate, e_rate, a_p50, e_p50, a_p99, e_p99, ratios, p50_ratios;
  for (size_t r = 0; r < a.size(); ++r) {
    if (a[r].samples_per_s == 0 || e[r].samples_per_s == 0) out.failed = true;
    a_rate.push_back(a[r].samples_per_s);
    e_rate.push_back(e[r].samples_per_s);
    a_p50.push_back(a[r].p50_us);
    e_p50.push_back(e[r].p50_us);
    a_p99.push_back(a[r].p99_us);
    e_p99.push_back(e[r].p99_us);
    if (e[r].samples_per_s > 0) ratios.push_back(a[r].samples_per_s / e[r].samples_per_s);
    if (e[r].p50_us > 0) p50_ratios.push_back(a[r].p50_us / e[r].p50_us);
  }
  out.orient = {Median(a_rate), Median(a_p50), Median(a_p99)};
  out.echo = {Median(e_rate), Median(e_p50), Median(e_p99)};
  out.ratio = Median(ratios);
  out.p50_ratio = Median(p50_ratios);  // 0 without latencies
  return out;
}

// An echo baseline: its process and its --slots (0: none given).
struct Echo {
  int slots;
  std::unique_ptr<orient::bench::ServerProcess> process;
};

// One row of the table: `rounds` rounds of orientd against the echoes in use (all of them for
// streams, the first for the rest), orientd first in odd rounds and last in even ones.
// Returns the summary against each round's faster echo; *wins[j] counts the rounds echo j
// was the faster.
Summary MeasureRow(const Workload& w, const std::string& m, int b, int k, int rounds,
                   double seconds, const std::string& orient, const std::vector<Echo>& echoes,
                   std::vector<int>* wins, std::vector<double>* echo_medians) {
  const bool latency = m == "pingpong";
  const size_t used = m == "stream" ? echoes.size() : 1;
  std::vector<Result> a(rounds), e(rounds);
  std::vector<std::vector<double>> each(used);
  wins->assign(echoes.size(), 0);
  for (int r = 0; r < rounds; ++r) {
    if (latency) {
      std::tie(a[r], e[r]) = PingPong(w, orient, echoes[0].process->address(), b, seconds);
      ++(*wins)[0];
      each[0].push_back(e[r].samples_per_s);
    } else {
      std::vector<Result> er(used);
      if (r % 2 == 0) a[r] = Measure(w, m, orient, b, k, seconds);
      for (size_t j = 0; j < used; ++j) {
        const size_t at = r % 2 == 0 ? j : used - 1 - j;
        er[at] = Measure(w, m, echoes[at].process->address(), b, k, seconds);
      }
      if (r % 2 == 1) a[r] = Measure(w, m, orient, b, k, seconds);
      size_t best = 0;
      for (size_t j = 0; j < used; ++j) {
        each[j].push_back(er[j].samples_per_s);
        if (er[j].samples_per_s > er[best].samples_per_s) best = j;
      }
      e[r] = er[best];
      ++(*wins)[best];
    }
    if (absl::GetFlag(FLAGS_verbose)) {
      std::fprintf(stderr, "%s B=%d K=%d round %d: orientd %.0f/s p50 %.1f us, echo", m.c_str(), b,
                   k, r + 1, a[r].samples_per_s, a[r].p50_us);
      for (size_t j = 0; j < used; ++j) {
        std::fprintf(stderr, " (slots %d) %.0f/s", echoes[j].slots, each[j].back());
      }
      std::fprintf(stderr, " p50 %.1f us\n", e[r].p50_us);
    }
  }
  echo_medians->clear();
  for (size_t j = 0; j < used; ++j) echo_medians->push_back(Median(each[j]));
  return Summarize(a, e);
}

// The echo that was the faster in most rounds: "SLOTS (WINS/ROUNDS)".
std::string Faster(const std::vector<Echo>& echoes, const std::vector<int>& wins, int rounds) {
  size_t best = 0;
  for (size_t j = 0; j < wins.size(); ++j) best = wins[j] > wins[best] ? j : best;
  const std::string name = echoes[best].slots > 0 ? absl::StrCat(echoes[best].slots) : "as given";
  return absl::StrFormat("%s (%d/%d)", name, wins[best], rounds);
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
  const std::string record = absl::GetFlag(FLAGS_record);
  if (record != "quat" && record != "imu" && record != "derived") {
    std::fprintf(stderr, "orient_load: --record must be quat, imu or derived\n");
    return 2;
  }
  if (record == "derived" && absl::GetFlag(FLAGS_modes) != "stream") {
    std::fprintf(stderr,
                 "orient_load: --record=derived takes --modes=stream (a derived item "
                 "needs a stream)\n");
    return 2;
  }
  const Workload work = WorkloadNamed(record);
  std::vector<int> slots;
  for (const absl::string_view s :
       absl::StrSplit(absl::GetFlag(FLAGS_echo_slots), ',', absl::SkipEmpty())) {
    int n = 0;
    if (!absl::SimpleAtoi(s, &n) || n < 1 || n > 1024) {
      std::fprintf(stderr,
                   "orient_load: --echo_slots takes numbers in [1, 1024], comma-separated\n");
      return 2;
    }
    slots.push_back(n);
  }
  std::vector<int> batches = {1, 16, 256, 4096}, streams = {1, 8};
  if (absl::GetFlag(FLAGS_batch) > 0) batches = {absl::GetFlag(FLAGS_batch)};
  if (absl::GetFlag(FLAGS_streams) > 0) streams = {absl::GetFlag(FLAGS_streams)};
  const bool json = absl::GetFlag(FLAGS_json);
  const bool tune_malloc = absl::GetFlag(FLAGS_tune_malloc);
  if (tune_malloc) orient::server::TuneMallocForMessages();

  const std::string malloc_flag = tune_malloc ? "--tune_malloc=true" : "--tune_malloc=false";
  orient::bench::ServerProcess orient(absl::GetFlag(FLAGS_orientd), {malloc_flag});
  std::vector<Echo> echoes;
  bool started = !orient.address().empty();
  if (slots.empty()) slots = {0};  // 0: the binary's own flow control, no --slots
  for (int n : slots) {
    std::vector<std::string> flags = {malloc_flag};
    if (n > 0) flags.push_back(absl::StrCat("--slots=", n));
    echoes.push_back(
        {n, std::make_unique<orient::bench::ServerProcess>(absl::GetFlag(FLAGS_echo), flags)});
    started = started && !echoes.back().process->address().empty();
  }
  if (!started) {
    std::fprintf(stderr, "orient_load: could not start %s and %s\n",
                 absl::GetFlag(FLAGS_orientd).c_str(), absl::GetFlag(FLAGS_echo).c_str());
    return 1;
  }
  if (!json) {
    std::printf(
        "record %s (%d values a sample); echo: %s\n", record.c_str(), work.width,
        slots[0] > 0
            ? absl::StrCat("the faster of --slots=", absl::GetFlag(FLAGS_echo_slots), " each round")
                  .c_str()
            : "--echo as given");
    std::printf("%-9s %6s %7s %16s %16s %7s %18s %18s %9s %12s\n", "mode", "batch", "streams",
                "orient samples/s", "echo samples/s", "ratio", "orient p50/p99 us",
                "echo p50/p99 us", "p50 ratio", "faster echo");
  }
  int failures = 0;
  for (const absl::string_view mode : absl::StrSplit(absl::GetFlag(FLAGS_modes), ',')) {
    const std::string m(mode);
    for (int b : batches) {
      for (int k : (m == "pingpong" ? std::vector<int>{1} : streams)) {
        std::vector<int> wins;
        std::vector<double> echo_medians;
        const Summary sum = MeasureRow(work, m, b, k, rounds, seconds, orient.address(), echoes,
                                       &wins, &echo_medians);
        if (sum.failed) ++failures;
        const std::string faster = Faster(echoes, wins, rounds);
        if (json) {
          std::string each;
          for (size_t j = 0; j < echo_medians.size(); ++j) {
            absl::StrAppend(&each, j > 0 ? ", " : "", "\"", echoes[j].slots,
                            "\": ", absl::StrFormat("%.0f", echo_medians[j]));
          }
          std::printf(
              "{\"mode\": \"%s\", \"record\": \"%s\", \"batch\": %d, \"streams\": %d, "
              "\"orient_samples_per_s\": %.0f, \"echo_samples_per_s\": %.0f, \"ratio\": %.3f, "
              "\"orient_p50_us\": %.1f, \"orient_p99_us\": %.1f, \"echo_p50_us\": %.1f, "
              "\"echo_p99_us\": %.1f, \"p50_ratio\": %.3f, \"faster_echo\": \"%s\", "
              "\"echo_samples_per_s_by_slots\": {%s}}\n",
              m.c_str(), record.c_str(), b, k, sum.orient.samples_per_s, sum.echo.samples_per_s,
              sum.ratio, sum.orient.p50_us, sum.orient.p99_us, sum.echo.p50_us, sum.echo.p99_us,
              sum.p50_ratio, faster.c_str(), each.c_str());
        } else {
          std::printf("%-9s %6d %7d %16.0f %16.0f %7.3f %8.1f/%-9.1f %8.1f/%-9.1f %9.3f %12s\n",
                      m.c_str(), b, k, sum.orient.samples_per_s, sum.echo.samples_per_s, sum.ratio,
                      sum.orient.p50_us, sum.orient.p99_us, sum.echo.p50_us, sum.echo.p99_us,
                      sum.p50_ratio, faster.c_str());
        }
        std::fflush(stdout);
      }
    }
  }
  if (failures > 0)
    std::fprintf(stderr, "orient_load: %d measurements got nothing back\n", failures);
  return failures > 0 ? 1 : 0;
}

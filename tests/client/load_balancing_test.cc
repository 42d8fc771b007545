// Client-side load balancing (ClientOptions::lb, `orient --lb`) against three real orientd on
// loopback ports: round_robin spreads calls and streams over all three, as each server's own
// /metrics counters show (scraped over HTTP); one server stopped mid-run (SIGTERM) loses no
// call and no sample; pick_first keeps to one; bad policies are refused.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/client/orient_client.h"
#include "tests/client/subprocess.h"
#include "tests/testing/matchers.h"

namespace orient::client_testing {
namespace {

using ::orient::testing::IsOk;
using ::orient::testing::StatusIs;
using ::testing::HasSubstr;

constexpr int kServers = 3;
constexpr int kSamplesPerCall = 40;
constexpr unsigned kSeed = 20261213;

// GET /metrics from "127.0.0.1:PORT" over a plain loopback socket: {"name{labels}": value}.
absl::StatusOr<std::map<std::string, double>> Scrape(const std::string& address) {
  std::vector<std::string> hp = absl::StrSplit(address, ':');
  int port = 0;
  if (hp.size() != 2 || !absl::SimpleAtoi(hp[1], &port)) {
    return absl::InvalidArgumentError(absl::StrCat("not HOST:PORT: ", address));
  }
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return absl::InternalError("socket");
  timeval tv = {10, 0};  // bounded: a stuck server fails the test instead of hanging it
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  sockaddr_in sa = {};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, hp[0].c_str(), &sa.sin_addr);
  if (connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof(sa)) != 0) {
    close(fd);
    return absl::UnavailableError(absl::StrCat("cannot connect to ", address));
  }
  const std::string request = absl::StrCat("GET /metrics HTTP/1.0\r\nHost: ", address, "\r\n\r\n");
  if (write(fd, request.data(), request.size()) != static_cast<ssize_t>(request.size())) {
    close(fd);
    return absl::UnavailableError("write failed");
  }
  std::string response;
  char buffer[4096];
  ssize_t n;
  while ((n = read(fd, buffer, sizeof(buffer))) > 0) response.append(buffer, n);
  close(fd);
  const size_t body = response.find("\r\n\r\n");
  if (!absl::StartsWith(response, "HTTP/1.") || body == std::string::npos ||
      !absl::StrContains(response.substr(0, body), " 200 ")) {
    return absl::UnavailableError(absl::StrCat("bad HTTP answer: ", response.substr(0, 200)));
  }
  std::map<std::string, double> samples;
  for (absl::string_view line : absl::StrSplit(response.substr(body + 4), '\n')) {
    if (line.empty() || line[0] == '#') continue;
    const size_t space = line.rfind(' ');
    double v;
    if (space == absl::string_view::npos || !absl::SimpleAtod(line.substr(space + 1), &v)) {
      continue;
    }
    samples[std::string(line.substr(0, space))] = v;
  }
  return samples;
}

double Served(const std::map<std::string, double>& m, const std::string& method) {
  auto it = m.find(absl::StrCat("orient_samples_total{method=\"", method, "\"}"));
  return it == m.end() ? -1 : it->second;
}

std::vector<double> RandomQuaternions(int n, std::mt19937_64* rng) {
  std::normal_distribution<double> normal;
  std::vector<double> q(4 * n);
  for (int i = 0; i < n; ++i) {
    double norm = 0;
    for (int j = 0; j < 4; ++j) norm += std::pow(q[4 * i + j] = normal(*rng), 2);
    for (int j = 0; j < 4; ++j) q[4 * i + j] /= std::sqrt(norm);
  }
  return q;
}

// quat (w x y z) to quat:xyzw as the server writes it (w >= 0): exact, a sign and a shuffle.
std::vector<double> ToXyzw(const std::vector<double>& q) {
  std::vector<double> out(q.size());
  for (size_t i = 0; i < q.size(); i += 4) {
    const double s = q[i] < 0 ? -1 : 1;
    out[i] = s * q[i + 1];
    out[i + 1] = s * q[i + 2];
    out[i + 2] = s * q[i + 3];
    out[i + 3] = s * q[i];
  }
  return out;
}

class LoadBalancingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::vector<std::string> addresses;
    for (int i = 0; i < kServers; ++i) {
      // --shutdown_delay: on SIGTERM, NOT_SERVING for 3 s before calls are refused, so that
      // round_robin (which watches health) has moved away, even on a slow machine.
      absl::StatusOr<std::unique_ptr<Orientd>> s = Orientd::Start(
          {"--metrics_listen=127.0.0.1:0", "--shutdown_delay=3s", "--shutdown_grace=5s"});
      ASSERT_TRUE(s.ok()) << s.status();
      ASSERT_FALSE((*s)->metrics_address().empty());
      addresses.push_back((*s)->address());
      servers_.push_back(*std::move(s));
    }
    target_ = absl::StrCat("ipv4:", absl::StrJoin(addresses, ","));
  }

  // All three wait out their --shutdown_delay together, not one after another.
  void TearDown() override {
    for (const auto& server : servers_) server->Terminate();
  }

  std::unique_ptr<client::OrientClient> Client(const std::string& lb) {
    client::ClientOptions options;
    options.timeout = absl::Seconds(30);
    options.stream_timeout = absl::Seconds(60);
    options.lb = lb;
    absl::StatusOr<client::OrientClient> c = client::OrientClient::Create(target_, options);
    EXPECT_TRUE(c.ok()) << c.status();
    return c.ok() ? std::make_unique<client::OrientClient>(*std::move(c)) : nullptr;
  }

  // Converts kSamplesPerCall random samples in one call and checks every value.
  void CheckedConvert(const client::OrientClient& client, std::mt19937_64* rng) {
    const std::vector<double> q = RandomQuaternions(kSamplesPerCall, rng);
    absl::StatusOr<v1::ConvertResponse> r = client.Convert("quat", "quat:xyzw", q);
    ASSERT_THAT(r.status(), IsOk());
    const std::vector<double> want = ToXyzw(q);
    ASSERT_EQ(r->result().values_size(), static_cast<int>(want.size()));
    for (size_t i = 0; i < want.size(); ++i) {
      ASSERT_NEAR(r->result().values(static_cast<int>(i)), want[i], 1e-12) << "value " << i;
    }
  }

  // Each server's samples by method ("Convert", "ConvertStream"); 0 for none yet.
  std::vector<double> ServedByEach(const std::string& method) {
    std::vector<double> out;
    for (const auto& server : servers_) {
      absl::StatusOr<std::map<std::string, double>> m = Scrape(server->metrics_address());
      EXPECT_TRUE(m.ok()) << m.status();
      out.push_back(m.ok() ? std::max(Served(*m, method), 0.0) : -1);
    }
    return out;
  }

  // round_robin spreads calls over READY connections only, and one is READY once its
  // server's health watch has said SERVING: calls until every server has answered one
  // (at most 10 s), so that what follows sees all three.
  void WarmUpEveryServer(const client::OrientClient& client, std::mt19937_64* rng) {
    const absl::Time deadline = absl::Now() + absl::Seconds(10);
    for (;;) {
      CheckedConvert(client, rng);
      const std::vector<double> served = ServedByEach("Convert");
      if (*std::min_element(served.begin(), served.end()) > 0) return;
      ASSERT_LT(absl::Now(), deadline) << "a server never became READY";
    }
  }

  std::vector<std::unique_ptr<Orientd>> servers_;
  std::string target_;
};

TEST_F(LoadBalancingTest, RoundRobinSpreadsCallsAndStreamsOverEveryServer) {
  std::unique_ptr<client::OrientClient> client = Client("round_robin");
  ASSERT_NE(client, nullptr);
  std::mt19937_64 rng(kSeed);
  WarmUpEveryServer(*client, &rng);
  const std::vector<double> warm = ServedByEach("Convert");
  constexpr int kCalls = 30;
  for (int i = 0; i < kCalls; ++i) CheckedConvert(*client, &rng);
  // Streams: each one stays on one server; six of them go round the three.
  constexpr int kStreams = 6;
  constexpr int kBatches = 3;
  for (int s = 0; s < kStreams; ++s) {
    std::unique_ptr<client::ConvertStream> stream = client->OpenStream();
    std::vector<std::vector<double>> sent;
    for (int b = 0; b < kBatches; ++b) {
      sent.push_back(RandomQuaternions(kSamplesPerCall, &rng));
      v1::ConvertStreamRequest request;
      if (b == 0) {
        request.mutable_from()->set_text("quat");
        request.mutable_to()->set_text("quat:xyzw");
      }
      request.mutable_batch()->mutable_values()->Assign(sent.back().begin(), sent.back().end());
      ASSERT_THAT(stream->Send(std::move(request)).status(), IsOk());
    }
    stream->CloseSend();
    v1::ConvertStreamResponse response;
    for (int b = 0; b < kBatches; ++b) {
      absl::StatusOr<bool> got = stream->Read(&response);
      ASSERT_THAT(got.status(), IsOk());
      ASSERT_TRUE(*got) << "stream " << s << " ended at batch " << b;
      const std::vector<double> want = ToXyzw(sent[b]);
      ASSERT_EQ(response.result().values_size(), static_cast<int>(want.size()));
      for (size_t i = 0; i < want.size(); ++i) {
        ASSERT_NEAR(response.result().values(static_cast<int>(i)), want[i], 1e-12);
      }
    }
    absl::StatusOr<bool> end = stream->Read(&response);
    ASSERT_THAT(end.status(), IsOk());  // ended OK, every request answered (the client checks)
    EXPECT_FALSE(*end);
  }

  double convert_total = 0;
  double stream_total = 0;
  for (int i = 0; i < kServers; ++i) {
    absl::StatusOr<std::map<std::string, double>> m = Scrape(servers_[i]->metrics_address());
    ASSERT_TRUE(m.ok()) << m.status();
    const double converted = Served(*m, "Convert") - warm[i];
    EXPECT_GT(converted, 0) << "server " << i << " served no Convert call";
    EXPECT_GT(Served(*m, "ConvertStream"), 0) << "server " << i << " served no stream";
    convert_total += converted;
    stream_total += Served(*m, "ConvertStream");
  }
  // Between them, the servers counted every sample sent, once.
  EXPECT_EQ(convert_total, kCalls * kSamplesPerCall);
  EXPECT_EQ(stream_total, kStreams * kBatches * kSamplesPerCall);
}

// One call of kSamplesPerCall random samples, every value checked; "" if all is well.
std::string ConvertAndCheck(const client::OrientClient& client, std::mt19937_64* rng) {
  const std::vector<double> q = RandomQuaternions(kSamplesPerCall, rng);
  absl::StatusOr<v1::ConvertResponse> r = client.Convert("quat", "quat:xyzw", q);
  if (!r.ok()) return r.status().ToString();
  const std::vector<double> want = ToXyzw(q);
  if (r->result().values_size() != static_cast<int>(want.size())) {
    return absl::StrCat(r->result().values_size(), " values for ", want.size());
  }
  for (size_t i = 0; i < want.size(); ++i) {
    if (std::abs(r->result().values(static_cast<int>(i)) - want[i]) > 1e-12) {
      return absl::StrCat("value ", i, " differs");
    }
  }
  return "";
}

TEST_F(LoadBalancingTest, StoppingOneServerMidRunLosesNoCall) {
  std::unique_ptr<client::OrientClient> client = Client("round_robin");
  ASSERT_NE(client, nullptr);
  std::atomic<int> calls{0};
  std::atomic<bool> stop{false};
  std::string failure;  // written by the worker, read after join
  std::thread worker([&] {
    std::mt19937_64 rng(kSeed);
    while (!stop.load()) {
      std::string error = ConvertAndCheck(*client, &rng);
      if (!error.empty()) {
        failure = absl::StrCat("call ", calls.load(), ": ", error);
        return;
      }
      ++calls;
    }
  });
  const absl::Time deadline = absl::Now() + absl::Seconds(60);
  while (calls.load() < 10 && absl::Now() < deadline) absl::SleepFor(absl::Milliseconds(5));
  // No ASSERT until the worker is joined (a running std::thread must not be destroyed).
  std::vector<double> before;
  for (int i = 1; i < kServers; ++i) {
    absl::StatusOr<std::map<std::string, double>> m = Scrape(servers_[i]->metrics_address());
    EXPECT_TRUE(m.ok()) << m.status();
    before.push_back(m.ok() ? Served(*m, "Convert") : -1);
  }
  EXPECT_EQ(servers_[0]->Stop(), 0);  // SIGTERM, exit 0, while the calls go on
  const int at_exit = calls.load();
  while (calls.load() < at_exit + 30 && absl::Now() < deadline && failure.empty()) {
    absl::SleepFor(absl::Milliseconds(5));
  }
  stop = true;
  worker.join();
  ASSERT_EQ(failure, "") << "a call failed while a server stopped";
  ASSERT_GE(calls.load(), at_exit + 30);
  // Both survivors served after the stop, between them at least every call made after it.
  double gained = 0;
  for (int i = 1; i < kServers; ++i) {
    absl::StatusOr<std::map<std::string, double>> m = Scrape(servers_[i]->metrics_address());
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_GT(Served(*m, "Convert"), before[i - 1]) << "server " << i;
    gained += Served(*m, "Convert") - before[i - 1];
  }
  EXPECT_GE(gained, 30.0 * kSamplesPerCall);
}

TEST_F(LoadBalancingTest, PickFirstKeepsEveryCallOnOneServer) {
  std::unique_ptr<client::OrientClient> client = Client("pick_first");
  ASSERT_NE(client, nullptr);
  std::mt19937_64 rng(kSeed);
  for (int i = 0; i < 9; ++i) CheckedConvert(*client, &rng);
  std::vector<double> served;
  for (const auto& server : servers_) {
    absl::StatusOr<std::map<std::string, double>> m = Scrape(server->metrics_address());
    ASSERT_TRUE(m.ok()) << m.status();
    served.push_back(Served(*m, "Convert"));
  }
  std::sort(served.begin(), served.end());
  EXPECT_EQ(served, (std::vector<double>{0, 0, 9 * kSamplesPerCall}));
}

TEST_F(LoadBalancingTest, CliRoundRobinConvertsOverTheAddressList) {
  ProcessResult r = RunProcess({kOrientCliPath, "convert", "--server=" + target_,
                                "--lb=round_robin", "--from=quat@ned", "--to=ypr:deg@ros"},
                               "1,0,0,0\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "90,0,0\n");
  r = RunProcess({kOrientCliPath, "health", "--server=" + target_, "--lb=round_robin"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "SERVING\n");
}

TEST(LoadBalancingOptions, UnknownPolicyIsRefusedClearly) {
  client::ClientOptions options;
  options.lb = "least_request";
  EXPECT_THAT(client::OrientClient::Create("127.0.0.1:1", options).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "'least_request' is not one of pick_first, round_robin"));
  absl::StatusOr<std::string> config = client::LbServiceConfig("round_robin");
  ASSERT_THAT(config.status(), IsOk());
  EXPECT_THAT(*config, HasSubstr(R"({"loadBalancingConfig":[{"round_robin":{}}],)"));
  EXPECT_THAT(*config,
              HasSubstr(R"("healthCheckConfig":{"serviceName":"orient.v1.OrientService"})"));

  ProcessResult r = RunProcess({kOrientCliPath, "health", "--server=127.0.0.1:1", "--lb=rr"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--lb: load-balancing policy 'rr' is not one of pick_first, "
                               "round_robin"));
}

}  // namespace
}  // namespace orient::client_testing

// The bad-input and fault matrix (docs/reliability.md has the table): each row runs
// against a real orientd on a free loopback port and checks three things: the status and
// message the row must get, that the server still serves a good call afterwards, and that
// nothing is lost (the good samples around a bad one, the requests answered before a stream
// ends). The rows of docs/conventions.md §4 come first, then the faults.
#include <fcntl.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/support/byte_buffer.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/notification.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/client/convert_stream.h"
#include "orient/client/orient_client.h"
#include "orient/v1/orient_service.grpc.pb.h"
#include "tests/server/corrupting_proxy.h"
#include "tests/server/orientd_process.h"
#include "tests/server/test_util.h"

namespace orient::server_testing {
namespace {

using ::testing::AnyOf;
using ::testing::HasSubstr;
using Stream = grpc::ClientReaderWriter<v1::ConvertStreamRequest, v1::ConvertStreamResponse>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr char kChildAddressEnv[] = "ORIENT_FAULT_MATRIX_CHILD_ADDRESS";

v1::ConvertRequest Request(const std::string& from, const std::string& to,
                           const std::vector<double>& values) {
  v1::ConvertRequest r;
  *r.mutable_from() = TextSpec(from);
  *r.mutable_to() = TextSpec(to);
  r.mutable_batch()->mutable_values()->Add(values.begin(), values.end());
  return r;
}

v1::ConvertStreamRequest StreamRequest(uint64_t sequence, const std::vector<double>& values,
                                       const std::string& from = "", const std::string& to = "") {
  v1::ConvertStreamRequest r;
  r.set_sequence(sequence);
  if (!from.empty()) *r.mutable_from() = TextSpec(from);
  if (!to.empty()) *r.mutable_to() = TextSpec(to);
  r.mutable_batch()->mutable_values()->Add(values.begin(), values.end());
  return r;
}

// Samples a, bad, b: two good quaternions around `bad` (4 values).
std::vector<double> AroundBad(const std::vector<double>& bad) {
  std::vector<double> v = {1, 0, 0, 0};
  v.insert(v.end(), bad.begin(), bad.end());
  v.insert(v.end(), {0.5, 0.5, 0.5, 0.5});
  return v;
}

class FaultMatrix : public ::testing::Test {
 protected:
  void Start(const std::vector<std::string>& flags = {}) {
    absl::StatusOr<std::unique_ptr<OrientdProcess>> server = OrientdProcess::Start(flags);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    channel_ = server_->NewChannel();
    stub_ = v1::OrientService::NewStub(channel_);
  }

  void SetUp() override { Start(); }

  grpc::Status Convert(const v1::ConvertRequest& request, v1::ConvertResponse* response,
                       absl::Duration timeout = kRpcTimeout) {
    grpc::ClientContext context;
    SetDeadline(&context, timeout);
    return stub_->Convert(&context, request, response);
  }

  // The server still serves: health SERVING, and a good conversion on a new connection.
  void ExpectServing() {
    auto channel = server_->NewChannel();
    absl::StatusOr<int> health = CheckHealth(channel.get(), "");
    ASSERT_TRUE(health.ok()) << health.status();
    EXPECT_EQ(*health, 1);
    auto stub = v1::OrientService::NewStub(channel);
    grpc::ClientContext context;
    SetDeadline(&context);
    v1::ConvertResponse response;
    grpc::Status status =
        stub->Convert(&context, Request("quat@ned", "ypr:deg@ros", {1, 0, 0, 0}), &response);
    ASSERT_TRUE(status.ok()) << status.error_message();
    ASSERT_EQ(response.result().values_size(), 3);
    EXPECT_NEAR(response.result().values(0), 90, 1e-9);
  }

  // Checks `result` of AroundBad: sample 1 rejected with `code`, samples 0 and 2 converted.
  void ExpectOnlyMiddleRejected(const v1::BatchResult& result, v1::SampleErrorCode code,
                                const std::string& message_part) {
    ASSERT_EQ(result.sample_count(), 3u);
    ASSERT_EQ(result.errors_size(), 1);
    EXPECT_EQ(result.errors(0).index(), 1u);
    EXPECT_EQ(result.errors(0).code(), code);
    EXPECT_THAT(result.errors(0).message(), HasSubstr(message_part));
    ASSERT_EQ(result.values_size(), 9);
    EXPECT_NEAR(result.values(0), 0, 1e-9);  // identity → ypr:deg 0 0 0
    EXPECT_NEAR(result.values(2), 0, 1e-9);
    EXPECT_TRUE(std::isfinite(result.values(6)));
    EXPECT_TRUE(std::isnan(result.values(3)));
  }

  void ExpectBadSampleRow(const std::string& from, const std::vector<double>& bad,
                          v1::SampleErrorCode code, const std::string& message_part) {
    // Unary.
    v1::ConvertResponse response;
    std::vector<double> values = AroundBad(bad);
    if (from != "quat") {
      // The same shape for other representations: identity, bad, a 90° yaw.
      values.clear();
      const std::vector<double> id = from.rfind("matrix", 0) == 0
                                         ? std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1}
                                         : std::vector<double>{0, 0, 1, 0};
      const std::vector<double> yaw = from.rfind("matrix", 0) == 0
                                          ? std::vector<double>{0, -1, 0, 1, 0, 0, 0, 0, 1}
                                          : std::vector<double>{0, 0, 1, M_PI / 2};
      values = id;
      values.insert(values.end(), bad.begin(), bad.end());
      values.insert(values.end(), yaw.begin(), yaw.end());
    }
    grpc::Status status = Convert(Request(from, "ypr:deg", values), &response);
    ASSERT_TRUE(status.ok()) << status.error_message();
    ExpectOnlyMiddleRejected(response.result(), code, message_part);
    // Stream: the same batch between two good ones; the stream stays open.
    StreamRun run = RunStream(stub_.get(), {StreamRequest(1, {1, 0, 0, 0}, "quat", "ypr:deg"),
                                            StreamRequest(2, values, from, "ypr:deg"),
                                            StreamRequest(3, {1, 0, 0, 0}, "quat", "")});
    ASSERT_TRUE(run.status.ok()) << run.status.error_message();
    ASSERT_EQ(run.responses.size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(run.responses[i].sequence(), i + 1u);
    ExpectOnlyMiddleRejected(run.responses[1].result(), code, message_part);
    EXPECT_EQ(run.responses[2].result().errors_size(), 0);
    ExpectServing();
  }

  std::unique_ptr<OrientdProcess> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::OrientService::Stub> stub_;
};

// ---- docs/conventions.md §4 ----

TEST_F(FaultMatrix, NaNValueRejectsThatSampleAlone) {
  ExpectBadSampleRow("quat", {kNaN, 0, 0, 1}, v1::SAMPLE_ERROR_CODE_NON_FINITE, "");
}

TEST_F(FaultMatrix, InfiniteValueRejectsThatSampleAlone) {
  ExpectBadSampleRow("quat", {1, -kInf, 0, 0}, v1::SAMPLE_ERROR_CODE_NON_FINITE, "");
}

TEST_F(FaultMatrix, TinyQuaternionRejectsThatSampleAlone) {
  ExpectBadSampleRow("quat", {1e-10, 0, 0, 0}, v1::SAMPLE_ERROR_CODE_QUATERNION_NORM_TOO_SMALL, "");
}

TEST_F(FaultMatrix, NonOrthonormalMatrixRejectsThatSampleAlone) {
  ExpectBadSampleRow("matrix", {1, 0.1, 0, 0, 1, 0, 0, 0, 1},
                     v1::SAMPLE_ERROR_CODE_MATRIX_NOT_ORTHONORMAL, "");
}

TEST_F(FaultMatrix, ReflectionMatrixRejectsThatSampleAlone) {
  ExpectBadSampleRow("matrix", {1, 0, 0, 0, 1, 0, 0, 0, -1},
                     v1::SAMPLE_ERROR_CODE_MATRIX_REFLECTION, "");
}

TEST_F(FaultMatrix, OrthonormalizeAcceptsANearRotation) {
  v1::ConvertResponse response;
  grpc::Status status = Convert(
      Request("matrix:orthonormalize", "quat", {1, 0.01, 0, -0.01, 1, 0, 0, 0, 1}), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.result().errors_size(), 0);
  ExpectServing();
}

TEST_F(FaultMatrix, ZeroAxisWithAngleRejectsThatSampleAlone) {
  ExpectBadSampleRow("axisangle", {0, 0, 0, 1}, v1::SAMPLE_ERROR_CODE_ZERO_AXIS, "");
}

TEST_F(FaultMatrix, WrongValueCountNamesExpectedAndGiven) {
  v1::ConvertResponse response;
  grpc::Status status = Convert(Request("quat", "ypr", {1, 0, 0, 0, 1}), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("5 values are not a whole number of samples of 4"));
  // In a stream: the requests before it are answered, then the stream ends.
  StreamRun run =
      RunStream(stub_.get(), {StreamRequest(1, {1, 0, 0, 0}, "quat", "ypr"),
                              StreamRequest(2, {1, 0, 0}), StreamRequest(3, {1, 0, 0, 0})});
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("request sequence 2"));
  EXPECT_THAT(run.status.error_message(), HasSubstr("3 values"));
  ASSERT_EQ(run.responses.size(), 1u);
  EXPECT_EQ(run.responses[0].sequence(), 1u);
  ExpectServing();
}

TEST_F(FaultMatrix, UnknownWordsInASpecAreNamed) {
  const std::vector<std::pair<std::string, std::string>> rows = {{"euler:ZYQ", "ZYQ"},
                                                                 {"quat:sideways", "sideways"},
                                                                 {"ypr:grad", "grad"},
                                                                 {"quat@ABC/FLU", "ABC"},
                                                                 {"quat@mars", "mars"}};
  for (const auto& [spec, word] : rows) {
    v1::ConvertResponse response;
    grpc::Status status = Convert(Request(spec, "quat", {1, 0, 0, 0}), &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << spec;
    EXPECT_THAT(status.error_message(), HasSubstr(word)) << spec;
  }
  ExpectServing();
}

// ---- Beyond §4 ----

TEST_F(FaultMatrix, UnknownEnumValueOnTheWireIsInvalidArgument) {
  v1::ConvertRequest request = Request("quat", "quat", {1, 0, 0, 0});
  request.mutable_from()->mutable_structured()->set_representation(
      static_cast<v1::Representation>(99));
  v1::ConvertResponse response;
  grpc::Status status = Convert(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("99 is not a known value"));
  request = Request("quat", "quat", {1, 0, 0, 0});
  v1::StructuredSpec* to = request.mutable_to()->mutable_structured();
  to->set_representation(v1::REPRESENTATION_YPR);
  to->set_unit(static_cast<v1::AngleUnit>(7));
  status = Convert(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("7 is not a known value"));
  ExpectServing();
}

TEST_F(FaultMatrix, MissingSpecIsInvalidArgument) {
  v1::ConvertRequest request = Request("quat", "quat", {1, 0, 0, 0});
  request.clear_to();
  v1::ConvertResponse response;
  grpc::Status status = Convert(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("to: no spec"));
  StreamRun run = RunStream(stub_.get(), {StreamRequest(1, {1, 0, 0, 0}, "quat", "")});
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("must set both from and to"));
  EXPECT_TRUE(run.responses.empty());
  ExpectServing();
}

TEST_F(FaultMatrix, EmptyBatchIsAnsweredWithNoSamples) {
  v1::ConvertResponse response;
  grpc::Status status = Convert(Request("quat", "ypr", {}), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.result().sample_count(), 0u);
  EXPECT_EQ(response.result().values_size(), 0);
  StreamRun run = RunStream(stub_.get(), {StreamRequest(1, {}, "quat", "ypr"),
                                          StreamRequest(2, {1, 0, 0, 0}), StreamRequest(3, {})});
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), 3u);
  EXPECT_EQ(run.responses[0].result().sample_count(), 0u);
  EXPECT_EQ(run.responses[1].result().sample_count(), 1u);
  EXPECT_EQ(run.responses[2].result().sample_count(), 0u);
  ExpectServing();
}

TEST_F(FaultMatrix, BatchOverMaxBatchIsRefusedByName) {
  const std::vector<double> q = RandomQuaternions(65537, 1);
  v1::ConvertResponse response;
  grpc::Status status = Convert(Request("quat", "ypr", q), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(),
              HasSubstr("65537 samples exceed this server's limit of 65536"));
  // The largest allowed batch is answered whole.
  const std::vector<double> full(q.begin(), q.end() - 4);
  status = Convert(Request("quat", "ypr", full), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.result().sample_count(), 65536u);
  ExpectServing();
}

TEST_F(FaultMatrix, MessageOverMaxMessageBytesIsResourceExhausted) {
  // 17 MiB of values: past the default 16 MiB limit, refused by gRPC before our code.
  const std::vector<double> q = RandomQuaternions((17 << 20) / 32, 2);
  v1::ConvertResponse response;
  grpc::Status status = Convert(Request("quat", "ypr", q), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(), HasSubstr("larger than max"));
  ExpectServing();
}

TEST_F(FaultMatrix, InvalidSpecChangeMidStreamEndsItAfterAnsweringTheEarlierRequests) {
  const std::vector<double> q = RandomQuaternions(50, 3);
  const Reference ref = ConvertInProcess("quat", "ypr:deg", q);
  StreamRun run =
      RunStream(stub_.get(), {StreamRequest(1, q, "quat", "ypr:deg"), StreamRequest(2, q),
                              StreamRequest(3, q, "", "euler:ZYQ"), StreamRequest(4, q)});
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("request sequence 3"));
  EXPECT_THAT(run.status.error_message(), HasSubstr("ZYQ"));
  ASSERT_EQ(run.responses.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(run.responses[i].sequence(), i + 1u);
    EXPECT_TRUE(MatchesReference(run.responses[i].result(), ref, 3, true, "before the change"));
  }
  ExpectServing();
}

grpc::ByteBuffer Bytes(const std::string& s) {
  grpc::Slice slice(s);
  return grpc::ByteBuffer(&slice, 1);
}

TEST_F(FaultMatrix, GarbageBytesInsteadOfAProtobufUnary) {
  grpc::GenericStub stub(channel_);
  const std::string garbage = "\x07\xff\xff\xff\xff garbage, not a ConvertRequest";
  grpc::ClientContext context;
  SetDeadline(&context);
  grpc::ByteBuffer request = Bytes(garbage);
  grpc::ByteBuffer response;
  grpc::Status status;
  absl::Notification done;
  stub.UnaryCall(&context, "/orient.v1.OrientService/Convert", grpc::StubOptions(), &request,
                 &response, [&](grpc::Status s) {
                   status = std::move(s);
                   done.Notify();
                 });
  done.WaitForNotification();
  std::fprintf(stderr, "garbage unary: %d %s\n", static_cast<int>(status.error_code()),
               status.error_message().c_str());
  // gRPC 1.51's callback server answers a request it cannot parse with UNIMPLEMENTED and no
  // message, before our handler runs: a misleading code, but an error, and the server is fine.
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNIMPLEMENTED) << status.error_message();
  ExpectServing();
}

// gRPC 1.51's callback server cannot tell a request that fails to parse from the client
// half-closing: the stream ends OK with fewer responses than requests. The server answers
// every request it did parse; the client library's sequence check turns the rest into
// DATA_LOSS (the next row, through a proxy, shows it with our own client).
TEST_F(FaultMatrix, GarbageBytesMidStreamEndItAfterTheGoodRequestsAreAnswered) {
  grpc::GenericStub stub(channel_);
  grpc::ClientContext context;
  SetDeadline(&context);
  grpc::CompletionQueue cq;
  auto call = stub.PrepareCall(&context, "/orient.v1.OrientService/ConvertStream", &cq);
  ASSERT_NE(call, nullptr);
  void* tag;
  bool ok;
  auto step = [&](intptr_t t) {
    return cq.Next(&tag, &ok) && reinterpret_cast<intptr_t>(tag) == t && ok;
  };
  call->StartCall(reinterpret_cast<void*>(1));
  ASSERT_TRUE(step(1));
  std::string good;
  ASSERT_TRUE(StreamRequest(1, {1, 0, 0, 0}, "quat", "ypr").SerializeToString(&good));
  call->Write(Bytes(good), reinterpret_cast<void*>(2));
  ASSERT_TRUE(step(2));
  grpc::ByteBuffer first;
  call->Read(&first, reinterpret_cast<void*>(3));
  ASSERT_TRUE(step(3));
  call->Write(Bytes("\x07\xff\xff garbage"), reinterpret_cast<void*>(4));
  step(4);
  grpc::ByteBuffer more;
  call->Read(&more, reinterpret_cast<void*>(5));
  const bool got_more = step(5);
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(6));
  cq.Next(&tag, &ok);
  cq.Shutdown();
  while (cq.Next(&tag, &ok)) {
  }
  EXPECT_FALSE(got_more);
  // The server read the garbage as the end of the requests: OK, one response for two
  // requests. Only a client that counts its answers notices (the next row).
  EXPECT_TRUE(status.ok()) << status.error_code() << " " << status.error_message();
  v1::ConvertStreamResponse answered;
  std::vector<grpc::Slice> slices;
  ASSERT_TRUE(first.Dump(&slices).ok());
  std::string bytes;
  for (const grpc::Slice& s : slices)
    bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  ASSERT_TRUE(answered.ParseFromString(bytes));
  EXPECT_EQ(answered.sequence(), 1u);
  std::fprintf(stderr, "garbage mid-stream: %d %s\n", static_cast<int>(status.error_code()),
               status.error_message().c_str());
  ExpectServing();
}

TEST_F(FaultMatrix, CorruptedRequestInTransitIsDataLossInOurClient) {
  CorruptingProxy proxy(server_->address(), "CORRUPT-ME");
  ASSERT_TRUE(proxy.Start().ok());
  client::OrientClient client = client::OrientClient::FromChannel(
      grpc::CreateChannel(proxy.address(), grpc::InsecureChannelCredentials()));
  std::unique_ptr<client::ConvertStream> stream = client.OpenStream();
  v1::ConvertStreamRequest first = StreamRequest(0, {1, 0, 0, 0}, "quat", "ypr");
  ASSERT_TRUE(stream->Send(first).ok());
  v1::ConvertStreamResponse response;
  absl::StatusOr<bool> got = stream->Read(&response);
  ASSERT_TRUE(got.ok()) << got.status();
  // Request 2 is corrupted on the way (its source_id bytes make it unparseable).
  v1::ConvertStreamRequest bad = StreamRequest(0, {1, 0, 0, 0});
  bad.set_source_id("CORRUPT-ME");
  ASSERT_TRUE(stream->Send(bad).ok());
  stream->Send(StreamRequest(0, {1, 0, 0, 0})).IgnoreError();
  stream->CloseSend();
  for (;;) {
    got = stream->Read(&response);
    if (!got.ok() || !*got) break;
  }
  ASSERT_FALSE(got.ok()) << "the stream ended OK although request 2 was never answered";
  EXPECT_EQ(got.status().code(), absl::StatusCode::kDataLoss) << got.status();
  std::fprintf(stderr, "corrupted in transit: %s\n", got.status().ToString().c_str());
  EXPECT_THAT(std::string(got.status().message()), HasSubstr("2"));
  EXPECT_GE(proxy.corrupted(), 1);
  ExpectServing();
}

TEST_F(FaultMatrix, ClientCancellingMidStreamFreesItsStream) {
  Start({"--max_streams=1"});
  const std::vector<double> q = RandomQuaternions(100, 4);
  for (int round = 0; round < 3; ++round) {
    // The slot (--max_streams=1) comes back once the server is done with the cancelled call,
    // a moment after the client saw it end: a refusal is retried for up to 10 s.
    std::unique_ptr<grpc::ClientContext> context;
    std::unique_ptr<Stream> stream;
    v1::ConvertStreamResponse response;
    const absl::Time deadline = absl::Now() + absl::Seconds(10);
    for (;;) {
      stream.reset();
      context = std::make_unique<grpc::ClientContext>();
      SetDeadline(context.get());
      stream = stub_->ConvertStream(context.get());
      if (stream->Write(StreamRequest(1, q, "quat", "ypr")) && stream->Read(&response)) break;
      const grpc::Status refused = stream->Finish();
      ASSERT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED)
          << "round " << round << ": " << refused.error_message();
      ASSERT_LT(absl::Now(), deadline) << "round " << round << ": the slot never came back";
      absl::SleepFor(absl::Milliseconds(50));
    }
    for (int i = 2; i < 6; ++i) stream->Write(StreamRequest(i, q));
    context->TryCancel();
    while (stream->Read(&response)) {
    }
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::CANCELLED);
  }
  ExpectServing();
}

// Runs this binary again as a client that opens a stream, says "ready" and waits to be killed.
pid_t SpawnVanishingClient(const std::string& address, int* stdout_fd) {
  const std::string exe = "/proc/self/exe";
  std::string filter = "--gtest_filter=FaultMatrixChild.HoldsAStreamUntilKilled";
  std::string env = absl::StrCat(kChildAddressEnv, "=", address);
  std::vector<char*> argv = {const_cast<char*>(exe.c_str()), filter.data(), nullptr};
  std::vector<char*> envp = {env.data(), nullptr};
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    dup2(fds[1], STDOUT_FILENO);
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  close(fds[1]);
  *stdout_fd = fds[0];
  return pid;
}

bool WaitForLine(int fd, const std::string& want, absl::Duration timeout) {
  const absl::Time deadline = absl::Now() + timeout;
  std::string line;
  while (absl::Now() < deadline) {
    pollfd p = {fd, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    char c;
    if (read(fd, &c, 1) != 1) return false;
    if (c != '\n') {
      line.push_back(c);
    } else if (line == want) {
      return true;
    } else {
      line.clear();
    }
  }
  return false;
}

// A new stream is admitted and answered (false if refused, e.g. by --max_streams).
grpc::Status TryOneStream(v1::OrientService::Stub* stub) {
  StreamRun run =
      RunStream(stub, {StreamRequest(1, {1, 0, 0, 0}, "quat", "ypr")}, absl::Seconds(10));
  if (run.status.ok() && run.responses.size() != 1) {
    return grpc::Status(grpc::StatusCode::DATA_LOSS, "no response");
  }
  return run.status;
}

// TryOneStream until a stream is admitted, for at most 10 s: a slot comes back when the
// server is done with the call that held it, a moment after that call's client saw it end.
grpc::Status WaitForAStream(v1::OrientService::Stub* stub) {
  const absl::Time deadline = absl::Now() + absl::Seconds(10);
  grpc::Status status = TryOneStream(stub);
  while (!status.ok() && absl::Now() < deadline) {
    absl::SleepFor(absl::Milliseconds(50));
    status = TryOneStream(stub);
  }
  return status;
}

TEST_F(FaultMatrix, ClientThatVanishesFreesItsStream) {
  Start({"--max_streams=1"});
  int out = -1;
  const pid_t child = SpawnVanishingClient(server_->address(), &out);
  ASSERT_GT(child, 0);
  ASSERT_TRUE(WaitForLine(out, "ready", absl::Seconds(30)));
  // The child's stream holds the only slot.
  grpc::Status refused = TryOneStream(stub_.get());
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  kill(child, SIGKILL);  // the kernel resets its connection
  int wstatus;
  waitpid(child, &wstatus, 0);
  close(out);
  const grpc::Status status = WaitForAStream(stub_.get());
  EXPECT_TRUE(status.ok()) << "the vanished client's stream was never freed: "
                           << status.error_message();
  ExpectServing();
}

TEST(FaultMatrixChild, HoldsAStreamUntilKilled) {
  const char* address = std::getenv(kChildAddressEnv);
  if (address == nullptr) GTEST_SKIP() << "only run by ClientThatVanishesFreesItsStream";
  auto stub =
      v1::OrientService::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  SetDeadline(&context);
  std::unique_ptr<Stream> stream = stub->ConvertStream(&context);
  ASSERT_TRUE(stream->Write(StreamRequest(1, {1, 0, 0, 0}, "quat", "ypr")));
  v1::ConvertStreamResponse response;
  ASSERT_TRUE(stream->Read(&response));
  std::printf("\nready\n");
  std::fflush(stdout);
  absl::SleepFor(absl::Seconds(60));  // killed long before
}

TEST_F(FaultMatrix, AThousandConcurrentStreamsAreAllAnswered) {
  constexpr int kChannels = 20;
  constexpr int kPerChannel = 50;  // within --max_streams_per_connection (100)
  const std::vector<double> q = RandomQuaternions(10, 5);
  const Reference ref = ConvertInProcess("quat", "ypr:deg", q);
  struct Open {
    grpc::ClientContext context;
    std::unique_ptr<Stream> stream;
  };
  std::vector<std::unique_ptr<v1::OrientService::Stub>> stubs;
  for (int c = 0; c < kChannels; ++c)
    stubs.push_back(v1::OrientService::NewStub(server_->NewChannel()));
  std::vector<std::unique_ptr<Open>> streams;
  for (int s = 0; s < kChannels * kPerChannel; ++s) {
    auto open = std::make_unique<Open>();
    SetDeadline(&open->context);
    open->stream = stubs[s % kChannels]->ConvertStream(&open->context);
    ASSERT_TRUE(open->stream->Write(StreamRequest(1, q, "quat", "ypr:deg"))) << "stream " << s;
    streams.push_back(std::move(open));
  }
  // All 1,000 are open at once: each is answered before any is closed.
  for (size_t s = 0; s < streams.size(); ++s) {
    v1::ConvertStreamResponse response;
    ASSERT_TRUE(streams[s]->stream->Read(&response)) << "stream " << s;
    EXPECT_EQ(response.sequence(), 1u);
    ASSERT_TRUE(MatchesReference(response.result(), ref, 3, true, absl::StrCat("stream ", s)));
  }
  for (size_t s = 0; s < streams.size(); ++s) {
    streams[s]->stream->WritesDone();
    grpc::Status status = streams[s]->stream->Finish();
    ASSERT_TRUE(status.ok()) << "stream " << s << ": " << status.error_message();
  }
  ExpectServing();
}

TEST_F(FaultMatrix, StreamsPastMaxStreamsAreResourceExhaustedWithTheLimit) {
  Start({"--max_streams=4"});
  struct Open {
    grpc::ClientContext context;
    std::unique_ptr<Stream> stream;
  };
  std::vector<std::unique_ptr<Open>> streams;
  for (int s = 0; s < 4; ++s) {
    auto open = std::make_unique<Open>();
    SetDeadline(&open->context);
    open->stream = stub_->ConvertStream(&open->context);
    ASSERT_TRUE(open->stream->Write(StreamRequest(1, {1, 0, 0, 0}, "quat", "ypr")));
    v1::ConvertStreamResponse response;
    ASSERT_TRUE(open->stream->Read(&response));
    streams.push_back(std::move(open));
  }
  grpc::Status refused = TryOneStream(stub_.get());
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.error_message(), HasSubstr("the limit is 4 (--max_streams)"));
  // Unary calls are not streams: still served.
  v1::ConvertResponse response;
  EXPECT_TRUE(Convert(Request("quat", "ypr", {1, 0, 0, 0}), &response).ok());
  // The open streams are unharmed, and closing one admits a new one.
  for (auto& open : streams) {
    ASSERT_TRUE(open->stream->Write(StreamRequest(2, {1, 0, 0, 0})));
    v1::ConvertStreamResponse r;
    ASSERT_TRUE(open->stream->Read(&r));
    EXPECT_EQ(r.sequence(), 2u);
  }
  streams[0]->stream->WritesDone();
  ASSERT_TRUE(streams[0]->stream->Finish().ok());
  const grpc::Status status = WaitForAStream(stub_.get());
  EXPECT_TRUE(status.ok()) << status.error_message();
  for (size_t s = 1; s < streams.size(); ++s) {
    streams[s]->stream->WritesDone();
    EXPECT_TRUE(streams[s]->stream->Finish().ok());
  }
  ExpectServing();
}

TEST_F(FaultMatrix, IdleStreamIsEndedWithDeadlineExceeded) {
  Start({"--stream_idle_timeout=1s"});
  grpc::ClientContext context;
  SetDeadline(&context, absl::Seconds(30));
  std::unique_ptr<Stream> stream = stub_->ConvertStream(&context);
  ASSERT_TRUE(stream->Write(StreamRequest(1, {1, 0, 0, 0}, "quat", "ypr")));
  v1::ConvertStreamResponse response;
  // The server's idle clock starts when it has written the answer, before Read returns here.
  const absl::Time idle_from = absl::Now();
  ASSERT_TRUE(stream->Read(&response));
  EXPECT_FALSE(stream->Read(&response));  // the server ends it
  grpc::Status status = stream->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_THAT(status.error_message(), HasSubstr("stream idle"));
  EXPECT_THAT(status.error_message(), HasSubstr("--stream_idle_timeout"));
  EXPECT_GE(absl::Now() - idle_from, absl::Milliseconds(900));
  ExpectServing();
}

// A client that stops reading leaves the server stuck in a write that cannot finish; the idle
// limit cancels the call rather than wait for ever.
TEST_F(FaultMatrix, IdleStreamStuckOnAClientThatDoesNotReadIsCancelled) {
  Start({"--stream_idle_timeout=1s"});
  const std::vector<double> q = RandomQuaternions(8192, 8);
  grpc::ClientContext context;
  SetDeadline(&context, absl::Seconds(30));  // the backstop: the server must act well before
  std::unique_ptr<Stream> stream = stub_->ConvertStream(&context);
  const absl::Time start = absl::Now();
  int written = 0;
  for (int i = 1; i < 10000; ++i) {
    if (!stream->Write(StreamRequest(i, q, i == 1 ? "quat" : "", i == 1 ? "matrix" : ""))) break;
    ++written;
  }
  // The write that blocked fails once the server cancels (after the 1 s limit).
  EXPECT_LT(absl::Now() - start, absl::Seconds(20));
  EXPECT_LT(written, 9999);
  // The answers the server wrote before it gave up are still there to read, then the status.
  v1::ConvertStreamResponse response;
  int read = 0;
  while (stream->Read(&response)) EXPECT_EQ(response.sequence(), static_cast<uint64_t>(++read));
  grpc::Status status = stream->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED) << status.error_message();
  std::fprintf(stderr, "stuck writer: %d requests written, %d answers read, then %d %s\n", written,
               read, static_cast<int>(status.error_code()), status.error_message().c_str());
  ExpectServing();
}

TEST_F(FaultMatrix, DeadlineShorterThanTheWorkIsDeadlineExceeded) {
  // 65,536 matrices to orthonormalize (an SVD each) with 1 ms to do it.
  std::vector<double> m;
  for (int i = 0; i < 65536; ++i) m.insert(m.end(), {1, 0.01, 0, -0.01, 1, 0, 0, 0, 1});
  v1::ConvertResponse response;
  grpc::Status status = Convert(Request("matrix:orthonormalize", "euler:ZXZ:deg", m), &response,
                                absl::Milliseconds(1));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  // A stream whose deadline passes while it is open.
  grpc::ClientContext context;
  SetDeadline(&context, absl::Milliseconds(500));
  std::unique_ptr<Stream> stream = stub_->ConvertStream(&context);
  int answered = 0;
  v1::ConvertStreamResponse r;
  if (stream->Write(StreamRequest(1, {1, 0, 0, 0}, "quat", "ypr")) && stream->Read(&r)) ++answered;
  while (stream->Read(&r)) ++answered;
  EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_LE(answered, 1);
  ExpectServing();
}

TEST_F(FaultMatrix, OversizedMetadataIsRefused) {
  grpc::ClientContext context;
  SetDeadline(&context);
  context.AddMetadata("x-padding", std::string(64 << 10, 'a'));  // > --max_metadata_bytes
  v1::ConvertResponse response;
  grpc::Status status = stub_->Convert(&context, Request("quat", "ypr", {1, 0, 0, 0}), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(), HasSubstr("metadata size exceeds limit"));
  std::fprintf(stderr, "oversized metadata: %d %s\n", static_cast<int>(status.error_code()),
               status.error_message().c_str());
  ExpectServing();
}

TEST_F(FaultMatrix, ClientPingingTooOftenIsDisconnected) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 100);
  args.SetInt(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  args.SetInt(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  auto stub = v1::OrientService::NewStub(
      grpc::CreateCustomChannel(server_->address(), grpc::InsecureChannelCredentials(), args));
  grpc::ClientContext context;
  SetDeadline(&context, absl::Seconds(20));
  std::unique_ptr<Stream> stream = stub->ConvertStream(&context);
  ASSERT_TRUE(stream->Write(StreamRequest(1, {1, 0, 0, 0}, "quat", "ypr")));
  v1::ConvertStreamResponse response;
  ASSERT_TRUE(stream->Read(&response));
  // Quiet now: the pings (every 100 ms, --min_client_ping_interval is 10 s) are strikes.
  EXPECT_FALSE(stream->Read(&response));
  grpc::Status status = stream->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
  std::fprintf(stderr, "too many pings: %d %s\n", static_cast<int>(status.error_code()),
               status.error_message().c_str());
  ExpectServing();
}

// SIGTERM while streams are busy: health turns NOT_SERVING at once, streams go on being
// answered through the grace, those that half-close end OK with every request answered, the
// rest end UNAVAILABLE after the grace with every request the server read answered; our
// client never sees DATA_LOSS.
TEST_F(FaultMatrix, SigtermUnderLoadLosesNothingAcknowledged) {
  // 4 s of grace: the half-closing streams' backlog is answered well within it on a slow machine.
  Start({"--shutdown_grace=4s"});
  constexpr int kStreams = 4;
  const std::vector<double> q = RandomQuaternions(200, 6);
  client::OrientClient client = client::OrientClient::FromChannel(server_->NewChannel());
  std::atomic<bool> signalled{false};
  std::atomic<int> answered_after_signal{0};
  std::vector<absl::Status> ends(kStreams);
  std::vector<uint64_t> answered(kStreams), sent(kStreams);
  std::vector<std::thread> threads;
  for (int s = 0; s < kStreams; ++s) {
    threads.emplace_back([&, s] {
      std::unique_ptr<client::ConvertStream> stream = client.OpenStream();
      std::thread writer([&] {
        v1::ConvertStreamRequest first = StreamRequest(0, q, "quat", "ypr:deg");
        if (!stream->Send(first).ok()) return;
        // Even streams half-close 0.5 s after the signal; odd ones never do.
        absl::Time close_at = absl::InfiniteFuture();
        for (int i = 0; i < 100000; ++i) {
          if (signalled && close_at == absl::InfiniteFuture()) {
            close_at = absl::Now() + absl::Milliseconds(500);
          }
          if (s % 2 == 0 && absl::Now() > close_at) break;
          if (!stream->Send(StreamRequest(0, q)).ok()) return;
          absl::SleepFor(absl::Milliseconds(2));
        }
        stream->CloseSend();
      });
      v1::ConvertStreamResponse response;
      for (;;) {
        absl::StatusOr<bool> got = stream->Read(&response);
        if (!got.ok()) {
          ends[s] = got.status();
          break;
        }
        if (!*got) break;
        if (signalled) ++answered_after_signal;
      }
      stream->Cancel();  // unblocks a Send held by flow control
      writer.join();
      answered[s] = stream->answered();
      sent[s] = stream->sent();
    });
  }
  absl::SleepFor(absl::Milliseconds(500));
  signalled = true;
  server_->Signal(SIGTERM);
  // The signal is handled asynchronously: health must turn NOT_SERVING (2) within a moment.
  absl::StatusOr<int> health;
  const absl::Time turn_by = absl::Now() + absl::Seconds(5);
  do {
    health = CheckHealth(server_->NewChannel().get(), "", absl::Seconds(2));
  } while (health.ok() && *health == 1 && absl::Now() < turn_by);
  EXPECT_TRUE(!health.ok() || *health == 2) << "health after SIGTERM: " << *health;
  for (std::thread& t : threads) t.join();
  for (int s = 0; s < kStreams; ++s) {
    EXPECT_NE(ends[s].code(), absl::StatusCode::kDataLoss) << "stream " << s << ": " << ends[s];
    if (s % 2 == 0) {
      EXPECT_TRUE(ends[s].ok()) << "stream " << s << ": " << ends[s];
      EXPECT_EQ(answered[s], sent[s]) << "stream " << s;
    } else {
      EXPECT_EQ(ends[s].code(), absl::StatusCode::kUnavailable)
          << "stream " << s << ": " << ends[s];
      // orientd's own message, unless the client, still writing, saw the connection close
      // before it read the trailers (gRPC then reports the transport's error).
      EXPECT_THAT(std::string(ends[s].message()),
                  AnyOf(HasSubstr("every request read was answered"), HasSubstr("Broken pipe"),
                        HasSubstr("Socket closed"), HasSubstr("Connection reset")));
    }
    EXPECT_GT(answered[s], 1u) << "stream " << s;
  }
  EXPECT_GT(answered_after_signal.load(), 0);  // served through the grace
  absl::StatusOr<int> exit_code = server_->WaitForExit(absl::Seconds(30));
  ASSERT_TRUE(exit_code.ok()) << exit_code.status();
  EXPECT_EQ(*exit_code, 0);
}

}  // namespace
}  // namespace orient::server_testing

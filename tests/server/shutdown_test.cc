// SIGTERM / SIGINT with streams open: every request sent before the signal is answered, and
// orientd exits 0.
#include <signal.h>

#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/v1/orient_service.grpc.pb.h"
#include "tests/server/orientd_process.h"
#include "tests/server/test_util.h"

namespace orient::server_testing {
namespace {

using Stream = grpc::ClientReaderWriter<v1::ConvertStreamRequest, v1::ConvertStreamResponse>;

v1::ConvertStreamRequest Request(uint64_t sequence, const std::vector<double>& in,
                                 bool with_specs) {
  v1::ConvertStreamRequest r;
  r.set_sequence(sequence);
  if (with_specs) {
    *r.mutable_from() = TextSpec("quat");
    *r.mutable_to() = TextSpec("ypr:deg");
  }
  r.mutable_batch()->mutable_values()->Add(in.begin(), in.end());
  return r;
}

struct OpenStream {
  grpc::ClientContext context;
  std::unique_ptr<Stream> stream;
};

// Opens `n` streams, each answered once (so the server has surely started them), then sends
// `pending` more requests on each without reading their answers.
std::vector<std::unique_ptr<OpenStream>> OpenStreams(v1::OrientService::Stub* stub, int n,
                                                     int pending, const std::vector<double>& q) {
  std::vector<std::unique_ptr<OpenStream>> streams;
  for (int s = 0; s < n; ++s) {
    auto open = std::make_unique<OpenStream>();
    SetDeadline(&open->context);
    open->stream = stub->ConvertStream(&open->context);
    EXPECT_TRUE(open->stream->Write(Request(0, q, true)));
    v1::ConvertStreamResponse first;
    EXPECT_TRUE(open->stream->Read(&first));
    EXPECT_EQ(first.sequence(), 0u);
    streams.push_back(std::move(open));
  }
  for (auto& open : streams) {
    for (int i = 1; i <= pending; ++i) EXPECT_TRUE(open->stream->Write(Request(i, q, false)));
  }
  return streams;
}

TEST(Shutdown, SigtermAnswersOpenStreamsThenExitsZero) {
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server =
      OrientdProcess::Start({"--shutdown_grace=30s"});
  ASSERT_TRUE(server.ok()) << server.status();
  auto stub = v1::OrientService::NewStub((*server)->NewChannel());
  constexpr int kStreams = 8;
  constexpr int kPending = 5;
  const std::vector<double> q = RandomQuaternions(500, 99);
  const Reference ref = ConvertInProcess("quat", "ypr:deg", q);
  std::vector<std::unique_ptr<OpenStream>> streams = OpenStreams(stub.get(), kStreams, kPending, q);

  (*server)->Signal(SIGTERM);

  for (int s = 0; s < kStreams; ++s) {
    Stream* stream = streams[s]->stream.get();
    for (int i = 1; i <= kPending; ++i) {
      v1::ConvertStreamResponse response;
      ASSERT_TRUE(stream->Read(&response)) << "stream " << s << " response " << i;
      EXPECT_EQ(response.sequence(), static_cast<uint64_t>(i));
      EXPECT_TRUE(MatchesReference(response.result(), ref, 3, true,
                                   absl::StrCat("stream ", s, " response ", i)));
    }
    stream->WritesDone();
    v1::ConvertStreamResponse extra;
    EXPECT_FALSE(stream->Read(&extra));
    grpc::Status status = stream->Finish();
    EXPECT_TRUE(status.ok()) << "stream " << s << ": " << status.error_message();
  }
  absl::StatusOr<int> exit_code = (*server)->WaitForExit(absl::Seconds(30));
  ASSERT_TRUE(exit_code.ok()) << exit_code.status();
  EXPECT_EQ(*exit_code, 0);
}

TEST(Shutdown, StreamsStillOpenAfterTheGraceEndUnavailableFullyAnswered) {
  // 3 s of grace: time for a slow server to read and answer what was written before the signal.
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server =
      OrientdProcess::Start({"--shutdown_grace=3s"});
  ASSERT_TRUE(server.ok()) << server.status();
  auto stub = v1::OrientService::NewStub((*server)->NewChannel());
  constexpr int kStreams = 4;
  constexpr int kPending = 3;
  const std::vector<double> q = RandomQuaternions(100, 5);
  std::vector<std::unique_ptr<OpenStream>> streams = OpenStreams(stub.get(), kStreams, kPending, q);

  (*server)->Signal(SIGINT);

  // The clients never half-close: after the grace the server ends each stream itself, having
  // answered every request it was sent before the signal.
  for (int s = 0; s < kStreams; ++s) {
    Stream* stream = streams[s]->stream.get();
    int answered = 0;
    v1::ConvertStreamResponse response;
    while (stream->Read(&response)) {
      ++answered;
      EXPECT_EQ(response.sequence(), static_cast<uint64_t>(answered));
    }
    EXPECT_EQ(answered, kPending) << "stream " << s;
    grpc::Status status = stream->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE)
        << "stream " << s << ": " << status.error_message();
  }
  absl::StatusOr<int> exit_code = (*server)->WaitForExit(absl::Seconds(30));
  ASSERT_TRUE(exit_code.ok()) << exit_code.status();
  EXPECT_EQ(*exit_code, 0);
}

TEST(Shutdown, NewCallsAfterTheSignalAreRefused) {
  absl::StatusOr<std::unique_ptr<OrientdProcess>> server =
      OrientdProcess::Start({"--shutdown_grace=30s"});
  ASSERT_TRUE(server.ok()) << server.status();
  auto stub = v1::OrientService::NewStub((*server)->NewChannel());
  const std::vector<double> q = RandomQuaternions(10, 6);
  // One open stream keeps the server in its grace period.
  std::vector<std::unique_ptr<OpenStream>> streams = OpenStreams(stub.get(), 1, 0, q);
  (*server)->Signal(SIGTERM);
  // Health turns NOT_SERVING (or the server stops answering) soon after the signal.
  auto channel = (*server)->NewChannel();
  bool refused = false;
  for (int i = 0; i < 200 && !refused; ++i) {
    absl::StatusOr<int> health = CheckHealth(channel.get(), "", absl::Seconds(2));
    refused = !health.ok() || *health != 1;
    if (!refused) absl::SleepFor(absl::Milliseconds(25));
  }
  EXPECT_TRUE(refused);
  streams[0]->stream->WritesDone();
  EXPECT_TRUE(streams[0]->stream->Finish().ok());
  absl::StatusOr<int> exit_code = (*server)->WaitForExit(absl::Seconds(30));
  ASSERT_TRUE(exit_code.ok()) << exit_code.status();
  EXPECT_EQ(*exit_code, 0);
}

}  // namespace
}  // namespace orient::server_testing

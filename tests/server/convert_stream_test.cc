// ConvertStream against the real orientd: order, values, bad samples, spec changes, bad specs,
// concurrency and cancellation.
#include <atomic>
#include <cmath>
#include <limits>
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

using ::testing::HasSubstr;

class ConvertStreamTest : public OrientdTest {};

// A request of `in` (packed values), numbered `sequence`; specs only if given.
v1::ConvertStreamRequest Request(uint64_t sequence, const std::vector<double>& in,
                                 absl::string_view from = "", absl::string_view to = "") {
  v1::ConvertStreamRequest r;
  r.set_sequence(sequence);
  if (!from.empty()) *r.mutable_from() = TextSpec(from);
  if (!to.empty()) *r.mutable_to() = TextSpec(to);
  r.mutable_batch()->mutable_values()->Add(in.begin(), in.end());
  return r;
}

TEST_F(ConvertStreamTest, HundredThousandSamplesInOrderAndRight) {
  constexpr int kBatches = 100;
  constexpr int kPerBatch = 1000;  // 100,000 samples
  constexpr uint64_t kSeed = 2024;
  std::vector<std::vector<double>> batches;
  std::vector<v1::ConvertStreamRequest> requests;
  for (int b = 0; b < kBatches; ++b) {
    batches.push_back(RandomQuaternions(kPerBatch, kSeed + b));
    requests.push_back(b == 0 ? Request(1000 + b, batches[b], "quat@ned", "ypr:deg@ros")
                              : Request(1000 + b, batches[b]));
    // Timestamps pass through untouched.
    for (int i = 0; i < kPerBatch; ++i) {
      requests.back().mutable_batch()->add_timestamps_ns(int64_t{b} * kPerBatch + i);
    }
  }
  requests[0].set_source_id("vehicle-1");
  StreamRun run = RunStream(stub_.get(), requests);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), static_cast<size_t>(kBatches));
  int64_t samples = 0;
  for (int b = 0; b < kBatches; ++b) {
    const v1::ConvertStreamResponse& r = run.responses[b];
    ASSERT_EQ(r.sequence(), static_cast<uint64_t>(1000 + b)) << "response " << b;
    EXPECT_EQ(r.has_conversion(), b == 0);
    EXPECT_EQ(r.source_id(), "vehicle-1");
    ASSERT_TRUE(MatchesReference(r.result(),
                                 ConvertInProcess("quat@ned", "ypr:deg@ros", batches[b]), 3, true,
                                 absl::StrCat("batch ", b, " seed ", kSeed + b)));
    ASSERT_EQ(r.result().timestamps_ns_size(), kPerBatch);
    EXPECT_EQ(r.result().timestamps_ns(kPerBatch - 1), int64_t{b} * kPerBatch + kPerBatch - 1);
    samples += r.result().sample_count();
  }
  EXPECT_EQ(samples, 100000);
  EXPECT_EQ(run.responses[0].conversion().from(), "quat@ned");
  EXPECT_EQ(run.responses[0].conversion().to(), "ypr:deg@ros");
}

TEST_F(ConvertStreamTest, BadSamplesMidStreamKeepTheStreamOpen) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<v1::ConvertStreamRequest> requests;
  std::vector<std::vector<double>> batches;
  batches.push_back(RandomQuaternions(10, 1));
  std::vector<double> bad = RandomQuaternions(10, 2);
  bad[4 * 3 + 1] = nan;                            // sample 3
  for (int i = 0; i < 4; ++i) bad[4 * 6 + i] = 0;  // sample 6: zero quaternion
  bad[4 * 9] = inf;                                // sample 9, the last
  batches.push_back(bad);
  batches.push_back(RandomQuaternions(10, 3));
  requests.push_back(Request(1, batches[0], "quat", "axisangle:deg"));
  requests.push_back(Request(2, batches[1]));
  requests.push_back(Request(3, batches[2]));
  StreamRun run = RunStream(stub_.get(), requests);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), 3u);
  for (int b = 0; b < 3; ++b) {
    EXPECT_EQ(run.responses[b].sequence(), static_cast<uint64_t>(b + 1));
    EXPECT_TRUE(MatchesReference(run.responses[b].result(),
                                 ConvertInProcess("quat", "axisangle:deg", batches[b]), 4, false,
                                 absl::StrCat("batch ", b)));
  }
  const v1::BatchResult& r = run.responses[1].result();
  ASSERT_EQ(r.errors_size(), 3);
  EXPECT_EQ(r.errors(0).index(), 3u);
  EXPECT_EQ(r.errors(0).code(), v1::SAMPLE_ERROR_CODE_NON_FINITE);
  EXPECT_EQ(r.errors(1).index(), 6u);
  EXPECT_EQ(r.errors(1).code(), v1::SAMPLE_ERROR_CODE_QUATERNION_NORM_TOO_SMALL);
  EXPECT_EQ(r.errors(2).index(), 9u);
  EXPECT_EQ(run.responses[0].result().errors_size(), 0);
  EXPECT_EQ(run.responses[2].result().errors_size(), 0);
}

TEST_F(ConvertStreamTest, SpecChangeMidStream) {
  const std::vector<double> a = RandomQuaternions(20, 10);
  const std::vector<double> b = RandomQuaternions(20, 11);
  const std::vector<double> c = {10, 20, 30, -45, 5, 170};  // rpy:deg
  std::vector<v1::ConvertStreamRequest> requests;
  requests.push_back(Request(1, a, "quat", "ypr"));
  requests.push_back(Request(2, b, "", "matrix:colmajor"));  // change `to` only
  requests.push_back(Request(3, c, "rpy:deg", ""));          // change `from` only
  requests.push_back(Request(4, c));                         // a plain batch: specs as set
  StreamRun run = RunStream(stub_.get(), requests);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), 4u);
  EXPECT_TRUE(MatchesReference(run.responses[0].result(), ConvertInProcess("quat", "ypr", a), 3,
                               true, "before"));
  EXPECT_TRUE(MatchesReference(run.responses[1].result(),
                               ConvertInProcess("quat", "matrix:colmajor", b), 9, false,
                               "to changed"));
  EXPECT_EQ(run.responses[1].conversion().to(), "matrix:colmajor");
  EXPECT_EQ(run.responses[1].conversion().output_width(), 9u);
  EXPECT_TRUE(MatchesReference(run.responses[2].result(),
                               ConvertInProcess("rpy:deg", "matrix:colmajor", c), 9, false,
                               "from changed"));
  EXPECT_EQ(run.responses[2].conversion().from(), "rpy:deg");
  EXPECT_FALSE(run.responses[3].has_conversion());
  EXPECT_TRUE(MatchesReference(run.responses[3].result(),
                               ConvertInProcess("rpy:deg", "matrix:colmajor", c), 9, false,
                               "after the change"));
}

TEST_F(ConvertStreamTest, MalformedSpecEndsTheStreamNamingTheWord) {
  const std::vector<double> q = RandomQuaternions(5, 20);
  std::vector<v1::ConvertStreamRequest> requests;
  requests.push_back(Request(1, q, "quat", "ypr"));
  requests.push_back(Request(2, q));
  requests.push_back(Request(3, q, "quat:wxyz:xyzw", ""));  // conflicting options
  requests.push_back(Request(4, q));
  StreamRun run = RunStream(stub_.get(), requests);
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("xyzw"));
  EXPECT_THAT(run.status.error_message(), HasSubstr("sequence 3"));
  ASSERT_EQ(run.responses.size(), 2u);  // the two before it, and nothing after
  EXPECT_EQ(run.responses[0].sequence(), 1u);
  EXPECT_EQ(run.responses[1].sequence(), 2u);
}

TEST_F(ConvertStreamTest, MalformedFirstSpecEndsTheStream) {
  std::vector<v1::ConvertStreamRequest> requests;
  requests.push_back(Request(1, {}, "euler:ZYQ", "quat"));
  StreamRun run = RunStream(stub_.get(), requests);
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("ZYQ"));
  EXPECT_TRUE(run.responses.empty());
}

TEST_F(ConvertStreamTest, FirstRequestWithoutSpecsEndsTheStream) {
  std::vector<v1::ConvertStreamRequest> requests;
  requests.push_back(Request(1, {1, 0, 0, 0}, "quat", ""));
  StreamRun run = RunStream(stub_.get(), requests);
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("from and to"));
}

TEST_F(ConvertStreamTest, ValueCountMismatchEndsTheStreamNamingTheCounts) {
  std::vector<v1::ConvertStreamRequest> requests;
  requests.push_back(Request(1, {1, 0, 0, 0}, "quat", "ypr"));
  requests.push_back(Request(2, {1, 0, 0}));
  StreamRun run = RunStream(stub_.get(), requests);
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("3 values"));
  ASSERT_EQ(run.responses.size(), 1u);
}

TEST_F(ConvertStreamTest, EmptyStreamEndsOk) {
  StreamRun run = RunStream(stub_.get(), {});
  EXPECT_TRUE(run.status.ok()) << run.status.error_message();
  EXPECT_TRUE(run.responses.empty());
}

TEST_F(ConvertStreamTest, SixtyFourConcurrentStreams) {
  constexpr int kStreams = 64;
  constexpr int kBatches = 20;
  constexpr int kPerBatch = 100;
  const char* kTo[] = {"ypr:deg", "matrix", "rotvec", "euler:xyz", "mrp", "quat:xyzw"};
  const int kWidth[] = {3, 9, 3, 3, 3, 4};
  // Two channels (connections), streams spread over both.
  std::vector<std::unique_ptr<v1::OrientService::Stub>> stubs;
  stubs.push_back(v1::OrientService::NewStub(server_->NewChannel()));
  stubs.push_back(v1::OrientService::NewStub(server_->NewChannel()));
  std::vector<std::string> failures(kStreams);
  std::vector<std::thread> threads;
  for (int s = 0; s < kStreams; ++s) {
    threads.emplace_back([&, s] {
      const int kind = s % 6;
      std::vector<std::vector<double>> batches;
      std::vector<v1::ConvertStreamRequest> requests;
      for (int b = 0; b < kBatches; ++b) {
        batches.push_back(RandomQuaternions(kPerBatch, 1000 * s + b));
        requests.push_back(b == 0 ? Request(b, batches[b], "quat", kTo[kind])
                                  : Request(b, batches[b]));
      }
      StreamRun run = RunStream(stubs[s % 2].get(), requests);
      if (!run.status.ok()) {
        failures[s] = absl::StrCat("stream ", s, ": ", run.status.error_message());
        return;
      }
      if (run.responses.size() != static_cast<size_t>(kBatches)) {
        failures[s] = absl::StrCat("stream ", s, ": ", run.responses.size(), " responses");
        return;
      }
      for (int b = 0; b < kBatches; ++b) {
        if (run.responses[b].sequence() != static_cast<uint64_t>(b)) {
          failures[s] = absl::StrCat("stream ", s, ": response ", b, " out of order");
          return;
        }
        ::testing::AssertionResult ok = MatchesReference(
            run.responses[b].result(), ConvertInProcess("quat", kTo[kind], batches[b]),
            kWidth[kind], kind == 0 || kind == 3, absl::StrCat("stream ", s, " batch ", b));
        if (!ok) {
          failures[s] = ok.message();
          return;
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (const std::string& f : failures) EXPECT_EQ(f, "");
}

TEST_F(ConvertStreamTest, ClientCancelMidStreamLeavesTheServerServing) {
  // A stream that keeps going while another is cancelled.
  grpc::ClientContext survivor_context;
  SetDeadline(&survivor_context);
  auto survivor = stub_->ConvertStream(&survivor_context);
  const std::vector<double> q = RandomQuaternions(100, 77);
  ASSERT_TRUE(survivor->Write(Request(1, q, "quat", "ypr")));
  v1::ConvertStreamResponse response;
  ASSERT_TRUE(survivor->Read(&response));
  EXPECT_EQ(response.sequence(), 1u);

  for (int round = 0; round < 3; ++round) {
    grpc::ClientContext context;
    SetDeadline(&context);
    auto stream = stub_->ConvertStream(&context);
    ASSERT_TRUE(stream->Write(Request(1, q, "quat", "matrix")));
    ASSERT_TRUE(stream->Read(&response));
    // Several requests in flight, none read, then cancel.
    for (int i = 2; i < 10; ++i) {
      if (!stream->Write(Request(i, q))) break;
    }
    context.TryCancel();
    while (stream->Read(&response)) {
    }
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::CANCELLED);
  }

  // The other stream is unaffected.
  for (uint64_t i = 2; i < 6; ++i) {
    ASSERT_TRUE(survivor->Write(Request(i, q)));
    ASSERT_TRUE(survivor->Read(&response));
    EXPECT_EQ(response.sequence(), i);
    EXPECT_TRUE(MatchesReference(response.result(), ConvertInProcess("quat", "ypr", q), 3, true,
                                 "survivor"));
  }
  survivor->WritesDone();
  EXPECT_TRUE(survivor->Finish().ok());

  // And new calls are served.
  StreamRun run = RunStream(stub_.get(), {Request(9, q, "quat", "rotvec")});
  EXPECT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), 1u);
  EXPECT_EQ(run.responses[0].sequence(), 9u);
}

}  // namespace
}  // namespace orient::server_testing

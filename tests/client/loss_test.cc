// Nothing lost silently: the client checks every batch's answer by sequence number. A real
// orientd never loses one, so these tests run the client (the library and the CLI binary)
// against a fake OrientService on 127.0.0.1 that misbehaves on purpose: it drops an answer,
// reorders two, ends the stream OK too early, or answers with too few samples.
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/client/orient_client.h"
#include "orient/v1/orient_service.grpc.pb.h"
#include "tests/client/subprocess.h"
#include "tests/testing/matchers.h"

namespace orient::client_testing {
namespace {

using ::orient::testing::IsOk;
using ::orient::testing::StatusIs;
using ::testing::HasSubstr;

enum class Fault { kNone, kDropThird, kSwapThirdAndFourth, kEndAfterThree, kShortThird };

// Answers like an identity conversion quat -> quat, except for its fault. Requests are
// counted 1, 2, 3, … (the CLI's first request carries the specs only).
class FakeOrientService final : public v1::OrientService::Service {
 public:
  explicit FakeOrientService(Fault fault) : fault_(fault) {}

  grpc::Status ConvertStream(grpc::ServerContext*,
                             grpc::ServerReaderWriter<v1::ConvertStreamResponse,
                                                      v1::ConvertStreamRequest>* stream) override {
    v1::ConvertStreamRequest request;
    v1::ConvertStreamResponse held;  // kSwapThirdAndFourth: the third answer, sent late
    int count = 0;
    while (stream->Read(&request)) {
      ++count;
      v1::ConvertStreamResponse response = Answer(request, count == 1);
      switch (fault_) {
        case Fault::kDropThird:
          if (count == 3) continue;
          break;
        case Fault::kSwapThirdAndFourth:
          if (count == 3) {
            held = response;
            continue;
          }
          if (count == 4) {
            stream->Write(response);
            response = held;
          }
          break;
        case Fault::kEndAfterThree:
          if (count == 4) return grpc::Status::OK;
          break;
        case Fault::kShortThird:
          if (count == 3) {
            response.mutable_result()->set_sample_count(response.result().sample_count() - 1);
            response.mutable_result()->mutable_values()->Truncate(response.result().values_size() -
                                                                  4);
          }
          break;
        case Fault::kNone:
          break;
      }
      if (!stream->Write(response)) break;
    }
    return grpc::Status::OK;
  }

 private:
  static v1::ConvertStreamResponse Answer(const v1::ConvertStreamRequest& request, bool first) {
    v1::ConvertStreamResponse response;
    response.set_sequence(request.sequence());
    if (first) {
      v1::ConversionInfo* info = response.mutable_conversion();
      info->set_from("quat");
      info->set_to("quat");
      info->set_input_width(4);
      info->set_output_width(4);
      for (const char* n : {"w", "x", "y", "z"}) {
        info->add_input_value_names(n);
        info->add_output_value_names(n);
      }
    }
    v1::BatchResult* result = response.mutable_result();
    result->set_sample_count(request.batch().values_size() / 4);
    *result->mutable_values() = request.batch().values();
    *result->mutable_timestamps_ns() = request.batch().timestamps_ns();
    return response;
  }

  const Fault fault_;
};

class LossTest : public ::testing::Test {
 protected:
  void Start(Fault fault) {
    service_ = std::make_unique<FakeOrientService>(fault);
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    builder.RegisterService(service_.get());
    server_ = builder.BuildAndStart();
    ASSERT_NE(server_, nullptr);
    ASSERT_NE(port_, 0);
  }
  void TearDown() override {
    if (server_) server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(5));
  }
  std::string address() const { return absl::StrCat("127.0.0.1:", port_); }

  std::unique_ptr<FakeOrientService> service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
};

// The library: ten batches of one sample each; how far Read gets, and with what status.
absl::Status StreamTenBatches(const std::string& address, int* answered) {
  client::ClientOptions options;
  options.stream_timeout = absl::Seconds(30);
  absl::StatusOr<client::OrientClient> c = client::OrientClient::Create(address, options);
  if (!c.ok()) return c.status();
  std::unique_ptr<client::ConvertStream> stream = c->OpenStream();
  for (int i = 0; i < 10; ++i) {
    v1::ConvertStreamRequest request;
    if (i == 0) {
      request.mutable_from()->set_text("quat");
      request.mutable_to()->set_text("quat");
    }
    for (double v : {1.0, 0.0, 0.0, 0.0}) request.mutable_batch()->add_values(v);
    if (!stream->Send(std::move(request)).ok()) break;
  }
  stream->CloseSend();
  *answered = 0;
  v1::ConvertStreamResponse response;
  while (true) {
    absl::StatusOr<bool> got = stream->Read(&response);
    if (!got.ok()) return got.status();
    if (!*got) return absl::OkStatus();
    ++*answered;
  }
}

TEST_F(LossTest, HonestServerLosesNothing) {
  Start(Fault::kNone);
  int answered = 0;
  EXPECT_THAT(StreamTenBatches(address(), &answered), IsOk());
  EXPECT_EQ(answered, 10);
}

TEST_F(LossTest, DroppedAnswerIsDataLoss) {
  Start(Fault::kDropThird);
  int answered = 0;
  EXPECT_THAT(StreamTenBatches(address(), &answered),
              StatusIs(absl::StatusCode::kDataLoss, "request 3 (4 values) got no response"));
  EXPECT_EQ(answered, 2);
}

TEST_F(LossTest, ReorderedAnswersAreDataLoss) {
  Start(Fault::kSwapThirdAndFourth);
  int answered = 0;
  EXPECT_THAT(StreamTenBatches(address(), &answered),
              StatusIs(absl::StatusCode::kDataLoss, "answered request 4"));
  EXPECT_EQ(answered, 2);
}

TEST_F(LossTest, StreamEndingOkTooEarlyIsDataLoss) {
  Start(Fault::kEndAfterThree);
  int answered = 0;
  EXPECT_THAT(StreamTenBatches(address(), &answered),
              StatusIs(absl::StatusCode::kDataLoss, "ended OK after 3 of "));
  EXPECT_EQ(answered, 3);
}

TEST_F(LossTest, ShortAnswerIsDataLoss) {
  Start(Fault::kShortThird);
  int answered = 0;
  EXPECT_THAT(StreamTenBatches(address(), &answered),
              StatusIs(absl::StatusCode::kDataLoss, "holds 0 samples where 1 were expected"));
  EXPECT_EQ(answered, 2);
}

// The CLI: 20 rows in batches of 5, so request 1 carries the specs, 2 rows 1–5, 3 rows 6–10.
ProcessResult RunCli(const std::string& address) {
  std::string in;
  for (int i = 0; i < 20; ++i) in += "1,0,0,0\n";
  return RunProcess({kOrientCliPath, "convert", "--server=" + address, "--from=quat", "--to=quat",
                     "--batch_size=5", "--stream_timeout=30s"},
                    in);
}

TEST_F(LossTest, CliWritesEverythingFromAnHonestServer) {
  Start(Fault::kNone);
  ProcessResult r = RunCli(address());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 20);
}

TEST_F(LossTest, CliReportsADroppedBatchAndExitsNonZero) {
  Start(Fault::kDropThird);
  ProcessResult r = RunCli(address());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("DATA_LOSS"));
  EXPECT_THAT(r.err, HasSubstr("rows from line 6 on were not converted"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 5) << r.out;
}

TEST_F(LossTest, CliReportsReorderedBatches) {
  Start(Fault::kSwapThirdAndFourth);
  ProcessResult r = RunCli(address());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("DATA_LOSS"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 5) << r.out;
}

TEST_F(LossTest, CliReportsAStreamThatEndedEarly) {
  Start(Fault::kEndAfterThree);
  ProcessResult r = RunCli(address());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("DATA_LOSS"));
  EXPECT_THAT(r.err, HasSubstr("never answered"));
  EXPECT_THAT(r.err, HasSubstr("rows from line 11 on were not converted"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 10) << r.out;
}

TEST_F(LossTest, CliReportsAShortBatch) {
  Start(Fault::kShortThird);
  ProcessResult r = RunCli(address());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("DATA_LOSS"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 5) << r.out;
}

}  // namespace
}  // namespace orient::client_testing

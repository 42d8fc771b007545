// Helpers shared by the orientd integration tests: a stub on a running server, seeded random
// samples, the in-process reference conversion, and a ConvertStream driver.
#ifndef ORIENT_TESTS_SERVER_TEST_UTIL_H_
#define ORIENT_TESTS_SERVER_TEST_UTIL_H_

#include <grpcpp/grpcpp.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "gtest/gtest.h"
#include "orient/core/convert.h"
#include "orient/v1/orient_service.grpc.pb.h"
#include "tests/server/orientd_process.h"

namespace orient::server_testing {

// Deadline of every RPC in the tests: generous, so that only a hang trips it.
inline constexpr absl::Duration kRpcTimeout = absl::Seconds(60);

// Outputs are compared with this much absolute slack. The server and the reference run the
// same core code on the same batches, so they agree to rounding; the slack allows for a kernel
// choosing another lane split or a rebuilt core (values reach 180 in degrees, and near gimbal
// lock the first angle amplifies rounding), and is far below any convention error (>= 1e-3).
inline constexpr double kValueTolerance = 1e-9;

inline void SetDeadline(grpc::ClientContext* context, absl::Duration timeout = kRpcTimeout) {
  context->set_deadline(absl::ToChronoTime(absl::Now() + timeout));
}

// A test with its own orientd on a free loopback port, and a stub on it.
class OrientdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<OrientdProcess>> server = OrientdProcess::Start();
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    stub_ = v1::OrientService::NewStub(server_->NewChannel());
  }

  std::unique_ptr<OrientdProcess> server_;
  std::unique_ptr<v1::OrientService::Stub> stub_;
};

// n random unit quaternions (w x y z), seeded.
std::vector<double> RandomQuaternions(int n, uint64_t seed);

v1::Spec TextSpec(absl::string_view text);

// The reference: the in-process core Converter on the same batch.
struct Reference {
  std::vector<double> values;
  std::vector<SampleStatus> status;
};
Reference ConvertInProcess(absl::string_view from, absl::string_view to,
                           const std::vector<double>& values);

// Checks `result` against the reference sample by sample: values within kValueTolerance (NaN
// where the reference is NaN), the gimbal flags, and one error with the right index for each
// rejected sample. `label` names the batch in failures.
::testing::AssertionResult MatchesReference(const v1::BatchResult& result, const Reference& ref,
                                            int output_width, bool gimbal_flags,
                                            const std::string& label);

// One ConvertStream: what came back.
struct StreamRun {
  std::vector<v1::ConvertStreamResponse> responses;
  grpc::Status status;
};

// Sends `requests` on a new ConvertStream while a second thread reads every response; then
// half-closes and finishes. Bounded by `timeout`.
StreamRun RunStream(v1::OrientService::Stub* stub,
                    const std::vector<v1::ConvertStreamRequest>& requests,
                    absl::Duration timeout = kRpcTimeout);

// A CSV file of numbers after one header line: each row's first field as an integer (a
// timestamp) and every field as a double. Fails the test if the file cannot be read.
struct Csv {
  std::vector<int64_t> stamps;
  std::vector<std::vector<double>> rows;
};
Csv ReadCsv(const std::string& path);

}  // namespace orient::server_testing

#endif  // ORIENT_TESTS_SERVER_TEST_UTIL_H_

// OrientClient::Detect and the DetectRequestSplitter (docs/conventions.md §10) against the real
// orientd: the PX4 log (client/examples/data) sent in many small requests gets the same answer
// as in a few large ones, or under a message limit that forces smaller ones; every request
// holds at most the batch, in time order, the options on the first only, and together they
// hold the log exactly; shapes that do not match are refused before any call, and the server's
// refusals come back as its status.
#include <google/protobuf/util/message_differencer.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/client/detect.h"
#include "orient/client/orient_client.h"
#include "tests/client/subprocess.h"
#include "tests/testing/matchers.h"

namespace orient::client_testing {
namespace {

using ::google::protobuf::util::MessageDifferencer;
using ::orient::testing::IsOk;
using ::orient::testing::StatusIs;

// A CSV file's data rows (after its header), the given columns as numbers.
std::vector<std::vector<double>> ReadColumns(const std::string& path, std::vector<int> columns) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    const std::vector<absl::string_view> f = absl::StrSplit(line, ',');
    std::vector<double> row;
    for (int c : columns) {
      double v = 0;
      EXPECT_TRUE(absl::SimpleAtod(f[c], &v)) << line;
      row.push_back(v);
    }
    rows.push_back(row);
  }
  return rows;
}

// The PX4 logs: attitude quaternions (w x y z) and sensor_combined, times in ns.
struct Px4 {
  std::vector<double> q, accel, gyro;
  std::vector<int64_t> q_ns, imu_ns;

  Px4() {
    const std::string dir = kExampleDataDir;
    for (const auto& r : ReadColumns(dir + "/px4_x21_attitude.csv", {0, 4, 5, 6, 7})) {
      q_ns.push_back(static_cast<int64_t>(r[0]) * 1000);
      q.insert(q.end(), r.begin() + 1, r.end());
    }
    for (const auto& r : ReadColumns(dir + "/px4_x21_sensor_combined.csv", {0, 1, 2, 3, 4, 5, 6})) {
      imu_ns.push_back(static_cast<int64_t>(r[0]) * 1000);
      gyro.insert(gyro.end(), r.begin() + 1, r.begin() + 4);
      accel.insert(accel.end(), r.begin() + 4, r.end());
    }
  }

  client::DetectLog Log() const {
    client::DetectLog log;
    log.value_count = 4;
    log.orientation = q;
    log.orientation_ns = q_ns;
    log.accel = accel;
    log.gyro = gyro;
    log.imu_ns = imu_ns;
    return log;
  }
};

const Px4& Px4Log() {
  static const Px4* const kLog = new Px4();
  return *kLog;
}

class DetectClientTest : public SharedOrientdTest {
 protected:
  static client::OrientClient Client(int64_t max_message_bytes = 16 << 20) {
    client::ClientOptions options;
    options.stream_timeout = absl::Seconds(60);
    options.max_message_bytes = max_message_bytes;
    absl::StatusOr<client::OrientClient> c =
        client::OrientClient::Create(server_->address(), options);
    EXPECT_TRUE(c.ok()) << c.status();
    return *std::move(c);
  }
};

TEST_F(DetectClientTest, ManySmallRequestsGetTheSameAnswerAsOneLargeOne) {
  const client::DetectLog log = Px4Log().Log();
  const size_t samples = log.orientation_ns.size() + log.imu_ns.size();
  absl::StatusOr<v1::DetectResponse> one =
      Client().Detect(v1::DetectOptions(), log, static_cast<int>(samples));
  ASSERT_THAT(one.status(), IsOk());
  EXPECT_EQ(one->verdict(), v1::DETECT_VERDICT_CONFIDENT) << one->reason();
  ASSERT_GT(one->candidates_size(), 0);
  EXPECT_EQ(one->candidates(0).spec(), "quat");
  EXPECT_EQ(one->orientation_samples(), log.orientation_ns.size());
  EXPECT_EQ(one->imu_samples(), log.imu_ns.size());

  // 97 samples a request: some hold only IMU samples, some both.
  absl::StatusOr<v1::DetectResponse> many = Client().Detect(v1::DetectOptions(), log, 97);
  ASSERT_THAT(many.status(), IsOk());
  EXPECT_TRUE(MessageDifferencer::Equals(*one, *many)) << one->DebugString() << "\n---\n"
                                                       << many->DebugString();
}

TEST_F(DetectClientTest, ASmallMessageLimitMakesSmallerRequestsNotAnError) {
  // 64 KiB: the default batch of 8192 samples (over 300 KB) would not fit.
  const client::DetectLog log = Px4Log().Log();
  absl::StatusOr<v1::DetectResponse> small = Client(64 << 10).Detect(v1::DetectOptions(), log);
  ASSERT_THAT(small.status(), IsOk());
  absl::StatusOr<v1::DetectResponse> usual = Client().Detect(v1::DetectOptions(), log);
  ASSERT_THAT(usual.status(), IsOk());
  EXPECT_TRUE(MessageDifferencer::Equals(*small, *usual));
}

TEST(DetectRequestSplitter, CutsTheLogInTimeOrderWithinTheBatch) {
  const client::DetectLog log = Px4Log().Log();
  v1::DetectOptions options;
  options.set_accel_unit(v1::ACCEL_UNIT_M_S2);
  absl::StatusOr<client::DetectRequestSplitter> split =
      client::DetectRequestSplitter::Create(options, log, 500);
  ASSERT_THAT(split.status(), IsOk());
  std::vector<double> q, accel, gyro;
  std::vector<int64_t> q_ns, imu_ns;
  int64_t previous_last = std::numeric_limits<int64_t>::min();
  v1::DetectRequest r;
  int requests = 0;
  while (split->Next(&r)) {
    ++requests;
    EXPECT_EQ(r.has_options(), requests == 1);
    if (requests == 1) {
      EXPECT_EQ(r.options().value_count(), 4u);  // filled in from the log
    }
    const int n = r.orientation().timestamps_ns_size() + r.imu().timestamps_ns_size();
    EXPECT_GT(n, 0);
    EXPECT_LE(n, 500);
    // Every sample of this request is at or after every sample of the one before.
    int64_t first = std::numeric_limits<int64_t>::max(), last = previous_last;
    for (const auto* times : {&r.orientation().timestamps_ns(), &r.imu().timestamps_ns()}) {
      for (int64_t t : *times) {
        first = std::min(first, t);
        last = std::max(last, t);
      }
    }
    EXPECT_GE(first, previous_last) << "request " << requests;
    previous_last = last;
    q.insert(q.end(), r.orientation().values().begin(), r.orientation().values().end());
    q_ns.insert(q_ns.end(), r.orientation().timestamps_ns().begin(),
                r.orientation().timestamps_ns().end());
    accel.insert(accel.end(), r.imu().accel().begin(), r.imu().accel().end());
    gyro.insert(gyro.end(), r.imu().gyro().begin(), r.imu().gyro().end());
    imu_ns.insert(imu_ns.end(), r.imu().timestamps_ns().begin(), r.imu().timestamps_ns().end());
  }
  EXPECT_EQ(requests, split->requests());
  const size_t samples = log.orientation_ns.size() + log.imu_ns.size();
  EXPECT_EQ(requests, static_cast<int>((samples + 499) / 500));
  EXPECT_EQ(q, std::vector<double>(log.orientation.begin(), log.orientation.end()));
  EXPECT_EQ(q_ns, std::vector<int64_t>(log.orientation_ns.begin(), log.orientation_ns.end()));
  EXPECT_EQ(accel, std::vector<double>(log.accel.begin(), log.accel.end()));
  EXPECT_EQ(gyro, std::vector<double>(log.gyro.begin(), log.gyro.end()));
  EXPECT_EQ(imu_ns, std::vector<int64_t>(log.imu_ns.begin(), log.imu_ns.end()));
}

TEST(DetectRequestSplitter, AnEmptyLogIsOneRequestWithTheOptions) {
  absl::StatusOr<client::DetectRequestSplitter> split =
      client::DetectRequestSplitter::Create(v1::DetectOptions(), client::DetectLog(), 10);
  ASSERT_THAT(split.status(), IsOk());
  v1::DetectRequest r;
  ASSERT_TRUE(split->Next(&r));
  EXPECT_TRUE(r.has_options());
  EXPECT_FALSE(r.has_orientation());
  EXPECT_FALSE(r.has_imu());
  EXPECT_FALSE(split->Next(&r));
}

TEST(DetectRequestSplitter, ShapesThatDoNotMatchAreRefused) {
  const std::vector<double> values = {1, 0, 0, 0, 1, 0, 0};  // 7: not whole quaternions
  const std::vector<int64_t> two = {0, 1};
  const std::vector<double> accel = {0, 0, 9.8, 0, 0, 9.8};
  client::DetectLog log;
  log.orientation = values;
  log.orientation_ns = two;
  log.accel = accel;
  log.imu_ns = two;
  EXPECT_THAT(client::DetectRequestSplitter::Create(v1::DetectOptions(), log, 10).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "orientation holds 7 values"));
  const std::vector<double> eight = {1, 0, 0, 0, 1, 0, 0, 0};
  log.orientation = eight;
  const std::vector<double> short_gyro = {0, 0, 0};
  log.gyro = short_gyro;
  EXPECT_THAT(client::DetectRequestSplitter::Create(v1::DetectOptions(), log, 10).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "gyro holds 3 values"));
  log.gyro = {};
  v1::DetectOptions three;
  three.set_value_count(3);
  EXPECT_THAT(client::DetectRequestSplitter::Create(three, log, 10).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "value_count is 3"));
  EXPECT_THAT(client::DetectRequestSplitter::Create(v1::DetectOptions(), log, 0).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "batch_size is 0"));
}

TEST_F(DetectClientTest, TheServersRefusalIsItsStatus) {
  const client::DetectLog log = Px4Log().Log();
  v1::DetectOptions bad_sign;
  bad_sign.set_accel_sign(2);
  EXPECT_THAT(Client().Detect(bad_sign, log).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "accel_sign"));
  // A representation with another value count than the samples'.
  v1::DetectOptions matrix;
  matrix.set_representation(v1::REPRESENTATION_MATRIX);
  EXPECT_THAT(Client().Detect(matrix, log).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, ""));
}

TEST_F(DetectClientTest, NoSamplesIsAnAnswerNotAnError) {
  absl::StatusOr<v1::DetectResponse> r = Client().Detect(v1::DetectOptions(), client::DetectLog());
  ASSERT_THAT(r.status(), IsOk());
  EXPECT_EQ(r->verdict(), v1::DETECT_VERDICT_INSUFFICIENT) << r->reason();
  EXPECT_EQ(r->pairs(), 0u);
}

}  // namespace
}  // namespace orient::client_testing

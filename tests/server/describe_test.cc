// Describe against the real orientd: the catalog matches the core library.
#include <memory>
#include <set>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/euler.h"
#include "orient/core/frames.h"
#include "orient/core/spec.h"
#include "orient/v1/orient_service.grpc.pb.h"
#include "tests/server/orientd_process.h"
#include "tests/server/test_util.h"

namespace orient::server_testing {
namespace {

using ::testing::Contains;

class DescribeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<OrientdProcess>> server =
        OrientdProcess::Start({"--max_batch=1234", "--max_message_bytes=2000000",
                               "--max_streams=77", "--stream_idle_timeout=90s"});
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    auto stub = v1::OrientService::NewStub(server_->NewChannel());
    grpc::ClientContext context;
    SetDeadline(&context);
    grpc::Status status = stub->Describe(&context, v1::DescribeRequest(), &d_);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }

  std::unique_ptr<OrientdProcess> server_;
  v1::DescribeResponse d_;
};

TEST_F(DescribeTest, ListsEveryRepresentationWithItsValues) {
  ASSERT_EQ(d_.representations_size(), static_cast<int>(AllRepresentations().size()));
  for (int i = 0; i < d_.representations_size(); ++i) {
    const v1::RepresentationInfo& r = d_.representations(i);
    EXPECT_EQ(r.name(), RepresentationName(AllRepresentations()[i]));
    EXPECT_NE(r.representation(), v1::REPRESENTATION_UNSPECIFIED) << r.name();
    EXPECT_EQ(r.value_names_size(), static_cast<int>(r.value_count())) << r.name();
    EXPECT_GT(r.value_count(), 0u) << r.name();
    EXPECT_FALSE(r.description().empty()) << r.name();
    EXPECT_THAT(r.options(), Contains("passive")) << r.name();
  }
  EXPECT_EQ(d_.representations(0).name(), "quat");
  EXPECT_THAT(d_.representations(0).value_names(), ::testing::ElementsAre("w", "x", "y", "z"));
  EXPECT_THAT(d_.representations(0).options(), Contains("xyzw"));
}

TEST_F(DescribeTest, ListsAllTwentyFourSequences) {
  ASSERT_EQ(d_.sequences_size(), 24);
  std::set<std::string> texts;
  for (const v1::EulerSequenceInfo& s : d_.sequences()) {
    texts.insert(s.text());
    EXPECT_NE(s.axes(), v1::EULER_AXES_UNSPECIFIED) << s.text();
    EXPECT_NE(s.kind(), v1::EULER_KIND_UNSPECIFIED) << s.text();
  }
  EXPECT_EQ(texts.size(), 24u);
  for (const v1::EulerSequenceInfo& s : d_.sequences()) {
    if (s.text() == "ZYX") {
      EXPECT_EQ(s.formula(), "R = Rz(a1)*Ry(a2)*Rx(a3)");
      EXPECT_FALSE(s.proper());
      EXPECT_EQ(s.kind(), v1::EULER_KIND_INTRINSIC);
    }
    if (s.text() == "xyz") {
      EXPECT_EQ(s.formula(), "R = Rz(a3)*Ry(a2)*Rx(a1)");
    }
    if (s.text() == "ZXZ") {
      EXPECT_TRUE(s.proper());
    }
  }
}

TEST_F(DescribeTest, ListsPresetsWithTheirTriads) {
  ASSERT_EQ(d_.presets_size(), static_cast<int>(Presets().size()));
  for (int i = 0; i < d_.presets_size(); ++i) {
    EXPECT_EQ(d_.presets(i).name(), Presets()[i].name);
    EXPECT_EQ(d_.presets(i).world(), Presets()[i].world);
    EXPECT_EQ(d_.presets(i).body(), Presets()[i].body);
    EXPECT_FALSE(d_.presets(i).used_by().empty());
  }
  bool ned = false;
  for (const v1::PresetInfo& p : d_.presets()) {
    if (p.name() == "ned") {
      ned = true;
      EXPECT_EQ(p.world(), "NED");
      EXPECT_EQ(p.body(), "FRD");
    }
  }
  EXPECT_TRUE(ned);
}

TEST_F(DescribeTest, ListsOptionsUnitsAndFrameLetters) {
  std::set<std::string> options;
  for (const v1::OptionInfo& o : d_.options()) {
    options.insert(o.name());
    EXPECT_FALSE(o.applies_to().empty()) << o.name();
  }
  for (const char* o :
       {"rad", "deg", "wxyz", "xyzw", "rowmajor", "colmajor", "orthonormalize", "passive"}) {
    EXPECT_EQ(options.count(o), 1u) << o;
  }
  for (const v1::OptionInfo& o : d_.options()) {
    if (o.name() == "deg") {
      EXPECT_THAT(o.applies_to(), Contains("euler"));
    }
    if (o.name() == "xyzw") {
      EXPECT_THAT(o.applies_to(), ::testing::ElementsAre("quat"));
    }
  }
  ASSERT_EQ(d_.units_size(), 2);
  EXPECT_EQ(d_.units(0).name(), "rad");
  EXPECT_TRUE(d_.units(0).is_default());
  EXPECT_EQ(d_.frame_letters_size(), 10);
}

TEST_F(DescribeTest, ReportsLimitsToleranceAndVersion) {
  EXPECT_EQ(d_.limits().max_batch_samples(), 1234u);
  EXPECT_EQ(d_.limits().max_message_bytes(), 2000000u);
  EXPECT_EQ(d_.limits().max_streams(), 77u);
  EXPECT_EQ(d_.limits().stream_idle_timeout_ms(), 90000u);
  EXPECT_EQ(d_.tolerances().gimbal_lock_tolerance_rad(), kGimbalLockTolerance);
  EXPECT_GT(d_.tolerances().min_quaternion_norm(), 0);
  EXPECT_FALSE(d_.server_version().empty());
  EXPECT_EQ(d_.api_version(), "orient.v1");
  EXPECT_FALSE(d_.spec_syntax().empty());
}

}  // namespace
}  // namespace orient::server_testing

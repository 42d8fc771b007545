// Records (docs/conventions.md §8) through the real orientd: an orientation plus vectors,
// angular velocities and covariances, by Convert and ConvertStream, text and structured specs,
// Describe's item kinds, bad items, rejected spec pairs, continuity, resampling and a spec
// change mid-stream. The maths is checked against Eigen (tests/testing/oracle.h), and a real
// PX4 flight log against its own physics: the specific force at rest on average is g, up.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/output.h"
#include "orient/v1/orient_service.grpc.pb.h"
#include "tests/server/orientd_process.h"
#include "tests/server/test_util.h"
#include "tests/testing/oracle.h"
#include "tests/testing/random.h"

namespace orient::server_testing {
namespace {

using ::orient::testing::SeededRandom;
using ::orient::testing::TriadMatrix;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Server against Eigen, per value: both evaluate a few dozen flops on values up to ~50
// (specific forces, covariances), each rounding on its own; slerp and its trigonometry
// add a few more. Far below any convention error (a wrong sign or axis is O(1)).
constexpr double kOracleTolerance = 1e-10;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The axis changes of a frame change, as docs/conventions.md §5 defines them: the world's and
// the body's signed permutations C = T_toᵀ·T_from, from the triads' letters.
struct AxisChange {
  Eigen::Matrix3d world;
  Eigen::Matrix3d body;
};

AxisChange Change(const std::string& from_world, const std::string& from_body,
                  const std::string& to_world, const std::string& to_body) {
  return {TriadMatrix(to_world).transpose() * TriadMatrix(from_world),
          TriadMatrix(to_body).transpose() * TriadMatrix(from_body)};
}

const AxisChange& NedToRos() {
  static const AxisChange c = Change("NED", "FRD", "ENU", "FLU");
  return c;
}

Eigen::Matrix3d QuatMatrix(const double* wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized().toRotationMatrix();
}

Eigen::Vector3d Vec(const double* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

Eigen::Matrix3d Mat(const double* v) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v);
}

// Elementwise agreement of `got` (n values from `first`) with `want`, naming the value.
template <typename Derived>
::testing::AssertionResult ValuesNear(const v1::BatchResult& r, int first,
                                      const Eigen::MatrixBase<Derived>& want, double tol,
                                      const std::string& label) {
  // Row-major order, as the wire carries vectors and matrices.
  for (int i = 0; i < want.rows(); ++i) {
    for (int j = 0; j < want.cols(); ++j) {
      const int k = first + i * static_cast<int>(want.cols()) + j;
      if (k >= r.values_size()) {
        return ::testing::AssertionFailure() << label << ": no value " << k;
      }
      const double w = want(i, j);
      if (!(std::abs(r.values(k) - w) <= tol * std::max(1.0, std::abs(w)))) {
        return ::testing::AssertionFailure()
               << label << ": value " << k << " is " << r.values(k) << ", Eigen says " << w;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// A random symmetric positive-definite 3×3 matrix A·Aᵀ + εI, seeded.
Eigen::Matrix3d RandomCovariance(SeededRandom& rng) {
  Eigen::Matrix3d a;
  for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = rng.Uniform(-1, 1);
  return a * a.transpose() + 1e-3 * Eigen::Matrix3d::Identity();
}

void AppendRowMajor(std::vector<double>* out, const Eigen::MatrixXd& m) {
  for (int i = 0; i < m.rows(); ++i) {
    for (int j = 0; j < m.cols(); ++j) out->push_back(m(i, j));
  }
}

void AppendQuat(std::vector<double>* out, const std::array<double, 4>& q) {
  out->insert(out->end(), q.begin(), q.end());
}

v1::ConvertRequest Request(v1::Spec from, v1::Spec to, const std::vector<double>& values) {
  v1::ConvertRequest request;
  *request.mutable_from() = std::move(from);
  *request.mutable_to() = std::move(to);
  request.mutable_batch()->mutable_values()->Add(values.begin(), values.end());
  return request;
}

v1::ConvertStreamRequest StreamRequest(uint64_t sequence, const std::vector<double>& values,
                                       const std::vector<int64_t>& times = {},
                                       absl::string_view from = "", absl::string_view to = "") {
  v1::ConvertStreamRequest r;
  r.set_sequence(sequence);
  if (!from.empty()) *r.mutable_from() = TextSpec(from);
  if (!to.empty()) *r.mutable_to() = TextSpec(to);
  r.mutable_batch()->mutable_values()->Add(values.begin(), values.end());
  r.mutable_batch()->mutable_timestamps_ns()->Add(times.begin(), times.end());
  return r;
}

class RecordTest : public OrientdTest {
 protected:
  grpc::Status Convert(const v1::ConvertRequest& request, v1::ConvertResponse* response) {
    grpc::ClientContext context;
    SetDeadline(&context);
    return stub_->Convert(&context, request, response);
  }
};

// The PX4 IMU record: quat, gyro (FRD body rates), accel (FRD specific force).
constexpr char kPx4Imu[] = "quat+gyro=angvel:body+accel=vec:body@ned";
constexpr char kRosImuWorld[] = "quat+gyro=angvel:body+accel=vec:world@ros";

// ---------------------------------------------------------------------------------------
// Unary Convert: the maths against Eigen, the layout in ConversionInfo.
// ---------------------------------------------------------------------------------------

TEST_F(RecordTest, Px4ImuRecordToRosMatchesEigen) {
  SeededRandom rng(/*default_seed=*/81);
  // Level, facing north, at rest: the accelerometer reads 9.81 up, which is −z in FRD.
  std::vector<double> in = {1, 0, 0, 0, 0.1, 0.2, 0.3, 0, 0, -9.81};
  for (int i = 0; i < 40; ++i) {
    AppendQuat(&in, rng.RotationWxyz());
    for (int j = 0; j < 3; ++j) in.push_back(rng.Uniform(-3, 3));
    for (int j = 0; j < 3; ++j) in.push_back(rng.Uniform(-20, 20));
  }
  v1::ConvertResponse response;
  grpc::Status status = Convert(Request(TextSpec(kPx4Imu), TextSpec(kRosImuWorld), in), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const v1::BatchResult& r = response.result();
  ASSERT_EQ(r.values_size(), static_cast<int>(in.size()));
  EXPECT_EQ(r.errors_size(), 0);

  // The worked case: identity in ned is yaw +90° in ros; gravity's reaction is +z in ENU.
  const double h = std::sqrt(0.5);
  EXPECT_TRUE(ValuesNear(r, 0, Eigen::RowVector4d(h, 0, 0, h), kOracleTolerance, "q"));
  EXPECT_TRUE(ValuesNear(r, 4, Eigen::RowVector3d(0.1, -0.2, -0.3), kOracleTolerance, "gyro"));
  EXPECT_TRUE(ValuesNear(r, 7, Eigen::RowVector3d(0, 0, 9.81), kOracleTolerance, "accel"));

  const AxisChange& c = NedToRos();
  for (size_t i = 0; i < in.size() / 10; ++i) {
    SCOPED_TRACE(absl::StrCat("sample ", i, ", seed ", rng.seed()));
    const double* s = &in[i * 10];
    const Eigen::Matrix3d r_ros = c.world * QuatMatrix(s) * c.body.transpose();
    const int o = static_cast<int>(i) * 10;
    const double* got = r.values().data() + o;
    EXPECT_GE(got[0], 0) << "canonical sign";
    EXPECT_TRUE(QuatMatrix(got).isApprox(r_ros, kOracleTolerance));
    // det(C_b) = +1 (both right-handed): the axial gyro maps like a vector.
    EXPECT_TRUE(ValuesNear(r, o + 4, (c.body * Vec(s + 4)).transpose(), kOracleTolerance, "gyro"));
    // Re-expressed in world axes by the sample's own rotation: R_ros·C_b·a = C_w·R_ned·a.
    EXPECT_TRUE(
        ValuesNear(r, o + 7, (r_ros * c.body * Vec(s + 7)).transpose(), kOracleTolerance, "accel"));
  }

  const v1::ConversionInfo& info = response.conversion();
  EXPECT_EQ(info.from(), kPx4Imu);
  EXPECT_EQ(info.to(), kRosImuWorld);
  EXPECT_EQ(info.input_width(), 10u);
  EXPECT_EQ(info.output_width(), 10u);
  EXPECT_THAT(info.input_value_names(), ElementsAre("w", "x", "y", "z", "gyro.x", "gyro.y",
                                                    "gyro.z", "accel.x", "accel.y", "accel.z"));
  EXPECT_THAT(info.output_value_names(), ::testing::ElementsAreArray(info.input_value_names()));
  ASSERT_EQ(info.input_items_size(), 3);
  const std::array<std::tuple<const char*, v1::ItemKind, uint32_t, uint32_t>, 3> items = {{
      {"orientation", v1::ITEM_KIND_UNSPECIFIED, 0, 4},
      {"gyro", v1::ITEM_KIND_ANGULAR_VELOCITY, 4, 3},
      {"accel", v1::ITEM_KIND_VECTOR, 7, 3},
  }};
  for (int i = 0; i < 3; ++i) {
    for (const auto* list : {&info.input_items(), &info.output_items()}) {
      const v1::RecordItemInfo& item = list->Get(i);
      EXPECT_EQ(item.label(), std::get<0>(items[i]));
      EXPECT_EQ(item.kind(), std::get<1>(items[i]));
      EXPECT_EQ(item.offset(), std::get<2>(items[i]));
      EXPECT_EQ(item.width(), std::get<3>(items[i]));
    }
  }
}

TEST_F(RecordTest, DegreesPerSecondAndTheirCovarianceReexpressedInWorldAxes) {
  // rad/s = deg/s · π/180; the covariance scales by its square and turns by R·C_b.
  constexpr char kFrom[] = "quat+rate=angvel:body:deg+cov:body@ned";
  constexpr char kTo[] = "quat+rate=angvel:world+cov:world@ros";
  SeededRandom rng(/*default_seed=*/82);
  std::vector<double> in;
  std::vector<Eigen::Matrix3d> sigmas;
  for (int i = 0; i < 20; ++i) {
    AppendQuat(&in, rng.RotationWxyz());
    for (int j = 0; j < 3; ++j) in.push_back(rng.Uniform(-200, 200));
    sigmas.push_back(RandomCovariance(rng) * 30);
    AppendRowMajor(&in, sigmas.back());
  }
  v1::ConvertResponse response;
  grpc::Status status = Convert(Request(TextSpec(kFrom), TextSpec(kTo), in), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_THAT(response.conversion().output_value_names(),
              ::testing::IsSupersetOf({"rate.x", "cov1.xx", "cov1.xy", "cov1.zz"}));
  const AxisChange& c = NedToRos();
  const double k = M_PI / 180;
  for (int i = 0; i < 20; ++i) {
    SCOPED_TRACE(absl::StrCat("sample ", i, ", seed ", rng.seed()));
    const double* s = &in[i * 16];
    const Eigen::Matrix3d m = c.world * QuatMatrix(s) * c.body.transpose() * c.body;  // R·C_b
    EXPECT_TRUE(ValuesNear(response.result(), i * 16 + 4, (k * m * Vec(s + 4)).transpose(),
                           kOracleTolerance, "rate"));
    EXPECT_TRUE(ValuesNear(response.result(), i * 16 + 7,
                           (k * k * m * sigmas[i] * m.transpose()).eval(), kOracleTolerance,
                           "cov"));
  }
}

TEST_F(RecordTest, Cov6InALeftHandedFrameFlipsItsCrossTerms) {
  // ros → unity: C_b (FLU → RUF) has det −1, so cov6 maps by blockdiag(C_b, −C_b): the
  // translation–rotation blocks change sign against a plain C_b·Σ·C_bᵀ, the diagonal blocks not.
  SeededRandom rng(/*default_seed=*/83);
  const AxisChange c = Change("ENU", "FLU", "EUN", "RUF");
  ASSERT_NEAR(c.body.determinant(), -1, 1e-15);
  Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Zero();
  m.topLeftCorner<3, 3>() = c.body;
  m.bottomRightCorner<3, 3>() = c.body.determinant() * c.body;
  std::vector<double> in;
  std::vector<Eigen::Matrix<double, 6, 6>> sigmas;
  for (int i = 0; i < 10; ++i) {
    AppendQuat(&in, rng.RotationWxyz());
    Eigen::Matrix<double, 6, 6> a;
    for (int j = 0; j < 36; ++j) a(j / 6, j % 6) = rng.Uniform(-1, 1);
    sigmas.push_back(a * a.transpose());
    AppendRowMajor(&in, sigmas.back());
  }
  v1::ConvertResponse response;
  grpc::Status status = Convert(
      Request(TextSpec("quat+cov6:body@ros"), TextSpec("quat+cov6:body@unity"), in), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.conversion().output_value_names(4 + 3), "cov6_1.x_rx");
  EXPECT_EQ(response.conversion().output_value_names(4 + 35), "cov6_1.rz_rz");
  for (int i = 0; i < 10; ++i) {
    SCOPED_TRACE(absl::StrCat("sample ", i, ", seed ", rng.seed()));
    const double* got = response.result().values().data() + i * 40;
    EXPECT_TRUE(QuatMatrix(got).isApprox(c.world * QuatMatrix(&in[i * 40]) * c.body.transpose(),
                                         kOracleTolerance));
    EXPECT_TRUE(ValuesNear(response.result(), i * 40 + 4, (m * sigmas[i] * m.transpose()).eval(),
                           kOracleTolerance, "cov6"));
  }
}

// ---------------------------------------------------------------------------------------
// Structured specs.
// ---------------------------------------------------------------------------------------

v1::SpecItem* AddItem(v1::StructuredSpec* s, v1::ItemKind kind, v1::ItemAxes axes,
                      const std::string& name = "") {
  v1::SpecItem* item = s->add_items();
  item->set_kind(kind);
  item->set_axes(axes);
  item->set_name(name);
  return item;
}

TEST_F(RecordTest, StructuredRecordEqualsTextRecord) {
  SeededRandom rng(/*default_seed=*/84);
  std::vector<double> in;
  for (int i = 0; i < 30; ++i) {
    AppendQuat(&in, rng.RotationWxyz());
    for (int j = 0; j < 6; ++j) in.push_back(rng.Uniform(-10, 10));
  }
  v1::Spec from;
  v1::StructuredSpec* s = from.mutable_structured();
  s->set_representation(v1::REPRESENTATION_QUATERNION);
  s->set_preset("ned");
  AddItem(s, v1::ITEM_KIND_ANGULAR_VELOCITY, v1::ITEM_AXES_BODY, "gyro");
  AddItem(s, v1::ITEM_KIND_VECTOR, v1::ITEM_AXES_BODY, "accel");
  v1::ConvertResponse response;
  grpc::Status status = Convert(Request(from, TextSpec(kRosImuWorld), in), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.conversion().from(), kPx4Imu);
  EXPECT_TRUE(MatchesReference(response.result(), ConvertInProcess(kPx4Imu, kRosImuWorld, in), 10,
                               false, "structured from"));
}

TEST_F(RecordTest, StructuredRecordWithoutOrientationChangesFrame) {
  // Representation unset with items: positions alone, in world axes, change by C_w.
  v1::Spec from, to;
  AddItem(from.mutable_structured(), v1::ITEM_KIND_VECTOR, v1::ITEM_AXES_WORLD, "p");
  from.mutable_structured()->mutable_triads()->set_world("NED");
  from.mutable_structured()->mutable_triads()->set_body("FRD");
  AddItem(to.mutable_structured(), v1::ITEM_KIND_VECTOR, v1::ITEM_AXES_WORLD, "p");
  to.mutable_structured()->set_preset("ros");
  const std::vector<double> in = {1, 2, 3, -4, 5, -6};
  v1::ConvertResponse response;
  grpc::Status status = Convert(Request(from, to, in), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_THAT(response.conversion().output_value_names(), ElementsAre("p.x", "p.y", "p.z"));
  ASSERT_EQ(response.conversion().input_items_size(), 1);
  EXPECT_EQ(response.conversion().input_items(0).label(), "p");
  EXPECT_EQ(response.conversion().input_items(0).offset(), 0u);
  EXPECT_EQ(response.conversion().to(), "p=vec:world@ros");
  const Eigen::Matrix3d& cw = NedToRos().world;
  EXPECT_TRUE(
      ValuesNear(response.result(), 0, (cw * Vec(&in[0])).transpose(), kOracleTolerance, "p[0]"));
  EXPECT_TRUE(
      ValuesNear(response.result(), 3, (cw * Vec(&in[3])).transpose(), kOracleTolerance, "p[1]"));
}

TEST_F(RecordTest, StructuredItemErrorsNameTheirFieldPath) {
  v1::Spec from, to = TextSpec("quat+vec:body+vec:body@ros");
  v1::StructuredSpec* s = from.mutable_structured();
  s->set_representation(v1::REPRESENTATION_QUATERNION);
  s->set_preset("ned");
  AddItem(s, v1::ITEM_KIND_VECTOR, v1::ITEM_AXES_BODY);
  AddItem(s, v1::ITEM_KIND_VECTOR, v1::ITEM_AXES_UNSPECIFIED);
  v1::ConvertResponse response;
  grpc::Status status = Convert(Request(from, to, {}), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("from.structured.items[1].axes: "));

  s->mutable_items(1)->set_axes(v1::ITEM_AXES_BODY);
  s->mutable_items(0)->set_kind(v1::ITEM_KIND_UNSPECIFIED);
  status = Convert(Request(from, to, {}), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("from.structured.items[0].kind: "));

  // A unit on a vec is refused, as the text `vec:body:deg` is.
  s->mutable_items(0)->set_kind(v1::ITEM_KIND_VECTOR);
  s->mutable_items(0)->set_unit(v1::ANGLE_UNIT_DEGREES);
  status = Convert(Request(from, to, {}), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("from.structured.items[0].unit"));
}

// ---------------------------------------------------------------------------------------
// Describe.
// ---------------------------------------------------------------------------------------

TEST_F(RecordTest, DescribeListsItemKindsAndTheCovarianceTolerance) {
  grpc::ClientContext context;
  SetDeadline(&context);
  v1::DescribeResponse d;
  grpc::Status status = stub_->Describe(&context, v1::DescribeRequest(), &d);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(d.item_kinds_size(), 4);
  struct Want {
    const char* name;
    v1::ItemKind kind;
    uint32_t count;
    bool axial;
  };
  const Want want[] = {{"vec", v1::ITEM_KIND_VECTOR, 3, false},
                       {"angvel", v1::ITEM_KIND_ANGULAR_VELOCITY, 3, true},
                       {"cov", v1::ITEM_KIND_COVARIANCE, 9, false},
                       {"cov6", v1::ITEM_KIND_COVARIANCE6, 36, true}};
  for (int i = 0; i < 4; ++i) {
    const v1::ItemKindInfo& k = d.item_kinds(i);
    SCOPED_TRACE(k.name());
    EXPECT_EQ(k.name(), want[i].name);
    EXPECT_EQ(k.kind(), want[i].kind);
    EXPECT_EQ(k.value_count(), want[i].count);
    EXPECT_EQ(k.component_names_size(), static_cast<int>(want[i].count));
    EXPECT_EQ(k.axial(), want[i].axial);
    EXPECT_FALSE(k.description().empty());
    if (k.kind() == v1::ITEM_KIND_ANGULAR_VELOCITY) {
      EXPECT_THAT(k.options(), ElementsAre("body", "world", "rad", "deg", "derived"));
      EXPECT_TRUE(k.derivable());
    } else {
      EXPECT_THAT(k.options(), ElementsAre("body", "world"));
      EXPECT_FALSE(k.derivable());
    }
  }
  EXPECT_THAT(d.item_kinds(0).component_names(), ElementsAre("x", "y", "z"));
  EXPECT_EQ(d.item_kinds(2).component_names(1), "xy");
  EXPECT_EQ(d.item_kinds(3).component_names(3), "x_rx");
  EXPECT_EQ(d.tolerances().covariance_tolerance(), kCovarianceTolerance);
  EXPECT_GT(d.tolerances().covariance_tolerance(), 0);
  EXPECT_THAT(d.spec_syntax(), HasSubstr("NAME=ITEM"));
}

// ---------------------------------------------------------------------------------------
// Bad samples and bad spec pairs.
// ---------------------------------------------------------------------------------------

TEST_F(RecordTest, BadItemsAreRejectedAndTheirNeighboursConvert) {
  constexpr char kFrom[] = "quat+gyro=angvel:body+g=cov:body@ned";
  constexpr char kTo[] = "quat+gyro=angvel:body+g=cov:body@ros";
  const std::vector<double> good = {1, 0, 0, 0, 0.1, 0.2, 0.3, 2, 0.5, 0, 0.5, 1, 0, 0, 0, 3};
  std::vector<std::vector<double>> samples(6, good);
  samples[1][5] = kNan;        // gyro.y
  samples[2][8] = 0.5 + 1e-3;  // g.xy off g.yx by 3e-4 of the largest entry (3), over 1e-6
  samples[3] = {0.5, 0.5, 0.5, 0.5, 0, 0, 0, 1, 2, 0, 2, 1, 0, 0, 0, 1};  // eigenvalues 3, 1, −1
  samples[4][7] = -1;  // not provided: passes unchanged
  std::vector<double> in;
  for (const auto& s : samples) in.insert(in.end(), s.begin(), s.end());
  v1::ConvertResponse response;
  grpc::Status status = Convert(Request(TextSpec(kFrom), TextSpec(kTo), in), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const v1::BatchResult& r = response.result();
  EXPECT_TRUE(MatchesReference(r, ConvertInProcess(kFrom, kTo, in), 16, false, "bad items"));
  ASSERT_EQ(r.errors_size(), 3);
  EXPECT_EQ(r.errors(0).index(), 1u);
  EXPECT_EQ(r.errors(0).code(), v1::SAMPLE_ERROR_CODE_NON_FINITE);
  EXPECT_THAT(r.errors(0).message(), HasSubstr("value 5 (gyro.y) is nan"));
  EXPECT_EQ(r.errors(1).index(), 2u);
  EXPECT_EQ(r.errors(1).code(), v1::SAMPLE_ERROR_CODE_COVARIANCE_NOT_SYMMETRIC);
  EXPECT_THAT(r.errors(1).message(), HasSubstr("g is not symmetric: g.xy and g.yx"));
  EXPECT_EQ(r.errors(2).index(), 3u);
  EXPECT_EQ(r.errors(2).code(), v1::SAMPLE_ERROR_CODE_COVARIANCE_NOT_POSITIVE_SEMIDEFINITE);
  EXPECT_THAT(r.errors(2).message(),
              HasSubstr("g is not positive semi-definite: its smallest eigenvalue -1 "));
  EXPECT_THAT(r.errors(2).message(), HasSubstr(kFrom));
  // A rejected sample's outputs are all NaN; its neighbours are those of the good sample.
  for (int i : {1, 2, 3}) {
    for (int j = 0; j < 16; ++j) EXPECT_TRUE(std::isnan(r.values(i * 16 + j))) << i << "," << j;
  }
  for (int i : {0, 5}) {
    for (int j = 0; j < 16; ++j) EXPECT_EQ(r.values(i * 16 + j), r.values(j)) << i << "," << j;
  }
  // Not provided: the nine values come back as they went.
  for (int j = 0; j < 9; ++j) EXPECT_EQ(r.values(4 * 16 + 7 + j), samples[4][7 + j]) << j;
}

TEST_F(RecordTest, MismatchedSpecsAreRejectedNamingBothAndTheServerGoesOn) {
  struct Pair {
    const char* from;
    const char* to;
    const char* why;
  };
  const Pair pairs[] = {
      {"quat+vec:body@ned", "quat+angvel:body@ros", "differ at item 2"},
      {"quat+vec:body@ned", "quat+vec:body+vec:body@ros", "list"},
      {"quat+vec:body@ned", "vec:body@ros", "orientation"},
      {"vec:body@ned", "vec:world@ros", "no orientation"},
  };
  for (const Pair& p : pairs) {
    SCOPED_TRACE(absl::StrCat(p.from, " -> ", p.to));
    v1::ConvertResponse response;
    grpc::Status status = Convert(Request(TextSpec(p.from), TextSpec(p.to), {}), &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr(absl::StrCat("'", p.from, "'")));
    EXPECT_THAT(status.error_message(), HasSubstr(absl::StrCat("'", p.to, "'")));
    EXPECT_THAT(status.error_message(), HasSubstr(p.why));
  }
  // On a stream: the stream ends with the same error, the server serves the next call.
  StreamRun run = RunStream(
      stub_.get(), {StreamRequest(1, {1, 0, 0, 0, 1, 2, 3}, {}, pairs[0].from, pairs[0].to)});
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("differ at item 2"));
  v1::ConvertResponse response;
  grpc::Status status =
      Convert(Request(TextSpec(kPx4Imu), TextSpec(kRosImuWorld), {1, 0, 0, 0, 0, 0, 0, 0, 0, -9}),
              &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_NEAR(response.result().values(9), 9, kOracleTolerance);
}

// ---------------------------------------------------------------------------------------
// ConvertStream.
// ---------------------------------------------------------------------------------------

TEST_F(RecordTest, StreamSummaryCountsCovariancesNotProvided) {
  constexpr char kFrom[] = "quat+angvel:body+cov:body@ned";
  constexpr char kTo[] = "quat+angvel:body+cov:body@ros";
  auto sample = [](double first_cov, double w) {
    return std::vector<double>{w, 0, 0, 0, 1, 2, 3, first_cov, 0, 0, 0, 1, 0, 0, 0, 1};
  };
  std::vector<double> a, b;
  for (double c : {-1.0, 1.0, -1.0}) {
    const auto s = sample(c, 1);
    a.insert(a.end(), s.begin(), s.end());
  }
  for (const auto& s : {sample(-1, kNan), sample(-1, 1), sample(2, 1)}) {
    b.insert(b.end(), s.begin(), s.end());  // the NaN sample is rejected: not counted
  }
  StreamRun run = RunStream(
      stub_.get(), {StreamRequest(1, a, {1, 2, 3}, kFrom, kTo), StreamRequest(2, b, {4, 5, 6})});
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), 2u);
  EXPECT_EQ(run.responses[0].summary().covariances_not_provided(), 2);
  EXPECT_EQ(run.responses[1].summary().covariances_not_provided(), 3);
  EXPECT_EQ(run.responses[1].summary().errors(), 1);
  EXPECT_TRUE(MatchesReference(run.responses[0].result(), ConvertInProcess(kFrom, kTo, a), 16,
                               false, "request 1"));
  EXPECT_TRUE(MatchesReference(run.responses[1].result(), ConvertInProcess(kFrom, kTo, b), 16,
                               false, "request 2"));
  EXPECT_EQ(run.responses[0].result().values(7), -1);
}

v1::ConvertStreamRequest WithOptions(v1::ConvertStreamRequest r, bool continuous,
                                     double resample_hz) {
  r.mutable_options()->set_continuous(continuous);
  r.mutable_options()->set_resample_hz(resample_hz);
  return r;
}

TEST_F(RecordTest, ContinuousStreamKeepsTheQuaternionSignAndLeavesItemsAlone) {
  // A turn about world z through 720°, every other input negated: canonical outputs jump in
  // sign, continuous ones do not; the items are converted exactly as without continuity.
  constexpr char kFrom[] = "quat+v=vec:world+w=angvel:body@ned";
  constexpr char kTo[] = "quat+v=vec:world+w=angvel:body@ros";
  std::vector<double> in;
  std::vector<int64_t> t;
  for (int i = 0; i < 72; ++i) {
    const double half = i * 10.0 * M_PI / 180 / 2;
    const double s = i % 2 == 0 ? 1 : -1;
    in.insert(in.end(), {s * std::cos(half), 0, 0, s * std::sin(half), 1.0 * i, 2, 3, 0.1, 0, -1});
    t.push_back(i * 1000);
  }
  StreamRun run =
      RunStream(stub_.get(), {WithOptions(StreamRequest(1, in, t, kFrom, kTo), true, 0)});
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), 1u);
  const v1::BatchResult& r = run.responses[0].result();
  const Reference ref = ConvertInProcess(kFrom, kTo, in);
  ASSERT_EQ(r.values_size(), static_cast<int>(ref.values.size()));
  for (int i = 0; i < 72; ++i) {
    SCOPED_TRACE(absl::StrCat("sample ", i));
    const double* q = r.values().data() + i * 10;
    const double* canonical = &ref.values[i * 10];
    double dot = 0;
    for (int j = 0; j < 4; ++j) dot += q[j] * canonical[j];
    EXPECT_NEAR(std::abs(dot), 1, 1e-12);  // ±the canonical quaternion: the same rotation
    if (i > 0) {
      double step = 0;
      for (int j = 0; j < 4; ++j) step += q[j] * q[j - 10];
      EXPECT_GT(step, 0) << "no sign flip";
    }
    for (int j = 4; j < 10; ++j) EXPECT_NEAR(q[j], canonical[j], kValueTolerance) << j;
  }
  // The turn passes 360°: canonical outputs do flip, so the check above could fail.
  int flips = 0;
  for (int i = 1; i < 72; ++i) {
    double step = 0;
    for (int j = 0; j < 4; ++j) step += ref.values[i * 10 + j] * ref.values[(i - 1) * 10 + j];
    flips += step < 0;
  }
  EXPECT_GT(flips, 0);
}

TEST_F(RecordTest, ResampledStreamLerpsItemsAndSlerpsTheOrientation) {
  // Irregular inputs from t = 0 at 100 Hz: each grid output is the slerp of the bracketing
  // orientations and the lerp of their items, then converted with that rotation (§8).
  constexpr char kFrom[] = "quat+gyro=angvel:body+gc=cov:body+accel=vec:body@ned";
  constexpr char kTo[] = "quat+gyro=angvel:world+gc=cov:world+accel=vec:world@ros";
  constexpr int kWidth = 4 + 3 + 9 + 3;
  SeededRandom rng(/*default_seed=*/85);
  std::vector<double> in;
  std::vector<int64_t> t;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  int64_t now = 0;
  for (int i = 0; i < 40; ++i) {
    // Small steps about random axes: consecutive quaternions stay close (no shorter-arc doubt).
    const auto axis = rng.UnitVector();
    q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(rng.Uniform(0.01, 0.3),
                                                  Eigen::Vector3d(axis[0], axis[1], axis[2]))))
            .normalized();
    in.insert(in.end(), {q.w(), q.x(), q.y(), q.z()});
    for (int j = 0; j < 3; ++j) in.push_back(rng.Uniform(-2, 2));
    AppendRowMajor(&in, RandomCovariance(rng));
    for (int j = 0; j < 3; ++j) in.push_back(rng.Uniform(-15, 15));
    t.push_back(now);
    now += 3'000'000 + 4'000'000 * rng.UniformInt(0, 3);  // 3, 7, 11 or 15 ms
  }
  StreamRun run =
      RunStream(stub_.get(), {WithOptions(StreamRequest(1, in, t, kFrom, kTo), false, 100)});
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), 1u);
  const v1::BatchResult& r = run.responses[0].result();
  const int outputs = static_cast<int>(t.back() / 10'000'000) + 1;
  ASSERT_EQ(static_cast<int>(r.output_count()), outputs);
  ASSERT_EQ(r.values_size(), outputs * kWidth);
  const AxisChange& c = NedToRos();
  size_t i = 0;
  for (int k = 0; k < outputs; ++k) {
    const int64_t grid = r.timestamps_ns(k);
    ASSERT_EQ(grid, k * int64_t{10'000'000});
    while (i + 2 < t.size() && t[i + 1] < grid) ++i;
    const double u = static_cast<double>(grid - t[i]) / static_cast<double>(t[i + 1] - t[i]);
    SCOPED_TRACE(absl::StrCat("grid point ", k, " u=", u, " seed ", rng.seed()));
    ASSERT_TRUE(u >= 0 && u <= 1);
    const double* a = &in[i * kWidth];
    const double* b = &in[(i + 1) * kWidth];
    const Eigen::Quaterniond qa(a[0], a[1], a[2], a[3]), qb(b[0], b[1], b[2], b[3]);
    const Eigen::Matrix3d r_ros = c.world * qa.slerp(u, qb).toRotationMatrix() * c.body.transpose();
    std::vector<double> mix(kWidth);
    for (int j = 0; j < kWidth; ++j) mix[j] = (1 - u) * a[j] + u * b[j];
    const Eigen::Matrix3d m = r_ros * c.body;
    const int o = k * kWidth;
    EXPECT_TRUE(QuatMatrix(r.values().data() + o).isApprox(r_ros, kOracleTolerance));
    EXPECT_TRUE(ValuesNear(r, o + 4, (m * Vec(&mix[4])).transpose(), kOracleTolerance, "gyro"));
    EXPECT_TRUE(
        ValuesNear(r, o + 7, (m * Mat(&mix[7]) * m.transpose()).eval(), kOracleTolerance, "gc"));
    EXPECT_TRUE(ValuesNear(r, o + 16, (m * Vec(&mix[16])).transpose(), kOracleTolerance, "accel"));
  }
}

TEST_F(RecordTest, SpecChangeMidStreamBetweenRecords) {
  constexpr char kEuler[] = "rpy:deg+gyro=angvel:body:deg+accel=vec:world@ros";
  constexpr char kMatrixFrom[] = "matrix+gyro=angvel:body+accel=vec:body@ned";
  SeededRandom rng(/*default_seed=*/86);
  auto batch = [&rng](int n) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) {
      AppendQuat(&v, rng.RotationWxyz());
      for (int j = 0; j < 6; ++j) v.push_back(rng.Uniform(-5, 5));
    }
    return v;
  };
  const std::vector<double> a = batch(8), b = batch(8);
  // The third batch as matrices: the same rotations, row-major, then the items.
  const std::vector<double> c_quat = batch(8);
  std::vector<double> c;
  for (int i = 0; i < 8; ++i) {
    AppendRowMajor(&c, QuatMatrix(&c_quat[i * 10]));
    c.insert(c.end(), c_quat.begin() + i * 10 + 4, c_quat.begin() + i * 10 + 10);
  }
  // The third request's `from` comes structured: kMatrixFrom field by field.
  v1::ConvertStreamRequest third = StreamRequest(3, c, {17, 18, 19, 20, 21, 22, 23, 24});
  v1::StructuredSpec* s = third.mutable_from()->mutable_structured();
  s->set_representation(v1::REPRESENTATION_MATRIX);
  s->set_preset("ned");
  AddItem(s, v1::ITEM_KIND_ANGULAR_VELOCITY, v1::ITEM_AXES_BODY, "gyro");
  AddItem(s, v1::ITEM_KIND_VECTOR, v1::ITEM_AXES_BODY, "accel");
  StreamRun run = RunStream(
      stub_.get(), {StreamRequest(1, a, {1, 2, 3, 4, 5, 6, 7, 8}, kPx4Imu, kRosImuWorld),
                    StreamRequest(2, b, {9, 10, 11, 12, 13, 14, 15, 16}, "", kEuler), third});
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), 3u);
  EXPECT_EQ(run.responses[2].conversion().from(), kMatrixFrom);
  EXPECT_EQ(run.responses[0].conversion().to(), kRosImuWorld);
  EXPECT_TRUE(MatchesReference(run.responses[0].result(),
                               ConvertInProcess(kPx4Imu, kRosImuWorld, a), 10, false, "request 1"));
  ASSERT_TRUE(run.responses[1].has_conversion());
  EXPECT_THAT(run.responses[1].conversion().output_value_names(),
              ElementsAre("roll", "pitch", "yaw", "gyro.x", "gyro.y", "gyro.z", "accel.x",
                          "accel.y", "accel.z"));
  EXPECT_TRUE(MatchesReference(run.responses[1].result(), ConvertInProcess(kPx4Imu, kEuler, b), 9,
                               true, "request 2"));
  ASSERT_TRUE(run.responses[2].has_conversion());
  EXPECT_EQ(run.responses[2].conversion().input_width(), 15u);
  EXPECT_TRUE(MatchesReference(run.responses[2].result(), ConvertInProcess(kMatrixFrom, kEuler, c),
                               9, true, "request 3"));
  // The matrix batch means what the quaternion batch would: the same outputs.
  const Reference same = ConvertInProcess(kPx4Imu, kEuler, c_quat);
  for (int j = 0; j < 72; ++j) {
    EXPECT_NEAR(run.responses[2].result().values(j), same.values[j], 1e-9) << j;
  }
}

// ---------------------------------------------------------------------------------------
// The real PX4 log: attitude and IMU joined by time, converted to ROS, checked by physics.
// ---------------------------------------------------------------------------------------

// A CSV with a header, as numbers; `columns` picks the fields by name, in that order.
struct Table {
  std::vector<int64_t> time_us;
  std::vector<std::vector<double>> rows;
};

Table ReadTable(const std::string& path, const std::vector<std::string>& columns) {
  Table t;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = absl::StrSplit(line, ',');
  std::vector<size_t> index;
  for (const std::string& c : columns) {
    const auto it = std::find(header.begin(), header.end(), c);
    EXPECT_NE(it, header.end()) << path << ": no column " << c;
    index.push_back(static_cast<size_t>(it - header.begin()));
  }
  while (std::getline(in, line)) {
    const std::vector<absl::string_view> f = absl::StrSplit(line, ',');
    int64_t time;
    if (f.size() != header.size() || !absl::SimpleAtoi(f[0], &time)) {
      ADD_FAILURE() << path << ": malformed row " << line;
      break;
    }
    std::vector<double> row;
    for (size_t i : index) {
      double v;
      EXPECT_TRUE(absl::SimpleAtod(f[i], &v)) << f[i];
      row.push_back(v);
    }
    t.time_us.push_back(time);
    t.rows.push_back(std::move(row));
  }
  return t;
}

// An IMU sample joins the attitude sample nearest in time if it is this close. The attitude
// comes every 8 or 12 ms (nearest within 6 ms) with a few longer gaps; the body turns at
// well under 1 rad/s, so 10 ms of skew tilts one sample's gravity by < 0.1 m/s².
constexpr int64_t kJoinToleranceUs = 10'000;
// Standard gravity; the mean specific force of a flight that starts and ends at rest is g up,
// off by the accelerometer's calibration (a few percent on such a board: the log gives
// 9.70).
constexpr double kGravity = 9.80665;
constexpr double kGravityTolerance = 0.3;
// The mean horizontal specific force: the vehicle's horizontal accelerations average out,
// and a tilt error of the estimator of 0.5° would leave 0.09 m/s².
constexpr double kHorizontalTolerance = 0.1;

TEST_F(RecordTest, Px4FlightSpecificForceInTheEnuWorldIsGravityUp) {
  const std::string dir = ORIENT_TEST_EXAMPLE_DATA;
  const Table att = ReadTable(dir + "/px4_x21_attitude.csv", {"q_w", "q_x", "q_y", "q_z"});
  const Table imu = ReadTable(dir + "/px4_x21_sensor_combined.csv",
                              {"gyro_x_rad_s", "gyro_y_rad_s", "gyro_z_rad_s", "accel_x_m_s2",
                               "accel_y_m_s2", "accel_z_m_s2"});
  ASSERT_EQ(att.rows.size(), 6461u);
  ASSERT_EQ(imu.rows.size(), 17070u);
  std::vector<double> in;
  std::vector<int64_t> t_ns;
  size_t a = 0;
  for (size_t i = 0; i < imu.rows.size(); ++i) {
    const int64_t t = imu.time_us[i];
    while (a + 1 < att.time_us.size() &&
           std::abs(att.time_us[a + 1] - t) <= std::abs(att.time_us[a] - t)) {
      ++a;
    }
    if (std::abs(att.time_us[a] - t) > kJoinToleranceUs) continue;
    in.insert(in.end(), att.rows[a].begin(), att.rows[a].end());
    in.insert(in.end(), imu.rows[i].begin(), imu.rows[i].end());
    t_ns.push_back(t * 1000);
  }
  const size_t n = t_ns.size();
  EXPECT_GT(n, imu.rows.size() * 95 / 100) << "most IMU samples have an attitude";

  std::vector<v1::ConvertStreamRequest> requests;
  constexpr size_t kBatch = 4096;
  for (size_t s = 0; s < n; s += kBatch) {
    const size_t e = std::min(n, s + kBatch);
    requests.push_back(StreamRequest(requests.size() + 1,
                                     std::vector<double>(in.begin() + s * 10, in.begin() + e * 10),
                                     std::vector<int64_t>(t_ns.begin() + s, t_ns.begin() + e),
                                     s == 0 ? kPx4Imu : "", s == 0 ? kRosImuWorld : ""));
  }
  StreamRun run = RunStream(stub_.get(), requests);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.responses.size(), requests.size());
  EXPECT_EQ(run.responses.back().summary().samples_out(), static_cast<int64_t>(n));
  EXPECT_EQ(run.responses.back().summary().errors(), 0);

  const AxisChange& c = NedToRos();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  size_t i = 0;
  for (const v1::ConvertStreamResponse& response : run.responses) {
    const v1::BatchResult& r = response.result();
    for (uint32_t k = 0; k < r.sample_count(); ++k, ++i) {
      const double* s = &in[i * 10];
      const Eigen::Vector3d f(r.values(k * 10 + 7), r.values(k * 10 + 8), r.values(k * 10 + 9));
      // The server's answer, sample by sample, against Eigen: C_w·R_ned·a.
      const Eigen::Vector3d want = c.world * QuatMatrix(s) * Vec(s + 7);
      ASSERT_LT((f - want).norm(), kOracleTolerance * 20) << "sample " << i;
      sum += f;
    }
  }
  ASSERT_EQ(i, n);
  const Eigen::Vector3d mean = sum / static_cast<double>(n);
  EXPECT_NEAR(mean.z(), kGravity, kGravityTolerance) << mean.transpose();
  EXPECT_NEAR(mean.x(), 0, kHorizontalTolerance) << mean.transpose();
  EXPECT_NEAR(mean.y(), 0, kHorizontalTolerance) << mean.transpose();
}

}  // namespace
}  // namespace orient::server_testing

// Unit tests of orient_server_lib's pieces that need no running server: proto ⇄ core
// (proto_convert.h), status mapping, the work queue.
#include <atomic>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/spec.h"
#include "orient/server/convert_call.h"
#include "orient/server/converter_cache.h"
#include "orient/server/proto_convert.h"
#include "orient/server/status_mapping.h"
#include "orient/server/work_queue.h"
#include "tests/server/test_util.h"

namespace orient::server {
namespace {

using ::testing::HasSubstr;

v1::Spec Structured(v1::Representation r) {
  v1::Spec spec;
  spec.mutable_structured()->set_representation(r);
  return spec;
}

TEST(SpecFromProto, EveryEulerAxesAndKindMatchesItsText) {
  for (int axes = v1::EULER_AXES_XYZ; axes <= v1::EULER_AXES_ZYZ; ++axes) {
    for (v1::EulerKind kind : {v1::EULER_KIND_INTRINSIC, v1::EULER_KIND_EXTRINSIC}) {
      v1::Spec spec = Structured(v1::REPRESENTATION_EULER);
      spec.mutable_structured()->set_euler_axes(static_cast<v1::EulerAxes>(axes));
      spec.mutable_structured()->set_euler_kind(kind);
      absl::StatusOr<Spec> parsed = SpecFromProto(spec, "from");
      ASSERT_TRUE(parsed.ok()) << parsed.status();
      std::string letters = v1::EulerAxes_Name(static_cast<v1::EulerAxes>(axes)).substr(11);
      if (kind == v1::EULER_KIND_EXTRINSIC) letters = absl::AsciiStrToLower(letters);
      EXPECT_EQ(FormatSpec(*parsed), absl::StrCat("euler:", letters));
      ASSERT_TRUE(parsed->sequence.has_value());
      EXPECT_EQ(EulerAxesToProto(*parsed->sequence), axes);
      EXPECT_EQ(EulerKindToProto(*parsed->sequence), kind);
    }
  }
}

TEST(SpecFromProto, StructuredEqualsText) {
  struct Case {
    const char* text;
    v1::StructuredSpec structured;
  };
  std::vector<Case> cases(5);
  cases[0].text = "quat:xyzw@ros";
  cases[0].structured.set_representation(v1::REPRESENTATION_QUATERNION);
  cases[0].structured.set_quaternion_order(v1::QUATERNION_ORDER_XYZW);
  cases[0].structured.set_preset("ros");
  cases[1].text = "ypr:deg@NED/FRD";
  cases[1].structured.set_representation(v1::REPRESENTATION_YPR);
  cases[1].structured.set_unit(v1::ANGLE_UNIT_DEGREES);
  cases[1].structured.mutable_triads()->set_world("NED");
  cases[1].structured.mutable_triads()->set_body("FRD");
  cases[2].text = "matrix:colmajor:orthonormalize:passive";
  cases[2].structured.set_representation(v1::REPRESENTATION_MATRIX);
  cases[2].structured.set_matrix_order(v1::MATRIX_ORDER_COL_MAJOR);
  cases[2].structured.set_orthonormalize(true);
  cases[2].structured.set_passive(true);
  cases[3].text = "axisangle:rad";
  cases[3].structured.set_representation(v1::REPRESENTATION_AXIS_ANGLE);
  cases[3].structured.set_unit(v1::ANGLE_UNIT_RADIANS);
  cases[4].text = "mrp";
  cases[4].structured.set_representation(v1::REPRESENTATION_MRP);
  for (const Case& c : cases) {
    v1::Spec text;
    text.set_text(c.text);
    v1::Spec structured;
    *structured.mutable_structured() = c.structured;
    absl::StatusOr<Spec> a = SpecFromProto(text, "from");
    absl::StatusOr<Spec> b = SpecFromProto(structured, "from");
    ASSERT_TRUE(a.ok()) << c.text << ": " << a.status();
    ASSERT_TRUE(b.ok()) << c.text << ": " << b.status();
    EXPECT_EQ(FormatSpec(*a), FormatSpec(*b)) << c.text;
  }
}

TEST(SpecFromProto, ErrorsNameTheFieldOrWord) {
  struct Case {
    v1::Spec spec;
    const char* expected;
  };
  std::vector<Case> cases;
  cases.push_back({v1::Spec(), "to: no spec"});
  {
    v1::Spec s;
    s.set_text("");
    cases.push_back({s, "empty"});
  }
  {
    v1::Spec s;
    s.set_text("rotvec:radians");
    cases.push_back({s, "radians"});
  }
  cases.push_back({Structured(v1::REPRESENTATION_UNSPECIFIED), "to.structured.representation"});
  cases.push_back({Structured(static_cast<v1::Representation>(99)), "99"});
  {
    v1::Spec s = Structured(v1::REPRESENTATION_MATRIX);
    s.mutable_structured()->set_quaternion_order(v1::QUATERNION_ORDER_XYZW);
    cases.push_back({s, "to.structured.quaternion_order"});
  }
  {
    v1::Spec s = Structured(v1::REPRESENTATION_QUATERNION);
    s.mutable_structured()->set_matrix_order(v1::MATRIX_ORDER_COL_MAJOR);
    cases.push_back({s, "to.structured.matrix_order"});
  }
  {
    v1::Spec s = Structured(v1::REPRESENTATION_YPR);
    s.mutable_structured()->set_euler_axes(v1::EULER_AXES_ZYX);
    cases.push_back({s, "euler_kind"});
  }
  {
    v1::Spec s = Structured(v1::REPRESENTATION_QUATERNION);
    s.mutable_structured()->set_preset("ENU/FLU");
    cases.push_back({s, "triads"});
  }
  {
    v1::Spec s = Structured(v1::REPRESENTATION_QUATERNION);
    s.mutable_structured()->set_preset("enu");
    cases.push_back({s, "enu"});
  }
  {
    v1::Spec s = Structured(v1::REPRESENTATION_QUATERNION);
    s.mutable_structured()->mutable_triads()->set_world("ENU");
    s.mutable_structured()->mutable_triads()->set_body("FLX");
    cases.push_back({s, "to.structured.triads.body"});
  }
  for (const Case& c : cases) {
    absl::StatusOr<Spec> parsed = SpecFromProto(c.spec, "to");
    EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument)
        << c.spec.ShortDebugString();
    EXPECT_THAT(std::string(parsed.status().message()), HasSubstr(c.expected))
        << c.spec.ShortDebugString();
  }
}

TEST(RepresentationToProto, CoversEveryRepresentation) {
  for (Representation r : AllRepresentations()) {
    v1::Spec spec = Structured(RepresentationToProto(r));
    if (r == Representation::kEuler) {
      spec.mutable_structured()->set_euler_axes(v1::EULER_AXES_ZXZ);
      spec.mutable_structured()->set_euler_kind(v1::EULER_KIND_INTRINSIC);
    }
    absl::StatusOr<Spec> parsed = SpecFromProto(spec, "from");
    ASSERT_TRUE(parsed.ok()) << RepresentationName(r) << ": " << parsed.status();
    EXPECT_EQ(parsed->representation, r);
  }
}

TEST(SampleErrorCodeToProto, GivesEveryKindItsOwnCode) {
  std::vector<int> codes;
  for (SampleError e : kSampleErrors) {
    const v1::SampleErrorCode code = SampleErrorCodeToProto(e);
    EXPECT_NE(code, v1::SAMPLE_ERROR_CODE_UNSPECIFIED) << SampleErrorName(e);
    codes.push_back(code);
  }
  EXPECT_EQ(codes.size(), static_cast<size_t>(kSampleErrorKinds - 1));
  std::sort(codes.begin(), codes.end());
  EXPECT_EQ(std::unique(codes.begin(), codes.end()), codes.end());
  EXPECT_EQ(SampleErrorCodeToProto(SampleError::kNone), v1::SAMPLE_ERROR_CODE_UNSPECIFIED);
}

TEST(ResultWriter, ReusesTheResultsBuffers) {
  absl::StatusOr<Converter> c = Converter::Create("quat", "ypr");
  ASSERT_TRUE(c.ok()) << c.status();
  v1::BatchResult result;
  BatchReport report;
  const std::vector<double> q = server_testing::RandomQuaternions(1000, 1);
  {
    ResultWriter sink(&result);
    ASSERT_TRUE(c->Convert(q, {}, &sink, &report).ok());
  }
  const double* data = result.values().data();
  const int capacity = result.values().Capacity();
  ResultWriter sink(&result);
  ASSERT_TRUE(c->Convert(absl::MakeConstSpan(q).subspan(0, 400), {}, &sink, &report).ok());
  FinishResult(*c, report, &result);
  EXPECT_EQ(result.values().data(), data);
  EXPECT_EQ(result.values().Capacity(), capacity);
  EXPECT_EQ(result.sample_count(), 100u);
  EXPECT_EQ(result.output_count(), 100u);
  EXPECT_EQ(result.gimbal_lock_size(), 100);  // ypr carries a flag per sample
  EXPECT_EQ(result.values_size(), 300);
}

TEST(ConvertCall, ResultOverTheMessageLimitIsResourceExhausted) {
  ServiceOptions options;
  options.max_message_bytes = 8 * 1024;
  ConverterCache cache(4);
  v1::ConvertRequest request;
  request.mutable_from()->set_text("quat");
  request.mutable_to()->set_text("matrix");
  const std::vector<double> q = server_testing::RandomQuaternions(200, 2);  // 6.4 KB in
  request.mutable_batch()->mutable_values()->Add(q.begin(), q.end());
  v1::ConvertResponse response;
  ConversionSummary counts;
  absl::Status s = ConvertCall(request, options, &cache, &response, &counts);  // 14.4 KB out
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(s.message()), HasSubstr("max_message_bytes"));
}

TEST(ConvertCall, CountsTheBatchAndPrefixesItsFieldPath) {
  ServiceOptions options;
  ConverterCache cache(4);
  v1::ConvertRequest request;
  request.mutable_from()->set_text("quat");
  request.mutable_to()->set_text("ypr:deg");
  request.set_source_id("imu0");
  for (double v : {1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0}) request.mutable_batch()->add_values(v);
  v1::ConvertResponse response;
  ConversionSummary counts;
  ASSERT_TRUE(ConvertCall(request, options, &cache, &response, &counts).ok());
  EXPECT_EQ(counts.samples_in, 3);
  EXPECT_EQ(counts.errors(), 1);
  EXPECT_EQ(counts.errors_by_kind[static_cast<int>(SampleError::kQuaternionNormTooSmall)], 1);
  EXPECT_EQ(response.conversion().to(), "ypr:deg");
  EXPECT_EQ(response.source_id(), "imu0");
  ASSERT_EQ(response.result().errors_size(), 1);
  EXPECT_EQ(response.result().errors(0).index(), 1u);

  request.mutable_batch()->add_values(1);  // 13 values
  absl::Status s = ConvertCall(request, options, &cache, &response, &counts);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()),
              HasSubstr("batch.values: 13 values are not a whole number of samples of 4"));
}

TEST(ConverterCache, GivesTheSameConverterForTheSameSpecsAndStaysBounded) {
  ConverterCache cache(2);
  auto spec = [](const char* text) {
    v1::Spec s;
    s.set_text(text);
    return s;
  };
  absl::StatusOr<std::shared_ptr<const ConverterCache::Entry>> a =
      cache.Get(spec("quat@ned"), spec("ypr:deg@ros"));
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ((*a)->info.from(), "quat@ned");
  EXPECT_EQ((*a)->info.to(), "ypr:deg@ros");
  EXPECT_EQ((*a)->converter.output_width(), 3);
  absl::StatusOr<std::shared_ptr<const ConverterCache::Entry>> again =
      cache.Get(spec("quat@ned"), spec("ypr:deg@ros"));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(a->get(), again->get());
  // The sides are part of the key: swapped specs are another converter.
  ASSERT_TRUE(cache.Get(spec("ypr:deg@ros"), spec("quat@ned")).ok());
  ASSERT_TRUE(cache.Get(spec("quat"), spec("matrix")).ok());
  EXPECT_EQ(cache.size(), 2u);  // the least recently used went first
  absl::StatusOr<std::shared_ptr<const ConverterCache::Entry>> evicted =
      cache.Get(spec("quat@ned"), spec("ypr:deg@ros"));
  ASSERT_TRUE(evicted.ok());
  EXPECT_NE(a->get(), evicted->get());
  // Bad specs are refused with the field, and not kept.
  absl::StatusOr<std::shared_ptr<const ConverterCache::Entry>> bad =
      cache.Get(spec("quat"), spec("ypr:degs"));
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr("to: spec 'ypr:degs'"));
  EXPECT_EQ(cache.size(), 2u);
}

TEST(ToGrpcStatus, KeepsCodeAndMessage) {
  EXPECT_TRUE(ToGrpcStatus(absl::OkStatus()).ok());
  grpc::Status s = ToGrpcStatus(absl::InvalidArgumentError("from: unknown option 'degs'"));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "from: unknown option 'degs'");
  EXPECT_EQ(ToGrpcStatus(absl::UnavailableError("x")).error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(ToGrpcStatus(absl::ResourceExhaustedError("x")).error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(ToGrpcStatus(absl::Status(static_cast<absl::StatusCode>(42), "odd")).error_code(),
            grpc::StatusCode::UNKNOWN);
}

TEST(WorkQueue, RunsEveryTaskInOrderOnOneThread) {
  std::vector<int> ran;
  {
    WorkQueue queue(1);
    for (int i = 0; i < 100; ++i) queue.Post([&ran, i] { ran.push_back(i); });
  }  // the destructor runs what is queued, then joins
  ASSERT_EQ(ran.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(ran[i], i);
}

TEST(WorkQueue, RunsEveryTaskOnManyThreads) {
  std::atomic<int> count{0};
  {
    WorkQueue queue(4);
    EXPECT_EQ(queue.size(), 4);
    for (int i = 0; i < 1000; ++i) queue.Post([&count] { count.fetch_add(1); });
  }
  EXPECT_EQ(count.load(), 1000);
}

}  // namespace
}  // namespace orient::server

#include "orient/server/proto_convert.h"

#include <algorithm>
#include <optional>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "orient/base/status_macros.h"

namespace orient::server {
namespace {

// `field` holding `n` elements for the caller to overwrite, every one. Clear() keeps the
// capacity of earlier batches; unlike Resize, nothing is zeroed only to be overwritten.
template <typename T>
T* SizeForOverwrite(google::protobuf::RepeatedField<T>* field, int n) {
  field->Clear();
  field->Reserve(n);
  field->AddNAlreadyReserved(n);
  return field->mutable_data();
}

// One table per wire enum: core value ⇄ wire value, read in both directions.
template <typename Core, typename Wire>
struct EnumRow {
  Core core;
  Wire wire;
};

constexpr EnumRow<Representation, v1::Representation> kRepresentations[] = {
    {Representation::kQuaternion, v1::REPRESENTATION_QUATERNION},
    {Representation::kEuler, v1::REPRESENTATION_EULER},
    {Representation::kYpr, v1::REPRESENTATION_YPR},
    {Representation::kRpy, v1::REPRESENTATION_RPY},
    {Representation::kMatrix, v1::REPRESENTATION_MATRIX},
    {Representation::kAxisAngle, v1::REPRESENTATION_AXIS_ANGLE},
    {Representation::kRotationVector, v1::REPRESENTATION_ROTATION_VECTOR},
    {Representation::kMrp, v1::REPRESENTATION_MRP},
};
constexpr EnumRow<AngleUnit, v1::AngleUnit> kUnits[] = {
    {AngleUnit::kRadians, v1::ANGLE_UNIT_RADIANS},
    {AngleUnit::kDegrees, v1::ANGLE_UNIT_DEGREES},
};
constexpr EnumRow<QuaternionOrder, v1::QuaternionOrder> kQuaternionOrders[] = {
    {QuaternionOrder::kWxyz, v1::QUATERNION_ORDER_WXYZ},
    {QuaternionOrder::kXyzw, v1::QUATERNION_ORDER_XYZW},
};
constexpr EnumRow<MatrixOrder, v1::MatrixOrder> kMatrixOrders[] = {
    {MatrixOrder::kRowMajor, v1::MATRIX_ORDER_ROW_MAJOR},
    {MatrixOrder::kColMajor, v1::MATRIX_ORDER_COL_MAJOR},
};
constexpr EnumRow<EulerKind, v1::EulerKind> kEulerKinds[] = {
    {EulerKind::kIntrinsic, v1::EULER_KIND_INTRINSIC},
    {EulerKind::kExtrinsic, v1::EULER_KIND_EXTRINSIC},
};
constexpr EnumRow<SampleError, v1::SampleErrorCode> kSampleErrorCodes[] = {
    {SampleError::kNonFinite, v1::SAMPLE_ERROR_CODE_NON_FINITE},
    {SampleError::kQuaternionNormTooSmall, v1::SAMPLE_ERROR_CODE_QUATERNION_NORM_TOO_SMALL},
    {SampleError::kMatrixNotOrthonormal, v1::SAMPLE_ERROR_CODE_MATRIX_NOT_ORTHONORMAL},
    {SampleError::kMatrixReflection, v1::SAMPLE_ERROR_CODE_MATRIX_REFLECTION},
    {SampleError::kMatrixDegenerate, v1::SAMPLE_ERROR_CODE_MATRIX_DEGENERATE},
    {SampleError::kZeroAxis, v1::SAMPLE_ERROR_CODE_ZERO_AXIS},
    {SampleError::kTimestampOutOfOrder, v1::SAMPLE_ERROR_CODE_TIMESTAMP_OUT_OF_ORDER},
    {SampleError::kCovarianceNotSymmetric, v1::SAMPLE_ERROR_CODE_COVARIANCE_NOT_SYMMETRIC},
    {SampleError::kCovarianceNotPositiveSemidefinite,
     v1::SAMPLE_ERROR_CODE_COVARIANCE_NOT_POSITIVE_SEMIDEFINITE},
};
constexpr EnumRow<ItemKind, v1::ItemKind> kItemKinds[] = {
    {ItemKind::kVector, v1::ITEM_KIND_VECTOR},
    {ItemKind::kAngularVelocity, v1::ITEM_KIND_ANGULAR_VELOCITY},
    {ItemKind::kCovariance, v1::ITEM_KIND_COVARIANCE},
    {ItemKind::kCovariance6, v1::ITEM_KIND_COVARIANCE6},
};
constexpr EnumRow<ResampleMethod, v1::ResampleMethod> kResampleMethods[] = {
    {ResampleMethod::kSlerp, v1::RESAMPLE_METHOD_SLERP},
    {ResampleMethod::kMean, v1::RESAMPLE_METHOD_MEAN},
};
constexpr EnumRow<DerivedStatus, v1::DerivedStatus> kDerivedStatuses[] = {
    {DerivedStatus::kNone, v1::DERIVED_STATUS_UNSPECIFIED},
    {DerivedStatus::kCentred, v1::DERIVED_STATUS_CENTRED},
    {DerivedStatus::kOneSided, v1::DERIVED_STATUS_ONE_SIDED},
    {DerivedStatus::kUnavailable, v1::DERIVED_STATUS_UNAVAILABLE},
};
constexpr EnumRow<ItemAxes, v1::ItemAxes> kItemAxes[] = {
    {ItemAxes::kBody, v1::ITEM_AXES_BODY},
    {ItemAxes::kWorld, v1::ITEM_AXES_WORLD},
};
static_assert(std::size(kSampleErrorCodes) == std::size(kSampleErrors),
              "every SampleError has its wire code");

struct AxesRow {
  v1::EulerAxes wire;
  Axis a[3];
};
constexpr AxesRow kAxes[] = {
    {v1::EULER_AXES_XYZ, {Axis::kX, Axis::kY, Axis::kZ}},
    {v1::EULER_AXES_XZY, {Axis::kX, Axis::kZ, Axis::kY}},
    {v1::EULER_AXES_YXZ, {Axis::kY, Axis::kX, Axis::kZ}},
    {v1::EULER_AXES_YZX, {Axis::kY, Axis::kZ, Axis::kX}},
    {v1::EULER_AXES_ZXY, {Axis::kZ, Axis::kX, Axis::kY}},
    {v1::EULER_AXES_ZYX, {Axis::kZ, Axis::kY, Axis::kX}},
    {v1::EULER_AXES_XYX, {Axis::kX, Axis::kY, Axis::kX}},
    {v1::EULER_AXES_XZX, {Axis::kX, Axis::kZ, Axis::kX}},
    {v1::EULER_AXES_YXY, {Axis::kY, Axis::kX, Axis::kY}},
    {v1::EULER_AXES_YZY, {Axis::kY, Axis::kZ, Axis::kY}},
    {v1::EULER_AXES_ZXZ, {Axis::kZ, Axis::kX, Axis::kZ}},
    {v1::EULER_AXES_ZYZ, {Axis::kZ, Axis::kY, Axis::kZ}},
};

// The core value of a wire enum field: nothing for its UNSPECIFIED zero, an error naming the
// field for a value this server does not know.
template <typename Core, typename Wire, size_t N>
absl::Status Decode(const EnumRow<Core, Wire> (&table)[N], Wire wire, absl::string_view field,
                    std::optional<Core>* out) {
  if (static_cast<int>(wire) == 0) return absl::OkStatus();
  for (const auto& row : table) {
    if (row.wire == wire) {
      *out = row.core;
      return absl::OkStatus();
    }
  }
  return absl::InvalidArgumentError(
      absl::StrCat(field, ": ", static_cast<int>(wire), " is not a known value"));
}

}  // namespace

absl::Status WithPath(absl::string_view path, const absl::Status& status) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(path, ".", status.message()));
}

absl::StatusOr<SpecFields> FieldsFromProto(const v1::StructuredSpec& s) {
  SpecFields f;
  ORIENT_RETURN_IF_ERROR(
      Decode(kRepresentations, s.representation(), "representation", &f.representation));
  if (s.euler_axes() != v1::EULER_AXES_UNSPECIFIED) {
    bool known = false;
    for (const AxesRow& row : kAxes) {
      if (row.wire == s.euler_axes()) {
        f.euler_axes = {row.a[0], row.a[1], row.a[2]};
        known = true;
      }
    }
    if (!known) {
      return absl::InvalidArgumentError(
          absl::StrCat("euler_axes: ", static_cast<int>(s.euler_axes()), " is not a known value"));
    }
  }
  ORIENT_RETURN_IF_ERROR(Decode(kEulerKinds, s.euler_kind(), "euler_kind", &f.euler_kind));
  ORIENT_RETURN_IF_ERROR(Decode(kUnits, s.unit(), "unit", &f.unit));
  ORIENT_RETURN_IF_ERROR(
      Decode(kQuaternionOrders, s.quaternion_order(), "quaternion_order", &f.quaternion_order));
  ORIENT_RETURN_IF_ERROR(Decode(kMatrixOrders, s.matrix_order(), "matrix_order", &f.matrix_order));
  f.orthonormalize = s.orthonormalize();
  f.passive = s.passive();
  switch (s.frame_case()) {
    case v1::StructuredSpec::kPreset:
      f.preset = s.preset();
      break;
    case v1::StructuredSpec::kTriads:
      f.triads = SpecFields::Triads{s.triads().world(), s.triads().body()};
      break;
    case v1::StructuredSpec::FRAME_NOT_SET:
      break;
  }
  f.name = s.name();
  for (int i = 0; i < s.items_size(); ++i) {
    const v1::SpecItem& wire = s.items(i);
    ItemFields& item = f.items.emplace_back();
    const std::string path = absl::StrCat("items[", i, "].");
    ORIENT_RETURN_IF_ERROR(Decode(kItemKinds, wire.kind(), path + "kind", &item.kind));
    ORIENT_RETURN_IF_ERROR(Decode(kItemAxes, wire.axes(), path + "axes", &item.axes));
    ORIENT_RETURN_IF_ERROR(Decode(kUnits, wire.unit(), path + "unit", &item.unit));
    item.name = wire.name();
    item.derived = wire.derived();
  }
  return f;
}

absl::StatusOr<Spec> SpecFromProto(const v1::Spec& spec, absl::string_view field) {
  switch (spec.form_case()) {
    case v1::Spec::kText: {
      absl::StatusOr<Spec> parsed = ParseSpec(spec.text());
      if (!parsed.ok()) {
        return absl::Status(parsed.status().code(),
                            absl::StrCat(field, ": ", parsed.status().message()));
      }
      return parsed;
    }
    case v1::Spec::kStructured: {
      const std::string path = absl::StrCat(field, ".structured");
      absl::StatusOr<SpecFields> fields = FieldsFromProto(spec.structured());
      if (!fields.ok()) return WithPath(path, fields.status());
      absl::StatusOr<Spec> built = BuildSpec(*fields);
      if (!built.ok()) return WithPath(path, built.status());
      return built;
    }
    case v1::Spec::FORM_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError(
      absl::StrCat(field, ": no spec: set text (e.g. \"quat\", \"ypr:deg@ned\") or structured"));
}

v1::ItemKind ItemKindToProto(ItemKind kind) {
  for (const auto& row : kItemKinds) {
    if (row.core == kind) return row.wire;
  }
  return v1::ITEM_KIND_UNSPECIFIED;
}

namespace {

void FillItems(const Spec& spec, google::protobuf::RepeatedPtrField<v1::RecordItemInfo>* out) {
  for (const RecordItem& item : RecordItems(spec)) {
    v1::RecordItemInfo* info = out->Add();
    info->set_label(item.label);
    info->set_kind(item.kind ? ItemKindToProto(*item.kind) : v1::ITEM_KIND_UNSPECIFIED);
    info->set_offset(static_cast<uint32_t>(item.offset));
    info->set_width(static_cast<uint32_t>(item.width));
  }
}

}  // namespace

void FillConversionInfo(const Converter& converter, v1::ConversionInfo* info) {
  info->set_from(converter.from_text());
  info->set_to(converter.to_text());
  info->set_input_width(converter.input_width());
  info->set_output_width(converter.output_width());
  info->mutable_input_value_names()->Assign(converter.input_value_names().begin(),
                                            converter.input_value_names().end());
  info->mutable_output_value_names()->Assign(converter.output_value_names().begin(),
                                             converter.output_value_names().end());
  FillItems(converter.from(), info->mutable_input_items());
  FillItems(converter.to(), info->mutable_output_items());
}

v1::Representation RepresentationToProto(Representation r) {
  for (const auto& row : kRepresentations) {
    if (row.core == r) return row.wire;
  }
  return v1::REPRESENTATION_UNSPECIFIED;
}

v1::EulerAxes EulerAxesToProto(const EulerSequence& sequence) {
  for (const AxesRow& row : kAxes) {
    if (row.a[0] == sequence.axis(0) && row.a[1] == sequence.axis(1) &&
        row.a[2] == sequence.axis(2)) {
      return row.wire;
    }
  }
  return v1::EULER_AXES_UNSPECIFIED;
}

v1::EulerKind EulerKindToProto(const EulerSequence& sequence) {
  return sequence.intrinsic() ? v1::EULER_KIND_INTRINSIC : v1::EULER_KIND_EXTRINSIC;
}

v1::SampleErrorCode SampleErrorCodeToProto(SampleError error) {
  for (const auto& row : kSampleErrorCodes) {
    if (row.core == error) return row.wire;
  }
  return v1::SAMPLE_ERROR_CODE_UNSPECIFIED;  // kNone
}

absl::StatusOr<StreamOptions> StreamOptionsFromProto(const v1::StreamOptions& options) {
  StreamOptions o;
  o.continuous = options.continuous();
  o.resample_hz = options.resample_hz();
  o.max_gap_ns = options.max_gap_ns();
  std::optional<ResampleMethod> method;
  ORIENT_RETURN_IF_ERROR(WithPath(
      "options", Decode(kResampleMethods, options.resample_method(), "resample_method", &method)));
  if (method) o.resample_method = *method;
  absl::Status valid = ValidateStreamOptions(o);
  if (!valid.ok()) return WithPath("options", valid);
  return o;
}

absl::StatusOr<DetectSetup> DetectOptionsFromProto(const v1::DetectOptions& o) {
  DetectSetup s;
  std::optional<Representation> r;
  ORIENT_RETURN_IF_ERROR(
      Decode(kRepresentations, o.representation(), "options.representation", &r));
  s.options.representation = r;
  if (r.has_value()) {
    s.value_count = InfoOf(*r).value_count;
    if (o.value_count() != 0 && static_cast<int>(o.value_count()) != s.value_count) {
      return absl::InvalidArgumentError(absl::StrCat("options.value_count: ", o.value_count(),
                                                     " values, but ", InfoOf(*r).name, " holds ",
                                                     s.value_count));
    }
  } else if (o.value_count() == 0) {
    return absl::InvalidArgumentError(
        "options: give the representation, or its value_count for auto (every representation "
        "with that many values)");
  } else {
    s.value_count = static_cast<int>(std::min<uint32_t>(o.value_count(), 1 << 20));
  }
  switch (o.accel_unit()) {
    case v1::ACCEL_UNIT_UNSPECIFIED:
    case v1::ACCEL_UNIT_M_S2:
      s.options.accel_unit = AccelUnit::kMetersPerSecond2;
      break;
    case v1::ACCEL_UNIT_G:
      s.options.accel_unit = AccelUnit::kStandardGravity;
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("options.accel_unit: ", o.accel_unit(), " is not a known value"));
  }
  s.options.accel_sign = o.accel_sign() == 0 ? 1 : o.accel_sign();
  if (o.gyro_unit() == v1::ANGLE_UNIT_DEGREES) {
    s.options.gyro_unit = AngleUnit::kDegrees;
  } else if (o.gyro_unit() != v1::ANGLE_UNIT_UNSPECIFIED &&
             o.gyro_unit() != v1::ANGLE_UNIT_RADIANS) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.gyro_unit: ", o.gyro_unit(), " is not a known value"));
  }
  if (o.pair_tolerance_ns() != 0) s.options.pair_tolerance_ns = o.pair_tolerance_ns();
  return s;
}

void FillDetectResponse(const DetectReport& r, v1::DetectResponse* out) {
  out->Clear();
  constexpr v1::DetectVerdict kVerdicts[] = {
      v1::DETECT_VERDICT_CONFIDENT, v1::DETECT_VERDICT_AMBIGUOUS, v1::DETECT_VERDICT_INSUFFICIENT,
      v1::DETECT_VERDICT_NO_FIT};
  out->set_verdict(kVerdicts[static_cast<int>(r.verdict)]);
  out->set_reason(r.reason);
  for (const DetectCandidate& c : r.candidates) {
    v1::DetectCandidate* w = out->add_candidates();
    w->set_spec(c.spec);
    for (const std::string& e : c.equivalent) w->add_equivalent(e);
    w->set_score(c.score);
    w->set_residual_m_s2(c.residual_m_s2);
    w->set_gravity_m_s2(c.gravity_m_s2);
    w->set_gyro_rms_rad_s(c.gyro_rms_rad_s);
    w->set_world_up(c.world_up);
    for (const std::string& p : c.consistent_presets) w->add_consistent_presets(p);
    for (const std::string& n : c.notes) w->add_notes(n);
  }
  for (const std::string& u : r.undetermined) out->add_undetermined(u);
  out->set_orientation_samples(static_cast<uint64_t>(r.orientation_samples));
  out->set_imu_samples(static_cast<uint64_t>(r.imu_samples));
  out->set_pairs(static_cast<uint64_t>(r.pairs));
  out->set_saturated(static_cast<uint64_t>(r.saturated));
  out->set_rejected(static_cast<uint64_t>(r.rejected));
  out->set_attitude_range_rad(r.attitude_range_rad);
  out->set_pair_tolerance_ns(r.pair_tolerance_ns);
  out->set_readings_tried(static_cast<uint32_t>(r.readings_tried));
}

void FillStreamSummary(const ConversionSummary& from, v1::StreamSummary* summary) {
  summary->Clear();
  summary->set_samples_in(from.samples_in);
  summary->set_samples_out(from.samples_out);
  summary->set_errors(from.errors());
  for (SampleError kind : kSampleErrors) {
    const int64_t n = from.errors_by_kind[static_cast<int>(kind)];
    if (n == 0) continue;
    v1::SampleErrorCount* c = summary->add_errors_by_code();
    c->set_code(SampleErrorCodeToProto(kind));
    c->set_count(n);
  }
  summary->set_gimbal_locked(from.gimbal_locked);
  summary->set_gaps(from.gaps);
  summary->set_skipped_grid_points(from.skipped_grid_points);
  summary->set_covariances_not_provided(from.covariances_not_provided);
  summary->set_derived_one_sided(from.derived_one_sided);
  summary->set_derived_unavailable(from.derived_unavailable);
}

void FillGaps(absl::Span<const Gap> from, google::protobuf::RepeatedPtrField<v1::StreamGap>* gaps) {
  gaps->Clear();
  for (const Gap& g : from) {
    v1::StreamGap* wire = gaps->Add();
    wire->set_from_ns(g.from_ns);
    wire->set_to_ns(g.to_ns);
    wire->set_skipped_grid_points(g.skipped_grid_points);
  }
}

OutputSink::Buffers ResultWriter::Reserve(size_t outputs, int width, bool gimbal_flags,
                                          bool timestamps) {
  const int n = static_cast<int>(outputs);
  result_->Clear();  // keeps every repeated field's capacity
  result_->set_output_count(static_cast<uint32_t>(n));
  Buffers b;
  b.values =
      absl::MakeSpan(SizeForOverwrite(result_->mutable_values(), n * width), outputs * width);
  if (gimbal_flags) {
    b.gimbal_lock = absl::MakeSpan(SizeForOverwrite(result_->mutable_gimbal_lock(), n), outputs);
  }
  if (timestamps) {
    b.timestamps_ns =
        absl::MakeSpan(SizeForOverwrite(result_->mutable_timestamps_ns(), n), outputs);
  }
  return b;
}

absl::Span<DerivedStatus> ResultWriter::ReserveDerived(size_t outputs) {
  derived_.resize(outputs);
  return absl::MakeSpan(derived_);
}

void ResultWriter::Finish() {
  if (derived_.empty()) return;
  auto* field = result_->mutable_derived_status();
  field->Reserve(static_cast<int>(derived_.size()));
  for (DerivedStatus d : derived_) field->Add(kDerivedStatuses[static_cast<int>(d)].wire);
  derived_.clear();
}

v1::ResampleMethod ResampleMethodToProto(ResampleMethod m) {
  for (const auto& row : kResampleMethods) {
    if (row.core == m) return row.wire;
  }
  return v1::RESAMPLE_METHOD_UNSPECIFIED;
}

void FinishResult(const Converter& converter, const BatchReport& report, v1::BatchResult* result) {
  const size_t n = report.input_status.size();
  result->set_sample_count(static_cast<uint32_t>(n));
  if (report.counts.errors() == 0) return;  // most batches have none to list
  for (size_t i = 0; i < n; ++i) {
    const SampleStatus& s = report.input_status[i];
    if (s.ok()) continue;
    v1::SampleError* e = result->add_errors();
    e->set_index(static_cast<uint32_t>(i));
    e->set_code(SampleErrorCodeToProto(s.error));
    e->set_message(std::string(converter.SampleToStatus(s).message()));
  }
}

}  // namespace orient::server

#include "orient/server/proto_convert.h"

#include <algorithm>
#include <string>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/types/span.h"
#include "orient/core/euler.h"
#include "orient/core/frames.h"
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

// `prefix: message`, same code.
absl::Status Prefixed(absl::string_view prefix, const absl::Status& status) {
  return absl::Status(status.code(), absl::StrCat(prefix, ": ", status.message()));
}

absl::StatusOr<Representation> RepresentationFromProto(v1::Representation r,
                                                       absl::string_view field) {
  switch (r) {
    case v1::REPRESENTATION_QUATERNION:
      return Representation::kQuaternion;
    case v1::REPRESENTATION_EULER:
      return Representation::kEuler;
    case v1::REPRESENTATION_YPR:
      return Representation::kYpr;
    case v1::REPRESENTATION_RPY:
      return Representation::kRpy;
    case v1::REPRESENTATION_MATRIX:
      return Representation::kMatrix;
    case v1::REPRESENTATION_AXIS_ANGLE:
      return Representation::kAxisAngle;
    case v1::REPRESENTATION_ROTATION_VECTOR:
      return Representation::kRotationVector;
    case v1::REPRESENTATION_MRP:
      return Representation::kMrp;
    case v1::REPRESENTATION_UNSPECIFIED:
      return absl::InvalidArgumentError(absl::StrCat(
          field, ".representation is REPRESENTATION_UNSPECIFIED: every spec names its "
                 "representation (quat, euler, ypr, rpy, matrix, axisangle, rotvec, mrp)"));
    default:
      break;
  }
  return absl::InvalidArgumentError(
      absl::StrCat(field, ".representation ", static_cast<int>(r), " is not a known value"));
}

// The three axes of a wire EulerAxes, or false for UNSPECIFIED and unknown values.
bool AxesFromProto(v1::EulerAxes axes, Axis out[3]) {
  static constexpr struct {
    v1::EulerAxes wire;
    Axis a[3];
  } kTable[] = {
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
  for (const auto& row : kTable) {
    if (row.wire == axes) {
      for (int i = 0; i < 3; ++i) out[i] = row.a[i];
      return true;
    }
  }
  return false;
}

absl::StatusOr<Spec> FromStructured(const v1::StructuredSpec& s, const std::string& field) {
  Spec spec;
  ORIENT_ASSIGN_OR_RETURN(spec.representation,
                          RepresentationFromProto(s.representation(), field));
  const std::string repr_name(RepresentationName(spec.representation));

  // Euler sequence: both fields or neither; whether it may be given at all is ValidateSpec's
  // rule (required for euler, absent otherwise).
  if (s.euler_axes() != v1::EULER_AXES_UNSPECIFIED ||
      s.euler_kind() != v1::EULER_KIND_UNSPECIFIED) {
    Axis axes[3];
    if (!AxesFromProto(s.euler_axes(), axes)) {
      return absl::InvalidArgumentError(absl::StrCat(
          field, ".euler_axes ", v1::EulerAxes_Name(s.euler_axes()),
          " (", static_cast<int>(s.euler_axes()), ") is not a sequence; set it with euler_kind"));
    }
    if (s.euler_kind() != v1::EULER_KIND_INTRINSIC &&
        s.euler_kind() != v1::EULER_KIND_EXTRINSIC) {
      return absl::InvalidArgumentError(absl::StrCat(
          field, ".euler_kind must be EULER_KIND_INTRINSIC or EULER_KIND_EXTRINSIC with ",
          v1::EulerAxes_Name(s.euler_axes())));
    }
    absl::StatusOr<EulerSequence> seq = EulerSequence::Create(
        axes[0], axes[1], axes[2], s.euler_kind() == v1::EULER_KIND_INTRINSIC);
    if (!seq.ok()) return Prefixed(absl::StrCat(field, ".euler_axes"), seq.status());
    spec.sequence = *seq;
  } else if (spec.representation == Representation::kEuler) {
    return absl::InvalidArgumentError(absl::StrCat(
        field, ": representation euler needs euler_axes and euler_kind (e.g. EULER_AXES_ZYX, "
               "EULER_KIND_INTRINSIC, the text 'euler:ZYX')"));
  }

  // An explicit option on a representation it does not apply to is an error, as a misplaced
  // word is in the text form (the core Spec cannot tell "explicit default" from "unset").
  switch (s.unit()) {
    case v1::ANGLE_UNIT_UNSPECIFIED:
      break;
    case v1::ANGLE_UNIT_RADIANS:
    case v1::ANGLE_UNIT_DEGREES:
      if (!HasAngle(spec.representation)) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ".unit ", v1::AngleUnit_Name(s.unit()), ": representation ",
                         repr_name, " holds no angle; leave unit unspecified"));
      }
      spec.unit = s.unit() == v1::ANGLE_UNIT_DEGREES ? AngleUnit::kDegrees : AngleUnit::kRadians;
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".unit ", static_cast<int>(s.unit()), " is not a known value"));
  }
  switch (s.quaternion_order()) {
    case v1::QUATERNION_ORDER_UNSPECIFIED:
      break;
    case v1::QUATERNION_ORDER_WXYZ:
    case v1::QUATERNION_ORDER_XYZW:
      if (spec.representation != Representation::kQuaternion) {
        return absl::InvalidArgumentError(absl::StrCat(
            field, ".quaternion_order ", v1::QuaternionOrder_Name(s.quaternion_order()),
            " applies to quat only, not ", repr_name));
      }
      spec.quaternion_order = s.quaternion_order() == v1::QUATERNION_ORDER_XYZW
                                  ? QuaternionOrder::kXyzw
                                  : QuaternionOrder::kWxyz;
      break;
    default:
      return absl::InvalidArgumentError(absl::StrCat(
          field, ".quaternion_order ", static_cast<int>(s.quaternion_order()),
          " is not a known value"));
  }
  switch (s.matrix_order()) {
    case v1::MATRIX_ORDER_UNSPECIFIED:
      break;
    case v1::MATRIX_ORDER_ROW_MAJOR:
    case v1::MATRIX_ORDER_COL_MAJOR:
      if (spec.representation != Representation::kMatrix) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ".matrix_order ", v1::MatrixOrder_Name(s.matrix_order()),
                         " applies to matrix only, not ", repr_name));
      }
      spec.matrix_order = s.matrix_order() == v1::MATRIX_ORDER_COL_MAJOR
                              ? MatrixOrder::kColMajor
                              : MatrixOrder::kRowMajor;
      break;
    default:
      return absl::InvalidArgumentError(absl::StrCat(
          field, ".matrix_order ", static_cast<int>(s.matrix_order()), " is not a known value"));
  }
  spec.orthonormalize = s.orthonormalize();
  spec.passive = s.passive();

  switch (s.frame_case()) {
    case v1::StructuredSpec::kPreset: {
      if (absl::StrContains(s.preset(), "/")) {
        return absl::InvalidArgumentError(absl::StrCat(
            field, ".preset '", s.preset(), "' is not a preset name; give triads in triads"));
      }
      absl::StatusOr<Frame> frame = Frame::Parse(s.preset());
      if (!frame.ok()) return Prefixed(absl::StrCat(field, ".preset"), frame.status());
      spec.frame = *std::move(frame);
      break;
    }
    case v1::StructuredSpec::kTriads: {
      absl::StatusOr<Triad> world = Triad::Parse(s.triads().world(), /*world=*/true);
      if (!world.ok()) return Prefixed(absl::StrCat(field, ".triads.world"), world.status());
      absl::StatusOr<Triad> body = Triad::Parse(s.triads().body(), /*world=*/false);
      if (!body.ok()) return Prefixed(absl::StrCat(field, ".triads.body"), body.status());
      absl::StatusOr<Frame> frame = Frame::FromTriads(*world, *body);
      if (!frame.ok()) return Prefixed(absl::StrCat(field, ".triads"), frame.status());
      spec.frame = *std::move(frame);
      break;
    }
    case v1::StructuredSpec::FRAME_NOT_SET:
      break;
  }

  absl::Status valid = ValidateSpec(spec);
  if (!valid.ok()) return Prefixed(field, valid);
  return spec;
}

}  // namespace

absl::StatusOr<Spec> SpecFromProto(const v1::Spec& spec, absl::string_view field) {
  switch (spec.form_case()) {
    case v1::Spec::kText: {
      if (spec.text().empty()) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ": the spec text is empty (e.g. \"quat\", \"ypr:deg@ned\")"));
      }
      absl::StatusOr<Spec> parsed = ParseSpec(spec.text());
      if (!parsed.ok()) return Prefixed(field, parsed.status());
      return parsed;
    }
    case v1::Spec::kStructured:
      return FromStructured(spec.structured(), absl::StrCat(field, ".structured"));
    case v1::Spec::FORM_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError(absl::StrCat(
      field, ": no spec: set text (e.g. \"quat\", \"ypr:deg@ned\") or structured"));
}

absl::StatusOr<Converter> ConverterFromProto(const v1::Spec& from, const v1::Spec& to) {
  ORIENT_ASSIGN_OR_RETURN(Spec from_spec, SpecFromProto(from, "from"));
  ORIENT_ASSIGN_OR_RETURN(Spec to_spec, SpecFromProto(to, "to"));
  return Converter::Create(from_spec, to_spec);
}

void FillConversionInfo(const Converter& converter, v1::ConversionInfo* info) {
  info->set_from(FormatSpec(converter.from()));
  info->set_to(FormatSpec(converter.to()));
  info->set_input_width(converter.input_width());
  info->set_output_width(converter.output_width());
  info->clear_input_value_names();
  for (std::string& name : ValueNames(converter.from())) {
    info->add_input_value_names(std::move(name));
  }
  info->clear_output_value_names();
  for (std::string& name : ValueNames(converter.to())) {
    info->add_output_value_names(std::move(name));
  }
}

v1::Representation RepresentationToProto(Representation r) {
  switch (r) {
    case Representation::kQuaternion:
      return v1::REPRESENTATION_QUATERNION;
    case Representation::kEuler:
      return v1::REPRESENTATION_EULER;
    case Representation::kYpr:
      return v1::REPRESENTATION_YPR;
    case Representation::kRpy:
      return v1::REPRESENTATION_RPY;
    case Representation::kMatrix:
      return v1::REPRESENTATION_MATRIX;
    case Representation::kAxisAngle:
      return v1::REPRESENTATION_AXIS_ANGLE;
    case Representation::kRotationVector:
      return v1::REPRESENTATION_ROTATION_VECTOR;
    case Representation::kMrp:
      return v1::REPRESENTATION_MRP;
  }
  return v1::REPRESENTATION_UNSPECIFIED;
}

v1::EulerAxes EulerAxesToProto(const EulerSequence& sequence) {
  for (int wire = v1::EULER_AXES_XYZ; wire <= v1::EULER_AXES_ZYZ; ++wire) {
    Axis axes[3];
    if (AxesFromProto(static_cast<v1::EulerAxes>(wire), axes) &&
        axes[0] == sequence.axis(0) && axes[1] == sequence.axis(1) &&
        axes[2] == sequence.axis(2)) {
      return static_cast<v1::EulerAxes>(wire);
    }
  }
  return v1::EULER_AXES_UNSPECIFIED;
}

v1::EulerKind EulerKindToProto(const EulerSequence& sequence) {
  return sequence.intrinsic() ? v1::EULER_KIND_INTRINSIC : v1::EULER_KIND_EXTRINSIC;
}

v1::SampleErrorCode SampleErrorCodeToProto(SampleError error) {
  switch (error) {
    case SampleError::kNone:
      return v1::SAMPLE_ERROR_CODE_UNSPECIFIED;
    case SampleError::kNonFinite:
      return v1::SAMPLE_ERROR_CODE_NON_FINITE;
    case SampleError::kQuaternionNormTooSmall:
      return v1::SAMPLE_ERROR_CODE_QUATERNION_NORM_TOO_SMALL;
    case SampleError::kMatrixNotOrthonormal:
      return v1::SAMPLE_ERROR_CODE_MATRIX_NOT_ORTHONORMAL;
    case SampleError::kMatrixReflection:
      return v1::SAMPLE_ERROR_CODE_MATRIX_REFLECTION;
    case SampleError::kMatrixDegenerate:
      return v1::SAMPLE_ERROR_CODE_MATRIX_DEGENERATE;
    case SampleError::kZeroAxis:
      return v1::SAMPLE_ERROR_CODE_ZERO_AXIS;
    case SampleError::kTimestampOutOfOrder:
      return v1::SAMPLE_ERROR_CODE_TIMESTAMP_OUT_OF_ORDER;
    default:
      // A kind this API version has no code for: the message still says what was wrong.
      break;
  }
  return v1::SAMPLE_ERROR_CODE_UNSPECIFIED;
}

bool HasGimbalFlags(Representation r) {
  return r == Representation::kEuler || r == Representation::kYpr || r == Representation::kRpy;
}

absl::StatusOr<StreamOptions> StreamOptionsFromProto(const v1::StreamOptions& options) {
  StreamOptions o;
  o.continuous = options.continuous();
  o.resample_hz = options.resample_hz();
  o.max_gap_ns = options.max_gap_ns();
  absl::Status valid = ValidateStreamOptions(o);
  if (!valid.ok()) return Prefixed("options", valid);
  return o;
}

void FillStreamSummary(const StreamSummary& from, v1::StreamSummary* summary) {
  summary->Clear();
  summary->set_samples_in(from.samples_in);
  summary->set_samples_out(from.samples_out);
  summary->set_errors(from.errors());
  for (int kind = 1; kind < kSampleErrorKinds; ++kind) {
    if (from.errors_by_kind[kind] == 0) continue;
    v1::SampleErrorCount* c = summary->add_errors_by_code();
    c->set_code(SampleErrorCodeToProto(static_cast<SampleError>(kind)));
    c->set_count(from.errors_by_kind[kind]);
  }
  summary->set_gimbal_locked(from.gimbal_locked);
  summary->set_gaps(from.gaps);
  summary->set_skipped_grid_points(from.skipped_grid_points);
}

absl::StatusOr<int> BatchConverter::CheckBatch(const Converter& converter,
                                               const v1::SampleBatch& batch) const {
  const int k = converter.input_width();
  const int value_count = batch.values_size();
  if (k <= 0 || value_count % k != 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "batch.values: %d values are not a whole number of samples of %d (spec %s, values %s)",
        value_count, k, FormatSpec(converter.from()),
        absl::StrJoin(ValueNames(converter.from()), " ")));
  }
  const int n = value_count / k;
  if (n > max_batch_) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "batch: %d samples exceed this server's limit of %d per message (--max_batch); "
        "split the batch",
        n, max_batch_));
  }
  if (batch.timestamps_ns_size() != 0 && batch.timestamps_ns_size() != n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "batch.timestamps_ns: %d timestamps for %d samples; give none or one per sample",
        batch.timestamps_ns_size(), n));
  }
  return n;
}

void BatchConverter::AddErrors(const Converter& converter, int n, v1::BatchResult* result) {
  for (int i = 0; i < n; ++i) {
    const SampleStatus& s = status_[i];
    if (s.ok()) continue;
    v1::SampleError* e = result->add_errors();
    e->set_index(static_cast<uint32_t>(i));
    e->set_code(SampleErrorCodeToProto(s.error));
    e->set_message(std::string(converter.SampleToStatus(s).message()));
    ++errors_;
    ++errors_by_kind_[static_cast<int>(s.error)];
  }
}

absl::Status BatchConverter::CheckResultSize(int n, const v1::BatchResult& result) const {
  // The result can outgrow the request (quat in, matrix out; resampling up). Leave 1 KiB for
  // the envelope.
  const int64_t bytes = static_cast<int64_t>(result.ByteSizeLong());
  if (bytes + 1024 > max_result_bytes_) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "batch: the result of %d samples would be %d bytes, over this server's limit of %d "
        "(--max_message_bytes); send smaller batches",
        n, bytes, max_result_bytes_));
  }
  return absl::OkStatus();
}

absl::Status BatchConverter::ConvertStream(
    StreamConverter* stream, const v1::SampleBatch& batch, v1::BatchResult* result,
    google::protobuf::RepeatedPtrField<v1::StreamGap>* gaps) {
  const Converter& converter = stream->converter();
  ORIENT_ASSIGN_OR_RETURN(const int n, CheckBatch(converter, batch));
  if (stream->options().resample_hz > 0 && n > 0 && batch.timestamps_ns_size() == 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "batch.timestamps_ns: none for %d samples, but the stream resamples "
        "(options.resample_hz %g) and needs one timestamp per sample",
        n, stream->options().resample_hz));
  }
  const absl::Span<const double> values =
      absl::MakeConstSpan(batch.values().data(), batch.values_size());
  const absl::Span<const int64_t> timestamps =
      absl::MakeConstSpan(batch.timestamps_ns().data(), batch.timestamps_ns_size());
  if (stream->options().resample_hz == 0) {
    // One output per input: converted straight into the response, in one pass.
    const int m = converter.output_width();
    result->Clear();  // keeps every repeated field's capacity
    result->set_sample_count(n);
    result->set_output_count(static_cast<uint32_t>(n));
    // Every value is written by ProcessInPlace (ConvertBatch: NaN for a bad sample).
    double* out = SizeForOverwrite(result->mutable_values(), n * m);
    status_.resize(n);  // written by ProcessInPlace
    stream_out_.gaps.clear();
    const int64_t errors_before = stream->summary().errors();
    ORIENT_RETURN_IF_ERROR(stream->ProcessInPlace(values, timestamps, absl::MakeSpan(out, n * m),
                                                  absl::MakeSpan(status_.data(), n),
                                                  &stream_out_.gaps));
    if (HasGimbalFlags(converter.to().representation)) {
      bool* flags = SizeForOverwrite(result->mutable_gimbal_lock(), n);
      for (int i = 0; i < n; ++i) flags[i] = status_[i].ok() && status_[i].gimbal_lock;
    }
    *result->mutable_timestamps_ns() = batch.timestamps_ns();
    // The stream counted this batch's errors: most batches have none to list.
    if (stream->summary().errors() > errors_before) AddErrors(converter, n, result);
  } else {
    ORIENT_RETURN_IF_ERROR(stream->Process(values, timestamps, &stream_out_));
    CopyResampled(stream_out_, converter, n, result);
    AddErrors(converter, n, result);
  }
  gaps->Clear();
  for (const Gap& g : stream_out_.gaps) {
    v1::StreamGap* wire = gaps->Add();
    wire->set_from_ns(g.from_ns);
    wire->set_to_ns(g.to_ns);
    wire->set_skipped_grid_points(g.skipped_grid_points);
  }
  samples_ += n;
  return CheckResultSize(n, *result);
}

void BatchConverter::CopyResampled(const StreamOutput& o, const Converter& converter, int n,
                                   v1::BatchResult* result) {
  const int outputs = o.output_count;
  result->Clear();  // keeps every repeated field's capacity
  result->set_sample_count(n);
  result->set_output_count(static_cast<uint32_t>(outputs));
  result->mutable_values()->Resize(static_cast<int>(o.values.size()), 0.0);
  std::copy(o.values.begin(), o.values.end(), result->mutable_values()->mutable_data());
  if (HasGimbalFlags(converter.to().representation)) {
    result->mutable_gimbal_lock()->Resize(outputs, false);
    bool* flags = result->mutable_gimbal_lock()->mutable_data();
    for (int i = 0; i < outputs; ++i) flags[i] = o.gimbal_lock[i];
  }
  result->mutable_timestamps_ns()->Resize(static_cast<int>(o.timestamps_ns.size()), 0);
  std::copy(o.timestamps_ns.begin(), o.timestamps_ns.end(),
            result->mutable_timestamps_ns()->mutable_data());
  status_.assign(o.input_status.begin(), o.input_status.end());
}

absl::Status BatchConverter::Convert(const Converter& converter, const v1::SampleBatch& batch,
                                     v1::BatchResult* result) {
  const int m = converter.output_width();
  ORIENT_ASSIGN_OR_RETURN(const int n, CheckBatch(converter, batch));
  const int value_count = batch.values_size();

  // Clear() keeps the capacity of every repeated field (and the cleared SampleError objects),
  // so a stream's later batches reuse the memory of its earlier ones.
  result->Clear();
  result->set_sample_count(n);
  result->set_output_count(static_cast<uint32_t>(n));
  // ConvertBatch writes every value (NaN for a bad sample) and every status.
  double* out = SizeForOverwrite(result->mutable_values(), n * m);
  status_.resize(n);
  ORIENT_RETURN_IF_ERROR(converter.ConvertBatch(
      absl::MakeConstSpan(batch.values().data(), value_count), absl::MakeSpan(out, n * m),
      absl::MakeSpan(status_.data(), n)));

  if (HasGimbalFlags(converter.to().representation)) {
    bool* gimbal = SizeForOverwrite(result->mutable_gimbal_lock(), n);
    for (int i = 0; i < n; ++i) gimbal[i] = status_[i].gimbal_lock;
  }
  AddErrors(converter, n, result);
  *result->mutable_timestamps_ns() = batch.timestamps_ns();
  samples_ += n;
  return CheckResultSize(n, *result);
}

}  // namespace orient::server

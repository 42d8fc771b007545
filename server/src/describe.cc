#include "orient/server/describe.h"

#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "orient/core/euler.h"
#include "orient/core/frames.h"
#include "orient/core/output.h"
#include "orient/core/quaternion.h"
#include "orient/core/rotation_matrix.h"
#include "orient/core/spec_catalog.h"
#include "orient/core/stream.h"
#include "orient/server/proto_convert.h"

#ifndef ORIENT_VERSION
#define ORIENT_VERSION "unknown"
#endif

namespace orient::server {
namespace {

void AddRepresentations(v1::DescribeResponse* d) {
  for (const RepresentationInfo& r : RepresentationCatalog()) {
    v1::RepresentationInfo* info = d->add_representations();
    info->set_name(r.name);
    info->set_representation(RepresentationToProto(r.representation));
    info->set_value_count(static_cast<uint32_t>(r.value_count));
    for (absl::string_view name : absl::StrSplit(r.value_names, ' ')) {
      info->add_value_names(std::string(name));
    }
    info->set_holds_angle(r.holds_angle);
    for (const OptionInfo* o : OptionsFor(r.representation)) info->add_options(o->word);
    info->set_description(r.description);
  }
}

void AddSequences(v1::DescribeResponse* d) {
  for (bool intrinsic : {true, false}) {
    for (const EulerSequence& s : EulerSequence::All(intrinsic)) {
      v1::EulerSequenceInfo* info = d->add_sequences();
      info->set_text(s.ToString());
      info->set_axes(EulerAxesToProto(s));
      info->set_kind(EulerKindToProto(s));
      info->set_proper(s.proper());
      info->set_formula(s.Formula());
      info->set_middle_angle_range(s.MiddleAngleRange());
    }
  }
}

void AddOptions(v1::DescribeResponse* d) {
  for (const OptionInfo& o : OptionCatalog()) {
    v1::OptionInfo* info = d->add_options();
    info->set_name(o.word);
    info->set_is_default(o.is_default);
    for (const OptionInfo* other : ConflictsOf(o)) info->add_conflicts_with(other->word);
    info->set_description(o.description);
    for (Representation r : AllRepresentations()) {
      if (OptionApplies(o, r)) info->add_applies_to(std::string(RepresentationName(r)));
    }
    if (o.group == OptionGroup::kUnit) {
      v1::UnitInfo* unit = d->add_units();
      unit->set_name(o.word);
      unit->set_unit(static_cast<AngleUnit>(o.value) == AngleUnit::kDegrees
                         ? v1::ANGLE_UNIT_DEGREES
                         : v1::ANGLE_UNIT_RADIANS);
      unit->set_is_default(o.is_default);
    }
  }
}

void AddFrames(v1::DescribeResponse* d) {
  for (const FrameLetterInfo& l : FrameLetters()) {
    v1::FrameLetterInfo* info = d->add_frame_letters();
    info->set_letter(std::string(1, l.letter));
    info->set_meaning(l.meaning);
    info->set_world_only(l.world_only);
  }
  for (const PresetInfo& p : Presets()) {
    v1::PresetInfo* info = d->add_presets();
    info->set_name(p.name);
    info->set_world(p.world);
    info->set_body(p.body);
    info->set_used_by(p.used_by);
  }
}

void AddItemKinds(v1::DescribeResponse* d) {
  for (const ItemKindInfo& k : ItemKindCatalog()) {
    v1::ItemKindInfo* info = d->add_item_kinds();
    info->set_name(k.name);
    info->set_kind(ItemKindToProto(k.kind));
    info->set_value_count(static_cast<uint32_t>(k.value_count));
    for (const std::string& c : ItemComponentNames(k.kind)) info->add_component_names(c);
    for (const ItemAxesInfo& a : ItemAxesCatalog()) info->add_options(a.word);
    if (k.takes_unit) {
      for (const OptionInfo& o : OptionCatalog()) {
        if (o.group == OptionGroup::kUnit) info->add_options(o.word);
      }
    }
    if (k.derivable) info->add_options(kDerivedWord);
    info->set_axial(k.axial);
    info->set_description(k.description);
    info->set_derivable(k.derivable);
  }
  for (const ResampleMethodInfo& m : ResampleMethods()) {
    v1::ResampleMethodInfo* info = d->add_resample_methods();
    info->set_name(m.name);
    info->set_method(ResampleMethodToProto(m.method));
    info->set_is_default(m.is_default);
    info->set_description(m.description);
  }
}

}  // namespace

v1::DescribeResponse BuildDescribeResponse(const ServiceOptions& options) {
  v1::DescribeResponse d;
  d.set_server_version(ORIENT_VERSION);
  d.set_api_version("orient.v1");
  d.set_spec_syntax(std::string(SpecSyntax()));
  AddRepresentations(&d);
  AddSequences(&d);
  AddOptions(&d);
  AddFrames(&d);
  AddItemKinds(&d);
  v1::Limits* limits = d.mutable_limits();
  limits->set_max_batch_samples(static_cast<uint32_t>(options.max_batch));
  limits->set_max_detect_samples(static_cast<uint64_t>(options.max_detect_samples));
  limits->set_max_message_bytes(static_cast<uint64_t>(options.max_message_bytes));
  limits->set_max_streams(static_cast<uint32_t>(options.max_streams));
  limits->set_stream_idle_timeout_ms(
      static_cast<uint64_t>(absl::ToInt64Milliseconds(options.stream_idle_timeout)));
  d.mutable_tolerances()->set_min_quaternion_norm(kMinQuaternionNorm);
  d.mutable_tolerances()->set_orthonormal_tolerance(kOrthonormalTolerance);
  d.mutable_tolerances()->set_gimbal_lock_tolerance_rad(kGimbalLockTolerance);
  d.mutable_tolerances()->set_covariance_tolerance(kCovarianceTolerance);
  return d;
}

}  // namespace orient::server

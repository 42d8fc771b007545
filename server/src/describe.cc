#include "orient/server/describe.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "orient/core/convert.h"
#include "orient/core/euler.h"
#include "orient/core/frames.h"
#include "orient/core/quaternion.h"
#include "orient/core/rotation_matrix.h"
#include "orient/core/spec.h"
#include "orient/server/proto_convert.h"

#ifndef ORIENT_VERSION
#define ORIENT_VERSION "unknown"
#endif

namespace orient::server {
namespace {

// One or two sentences per representation, from docs/conventions.md §2–§3.
const char* RepresentationDescription(Representation r) {
  switch (r) {
    case Representation::kQuaternion:
      return "Unit Hamilton quaternion (ij = k), w = cos(angle/2), (x, y, z) = sin(angle/2)*axis. "
             "Values w x y z by default, x y z w with option xyzw. Output canonical: w >= 0.";
    case Representation::kEuler:
      return "Euler / Tait-Bryan angles a1 a2 a3 in the order the sequence names them "
             "(euler:SEQ). UPPERCASE sequence = intrinsic, lowercase = extrinsic, as scipy.";
    case Representation::kYpr:
      return "yaw pitch roll: alias of euler:ZYX (R = Rz(yaw)*Ry(pitch)*Rx(roll)).";
    case Representation::kRpy:
      return "roll pitch yaw: intrinsic ZYX listed roll first (ROS setRPY).";
    case Representation::kMatrix:
      return "3x3 rotation matrix, v_world = M*v_body; row-major r11 r12 r13 r21 ... r33 by "
             "default, column-major with colmajor; orthonormalize accepts the nearest rotation.";
    case Representation::kAxisAngle:
      return "Axis and angle ax ay az angle; the input axis is normalised. Output angle in "
             "[0, pi]; the identity gives axis (1, 0, 0), angle 0.";
    case Representation::kRotationVector:
      return "Rotation vector vx vy vz = axis*angle; output length in [0, pi].";
    case Representation::kMrp:
      return "Modified Rodrigues parameters p1 p2 p3 = axis*tan(angle/4); output |p| <= 1.";
  }
  return "";
}

struct OptionRow {
  const char* name;
  bool is_default;
  const char* conflicts_with;  // "" for none
  const char* description;
};

// The text options of spec.h. Which representations accept each is asked of ParseSpec.
constexpr OptionRow kOptions[] = {
    {"rad", true, "deg", "Angles in radians (the default)."},
    {"deg", false, "rad", "Angles in degrees."},
    {"wxyz", true, "xyzw", "Quaternion values w x y z, scalar first (the default)."},
    {"xyzw", false, "wxyz",
     "Quaternion values x y z w, scalar last (scipy, ROS messages, Eigen's storage, Unity)."},
    {"rowmajor", true, "colmajor", "Matrix values row by row: r11 r12 r13 r21 ... (the default)."},
    {"colmajor", false, "rowmajor", "Matrix values column by column: r11 r21 r31 r12 ..."},
    {"orthonormalize", false, "",
     "Input matrices that are not rotations are replaced by the nearest rotation (SVD, as "
     "scipy's from_matrix) instead of rejected."},
    {"passive", false, "",
     "The values are the inverse rotation R^T (world-to-body) instead of body-to-world."},
};

struct LetterRow {
  const char* letter;
  const char* meaning;
  bool world_only;
};

constexpr LetterRow kLetters[] = {
    {"F", "forward", false},          {"B", "back", false},
    {"L", "left", false},             {"R", "right", false},
    {"U", "up", false},               {"D", "down", false},
    {"N", "north (= forward)", true}, {"S", "south (= back)", true},
    {"E", "east (= right)", true},    {"W", "west (= left)", true},
};

constexpr char kSpecSyntax[] =
    "A spec is REPR[:OPTION]...[@FRAME], e.g. \"quat\", \"quat:xyzw@ros\", "
    "\"euler:ZYX:deg@ned\", \"matrix:colmajor\", \"rotvec@ENU/FLU\". Options in any order, "
    "each at most once; unknown or conflicting words are errors naming the word. FRAME is a "
    "preset name or WORLD/BODY triads (three letters each from F B L R U D; the world may use "
    "N S E W). A frame on one side of a conversion requires one on the other. An orientation "
    "is the rotation R with v_world = R*v_body (active, body-to-world); option passive means "
    "R^T.";

// The example text spec of a representation, to ask the parser about options.
std::string ExampleSpecText(Representation r) {
  std::string text(RepresentationName(r));
  if (r == Representation::kEuler) text += ":ZYX";
  return text;
}

char AxisLetter(Axis a, bool upper) {
  const char c = "xyz"[static_cast<int>(a)];
  return upper ? static_cast<char>(c - 'x' + 'X') : c;
}

// "R = Rz(a1)·Ry(a2)·Rx(a3)" for ZYX; "R = Rz(a3)·Ry(a2)·Rx(a1)" for xyz.
std::string Formula(const EulerSequence& s) {
  std::string out = "R = ";
  for (int k = 0; k < 3; ++k) {
    // Intrinsic: the factors in sequence order; extrinsic: in reverse.
    const int i = s.intrinsic() ? k : 2 - k;
    if (k > 0) out += "*";
    absl::StrAppend(&out, "R", std::string(1, AxisLetter(s.axis(i), false)), "(a", i + 1, ")");
  }
  return out;
}

}  // namespace

v1::DescribeResponse BuildDescribeResponse(const ServiceOptions& options) {
  v1::DescribeResponse d;
  d.set_server_version(ORIENT_VERSION);
  d.set_api_version("orient.v1");
  d.set_spec_syntax(kSpecSyntax);

  for (Representation r : AllRepresentations()) {
    v1::RepresentationInfo* info = d.add_representations();
    info->set_name(std::string(RepresentationName(r)));
    info->set_representation(RepresentationToProto(r));
    info->set_holds_angle(HasAngle(r));
    info->set_description(RepresentationDescription(r));
    absl::StatusOr<Spec> example = ParseSpec(ExampleSpecText(r));
    if (example.ok()) {
      info->set_value_count(ValueCount(*example));
      for (const std::string& name : ValueNames(*example)) info->add_value_names(name);
    }
    for (const OptionRow& o : kOptions) {
      if (ParseSpec(absl::StrCat(ExampleSpecText(r), ":", o.name)).ok()) {
        info->add_options(o.name);
      }
    }
  }

  for (bool intrinsic : {true, false}) {
    for (const EulerSequence& s : EulerSequence::All(intrinsic)) {
      v1::EulerSequenceInfo* info = d.add_sequences();
      info->set_text(s.ToString());
      info->set_axes(EulerAxesToProto(s));
      info->set_kind(EulerKindToProto(s));
      info->set_proper(s.proper());
      info->set_formula(Formula(s));
      info->set_middle_angle_range(s.proper() ? "[0, pi]" : "[-pi/2, pi/2]");
    }
  }

  for (const OptionRow& o : kOptions) {
    v1::OptionInfo* info = d.add_options();
    info->set_name(o.name);
    info->set_is_default(o.is_default);
    if (o.conflicts_with[0] != '\0') info->add_conflicts_with(o.conflicts_with);
    info->set_description(o.description);
    for (Representation r : AllRepresentations()) {
      if (ParseSpec(absl::StrCat(ExampleSpecText(r), ":", o.name)).ok()) {
        info->add_applies_to(std::string(RepresentationName(r)));
      }
    }
  }

  {
    v1::UnitInfo* rad = d.add_units();
    rad->set_name("rad");
    rad->set_unit(v1::ANGLE_UNIT_RADIANS);
    rad->set_is_default(true);
    v1::UnitInfo* deg = d.add_units();
    deg->set_name("deg");
    deg->set_unit(v1::ANGLE_UNIT_DEGREES);
  }

  for (const LetterRow& l : kLetters) {
    v1::FrameLetterInfo* info = d.add_frame_letters();
    info->set_letter(l.letter);
    info->set_meaning(l.meaning);
    info->set_world_only(l.world_only);
  }

  for (const PresetInfo& p : Presets()) {
    v1::PresetInfo* info = d.add_presets();
    info->set_name(p.name);
    info->set_world(p.world);
    info->set_body(p.body);
    info->set_used_by(p.used_by);
  }

  d.mutable_limits()->set_max_batch_samples(static_cast<uint32_t>(options.max_batch));
  d.mutable_limits()->set_max_message_bytes(static_cast<uint64_t>(options.max_message_bytes));
  d.mutable_limits()->set_max_streams(static_cast<uint32_t>(options.max_streams));
  d.mutable_limits()->set_stream_idle_timeout_ms(
      static_cast<uint64_t>(absl::ToInt64Milliseconds(options.stream_idle_timeout)));
  d.mutable_tolerances()->set_min_quaternion_norm(kMinQuaternionNorm);
  d.mutable_tolerances()->set_orthonormal_tolerance(kOrthonormalTolerance);
  d.mutable_tolerances()->set_gimbal_lock_tolerance_rad(kGimbalLockTolerance);
  return d;
}

}  // namespace orient::server

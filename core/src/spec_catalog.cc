#include "orient/core/spec_catalog.h"

#include <iterator>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace orient {
namespace {

constexpr uint16_t Bit(Representation r) { return uint16_t{1} << static_cast<int>(r); }
constexpr uint16_t kAngleReprs = Bit(Representation::kEuler) | Bit(Representation::kYpr) |
                                 Bit(Representation::kRpy) | Bit(Representation::kAxisAngle) |
                                 Bit(Representation::kRotationVector);
constexpr uint16_t kAllReprs = 0xff;

// docs/conventions.md §2–§3, one row per representation, in the order of the enum.
constexpr RepresentationInfo kRepresentations[] = {
    {Representation::kQuaternion, "quat", 4, "w x y z", false, SequenceRule::kNone,
     "Unit Hamilton quaternion (ij = k), w = cos(angle/2), (x, y, z) = sin(angle/2)*axis. "
     "Values w x y z by default, x y z w with option xyzw. Output canonical: w >= 0."},
    {Representation::kEuler, "euler", 3, "a1 a2 a3", true, SequenceRule::kRequired,
     "Euler / Tait-Bryan angles a1 a2 a3 in the order the sequence names them "
     "(euler:SEQ). UPPERCASE sequence = intrinsic, lowercase = extrinsic, as scipy."},
    {Representation::kYpr, "ypr", 3, "yaw pitch roll", true, SequenceRule::kFixedZyx,
     "yaw pitch roll: alias of euler:ZYX (R = Rz(yaw)*Ry(pitch)*Rx(roll))."},
    {Representation::kRpy, "rpy", 3, "roll pitch yaw", true, SequenceRule::kFixedZyx,
     "roll pitch yaw: intrinsic ZYX listed roll first (ROS setRPY)."},
    {Representation::kMatrix, "matrix", 9, "r11 r12 r13 r21 r22 r23 r31 r32 r33", false,
     SequenceRule::kNone,
     "3x3 rotation matrix, v_world = M*v_body; row-major r11 r12 r13 r21 ... r33 by "
     "default, column-major with colmajor; orthonormalize accepts the nearest rotation."},
    {Representation::kAxisAngle, "axisangle", 4, "ax ay az angle", true, SequenceRule::kNone,
     "Axis and angle ax ay az angle; the input axis is normalised. Output angle in "
     "[0, pi]; the identity gives axis (1, 0, 0), angle 0."},
    {Representation::kRotationVector, "rotvec", 3, "vx vy vz", true, SequenceRule::kNone,
     "Rotation vector vx vy vz = axis*angle; output length in [0, pi]."},
    {Representation::kMrp, "mrp", 3, "p1 p2 p3", false, SequenceRule::kNone,
     "Modified Rodrigues parameters p1 p2 p3 = axis*tan(angle/4); output |p| <= 1."},
};

constexpr OptionGroupInfo kGroups[] = {
    {OptionGroup::kUnit, "unit", "unit", kAngleReprs, "it holds no angle"},
    {OptionGroup::kQuaternionOrder, "quaternion order", "quaternion_order",
     Bit(Representation::kQuaternion), "quat only"},
    {OptionGroup::kMatrixOrder, "matrix order", "matrix_order", Bit(Representation::kMatrix),
     "matrix only"},
    {OptionGroup::kOrthonormalize, "orthonormalize", "orthonormalize", Bit(Representation::kMatrix),
     "matrix only"},
    {OptionGroup::kPassive, "passive", "passive", kAllReprs, ""},
};

// In canonical order: the order of the groups, the default first within a group.
constexpr OptionInfo kOptions[] = {
    {"rad", OptionGroup::kUnit, static_cast<uint8_t>(AngleUnit::kRadians), true,
     "Angles in radians (the default)."},
    {"deg", OptionGroup::kUnit, static_cast<uint8_t>(AngleUnit::kDegrees), false,
     "Angles in degrees."},
    {"wxyz", OptionGroup::kQuaternionOrder, static_cast<uint8_t>(QuaternionOrder::kWxyz), true,
     "Quaternion values w x y z, scalar first (the default)."},
    {"xyzw", OptionGroup::kQuaternionOrder, static_cast<uint8_t>(QuaternionOrder::kXyzw), false,
     "Quaternion values x y z w, scalar last (scipy, ROS messages, Eigen's storage, Unity)."},
    {"rowmajor", OptionGroup::kMatrixOrder, static_cast<uint8_t>(MatrixOrder::kRowMajor), true,
     "Matrix values row by row: r11 r12 r13 r21 ... (the default)."},
    {"colmajor", OptionGroup::kMatrixOrder, static_cast<uint8_t>(MatrixOrder::kColMajor), false,
     "Matrix values column by column: r11 r21 r31 r12 ..."},
    {"orthonormalize", OptionGroup::kOrthonormalize, 1, false,
     "Input matrices that are not rotations are replaced by the nearest rotation (SVD, as "
     "scipy's from_matrix) instead of rejected."},
    {"passive", OptionGroup::kPassive, 1, false,
     "The values are the inverse rotation R^T (world-to-body) instead of body-to-world."},
};

constexpr Representation kAll[] = {
    Representation::kQuaternion,
    Representation::kEuler,
    Representation::kYpr,
    Representation::kRpy,
    Representation::kMatrix,
    Representation::kAxisAngle,
    Representation::kRotationVector,
    Representation::kMrp,
};

// The tables are indexed by the enums: a row out of place is a build error.
constexpr bool RowsInEnumOrder() {
  for (size_t i = 0; i < std::size(kRepresentations); ++i) {
    if (static_cast<size_t>(kRepresentations[i].representation) != i) return false;
    if (static_cast<size_t>(kAll[i]) != i) return false;
  }
  for (size_t i = 0; i < std::size(kGroups); ++i) {
    if (static_cast<size_t>(kGroups[i].group) != i) return false;
  }
  return std::size(kRepresentations) == std::size(kAll) &&
         std::size(kAll) == static_cast<size_t>(Representation::kMrp) + 1 &&
         std::size(kGroups) == static_cast<size_t>(OptionGroup::kPassive) + 1;
}
static_assert(RowsInEnumOrder(), "catalogue rows must follow their enums");

// docs/conventions.md §8, one row per item kind, in the order of the enum.
constexpr ItemKindInfo kItemKinds[] = {
    {ItemKind::kVector, "vec", 3, false, false, false, false, "vec",
     "A polar 3-vector x y z (position, velocity, acceleration, specific force, magnetic "
     "field) in the body or world axes: it changes by the axis change C, its unit untouched."},
    {ItemKind::kAngularVelocity, "angvel", 3, true, true, false, true, "angvel",
     "An angular velocity x y z in rad/s (rad, the default) or deg/s (deg), in the body or "
     "world axes: axial, it changes by det(C)*C, so a left-handed frame flips its sign. In a "
     "to spec of a stream, angvel:AXES:derived is computed from the stream's orientations."},
    {ItemKind::kCovariance, "cov", 9, false, false, true, false, "cov",
     "The 3x3 covariance of the vec or angvel just before it (same axes word), 9 values "
     "row-major: C*S*C^T, R*S*R^T when re-expressed, scaled by the square of that item's unit "
     "change. First element -1 (not provided) passes unchanged."},
    {ItemKind::kCovariance6, "cov6", 36, true, false, false, false, "cov6_",
     "A 6x6 covariance in ROS's order x y z rx ry rz, 36 values row-major (PoseWithCovariance, "
     "TwistWithCovariance): translations change like a vec, rotations (rad) like an angvel. "
     "First element -1 (not provided) passes unchanged."},
};

constexpr ItemAxesInfo kItemAxes[] = {
    {ItemAxes::kBody, "body", "Components along the body axes of the spec's frame."},
    {ItemAxes::kWorld, "world", "Components along the world axes of the spec's frame."},
};

constexpr bool ItemRowsInEnumOrder() {
  for (size_t i = 0; i < std::size(kItemKinds); ++i) {
    if (static_cast<size_t>(kItemKinds[i].kind) != i) return false;
  }
  for (size_t i = 0; i < std::size(kItemAxes); ++i) {
    if (static_cast<size_t>(kItemAxes[i].axes) != i) return false;
  }
  return std::size(kItemKinds) == static_cast<size_t>(ItemKind::kCovariance6) + 1 &&
         std::size(kItemAxes) == static_cast<size_t>(ItemAxes::kWorld) + 1;
}
static_assert(ItemRowsInEnumOrder(), "item catalogue rows must follow their enums");

constexpr char kSpecSyntax[] =
    "A spec is a record ITEM[+ITEM]...[@FRAME]: an optional orientation REPR[:OPTION]... "
    "first, then items vec, angvel, cov, cov6 with their axes word (body or world), each "
    "optionally named NAME=ITEM, e.g. \"quat+gyro=angvel:body+accel=vec:body@ned\". "
    "Orientations: \"quat\", \"quat:xyzw@ros\", "
    "\"euler:ZYX:deg@ned\", \"matrix:colmajor\", \"rotvec@ENU/FLU\". Options in any order, "
    "each at most once; unknown or conflicting words are errors naming the word. FRAME is a "
    "preset name or WORLD/BODY triads (three letters each from F B L R U D; the world may use "
    "N S E W). A frame on one side of a conversion requires one on the other. An orientation "
    "is the rotation R with v_world = R*v_body (active, body-to-world); option passive means "
    "R^T.";

}  // namespace

absl::Span<const RepresentationInfo> RepresentationCatalog() { return kRepresentations; }

const RepresentationInfo& InfoOf(Representation r) { return kRepresentations[static_cast<int>(r)]; }

absl::Span<const OptionInfo> OptionCatalog() { return kOptions; }

const OptionGroupInfo& InfoOf(OptionGroup g) { return kGroups[static_cast<int>(g)]; }

const OptionInfo* FindOption(absl::string_view word) {
  for (const OptionInfo& o : kOptions) {
    if (word == o.word) return &o;
  }
  return nullptr;
}

const OptionInfo* FindOption(OptionGroup group, uint8_t value) {
  for (const OptionInfo& o : kOptions) {
    if (o.group == group && o.value == value) return &o;
  }
  return nullptr;
}

bool OptionApplies(const OptionInfo& option, Representation r) {
  return (InfoOf(option.group).applies_to & Bit(r)) != 0;
}

std::vector<const OptionInfo*> OptionsFor(Representation r) {
  std::vector<const OptionInfo*> out;
  for (const OptionInfo& o : kOptions) {
    if (OptionApplies(o, r)) out.push_back(&o);
  }
  return out;
}

std::vector<const OptionInfo*> ConflictsOf(const OptionInfo& option) {
  std::vector<const OptionInfo*> out;
  for (const OptionInfo& o : kOptions) {
    if (o.group == option.group && &o != &option) out.push_back(&o);
  }
  return out;
}

absl::string_view RepresentationName(Representation r) {
  const size_t i = static_cast<size_t>(r);
  return i < std::size(kRepresentations) ? kRepresentations[i].name : "unknown";
}

std::optional<Representation> RepresentationFromName(absl::string_view name) {
  for (const RepresentationInfo& r : kRepresentations) {
    if (name == r.name) return r.representation;
  }
  return std::nullopt;
}

const std::string& RepresentationNames() {
  static const std::string* const kNames = [] {
    std::vector<absl::string_view> names;
    for (const RepresentationInfo& r : kRepresentations) names.push_back(r.name);
    return new std::string(absl::StrJoin(names, ", "));
  }();
  return *kNames;
}

absl::Span<const Representation> AllRepresentations() { return kAll; }

bool HasAngle(Representation r) { return InfoOf(r).holds_angle; }

bool HasGimbalFlags(Representation r) { return InfoOf(r).sequence != SequenceRule::kNone; }

absl::string_view SpecSyntax() { return kSpecSyntax; }

absl::Span<const ItemKindInfo> ItemKindCatalog() { return kItemKinds; }

const ItemKindInfo& InfoOf(ItemKind k) { return kItemKinds[static_cast<int>(k)]; }

std::optional<ItemKind> ItemKindFromName(absl::string_view name) {
  for (const ItemKindInfo& k : kItemKinds) {
    if (name == k.name) return k.kind;
  }
  return std::nullopt;
}

absl::string_view ItemKindName(ItemKind k) {
  const size_t i = static_cast<size_t>(k);
  return i < std::size(kItemKinds) ? kItemKinds[i].name : "unknown";
}

const std::string& ItemKindNames() {
  static const std::string* const kNames = [] {
    std::vector<absl::string_view> names;
    for (const ItemKindInfo& k : kItemKinds) names.push_back(k.name);
    return new std::string(absl::StrJoin(names, ", "));
  }();
  return *kNames;
}

std::vector<std::string> ItemComponentNames(ItemKind k) {
  static constexpr const char* kAxes[] = {"x", "y", "z", "rx", "ry", "rz"};
  std::vector<std::string> names;
  switch (k) {
    case ItemKind::kVector:
    case ItemKind::kAngularVelocity:
      return {"x", "y", "z"};
    case ItemKind::kCovariance:  // xx xy xz yx …: row then column
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) names.push_back(absl::StrCat(kAxes[r], kAxes[c]));
      }
      return names;
    case ItemKind::kCovariance6:  // x_x x_y … rz_rz: the six axis names need a separator
      for (int r = 0; r < 6; ++r) {
        for (int c = 0; c < 6; ++c) names.push_back(absl::StrCat(kAxes[r], "_", kAxes[c]));
      }
      return names;
  }
  return names;
}

absl::Span<const ItemAxesInfo> ItemAxesCatalog() { return kItemAxes; }

std::optional<ItemAxes> ItemAxesFromWord(absl::string_view word) {
  for (const ItemAxesInfo& a : kItemAxes) {
    if (word == a.word) return a.axes;
  }
  return std::nullopt;
}

absl::string_view ItemAxesWord(ItemAxes a) {
  const size_t i = static_cast<size_t>(a);
  return i < std::size(kItemAxes) ? kItemAxes[i].word : "unknown";
}

}  // namespace orient

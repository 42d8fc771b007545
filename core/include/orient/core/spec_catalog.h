// The spec vocabulary: every representation and option a spec may name (docs/conventions.md
// §2), each with its values, default, conflicts and a line of description.
//
//   for (const RepresentationInfo& r : RepresentationCatalog()) { ... }  // quat: 4 values, …
//   OptionsFor(Representation::kQuaternion);  // wxyz, xyzw, passive
//
// The text parser and the structured builder (spec.h), ValidateSpec, their error messages and
// the server's Describe all read these tables and nothing else, so a new representation or
// option is a row here (and, for a representation, its codec in core/src/internal/).
#ifndef ORIENT_CORE_SPEC_CATALOG_H_
#define ORIENT_CORE_SPEC_CATALOG_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace orient {

enum class Representation : uint8_t {
  kQuaternion,
  kEuler,
  kYpr,
  kRpy,
  kMatrix,
  kAxisAngle,
  kRotationVector,
  kMrp,
};

enum class AngleUnit : uint8_t { kRadians, kDegrees };
enum class QuaternionOrder : uint8_t { kWxyz, kXyzw };
enum class MatrixOrder : uint8_t { kRowMajor, kColMajor };

// How a representation takes an Euler sequence.
enum class SequenceRule : uint8_t {
  kNone,      // it holds no Euler angles
  kRequired,  // euler: the sequence is its first option word, `euler:ZYX`
  kFixedZyx,  // ypr, rpy: always intrinsic ZYX; naming a sequence is an error that says so
};

struct RepresentationInfo {
  Representation representation;
  const char* name;         // the text name, "quat"
  int value_count;          // values per sample
  const char* value_names;  // in the default order, space-separated: "w x y z"
  bool holds_angle;         // takes the unit options rad and deg
  SequenceRule sequence;
  const char* description;  // one or two sentences
};

// Options come in groups: a spec holds at most one word of each group, and the words of a
// group exclude each other ("deg" and "rad" conflict).
enum class OptionGroup : uint8_t {
  kUnit,
  kQuaternionOrder,
  kMatrixOrder,
  kOrthonormalize,
  kPassive
};

struct OptionGroupInfo {
  OptionGroup group;
  const char* what;     // for messages: "give one unit"
  const char* field;    // its field in SpecFields (spec.h) and orient.v1 StructuredSpec: "unit"
  uint16_t applies_to;  // a bit per Representation (1 << value)
  const char* applies_text;  // why it does not apply elsewhere: "it holds no angle"
};

struct OptionInfo {
  const char* word;  // as written in a text spec, "deg"
  OptionGroup group;
  // The value it sets: the group's enum (AngleUnit::kDegrees, …) as an integer; 1 for the
  // groups of one word (orthonormalize, passive).
  uint8_t value;
  bool is_default;  // writing it changes nothing ("rad", "wxyz", "rowmajor")
  const char* description;
};

// Every representation, in the order of the enum.
absl::Span<const RepresentationInfo> RepresentationCatalog();
const RepresentationInfo& InfoOf(Representation r);
// Every option, in canonical order: the order FormatSpec prints them in.
absl::Span<const OptionInfo> OptionCatalog();
const OptionGroupInfo& InfoOf(OptionGroup g);

// The option a word names, or null.
const OptionInfo* FindOption(absl::string_view word);
// The option of `group` that sets `value`, or null for a value the group does not have.
const OptionInfo* FindOption(OptionGroup group, uint8_t value);
bool OptionApplies(const OptionInfo& option, Representation r);
// The options `r` accepts, in canonical order.
std::vector<const OptionInfo*> OptionsFor(Representation r);
// The other words of the option's group, which it excludes.
std::vector<const OptionInfo*> ConflictsOf(const OptionInfo& option);

// The text name of a representation ("quat", "euler", …) and back.
absl::string_view RepresentationName(Representation r);
std::optional<Representation> RepresentationFromName(absl::string_view name);
// "quat, euler, ypr, rpy, matrix, axisangle, rotvec, mrp", for messages.
const std::string& RepresentationNames();
// Every representation, in the order of the enum.
absl::Span<const Representation> AllRepresentations();
// True if the representation holds an angle (euler, ypr, rpy, axisangle, rotvec).
bool HasAngle(Representation r);
// True if its outputs carry a gimbal-lock flag per sample (the Euler family, §3).
bool HasGimbalFlags(Representation r);

// ---- record items (docs/conventions.md §8) ----------------------------------------------
// A spec is a record: an optional orientation, then items that change frame with it.

enum class ItemKind : uint8_t {
  kVector,           // vec: a polar 3-vector, components change by C
  kAngularVelocity,  // angvel: an axial 3-vector, by det(C)·C; unit rad/s or deg/s
  kCovariance,       // cov: the 3×3 covariance of the vec or angvel before it
  kCovariance6,      // cov6: a 6×6 covariance, ROS order x y z rx ry rz
};

// Which axes of the frame an item's components are expressed in. Required, no default.
enum class ItemAxes : uint8_t { kBody, kWorld };

struct ItemKindInfo {
  ItemKind kind;
  const char* name;         // the text name, "vec"
  int value_count;          // 3, 3, 9, 36
  bool axial;               // its components map by det(C)·C (angvel, and cov6's rotations)
  bool takes_unit;          // the unit options rad (default) and deg, per second
  bool follows_vector;      // it is the covariance of the item just before it (cov)
  bool derivable;           // a `to` spec may derive it from the stream (angvel:AXES:derived)
  const char* label;        // an unnamed item is LABEL + its count among its kind: "vec1"
  const char* description;  // one or two sentences
};

struct ItemAxesInfo {
  ItemAxes axes;
  const char* word;  // "body"
  const char* description;
};

// Every item kind, in the order of the enum.
absl::Span<const ItemKindInfo> ItemKindCatalog();
const ItemKindInfo& InfoOf(ItemKind k);
std::optional<ItemKind> ItemKindFromName(absl::string_view name);
absl::string_view ItemKindName(ItemKind k);
// "vec, angvel, cov, cov6", for messages.
const std::string& ItemKindNames();
// The names of one item's components, in order: "x y z", "xx xy … zz", "x_x x_y … rz_rz".
std::vector<std::string> ItemComponentNames(ItemKind k);
// The axes words body and world.
absl::Span<const ItemAxesInfo> ItemAxesCatalog();
std::optional<ItemAxes> ItemAxesFromWord(absl::string_view word);
absl::string_view ItemAxesWord(ItemAxes a);
// The word that makes an item derived: computed by a stream from its own orientations and
// timestamps, the one item `to` may hold that `from` lacks (docs/conventions.md §9).
inline constexpr char kDerivedWord[] = "derived";
// The most items a record may hold after its orientation.
inline constexpr int kMaxRecordItems = 16;

// How to read a text spec and the conventions, in a few lines (the server's Describe).
absl::string_view SpecSyntax();

}  // namespace orient

#endif  // ORIENT_CORE_SPEC_CATALOG_H_

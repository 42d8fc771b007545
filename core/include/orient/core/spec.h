// Spec: what a list of numbers means, parsed from and printed to the text form
// ITEM[+ITEM]...[@FRAME] of docs/conventions.md §2 and §8, or built field by field.
//
//   ORIENT_ASSIGN_OR_RETURN(Spec s, ParseSpec("euler:ZYX:deg@ned"));
//   FormatSpec(s) == "euler:ZYX:deg@ned"; ValueCount(s) == 3
//   ParseSpec("quat+gyro=angvel:body+vec:body@ned"): 10 values, w x y z gyro.x … vec1.z
//
// A spec is a record: at most one orientation item, first, REPR[:OPTION]..., then items
// (§8) `vec:AXES`, `angvel:AXES[:rad|deg]`, `cov:AXES`, `cov6:AXES` with AXES = body | world,
// and last, in a stream's `to` only, derived items `angvel:AXES:derived` (§9),
// each optionally named `NAME=ITEM` (letters, digits, _); the frame is written once, at the
// end, for the whole record. An unnamed item is called by its kind and its count among
// items of that kind (vec1, vec2, angvel1, cov1, cov6_1), an unnamed orientation
// "orientation".
//
// The representations, their values and options are the catalogue's (spec_catalog.h):
//   quat       w x y z (default, option `wxyz`) or x y z w (option `xyzw`)
//   euler:SEQ  a1 a2 a3 (SEQ: see euler.h)
//   ypr        yaw pitch roll   = euler:ZYX
//   rpy        roll pitch yaw   = euler:ZYX listed roll first
//   matrix     r11 r12 r13 r21 … r33 (row-major; option `colmajor`)
//   axisangle  ax ay az angle
//   rotvec     vx vy vz (axis · angle)
//   mrp        p1 p2 p3
// Options, in any order, each at most once: `rad` (default) | `deg` on every representation
// holding an angle; `wxyz` | `xyzw` on quat; `rowmajor` | `colmajor` and `orthonormalize`
// on matrix; `passive` (the inverse rotation, world-to-body) on all. The frame is a preset or
// WORLD/BODY triads (frames.h). Unknown, repeated, conflicting and misplaced words are
// errors (kInvalidArgument) whose message quotes the word.
#ifndef ORIENT_CORE_SPEC_H_
#define ORIENT_CORE_SPEC_H_

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "orient/core/euler.h"
#include "orient/core/frames.h"
#include "orient/core/spec_catalog.h"

namespace orient {

// One item of a record after its orientation (docs/conventions.md §8).
struct ItemSpec {
  ItemKind kind = ItemKind::kVector;
  ItemAxes axes = ItemAxes::kBody;
  AngleUnit unit = AngleUnit::kRadians;  // angvel only: rad/s or deg/s
  std::string name;                      // empty: called by kind and count (vec1)
  // `to` only: computed by a stream from its orientations and timestamps (§9), not converted.
  bool derived = false;

  friend bool operator==(const ItemSpec& a, const ItemSpec& b) {
    return a.kind == b.kind && a.axes == b.axes && a.unit == b.unit && a.name == b.name &&
           a.derived == b.derived;
  }
};

// A spec, resolved: every option at its value (default or given). ParseSpec and BuildSpec make
// only valid ones; Converter::Create checks one built by hand (ValidateSpec). The fields up to
// `passive` describe the orientation item; with has_orientation false they keep their
// defaults and the record is its items alone.
struct Spec {
  Representation representation = Representation::kQuaternion;
  std::optional<EulerSequence> sequence;  // required for kEuler, absent otherwise
  AngleUnit unit = AngleUnit::kRadians;   // only kRadians unless HasAngle()
  QuaternionOrder quaternion_order = QuaternionOrder::kWxyz;  // quat only
  MatrixOrder matrix_order = MatrixOrder::kRowMajor;          // matrix only
  bool orthonormalize = false;                                // matrix only
  bool passive = false;
  std::optional<Frame> frame;
  bool has_orientation = true;
  std::string orientation_name;  // empty: "orientation"
  std::vector<ItemSpec> items;   // after the orientation, in order
};

// A record item's fields, as orient.v1 SpecItem carries them; unset differs from default.
struct ItemFields {
  std::optional<ItemKind> kind;  // required
  std::optional<ItemAxes> axes;  // required
  std::optional<AngleUnit> unit;
  std::string name;
  bool derived = false;
};

enum class EulerKind : uint8_t { kIntrinsic, kExtrinsic };

// A spec field by field, as orient.v1 StructuredSpec carries it. Unlike Spec, a field left
// unset differs from one set to its default: `unit = kRadians` on a quat is refused, as the
// text `quat:rad` is.
struct SpecFields {
  // Required, unless `items` is not empty: then unset means a record without an orientation.
  std::optional<Representation> representation;
  std::optional<std::array<Axis, 3>> euler_axes;  // euler only, with euler_kind
  std::optional<EulerKind> euler_kind;
  std::optional<AngleUnit> unit;
  std::optional<QuaternionOrder> quaternion_order;
  std::optional<MatrixOrder> matrix_order;
  bool orthonormalize = false;  // true: the option is given
  bool passive = false;
  // The frame: a preset name, or world and body triads; at most one of the two.
  std::optional<std::string> preset;
  struct Triads {
    std::string world;
    std::string body;
  };
  std::optional<Triads> triads;
  std::string name;               // the orientation item's name
  std::vector<ItemFields> items;  // the items after the orientation
};

// Parses the text form. See the top of this file.
absl::StatusOr<Spec> ParseSpec(absl::string_view text);

// Builds a spec from its fields by the rules of the text form. Errors (kInvalidArgument) start
// with the field's name as SpecFields (and StructuredSpec) spell it, so a caller can prefix
// its own path: "unit: option 'deg' does not apply to quat (it holds no angle)".
absl::StatusOr<Spec> BuildSpec(const SpecFields& fields);

// Prints the canonical text form: default options omitted, the others in the catalogue's
// order (sequence, unit, order, orthonormalize, passive), then the frame.
// ParseSpec(FormatSpec(s)) gives s back.
std::string FormatSpec(const Spec& spec);

// Checks a spec built by hand by the same rules (the messages of the text form).
absl::Status ValidateSpec(const Spec& spec);

// The number of values one sample of this spec holds (4, 3, 9, …; a record's sum).
int ValueCount(const Spec& spec);
// Of those, the orientation's (0 for a record without one).
int OrientationValueCount(const Spec& spec);
// Their names, in order: the orientation's ("w", "x", "y", "z"; "yaw", "pitch", "roll";
// "r11", …), then ITEM.COMPONENT for each item ("gyro.x", "vec1.z", "cov1.xy",
// "cov6_1.rx_ry").
std::vector<std::string> ValueNames(const Spec& spec);

// Where each item of a record lies in one sample's values.
struct RecordItem {
  std::string label;             // the item's name, or its kind and count ("vec1")
  std::optional<ItemKind> kind;  // absent for the orientation
  int offset;                    // its first value's index
  int width;                     // its value count
};
// The orientation (if any) first, then the items, in order.
std::vector<RecordItem> RecordItems(const Spec& spec);

}  // namespace orient

#endif  // ORIENT_CORE_SPEC_H_

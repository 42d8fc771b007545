// Spec: what a list of numbers means, parsed from and printed to the text form
// REPR[:OPTION]...[@FRAME] of docs/conventions.md §2.
//
//   ORIENT_ASSIGN_OR_RETURN(Spec s, ParseSpec("euler:ZYX:deg@ned"));
//   FormatSpec(s) == "euler:ZYX:deg@ned"; ValueCount(s) == 3
//
// Representations and their values, in order:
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

#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "orient/core/euler.h"
#include "orient/core/frames.h"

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

struct Spec {
  Representation representation = Representation::kQuaternion;
  std::optional<EulerSequence> sequence;  // required for kEuler, absent otherwise
  AngleUnit unit = AngleUnit::kRadians;   // only kRadians unless HasAngle()
  QuaternionOrder quaternion_order = QuaternionOrder::kWxyz;  // quat only
  MatrixOrder matrix_order = MatrixOrder::kRowMajor;          // matrix only
  bool orthonormalize = false;                                // matrix only
  bool passive = false;
  std::optional<Frame> frame;
};

// Parses the text form. See the top of this file.
absl::StatusOr<Spec> ParseSpec(absl::string_view text);

// Prints the canonical text form: default options omitted, the others in a fixed order
// (sequence, unit, order, orthonormalize, passive), then the frame. ParseSpec(FormatSpec(s))
// gives s back.
std::string FormatSpec(const Spec& spec);

// Checks a structured spec (as one from the wire) by the same rules as the parser.
absl::Status ValidateSpec(const Spec& spec);

// The text name of a representation ("quat", "euler", …) and back.
absl::string_view RepresentationName(Representation r);
std::optional<Representation> RepresentationFromName(absl::string_view name);
// Every representation, in the order of the enum.
absl::Span<const Representation> AllRepresentations();
// True if the representation holds an angle (euler, ypr, rpy, axisangle, rotvec).
bool HasAngle(Representation r);

// The number of values one sample of this spec holds (4, 3, 9, …).
int ValueCount(const Spec& spec);
// Their names, in order ("w", "x", "y", "z"; "yaw", "pitch", "roll"; "r11", …).
std::vector<std::string> ValueNames(const Spec& spec);

}  // namespace orient

#endif  // ORIENT_CORE_SPEC_H_

#include "orient/core/spec.h"

#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "orient/base/status_macros.h"

namespace orient {
namespace {

struct RepresentationEntry {
  Representation repr;
  const char* name;
};

constexpr RepresentationEntry kRepresentations[] = {
    {Representation::kQuaternion, "quat"},   {Representation::kEuler, "euler"},
    {Representation::kYpr, "ypr"},           {Representation::kRpy, "rpy"},
    {Representation::kMatrix, "matrix"},     {Representation::kAxisAngle, "axisangle"},
    {Representation::kRotationVector, "rotvec"}, {Representation::kMrp, "mrp"},
};

constexpr Representation kAll[] = {
    Representation::kQuaternion, Representation::kEuler,     Representation::kYpr,
    Representation::kRpy,        Representation::kMatrix,    Representation::kAxisAngle,
    Representation::kRotationVector, Representation::kMrp,
};

std::string Names() {
  std::vector<std::string> names;
  for (const auto& e : kRepresentations) names.push_back(e.name);
  return absl::StrJoin(names, ", ");
}

absl::Status Misplaced(absl::string_view option, Representation r, absl::string_view why) {
  return absl::InvalidArgumentError(absl::StrCat("option '", option, "' does not apply to ",
                                                 RepresentationName(r), " (", why, ")"));
}

// Remembers which word set each option, to name both words of a repeat or a conflict.
struct Seen {
  std::string unit, quat_order, matrix_order, sequence;
  bool orthonormalize = false, passive = false;
};

absl::Status SetOnce(std::string& slot, absl::string_view word, absl::string_view what) {
  if (!slot.empty()) {
    if (slot == word) {
      return absl::InvalidArgumentError(absl::StrCat("option '", word, "' is given twice"));
    }
    return absl::InvalidArgumentError(absl::StrCat("options '", slot, "' and '", word,
                                                   "' conflict: give one ", what));
  }
  slot = std::string(word);
  return absl::OkStatus();
}

absl::Status ApplyOption(absl::string_view word, Seen& seen, Spec& spec) {
  const Representation r = spec.representation;
  if (word.empty()) {
    return absl::InvalidArgumentError("empty option (two ':' in a row, or a trailing ':')");
  }
  if (word == "rad" || word == "deg") {
    if (!HasAngle(r)) return Misplaced(word, r, "it holds no angle");
    ORIENT_RETURN_IF_ERROR(SetOnce(seen.unit, word, "unit"));
    spec.unit = word == "deg" ? AngleUnit::kDegrees : AngleUnit::kRadians;
    return absl::OkStatus();
  }
  if (word == "wxyz" || word == "xyzw") {
    if (r != Representation::kQuaternion) return Misplaced(word, r, "quat only");
    ORIENT_RETURN_IF_ERROR(SetOnce(seen.quat_order, word, "quaternion order"));
    spec.quaternion_order = word == "xyzw" ? QuaternionOrder::kXyzw : QuaternionOrder::kWxyz;
    return absl::OkStatus();
  }
  if (word == "rowmajor" || word == "colmajor") {
    if (r != Representation::kMatrix) return Misplaced(word, r, "matrix only");
    ORIENT_RETURN_IF_ERROR(SetOnce(seen.matrix_order, word, "matrix order"));
    spec.matrix_order = word == "colmajor" ? MatrixOrder::kColMajor : MatrixOrder::kRowMajor;
    return absl::OkStatus();
  }
  if (word == "orthonormalize") {
    if (r != Representation::kMatrix) return Misplaced(word, r, "matrix only");
    if (seen.orthonormalize) {
      return absl::InvalidArgumentError("option 'orthonormalize' is given twice");
    }
    seen.orthonormalize = spec.orthonormalize = true;
    return absl::OkStatus();
  }
  if (word == "passive") {
    if (seen.passive) return absl::InvalidArgumentError("option 'passive' is given twice");
    seen.passive = spec.passive = true;
    return absl::OkStatus();
  }
  if (r == Representation::kEuler && word.size() == 3) {
    ORIENT_ASSIGN_OR_RETURN(EulerSequence seq, EulerSequence::Parse(word));
    ORIENT_RETURN_IF_ERROR(SetOnce(seen.sequence, word, "sequence"));
    spec.sequence = seq;
    return absl::OkStatus();
  }
  if ((r == Representation::kYpr || r == Representation::kRpy) && word.size() == 3 &&
      EulerSequence::Parse(word).ok()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "option '", word, "' does not apply to ", RepresentationName(r),
        ", which is always intrinsic ZYX; use euler:", word, " for that sequence"));
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "unknown option '", word, "' for ", RepresentationName(r),
      " (options: rad, deg, wxyz, xyzw, rowmajor, colmajor, orthonormalize, passive, and "
      "an euler sequence such as ZYX)"));
}

}  // namespace

absl::string_view RepresentationName(Representation r) {
  for (const auto& e : kRepresentations) {
    if (e.repr == r) return e.name;
  }
  return "unknown";
}

std::optional<Representation> RepresentationFromName(absl::string_view name) {
  for (const auto& e : kRepresentations) {
    if (name == e.name) return e.repr;
  }
  return std::nullopt;
}

absl::Span<const Representation> AllRepresentations() { return kAll; }

bool HasAngle(Representation r) {
  return r == Representation::kEuler || r == Representation::kYpr ||
         r == Representation::kRpy || r == Representation::kAxisAngle ||
         r == Representation::kRotationVector;
}

int ValueCount(const Spec& spec) {
  switch (spec.representation) {
    case Representation::kQuaternion:
    case Representation::kAxisAngle:
      return 4;
    case Representation::kMatrix:
      return 9;
    default:
      return 3;
  }
}

std::vector<std::string> ValueNames(const Spec& spec) {
  switch (spec.representation) {
    case Representation::kQuaternion:
      if (spec.quaternion_order == QuaternionOrder::kXyzw) return {"x", "y", "z", "w"};
      return {"w", "x", "y", "z"};
    case Representation::kEuler:
      return {"a1", "a2", "a3"};
    case Representation::kYpr:
      return {"yaw", "pitch", "roll"};
    case Representation::kRpy:
      return {"roll", "pitch", "yaw"};
    case Representation::kMatrix: {
      std::vector<std::string> names;
      for (int i = 0; i < 9; ++i) {
        const int a = i / 3 + 1, b = i % 3 + 1;  // row-major r(a)(b), col-major r(b)(a)
        names.push_back(spec.matrix_order == MatrixOrder::kColMajor ? absl::StrCat("r", b, a)
                                                                     : absl::StrCat("r", a, b));
      }
      return names;
    }
    case Representation::kAxisAngle:
      return {"ax", "ay", "az", "angle"};
    case Representation::kRotationVector:
      return {"vx", "vy", "vz"};
    case Representation::kMrp:
      return {"p1", "p2", "p3"};
  }
  return {};
}

absl::StatusOr<Spec> ParseSpec(absl::string_view text) {
  auto fail = [&](const absl::Status& s) {
    return absl::InvalidArgumentError(absl::StrCat("spec '", text, "': ", s.message()));
  };
  if (text.empty()) return absl::InvalidArgumentError("empty spec: expected REPR[:OPTION]...[@FRAME]");
  absl::string_view body = text, frame_text;
  const size_t at = text.find('@');
  bool has_frame = false;
  if (at != absl::string_view::npos) {
    body = text.substr(0, at);
    frame_text = text.substr(at + 1);
    has_frame = true;
    if (frame_text.find('@') != absl::string_view::npos) {
      return fail(absl::InvalidArgumentError("more than one '@'"));
    }
    if (frame_text.empty()) return fail(absl::InvalidArgumentError("empty frame after '@'"));
  }
  std::vector<absl::string_view> words = absl::StrSplit(body, ':');
  Spec spec;
  const std::optional<Representation> r = RepresentationFromName(words[0]);
  if (!r) {
    return fail(absl::InvalidArgumentError(absl::StrCat(
        "unknown representation '", words[0], "' (expected one of ", Names(), ")")));
  }
  spec.representation = *r;
  Seen seen;
  for (size_t i = 1; i < words.size(); ++i) {
    absl::Status s = ApplyOption(words[i], seen, spec);
    if (!s.ok()) return fail(s);
  }
  if (spec.representation == Representation::kEuler && !spec.sequence) {
    return fail(absl::InvalidArgumentError(
        "euler needs a sequence, e.g. euler:ZYX (intrinsic) or euler:xyz (extrinsic)"));
  }
  if (has_frame) {
    absl::StatusOr<Frame> frame = Frame::Parse(frame_text);
    if (!frame.ok()) return fail(frame.status());
    spec.frame = *std::move(frame);
  }
  return spec;
}

std::string FormatSpec(const Spec& spec) {
  std::string s(RepresentationName(spec.representation));
  if (spec.representation == Representation::kEuler && spec.sequence) {
    absl::StrAppend(&s, ":", spec.sequence->ToString());
  }
  if (spec.unit == AngleUnit::kDegrees) absl::StrAppend(&s, ":deg");
  if (spec.quaternion_order == QuaternionOrder::kXyzw) absl::StrAppend(&s, ":xyzw");
  if (spec.matrix_order == MatrixOrder::kColMajor) absl::StrAppend(&s, ":colmajor");
  if (spec.orthonormalize) absl::StrAppend(&s, ":orthonormalize");
  if (spec.passive) absl::StrAppend(&s, ":passive");
  if (spec.frame) absl::StrAppend(&s, "@", spec.frame->ToString());
  return s;
}

absl::Status ValidateSpec(const Spec& spec) {
  const Representation r = spec.representation;
  if (!RepresentationFromName(RepresentationName(r))) {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown representation ", static_cast<int>(r)));
  }
  const std::string name(RepresentationName(r));
  if (r == Representation::kEuler && !spec.sequence) {
    return absl::InvalidArgumentError("euler needs a sequence, e.g. ZYX or xyz");
  }
  if (r != Representation::kEuler && spec.sequence) {
    return absl::InvalidArgumentError(absl::StrCat(
        "a sequence ('", spec.sequence->ToString(), "') does not apply to ", name,
        r == Representation::kYpr || r == Representation::kRpy ? ", which is always ZYX"
                                                               : ""));
  }
  if (spec.unit == AngleUnit::kDegrees && !HasAngle(r)) {
    return Misplaced("deg", r, "it holds no angle");
  }
  if (spec.quaternion_order == QuaternionOrder::kXyzw && r != Representation::kQuaternion) {
    return Misplaced("xyzw", r, "quat only");
  }
  if (spec.matrix_order == MatrixOrder::kColMajor && r != Representation::kMatrix) {
    return Misplaced("colmajor", r, "matrix only");
  }
  if (spec.orthonormalize && r != Representation::kMatrix) {
    return Misplaced("orthonormalize", r, "matrix only");
  }
  return absl::OkStatus();
}

}  // namespace orient

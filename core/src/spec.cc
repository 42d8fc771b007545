#include "orient/core/spec.h"

#include <algorithm>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "orient/base/status_macros.h"

namespace orient {
namespace {

constexpr int kGroupCount = static_cast<int>(OptionGroup::kPassive) + 1;

// `field: message`, same code: the structured form names the field it checks.
absl::Status InField(absl::string_view field, const absl::Status& status) {
  return absl::Status(status.code(), absl::StrCat(field, ": ", status.message()));
}

absl::Status Misplaced(const OptionInfo& o, Representation r) {
  return absl::InvalidArgumentError(absl::StrCat("option '", o.word, "' does not apply to ",
                                                 RepresentationName(r), " (",
                                                 InfoOf(o.group).applies_text, ")"));
}

absl::Status SequenceMisplaced(absl::string_view word, Representation r) {
  if (InfoOf(r).sequence == SequenceRule::kFixedZyx) {
    return absl::InvalidArgumentError(
        absl::StrCat("option '", word, "' does not apply to ", RepresentationName(r),
                     ", which is always intrinsic ZYX; use euler:", word, " for that sequence"));
  }
  return absl::InvalidArgumentError(absl::StrCat("option '", word, "' is an Euler sequence, which ",
                                                 RepresentationName(r),
                                                 " does not take; euler:", word, " does"));
}

absl::Status SequenceMissing() {
  return absl::InvalidArgumentError(
      "euler needs a sequence, e.g. euler:ZYX (intrinsic) or euler:xyz (extrinsic)");
}

// "rad, deg, passive" (and the sequence, for euler): what `r` accepts, for messages.
std::string AcceptedWords(Representation r) {
  std::vector<std::string> words;
  if (InfoOf(r).sequence == SequenceRule::kRequired) {
    words.push_back("a sequence such as ZYX or xyz");
  }
  for (const OptionInfo* o : OptionsFor(r)) words.push_back(o->word);
  return absl::StrJoin(words, ", ");
}

void Set(const OptionInfo& o, Spec& spec) {
  switch (o.group) {
    case OptionGroup::kUnit:
      spec.unit = static_cast<AngleUnit>(o.value);
      return;
    case OptionGroup::kQuaternionOrder:
      spec.quaternion_order = static_cast<QuaternionOrder>(o.value);
      return;
    case OptionGroup::kMatrixOrder:
      spec.matrix_order = static_cast<MatrixOrder>(o.value);
      return;
    case OptionGroup::kOrthonormalize:
      spec.orthonormalize = true;
      return;
    case OptionGroup::kPassive:
      spec.passive = true;
      return;
  }
}

// True if `spec` holds the option's value.
bool Holds(const Spec& spec, const OptionInfo& o) {
  switch (o.group) {
    case OptionGroup::kUnit:
      return static_cast<uint8_t>(spec.unit) == o.value;
    case OptionGroup::kQuaternionOrder:
      return static_cast<uint8_t>(spec.quaternion_order) == o.value;
    case OptionGroup::kMatrixOrder:
      return static_cast<uint8_t>(spec.matrix_order) == o.value;
    case OptionGroup::kOrthonormalize:
      return spec.orthonormalize;
    case OptionGroup::kPassive:
      return spec.passive;
  }
  return false;
}

// Applies the options of one spec, one at a time, by the catalogue's rules: each applies to the
// representation, each group at most once. Remembers the words given, to name both words of a
// repeat or a conflict. Shared by the text parser and the structured builder.
class Builder {
 public:
  explicit Builder(Representation r) { spec_.representation = r; }

  absl::Status Apply(const OptionInfo& o) {
    if (!OptionApplies(o, spec_.representation)) return Misplaced(o, spec_.representation);
    const OptionInfo*& given = given_[static_cast<int>(o.group)];
    ORIENT_RETURN_IF_ERROR(Once(given == nullptr ? "" : given->word, o.word, InfoOf(o.group).what));
    given = &o;
    Set(o, spec_);
    return absl::OkStatus();
  }

  // `word`: the sequence as given, for messages.
  absl::Status SetSequence(const EulerSequence& sequence, absl::string_view word) {
    if (InfoOf(spec_.representation).sequence != SequenceRule::kRequired) {
      return SequenceMisplaced(word, spec_.representation);
    }
    ORIENT_RETURN_IF_ERROR(Once(sequence_word_, word, "sequence"));
    sequence_word_ = std::string(word);
    spec_.sequence = sequence;
    return absl::OkStatus();
  }

  absl::StatusOr<Spec> Finish() && {
    if (InfoOf(spec_.representation).sequence == SequenceRule::kRequired && !spec_.sequence) {
      return SequenceMissing();
    }
    return std::move(spec_);
  }

  Spec& spec() { return spec_; }

 private:
  static absl::Status Once(absl::string_view given, absl::string_view word,
                           absl::string_view what) {
    if (given.empty()) return absl::OkStatus();
    if (given == word) {
      return absl::InvalidArgumentError(absl::StrCat("option '", word, "' is given twice"));
    }
    return absl::InvalidArgumentError(
        absl::StrCat("options '", given, "' and '", word, "' conflict: give one ", what));
  }

  Spec spec_;
  const OptionInfo* given_[kGroupCount] = {};
  std::string sequence_word_;
};

absl::Status ApplyWord(absl::string_view word, Builder& b) {
  const Representation r = b.spec().representation;
  if (word.empty()) {
    return absl::InvalidArgumentError("empty option (two ':' in a row, or a trailing ':')");
  }
  if (const OptionInfo* o = FindOption(word)) return b.Apply(*o);
  if (word.size() == 3) {
    absl::StatusOr<EulerSequence> seq = EulerSequence::Parse(word);
    // For euler a three-letter word is its sequence, and a bad one is named letter by letter.
    if (InfoOf(r).sequence == SequenceRule::kRequired && !seq.ok()) return seq.status();
    if (seq.ok()) return b.SetSequence(*seq, word);
  }
  return absl::InvalidArgumentError(absl::StrCat("unknown option '", word, "' for ",
                                                 RepresentationName(r), " (", RepresentationName(r),
                                                 " takes ", AcceptedWords(r), ")"));
}

absl::Status ApplySequenceFields(const SpecFields& f, Builder& b) {
  if (!f.euler_axes && !f.euler_kind) {
    if (InfoOf(b.spec().representation).sequence == SequenceRule::kRequired) {
      return InField("euler_axes",
                     absl::InvalidArgumentError(
                         "euler needs a sequence: set euler_axes and euler_kind (e.g. ZYX and "
                         "intrinsic, the text 'euler:ZYX')"));
    }
    return absl::OkStatus();
  }
  if (!f.euler_axes || !f.euler_kind) {
    return InField(f.euler_axes ? "euler_kind" : "euler_axes",
                   absl::InvalidArgumentError(
                       absl::StrCat("not set, but ", f.euler_axes ? "euler_axes" : "euler_kind",
                                    " is: a sequence needs both (e.g. ZYX and intrinsic, the text "
                                    "'euler:ZYX')")));
  }
  const std::array<Axis, 3>& a = *f.euler_axes;
  absl::StatusOr<EulerSequence> seq =
      EulerSequence::Create(a[0], a[1], a[2], *f.euler_kind == EulerKind::kIntrinsic);
  if (!seq.ok()) return InField("euler_axes", seq.status());
  absl::Status s = b.SetSequence(*seq, seq->ToString());
  return s.ok() ? s : InField("euler_axes", s);
}

// Applies an optional field of `group`: its value must be one the catalogue knows.
template <typename Enum>
absl::Status ApplyField(OptionGroup group, const std::optional<Enum>& value, Builder& b) {
  if (!value) return absl::OkStatus();
  const OptionInfo* o = FindOption(group, static_cast<uint8_t>(*value));
  absl::Status s = o == nullptr ? absl::InvalidArgumentError(absl::StrCat(static_cast<int>(*value),
                                                                          " is not a known value"))
                                : b.Apply(*o);
  return s.ok() ? s : InField(InfoOf(group).field, s);
}

absl::Status ApplyFlag(OptionGroup group, bool given, Builder& b) {
  if (!given) return absl::OkStatus();
  absl::Status s = b.Apply(*FindOption(group, 1));
  return s.ok() ? s : InField(InfoOf(group).field, s);
}

absl::StatusOr<std::optional<Frame>> FrameFromFields(const SpecFields& f) {
  if (f.preset && f.triads) {
    return InField("preset", absl::InvalidArgumentError("set, and so are triads: give one frame"));
  }
  if (f.preset) {
    absl::StatusOr<Frame> frame = Frame::FromPreset(*f.preset);
    if (!frame.ok()) return InField("preset", frame.status());
    return std::optional<Frame>(*std::move(frame));
  }
  if (f.triads) {
    absl::StatusOr<Triad> world = Triad::Parse(f.triads->world, /*world=*/true);
    if (!world.ok()) return InField("triads.world", world.status());
    absl::StatusOr<Triad> body = Triad::Parse(f.triads->body, /*world=*/false);
    if (!body.ok()) return InField("triads.body", body.status());
    absl::StatusOr<Frame> frame = Frame::FromTriads(*world, *body);
    if (!frame.ok()) return InField("triads", frame.status());
    return std::optional<Frame>(*std::move(frame));
  }
  return std::optional<Frame>();
}

bool KnownRepresentation(Representation r) {
  return static_cast<size_t>(r) < RepresentationCatalog().size();
}

}  // namespace

int ValueCount(const Spec& spec) { return InfoOf(spec.representation).value_count; }

std::vector<std::string> ValueNames(const Spec& spec) {
  std::vector<std::string> names = absl::StrSplit(InfoOf(spec.representation).value_names, ' ');
  // Each order only where it applies: a hand-built spec may carry one elsewhere (ValidateSpec
  // refuses it), and a matrix's names are the only nine to transpose.
  const Representation r = spec.representation;
  if (r == Representation::kQuaternion && spec.quaternion_order == QuaternionOrder::kXyzw) {
    std::rotate(names.begin(), names.begin() + 1, names.end());  // w x y z → x y z w
  }
  if (r == Representation::kMatrix && spec.matrix_order == MatrixOrder::kColMajor) {
    std::vector<std::string> rows = names;  // r11 r12 … by rows → r11 r21 … by columns
    for (int i = 0; i < 9; ++i) names[i] = rows[3 * (i % 3) + i / 3];
  }
  return names;
}

absl::StatusOr<Spec> ParseSpec(absl::string_view text) {
  auto fail = [&](const absl::Status& s) {
    return absl::InvalidArgumentError(absl::StrCat("spec '", text, "': ", s.message()));
  };
  if (text.empty()) {
    return absl::InvalidArgumentError(
        "empty spec: expected REPR[:OPTION]...[@FRAME], e.g. quat or ypr:deg@ned");
  }
  absl::string_view body = text;
  std::optional<absl::string_view> frame_text;
  if (const size_t at = text.find('@'); at != absl::string_view::npos) {
    body = text.substr(0, at);
    frame_text = text.substr(at + 1);
    if (frame_text->find('@') != absl::string_view::npos) {
      return fail(absl::InvalidArgumentError("more than one '@'"));
    }
    if (frame_text->empty()) return fail(absl::InvalidArgumentError("empty frame after '@'"));
  }
  std::vector<absl::string_view> words = absl::StrSplit(body, ':');
  const std::optional<Representation> r = RepresentationFromName(words[0]);
  if (!r) {
    return fail(absl::InvalidArgumentError(absl::StrCat(
        "unknown representation '", words[0], "' (expected one of ", RepresentationNames(), ")")));
  }
  Builder b(*r);
  for (size_t i = 1; i < words.size(); ++i) {
    if (absl::Status s = ApplyWord(words[i], b); !s.ok()) return fail(s);
  }
  if (frame_text) {
    absl::StatusOr<Frame> frame = Frame::Parse(*frame_text);
    if (!frame.ok()) return fail(frame.status());
    b.spec().frame = *std::move(frame);
  }
  absl::StatusOr<Spec> spec = std::move(b).Finish();
  if (!spec.ok()) return fail(spec.status());
  return spec;
}

absl::StatusOr<Spec> BuildSpec(const SpecFields& f) {
  if (!f.representation) {
    return absl::InvalidArgumentError(
        absl::StrCat("representation: not set; every spec names its representation (",
                     RepresentationNames(), ")"));
  }
  if (!KnownRepresentation(*f.representation)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "representation: ", static_cast<int>(*f.representation), " is not a known value"));
  }
  Builder b(*f.representation);
  ORIENT_RETURN_IF_ERROR(ApplySequenceFields(f, b));
  ORIENT_RETURN_IF_ERROR(ApplyField(OptionGroup::kUnit, f.unit, b));
  ORIENT_RETURN_IF_ERROR(ApplyField(OptionGroup::kQuaternionOrder, f.quaternion_order, b));
  ORIENT_RETURN_IF_ERROR(ApplyField(OptionGroup::kMatrixOrder, f.matrix_order, b));
  ORIENT_RETURN_IF_ERROR(ApplyFlag(OptionGroup::kOrthonormalize, f.orthonormalize, b));
  ORIENT_RETURN_IF_ERROR(ApplyFlag(OptionGroup::kPassive, f.passive, b));
  ORIENT_ASSIGN_OR_RETURN(b.spec().frame, FrameFromFields(f));
  absl::StatusOr<Spec> spec = std::move(b).Finish();
  if (!spec.ok()) return InField("euler_axes", spec.status());
  return spec;
}

std::string FormatSpec(const Spec& spec) {
  std::string s(RepresentationName(spec.representation));
  if (spec.sequence) absl::StrAppend(&s, ":", spec.sequence->ToString());
  for (const OptionInfo& o : OptionCatalog()) {
    if (!o.is_default && Holds(spec, o)) absl::StrAppend(&s, ":", o.word);
  }
  if (spec.frame) absl::StrAppend(&s, "@", spec.frame->ToString());
  return s;
}

absl::Status ValidateSpec(const Spec& spec) {
  const Representation r = spec.representation;
  if (!KnownRepresentation(r)) {
    return absl::InvalidArgumentError(absl::StrCat("unknown representation ", static_cast<int>(r)));
  }
  if (spec.sequence && InfoOf(r).sequence != SequenceRule::kRequired) {
    return SequenceMisplaced(spec.sequence->ToString(), r);
  }
  if (!spec.sequence && InfoOf(r).sequence == SequenceRule::kRequired) return SequenceMissing();
  const std::pair<OptionGroup, uint8_t> enums[] = {
      {OptionGroup::kUnit, static_cast<uint8_t>(spec.unit)},
      {OptionGroup::kQuaternionOrder, static_cast<uint8_t>(spec.quaternion_order)},
      {OptionGroup::kMatrixOrder, static_cast<uint8_t>(spec.matrix_order)}};
  for (const auto& [group, value] : enums) {
    if (FindOption(group, value) == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat(InfoOf(group).field, " ", int{value}, " is not a known value"));
    }
  }
  for (const OptionInfo& o : OptionCatalog()) {
    if (!o.is_default && Holds(spec, o) && !OptionApplies(o, r)) return Misplaced(o, r);
  }
  return absl::OkStatus();
}

}  // namespace orient

#include "orient/core/spec.h"

#include <algorithm>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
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

bool KnownItemKind(ItemKind k) { return static_cast<size_t>(k) < ItemKindCatalog().size(); }
bool KnownItemAxes(ItemAxes a) { return static_cast<size_t>(a) < ItemAxesCatalog().size(); }

// "vec:body", "angvel:world:deg": an item's own text, without its name.
std::string ItemText(const ItemSpec& item) {
  std::string s = absl::StrCat(ItemKindName(item.kind), ":", ItemAxesWord(item.axes));
  if (item.derived) absl::StrAppend(&s, ":", kDerivedWord);
  if (item.unit == AngleUnit::kDegrees) absl::StrAppend(&s, ":", FindOption("deg")->word);
  return s;
}

// The labels of a record's items, the orientation's first: names, or kind and count.
std::vector<std::string> Labels(const Spec& spec) {
  std::vector<std::string> labels;
  if (spec.has_orientation) {
    labels.push_back(spec.orientation_name.empty() ? "orientation" : spec.orientation_name);
  }
  int count[static_cast<int>(ItemKind::kCovariance6) + 1] = {};
  for (const ItemSpec& item : spec.items) {
    const int n = ++count[static_cast<int>(item.kind)];
    labels.push_back(item.name.empty() ? absl::StrCat(InfoOf(item.kind).label, n) : item.name);
  }
  return labels;
}

absl::Status CheckName(absl::string_view name) {
  if (name.empty()) return absl::InvalidArgumentError("empty item name before '='");
  for (char c : name) {
    if (!absl::ascii_isalnum(static_cast<unsigned char>(c)) && c != '_') {
      return absl::InvalidArgumentError(
          absl::StrCat("item name '", name, "' may hold only letters, digits and _"));
    }
  }
  return absl::OkStatus();
}

// The rules of a record as a whole (docs/conventions.md §8): its size, each cov after the
// vec or angvel it belongs to, names well formed and every label unique.
absl::Status CheckRecord(const Spec& spec) {
  if (!spec.has_orientation && spec.items.empty()) {
    return absl::InvalidArgumentError("a record without an orientation needs at least one item");
  }
  if (spec.items.size() > static_cast<size_t>(kMaxRecordItems)) {
    return absl::InvalidArgumentError(absl::StrCat(spec.items.size(), " items are more than ",
                                                   kMaxRecordItems, " after the orientation"));
  }
  if (!spec.orientation_name.empty()) ORIENT_RETURN_IF_ERROR(CheckName(spec.orientation_name));
  const std::vector<std::string> labels = Labels(spec);
  const size_t first = spec.has_orientation ? 1 : 0;
  for (size_t i = 0; i < spec.items.size(); ++i) {
    const ItemSpec& item = spec.items[i];
    if (!item.name.empty()) ORIENT_RETURN_IF_ERROR(CheckName(item.name));
    const ItemSpec* before = i > 0 ? &spec.items[i - 1] : nullptr;
    if (item.derived) {
      if (!InfoOf(item.kind).derivable || !spec.has_orientation) {
        return absl::InvalidArgumentError(absl::StrCat(labels[first + i], " (", ItemText(item),
                                                       "): only an angvel can be derived, from the "
                                                       "orientation of the same record"));
      }
    } else if (before != nullptr && before->derived && !InfoOf(item.kind).follows_vector) {
      return absl::InvalidArgumentError(
          absl::StrCat(labels[first + i], " (", ItemText(item),
                       ") follows a derived item: derived items come last in a record"));
    }
    if (!InfoOf(item.kind).follows_vector) continue;
    const bool vector =
        before != nullptr && !before->derived &&
        (before->kind == ItemKind::kVector || before->kind == ItemKind::kAngularVelocity);
    if (!vector || before->axes != item.axes) {
      return absl::InvalidArgumentError(absl::StrCat(
          labels[first + i], " (", ItemText(item),
          ") is the covariance of the item just before it, which must be a vec or angvel in ",
          ItemAxesWord(item.axes), " axes; here it follows ",
          before == nullptr ? (spec.has_orientation ? "the orientation" : "nothing")
                            : absl::StrCat(labels[first + i - 1], " (", ItemText(*before), ")")));
    }
  }
  for (size_t i = 0; i < labels.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (labels[i] == labels[j]) {
        return absl::InvalidArgumentError(
            absl::StrCat("two items are called '", labels[i],
                         "': names must differ from each other and from "
                         "the labels of unnamed items (vec1, angvel1, …, orientation)"));
      }
    }
  }
  return absl::OkStatus();
}

// The orientation item's rules, those of a spec before records.
absl::Status ValidateOrientation(const Spec& spec) {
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

// Reads one item after its kind word: the axes word (required) and, for angvel, a unit.
absl::StatusOr<ItemSpec> ParseItemWords(ItemKind kind, absl::Span<const absl::string_view> words) {
  const ItemKindInfo& info = InfoOf(kind);
  ItemSpec item;
  item.kind = kind;
  std::optional<absl::string_view> axes_word, unit_word;
  auto once = [](std::optional<absl::string_view>& given, absl::string_view word,
                 absl::string_view what) -> absl::Status {
    if (given) {
      return absl::InvalidArgumentError(
          *given == word
              ? absl::StrCat("option '", word, "' is given twice")
              : absl::StrCat("options '", *given, "' and '", word, "' conflict: give one ", what));
    }
    given = word;
    return absl::OkStatus();
  };
  for (absl::string_view word : words) {
    if (word.empty()) {
      return absl::InvalidArgumentError("empty option (two ':' in a row, or a trailing ':')");
    }
    const OptionInfo* unit = FindOption(word);
    if (std::optional<ItemAxes> a = ItemAxesFromWord(word)) {
      ORIENT_RETURN_IF_ERROR(once(axes_word, word, "axes word"));
      item.axes = *a;
    } else if (info.derivable && word == kDerivedWord) {
      if (item.derived) return absl::InvalidArgumentError("option 'derived' is given twice");
      item.derived = true;
    } else if (info.takes_unit && unit != nullptr && unit->group == OptionGroup::kUnit) {
      ORIENT_RETURN_IF_ERROR(once(unit_word, word, "unit"));
      item.unit = static_cast<AngleUnit>(unit->value);
    } else {
      return absl::InvalidArgumentError(absl::StrCat("unknown option '", word, "' for ", info.name,
                                                     " (", info.name, " takes body, world",
                                                     info.takes_unit ? ", rad, deg" : "", ")"));
    }
  }
  if (!axes_word) {
    return absl::InvalidArgumentError(absl::StrCat(info.name, " needs its axes: ", info.name,
                                                   ":body or ", info.name,
                                                   ":world (there is no default)"));
  }
  return item;
}

// Reads the orientation item's words, REPR[:OPTION]..., by the catalogue's rules.
absl::StatusOr<Spec> ParseOrientationWords(Representation r,
                                           absl::Span<const absl::string_view> words) {
  Builder b(r);
  for (absl::string_view word : words) ORIENT_RETURN_IF_ERROR(ApplyWord(word, b));
  return std::move(b).Finish();
}

// Reads one part of a record (between '+'), name included, into `spec`.
absl::Status ParsePart(absl::string_view part, bool first, Spec& spec) {
  if (part.empty()) {
    return absl::InvalidArgumentError("empty item (two '+' in a row, or a '+' at an end)");
  }
  std::string name;
  if (const size_t eq = part.find('='); eq != absl::string_view::npos) {
    name = std::string(part.substr(0, eq));
    ORIENT_RETURN_IF_ERROR(CheckName(name));
    part = part.substr(eq + 1);
  }
  const std::vector<absl::string_view> words = absl::StrSplit(part, ':');
  const absl::Span<const absl::string_view> options = absl::MakeConstSpan(words).subspan(1);
  if (std::optional<ItemKind> kind = ItemKindFromName(words[0])) {
    ORIENT_ASSIGN_OR_RETURN(ItemSpec item, ParseItemWords(*kind, options));
    item.name = std::move(name);
    if (first) spec.has_orientation = false;
    spec.items.push_back(std::move(item));
    return absl::OkStatus();
  }
  const std::optional<Representation> r = RepresentationFromName(words[0]);
  if (r && !first) {
    return absl::InvalidArgumentError(
        absl::StrCat("orientation '", words[0],
                     "' after the first item: a record holds at most one orientation, first"));
  }
  if (!r) {
    return absl::InvalidArgumentError(
        first ? absl::StrCat("unknown representation '", words[0], "' (expected one of ",
                             RepresentationNames(), "; or a record item: ", ItemKindNames(), ")")
              : absl::StrCat("unknown item '", words[0], "' (expected one of ", ItemKindNames(),
                             ")"));
  }
  ORIENT_ASSIGN_OR_RETURN(spec, ParseOrientationWords(*r, options));
  spec.orientation_name = std::move(name);
  return absl::OkStatus();
}

}  // namespace

int OrientationValueCount(const Spec& spec) {
  return spec.has_orientation ? InfoOf(spec.representation).value_count : 0;
}

int ValueCount(const Spec& spec) {
  int n = OrientationValueCount(spec);
  for (const ItemSpec& item : spec.items) n += InfoOf(item.kind).value_count;
  return n;
}

std::vector<std::string> ValueNames(const Spec& spec) {
  std::vector<std::string> names;
  const Representation r = spec.representation;
  if (spec.has_orientation) {
    names = absl::StrSplit(InfoOf(r).value_names, ' ');
    // Each order only where it applies: a hand-built spec may carry one elsewhere (ValidateSpec
    // refuses it), and a matrix's names are the only nine to transpose.
    if (r == Representation::kQuaternion && spec.quaternion_order == QuaternionOrder::kXyzw) {
      std::rotate(names.begin(), names.begin() + 1, names.end());  // w x y z → x y z w
    }
    if (r == Representation::kMatrix && spec.matrix_order == MatrixOrder::kColMajor) {
      std::vector<std::string> rows = names;  // r11 r12 … by rows → r11 r21 … by columns
      for (int i = 0; i < 9; ++i) names[i] = rows[3 * (i % 3) + i / 3];
    }
  }
  const std::vector<std::string> labels = Labels(spec);
  const size_t first = spec.has_orientation ? 1 : 0;
  for (size_t i = 0; i < spec.items.size(); ++i) {
    for (const std::string& c : ItemComponentNames(spec.items[i].kind)) {
      names.push_back(absl::StrCat(labels[first + i], ".", c));
    }
  }
  return names;
}

std::vector<RecordItem> RecordItems(const Spec& spec) {
  const std::vector<std::string> labels = Labels(spec);
  std::vector<RecordItem> out;
  int offset = 0;
  if (spec.has_orientation) {
    out.push_back({labels[0], std::nullopt, 0, OrientationValueCount(spec)});
    offset = out.back().width;
  }
  const size_t first = spec.has_orientation ? 1 : 0;
  for (size_t i = 0; i < spec.items.size(); ++i) {
    const int width = InfoOf(spec.items[i].kind).value_count;
    out.push_back({labels[first + i], spec.items[i].kind, offset, width});
    offset += width;
  }
  return out;
}

absl::StatusOr<Spec> ParseSpec(absl::string_view text) {
  auto fail = [&](const absl::Status& s) {
    return absl::InvalidArgumentError(absl::StrCat("spec '", text, "': ", s.message()));
  };
  if (text.empty()) {
    return absl::InvalidArgumentError(
        "empty spec: expected ITEM[+ITEM]...[@FRAME], e.g. quat, ypr:deg@ned or "
        "quat+angvel:body@ned");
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
  const std::vector<absl::string_view> parts = absl::StrSplit(body, '+');
  Spec spec;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (absl::Status s = ParsePart(parts[i], i == 0, spec); !s.ok()) {
      // A one-item spec's messages stay those of an orientation alone.
      if (parts.size() == 1) return fail(s);
      return fail(absl::InvalidArgumentError(
          absl::StrCat("item ", i + 1, " '", parts[i], "': ", s.message())));
    }
  }
  if (frame_text) {
    absl::StatusOr<Frame> frame = Frame::Parse(*frame_text);
    if (!frame.ok()) return fail(frame.status());
    spec.frame = *std::move(frame);
  }
  if (absl::Status s = CheckRecord(spec); !s.ok()) return fail(s);
  return spec;
}

namespace {

// The orientation fields set without a representation, for a record of items alone.
absl::Status NoOrientationFields(const SpecFields& f) {
  const std::pair<bool, const char*> fields[] = {
      {f.euler_axes.has_value(), "euler_axes"},
      {f.euler_kind.has_value(), "euler_kind"},
      {f.unit.has_value(), "unit"},
      {f.quaternion_order.has_value(), "quaternion_order"},
      {f.matrix_order.has_value(), "matrix_order"},
      {f.orthonormalize, "orthonormalize"},
      {f.passive, "passive"},
      {!f.name.empty(), "name"}};
  for (const auto& [set, field] : fields) {
    if (set) {
      return absl::InvalidArgumentError(
          absl::StrCat(field,
                       ": set, but representation is not, so the record has no "
                       "orientation for it to describe"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<ItemSpec> BuildItem(const ItemFields& f) {
  if (!f.kind || !KnownItemKind(*f.kind)) {
    return absl::InvalidArgumentError(
        f.kind ? absl::StrCat("kind: ", static_cast<int>(*f.kind), " is not a known value")
               : absl::StrCat("kind: not set; every item names its kind (", ItemKindNames(), ")"));
  }
  const ItemKindInfo& info = InfoOf(*f.kind);
  if (!f.axes || !KnownItemAxes(*f.axes)) {
    return absl::InvalidArgumentError(
        f.axes ? absl::StrCat("axes: ", static_cast<int>(*f.axes), " is not a known value")
               : absl::StrCat("axes: not set; ", info.name,
                              " needs its axes, body or world (there is no default)"));
  }
  ItemSpec item{*f.kind, *f.axes, AngleUnit::kRadians, f.name, f.derived};
  if (f.unit) {
    const OptionInfo* o = FindOption(OptionGroup::kUnit, static_cast<uint8_t>(*f.unit));
    if (o == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("unit: ", static_cast<int>(*f.unit), " is not a known value"));
    }
    if (!info.takes_unit) {
      return absl::InvalidArgumentError(absl::StrCat(
          "unit: option '", o->word, "' does not apply to ", info.name, " (angvel only)"));
    }
    item.unit = *f.unit;
  }
  return item;
}

absl::StatusOr<Spec> BuildOrientation(const SpecFields& f) {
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
  absl::StatusOr<Spec> spec = std::move(b).Finish();
  if (!spec.ok()) return InField("euler_axes", spec.status());
  spec->orientation_name = f.name;
  return spec;
}

}  // namespace

absl::StatusOr<Spec> BuildSpec(const SpecFields& f) {
  if (!f.representation && f.items.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("representation: not set; every spec names its representation (",
                     RepresentationNames(), "), unless it lists items (", ItemKindNames(), ")"));
  }
  Spec spec;
  if (f.representation) {
    ORIENT_ASSIGN_OR_RETURN(spec, BuildOrientation(f));
  } else {
    ORIENT_RETURN_IF_ERROR(NoOrientationFields(f));
    spec.has_orientation = false;
  }
  for (size_t i = 0; i < f.items.size(); ++i) {
    absl::StatusOr<ItemSpec> item = BuildItem(f.items[i]);
    if (!item.ok()) {
      return absl::Status(item.status().code(),
                          absl::StrCat("items[", i, "].", item.status().message()));
    }
    spec.items.push_back(*std::move(item));
  }
  ORIENT_ASSIGN_OR_RETURN(spec.frame, FrameFromFields(f));
  absl::Status s = CheckRecord(spec);
  if (!s.ok()) return InField("items", s);
  return spec;
}

std::string FormatSpec(const Spec& spec) {
  std::string s;
  if (spec.has_orientation) {
    if (!spec.orientation_name.empty()) absl::StrAppend(&s, spec.orientation_name, "=");
    absl::StrAppend(&s, RepresentationName(spec.representation));
    if (spec.sequence) absl::StrAppend(&s, ":", spec.sequence->ToString());
    for (const OptionInfo& o : OptionCatalog()) {
      if (!o.is_default && Holds(spec, o)) absl::StrAppend(&s, ":", o.word);
    }
  }
  for (const ItemSpec& item : spec.items) {
    if (!s.empty()) s += '+';
    if (!item.name.empty()) absl::StrAppend(&s, item.name, "=");
    absl::StrAppend(&s, ItemText(item));
  }
  if (spec.frame) absl::StrAppend(&s, "@", spec.frame->ToString());
  return s;
}

absl::Status ValidateSpec(const Spec& spec) {
  if (spec.has_orientation) {
    ORIENT_RETURN_IF_ERROR(ValidateOrientation(spec));
  } else if (!(spec.representation == Representation::kQuaternion && !spec.sequence &&
               spec.unit == AngleUnit::kRadians &&
               spec.quaternion_order == QuaternionOrder::kWxyz &&
               spec.matrix_order == MatrixOrder::kRowMajor && !spec.orthonormalize &&
               !spec.passive && spec.orientation_name.empty())) {
    return absl::InvalidArgumentError(
        "a record without an orientation keeps the orientation fields at their defaults");
  }
  for (const ItemSpec& item : spec.items) {
    if (!KnownItemKind(item.kind) || !KnownItemAxes(item.axes)) {
      return absl::InvalidArgumentError(absl::StrCat("unknown item kind ",
                                                     static_cast<int>(item.kind), " or axes ",
                                                     static_cast<int>(item.axes)));
    }
    if (FindOption(OptionGroup::kUnit, static_cast<uint8_t>(item.unit)) == nullptr ||
        (item.unit != AngleUnit::kRadians && !InfoOf(item.kind).takes_unit)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "unit ", static_cast<int>(item.unit), " does not apply to ", ItemKindName(item.kind)));
    }
  }
  return CheckRecord(spec);
}

}  // namespace orient

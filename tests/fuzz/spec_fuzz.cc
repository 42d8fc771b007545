// Fuzz target for ParseSpec (orient/core/spec.h): any text either fails with kInvalidArgument or
// parses to a spec that passes ValidateSpec, whose canonical text parses back to the same
// spec and prints the same text again (FormatSpec is a fixed point). Records
// (docs/conventions.md §8) too: the items survive the round trip with their names, the value
// names and RecordItems agree with ValueCount item by item, labels are unique, and BuildSpec
// from the spec's own fields gives the same spec.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "orient/core/spec.h"
#include "orient/core/spec_catalog.h"

namespace {

// The widest record: a matrix and kMaxRecordItems cov6 items.
constexpr int kMaxWidth = 9 + orient::kMaxRecordItems * 36;

bool SameFrame(const std::optional<orient::Frame>& a, const std::optional<orient::Frame>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a.has_value()) return true;
  return a->world().letters() == b->world().letters() &&
         a->body().letters() == b->body().letters() && a->preset() == b->preset();
}

bool SameSpec(const orient::Spec& a, const orient::Spec& b) {
  return a.representation == b.representation && a.sequence == b.sequence && a.unit == b.unit &&
         a.quaternion_order == b.quaternion_order && a.matrix_order == b.matrix_order &&
         a.orthonormalize == b.orthonormalize && a.passive == b.passive &&
         SameFrame(a.frame, b.frame) && a.has_orientation == b.has_orientation &&
         a.orientation_name == b.orientation_name && a.items == b.items;
}

[[noreturn]] void Fail(const char* what, absl::string_view text, const std::string& detail) {
  std::fprintf(stderr, "spec_fuzz: %s\n  input: '%.*s'\n  %s\n", what,
               static_cast<int>(text.size()), text.data(), detail.c_str());
  std::abort();
}

// The structured fields of a parsed spec, each set only where the text gave a word.
orient::SpecFields FieldsOf(const orient::Spec& s) {
  orient::SpecFields f;
  if (s.has_orientation) {
    f.representation = s.representation;
    if (s.sequence) {
      f.euler_axes = {s.sequence->axis(0), s.sequence->axis(1), s.sequence->axis(2)};
      f.euler_kind =
          s.sequence->intrinsic() ? orient::EulerKind::kIntrinsic : orient::EulerKind::kExtrinsic;
    }
    if (s.unit != orient::AngleUnit::kRadians) f.unit = s.unit;
    if (s.quaternion_order != orient::QuaternionOrder::kWxyz) {
      f.quaternion_order = s.quaternion_order;
    }
    if (s.matrix_order != orient::MatrixOrder::kRowMajor) f.matrix_order = s.matrix_order;
    f.orthonormalize = s.orthonormalize;
    f.passive = s.passive;
    f.name = s.orientation_name;
  }
  if (s.frame && !s.frame->preset().empty()) f.preset = s.frame->preset();
  if (s.frame && s.frame->preset().empty()) {
    f.triads = orient::SpecFields::Triads{s.frame->world().letters(), s.frame->body().letters()};
  }
  for (const orient::ItemSpec& it : s.items) {
    orient::ItemFields i;
    i.kind = it.kind;
    i.axes = it.axes;
    if (it.unit != orient::AngleUnit::kRadians) i.unit = it.unit;
    i.name = it.name;
    i.derived = it.derived;
    f.items.push_back(i);
  }
  return f;
}

// The value names, RecordItems and ValueCount of a record agree item by item.
void CheckLayout(const orient::Spec& spec, absl::string_view text) {
  const int width = orient::ValueCount(spec);
  const std::vector<std::string> names = orient::ValueNames(spec);
  if (width <= 0 || width > kMaxWidth || static_cast<int>(names.size()) != width) {
    Fail("value count and names disagree", text, std::to_string(width));
  }
  if (spec.items.size() > static_cast<size_t>(orient::kMaxRecordItems)) {
    Fail("too many items accepted", text, std::to_string(spec.items.size()));
  }
  const std::vector<orient::RecordItem> items = orient::RecordItems(spec);
  if (items.size() != spec.items.size() + (spec.has_orientation ? 1 : 0)) {
    Fail("RecordItems has the wrong length", text, std::to_string(items.size()));
  }
  if (orient::OrientationValueCount(spec) != (spec.has_orientation ? items[0].width : 0)) {
    Fail("orientation width disagrees", text, "");
  }
  std::set<std::string> labels;
  int offset = 0;
  for (const orient::RecordItem& it : items) {
    if (it.offset != offset || it.width <= 0) Fail("item offsets not contiguous", text, it.label);
    if (!labels.insert(it.label).second) Fail("two items share a label", text, it.label);
    if (it.kind) {
      if (it.width != orient::InfoOf(*it.kind).value_count) Fail("item width", text, it.label);
      for (int k = 0; k < it.width; ++k) {
        if (!absl::StartsWith(names[it.offset + k], it.label + ".")) {
          Fail("value name not under its item's label", text, names[it.offset + k]);
        }
      }
    }
    offset += it.width;
  }
  if (offset != width) Fail("items do not add up to the value count", text, "");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const absl::string_view text(reinterpret_cast<const char*>(data), size);
  absl::StatusOr<orient::Spec> spec = orient::ParseSpec(text);
  if (!spec.ok()) {
    if (spec.status().code() != absl::StatusCode::kInvalidArgument) {
      Fail("error is not kInvalidArgument", text, spec.status().ToString());
    }
    return 0;
  }
  if (absl::Status v = orient::ValidateSpec(*spec); !v.ok()) {
    Fail("parsed spec fails ValidateSpec", text, v.ToString());
  }
  CheckLayout(*spec, text);
  const std::string formatted = orient::FormatSpec(*spec);
  absl::StatusOr<orient::Spec> again = orient::ParseSpec(formatted);
  if (!again.ok()) Fail("FormatSpec output does not parse", text, again.status().ToString());
  if (!SameSpec(*spec, *again)) Fail("round trip changed the spec", text, formatted);
  if (orient::FormatSpec(*again) != formatted) {
    Fail("FormatSpec is not a fixed point", text, formatted + " vs " + orient::FormatSpec(*again));
  }
  absl::StatusOr<orient::Spec> built = orient::BuildSpec(FieldsOf(*spec));
  if (!built.ok())
    Fail("BuildSpec refuses the parsed spec's fields", text, built.status().ToString());
  if (!SameSpec(*spec, *built)) {
    Fail("BuildSpec differs from ParseSpec", text, formatted + " vs " + orient::FormatSpec(*built));
  }
  return 0;
}

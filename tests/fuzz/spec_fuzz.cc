// Fuzz target for ParseSpec (orient/core/spec.h): any text either fails with kInvalidArgument or
// parses to a spec that passes ValidateSpec, whose canonical text parses back to the same
// spec and prints the same text again (FormatSpec is a fixed point).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "orient/core/spec.h"

namespace {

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
         SameFrame(a.frame, b.frame);
}

[[noreturn]] void Fail(const char* what, absl::string_view text, const std::string& detail) {
  std::fprintf(stderr, "spec_fuzz: %s\n  input: '%.*s'\n  %s\n", what,
               static_cast<int>(text.size()), text.data(), detail.c_str());
  std::abort();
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
  const int width = orient::ValueCount(*spec);
  if (width <= 0 || width > 9 || static_cast<int>(orient::ValueNames(*spec).size()) != width) {
    Fail("value count and names disagree", text, std::to_string(width));
  }
  const std::string formatted = orient::FormatSpec(*spec);
  absl::StatusOr<orient::Spec> again = orient::ParseSpec(formatted);
  if (!again.ok()) Fail("FormatSpec output does not parse", text, again.status().ToString());
  if (!SameSpec(*spec, *again)) Fail("round trip changed the spec", text, formatted);
  if (orient::FormatSpec(*again) != formatted) {
    Fail("FormatSpec is not a fixed point", text, formatted + " vs " + orient::FormatSpec(*again));
  }
  return 0;
}

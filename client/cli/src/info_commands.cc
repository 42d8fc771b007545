#include "orient/cli/info_commands.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/time/time.h"
#include "orient/cli/exit_codes.h"
#include "orient/client/status.h"

namespace orient::cli {
namespace {

// Appends `text` wrapped at `width` columns, every line after `indent` spaces.
void AppendWrapped(std::string* out, absl::string_view text, int indent, int width) {
  std::string line;
  const std::string pad(indent, ' ');
  for (absl::string_view word : absl::StrSplit(text, ' ', absl::SkipEmpty())) {
    if (!line.empty() && static_cast<int>(line.size() + 1 + word.size()) > width - indent) {
      absl::StrAppend(out, pad, line, "\n");
      line.clear();
    }
    if (!line.empty()) line.push_back(' ');
    absl::StrAppend(&line, word);
  }
  if (!line.empty()) absl::StrAppend(out, pad, line, "\n");
}

constexpr int kWidth = 100;

void AppendRepresentations(const v1::DescribeResponse& d, std::string* s) {
  absl::StrAppend(s, "\nRepresentations (values in order)\n");
  size_t names_width = 0;
  for (const v1::RepresentationInfo& r : d.representations()) {
    names_width = std::max(names_width, absl::StrJoin(r.value_names(), " ").size());
  }
  for (const v1::RepresentationInfo& r : d.representations()) {
    absl::StrAppend(
        s,
        absl::StrFormat("  %-10s %-*s  options: %s\n", r.name(), static_cast<int>(names_width),
                        absl::StrJoin(r.value_names(), " "),
                        r.options().empty() ? std::string("-") : absl::StrJoin(r.options(), " ")));
    if (!r.description().empty()) AppendWrapped(s, r.description(), 13, kWidth);
  }
}

// The record items (docs/conventions.md §8), laid out as the representations are.
void AppendItemKinds(const v1::DescribeResponse& d, std::string* s) {
  if (d.item_kinds().empty()) return;
  absl::StrAppend(
      s, "\nRecord items (+[NAME=]KIND:AXES after the orientation; values NAME.COMPONENT)\n");
  for (const v1::ItemKindInfo& k : d.item_kinds()) {
    const std::string components =
        k.component_names_size() <= 3
            ? absl::StrJoin(k.component_names(), " ")
            : absl::StrCat(k.component_names(0), " ", k.component_names(1), " ... ",
                           k.component_names(k.component_names_size() - 1));
    absl::StrAppend(
        s, absl::StrFormat("  %-10s %-2d values %-17s options: %s%s\n", k.name(), k.value_count(),
                           components,
                           k.options().empty() ? std::string("-") : absl::StrJoin(k.options(), " "),
                           k.axial() ? " (axial)" : ""));
    if (!k.description().empty()) AppendWrapped(s, k.description(), 13, kWidth);
  }
}

void AppendSequences(const v1::DescribeResponse& d, std::string* s) {
  if (d.sequences().empty()) return;
  absl::StrAppend(s, "\nEuler sequences (euler:SEQ; UPPERCASE intrinsic, lowercase extrinsic)\n");
  for (const v1::EulerSequenceInfo& q : d.sequences()) {
    absl::StrAppend(s, absl::StrFormat("  %-4s %-11s %-26s middle angle in %s\n", q.text(),
                                       q.proper() ? "proper" : "Tait-Bryan", q.formula(),
                                       q.middle_angle_range()));
  }
}

void AppendOptionsAndUnits(const v1::DescribeResponse& d, std::string* s) {
  if (!d.options().empty()) {
    absl::StrAppend(s, "\nOptions\n");
    for (const v1::OptionInfo& o : d.options()) {
      std::string head =
          absl::StrFormat("  %-15s on %s", o.name(), absl::StrJoin(o.applies_to(), ", "));
      if (o.is_default()) absl::StrAppend(&head, "; the default");
      if (!o.conflicts_with().empty()) {
        absl::StrAppend(&head, "; excludes ", absl::StrJoin(o.conflicts_with(), ", "));
      }
      absl::StrAppend(s, head, "\n");
      if (!o.description().empty()) AppendWrapped(s, o.description(), 18, kWidth);
    }
  }
  if (!d.units().empty()) {
    std::vector<std::string> units;
    for (const v1::UnitInfo& u : d.units()) {
      units.push_back(u.is_default() ? absl::StrCat(u.name(), " (default)") : u.name());
    }
    absl::StrAppend(s, "\nAngle units: ", absl::StrJoin(units, ", "), "\n");
  }
}

// The resampling methods (docs/conventions.md §9), as --resample_method takes them.
void AppendResampleMethods(const v1::DescribeResponse& d, std::string* s) {
  if (d.resample_methods().empty()) return;
  absl::StrAppend(s, "\nResampling methods (--resample_method, with --resample_hz)\n");
  for (const v1::ResampleMethodInfo& m : d.resample_methods()) {
    absl::StrAppend(s, "  ", m.name(), m.is_default() ? " (default)" : "", "\n");
    if (!m.description().empty()) AppendWrapped(s, m.description(), 13, kWidth);
  }
}

void AppendFrames(const v1::DescribeResponse& d, std::string* s) {
  if (!d.frame_letters().empty()) {
    std::vector<std::string> both, world;
    for (const v1::FrameLetterInfo& l : d.frame_letters()) {
      (l.world_only() ? world : both).push_back(absl::StrCat(l.letter(), " ", l.meaning()));
    }
    absl::StrAppend(s, "\nFrames (@WORLD/BODY: what +x +y +z point at, or @PRESET)\n");
    absl::StrAppend(s, "  letters: ", absl::StrJoin(both, ", "), "\n");
    if (!world.empty()) {
      absl::StrAppend(s, "  world triads only: ", absl::StrJoin(world, ", "), "\n");
    }
  }
  if (!d.presets().empty()) {
    absl::StrAppend(s, "\nFrame presets\n");
    for (const v1::PresetInfo& p : d.presets()) {
      absl::StrAppend(s, absl::StrFormat("  @%-12s world %-4s body %-4s %s\n", p.name(), p.world(),
                                         p.body(), p.used_by()));
    }
  }
}

void AppendLimits(const v1::DescribeResponse& d, std::string* s) {
  if (d.has_limits()) {
    const v1::Limits& l = d.limits();
    absl::StrAppend(
        s, "\nLimits: at most ", l.max_batch_samples(), " samples per batch, messages up to ",
        l.max_message_bytes(), " bytes; ",
        l.max_streams() > 0 ? absl::StrCat("at most ", l.max_streams(), " streams")
                            : std::string("no stream limit"),
        ", ",
        l.stream_idle_timeout_ms() > 0
            ? absl::StrCat("idle streams ended after ",
                           absl::FormatDuration(absl::Milliseconds(l.stream_idle_timeout_ms())))
            : std::string("idle streams kept"),
        l.max_detect_samples() > 0
            ? absl::StrCat("; detect: at most ", l.max_detect_samples(), " samples of each kind")
            : std::string(),
        "\n");
  }
  if (d.has_tolerances()) {
    const v1::Tolerances& t = d.tolerances();
    absl::StrAppend(
        s,
        absl::StrFormat("Tolerances: quaternion norm >= %g; matrix orthonormal within %g; "
                        "gimbal lock within %g rad",
                        t.min_quaternion_norm(), t.orthonormal_tolerance(),
                        t.gimbal_lock_tolerance_rad()),
        t.covariance_tolerance() > 0
            ? absl::StrFormat("; covariances symmetric and positive semi-definite within %g "
                              "of their largest entry",
                              t.covariance_tolerance())
            : "",
        "\n");
  }
}

}  // namespace

std::string FormatDescribe(const v1::DescribeResponse& d) {
  std::string s;
  absl::StrAppend(&s, "orientd ", d.server_version(), " (API ", d.api_version(), ")\n");
  if (!d.spec_syntax().empty()) {
    absl::StrAppend(&s, "\nSpecs\n");
    for (absl::string_view line : absl::StrSplit(d.spec_syntax(), '\n')) {
      AppendWrapped(&s, line, 2, kWidth);
    }
  }
  AppendRepresentations(d, &s);
  AppendItemKinds(d, &s);
  AppendSequences(d, &s);
  AppendOptionsAndUnits(d, &s);
  AppendResampleMethods(d, &s);
  AppendFrames(d, &s);
  AppendLimits(d, &s);
  return s;
}

int RunDescribe(const client::OrientClient& client, bool json, std::ostream& out,
                std::ostream& err) {
  absl::StatusOr<v1::DescribeResponse> d = client.Describe();
  if (!d.ok()) {
    err << "orient describe: " << client::StatusLine(d.status()) << "\n";
    return kExitFailure;
  }
  if (json) {
    std::string text;
    google::protobuf::util::JsonPrintOptions print;
    print.add_whitespace = true;
    print.preserve_proto_field_names = true;
    if (!google::protobuf::util::MessageToJsonString(*d, &text, print).ok()) {
      err << "orient describe: the answer could not be printed as JSON\n";
      return kExitFailure;
    }
    out << text;
    if (text.empty() || text.back() != '\n') out << "\n";
  } else {
    out << FormatDescribe(*d);
  }
  return kExitOk;
}

int RunHealth(const client::OrientClient& client, absl::string_view service, std::ostream& out,
              std::ostream& err) {
  auto status = client.Health(service);
  if (!status.ok()) {
    err << "orient health: " << client::StatusLine(status.status()) << "\n";
    return kExitFailure;
  }
  out << client::ServingStatusName(*status) << "\n";
  return *status == grpc::health::v1::HealthCheckResponse::SERVING ? kExitOk : kExitFailure;
}

}  // namespace orient::cli

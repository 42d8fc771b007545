#include "orient/cli/detect_output.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "orient/cli/csv.h"

namespace orient::cli {
namespace {

constexpr double kDegPerRad = 180 / 3.14159265358979323846;

// ---- The table ----

// Writes rows of cells with each column as wide as its widest cell, two spaces apart.
void AppendAligned(const std::vector<std::vector<std::string>>& rows, absl::string_view indent,
                   std::string* s) {
  std::vector<size_t> width;
  for (const auto& row : rows) {
    width.resize(std::max(width.size(), row.size()), 0);
    for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  for (const auto& row : rows) {
    std::string line(indent);
    for (size_t c = 0; c < row.size(); ++c) {
      absl::StrAppend(&line, row[c]);
      if (c + 1 < row.size()) line.append(width[c] - row[c].size() + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    absl::StrAppend(s, line, "\n");
  }
}

// Three significant digits, or three decimals; "-" for NaN (no gyroscope).
std::string Short(double v, bool decimals = false) {
  if (!std::isfinite(v)) return "-";
  return decimals ? absl::StrFormat("%.3f", v) : absl::StrFormat("%.3g", v);
}

// "= quat:wxyz; JPL quaternion …": the other spellings, then the notes.
std::string Equivalents(const v1::DetectCandidate& c) {
  std::vector<std::string> parts;
  if (c.equivalent_size() > 0)
    parts.push_back(absl::StrCat("= ", absl::StrJoin(c.equivalent(), ", ")));
  for (const std::string& n : c.notes()) parts.push_back(n);
  return absl::StrJoin(parts, "; ");
}

std::string WorldUp(const v1::DetectCandidate& c) {
  if (c.consistent_presets_size() == 0) return c.world_up();
  return absl::StrCat(c.world_up(), " (", absl::StrJoin(c.consistent_presets(), ", "), ")");
}

void AppendCandidates(const v1::DetectResponse& r, int max_candidates, std::string* s) {
  std::vector<std::vector<std::string>> rows = {{"#", "spec", "world up (presets)", "score",
                                                 "residual m/s2", "gravity m/s2",
                                                 "gyro misfit rad/s", "equivalent / notes"}};
  const int shown = std::min(r.candidates_size(), std::max(max_candidates, 0));
  for (int i = 0; i < shown; ++i) {
    const v1::DetectCandidate& c = r.candidates(i);
    rows.push_back({absl::StrCat(i + 1), c.spec(), WorldUp(c), Short(c.score()),
                    Short(c.residual_m_s2()), Short(c.gravity_m_s2(), true),
                    Short(c.gyro_rms_rad_s()), Equivalents(c)});
  }
  AppendAligned(rows, "  ", s);
  if (r.candidates_size() > shown) {
    absl::StrAppend(s, "  ... and ", r.candidates_size() - shown,
                    " more readings, each fitting worse (--json lists them all)\n");
  }
}

// ---- JSON ----

std::string JsonString(absl::string_view text) {
  std::string out = "\"";
  for (const char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20) {
          out += absl::StrFormat("\\u%04x", c);
        } else {
          out.push_back(ch);  // UTF-8 passes through
        }
    }
  }
  return out + "\"";
}

// JSON has no NaN or infinity.
std::string JsonNumber(double v) { return std::isfinite(v) ? FormatDouble(v) : "null"; }

template <typename Strings>
std::string JsonStrings(const Strings& list) {
  std::vector<std::string> items;
  for (const std::string& s : list) items.push_back(JsonString(s));
  return absl::StrCat("[", absl::StrJoin(items, ", "), "]");
}

std::string JsonCandidate(const v1::DetectCandidate& c) {
  return absl::StrCat("{\"spec\": ", JsonString(c.spec()),
                      ", \"equivalent\": ", JsonStrings(c.equivalent()),
                      ", \"world_up\": ", JsonString(c.world_up()),
                      ", \"consistent_presets\": ", JsonStrings(c.consistent_presets()),
                      ", \"score\": ", JsonNumber(c.score()),
                      ", \"residual_m_s2\": ", JsonNumber(c.residual_m_s2()),
                      ", \"gravity_m_s2\": ", JsonNumber(c.gravity_m_s2()),
                      ", \"gyro_rms_rad_s\": ", JsonNumber(c.gyro_rms_rad_s()),
                      ", \"notes\": ", JsonStrings(c.notes()), "}");
}

}  // namespace

std::string VerdictName(v1::DetectVerdict verdict) {
  switch (verdict) {
    case v1::DETECT_VERDICT_CONFIDENT:
      return "confident";
    case v1::DETECT_VERDICT_AMBIGUOUS:
      return "ambiguous";
    case v1::DETECT_VERDICT_INSUFFICIENT:
      return "insufficient";
    case v1::DETECT_VERDICT_NO_FIT:
      return "no_fit";
    default:
      return "unspecified";
  }
}

std::string FormatDetectTable(const v1::DetectResponse& r, int max_candidates) {
  std::string s;
  AppendAligned({{"verdict", VerdictName(r.verdict())}, {"reason", r.reason()}}, "", &s);
  if (r.candidates_size() > 0) {
    absl::StrAppend(&s, "\ncandidates, best first (each spec is a `from` without its frame):\n");
    AppendCandidates(r, max_candidates, &s);
  }
  if (r.undetermined_size() > 0) {
    absl::StrAppend(&s, "\nthe data cannot tell:\n");
    for (const std::string& u : r.undetermined()) absl::StrAppend(&s, "  - ", u, "\n");
  }
  absl::StrAppendFormat(&s,
                        "\ndata: %d orientation and %d IMU samples; %d pairs (within %s), %d "
                        "saturated, %d rejected;\n      attitude range %.1f deg; %d readings "
                        "tried\n",
                        r.orientation_samples(), r.imu_samples(), r.pairs(),
                        absl::FormatDuration(absl::Nanoseconds(r.pair_tolerance_ns())),
                        r.saturated(), r.rejected(), r.attitude_range_rad() * kDegPerRad,
                        r.readings_tried());
  return s;
}

std::string FormatDetectJson(const v1::DetectResponse& r) {
  std::vector<std::string> candidates;
  for (const v1::DetectCandidate& c : r.candidates()) candidates.push_back(JsonCandidate(c));
  return absl::StrCat(
      "{\"verdict\": ", JsonString(VerdictName(r.verdict())),
      ", \"reason\": ", JsonString(r.reason()), ",\n \"candidates\": [",
      candidates.empty() ? "" : absl::StrCat("\n  ", absl::StrJoin(candidates, ",\n  ")),
      "],\n \"undetermined\": ", JsonStrings(r.undetermined()), ",\n \"pairs\": ", r.pairs(),
      ", \"saturated\": ", r.saturated(), ", \"rejected\": ", r.rejected(),
      ", \"orientation_samples\": ", r.orientation_samples(),
      ", \"imu_samples\": ", r.imu_samples(),
      ", \"attitude_range_rad\": ", JsonNumber(r.attitude_range_rad()),
      ", \"pair_tolerance_ns\": ", r.pair_tolerance_ns(),
      ", \"readings_tried\": ", r.readings_tried(), "}\n");
}

}  // namespace orient::cli

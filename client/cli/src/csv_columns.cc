#include "orient/cli/csv_columns.h"

#include <algorithm>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "orient/base/status_macros.h"

namespace orient::cli {
namespace {

// A header field without a leading '#' and a trailing "[unit]": "#timestamp [ns]" → "timestamp".
absl::string_view BareName(absl::string_view field) {
  field = absl::StripAsciiWhitespace(field);
  if (absl::ConsumePrefix(&field, "#")) field = absl::StripLeadingAsciiWhitespace(field);
  if (absl::EndsWith(field, "]")) {
    const size_t open = field.rfind('[');
    if (open != absl::string_view::npos) field = field.substr(0, open);
  }
  return absl::StripTrailingAsciiWhitespace(field);
}

bool IsIndex(absl::string_view selector) {
  return !selector.empty() && std::all_of(selector.begin(), selector.end(), absl::ascii_isdigit);
}

// The field index `selector` names in `header` (empty: the file has none).
absl::StatusOr<int> FindColumn(absl::string_view flag, absl::string_view file,
                               absl::string_view selector, const std::vector<std::string>& header,
                               bool has_header) {
  if (IsIndex(selector)) {
    int index;
    if (!absl::SimpleAtoi(selector, &index) ||
        (has_header && index >= static_cast<int>(header.size()))) {
      return absl::InvalidArgumentError(absl::StrCat("--", flag, ": column ", selector, " is past ",
                                                     file, "'s last column (", header.size(),
                                                     " columns, numbered from 0)"));
    }
    return index;
  }
  if (!has_header) {
    return absl::InvalidArgumentError(absl::StrCat("--", flag, ": ", file,
                                                   " has no header line, so column '", selector,
                                                   "' cannot be found by name: give 0-based "
                                                   "indices instead"));
  }
  std::vector<int> bare;
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == selector) return static_cast<int>(i);
    if (BareName(header[i]) == BareName(selector)) bare.push_back(static_cast<int>(i));
  }
  if (bare.size() == 1) return bare[0];
  if (bare.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--", flag, ": ", file, " has no column '", selector,
                     "' (its columns: ", absl::StrJoin(header, ", "), ")"));
  }
  return absl::InvalidArgumentError(absl::StrCat("--", flag, ": '", selector, "' matches ",
                                                 bare.size(), " columns of ", file,
                                                 ": name one exactly or by index"));
}

std::string ColumnName(const std::vector<std::string>& header, int index) {
  if (index < static_cast<int>(header.size()) && !header[index].empty()) return header[index];
  return absl::StrCat("column ", index);
}

}  // namespace

absl::StatusOr<std::vector<std::string>> ParseColumnList(absl::string_view flag,
                                                         absl::string_view text) {
  if (absl::StripAsciiWhitespace(text).empty()) {
    return absl::InvalidArgumentError(absl::StrCat("--", flag, " is empty"));
  }
  std::vector<std::string> selectors;
  for (absl::string_view s : SplitCsvLine(text)) {
    if (s.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--", flag, "='", text, "' has an empty column name"));
    }
    selectors.emplace_back(s);
  }
  return selectors;
}

absl::StatusOr<ColumnReader> ColumnReader::Open(std::istream* in, std::string name,
                                                std::vector<ColumnGroup> groups) {
  ColumnReader reader(in, std::move(name));
  std::vector<std::string> header;
  std::string line;
  int64_t number;
  if (reader.lines_.Next(&line, &number)) {
    if (LooksLikeHeader(line)) {
      reader.has_header_ = true;
      for (absl::string_view f : SplitCsvLine(line)) header.emplace_back(f);
    } else {
      reader.first_data_line_ = std::move(line);
      reader.first_data_number_ = number;
    }
  }
  for (const ColumnGroup& g : groups) {
    Resolved r;
    GroupSamples names;
    for (size_t k = 0; k < g.columns.size(); ++k) {
      const std::string& flag = k < g.column_flags.size() ? g.column_flags[k] : g.columns_flag;
      ORIENT_ASSIGN_OR_RETURN(
          int index, FindColumn(flag, reader.name_, g.columns[k], header, reader.has_header_));
      r.columns.push_back(index);
      names.names.push_back(ColumnName(header, index));
    }
    ORIENT_ASSIGN_OR_RETURN(
        r.time, FindColumn(g.time_flag, reader.name_, g.time, header, reader.has_header_));
    names.time_name = ColumnName(header, r.time);
    r.unit = g.time_unit;
    r.what = g.what;
    reader.groups_.push_back(std::move(r));
    reader.prototypes_.push_back(std::move(names));
  }
  return reader;
}

absl::StatusOr<std::vector<GroupSamples>> ColumnReader::ReadAll() {
  std::vector<GroupSamples> out = prototypes_;
  const auto read = [&](absl::string_view line, int64_t number) -> absl::Status {
    line_number_ = number;
    ++rows_;
    absl::Status s = ReadRow(line, &out);
    if (s.ok()) return s;
    return absl::InvalidArgumentError(absl::StrCat(name_, ":", number, ": ", s.message()));
  };
  if (first_data_line_.has_value()) {
    ORIENT_RETURN_IF_ERROR(read(*first_data_line_, first_data_number_));
    first_data_line_.reset();
  }
  std::string line;
  int64_t number;
  while (lines_.Next(&line, &number)) ORIENT_RETURN_IF_ERROR(read(line, number));
  if (lines_.failed()) {
    return absl::DataLossError(absl::StrCat(name_, ": read error after line ", line_number_));
  }
  return out;
}

absl::Status ColumnReader::ReadRow(absl::string_view line, std::vector<GroupSamples>* out) {
  const std::vector<absl::string_view> fields = SplitCsvLine(line);
  for (size_t g = 0; g < groups_.size(); ++g) {
    const Resolved& r = groups_[g];
    GroupSamples& samples = (*out)[g];
    const int need = 1 + std::max(r.time, *std::max_element(r.columns.begin(), r.columns.end()));
    if (static_cast<int>(fields.size()) < need) {
      return absl::InvalidArgumentError(absl::StrCat(fields.size(), " fields, but column ",
                                                     need - 1, " is read (numbered from 0)"));
    }
    const size_t empty =
        std::count_if(r.columns.begin(), r.columns.end(), [&](int c) { return fields[c].empty(); });
    if (empty == r.columns.size()) continue;  // no sample of this group on this row
    for (size_t k = 0; k < r.columns.size(); ++k) {
      const absl::string_view f = fields[r.columns[k]];
      double v;
      if (f.empty() || !absl::SimpleAtod(f, &v)) {
        return absl::InvalidArgumentError(
            f.empty() ? absl::StrCat(samples.names[k], " is empty, though the row has other ",
                                     r.what, " values")
                      : absl::StrCat(samples.names[k], " '", f, "' is not a number"));
      }
      samples.values.push_back(v);
    }
    int64_t ns;
    const absl::string_view t = fields[r.time];
    if (t.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(r.what, " time ", samples.time_name, " is empty"));
    }
    absl::Status parsed = ParseTime(t, r.unit, &ns);
    if (!parsed.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat(r.what, " time ", samples.time_name, ": ", parsed.message()));
    }
    if (!samples.times_ns.empty() && ns < samples.times_ns.back()) {
      return absl::InvalidArgumentError(absl::StrCat(r.what, " time ", samples.time_name, "=", t,
                                                     " is before the previous ", r.what,
                                                     " sample's (times must not decrease)"));
    }
    samples.times_ns.push_back(ns);
  }
  return absl::OkStatus();
}

}  // namespace orient::cli

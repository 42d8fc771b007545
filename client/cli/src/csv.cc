#include "orient/cli/csv.h"

#include <cmath>
#include <cstdio>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace orient::cli {
namespace {

// Parses a whole field as a double; true on success.
bool ParseNumber(absl::string_view field, double* value) {
  if (field.empty()) return false;
  return absl::SimpleAtod(field, value);
}

// "time, w, x, y, z": the names of a row's fields, for messages.
std::string FieldNames(const RowFormat& format) {
  std::vector<std::string> names;
  if (format.time_column) names.push_back("time");
  for (int i = 0; i < format.width; ++i) {
    names.push_back(i < static_cast<int>(format.names.size()) ? format.names[i]
                                                              : absl::StrCat("v", i + 1));
  }
  return absl::StrJoin(names, ", ");
}

}  // namespace

std::vector<absl::string_view> SplitCsvLine(absl::string_view line) {
  std::vector<absl::string_view> fields = absl::StrSplit(line, ',');
  for (absl::string_view& f : fields) f = absl::StripAsciiWhitespace(f);
  return fields;
}

bool LooksLikeHeader(absl::string_view line) {
  line = absl::StripLeadingAsciiWhitespace(line);
  if (absl::StartsWith(line, "#")) return true;
  for (absl::string_view field : SplitCsvLine(line)) {
    double ignored;
    if (ParseNumber(field, &ignored)) return false;
  }
  return true;
}

bool LineReader::Next(std::string* line, int64_t* number) {
  while (std::getline(*in_, *line)) {
    ++number_;
    if (!line->empty() && line->back() == '\r') line->pop_back();
    if (absl::StripAsciiWhitespace(*line).empty()) continue;
    *number = number_;
    return true;
  }
  return false;
}

absl::Status ParseRow(absl::string_view line, const RowFormat& format, ParsedRow* row) {
  const std::vector<absl::string_view> fields = SplitCsvLine(line);
  const int expected = format.width + (format.time_column ? 1 : 0);
  if (static_cast<int>(fields.size()) != expected) {
    return absl::InvalidArgumentError(absl::StrCat("expected ", expected, " fields (",
                                                   FieldNames(format), "), found ", fields.size()));
  }
  row->values.clear();
  int f = 0;
  if (format.time_column) {
    if (fields[0].empty()) {
      return absl::InvalidArgumentError("field 1 (time) is empty");
    }
    row->time.assign(fields[0].data(), fields[0].size());
    f = 1;
  } else {
    row->time.clear();
  }
  for (int i = 0; i < format.width; ++i, ++f) {
    const std::string name =
        i < static_cast<int>(format.names.size()) ? format.names[i] : absl::StrCat("v", i + 1);
    if (fields[f].empty()) {
      return absl::InvalidArgumentError(absl::StrCat("field ", f + 1, " (", name, ") is empty"));
    }
    double v;
    if (!ParseNumber(fields[f], &v)) {
      return absl::InvalidArgumentError(
          absl::StrCat("field ", f + 1, " (", name, ") '", fields[f], "' is not a number"));
    }
    row->values.push_back(v);
  }
  return absl::OkStatus();
}

std::string FormatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof(buffer), "%.17g", v);
  return std::string(buffer, n);
}

void CsvWriter::WriteHeader(absl::Span<const std::string> fields) {
  *out_ << absl::StrJoin(fields, ",") << '\n';
}

void CsvWriter::WriteRow(absl::string_view time, bool with_time, absl::Span<const double> values) {
  buffer_.clear();
  if (with_time) buffer_.append(time.data(), time.size());
  for (size_t i = 0; i < values.size(); ++i) {
    if (with_time || i > 0) buffer_.push_back(',');
    buffer_.append(FormatDouble(values[i]));
  }
  buffer_.push_back('\n');
  out_->write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
}

}  // namespace orient::cli

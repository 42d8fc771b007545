// Fuzz target for the CLI's CSV reader (orient/cli/csv.h). The first byte chooses the row
// format (width 1..9, time column or not); the rest is the file, read line by line as the
// CLI does. Checked: no crash; a row parses to exactly `width` values and the time field
// verbatim, or fails with kInvalidArgument; a parsed row written back by CsvWriter and
// parsed again gives the same values (bit for bit, NaN as NaN) and the same time.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

#include "absl/status/status.h"
#include "orient/cli/csv.h"

namespace {

[[noreturn]] void Fail(const char* what, const std::string& line, const std::string& detail) {
  std::fprintf(stderr, "csv_fuzz: %s\n  line: '%s'\n  %s\n", what, line.c_str(), detail.c_str());
  std::abort();
}

bool SameValue(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  orient::cli::RowFormat format;
  format.width = 1 + data[0] % 9;
  format.time_column = (data[0] & 0x80) != 0;
  if (data[0] & 0x40) {
    for (int i = 0; i < format.width; ++i) format.names.push_back("n" + std::to_string(i));
  }
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  orient::cli::LineReader lines(&in);
  std::string line;
  int64_t number = 0, last = 0;
  while (lines.Next(&line, &number)) {
    if (number <= last) Fail("line numbers do not increase", line, std::to_string(number));
    last = number;
    (void)orient::cli::LooksLikeHeader(line);
    orient::cli::ParsedRow row;
    absl::Status s = orient::cli::ParseRow(line, format, &row);
    if (!s.ok()) {
      if (s.code() != absl::StatusCode::kInvalidArgument) Fail("wrong code", line, s.ToString());
      continue;
    }
    if (static_cast<int>(row.values.size()) != format.width) {
      Fail("wrong value count", line, std::to_string(row.values.size()));
    }
    std::ostringstream out;
    orient::cli::CsvWriter writer(&out);
    writer.WriteRow(row.time, format.time_column, row.values);
    std::string written = out.str();
    if (written.empty() || written.back() != '\n') Fail("row not terminated", line, written);
    written.pop_back();
    orient::cli::ParsedRow back;
    s = orient::cli::ParseRow(written, format, &back);
    // A time field that holds a comma cannot exist (it was split off); one that is only
    // whitespace was rejected above. So the written row must parse.
    if (!s.ok()) Fail("written row does not parse", line, written + ": " + s.ToString());
    if (back.time != row.time) Fail("time changed", line, written);
    for (int i = 0; i < format.width; ++i) {
      if (!SameValue(back.values[i], row.values[i])) Fail("value changed", line, written);
    }
  }
  return 0;
}

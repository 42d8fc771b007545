// CSV for the `orient` CLI: one sample per line, its values in the spec's order, comma-
// separated; an optional header line; an optional leading time column passed through as text.
//
//   LineReader lines(&std::cin);
//   std::string line; int64_t number;
//   while (lines.Next(&line, &number)) {
//     ParsedRow row;
//     absl::Status s = ParseRow(line, {.width = 4, .time_column = true}, &row);
//     // s: "expected 5 fields (time, w, x, y, z), found 3"
//   }
//   CsvWriter out(&std::cout);
//   out.WriteRow("1403715524922000000", {90, 0, 0});   // 1403715524922000000,90,0,0
//
// The format, exactly:
//  - Fields are separated by commas; ASCII whitespace around a field is ignored; no quoting
//    (the data are numbers). A trailing '\r' (CRLF files) is dropped. Blank lines are skipped
//    (their numbers still count).
//  - A value is a decimal or scientific number as strtod reads it, or nan / inf (which the
//    server then rejects for that sample, naming the value).
//  - The time field is not interpreted: it is copied to the output byte for byte, so that a
//    19-digit nanosecond timestamp survives.
//  - Output values have 17 significant digits (%.17g): every double reads back exactly.
#ifndef ORIENT_CLIENT_CPP_CSV_H_
#define ORIENT_CLIENT_CPP_CSV_H_

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace orient::cli {

// Splits `line` at commas and trims ASCII whitespace around each field.
std::vector<absl::string_view> SplitCsvLine(absl::string_view line);

// Returns true if `line` is a header rather than data: it starts with '#' (as EuRoC's
// "#timestamp, p_RS_R_x [m], …") or none of its fields is a number.
bool LooksLikeHeader(absl::string_view line);

// Reads lines from a stream, numbering them from 1 and skipping blank ones.
class LineReader {
 public:
  explicit LineReader(std::istream* in) : in_(in) {}

  // Reads the next non-blank line (without its '\n' or '\r\n'). Returns false at the end of
  // the input or on a read error (see failed()).
  bool Next(std::string* line, int64_t* number);

  // True if reading stopped on an I/O error rather than the end of the input.
  bool failed() const { return in_->bad(); }

 private:
  std::istream* in_;
  int64_t number_ = 0;
};

struct RowFormat {
  int width = 0;                   // k: values per sample
  bool time_column = false;        // a leading time field comes first
  std::vector<std::string> names;  // the k values' names, for messages ("w", "x", …)
};

struct ParsedRow {
  std::string time;            // the time field, verbatim (time_column only)
  std::vector<double> values;  // k values
};

// Parses one data line. Errors (kInvalidArgument) say what was wrong, without the line
// number (the caller adds it): "expected 4 fields (w, x, y, z), found 3",
// "field 2 (x) is empty", "field 3 (y) 'abc' is not a number".
absl::Status ParseRow(absl::string_view line, const RowFormat& format, ParsedRow* row);

// Formats `v` with 17 significant digits ("0.70710678118654757", "90", "-1.2e-17"); NaN and
// infinities as "nan", "inf", "-inf".
std::string FormatDouble(double v);

// Writes CSV lines to a stream.
class CsvWriter {
 public:
  explicit CsvWriter(std::ostream* out) : out_(out) {}

  // Writes `fields` joined by commas.
  void WriteHeader(absl::Span<const std::string> fields);
  // Writes the row's values, after `time` when `with_time` is true.
  void WriteRow(absl::string_view time, bool with_time, absl::Span<const double> values);
  // Flushes the stream.
  void Flush() { out_->flush(); }
  // False once a write has failed (a closed pipe, a full disk).
  bool ok() const { return static_cast<bool>(*out_); }

 private:
  std::ostream* out_;
  std::string buffer_;
};

}  // namespace orient::cli

#endif  // ORIENT_CLIENT_CPP_CSV_H_

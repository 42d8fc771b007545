// Columns of a CSV log picked by header name or 0-based index, each group of columns with its
// own time column as integer nanoseconds: how `orient detect` reads its orientation and IMU
// logs, which may be two files or one.
//
//   ColumnGroup q{.what = "orientation", .columns_flag = "orientation_columns",
//                 .columns = {"q_w", "q_x", "q_y", "q_z"}, .time_flag = "orientation_time",
//                 .time = "timestamp_us", .time_unit = TimeUnit::kMicroseconds};
//   ORIENT_ASSIGN_OR_RETURN(ColumnReader reader, ColumnReader::Open(&in, "attitude.csv", {q}));
//   ORIENT_ASSIGN_OR_RETURN(std::vector<GroupSamples> samples, reader.ReadAll());
//   // samples[0].values: 4 per row, samples[0].times_ns: one per row
//
// The format is csv.h's (commas, whitespace trimmed, no quoting, CRLF and blank lines
// allowed), with these rules on top:
//  - The first non-blank line is a header if LooksLikeHeader says so (it starts with '#' or
//    holds no number). A column is named by its header field exactly, or by the field without
//    a leading '#' and a trailing "[unit]" ("timestamp" for "#timestamp [ns]", "q_RS_w" for
//    EuRoC's "q_RS_w []"); a selector of digits only is a 0-based index.
//  - A row may hold more fields than the groups use. A row where every value column of a
//    group is empty holds no sample of that group (a log of two streams joined by time, the
//    other stream's columns left blank); one where only some are is a bad row.
//  - Times are exact decimals in the group's unit (time_column.h) and must not decrease from
//    one sample of a group to the next.
#ifndef ORIENT_CLIENT_CPP_CSV_COLUMNS_H_
#define ORIENT_CLIENT_CPP_CSV_COLUMNS_H_

#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "orient/cli/csv.h"
#include "orient/cli/time_column.h"

namespace orient::cli {

// Splits a --*_columns flag's value "a,b,c" into its selectors (whitespace trimmed). Errors
// (kInvalidArgument) name the flag: an empty list or an empty selector.
absl::StatusOr<std::vector<std::string>> ParseColumnList(absl::string_view flag,
                                                         absl::string_view text);

// Which columns make one kind of sample, and where its time is.
struct ColumnGroup {
  std::string what;          // "orientation", "IMU": for messages
  std::string columns_flag;  // "orientation_columns": for messages
  // The flag of each column where they come from several ("accel_columns" ×3, "gyro_columns"
  // ×3); empty: columns_flag for all.
  std::vector<std::string> column_flags;
  std::vector<std::string> columns;  // header names or 0-based indices, in the values' order
  std::string time_flag;             // "orientation_time": for messages
  std::string time = "0";            // a header name or 0-based index
  TimeUnit time_unit = TimeUnit::kNanoseconds;
};

// One group's samples, in file order.
struct GroupSamples {
  std::vector<double> values;      // columns.size() per sample
  std::vector<int64_t> times_ns;   // one per sample
  std::vector<std::string> names;  // each value column's header field, or "column N"
  std::string time_name;           // the time column's, likewise
};

class ColumnReader {
 public:
  // Reads the header, if there is one, and finds every group's columns. Errors
  // (kInvalidArgument, usage errors naming the flag and `name`): a name the header does not
  // have (the message lists the header's fields), a name given to a file with no header, a
  // name two fields match, an index past the header's last field.
  static absl::StatusOr<ColumnReader> Open(std::istream* in, std::string name,
                                           std::vector<ColumnGroup> groups);

  // Reads every row. Errors (kInvalidArgument, bad rows: "NAME:LINE: what was wrong"): too few
  // fields, a value that is not a number, some of a group's values empty, an empty or bad
  // time, a time before the group's previous one; kDataLoss for a read error.
  absl::StatusOr<std::vector<GroupSamples>> ReadAll();

  // Data rows read so far (blank lines and the header not counted).
  int64_t rows() const { return rows_; }
  bool has_header() const { return has_header_; }

 private:
  // A group's columns as field indices.
  struct Resolved {
    std::vector<int> columns;
    int time = 0;
    TimeUnit unit = TimeUnit::kNanoseconds;
    std::string what;
  };

  ColumnReader(std::istream* in, std::string name) : lines_(in), name_(std::move(name)) {}

  // Adds one data line's samples to `out`.
  absl::Status ReadRow(absl::string_view line, std::vector<GroupSamples>* out);

  LineReader lines_;
  std::string name_;
  std::vector<Resolved> groups_;
  std::vector<GroupSamples> prototypes_;        // the names, for ReadAll's result
  std::optional<std::string> first_data_line_;  // read while looking for a header
  int64_t first_data_number_ = 0;
  int64_t line_number_ = 0;  // of the row being read, for messages
  int64_t rows_ = 0;
  bool has_header_ = false;
};

}  // namespace orient::cli

#endif  // ORIENT_CLIENT_CPP_CSV_COLUMNS_H_

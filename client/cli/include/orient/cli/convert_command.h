// `orient convert`: CSV rows in, converted CSV rows out, through one ConvertStream.
//
//   ConvertOptions options{.from = "quat@ned", .to = "rpy:deg@ros", .time_column = true};
//   int code = RunConvert(client, options, std::cin, std::cout, std::cerr);
//
// How it runs: the first request carries only the two specs and the stream options, so that a
// bad spec or option fails at once with the server's message and the server's ConversionInfo
// gives the input width and the output value names (the client never parses a spec itself,
// nor judges an option's range). Then one thread reads rows and
// sends batches of up to `batch_size` samples, at most `max_in_flight` batches ahead, while
// this thread reads the answers in order and writes each good row. Every batch is checked to
// have come back, in order, by sequence number (ConvertStream).
//
// Bad rows (a wrong field count, an empty or non-numeric field — found here — or a sample the
// server rejects: NaN, a zero quaternion, a matrix that is not a rotation, …) are reported on
// `err` as "NAME:LINE: what was wrong". With OnError::kFail every row before the first bad one
// is written and the command stops; with OnError::kSkip every bad row is reported, every good
// row is written in order, and the exit code is kExitBadRows at the end. Timestamps out of
// order are bad rows too (the server's TIMESTAMP_OUT_OF_ORDER). At the end, the stream's
// summary (samples in and out, errors by kind, gimbal-locked outputs, gaps; derived outputs
// one-sided or unavailable when any) goes to `err`, after a note for each of the first gaps.
//
// Derived items (docs/conventions.md §9), e.g. --to='ypr:deg+angvel:body:derived:deg': the
// rates come from the rows' times, so they need time_column (times in time_unit, default
// ns). Each row is answered when the next one arrives and the last one after the input ends
// (the server's end-of-stream response), so the output lags the input by a row; every good
// row is still written, in order, with its own time field. A rate that cannot be computed (the
// first row, either side of a gap or of a bad row) is written as nan. resample_method kMean
// averages each grid window instead of interpolating; its last window comes at the end too.
#ifndef ORIENT_CLIENT_CPP_CONVERT_COMMAND_H_
#define ORIENT_CLIENT_CPP_CONVERT_COMMAND_H_

#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <string>

#include "orient/cli/time_column.h"
#include "orient/client/orient_client.h"

namespace orient::cli {

enum class OnError { kFail, kSkip };
enum class HeaderMode { kAuto, kYes, kNo };
enum class Progress { kAuto, kAlways, kNever };
// StreamOptions.resample_method: how each grid row is made (docs/conventions.md §9).
enum class ResampleMethod { kSlerp, kMean };

struct ConvertOptions {
  std::string from;
  std::string to;
  // The first field of every row is a time. Copied through untouched, unless the time is
  // needed as a stream timestamp (time_unit given, resample_hz or max_gap_ns set): then it is
  // parsed as an exact decimal in time_unit (default ns) and sent as the sample's timestamp;
  // without resampling it is still written back as it came, with resampling each output row
  // starts with its grid time in the same unit.
  bool time_column = false;
  std::optional<TimeUnit> time_unit;
  // Stream options (orient.v1 StreamOptions): continuity of the outputs; resampling at this
  // rate in Hz onto the grid t_k = round(k·1e9/F) ns (the output rows are the grid rows);
  // gaps longer than max_gap_ns reported and never resampled across (0: no limit). Sent as
  // given: the server judges them, and a value it refuses fails the command with its message
  // (INVALID_ARGUMENT, kExitUsage) before any row is read.
  // resample_method kMean: each grid row the mean of the rows in its window (needs
  // resample_hz; the server refuses it without).
  bool continuous = false;
  double resample_hz = 0;
  int64_t max_gap_ns = 0;
  ResampleMethod resample_method = ResampleMethod::kSlerp;
  // kAuto: the first line is a header if it starts with '#' or holds no number; kYes: it is;
  // kNo: every line is data. A header in gives a header out: the time field's name (if any),
  // then the output value names from the server.
  HeaderMode header = HeaderMode::kAuto;
  OnError on_error = OnError::kFail;
  int batch_size = 1024;
  int max_in_flight = 8;
  std::string source_id;
  // For messages: the input's name ("<stdin>", "log.csv").
  std::string input_name = "<stdin>";
  // A progress line on `err` (kAuto: when `err` is a terminal; either way only once the input
  // has taken over a second).
  Progress progress = Progress::kAuto;
  bool err_is_terminal = false;
};

// True if rows carry timestamps under `options` (see time_column).
inline bool SendsTimestamps(const ConvertOptions& options) {
  return options.time_column &&
         (options.time_unit.has_value() || options.resample_hz > 0 || options.max_gap_ns > 0);
}

// Runs the command; returns its exit code (exit_codes.h).
int RunConvert(const client::OrientClient& client, const ConvertOptions& options, std::istream& in,
               std::ostream& out, std::ostream& err);

}  // namespace orient::cli

#endif  // ORIENT_CLIENT_CPP_CONVERT_COMMAND_H_

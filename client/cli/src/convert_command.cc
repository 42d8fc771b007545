#include "orient/cli/convert_command.h"

#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/strip.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "orient/base/status_macros.h"
#include "orient/cli/csv.h"
#include "orient/cli/exit_codes.h"
#include "orient/cli/time_column.h"
#include "orient/client/convert_stream.h"
#include "orient/client/status.h"

namespace orient::cli {
namespace {

// One input line that reached a batch.
struct Row {
  int64_t line = 0;
  std::string time;     // the time field (time_column only)
  int64_t time_ns = 0;  // the time as a timestamp (SendsTimestamps only)
  std::string error;    // non-empty: rejected here, so not sent
};

// What was sent in one request: its rows in input order. The rows without an error are the
// request's samples, in the same order.
struct Batch {
  std::vector<Row> rows;
};

// The batches sent and not yet answered, shared by the feeder thread (which pushes one
// before sending it) and the reading thread (which pops one per response). Responses come in
// request order, so the front batch always belongs to the response just read.
class BatchQueue {
 public:
  explicit BatchQueue(int max_in_flight) : max_in_flight_(max_in_flight) {}

  // Waits until fewer than max_in_flight batches are unanswered. Returns false if Stop() was
  // called: the feeder should send nothing more.
  bool WaitForRoom() {
    absl::MutexLock lock(&mu_);
    auto ready = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
      return stopped_ || static_cast<int>(batches_.size()) < max_in_flight_;
    };
    mu_.Await(absl::Condition(&ready));
    return !stopped_;
  }

  void Push(Batch batch) {
    absl::MutexLock lock(&mu_);
    batches_.push_back(std::move(batch));
  }

  // Removes the oldest batch. Only called after a response was read, whose batch was pushed
  // before its request was sent, so it is always there.
  std::optional<Batch> Pop() {
    absl::MutexLock lock(&mu_);
    if (batches_.empty()) return std::nullopt;
    Batch b = std::move(batches_.front());
    batches_.pop_front();
    return b;
  }

  // The first line of the oldest unanswered batch, if any.
  std::optional<int64_t> FirstUnansweredLine() {
    absl::MutexLock lock(&mu_);
    for (const Batch& b : batches_) {
      if (!b.rows.empty()) return b.rows.front().line;
    }
    return std::nullopt;
  }

  void Stop() {
    absl::MutexLock lock(&mu_);
    stopped_ = true;
  }

  bool stopped() {
    absl::MutexLock lock(&mu_);
    return stopped_;
  }

 private:
  const int max_in_flight_;
  absl::Mutex mu_;
  std::deque<Batch> batches_ ABSL_GUARDED_BY(mu_);
  bool stopped_ ABSL_GUARDED_BY(mu_) = false;
};

// Reads rows, parses them, and sends them in batches. Runs on its own thread; owns the
// stream's sending side.
class Feeder {
 public:
  // `timestamps`: every sample carries its row's time (SendsTimestamps, or a derived item).
  Feeder(const ConvertOptions& options, const RowFormat& format, bool timestamps, LineReader* lines,
         client::ConvertStream* stream, BatchQueue* queue)
      : options_(options),
        format_(format),
        lines_(lines),
        stream_(stream),
        queue_(queue),
        timestamps_(timestamps) {}

  // Feeds `first` (a data line already read, if any), then the rest of the input; then
  // half-closes the stream.
  void Run(std::optional<std::pair<std::string, int64_t>> first) {
    bool go_on = true;
    if (first) go_on = Take(first->first, first->second);
    std::string line;
    int64_t number;
    while (go_on && lines_->Next(&line, &number)) go_on = Take(line, number);
    if (go_on) {
      if (lines_->failed()) {
        Row row;
        row.line = number_read_ + 1;
        row.error = "reading the input failed";
        batch_.rows.push_back(std::move(row));
      }
      Flush();
    }
    stream_->CloseSend();
  }

 private:
  // Adds one line to the batch; returns false when feeding should stop.
  bool Take(const std::string& line, int64_t number) {
    number_read_ = number;
    Row row;
    row.line = number;
    absl::Status parsed = ParseRow(line, format_, &parsed_);
    if (!parsed.ok()) {
      row.error = std::string(parsed.message());
      batch_.rows.push_back(std::move(row));
      if (options_.on_error == OnError::kFail) {
        Flush();  // the rows before it still go, and the error is reported in its place
        return false;
      }
    } else {
      row.time = std::move(parsed_.time);
      absl::Status timed = absl::OkStatus();
      if (timestamps_) {
        timed =
            ParseTime(row.time, options_.time_unit.value_or(TimeUnit::kNanoseconds), &row.time_ns);
      }
      if (!timed.ok()) {
        row.error = absl::StrCat("field 1 (time): ", timed.message());
        batch_.rows.push_back(std::move(row));
        if (options_.on_error == OnError::kFail) {
          Flush();
          return false;
        }
      } else {
        values_.insert(values_.end(), parsed_.values.begin(), parsed_.values.end());
        if (timestamps_) times_.push_back(row.time_ns);
        batch_.rows.push_back(std::move(row));
      }
    }
    if (static_cast<int>(batch_.rows.size()) >= options_.batch_size) return Flush();
    return true;
  }

  // Sends the batch (even one of rejected rows only: its empty request keeps the order).
  bool Flush() {
    if (batch_.rows.empty()) return true;
    if (!queue_->WaitForRoom()) return false;
    v1::ConvertStreamRequest request;
    request.mutable_batch()->mutable_values()->Add(values_.begin(), values_.end());
    request.mutable_batch()->mutable_timestamps_ns()->Add(times_.begin(), times_.end());
    queue_->Push(std::move(batch_));
    batch_ = Batch();
    values_.clear();
    times_.clear();
    return stream_->Send(std::move(request)).ok();
  }

  const ConvertOptions& options_;
  const RowFormat& format_;
  LineReader* lines_;
  client::ConvertStream* stream_;
  BatchQueue* queue_;
  const bool timestamps_;
  Batch batch_;
  std::vector<double> values_;
  std::vector<int64_t> times_;
  ParsedRow parsed_;
  int64_t number_read_ = 0;
};

constexpr absl::string_view kCmd = "orient convert";
// Of the gimbal-locked rows, this many lines are listed; of the gaps, this many are noted.
constexpr int kListedLines = 10;
constexpr int kNotedGaps = 10;

// A data line read ahead of the feeder: its text and its line number.
using NumberedLine = std::pair<std::string, int64_t>;

// "a, b, c" of at most `limit` numbers, then "…".
std::string LineList(const std::vector<int64_t>& lines, int64_t total) {
  std::string s = absl::StrJoin(lines, ", ");
  if (total > static_cast<int64_t>(lines.size())) absl::StrAppend(&s, ", …");
  return s;
}

// "samples_in=… samples_out=… errors=… (timestamp_out_of_order=2) gimbal_locked=… gaps=…",
// then "covariances_not_provided=…" when a record's covariances came as "not provided", and
// "derived_one_sided=… derived_unavailable=…" when any derived output was (§9).
std::string SummaryLine(const v1::StreamSummary& s) {
  std::string kinds;
  for (const v1::SampleErrorCount& c : s.errors_by_code()) {
    std::string name = absl::AsciiStrToLower(v1::SampleErrorCode_Name(c.code()));
    absl::string_view short_name = name;
    absl::ConsumePrefix(&short_name, "sample_error_code_");
    absl::StrAppend(&kinds, kinds.empty() ? "" : " ", short_name, "=", c.count());
  }
  return absl::StrCat(
      "samples_in=", s.samples_in(), " samples_out=", s.samples_out(), " errors=", s.errors(),
      kinds.empty() ? "" : absl::StrCat(" (", kinds, ")"), " gimbal_locked=", s.gimbal_locked(),
      " gaps=", s.gaps(), " skipped_grid_points=", s.skipped_grid_points(),
      s.covariances_not_provided() == 0
          ? ""
          : absl::StrCat(" covariances_not_provided=", s.covariances_not_provided()),
      s.derived_one_sided() == 0 ? "" : absl::StrCat(" derived_one_sided=", s.derived_one_sided()),
      s.derived_unavailable() == 0
          ? ""
          : absl::StrCat(" derived_unavailable=", s.derived_unavailable()));
}

// ---------------------------------------------------------------------------------------
// 1. The handshake.
// ---------------------------------------------------------------------------------------

// Sends the first request, the specs and stream options without samples, and reads its
// answer: a bad spec or option fails here with the server's message, and the answer's
// ConversionInfo says what a row holds. Returns the stream's error, or kDataLoss if the
// stream ended without an answer.
absl::StatusOr<v1::ConvertStreamResponse> Handshake(client::ConvertStream* stream,
                                                    const ConvertOptions& options) {
  v1::ConvertStreamRequest first;
  first.mutable_from()->set_text(options.from);
  first.mutable_to()->set_text(options.to);
  if (!options.source_id.empty()) first.set_source_id(options.source_id);
  // Any option given goes out as given: the server, not the CLI, judges its range.
  const bool mean = options.resample_method == ResampleMethod::kMean;
  if (options.continuous || options.resample_hz != 0 || options.max_gap_ns != 0 || mean) {
    first.mutable_options()->set_continuous(options.continuous);
    first.mutable_options()->set_resample_hz(options.resample_hz);
    first.mutable_options()->set_max_gap_ns(options.max_gap_ns);
    first.mutable_options()->set_resample_method(mean ? v1::RESAMPLE_METHOD_MEAN
                                                      : v1::RESAMPLE_METHOD_SLERP);
  }
  (void)stream->Send(std::move(first));  // a failure shows in Read
  v1::ConvertStreamResponse response;
  ORIENT_ASSIGN_OR_RETURN(const bool got, stream->Read(&response));
  if (!got) return absl::DataLossError("the stream ended before any response");
  return response;
}

// The layout of an input row, from the server's ConversionInfo.
RowFormat InputFormat(const v1::ConversionInfo& info, const ConvertOptions& options) {
  RowFormat format;
  format.width = static_cast<int>(info.input_width());
  format.time_column = options.time_column;
  format.names.assign(info.input_value_names().begin(), info.input_value_names().end());
  return format;
}

// Reads the first line. A header gets the output's header (the time field's name, then the
// server's output value names); a data line is returned, for the feeder to take first.
std::optional<NumberedLine> TakeHeader(LineReader* lines, const ConvertOptions& options,
                                       const v1::ConversionInfo& info, CsvWriter* csv) {
  std::string line;
  int64_t number;
  if (!lines->Next(&line, &number)) return std::nullopt;
  const bool header = options.header == HeaderMode::kYes ||
                      (options.header == HeaderMode::kAuto && LooksLikeHeader(line));
  if (!header) return NumberedLine(std::move(line), number);
  std::vector<std::string> fields;
  const std::vector<absl::string_view> in_fields = SplitCsvLine(line);
  if (options.time_column) {
    fields.emplace_back(in_fields.empty() || in_fields[0].empty() ? "time" : in_fields[0]);
  }
  for (const std::string& name : info.output_value_names()) fields.push_back(name);
  if (!options.time_column && absl::StartsWith(line, "#") && !fields.empty()) {
    // Keep a "#" header commented out, for readers that skip such lines.
    fields[0] = absl::StrCat("#", fields[0]);
  }
  csv->WriteHeader(fields);
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------
// 2. The response writer.
// ---------------------------------------------------------------------------------------

// The line "\rorient convert: N rows converted" on `err`, redrawn at most every 250 ms once
// the command has run for a second.
class ProgressLine {
 public:
  ProgressLine(bool enabled, std::ostream& err) : enabled_(enabled), err_(err) {}

  // Ends the line, if shown, so that a message can follow on a line of its own.
  void Break() {
    if (shown_) err_ << "\n";
    shown_ = false;
  }

  void Update(int64_t written) {
    if (!enabled_) return;
    const absl::Time now = absl::Now();
    if (now - last_ <= absl::Milliseconds(250) || now - start_ <= absl::Seconds(1)) return;
    last_ = now;
    err_ << "\r" << kCmd << ": " << written << " rows converted" << std::flush;
    shown_ = true;
  }

  // Redraws the line, if shown, with the final count, and ends it.
  void Finish(int64_t written) {
    if (shown_) err_ << "\r" << kCmd << ": " << written << " rows converted\n";
    shown_ = false;
  }

 private:
  const bool enabled_;
  std::ostream& err_;
  const absl::Time start_ = absl::Now();
  absl::Time last_ = start_;
  bool shown_ = false;
};

// What the responses written added up to, for the report.
struct Tally {
  int64_t written = 0;  // rows written: one per good input row, or the grid rows
  int64_t bad = 0;      // bad rows reported
  int64_t first_bad_line = 0;
  int64_t gimbal = 0;                 // gimbal-locked rows written
  std::vector<int64_t> gimbal_lines;  // the first kListedLines of them (not resampling)
  int64_t gaps = 0;                   // gaps seen; the first kNotedGaps were noted
  v1::StreamSummary summary;          // the stream's, as of the last response written
};

// Matches each response to the batch it answers, in order: reports the batch's bad rows,
// writes its good rows (resampling: the grid rows it completed; derived: the rows it
// answered, which lag the input by one) and notes its gaps. After a bad row with
// OnError::kFail it has stopped: it writes nothing more, except — in a stream that holds
// outputs back — the rows before the bad one that are answered later. Reading thread only.
class ResponseWriter {
 public:
  ResponseWriter(const ConvertOptions& options, const v1::ConvertStreamResponse& handshake,
                 CsvWriter* csv, std::ostream& err)
      : options_(options),
        width_(static_cast<int>(handshake.conversion().output_width())),
        derived_(client::DerivesItems(handshake.conversion()) && !resampling_),
        holds_back_(client::DerivesItems(handshake.conversion()) ||
                    options.resample_method == ResampleMethod::kMean),
        csv_(csv),
        err_(err),
        progress_(options.progress == Progress::kAlways ||
                      (options.progress == Progress::kAuto && options.err_is_terminal),
                  err) {
    tally_.summary = handshake.summary();
  }

  // Writes what `response` says about `batch` (none: the end-of-stream response). Error
  // (kDataLoss) if it holds fewer samples than the batch sent, or outputs of rows never sent.
  absl::Status Take(const v1::ConvertStreamResponse& response, const Batch* batch) {
    if (stopped_ && !holds_back_) return absl::OkStatus();  // drained unwritten
    tally_.summary = response.summary();
    if (!stopped_) NoteGaps(response);
    if (batch != nullptr && !stopped_) ORIENT_RETURN_IF_ERROR(WriteRows(response.result(), *batch));
    if (resampling_) WriteGridRows(response.result());
    if (derived_) ORIENT_RETURN_IF_ERROR(WriteDerivedRows(response.result()));
    progress_.Update(tally_.written);
    return absl::OkStatus();
  }

  bool stopped() const { return stopped_; }

  // Flushes the output and ends the progress line; returns false if writing failed.
  bool Finish() {
    csv_->Flush();
    progress_.Finish(tally_.written);
    return csv_->ok();
  }

  const Tally& tally() const { return tally_; }

 private:
  // A row sent in a derived stream, waiting for its output.
  struct Awaited {
    int64_t line;
    std::string time;
    int64_t time_ns;
    bool bad;  // rejected by the server (already reported): its NaN output is not written
  };

  void NoteGaps(const v1::ConvertStreamResponse& response) {
    for (const v1::StreamGap& g : response.gaps()) {
      if (tally_.gaps++ >= kNotedGaps) continue;  // counted for "N more gaps", not noted
      progress_.Break();
      err_ << kCmd << ": note: gap of " << FormatTime(g.to_ns() - g.from_ns(), TimeUnit::kSeconds)
           << " s from time " << FormatTime(g.from_ns(), unit_) << " to "
           << FormatTime(g.to_ns(), unit_);
      if (g.skipped_grid_points() > 0) {
        err_ << " (" << g.skipped_grid_points() << " grid points not output)";
      }
      err_ << "\n";
    }
  }

  // The batch's rows in input order, each rejected here, rejected by the server, or good;
  // the good ones are the response's samples, in the same order.
  absl::Status WriteRows(const v1::BatchResult& result, const Batch& batch) {
    error_of_.assign(result.sample_count(), -1);
    for (int e = 0; e < result.errors_size(); ++e) error_of_[result.errors(e).index()] = e;
    const bool has_flags = result.gimbal_lock_size() > 0;
    int sample = 0;
    for (const Row& row : batch.rows) {
      if (!row.error.empty()) {
        ReportBad(row.line, row.error);
      } else {
        const int i = sample++;
        if (i >= static_cast<int>(result.sample_count())) {
          return absl::DataLossError("a response holds fewer samples than its batch");
        }
        const bool bad = error_of_[i] >= 0;
        if (derived_) awaited_.push_back(Awaited{row.line, row.time, row.time_ns, bad});
        if (bad) {
          ReportBad(row.line, result.errors(error_of_[i]).message());
        } else if (resampling_) {
          last_good_ns_ = row.time_ns;
          continue;  // its grid rows are written by WriteGridRows
        } else {
          // Derived: written by WriteDerivedRows once answered.
          if (!derived_) {
            if (has_flags && result.gimbal_lock(i)) CountGimbal(row.line);
            WriteValues(row.time, result, i);
          }
          continue;
        }
      }
      if (options_.on_error == OnError::kFail) {
        stopped_ = true;
        stop_line_ = row.line;
        break;
      }
    }
    return absl::OkStatus();
  }

  // The grid rows this batch completed, each led by its grid time in the input's unit. After
  // a stop at a bad row the rows before it are still complete: they precede it.
  void WriteGridRows(const v1::BatchResult& result) {
    const int outputs = static_cast<int>(result.output_count());
    const bool flags = result.gimbal_lock_size() == outputs && outputs > 0;
    for (int j = 0; j < outputs; ++j) {
      if (stopped_ && result.timestamps_ns(j) > last_good_ns_) break;
      if (flags && result.gimbal_lock(j)) ++tally_.gimbal;
      WriteValues(options_.time_column ? FormatTime(result.timestamps_ns(j), unit_) : "", result,
                  j);
    }
  }

  // The rows this response answered in a derived stream: the oldest rows sent, in order. A
  // row the server rejected is not written; after a stop, neither is any row from the bad
  // one on (those past it in its batch were sent, so their outputs still come).
  absl::Status WriteDerivedRows(const v1::BatchResult& result) {
    const int outputs = static_cast<int>(result.output_count());
    const bool flags = result.gimbal_lock_size() == outputs && outputs > 0;
    for (int j = 0; j < outputs; ++j) {
      if (awaited_.empty()) {
        if (stopped_) return absl::OkStatus();  // rows after the bad one, not recorded
        return absl::DataLossError("a response holds outputs of rows that were never sent");
      }
      const Awaited row = std::move(awaited_.front());
      awaited_.pop_front();
      if (result.timestamps_ns(j) != row.time_ns) {
        return absl::DataLossError(absl::StrCat("the output for line ", row.line,
                                                " carries the time ", result.timestamps_ns(j),
                                                " ns, not its own ", row.time_ns, " ns"));
      }
      if (row.bad || (stopped_ && row.line >= stop_line_)) continue;
      if (flags && result.gimbal_lock(j)) CountGimbal(row.line);
      WriteValues(row.time, result, j);
    }
    return absl::OkStatus();
  }

  void WriteValues(absl::string_view time, const v1::BatchResult& result, int output) {
    csv_->WriteRow(time, options_.time_column,
                   absl::MakeConstSpan(result.values().data() + output * width_, width_));
    ++tally_.written;
  }

  void CountGimbal(int64_t line) {
    ++tally_.gimbal;
    if (tally_.gimbal_lines.size() < kListedLines) tally_.gimbal_lines.push_back(line);
  }

  void ReportBad(int64_t line, absl::string_view what) {
    progress_.Break();
    err_ << options_.input_name << ":" << line << ": " << what << "\n";
    ++tally_.bad;
    if (tally_.first_bad_line == 0) tally_.first_bad_line = line;
  }

  const ConvertOptions& options_;
  const int width_;  // output values per row
  const bool resampling_ = options_.resample_hz > 0;
  const bool derived_;     // outputs one behind their rows (a derived item, not resampling)
  const bool holds_back_;  // derived, or mean windows: answered after their request
  const TimeUnit unit_ = options_.time_unit.value_or(TimeUnit::kNanoseconds);
  CsvWriter* const csv_;
  std::ostream& err_;
  ProgressLine progress_;
  Tally tally_;
  std::vector<int> error_of_;    // per sample of a batch: its index in errors, or -1
  std::deque<Awaited> awaited_;  // derived: the rows sent and not yet answered, in order
  int64_t last_good_ns_ = std::numeric_limits<int64_t>::min();  // resampling: of the last good row
  int64_t stop_line_ = 0;                                       // the bad row stopped at
  bool stopped_ = false;
};

// How the exchange of rows and answers ended.
struct Outcome {
  absl::Status status;                      // the stream's error, if any
  std::optional<int64_t> first_unanswered;  // with an error: the first line not answered
  bool output_ok = true;                    // false if writing the output failed
};

// Reads every response and gives it, with the batch it answers, to `writer`, until the stream
// ends; the end-of-stream response (end_of_stream, after every batch was answered) goes with
// no batch. Returns the stream's error, or the writer's.
absl::Status ReadResponses(client::ConvertStream* stream, BatchQueue* queue,
                           ResponseWriter* writer) {
  v1::ConvertStreamResponse response;
  while (true) {
    ORIENT_ASSIGN_OR_RETURN(const bool more, stream->Read(&response));
    if (!more) return absl::OkStatus();
    std::optional<Batch> batch;
    if (!response.end_of_stream()) {
      batch = queue->Pop();
      if (!batch) {
        stream->Cancel();
        return absl::InternalError("a response arrived for a batch that was never recorded");
      }
    }
    absl::Status written = writer->Take(response, batch ? &*batch : nullptr);
    if (writer->stopped()) queue->Stop();  // the feeder sends nothing more
    if (!written.ok()) {
      stream->Cancel();
      return written;
    }
  }
}

// Rows out on a feeder thread, answers in on this one, until the stream ends.
Outcome Exchange(client::ConvertStream* stream, const ConvertOptions& options,
                 const RowFormat& format, bool timestamps, std::istream& in, LineReader* lines,
                 std::optional<NumberedLine> first_data, ResponseWriter* writer) {
  // The input must not be tied to an output (std::cin is tied to std::cout): each read would
  // flush that output from the feeder thread while this one writes to it.
  std::ostream* const tied = in.tie(nullptr);
  BatchQueue queue(options.max_in_flight);
  Feeder feeder(options, format, timestamps, lines, stream, &queue);
  std::thread feeder_thread([&feeder, &first_data] { feeder.Run(std::move(first_data)); });
  Outcome outcome;
  outcome.status = ReadResponses(stream, &queue, writer);
  queue.Stop();
  feeder_thread.join();
  in.tie(tied);
  if (!outcome.status.ok()) outcome.first_unanswered = queue.FirstUnansweredLine();
  return outcome;
}

// ---------------------------------------------------------------------------------------
// 3. The report.
// ---------------------------------------------------------------------------------------

// The notes before the summary: gimbal-locked rows (not resampling: the grid rows have no
// input lines), and how many gaps were not noted one by one.
void WriteNotes(const ConvertOptions& options, const Tally& t, std::ostream& err) {
  if (t.gimbal > 0 && !(options.resample_hz > 0)) {
    err << kCmd << ": note: " << t.gimbal << " row" << (t.gimbal == 1 ? " was" : "s were")
        << " gimbal-locked (" << (options.continuous ? "third angle held" : "third angle set to 0")
        << ", the rotation kept in the first): line" << (t.gimbal == 1 ? " " : "s ")
        << LineList(t.gimbal_lines, t.gimbal) << "\n";
  }
  if (t.gaps > kNotedGaps) err << kCmd << ": note: " << t.gaps - kNotedGaps << " more gaps\n";
}

// Writes the end of stderr: a failure, or the notes, the stream's summary and what became of
// bad rows. Returns the exit code.
int Report(const ConvertOptions& options, const Tally& t, const Outcome& outcome,
           std::ostream& err) {
  if (!outcome.status.ok()) {
    err << kCmd << ": " << client::StatusLine(outcome.status) << "\n";
    if (outcome.first_unanswered) {
      err << kCmd << ": rows from line " << *outcome.first_unanswered << " on were not converted\n";
    }
    err << kCmd << ": " << t.written << " rows written\n";
    return kExitFailure;
  }
  if (!outcome.output_ok) {
    err << kCmd << ": writing the output failed after " << t.written << " rows\n";
    return kExitFailure;
  }
  WriteNotes(options, t, err);
  err << kCmd << ": summary: " << SummaryLine(t.summary) << "\n";
  if (t.bad == 0) return kExitOk;
  if (options.on_error == OnError::kFail) {
    err << kCmd << ": stopped at the bad row on line " << t.first_bad_line << " after writing "
        << t.written << " rows (--on_error=skip converts the others)\n";
  } else {
    err << kCmd << ": skipped " << t.bad << " bad row" << (t.bad == 1 ? "" : "s") << ", wrote "
        << t.written << "\n";
  }
  return kExitBadRows;
}

}  // namespace

int RunConvert(const client::OrientClient& client, const ConvertOptions& options, std::istream& in,
               std::ostream& out, std::ostream& err) {
  std::unique_ptr<client::ConvertStream> stream = client.OpenStream();
  absl::StatusOr<v1::ConvertStreamResponse> handshake = Handshake(stream.get(), options);
  if (!handshake.ok()) {
    err << kCmd << ": " << client::StatusLine(handshake.status()) << "\n";
    return handshake.status().code() == absl::StatusCode::kInvalidArgument ? kExitUsage
                                                                           : kExitFailure;
  }
  // A derived item's rates come from the rows' times (docs/conventions.md §9).
  const bool derives = client::DerivesItems(handshake->conversion());
  if (derives && !options.time_column) {
    err << kCmd << ": --to='" << options.to
        << "' derives an item from the rows' times: it needs --time_column (the first field of "
           "each row is its time; --time_unit, default ns)\n";
    return kExitUsage;
  }
  LineReader lines(&in);
  CsvWriter csv(&out);
  std::optional<NumberedLine> first_data =
      TakeHeader(&lines, options, handshake->conversion(), &csv);
  ResponseWriter writer(options, *handshake, &csv, err);
  Outcome outcome =
      Exchange(stream.get(), options, InputFormat(handshake->conversion(), options),
               SendsTimestamps(options) || derives, in, &lines, std::move(first_data), &writer);
  outcome.output_ok = writer.Finish();
  return Report(options, writer.tally(), outcome, err);
}

}  // namespace orient::cli

#include "orient/cli/convert_command.h"

#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/strip.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "orient/client/convert_stream.h"
#include "orient/cli/csv.h"
#include "orient/cli/exit_codes.h"
#include "orient/client/status.h"
#include "orient/cli/time_column.h"

namespace orient::cli {
namespace {

// One input line that reached a batch.
struct Row {
  int64_t line = 0;
  std::string time;   // the time field (time_column only)
  int64_t time_ns = 0;  // the time as a timestamp (SendsTimestamps only)
  std::string error;  // non-empty: rejected here, so not sent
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
  Feeder(const ConvertOptions& options, const RowFormat& format, LineReader* lines,
         client::ConvertStream* stream, BatchQueue* queue)
      : options_(options), format_(format), lines_(lines), stream_(stream), queue_(queue) {}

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
        timed = ParseTime(row.time, options_.time_unit.value_or(TimeUnit::kNanoseconds),
                          &row.time_ns);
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
  const bool timestamps_ = SendsTimestamps(options_);
  Batch batch_;
  std::vector<double> values_;
  std::vector<int64_t> times_;
  ParsedRow parsed_;
  int64_t number_read_ = 0;
};

// "a, b, c" of at most `limit` numbers, then "…".
std::string LineList(const std::vector<int64_t>& lines, int64_t total) {
  std::string s = absl::StrJoin(lines, ", ");
  if (total > static_cast<int64_t>(lines.size())) absl::StrAppend(&s, ", …");
  return s;
}

// "samples_in=… samples_out=… errors=… (timestamp_out_of_order=2) gimbal_locked=… gaps=…".
std::string SummaryLine(const v1::StreamSummary& s) {
  std::string kinds;
  for (const v1::SampleErrorCount& c : s.errors_by_code()) {
    std::string name = absl::AsciiStrToLower(v1::SampleErrorCode_Name(c.code()));
    absl::string_view short_name = name;
    absl::ConsumePrefix(&short_name, "sample_error_code_");
    absl::StrAppend(&kinds, kinds.empty() ? "" : " ", short_name, "=", c.count());
  }
  return absl::StrCat("samples_in=", s.samples_in(), " samples_out=", s.samples_out(),
                      " errors=", s.errors(), kinds.empty() ? "" : absl::StrCat(" (", kinds, ")"),
                      " gimbal_locked=", s.gimbal_locked(), " gaps=", s.gaps(),
                      " skipped_grid_points=", s.skipped_grid_points());
}

}  // namespace

int RunConvert(const client::OrientClient& client, const ConvertOptions& options, std::istream& in,
               std::ostream& out, std::ostream& err) {
  const std::string cmd = "orient convert";
  std::unique_ptr<client::ConvertStream> stream = client.OpenStream();

  // 1. The specs alone: the server checks them and says what a row holds.
  v1::ConvertStreamRequest first;
  first.mutable_from()->set_text(options.from);
  first.mutable_to()->set_text(options.to);
  if (!options.source_id.empty()) first.set_source_id(options.source_id);
  const bool resampling = options.resample_hz > 0;
  const TimeUnit unit = options.time_unit.value_or(TimeUnit::kNanoseconds);
  if (options.continuous || resampling || options.max_gap_s > 0) {
    first.mutable_options()->set_continuous(options.continuous);
    first.mutable_options()->set_resample_hz(options.resample_hz);
    first.mutable_options()->set_max_gap_ns(std::llround(options.max_gap_s * 1e9));
  }
  (void)stream->Send(std::move(first));  // a failure shows in Read
  v1::ConvertStreamResponse response;
  absl::StatusOr<bool> got = stream->Read(&response);
  if (!got.ok() || !*got) {
    absl::Status s =
        got.ok() ? absl::DataLossError("the stream ended before any response") : got.status();
    err << cmd << ": " << client::StatusLine(s) << "\n";
    return s.code() == absl::StatusCode::kInvalidArgument ? kExitUsage : kExitFailure;
  }
  const v1::ConversionInfo info = response.conversion();
  RowFormat format;
  format.width = static_cast<int>(info.input_width());
  format.time_column = options.time_column;
  format.names.assign(info.input_value_names().begin(), info.input_value_names().end());
  const int m = static_cast<int>(info.output_width());

  // 2. The header, if there is one.
  LineReader lines(&in);
  CsvWriter writer(&out);
  std::optional<std::pair<std::string, int64_t>> first_data;
  {
    std::string line;
    int64_t number;
    if (lines.Next(&line, &number)) {
      const bool header = options.header == HeaderMode::kYes ||
                          (options.header == HeaderMode::kAuto && LooksLikeHeader(line));
      if (header) {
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
        writer.WriteHeader(fields);
      } else {
        first_data.emplace(std::move(line), number);
      }
    }
  }

  // 3. Rows out on the feeder thread, answers in here. The input must not be tied to an
  // output (std::cin is tied to std::cout): each read would flush that output from the feeder
  // thread while this one writes to it.
  std::ostream* const tied = in.tie(nullptr);
  BatchQueue queue(options.max_in_flight);
  Feeder feeder(options, format, &lines, stream.get(), &queue);
  std::thread feeder_thread([&feeder, &first_data] { feeder.Run(std::move(first_data)); });

  const bool show_progress = options.progress == Progress::kAlways ||
                             (options.progress == Progress::kAuto && options.err_is_terminal);
  const absl::Time start = absl::Now();
  absl::Time last_progress = start;
  bool progress_shown = false;

  int64_t written = 0, bad = 0, gimbal = 0;
  int64_t first_bad_line = 0;
  std::vector<int64_t> gimbal_lines;
  constexpr int kListedLines = 10;
  auto report = [&](int64_t line, absl::string_view what) {
    if (progress_shown) err << "\n";
    progress_shown = false;
    err << options.input_name << ":" << line << ": " << what << "\n";
    ++bad;
    if (first_bad_line == 0) first_bad_line = line;
  };

  absl::Status status;
  std::vector<int> error_of;
  v1::StreamSummary summary = response.summary();
  int64_t gaps_noted = 0;
  int64_t last_good_ns = std::numeric_limits<int64_t>::min();  // resampling: the last good row
  bool stopped_at_bad = false;
  constexpr int kNotedGaps = 10;
  while (true) {
    absl::StatusOr<bool> next = stream->Read(&response);
    if (!next.ok()) {
      status = next.status();
      break;
    }
    if (!*next) break;
    std::optional<Batch> batch = queue.Pop();
    if (!batch) {
      status = absl::InternalError("a response arrived for a batch that was never recorded");
      stream->Cancel();
      break;
    }
    if (queue.stopped()) continue;  // stopped at a bad row: drain the rest unwritten
    const v1::BatchResult& result = response.result();
    summary = response.summary();
    for (const v1::StreamGap& g : response.gaps()) {
      if (gaps_noted++ >= kNotedGaps) break;
      if (progress_shown) err << "\n";
      progress_shown = false;
      err << cmd << ": note: gap of " << FormatTime(g.to_ns() - g.from_ns(), TimeUnit::kSeconds)
          << " s from time " << FormatTime(g.from_ns(), unit) << " to "
          << FormatTime(g.to_ns(), unit);
      if (g.skipped_grid_points() > 0) {
        err << " (" << g.skipped_grid_points() << " grid points not output)";
      }
      err << "\n";
    }
    error_of.assign(result.sample_count(), -1);
    for (int e = 0; e < result.errors_size(); ++e) error_of[result.errors(e).index()] = e;
    const bool has_flags = result.gimbal_lock_size() > 0;
    int sample = 0;
    for (const Row& row : batch->rows) {
      if (!row.error.empty()) {
        report(row.line, row.error);
      } else {
        const int i = sample++;
        if (i >= static_cast<int>(result.sample_count())) {
          status = absl::DataLossError("a response holds fewer samples than its batch");
          break;
        }
        if (error_of[i] >= 0) {
          report(row.line, result.errors(error_of[i]).message());
        } else if (resampling) {
          last_good_ns = row.time_ns;
          continue;  // the grid rows are written below
        } else {
          if (has_flags && result.gimbal_lock(i)) {
            ++gimbal;
            if (gimbal_lines.size() < kListedLines) gimbal_lines.push_back(row.line);
          }
          writer.WriteRow(row.time, options.time_column,
                          absl::MakeConstSpan(result.values().data() + i * m, m));
          ++written;
          continue;
        }
      }
      if (options.on_error == OnError::kFail) {
        queue.Stop();
        stopped_at_bad = true;
        break;
      }
    }
    if (!status.ok()) {
      stream->Cancel();
      break;
    }
    if (resampling) {
      // The grid rows this batch completed, each led by its grid time in the input's unit.
      // After a stop at a bad row the rows before it are still complete: they precede it.
      const int outputs = static_cast<int>(result.output_count());
      const bool flags = result.gimbal_lock_size() == outputs && outputs > 0;
      for (int j = 0; j < outputs; ++j) {
        if (stopped_at_bad && result.timestamps_ns(j) > last_good_ns) break;
        if (flags && result.gimbal_lock(j)) ++gimbal;
        writer.WriteRow(options.time_column ? FormatTime(result.timestamps_ns(j), unit) : "",
                        options.time_column,
                        absl::MakeConstSpan(result.values().data() + j * m, m));
        ++written;
      }
    }
    if (show_progress && absl::Now() - last_progress > absl::Milliseconds(250) &&
        absl::Now() - start > absl::Seconds(1)) {
      last_progress = absl::Now();
      err << "\r" << cmd << ": " << written << " rows converted" << std::flush;
      progress_shown = true;
    }
  }
  queue.Stop();
  feeder_thread.join();
  in.tie(tied);
  writer.Flush();
  if (progress_shown) err << "\r" << cmd << ": " << written << " rows converted\n";

  if (!status.ok()) {
    err << cmd << ": " << client::StatusLine(status) << "\n";
    if (std::optional<int64_t> line = queue.FirstUnansweredLine()) {
      err << cmd << ": rows from line " << *line << " on were not converted\n";
    }
    err << cmd << ": " << written << " rows written\n";
    return kExitFailure;
  }
  if (!writer.ok()) {
    err << cmd << ": writing the output failed after " << written << " rows\n";
    return kExitFailure;
  }
  if (gimbal > 0 && !resampling) {
    err << cmd << ": note: " << gimbal << " row" << (gimbal == 1 ? " was" : "s were")
        << " gimbal-locked (" << (options.continuous ? "third angle held" : "third angle set to 0")
        << ", the rotation kept in the first): line" << (gimbal == 1 ? " " : "s ")
        << LineList(gimbal_lines, gimbal) << "\n";
  }
  if (gaps_noted > kNotedGaps) {
    err << cmd << ": note: " << gaps_noted - kNotedGaps << " more gaps\n";
  }
  err << cmd << ": summary: " << SummaryLine(summary) << "\n";
  if (bad > 0) {
    if (options.on_error == OnError::kFail) {
      err << cmd << ": stopped at the bad row on line " << first_bad_line << " after writing "
          << written << " rows (--on_error=skip converts the others)\n";
    } else {
      err << cmd << ": skipped " << bad << " bad row" << (bad == 1 ? "" : "s") << ", wrote "
          << written << "\n";
    }
    return kExitBadRows;
  }
  return kExitOk;
}

}  // namespace orient::cli

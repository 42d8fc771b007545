// Logs: one line per event on stderr, as key=value pairs (logfmt), with a UTC timestamp and a
// level first. Abseil 20220623 has no absl/log, and the server needs only this.
//
//   LogEvent("stream_start").Add("stream", 17).Add("peer", peer).Add("from", "quat wxyz").Log();
//   // ts=2026-01-01T12:00:00.123Z level=info event=stream_start stream=17
//   //   peer=ipv4:127.0.0.1:5555 from="quat wxyz"
//
// A value is quoted when it is empty or holds a space, '"', '=' or a control character; inside
// quotes '"' and '\' are escaped with '\', and a newline is written \n. Keys are snake_case
// words chosen by the caller, never quoted.
#ifndef ORIENT_SERVER_LOG_H_
#define ORIENT_SERVER_LOG_H_

#include <cstdint>
#include <string>

#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"

namespace orient::server {

enum class LogLevel { kInfo, kWarning, kError };

// One event's line, built field by field and written by Log().
class LogEvent {
 public:
  explicit LogEvent(absl::string_view event, LogLevel level = LogLevel::kInfo);

  LogEvent& Add(absl::string_view key, absl::string_view value);
  LogEvent& Add(absl::string_view key, const std::string& value) {
    return Add(key, absl::string_view(value));
  }
  LogEvent& Add(absl::string_view key, const char* value) {
    return Add(key, absl::string_view(value));
  }
  LogEvent& Add(absl::string_view key, int64_t value);
  LogEvent& Add(absl::string_view key, int value) { return Add(key, int64_t{value}); }
  LogEvent& Add(absl::string_view key, double value);
  LogEvent& Add(absl::string_view key, bool value);
  // Seconds, as a decimal number ("duration_s=0.0123"): easy to sum and compare in a query.
  LogEvent& AddSeconds(absl::string_view key, absl::Duration value);

  // Writes the line. An event is written once; later calls do nothing.
  void Log();

  const std::string& line() const { return line_; }

 private:
  std::string line_;
  bool written_ = false;
};

// `value` as logfmt writes it: bare, or quoted and escaped (see the top of the file).
std::string LogValue(absl::string_view value);

// Writes `line` and a newline to stderr in one call, so that lines from threads never mix.
void LogLine(absl::string_view line);

// A free-form message as one event: level=info event=message msg="...". For code that has no
// event of its own yet; prefer LogEvent.
template <typename... Args>
void Log(const absl::FormatSpec<Args...>& format, const Args&... args) {
  LogEvent("message").Add("msg", absl::StrFormat(format, args...)).Log();
}

}  // namespace orient::server

#endif  // ORIENT_SERVER_LOG_H_

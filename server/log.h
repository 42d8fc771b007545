// Log: one line at a time to stderr, with a UTC timestamp. Abseil 20220623 has no absl/log,
// and the server needs only this.
//
//   Log("stream end peer=%s samples=%d", peer, n);
//   // 2026-01-01T12:00:00.123Z orientd: stream end peer=ipv4:127.0.0.1:5555 samples=100
#ifndef ORIENT_SERVER_LOG_H_
#define ORIENT_SERVER_LOG_H_

#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"

namespace orient::server {

// Writes `line` and a newline to stderr in one call, so that lines from threads never mix.
void LogLine(absl::string_view line);

// Formats with absl::StrFormat and writes the line.
template <typename... Args>
void Log(const absl::FormatSpec<Args...>& format, const Args&... args) {
  LogLine(absl::StrFormat(format, args...));
}

}  // namespace orient::server

#endif  // ORIENT_SERVER_LOG_H_

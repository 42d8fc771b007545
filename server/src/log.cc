#include "orient/server/log.h"

#include <cstdio>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace orient::server {
namespace {

absl::string_view LevelName(LogLevel level) {
  switch (level) {
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kWarning:
      return "warning";
    case LogLevel::kError:
      return "error";
  }
  return "info";
}

bool NeedsQuotes(absl::string_view value) {
  if (value.empty()) return true;
  for (char c : value) {
    if (c == ' ' || c == '"' || c == '=' || c == '\\' || static_cast<unsigned char>(c) < 0x20 ||
        c == 0x7f) {
      return true;
    }
  }
  return false;
}

}  // namespace

std::string LogValue(absl::string_view value) {
  if (!NeedsQuotes(value)) return std::string(value);
  std::string out = "\"";
  for (char c : value) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          absl::StrAppendFormat(&out, "\\x%02x", static_cast<unsigned char>(c));
        } else {
          out.push_back(c);
        }
    }
  }
  out.push_back('"');
  return out;
}

LogEvent::LogEvent(absl::string_view event, LogLevel level)
    : line_(absl::StrCat(
          "ts=", absl::FormatTime("%Y-%m-%dT%H:%M:%E3SZ", absl::Now(), absl::UTCTimeZone()),
          " level=", LevelName(level), " event=", LogValue(event))) {}

LogEvent& LogEvent::Add(absl::string_view key, absl::string_view value) {
  absl::StrAppend(&line_, " ", key, "=", LogValue(value));
  return *this;
}

LogEvent& LogEvent::Add(absl::string_view key, int64_t value) {
  absl::StrAppend(&line_, " ", key, "=", value);
  return *this;
}

LogEvent& LogEvent::Add(absl::string_view key, double value) {
  absl::StrAppend(&line_, " ", key, "=", absl::StrFormat("%g", value));
  return *this;
}

LogEvent& LogEvent::Add(absl::string_view key, bool value) {
  absl::StrAppend(&line_, " ", key, "=", value ? "true" : "false");
  return *this;
}

LogEvent& LogEvent::AddSeconds(absl::string_view key, absl::Duration value) {
  // Six significant digits: microseconds for a short call, "10" for a 10 s grace.
  absl::StrAppend(&line_, " ", key, "=", absl::ToDoubleSeconds(value));
  return *this;
}

void LogEvent::Log() {
  if (written_) return;
  written_ = true;
  LogLine(line_);
}

void LogLine(absl::string_view line) {
  std::string out = absl::StrCat(line, "\n");
  // One fwrite per line: stdio locks the stream for the call, so lines never interleave.
  std::fwrite(out.data(), 1, out.size(), stderr);
  std::fflush(stderr);
}

}  // namespace orient::server

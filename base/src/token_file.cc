#include "orient/base/token_file.h"

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "orient/base/flag_file.h"

namespace orient {
namespace {

// A token travels as an HTTP/2 header value after "Bearer ": printable ASCII, no spaces.
bool IsTokenChar(char c) { return c > 0x20 && c < 0x7f; }

}  // namespace

absl::StatusOr<std::vector<std::string>> ParseTokenLines(absl::string_view text,
                                                         absl::string_view source) {
  std::vector<std::string> tokens;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    line = absl::StripAsciiWhitespace(line);
    if (line.empty() || absl::StartsWith(line, "#")) continue;
    for (char c : line) {
      if (!IsTokenChar(c)) {
        // The line is a secret: say where and why, never what.
        return absl::InvalidArgumentError(
            absl::StrCat(source, ": line ", line_number,
                         ": a token must be printable ASCII without spaces (one token per line)"));
      }
    }
    tokens.emplace_back(line);
  }
  return tokens;
}

absl::StatusOr<std::vector<std::string>> ReadTokenLines(absl::string_view flag,
                                                        const std::string& path) {
  absl::StatusOr<std::string> text = ReadFlagFile(flag, path);
  if (!text.ok()) return text.status();
  return ParseTokenLines(*text, absl::StrCat("--", flag, "=", path));
}

}  // namespace orient

// Token files: the bearer tokens in a file named by a flag, one per line, as orientd
// (--auth_token_file, every token accepted) and the orient CLI (--token_file, the one sent)
// read them.
//
//   absl::StatusOr<std::vector<std::string>> tokens = ReadTokenLines("token_file", path);
//   // "# ours\n\n  s3cret \n" gives {"s3cret"}
//
// Blank lines and lines starting with '#' are ignored, and whitespace around a token is
// stripped. A token is printable ASCII without spaces: it travels in an HTTP/2 header value
// after "Bearer ". How many tokens a file must hold is the caller's rule. Errors never show a
// token, only where it is.
#ifndef ORIENT_BASE_TOKEN_FILE_H_
#define ORIENT_BASE_TOKEN_FILE_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace orient {

// Returns the tokens in `text`, in file order (possibly none). `source` names the text in
// errors ("--auth_token_file=PATH"). Error: kInvalidArgument "SOURCE: line N: ..." for a
// token with a space or a character outside printable ASCII.
absl::StatusOr<std::vector<std::string>> ParseTokenLines(absl::string_view text,
                                                         absl::string_view source);

// Reads the file named by --`flag` (ReadFlagFile, flag_file.h) and returns ParseTokenLines of
// it, errors naming "--FLAG=PATH".
absl::StatusOr<std::vector<std::string>> ReadTokenLines(absl::string_view flag,
                                                        const std::string& path);

}  // namespace orient

#endif  // ORIENT_BASE_TOKEN_FILE_H_

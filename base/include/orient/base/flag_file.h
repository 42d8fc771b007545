// ReadFlagFile: the whole of a file named by a start-up flag, with errors that name the flag.
//
//   absl::StatusOr<std::string> pem = ReadFlagFile("tls_cert", "/etc/orient/tls/tls.crt");
//   // on error: "--tls_cert=/etc/orient/tls/tls.crt: cannot read: No such file or directory"
#ifndef ORIENT_BASE_FLAG_FILE_H_
#define ORIENT_BASE_FLAG_FILE_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace orient {

// Reads `path` (at most 1 MiB: these are certificates, keys and token lists). Errors, each
// "--FLAG=PATH: ...": kNotFound (no such file), kPermissionDenied (not readable),
// kInvalidArgument (empty, a directory, or larger than 1 MiB), kInternal (other I/O errors).
absl::StatusOr<std::string> ReadFlagFile(absl::string_view flag, const std::string& path);

}  // namespace orient

#endif  // ORIENT_BASE_FLAG_FILE_H_

#include "orient/base/flag_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace orient {
namespace {

constexpr off_t kMaxBytes = 1 << 20;

absl::Status ErrnoError(int err, absl::string_view prefix) {
  const std::string message = absl::StrCat(prefix, "cannot read: ", std::strerror(err));
  switch (err) {
    case ENOENT:
    case ENOTDIR:
      return absl::NotFoundError(message);
    case EACCES:
    case EPERM:
      return absl::PermissionDeniedError(message);
    default:
      return absl::InternalError(message);
  }
}

}  // namespace

absl::StatusOr<std::string> ReadFlagFile(absl::string_view flag, const std::string& path) {
  const std::string prefix = absl::StrCat("--", flag, "=", path, ": ");
  if (path.empty()) return absl::InvalidArgumentError(absl::StrCat("--", flag, " is empty"));
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return ErrnoError(errno, prefix);
  struct stat st;
  if (fstat(fd, &st) != 0) {
    const int err = errno;
    close(fd);
    return ErrnoError(err, prefix);
  }
  if (!S_ISREG(st.st_mode)) {
    close(fd);
    return absl::InvalidArgumentError(absl::StrCat(prefix, "not a regular file"));
  }
  // Kubernetes Secret volumes are symlinks to regular files: open() followed them already.
  std::string data;
  char buffer[8192];
  for (;;) {
    const ssize_t n = read(fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      close(fd);
      return ErrnoError(err, prefix);
    }
    if (n == 0) break;
    data.append(buffer, static_cast<size_t>(n));
    if (static_cast<off_t>(data.size()) > kMaxBytes) {
      close(fd);
      return absl::InvalidArgumentError(absl::StrCat(prefix, "larger than 1 MiB"));
    }
  }
  close(fd);
  if (data.empty()) return absl::InvalidArgumentError(absl::StrCat(prefix, "the file is empty"));
  return data;
}

}  // namespace orient

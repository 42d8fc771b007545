// TokenAuth: bearer-token authentication of orient.v1 calls (orientd --auth_token_file).
//
//   ORIENT_ASSIGN_OR_RETURN(TokenAuth auth, TokenAuth::FromFile("/etc/orient/auth/token"));
//   absl::Status s = auth.Check(context->client_metadata());
//   // kUnauthenticated when "authorization: Bearer TOKEN" is missing or TOKEN is not accepted
//
// The token file holds one accepted token per line (several let clients move from an old token
// to a new one without downtime); blank lines and lines starting with '#' are ignored, and
// whitespace around a token is stripped. A token is printable ASCII without spaces (it travels
// in an HTTP/2 header). The file is read once, at start, by orient/base/token_file.h, the
// reader the CLI's --token_file shares.
//
// Comparison is in constant time: the presented token is compared with every accepted token
// in full, so neither the position of the first differing byte nor which token matched shows
// in the time taken. Tokens never appear in logs or error messages.
#ifndef ORIENT_SERVER_TOKEN_AUTH_H_
#define ORIENT_SERVER_TOKEN_AUTH_H_

#include <grpcpp/support/string_ref.h>

#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace orient::server {

class TokenAuth {
 public:
  // Parses the token file's text. `source` names it in errors ("--auth_token_file=PATH").
  // Errors: kInvalidArgument naming the line of a token with spaces or control characters,
  // or when the file holds no token at all.
  static absl::StatusOr<TokenAuth> Parse(absl::string_view text, absl::string_view source);

  // Reads and parses `path`. Errors: kNotFound / kPermissionDenied / kInvalidArgument, each
  // naming the flag and the path.
  static absl::StatusOr<TokenAuth> FromFile(const std::string& path);

  // OK when `metadata` holds "authorization: Bearer TOKEN" (the scheme case-insensitive) with
  // an accepted TOKEN; otherwise kUnauthenticated with a message saying what was wrong.
  absl::Status Check(const std::multimap<grpc::string_ref, grpc::string_ref>& metadata) const;

  // True if `token` is one of the accepted tokens (constant time, see above).
  bool Accepts(absl::string_view token) const;

  int size() const { return static_cast<int>(tokens_.size()); }

 private:
  explicit TokenAuth(std::vector<std::string> tokens) : tokens_(std::move(tokens)) {}

  std::vector<std::string> tokens_;  // non-empty, each non-empty
};

// Compares `secret` with `given` in time that depends only on their lengths, never on their
// contents. `secret` must not be empty.
bool ConstantTimeEquals(absl::string_view secret, absl::string_view given);

}  // namespace orient::server

#endif  // ORIENT_SERVER_TOKEN_AUTH_H_

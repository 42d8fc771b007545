#include "orient/server/token_auth.h"

#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "orient/base/status_macros.h"
#include "orient/base/token_file.h"

namespace orient::server {
namespace {

constexpr absl::string_view kHowToSend =
    "send metadata 'authorization: Bearer TOKEN' (orient --token_file=FILE; Python "
    "orient.Client(token=...))";

// The server needs at least one token to accept (token_file.h reads the lines).
absl::Status HasAToken(const std::vector<std::string>& tokens, absl::string_view source) {
  if (!tokens.empty()) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(
      source, ": no token (one token per line; blank lines and '#' comments are ignored)"));
}

}  // namespace

bool ConstantTimeEquals(absl::string_view secret, absl::string_view given) {
  // Every byte of `given` is compared with a byte of `secret` (cycling through it, so the loop
  // neither branches on nor stops at secret's length); the differences are ORed together.
  unsigned diff = secret.size() == given.size() ? 0u : 1u;
  const size_t n = secret.size();
  for (size_t i = 0; i < given.size(); ++i) {
    diff |= static_cast<unsigned char>(secret[i % n]) ^ static_cast<unsigned char>(given[i]);
  }
  return diff == 0;
}

absl::StatusOr<TokenAuth> TokenAuth::Parse(absl::string_view text, absl::string_view source) {
  absl::StatusOr<std::vector<std::string>> tokens = ParseTokenLines(text, source);
  if (!tokens.ok()) return tokens.status();
  ORIENT_RETURN_IF_ERROR(HasAToken(*tokens, source));
  return TokenAuth(*std::move(tokens));
}

absl::StatusOr<TokenAuth> TokenAuth::FromFile(const std::string& path) {
  absl::StatusOr<std::vector<std::string>> tokens = ReadTokenLines("auth_token_file", path);
  if (!tokens.ok()) return tokens.status();
  ORIENT_RETURN_IF_ERROR(HasAToken(*tokens, absl::StrCat("--auth_token_file=", path)));
  return TokenAuth(*std::move(tokens));
}

bool TokenAuth::Accepts(absl::string_view token) const {
  bool accepted = false;
  // No early exit: every accepted token is compared, whichever matches.
  for (const std::string& t : tokens_) accepted |= ConstantTimeEquals(t, token);
  return accepted;
}

absl::Status TokenAuth::Check(
    const std::multimap<grpc::string_ref, grpc::string_ref>& metadata) const {
  const auto range = metadata.equal_range("authorization");
  if (range.first == range.second) {
    return absl::UnauthenticatedError(
        absl::StrCat("orientd requires a token and the call carried none: ", kHowToSend));
  }
  if (std::next(range.first) != range.second) {
    return absl::UnauthenticatedError(
        "the call carried more than one 'authorization' metadata entry; send exactly one");
  }
  const absl::string_view value(range.first->second.data(), range.first->second.size());
  constexpr absl::string_view kScheme = "bearer ";
  if (value.size() <= kScheme.size() ||
      !absl::EqualsIgnoreCase(value.substr(0, kScheme.size()), kScheme)) {
    return absl::UnauthenticatedError(
        absl::StrCat("the 'authorization' metadata is not 'Bearer TOKEN': ", kHowToSend));
  }
  if (!Accepts(absl::StripAsciiWhitespace(value.substr(kScheme.size())))) {
    return absl::UnauthenticatedError(
        "the token is not accepted by this server (check the client's token against "
        "orientd's --auth_token_file)");
  }
  return absl::OkStatus();
}

}  // namespace orient::server

// Server security from start-up flags: TLS or mutual TLS credentials, bearer tokens, and the
// warning for plaintext off loopback (orientd --tls_cert, --tls_key, --tls_client_ca,
// --auth_token_file).
//
//   SecurityFlags flags;
//   flags.tls_cert = "server.crt";
//   flags.tls_key = "server.key";
//   absl::StatusOr<ServerSecurity> security = LoadServerSecurity(flags);
//   // on error: exit 2 with security.status().message(), which names the flag
//   builder.AddListeningPort(listen, security->credentials, &port);
//   service.RequireTokens(security->tokens);
//   LogSecurity(listen, *security);
//
// What is verified: with --tls_cert/--tls_key every connection is TLS (gRPC's OpenSSL
// handshake, TLS 1.2 or 1.3); with --tls_client_ca as well, a client must present a
// certificate that chains to that CA, or the handshake fails (the call never reaches orientd).
// Files are PEM, read once at start; a rotated certificate needs a restart.
#ifndef ORIENT_SERVER_SECURITY_H_
#define ORIENT_SERVER_SECURITY_H_

#include <grpcpp/security/server_credentials.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "orient/server/token_auth.h"

namespace orient::server {

// The flags' values, as given ("" when not set).
struct SecurityFlags {
  std::string tls_cert;
  std::string tls_key;
  std::string tls_client_ca;
  std::string auth_token_file;
};

struct ServerSecurity {
  // SslServerCredentials with TLS, else InsecureServerCredentials.
  std::shared_ptr<grpc::ServerCredentials> credentials;
  // The accepted tokens, or null when calls need none.
  std::shared_ptr<const TokenAuth> tokens;
  bool tls = false;
  bool mutual_tls = false;
};

// Checks the combination of flags and reads every file they name. Errors
// (kInvalidArgument, kNotFound, kPermissionDenied) name the flag: a key without a certificate
// or the reverse, --tls_client_ca without them, a file that is missing, unreadable, empty or
// not PEM, a token file without a token.
absl::StatusOr<ServerSecurity> LoadServerSecurity(const SecurityFlags& flags);

// True if the listen address (HOST:PORT, [V6]:PORT, unix:PATH) can only be reached from this
// machine: 127.0.0.0/8, ::1 (also as ::ffff:127.x.x.x), "localhost", or a unix socket.
// 0.0.0.0, [::], an empty host and any other name or address are not.
bool IsLoopbackListenAddress(absl::string_view listen);

// Logs what protects `listen` (one line), and a loud multi-line warning when it is plaintext
// off loopback (more so when tokens would then travel in the clear), and when a key or token
// file is readable by every user of the machine.
void LogSecurity(absl::string_view listen, const SecurityFlags& flags,
                 const ServerSecurity& security);

}  // namespace orient::server

#endif  // ORIENT_SERVER_SECURITY_H_

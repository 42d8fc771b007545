#include "orient/server/security.h"

#include <arpa/inet.h>
#include <grpcpp/security/server_credentials.h>
#include <netinet/in.h>
#include <sys/stat.h>

#include <cstring>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "orient/base/flag_file.h"
#include "orient/server/log.h"

namespace orient::server {
namespace {

// Reads a PEM file for `flag` and checks that it holds `what` ("CERTIFICATE", "PRIVATE KEY"):
// gRPC itself only fails later, at BuildAndStart, with a message that names no flag.
absl::StatusOr<std::string> ReadPem(absl::string_view flag, const std::string& path,
                                    absl::string_view what) {
  absl::StatusOr<std::string> pem = ReadFlagFile(flag, path);
  if (!pem.ok()) return pem.status();
  // "-----BEGIN PRIVATE KEY-----", "-----BEGIN EC PRIVATE KEY-----", "-----BEGIN RSA ...".
  const bool found = what == "CERTIFICATE" ? absl::StrContains(*pem, "-----BEGIN CERTIFICATE-----")
                                           : absl::StrContains(*pem, "-----BEGIN ") &&
                                                 absl::StrContains(*pem, "PRIVATE KEY-----");
  if (!found) {
    return absl::InvalidArgumentError(absl::StrCat("--", flag, "=", path, ": not a PEM ",
                                                   absl::AsciiStrToLower(what), " (no '-----BEGIN ",
                                                   what, "-----' block)"));
  }
  return pem;
}

// True if `path` can be read by every user (mode o+r).
bool WorldReadable(const std::string& path) {
  struct stat st;
  return !path.empty() && stat(path.c_str(), &st) == 0 && (st.st_mode & S_IROTH) != 0;
}

}  // namespace

absl::StatusOr<ServerSecurity> LoadServerSecurity(const SecurityFlags& flags) {
  ServerSecurity security;
  const bool cert = !flags.tls_cert.empty();
  const bool key = !flags.tls_key.empty();
  if (cert != key) {
    return absl::InvalidArgumentError(
        cert ? "--tls_cert needs --tls_key (the certificate's private key)"
             : "--tls_key needs --tls_cert (the certificate the key belongs to)");
  }
  if (!flags.tls_client_ca.empty() && !cert) {
    return absl::InvalidArgumentError(
        "--tls_client_ca needs --tls_cert and --tls_key (client certificates are checked only "
        "over TLS)");
  }
  if (cert) {
    grpc::SslServerCredentialsOptions options;
    grpc::SslServerCredentialsOptions::PemKeyCertPair pair;
    absl::StatusOr<std::string> chain = ReadPem("tls_cert", flags.tls_cert, "CERTIFICATE");
    if (!chain.ok()) return chain.status();
    absl::StatusOr<std::string> private_key = ReadPem("tls_key", flags.tls_key, "PRIVATE KEY");
    if (!private_key.ok()) return private_key.status();
    pair.cert_chain = *std::move(chain);
    pair.private_key = *std::move(private_key);
    options.pem_key_cert_pairs.push_back(std::move(pair));
    if (!flags.tls_client_ca.empty()) {
      absl::StatusOr<std::string> ca = ReadPem("tls_client_ca", flags.tls_client_ca, "CERTIFICATE");
      if (!ca.ok()) return ca.status();
      options.pem_root_certs = *std::move(ca);
      options.client_certificate_request =
          GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
      security.mutual_tls = true;
    } else {
      options.client_certificate_request = GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE;
    }
    security.credentials = grpc::SslServerCredentials(options);
    security.tls = true;
  } else {
    security.credentials = grpc::InsecureServerCredentials();
  }
  if (!flags.auth_token_file.empty()) {
    absl::StatusOr<TokenAuth> tokens = TokenAuth::FromFile(flags.auth_token_file);
    if (!tokens.ok()) return tokens.status();
    security.tokens = std::make_shared<const TokenAuth>(*std::move(tokens));
  }
  return security;
}

bool IsLoopbackListenAddress(absl::string_view listen) {
  if (absl::StartsWith(listen, "unix:") || absl::StartsWith(listen, "unix-abstract:")) {
    return true;
  }
  absl::string_view host = listen;
  if (absl::ConsumePrefix(&host, "[")) {
    const size_t close = host.find(']');
    if (close == absl::string_view::npos) return false;
    host = host.substr(0, close);
  } else {
    const size_t colon = host.rfind(':');
    if (colon != absl::string_view::npos) host = host.substr(0, colon);
  }
  if (absl::EqualsIgnoreCase(host, "localhost")) return true;
  const std::string h(host);
  in_addr v4;
  if (inet_pton(AF_INET, h.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6;
  if (inet_pton(AF_INET6, h.c_str(), &v6) == 1) {
    if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
    return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
  }
  return false;  // "", 0.0.0.0, ::, or a name that may resolve to anything
}

void LogSecurity(absl::string_view listen, const SecurityFlags& flags,
                 const ServerSecurity& security) {
  Log("security: %s; %s",
      security.mutual_tls ? "mutual TLS (client certificates required and verified)"
      : security.tls      ? "TLS (no client certificates)"
                          : "plaintext (no TLS)",
      security.tokens != nullptr ? absl::StrCat("bearer token required (", security.tokens->size(),
                                                " accepted); health exempt")
                                 : std::string("no token required"));
  if (!security.tls && !IsLoopbackListenAddress(listen)) {
    Log("WARNING: ****************************************************************");
    Log("WARNING: PLAINTEXT on %s, which is NOT loopback: anyone on the network path can", listen);
    Log("WARNING: read and alter every request and answer%s.",
        security.tokens != nullptr ? ", and steal the bearer tokens" : "");
    Log("WARNING: Serve with --tls_cert and --tls_key, or listen on 127.0.0.1 only.");
    Log("WARNING: ****************************************************************");
  }
  if (WorldReadable(flags.tls_key)) {
    Log("warning: --tls_key=%s is readable by every user (chmod o-r)", flags.tls_key);
  }
  if (WorldReadable(flags.auth_token_file)) {
    Log("warning: --auth_token_file=%s is readable by every user (chmod o-r)",
        flags.auth_token_file);
  }
}

}  // namespace orient::server

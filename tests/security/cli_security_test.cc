// The `orient` CLI's --tls_ca, --tls_cert, --tls_key, --tls_server_name and --token_file end
// to end against the real orientd on loopback.
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/client/subprocess.h"
#include "tests/security/test_certs.h"

namespace orient::security_testing {
namespace {

using client_testing::kOrientCliPath;
using client_testing::Orientd;
using client_testing::ProcessResult;
using client_testing::RunProcess;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kToken[] = "cli-token-0123456789";
// quat@ned identity to ypr:deg@ros: facing north in NED is yaw 90 in ROS (README).
constexpr char kInput[] = "1,0,0,0\n";
constexpr char kExpected[] = "90,0,0\n";

class CliSecurityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(certs_.error(), "");
    token_file_ = certs_.Write("cli-token", absl::StrCat("# the CLI's token\n", kToken, "\n"));
  }

  // Starts orientd with mutual TLS and a token.
  void StartSecureServer() {
    std::vector<std::string> flags = certs_.MutualTlsFlags();
    flags.push_back("--auth_token_file=" + token_file_);
    absl::StatusOr<std::unique_ptr<Orientd>> server = Orientd::Start(flags);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
  }

  // `orient SUBCOMMAND --server=... flags`.
  ProcessResult Orient(const std::string& subcommand, const std::vector<std::string>& flags,
                       const std::string& input = "") {
    std::vector<std::string> argv = {kOrientCliPath, subcommand,
                                     "--server=" + (server_ ? server_->address() : "127.0.0.1:1")};
    argv.insert(argv.end(), flags.begin(), flags.end());
    if (subcommand == "convert") {
      argv.push_back("--from=quat@ned");
      argv.push_back("--to=ypr:deg@ros");
    }
    return RunProcess(argv, input, absl::Seconds(60));
  }

  std::vector<std::string> GoodTls() const {
    return {"--tls_ca=" + certs_.Path("ca.crt"), "--tls_cert=" + certs_.Path("client.crt"),
            "--tls_key=" + certs_.Path("client.key")};
  }

  const TestCerts& certs_ = TestCerts::Get();
  std::string token_file_;
  std::unique_ptr<Orientd> server_;
};

TEST_F(CliSecurityTest, ConvertOverMutualTlsWithToken) {
  StartSecureServer();
  std::vector<std::string> flags = GoodTls();
  flags.push_back("--token_file=" + token_file_);
  ProcessResult r = Orient("convert", flags, kInput);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, kExpected);
  // The certificate names localhost too.
  flags.push_back("--tls_server_name=localhost");
  r = Orient("convert", flags, kInput);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, kExpected);
  r = Orient("describe", flags);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(CliSecurityTest, MissingOrWrongTokenIsUnauthenticated) {
  StartSecureServer();
  ProcessResult r = Orient("convert", GoodTls(), kInput);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("UNAUTHENTICATED"));
  EXPECT_EQ(r.out, "");
  std::vector<std::string> flags = GoodTls();
  flags.push_back("--token_file=" + certs_.Write("cli-wrong", "wrong-token\n"));
  r = Orient("convert", flags, kInput);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("UNAUTHENTICATED"));
  r = Orient("describe", flags);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("UNAUTHENTICATED"));
}

TEST_F(CliSecurityTest, HealthNeedsTlsButNoToken) {
  StartSecureServer();
  ProcessResult r = Orient("health", GoodTls());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("SERVING"));
}

TEST_F(CliSecurityTest, FailedHandshakesAreUnavailable) {
  StartSecureServer();
  std::vector<std::vector<std::string>> cases = {
      {},                                     // plaintext against TLS
      {"--tls_ca=" + certs_.Path("ca.crt")},  // no client certificate
      {"--tls_ca=" + certs_.Path("ca.crt"), "--tls_cert=" + certs_.Path("other-client.crt"),
       "--tls_key=" + certs_.Path("other-client.key")},  // a client certificate of another CA
      {"--tls_ca=" + certs_.Path("other-ca.crt"), "--tls_cert=" + certs_.Path("client.crt"),
       "--tls_key=" + certs_.Path("client.key")},  // the server's certificate is not trusted
  };
  std::vector<std::string> wrong_name = GoodTls();
  wrong_name.push_back("--tls_server_name=not-the-server.example");
  cases.push_back(wrong_name);
  for (std::vector<std::string> flags : cases) {
    flags.push_back("--token_file=" + token_file_);
    ProcessResult r = Orient("convert", flags, kInput);
    EXPECT_EQ(r.exit_code, 3) << absl::StrJoin(flags, " ") << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr("UNAVAILABLE")) << absl::StrJoin(flags, " ");
    EXPECT_EQ(r.out, "");
  }
  // And the server still serves a good client.
  std::vector<std::string> flags = GoodTls();
  flags.push_back("--token_file=" + token_file_);
  ProcessResult r = Orient("convert", flags, kInput);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, kExpected);
}

TEST_F(CliSecurityTest, TokenOverPlaintextLoopback) {
  absl::StatusOr<std::unique_ptr<Orientd>> server =
      Orientd::Start({"--auth_token_file=" + token_file_});
  ASSERT_TRUE(server.ok()) << server.status();
  server_ = *std::move(server);
  ProcessResult r = Orient("convert", {"--token_file=" + token_file_}, kInput);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, kExpected);
  r = Orient("convert", {}, kInput);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("UNAUTHENTICATED"));
  r = Orient("health", {});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(CliSecurityTest, BadClientFlagsAreUsageErrors) {
  const std::string missing = certs_.Path("no-such-file");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--tls_cert=" + certs_.Path("client.crt")}, "--tls_cert needs --tls_key"},
      {{"--tls_key=" + certs_.Path("client.key")}, "--tls_key needs --tls_cert"},
      {{"--tls_ca=" + missing}, "--tls_ca=" + missing},
      {{"--token_file=" + missing}, "--token_file=" + missing},
      {{"--token_file=" + certs_.Write("two-tokens", "a\nb\n")}, "holds 2 tokens"},
      {{"--token_file=" + certs_.Write("no-token", "# none\n")}, "holds 0 tokens"},
      // The server's rule for a token (orient/base/token_file.h), naming the line, not the token.
      {{"--token_file=" + certs_.Write("spaced-token", "# ours\nbad token\n")},
       "--token_file=" + certs_.Path("spaced-token") +
           ": line 2: a token must be printable ASCII without spaces"},
      {{"--tls_server_name=localhost"}, "--tls_server_name needs TLS"},
      {{"--tls_ca=" + certs_.dir()}, "--tls_ca=" + certs_.dir() + ": not a regular file"},
  };
  for (const auto& [flags, expected] : cases) {
    ProcessResult r = Orient("health", flags);
    EXPECT_EQ(r.exit_code, 2) << expected << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(expected));
    EXPECT_THAT(r.err, Not(HasSubstr("bad token"))) << "the error shows a token";
  }
  // A missing file says why it cannot be read, as orientd's flags do.
  ProcessResult r = Orient("health", {"--token_file=" + missing});
  EXPECT_THAT(r.err, HasSubstr("NOT_FOUND: --token_file=" + missing +
                               ": cannot read: No such file or directory"));
}

}  // namespace
}  // namespace orient::security_testing

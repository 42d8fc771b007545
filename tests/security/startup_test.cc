// orientd's security flags at start: clear errors (exit 2, naming the flag) for bad
// combinations and files, and for a stray positional argument; and the loud warning for
// plaintext off loopback. Only binds 127.0.0.1, except one brief 0.0.0.0:0 start that
// receives no traffic.
#include <grpcpp/grpcpp.h>

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/v1/orient_service.grpc.pb.h"
#include "tests/security/test_certs.h"

namespace orient::security_testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

struct BadFlags {
  std::string name;
  std::vector<std::string> flags;  // names relative to the cert dir are filled in below
  std::string expected;            // in stderr
};

class StartupTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(certs_.error(), ""); }
  const TestCerts& certs_ = TestCerts::Get();
};

TEST_F(StartupTest, BadSecurityFlagsExitTwoNamingTheFlag) {
  const std::string crt = certs_.Path("server.crt"), key = certs_.Path("server.key");
  const std::string ca = certs_.Path("ca.crt"), missing = certs_.Path("no-such-file");
  const std::vector<BadFlags> cases = {
      {"cert without key", {"--tls_cert=" + crt}, "--tls_cert needs --tls_key"},
      {"key without cert", {"--tls_key=" + key}, "--tls_key needs --tls_cert"},
      {"client ca without cert", {"--tls_client_ca=" + ca}, "--tls_client_ca needs --tls_cert"},
      {"missing cert",
       {"--tls_cert=" + missing, "--tls_key=" + key},
       "--tls_cert=" + missing + ": cannot read: No such file or directory"},
      {"missing key", {"--tls_cert=" + crt, "--tls_key=" + missing}, "--tls_key=" + missing},
      {"missing client ca",
       {"--tls_cert=" + crt, "--tls_key=" + key, "--tls_client_ca=" + missing},
       "--tls_client_ca=" + missing},
      {"key given as cert",
       {"--tls_cert=" + key, "--tls_key=" + key},
       "--tls_cert=" + key + ": not a PEM certificate"},
      {"cert given as key",
       {"--tls_cert=" + crt, "--tls_key=" + crt},
       "--tls_key=" + crt + ": not a PEM private key"},
      {"a directory", {"--tls_cert=" + certs_.dir(), "--tls_key=" + key}, "not a regular file"},
      {"empty file", {"--auth_token_file=" + certs_.Write("empty", "")}, "the file is empty"},
      {"comments only",
       {"--auth_token_file=" + certs_.Write("comments", "# nothing\n\n   \n")},
       "no token"},
      {"token with a space",
       {"--auth_token_file=" + certs_.Write("spaced", "good\nbad token\n")},
       "line 2: a token must be printable ASCII without spaces"},
      {"missing token file",
       {"--auth_token_file=" + missing},
       "--auth_token_file=" + missing + ": cannot read"},
  };
  for (const BadFlags& c : cases) {
    std::vector<std::string> flags = c.flags;
    flags.push_back("--listen=127.0.0.1:0");
    StartupRun run = RunOrientdStartup(flags);
    EXPECT_FALSE(run.listened) << c.name;
    EXPECT_EQ(run.exit_code, 2) << c.name << "\n" << run.err;
    EXPECT_THAT(run.err, HasSubstr(c.expected)) << c.name;
    EXPECT_THAT(run.err, Not(HasSubstr("bad token"))) << c.name << ": the error shows a token";
  }
}

TEST_F(StartupTest, PositionalArgumentExitsTwoNamingIt) {
  // "--tune_malloc false" leaves "false" behind: a bool flag takes its value only after '='.
  const std::vector<std::vector<std::string>> cases = {
      {"stray"}, {"--tune_malloc", "false"}, {"--", "stray"}};
  for (const std::vector<std::string>& flags : cases) {
    std::vector<std::string> args = {"--listen=127.0.0.1:0"};
    args.insert(args.end(), flags.begin(), flags.end());
    StartupRun run = RunOrientdStartup(args);
    const std::string& stray = flags.back();
    EXPECT_FALSE(run.listened) << stray;
    EXPECT_EQ(run.exit_code, 2) << stray << "\n" << run.err;
    EXPECT_THAT(run.err, HasSubstr("orientd: unexpected argument '" + stray + "'"));
  }
}

TEST_F(StartupTest, KeyOfAnotherCertificateFailsToStart) {
  StartupRun run =
      RunOrientdStartup({"--listen=127.0.0.1:0", "--tls_cert=" + certs_.Path("server.crt"),
                         "--tls_key=" + certs_.Path("client.key")});
  EXPECT_FALSE(run.listened);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_THAT(run.err, HasSubstr("--tls_cert/--tls_key"));
}

TEST_F(StartupTest, PlaintextOnAllInterfacesWarnsLoudly) {
  // Binds every interface on a kernel-chosen port for well under a second; nothing connects.
  StartupRun run = RunOrientdStartup({"--listen=0.0.0.0:0"});
  ASSERT_TRUE(run.listened) << run.err;
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("WARNING: PLAINTEXT on 0.0.0.0:"));
  EXPECT_THAT(run.err, HasSubstr("which is NOT loopback"));
  EXPECT_THAT(run.err, HasSubstr("security: plaintext (no TLS); no token required"));
}

TEST_F(StartupTest, PlaintextOnAllInterfacesWithTokensWarnsOfThem) {
  StartupRun run = RunOrientdStartup(
      {"--listen=0.0.0.0:0", "--auth_token_file=" + certs_.Write("warn-token", "t0ken\n")});
  ASSERT_TRUE(run.listened) << run.err;
  EXPECT_THAT(run.err, HasSubstr("WARNING: PLAINTEXT"));
  EXPECT_THAT(run.err, HasSubstr("steal the bearer tokens"));
  EXPECT_THAT(run.err, Not(HasSubstr("t0ken")));
}

TEST_F(StartupTest, LoopbackPlaintextDoesNotWarn) {
  for (const std::string listen : {"127.0.0.1:0", "localhost:0"}) {
    StartupRun run = RunOrientdStartup({"--listen=" + listen});
    ASSERT_TRUE(run.listened) << listen << "\n" << run.err;
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_THAT(run.err, HasSubstr("security: plaintext (no TLS)")) << listen;
    EXPECT_THAT(run.err, Not(HasSubstr("WARNING"))) << listen;
  }
}

TEST_F(StartupTest, RefusedTokensAreLoggedRateLimitedWithoutTheToken) {
  constexpr char kWrong[] = "wrong-token-xyz";
  StartupRun run = RunOrientdStartup(
      {"--listen=127.0.0.1:0", "--auth_token_file=" + certs_.Write("log-tokens", "right\n")},
      absl::Seconds(30), [&](const std::string& address) {
        auto stub = v1::OrientService::NewStub(
            grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
        for (int i = 0; i < 3; ++i) {
          grpc::ClientContext context;
          context.set_deadline(absl::ToChronoTime(absl::Now() + absl::Seconds(10)));
          context.AddMetadata("authorization", absl::StrCat("Bearer ", kWrong));
          v1::DescribeResponse response;
          EXPECT_EQ(stub->Describe(&context, v1::DescribeRequest(), &response).error_code(),
                    grpc::StatusCode::UNAUTHENTICATED);
        }
      });
  ASSERT_TRUE(run.listened) << run.err;
  // One line for the three calls (one per 10 s at most), naming the peer and the reason.
  EXPECT_THAT(run.err, HasSubstr("auth: refused a call from ipv4:127.0.0.1:"));
  EXPECT_THAT(run.err, HasSubstr("the token is not accepted"));
  const size_t first = run.err.find("auth: refused");
  EXPECT_EQ(run.err.find("auth: refused", first + 1), std::string::npos) << run.err;
  EXPECT_THAT(run.err, Not(HasSubstr(kWrong)));
}

TEST_F(StartupTest, TlsLogsWhatIsVerified) {
  std::vector<std::string> flags = certs_.MutualTlsFlags();
  flags.push_back("--listen=127.0.0.1:0");
  StartupRun run = RunOrientdStartup(flags);
  ASSERT_TRUE(run.listened) << run.err;
  EXPECT_THAT(run.err, HasSubstr("security: mutual TLS (client certificates required and "
                                 "verified)"));
  EXPECT_THAT(run.err, Not(HasSubstr("WARNING")));
}

}  // namespace
}  // namespace orient::security_testing

// The pieces of orient/server/security.h and orient/server/token_auth.h, without a running server.
#include <map>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/base/flag_file.h"
#include "orient/server/security.h"
#include "orient/server/token_auth.h"

namespace orient::server {
namespace {

using ::testing::HasSubstr;

TEST(IsLoopbackListenAddress, LoopbackOnly) {
  for (const char* a :
       {"127.0.0.1:50051", "127.1.2.3:0", "localhost:1", "LOCALHOST:1", "[::1]:50051",
        "[::ffff:127.0.0.1]:5", "unix:/tmp/orient.sock", "unix-abstract:orient"}) {
    EXPECT_TRUE(IsLoopbackListenAddress(a)) << a;
  }
  for (const char* a : {"0.0.0.0:50051", "[::]:50051", ":50051", "10.0.0.1:50051", "128.0.0.1:1",
                        "[::ffff:10.0.0.1]:5", "orient.internal:50051", "localhost.example.com:1",
                        "[::1:50051", "1.127.0.0:1"}) {
    EXPECT_FALSE(IsLoopbackListenAddress(a)) << a;
  }
}

TEST(ConstantTimeEquals, ComparesWholeStrings) {
  EXPECT_TRUE(ConstantTimeEquals("abc", "abc"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abd"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "ab"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abcabc"));  // the cycling must not make this equal
  EXPECT_FALSE(ConstantTimeEquals("abc", ""));
  EXPECT_FALSE(ConstantTimeEquals("a", "aa"));
}

TEST(TokenAuthParse, OneTokenPerLineWithCommentsAndBlanks) {
  absl::StatusOr<TokenAuth> auth = TokenAuth::Parse("# c\n\n  one \r\ntwo\n#three\n", "test");
  ASSERT_TRUE(auth.ok()) << auth.status();
  EXPECT_EQ(auth->size(), 2);
  EXPECT_TRUE(auth->Accepts("one"));
  EXPECT_TRUE(auth->Accepts("two"));
  EXPECT_FALSE(auth->Accepts("#three"));
  EXPECT_FALSE(auth->Accepts("three"));
  EXPECT_FALSE(auth->Accepts(""));
}

TEST(TokenAuthParse, Errors) {
  EXPECT_THAT(TokenAuth::Parse("\n# only\n", "F").status().message(), HasSubstr("F: no token"));
  absl::Status spaced = TokenAuth::Parse("ok\nnot ok\n", "F").status();
  EXPECT_EQ(spaced.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(spaced.message(), HasSubstr("F: line 2"));
  EXPECT_THAT(spaced.message(), ::testing::Not(HasSubstr("not ok")));
  EXPECT_FALSE(TokenAuth::Parse("t\x01k\n", "F").ok());
  EXPECT_FALSE(TokenAuth::Parse("t\xc3\xa9k\n", "F").ok());
}

TEST(TokenAuthCheck, Metadata) {
  absl::StatusOr<TokenAuth> auth = TokenAuth::Parse("tok\n", "test");
  ASSERT_TRUE(auth.ok());
  using Md = std::multimap<grpc::string_ref, grpc::string_ref>;
  EXPECT_TRUE(auth->Check(Md{{"authorization", "Bearer tok"}}).ok());
  EXPECT_TRUE(auth->Check(Md{{"authorization", "BEARER tok"}}).ok());
  EXPECT_EQ(auth->Check(Md{}).code(), absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(auth->Check(Md{{"x-other", "Bearer tok"}}).code(), absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(auth->Check(Md{{"authorization", "Bearer"}}).code(),
            absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(auth->Check(Md{{"authorization", "Bearer "}}).code(),
            absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(auth->Check(Md{{"authorization", "tok"}}).code(), absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(auth->Check(Md{{"authorization", "Bearer tok2"}}).code(),
            absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(
      auth->Check(Md{{"authorization", "Bearer tok"}, {"authorization", "Bearer tok"}}).code(),
      absl::StatusCode::kUnauthenticated);
}

TEST(ReadFlagFile, ErrorsNameTheFlagAndPath) {
  absl::StatusOr<std::string> missing = ReadFlagFile("tls_cert", "/nonexistent/orient.crt");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.status().message(), HasSubstr("--tls_cert=/nonexistent/orient.crt: "));
  absl::StatusOr<std::string> dir = ReadFlagFile("tls_key", "/");
  EXPECT_EQ(dir.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(dir.status().message(), HasSubstr("not a regular file"));
  EXPECT_EQ(ReadFlagFile("tls_key", "").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(ReadFlagFile("x", "/dev/null").status().message(), HasSubstr("not a regular"));
}

TEST(LoadServerSecurity, FlagCombinations) {
  SecurityFlags key_only;
  key_only.tls_key = "k";
  EXPECT_THAT(LoadServerSecurity(key_only).status().message(), HasSubstr("--tls_key needs"));
  SecurityFlags ca_only;
  ca_only.tls_client_ca = "ca";
  EXPECT_THAT(LoadServerSecurity(ca_only).status().message(),
              HasSubstr("--tls_client_ca needs --tls_cert"));
  SecurityFlags missing_tokens;
  missing_tokens.auth_token_file = "/nonexistent/tokens";
  EXPECT_THAT(LoadServerSecurity(missing_tokens).status().message(),
              HasSubstr("--auth_token_file=/nonexistent/tokens"));
}

TEST(LoadServerSecurity, NoFlagsIsPlaintextWithoutTokens) {
  absl::StatusOr<ServerSecurity> s = LoadServerSecurity(SecurityFlags());
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_FALSE(s->tls);
  EXPECT_FALSE(s->mutual_tls);
  EXPECT_EQ(s->tokens, nullptr);
  EXPECT_NE(s->credentials, nullptr);
}

}  // namespace
}  // namespace orient::server

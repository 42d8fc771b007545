// LogEvent and LogValue (orient/server/log.h): one key=value line per event, values quoted only
// when they must be.
#include "orient/server/log.h"

#include <string>

#include "absl/time/time.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace orient::server {
namespace {

using ::testing::EndsWith;
using ::testing::MatchesRegex;

TEST(LogValue, PlainWordsStayBare) {
  EXPECT_EQ(LogValue("quat@ned"), "quat@ned");
  EXPECT_EQ(LogValue("ipv4:127.0.0.1:53412"), "ipv4:127.0.0.1:53412");
  EXPECT_EQ(LogValue("ypr:deg@ENU/FLU"), "ypr:deg@ENU/FLU");
}

TEST(LogValue, SpacesQuotesEqualsAndEmptyAreQuotedAndEscaped) {
  EXPECT_EQ(LogValue(""), R"("")");
  EXPECT_EQ(LogValue("quat wxyz"), R"("quat wxyz")");
  EXPECT_EQ(LogValue("a=b"), R"("a=b")");
  EXPECT_EQ(LogValue(R"(say "hi")"), R"("say \"hi\"")");
  EXPECT_EQ(LogValue(R"(C:\x)"), R"("C:\\x")");
  EXPECT_EQ(LogValue("two\nlines"), R"("two\nlines")");
  EXPECT_EQ(LogValue(std::string("nul\0!", 5)), R"("nul\x00!")");
}

TEST(LogEvent, StartsWithTimeLevelAndEventThenTheFieldsInOrder) {
  LogEvent event("stream_end", LogLevel::kWarning);
  event.Add("stream", 17)
      .Add("peer", "ipv4:127.0.0.1:5555")
      .Add("from", "quat wxyz")
      .Add("continuous", true)
      .Add("resample_hz", 2.5)
      .AddSeconds("duration_s", absl::Milliseconds(1500));
  EXPECT_THAT(event.line(),
              MatchesRegex(R"(ts=[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}\.[0-9]{3}Z )"
                           R"(level=warning event=stream_end .*)"));
  EXPECT_THAT(event.line(),
              EndsWith(R"( stream=17 peer=ipv4:127.0.0.1:5555 from="quat wxyz" continuous=true )"
                       R"(resample_hz=2.5 duration_s=1.5)"));
}

TEST(LogEvent, LevelsAreLowerCaseWords) {
  EXPECT_THAT(LogEvent("x").line(), MatchesRegex(".* level=info event=x"));
  EXPECT_THAT(LogEvent("x", LogLevel::kError).line(), MatchesRegex(".* level=error event=x"));
}

TEST(LogEvent, LogWritesTheLineToStderrOnce) {
  LogEvent event("stopped");
  ::testing::internal::CaptureStderr();
  event.Log();
  event.Log();
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), event.line() + "\n");
}

TEST(Log, FreeFormMessageIsOneQuotedMsgField) {
  ::testing::internal::CaptureStderr();
  Log("grace over: %d streams", 2);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(),
              MatchesRegex("ts=[^ ]+ level=info event=message msg=\"grace over: 2 streams\"\n"));
}

}  // namespace
}  // namespace orient::server

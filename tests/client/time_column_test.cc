#include "orient/cli/time_column.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace orient::cli {
namespace {

using ::testing::HasSubstr;

int64_t Parse(const std::string& text, TimeUnit unit) {
  int64_t ns = -7;
  absl::Status s = ParseTime(text, unit, &ns);
  EXPECT_TRUE(s.ok()) << text << ": " << s;
  return ns;
}

TEST(ParseTime, IsExactInEveryUnit) {
  EXPECT_EQ(Parse("1403715524922000001", TimeUnit::kNanoseconds), 1403715524922000001);
  EXPECT_EQ(Parse("112574307", TimeUnit::kMicroseconds), 112574307000);
  EXPECT_EQ(Parse("1520530308.19", TimeUnit::kSeconds), 1520530308190000000);
  EXPECT_EQ(Parse("1520530308.190000001", TimeUnit::kSeconds), 1520530308190000001);
  EXPECT_EQ(Parse("-0.5", TimeUnit::kMilliseconds), -500000);
  EXPECT_EQ(Parse(" 2.500 ", TimeUnit::kMicroseconds), 2500);
  EXPECT_EQ(Parse("1.5000000000", TimeUnit::kSeconds), 1500000000);  // zeros past 1 ns
  EXPECT_EQ(Parse("-9223372036854775808", TimeUnit::kNanoseconds),
            std::numeric_limits<int64_t>::min());
}

TEST(ParseTime, RejectsWhatIsNotAnExactTime) {
  int64_t ns;
  EXPECT_THAT(ParseTime("1.5", TimeUnit::kNanoseconds, &ns).message(),
              HasSubstr("is not an integer number of nanoseconds"));
  EXPECT_THAT(ParseTime("1e9", TimeUnit::kSeconds, &ns).message(),
              HasSubstr("is not a decimal number"));
  EXPECT_THAT(ParseTime("0.0000000001", TimeUnit::kSeconds, &ns).message(),
              HasSubstr("finer than 1 ns"));
  EXPECT_THAT(ParseTime("9223372036854775808", TimeUnit::kNanoseconds, &ns).message(),
              HasSubstr("outside the int64"));
  EXPECT_THAT(ParseTime("9300000000", TimeUnit::kSeconds, &ns).message(),
              HasSubstr("outside the int64"));
  EXPECT_FALSE(ParseTime("", TimeUnit::kSeconds, &ns).ok());
  EXPECT_FALSE(ParseTime(".", TimeUnit::kSeconds, &ns).ok());
  EXPECT_FALSE(ParseTime("2026-12-13", TimeUnit::kSeconds, &ns).ok());
}

TEST(FormatTime, RoundTripsTheShortestDecimal) {
  for (TimeUnit unit : {TimeUnit::kNanoseconds, TimeUnit::kMicroseconds, TimeUnit::kMilliseconds,
                        TimeUnit::kSeconds}) {
    for (const char* text : {"0", "1", "-1", "1520530308", "112574307"}) {
      EXPECT_EQ(FormatTime(Parse(text, unit), unit), text);
    }
  }
  EXPECT_EQ(FormatTime(1520530308190000001, TimeUnit::kSeconds), "1520530308.190000001");
  EXPECT_EQ(FormatTime(1520530308190000000, TimeUnit::kSeconds), "1520530308.19");
  EXPECT_EQ(FormatTime(-500000, TimeUnit::kMilliseconds), "-0.5");
  EXPECT_EQ(FormatTime(std::numeric_limits<int64_t>::min(), TimeUnit::kSeconds),
            "-9223372036.854775808");
}

TEST(SecondsToNanoseconds, RoundsToTheNearestNanosecond) {
  EXPECT_EQ(*SecondsToNanoseconds(0.5), 500000000);
  EXPECT_EQ(*SecondsToNanoseconds(0), 0);
  EXPECT_EQ(*SecondsToNanoseconds(-0.1), -100000000);
  EXPECT_EQ(*SecondsToNanoseconds(1.4e-9), 1);
  EXPECT_EQ(*SecondsToNanoseconds(4e-10), 0);
  EXPECT_EQ(*SecondsToNanoseconds(9e9), 9000000000000000000);
  EXPECT_EQ(*SecondsToNanoseconds(-9223372036.854775808), std::numeric_limits<int64_t>::min());
}

TEST(SecondsToNanoseconds, RefusesWhatInt64NanosecondsCannotHold) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THAT(SecondsToNanoseconds(std::nan("")).status().message(), HasSubstr("not a number"));
  for (double s : {9.3e9, -9.3e9, 9223372036.854775808, inf, -inf, 1e300}) {
    absl::StatusOr<int64_t> ns = SecondsToNanoseconds(s);
    EXPECT_EQ(ns.status().code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_THAT(ns.status().message(), HasSubstr("outside the int64 nanosecond range")) << s;
  }
}

TEST(ParseTimeUnit, NamesTheBadWord) {
  EXPECT_TRUE(ParseTimeUnit("us").ok());
  EXPECT_THAT(ParseTimeUnit("min").status().message(), HasSubstr("'min'"));
}

}  // namespace
}  // namespace orient::cli

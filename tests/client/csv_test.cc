// The CLI's CSV reading and writing, without a server.
#include "orient/cli/csv.h"

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "absl/strings/numbers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/matchers.h"

namespace orient::cli {
namespace {

using ::orient::testing::IsOk;
using ::orient::testing::StatusIs;
using ::testing::ElementsAre;

const RowFormat kQuat{4, false, {"w", "x", "y", "z"}};
const RowFormat kQuatWithTime{4, true, {"w", "x", "y", "z"}};

TEST(SplitCsvLine, TrimsWhitespaceAroundFields) {
  EXPECT_THAT(SplitCsvLine(" 1 ,2,\t3 ,"), ElementsAre("1", "2", "3", ""));
  EXPECT_THAT(SplitCsvLine(""), ElementsAre(""));
}

TEST(LooksLikeHeader, NamesAndHashLinesAreHeaders) {
  EXPECT_TRUE(LooksLikeHeader("w,x,y,z"));
  EXPECT_TRUE(LooksLikeHeader("#timestamp, p_RS_R_x [m]"));
  EXPECT_TRUE(LooksLikeHeader("  # 1,2,3"));
  EXPECT_FALSE(LooksLikeHeader("1,0,0,0"));
  EXPECT_FALSE(LooksLikeHeader("1,x,0,0"));  // a data row with a typo stays data
  EXPECT_FALSE(LooksLikeHeader("nan,0,0,0"));
}

TEST(LineReader, NumbersLinesSkipsBlankOnesAndDropsCr) {
  std::istringstream in("a\r\n\n  \nb\nc");
  LineReader lines(&in);
  std::string line;
  int64_t number;
  ASSERT_TRUE(lines.Next(&line, &number));
  EXPECT_EQ(line, "a");
  EXPECT_EQ(number, 1);
  ASSERT_TRUE(lines.Next(&line, &number));
  EXPECT_EQ(line, "b");
  EXPECT_EQ(number, 4);
  ASSERT_TRUE(lines.Next(&line, &number));
  EXPECT_EQ(line, "c");
  EXPECT_EQ(number, 5);
  EXPECT_FALSE(lines.Next(&line, &number));
  EXPECT_FALSE(lines.failed());
}

TEST(ParseRow, ReadsNumbersInEveryNotation) {
  ParsedRow row;
  ASSERT_THAT(ParseRow("1, -2.5e-3 ,+3,5.35E-05", kQuat, &row), IsOk());
  EXPECT_THAT(row.values, ElementsAre(1, -2.5e-3, 3, 5.35e-05));
  ASSERT_THAT(ParseRow("nan,inf,-inf,0", kQuat, &row), IsOk());
  EXPECT_TRUE(std::isnan(row.values[0]));
  EXPECT_EQ(row.values[1], std::numeric_limits<double>::infinity());
}

TEST(ParseRow, KeepsTheTimeFieldVerbatim) {
  ParsedRow row;
  ASSERT_THAT(ParseRow("1403715524922000001, 1,0,0,0", kQuatWithTime, &row), IsOk());
  EXPECT_EQ(row.time, "1403715524922000001");
  EXPECT_THAT(row.values, ElementsAre(1, 0, 0, 0));
}

TEST(ParseRow, SaysWhatIsWrong) {
  ParsedRow row;
  EXPECT_THAT(ParseRow("1,0,0", kQuat, &row), StatusIs(absl::StatusCode::kInvalidArgument,
                                                       "expected 4 fields (w, x, y, z), found 3"));
  EXPECT_THAT(ParseRow("1,0,0,0", kQuatWithTime, &row),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "expected 5 fields (time, w, x, y, z), found 4"));
  EXPECT_THAT(ParseRow("1,,0,0", kQuat, &row),
              StatusIs(absl::StatusCode::kInvalidArgument, "field 2 (x) is empty"));
  EXPECT_THAT(ParseRow("1,0,0,1.2.3", kQuat, &row),
              StatusIs(absl::StatusCode::kInvalidArgument, "field 4 (z) '1.2.3' is not a number"));
  EXPECT_THAT(ParseRow(",1,0,0,0", kQuatWithTime, &row),
              StatusIs(absl::StatusCode::kInvalidArgument, "field 1 (time) is empty"));
}

TEST(FormatDouble, SeventeenDigitsReadBackExactly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-4, 4);
  for (int i = 0; i < 10000; ++i) {
    const double v = std::ldexp(u(rng), static_cast<int>(rng() % 200) - 100);
    double back;
    ASSERT_TRUE(absl::SimpleAtod(FormatDouble(v), &back)) << FormatDouble(v);
    ASSERT_EQ(back, v) << FormatDouble(v) << " (seed 7)";
  }
  EXPECT_EQ(FormatDouble(90), "90");
  EXPECT_EQ(FormatDouble(std::sqrt(0.5)), "0.70710678118654757");
  EXPECT_EQ(FormatDouble(std::nan("")), "nan");
  EXPECT_EQ(FormatDouble(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(CsvWriter, WritesHeaderAndRows) {
  std::ostringstream out;
  CsvWriter w(&out);
  w.WriteHeader({"t", "roll", "pitch", "yaw"});
  w.WriteRow("17", true, {1, 0.5, -2});
  w.WriteRow("", false, {3, 4});
  w.Flush();
  EXPECT_TRUE(w.ok());
  EXPECT_EQ(out.str(), "t,roll,pitch,yaw\n17,1,0.5,-2\n3,4\n");
}

}  // namespace
}  // namespace orient::cli

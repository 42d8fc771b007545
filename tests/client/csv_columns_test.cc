// csv_columns.h alone: columns by header name (exact, or without '#' and "[unit]") or index,
// groups of columns with their own time columns, rows that hold only some groups, and the
// errors naming the flag, the file and the line.
#include "orient/cli/csv_columns.h"

#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/matchers.h"

namespace orient::cli {
namespace {

using ::orient::testing::IsOk;
using ::orient::testing::StatusIs;
using ::testing::ElementsAre;

ColumnGroup Group(std::string what, std::vector<std::string> columns, std::string time = "0",
                  TimeUnit unit = TimeUnit::kNanoseconds) {
  ColumnGroup g;
  g.what = what;
  g.columns_flag = what + "_columns";
  g.columns = std::move(columns);
  g.time_flag = what + "_time";
  g.time = std::move(time);
  g.time_unit = unit;
  return g;
}

absl::StatusOr<std::vector<GroupSamples>> Read(const std::string& text,
                                               std::vector<ColumnGroup> groups) {
  std::istringstream in(text);
  absl::StatusOr<ColumnReader> reader = ColumnReader::Open(&in, "log.csv", std::move(groups));
  if (!reader.ok()) return reader.status();
  return reader->ReadAll();
}

TEST(CsvColumns, NamesMatchExactlyOrWithoutHashAndUnit) {
  const std::string euroc =
      "#timestamp [ns], q_RS_w [], q_RS_x [], extra\n"
      "1403715524922140000, 0.5, 0.25, 7\n"
      "1403715524947140000, 0.75, 1e-3, 8\n";
  absl::StatusOr<std::vector<GroupSamples>> s =
      Read(euroc, {Group("q", {"q_RS_x", "q_RS_w []"}, "timestamp")});
  ASSERT_THAT(s.status(), IsOk());
  EXPECT_THAT((*s)[0].values, ElementsAre(0.25, 0.5, 1e-3, 0.75));
  EXPECT_THAT((*s)[0].times_ns, ElementsAre(1403715524922140000, 1403715524947140000));
  EXPECT_THAT((*s)[0].names, ElementsAre("q_RS_x []", "q_RS_w []"));
  EXPECT_EQ((*s)[0].time_name, "#timestamp [ns]");
}

TEST(CsvColumns, IndicesWithoutAHeaderAndDecimalTimesInAUnit) {
  absl::StatusOr<std::vector<GroupSamples>> s =
      Read("1.5,10,20\n\n2.25,11,21\n", {Group("a", {"2", "1"}, "0", TimeUnit::kSeconds)});
  ASSERT_THAT(s.status(), IsOk());
  EXPECT_THAT((*s)[0].values, ElementsAre(20, 10, 21, 11));
  EXPECT_THAT((*s)[0].times_ns, ElementsAre(1'500'000'000, 2'250'000'000));
  EXPECT_THAT((*s)[0].names, ElementsAre("column 2", "column 1"));
}

TEST(CsvColumns, ARowWithAGroupAllEmptyHoldsNoSampleOfIt) {
  const std::string joined =
      "t,q,a\n"
      "1,0.1,\n"
      "2,,9.8\n"
      "3,0.3,9.7\n";
  absl::StatusOr<std::vector<GroupSamples>> s =
      Read(joined, {Group("q", {"q"}), Group("a", {"a"})});
  ASSERT_THAT(s.status(), IsOk());
  EXPECT_THAT((*s)[0].times_ns, ElementsAre(1, 3));
  EXPECT_THAT((*s)[0].values, ElementsAre(0.1, 0.3));
  EXPECT_THAT((*s)[1].times_ns, ElementsAre(2, 3));
  EXPECT_THAT((*s)[1].values, ElementsAre(9.8, 9.7));
}

TEST(CsvColumns, ColumnErrorsNameTheFlagAndTheFile) {
  EXPECT_THAT(Read("t,x\n1,2\n", {Group("q", {"y"})}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "--q_columns: log.csv has no column 'y' (its columns: t, x)"));
  EXPECT_THAT(Read("1,2\n", {Group("q", {"x"})}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "log.csv has no header line"));
  EXPECT_THAT(Read("t,x\n1,2\n", {Group("q", {"2"})}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "--q_columns: column 2 is past"));
  EXPECT_THAT(Read("t,x [m],x [s]\n1,2,3\n", {Group("q", {"x"})}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "'x' matches 2 columns"));
  EXPECT_THAT(Read("t,x\n1,2\n", {Group("q", {"x"}, "time")}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "--q_time: log.csv has no column"));
  ColumnGroup two_flags = Group("imu", {"x", "y"});
  two_flags.column_flags = {"accel_columns", "gyro_columns"};
  EXPECT_THAT(Read("t,x\n1,2\n", {two_flags}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "--gyro_columns: log.csv has no"));
}

TEST(CsvColumns, BadRowsNameTheLineAndTheColumn) {
  const std::vector<ColumnGroup> g = {Group("q", {"x", "y"})};
  EXPECT_THAT(Read("t,x,y\n1,2,3\n2,a,3\n", g).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "log.csv:3: x 'a' is not a number"));
  EXPECT_THAT(Read("t,x,y\n1,2,3\n2,,3\n", g).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "log.csv:3: x is empty, though the row has other q values"));
  EXPECT_THAT(Read("t,x,y\n1,2\n", g).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "log.csv:2: 2 fields, but column 2"));
  EXPECT_THAT(Read("t,x,y\n5,2,3\n4,2,3\n", g).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "log.csv:3: q time t=4 is before the previous q sample's"));
  EXPECT_THAT(Read("t,x,y\n1.5,2,3\n", g).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "log.csv:2: q time t: "));
  EXPECT_THAT(Read("t,x,y\n,2,3\n", g).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "log.csv:2: q time t is empty"));
}

TEST(CsvColumns, ColumnListsAreSplitAndChecked) {
  EXPECT_THAT(*ParseColumnList("f", " a, b ,3"), ElementsAre("a", "b", "3"));
  EXPECT_THAT(ParseColumnList("f", "").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "--f is empty"));
  EXPECT_THAT(ParseColumnList("f", "a,,b").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "has an empty column name"));
}

}  // namespace
}  // namespace orient::cli

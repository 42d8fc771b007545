// Tests for the record grammar of orient/core/spec.h (docs/conventions.md §8):
// ITEM[+ITEM]...[@FRAME] with an optional orientation first, then vec / angvel / cov / cov6
// items, each optionally named. Parsed and printed back canonically, value names and item
// offsets, every error with the word it quotes, and the structured form (BuildSpec).
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/spec.h"
#include "orient/core/spec_catalog.h"
#include "tests/testing/matchers.h"
#include "tests/testing/random.h"

namespace orient {
namespace {

using ::orient::testing::InvalidArgumentQuoting;
using ::orient::testing::IsOk;
using ::orient::testing::QuotesWord;
using ::orient::testing::SeededRandom;
using ::orient::testing::StatusIs;
using ::orient::testing::StatusMatches;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// The test's own reading of one item's text, for the canonical form and the value names.
struct TestItem {
  std::string name;  // "" unnamed
  std::string kind;  // vec angvel cov cov6
  std::string axes;  // body world
  bool deg = false;

  std::string Text() const {
    return absl::StrCat(name.empty() ? "" : name + "=", kind, ":", axes, deg ? ":deg" : "");
  }
  int Width() const { return kind == "cov" ? 9 : kind == "cov6" ? 36 : 3; }
  std::vector<std::string> Components() const {
    const char* axes6[] = {"x", "y", "z", "rx", "ry", "rz"};
    std::vector<std::string> c;
    if (kind == "vec" || kind == "angvel") return {"x", "y", "z"};
    const int n = kind == "cov" ? 3 : 6;
    for (int r = 0; r < n; ++r) {
      for (int k = 0; k < n; ++k) c.push_back(absl::StrCat(axes6[r], n == 6 ? "_" : "", axes6[k]));
    }
    return c;
  }
};

// The labels by the contract: a name, or kind + count ("vec1", "cov6_1").
std::vector<std::string> TestLabels(const std::vector<TestItem>& items) {
  std::vector<std::string> labels;
  int vec = 0, angvel = 0, cov = 0, cov6 = 0;
  for (const TestItem& it : items) {
    std::string label;
    if (it.kind == "vec") label = absl::StrCat("vec", ++vec);
    if (it.kind == "angvel") label = absl::StrCat("angvel", ++angvel);
    if (it.kind == "cov") label = absl::StrCat("cov", ++cov);
    if (it.kind == "cov6") label = absl::StrCat("cov6_", ++cov6);
    labels.push_back(it.name.empty() ? label : it.name);
  }
  return labels;
}

// A random valid item list: each cov right after a vec or angvel of its axes.
std::vector<TestItem> RandomItems(SeededRandom& rng, int count) {
  std::vector<TestItem> items;
  int named = 0;
  while (static_cast<int>(items.size()) < count) {
    TestItem it;
    const int pick = rng.UniformInt(0, 3);
    it.axes = rng.Coin() ? "body" : "world";
    const bool can_cov =
        !items.empty() && (items.back().kind == "vec" || items.back().kind == "angvel");
    if (pick == 2 && can_cov) {
      it.kind = "cov";
      it.axes = items.back().axes;
    } else if (pick == 3) {
      it.kind = "cov6";
    } else {
      it.kind = rng.Coin() ? "vec" : "angvel";
      it.deg = it.kind == "angvel" && rng.Coin();
    }
    if (rng.UniformInt(0, 2) == 0) it.name = absl::StrCat("n", named++, rng.Coin() ? "_a" : "B7");
    items.push_back(it);
  }
  return items;
}

const char* const kOrientations[] = {"",
                                     "quat",
                                     "q=quat:xyzw",
                                     "ypr:deg",
                                     "att=euler:zxz:deg:passive",
                                     "matrix:colmajor:orthonormalize",
                                     "rotvec:passive",
                                     "mrp",
                                     "axisangle:deg"};
const char* const kFrames[] = {"", "@ned", "@ros", "@unity", "@NED/FLU", "@EUN/RUF"};

// ------------------------------------ Parsing ---------------------------------------------

TEST(ParseRecord, ReadsTheExampleOfTheContract) {
  absl::StatusOr<Spec> s = ParseSpec("quat+gyro=angvel:body+accel=vec:body@ned");
  ASSERT_THAT(s, IsOk());
  EXPECT_TRUE(s->has_orientation);
  EXPECT_EQ(s->representation, Representation::kQuaternion);
  ASSERT_EQ(s->items.size(), 2u);
  EXPECT_EQ(s->items[0],
            (ItemSpec{ItemKind::kAngularVelocity, ItemAxes::kBody, AngleUnit::kRadians, "gyro"}));
  EXPECT_EQ(s->items[1],
            (ItemSpec{ItemKind::kVector, ItemAxes::kBody, AngleUnit::kRadians, "accel"}));
  ASSERT_TRUE(s->frame.has_value());
  EXPECT_EQ(s->frame->preset(), "ned");
  EXPECT_EQ(ValueCount(*s), 10);
  EXPECT_EQ(OrientationValueCount(*s), 4);
  EXPECT_THAT(ValueNames(*s), ElementsAre("w", "x", "y", "z", "gyro.x", "gyro.y", "gyro.z",
                                          "accel.x", "accel.y", "accel.z"));
}

TEST(ParseRecord, RoundTripsRandomRecordsCanonically) {
  SeededRandom rng(81);
  int checked = 0;
  for (const char* orientation : kOrientations) {
    for (const char* frame : kFrames) {
      for (int trial = 0; trial < 40; ++trial) {
        const std::vector<TestItem> items =
            RandomItems(rng, rng.UniformInt(*orientation ? 0 : 1, kMaxRecordItems));
        std::vector<std::string> parts;
        if (*orientation) parts.push_back(orientation);
        for (const TestItem& it : items) parts.push_back(it.Text());
        const std::string text = absl::StrCat(absl::StrJoin(parts, "+"), frame);
        SCOPED_TRACE(text);
        absl::StatusOr<Spec> s = ParseSpec(text);
        ASSERT_THAT(s, IsOk());
        ASSERT_THAT(ValidateSpec(*s), IsOk());
        EXPECT_EQ(s->has_orientation, *orientation != '\0');
        ASSERT_EQ(s->items.size(), items.size());
        // Every piece is written canonically here (no default rad), so it prints back as is.
        const std::string printed = FormatSpec(*s);
        EXPECT_EQ(printed, text);
        absl::StatusOr<Spec> again = ParseSpec(printed);
        ASSERT_THAT(again, IsOk());
        EXPECT_EQ(again->items, s->items);
        EXPECT_EQ(again->has_orientation, s->has_orientation);
        EXPECT_EQ(again->orientation_name, s->orientation_name);
        EXPECT_EQ(again->representation, s->representation);
        EXPECT_EQ(again->passive, s->passive);
        EXPECT_EQ(FormatSpec(*again), printed);
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 9 * 6 * 40);
}

TEST(ParseRecord, PrintsItemsCanonically) {
  const std::pair<const char*, const char*> cases[] = {
      {"quat+angvel:body:rad", "quat+angvel:body"},
      {"quat:wxyz+g=angvel:deg:world@ned", "quat+g=angvel:world:deg@ned"},
      {"vec:world+cov:world", "vec:world+cov:world"},
      {"o=ypr:passive:deg+a=vec:body+cov6:world@NED/FRD",
       "o=ypr:deg:passive+a=vec:body+cov6:world@NED/FRD"},
      {"angvel:rad:body+cov:body", "angvel:body+cov:body"},
  };
  for (const auto& [text, canonical] : cases) {
    SCOPED_TRACE(text);
    absl::StatusOr<Spec> s = ParseSpec(text);
    ASSERT_THAT(s, IsOk());
    EXPECT_EQ(FormatSpec(*s), canonical);
  }
}

TEST(ParseRecord, KeepsTodaysSingleItemSpecsUnchanged) {
  for (const char* text : {"quat", "euler:ZYX:deg@ned", "matrix:colmajor@ros", "mrp:passive"}) {
    SCOPED_TRACE(text);
    absl::StatusOr<Spec> s = ParseSpec(text);
    ASSERT_THAT(s, IsOk());
    EXPECT_TRUE(s->has_orientation);
    EXPECT_TRUE(s->items.empty());
    EXPECT_TRUE(s->orientation_name.empty());
    EXPECT_EQ(FormatSpec(*s), text);
    EXPECT_EQ(RecordItems(*s).size(), 1u);
    EXPECT_EQ(RecordItems(*s)[0].label, "orientation");
  }
  // An orientation alone keeps its old messages: no "item 1" prefix.
  EXPECT_THAT(ParseSpec("quat:deg"),
              StatusMatches(absl::StatusCode::kInvalidArgument,
                            AllOf(QuotesWord("deg"), ::testing::Not(HasSubstr("item 1")))));
}

TEST(RecordItems, GiveLabelsOffsetsAndWidths) {
  absl::StatusOr<Spec> s = ParseSpec(
      "att=ypr:deg+vec:body+cov:body+g=angvel:world:deg+cov:world+vec:world+cov6:body+"
      "cov6:world@ned");
  ASSERT_THAT(s, IsOk());
  const std::vector<RecordItem> items = RecordItems(*s);
  ASSERT_EQ(items.size(), 8u);
  const struct {
    const char* label;
    std::optional<ItemKind> kind;
    int offset, width;
  } want[] = {{"att", std::nullopt, 0, 3},
              {"vec1", ItemKind::kVector, 3, 3},
              {"cov1", ItemKind::kCovariance, 6, 9},
              {"g", ItemKind::kAngularVelocity, 15, 3},
              {"cov2", ItemKind::kCovariance, 18, 9},
              {"vec2", ItemKind::kVector, 27, 3},
              {"cov6_1", ItemKind::kCovariance6, 30, 36},
              {"cov6_2", ItemKind::kCovariance6, 66, 36}};
  for (size_t i = 0; i < items.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(items[i].label, want[i].label);
    EXPECT_EQ(items[i].kind, want[i].kind);
    EXPECT_EQ(items[i].offset, want[i].offset);
    EXPECT_EQ(items[i].width, want[i].width);
  }
  EXPECT_EQ(ValueCount(*s), 102);
  EXPECT_EQ(OrientationValueCount(*s), 3);
}

TEST(ValueNames, NameEachComponentOfEachItem) {
  absl::StatusOr<Spec> s = ParseSpec("vec:body+cov:body+cov6:world");
  ASSERT_THAT(s, IsOk());
  EXPECT_FALSE(s->has_orientation);
  EXPECT_EQ(OrientationValueCount(*s), 0);
  const std::vector<std::string> names = ValueNames(*s);
  ASSERT_EQ(names.size(), 48u);
  EXPECT_THAT(std::vector<std::string>(names.begin(), names.begin() + 12),
              ElementsAre("vec1.x", "vec1.y", "vec1.z", "cov1.xx", "cov1.xy", "cov1.xz", "cov1.yx",
                          "cov1.yy", "cov1.yz", "cov1.zx", "cov1.zy", "cov1.zz"));
  EXPECT_EQ(names[12], "cov6_1.x_x");
  EXPECT_EQ(names[13], "cov6_1.x_y");
  EXPECT_EQ(names[12 + 6 * 3 + 4], "cov6_1.rx_ry");
  EXPECT_EQ(names.back(), "cov6_1.rz_rz");
  // No orientation: RecordItems starts with the first item at offset 0.
  EXPECT_EQ(RecordItems(*s)[0].label, "vec1");
  EXPECT_EQ(RecordItems(*s)[0].offset, 0);
}

TEST(ValueNames, MatchTheTestsOwnNamesForRandomRecords) {
  SeededRandom rng(82);
  for (int trial = 0; trial < 300; ++trial) {
    const std::vector<TestItem> items = RandomItems(rng, rng.UniformInt(1, kMaxRecordItems));
    std::vector<std::string> parts = {"quat:xyzw"};
    for (const TestItem& it : items) parts.push_back(it.Text());
    const std::string text = absl::StrJoin(parts, "+");
    SCOPED_TRACE(text);
    absl::StatusOr<Spec> s = ParseSpec(text);
    ASSERT_THAT(s, IsOk());
    std::vector<std::string> want = {"x", "y", "z", "w"};
    const std::vector<std::string> labels = TestLabels(items);
    std::vector<int> offsets;
    for (size_t i = 0; i < items.size(); ++i) {
      offsets.push_back(static_cast<int>(want.size()));
      for (const std::string& c : items[i].Components()) want.push_back(labels[i] + "." + c);
    }
    ASSERT_EQ(ValueNames(*s), want);
    ASSERT_EQ(ValueCount(*s), static_cast<int>(want.size()));
    const std::vector<RecordItem> got = RecordItems(*s);
    ASSERT_EQ(got.size(), items.size() + 1);
    EXPECT_EQ(got[0].label, "orientation");
    for (size_t i = 0; i < items.size(); ++i) {
      EXPECT_EQ(got[i + 1].label, labels[i]);
      EXPECT_EQ(got[i + 1].offset, offsets[i]);
      EXPECT_EQ(got[i + 1].width, items[i].Width());
    }
  }
}

// ------------------------------------ Errors ----------------------------------------------

struct ErrorCase {
  const char* text;
  const char* quoted;  // the word the message must quote
  const char* says;    // and a phrase it must hold
};

void ExpectErrors(absl::Span<const ErrorCase> cases) {
  for (const ErrorCase& c : cases) {
    SCOPED_TRACE(c.text);
    EXPECT_THAT(ParseSpec(c.text), StatusMatches(absl::StatusCode::kInvalidArgument,
                                                 AllOf(QuotesWord(c.quoted), HasSubstr(c.says))));
  }
}

TEST(ParseRecord, RejectsItemWordsNamingThem) {
  const ErrorCase cases[] = {
      {"quat+vec", "vec", "vec needs its axes: vec:body or vec:world"},
      {"quat+angvel:deg", "angvel:deg", "angvel needs its axes"},
      {"cov6", "cov6", "cov6 needs its axes"},
      {"quat+vec:bdy", "bdy", "unknown option"},
      {"quat+vec:body:up", "up", "vec takes body, world)"},
      {"quat+angvel:body:passive", "passive", "angvel takes body, world, rad, deg"},
      {"quat+vec:body:body", "body", "is given twice"},
      {"quat+vec:body:world", "body", "conflict: give one axes word"},
      {"quat+angvel:body:deg:rad", "rad", "conflict: give one unit"},
      {"quat+angvel:body:deg:deg", "deg", "is given twice"},
      {"quat+vec:body:deg", "deg", "unknown option"},
      {"quat+vec:body+cov:body:deg", "deg", "cov takes body, world)"},
      {"quat+cov6:world:rad", "rad", "cov6 takes body, world)"},
      {"quat+vec:body:", "vec:body:", "empty option"},
      {"quat+vecs:body", "vecs", "unknown item"},
      {"bogus+vec:body", "bogus", "unknown representation"},
  };
  ExpectErrors(cases);
}

TEST(ParseRecord, RejectsACovarianceNotAfterItsVector) {
  const ErrorCase cases[] = {
      {"quat+cov:body", "quat+cov:body", "here it follows the orientation"},
      {"cov:world", "cov:world", "here it follows nothing"},
      {"vec:body+cov:world", "vec:body+cov:world", "here it follows vec1 (vec:body)"},
      {"quat+g=angvel:world+c=cov:body", "quat+g=angvel:world+c=cov:body",
       "c (cov:body) is the covariance of the item just before it"},
      {"quat+vec:body+cov:body+cov:body", "quat+vec:body+cov:body+cov:body",
       "here it follows cov1 (cov:body)"},
      {"quat+vec:body+cov6:body+cov:body", "quat+vec:body+cov6:body+cov:body",
       "follows cov6_1 (cov6:body)"},
  };
  ExpectErrors(cases);
  // A cov6 needs nothing before it.
  EXPECT_THAT(ParseSpec("cov6:body"), IsOk());
  EXPECT_THAT(ParseSpec("quat+cov6:world"), IsOk());
}

TEST(ParseRecord, RejectsAMisplacedOrRepeatedOrientation) {
  const ErrorCase cases[] = {
      {"vec:body+quat", "quat", "a record holds at most one orientation, first"},
      {"quat+quat", "quat", "after the first item"},
      {"quat+vec:body+ypr:deg", "ypr", "after the first item"},
  };
  ExpectErrors(cases);
}

TEST(ParseRecord, RejectsEmptyItemsAndBadNames) {
  const ErrorCase cases[] = {
      {"quat++vec:body", "", "empty item (two '+' in a row"},
      {"quat+vec:body+", "", "empty item"},
      {"+vec:body", "", "empty item"},
      {"quat+=vec:body", "=vec:body", "empty item name before '='"},
      {"quat+a-b=vec:body", "a-b", "may hold only letters, digits and _"},
      {"quat+a.b=vec:body", "a.b", "may hold only letters, digits and _"},
      {"q w=quat+vec:body", "q w", "may hold only letters, digits and _"},
      {"quat+gyr\xc3\xb6=angvel:body", "gyr\xc3\xb6", "may hold only letters"},
  };
  ExpectErrors(cases);
}

TEST(ParseRecord, RejectsDuplicateLabels) {
  const ErrorCase cases[] = {
      {"quat+a=vec:body+a=angvel:body", "a", "two items are called"},
      // A name equal to an unnamed item's label.
      {"quat+vec1=angvel:body+vec:body", "vec1", "two items are called"},
      {"quat+vec:body+vec1=angvel:world", "vec1", "two items are called"},
      {"quat+orientation=vec:body", "orientation", "two items are called"},
      {"o=quat+o=vec:world", "o", "two items are called"},
      {"quat+cov6_1=vec:body+cov6:body", "cov6_1", "two items are called"},
  };
  ExpectErrors(cases);
  // The same label is fine where the kind or count differs.
  EXPECT_THAT(ParseSpec("quat+vec2=angvel:body+vec:body"), IsOk());
  EXPECT_THAT(ParseSpec("orientation=quat+vec:body"), IsOk());
}

TEST(ParseRecord, RejectsMoreThanTheMostItems) {
  std::vector<std::string> parts = {"quat"};
  for (int i = 0; i < kMaxRecordItems; ++i) parts.push_back("vec:body");
  EXPECT_THAT(ParseSpec(absl::StrJoin(parts, "+")), IsOk());
  parts.erase(parts.begin());
  EXPECT_THAT(ParseSpec(absl::StrJoin(parts, "+")), IsOk());
  parts.push_back("vec:world");
  EXPECT_THAT(
      ParseSpec(absl::StrJoin(parts, "+")),
      StatusIs(absl::StatusCode::kInvalidArgument,
               absl::StrCat(kMaxRecordItems + 1, " items are more than ", kMaxRecordItems)));
}

TEST(ParseRecord, FrameComesOnceAtTheEnd) {
  EXPECT_THAT(ParseSpec("quat@ned+vec:body"), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(ParseSpec("quat+vec:body@ned@ros"),
              StatusIs(absl::StatusCode::kInvalidArgument, "more than one '@'"));
  EXPECT_THAT(ParseSpec("quat+vec:body@"), StatusIs(absl::StatusCode::kInvalidArgument, "empty"));
}

// ------------------------------------ BuildSpec -------------------------------------------

ItemFields Item(ItemKind kind, ItemAxes axes, std::string name = "") {
  ItemFields f;
  f.kind = kind;
  f.axes = axes;
  f.name = std::move(name);
  return f;
}

TEST(BuildRecord, BuildsWhatTheTextDoes) {
  SpecFields f;
  f.representation = Representation::kQuaternion;
  f.name = "att";
  f.items.push_back(Item(ItemKind::kAngularVelocity, ItemAxes::kBody, "gyro"));
  f.items.back().unit = AngleUnit::kDegrees;
  f.items.push_back(Item(ItemKind::kCovariance, ItemAxes::kBody));
  f.items.push_back(Item(ItemKind::kCovariance6, ItemAxes::kWorld));
  f.preset = "ned";
  absl::StatusOr<Spec> built = BuildSpec(f);
  ASSERT_THAT(built, IsOk());
  absl::StatusOr<Spec> parsed = ParseSpec("att=quat+gyro=angvel:body:deg+cov:body+cov6:world@ned");
  ASSERT_THAT(parsed, IsOk());
  EXPECT_EQ(built->items, parsed->items);
  EXPECT_EQ(built->orientation_name, "att");
  EXPECT_EQ(FormatSpec(*built), FormatSpec(*parsed));
}

TEST(BuildRecord, WithoutARepresentationItemsMakeARecordWithoutOrientation) {
  SpecFields f;
  f.items.push_back(Item(ItemKind::kVector, ItemAxes::kWorld));
  f.preset = "ros";
  absl::StatusOr<Spec> s = BuildSpec(f);
  ASSERT_THAT(s, IsOk());
  EXPECT_FALSE(s->has_orientation);
  EXPECT_EQ(FormatSpec(*s), "vec:world@ros");
  EXPECT_THAT(ValidateSpec(*s), IsOk());
  // Nothing at all is still refused.
  EXPECT_THAT(BuildSpec(SpecFields()),
              StatusMatches(absl::StatusCode::kInvalidArgument, StartsWith("representation:")));
}

TEST(BuildRecord, RefusesOrientationFieldsWithoutARepresentation) {
  auto base = [] {
    SpecFields f;
    f.items.push_back(Item(ItemKind::kVector, ItemAxes::kBody));
    return f;
  };
  std::vector<std::pair<SpecFields, const char*>> cases;
  cases.push_back({base(), "unit"});
  cases.back().first.unit = AngleUnit::kRadians;
  cases.push_back({base(), "passive"});
  cases.back().first.passive = true;
  cases.push_back({base(), "quaternion_order"});
  cases.back().first.quaternion_order = QuaternionOrder::kWxyz;
  cases.push_back({base(), "name"});
  cases.back().first.name = "att";
  cases.push_back({base(), "euler_kind"});
  cases.back().first.euler_kind = EulerKind::kIntrinsic;
  for (const auto& [fields, field] : cases) {
    SCOPED_TRACE(field);
    EXPECT_THAT(BuildSpec(fields),
                StatusMatches(absl::StatusCode::kInvalidArgument,
                              AllOf(StartsWith(absl::StrCat(field, ": set, but representation")),
                                    HasSubstr("no orientation"))));
  }
}

// Item errors start with the item's field path, "items[i].FIELD: …", so the server can prefix
// "from.items[0].axes: …" (spec.h: errors start with the field's name as SpecFields spells it).
TEST(BuildRecord, ItemErrorsStartWithTheItemsFieldPath) {
  SpecFields f;
  f.representation = Representation::kQuaternion;
  f.items.push_back(Item(ItemKind::kVector, ItemAxes::kBody));
  f.items.push_back(ItemFields());      // kind unset
  f.items[1].kind = ItemKind::kVector;  // axes unset
  EXPECT_THAT(BuildSpec(f), StatusMatches(absl::StatusCode::kInvalidArgument,
                                          AllOf(StartsWith("items[1].axes: not set"),
                                                HasSubstr("vec needs its axes"))));
  f.items[1] = ItemFields();
  EXPECT_THAT(BuildSpec(f), StatusMatches(absl::StatusCode::kInvalidArgument,
                                          StartsWith("items[1].kind: not set")));
  f.items[1] = Item(ItemKind::kVector, ItemAxes::kBody);
  f.items[1].unit = AngleUnit::kDegrees;
  EXPECT_THAT(BuildSpec(f), StatusMatches(absl::StatusCode::kInvalidArgument,
                                          AllOf(StartsWith("items[1].unit:"), QuotesWord("deg"))));
  f.items[1] = Item(static_cast<ItemKind>(42), ItemAxes::kBody);
  EXPECT_THAT(BuildSpec(f), StatusMatches(absl::StatusCode::kInvalidArgument,
                                          StartsWith("items[1].kind: 42 is not a known value")));
  f.items[1] = Item(ItemKind::kVector, static_cast<ItemAxes>(7));
  EXPECT_THAT(BuildSpec(f), StatusMatches(absl::StatusCode::kInvalidArgument,
                                          StartsWith("items[1].axes: 7 is not a known value")));
}

TEST(BuildRecord, RecordRulesStartWithItems) {
  SpecFields f;
  f.representation = Representation::kQuaternion;
  f.items.push_back(Item(ItemKind::kCovariance, ItemAxes::kBody));
  EXPECT_THAT(BuildSpec(f),
              StatusMatches(absl::StatusCode::kInvalidArgument,
                            AllOf(StartsWith("items: "), HasSubstr("follows the orientation"))));
  f.items = {Item(ItemKind::kVector, ItemAxes::kBody, "a"),
             Item(ItemKind::kVector, ItemAxes::kBody, "a")};
  EXPECT_THAT(BuildSpec(f), StatusMatches(absl::StatusCode::kInvalidArgument,
                                          AllOf(StartsWith("items: "), QuotesWord("a"))));
  f.items = {Item(ItemKind::kVector, ItemAxes::kBody, "a b")};
  EXPECT_THAT(BuildSpec(f), InvalidArgumentQuoting("a b"));
  f.items.assign(kMaxRecordItems + 1, Item(ItemKind::kVector, ItemAxes::kBody));
  EXPECT_THAT(BuildSpec(f), StatusIs(absl::StatusCode::kInvalidArgument, "are more than"));
}

TEST(BuildRecord, KeepsTodaysSingleItemSpecsUnchanged) {
  SpecFields f;
  f.representation = Representation::kYpr;
  f.unit = AngleUnit::kDegrees;
  f.preset = "ned";
  absl::StatusOr<Spec> s = BuildSpec(f);
  ASSERT_THAT(s, IsOk());
  EXPECT_TRUE(s->has_orientation);
  EXPECT_TRUE(s->items.empty());
  EXPECT_EQ(FormatSpec(*s), "ypr:deg@ned");
}

// ------------------------------------ ValidateSpec ----------------------------------------

TEST(ValidateRecord, ChecksAHandBuiltRecordByTheSameRules) {
  Spec s;
  s.items = {ItemSpec{ItemKind::kVector, ItemAxes::kBody, AngleUnit::kRadians, ""},
             ItemSpec{ItemKind::kCovariance, ItemAxes::kBody, AngleUnit::kRadians, ""}};
  EXPECT_THAT(ValidateSpec(s), IsOk());
  s.items[1].axes = ItemAxes::kWorld;
  EXPECT_THAT(ValidateSpec(s), StatusIs(absl::StatusCode::kInvalidArgument, "follows vec1"));
  s.items[1].axes = ItemAxes::kBody;
  s.items[0].unit = AngleUnit::kDegrees;  // deg on a vec
  EXPECT_THAT(ValidateSpec(s), StatusIs(absl::StatusCode::kInvalidArgument, "does not apply"));
  s.items[0].unit = AngleUnit::kRadians;
  s.items[0].name = "bad name";
  EXPECT_THAT(ValidateSpec(s), InvalidArgumentQuoting("bad name"));
  s.items[0].name = "";
  s.items[0].kind = static_cast<ItemKind>(9);
  EXPECT_THAT(ValidateSpec(s), StatusIs(absl::StatusCode::kInvalidArgument, "unknown item kind"));

  // Without an orientation: the orientation fields stay at their defaults, and some item.
  Spec none;
  none.has_orientation = false;
  EXPECT_THAT(ValidateSpec(none), StatusIs(absl::StatusCode::kInvalidArgument, "at least one"));
  none.items = {ItemSpec{ItemKind::kVector, ItemAxes::kWorld, AngleUnit::kRadians, ""}};
  EXPECT_THAT(ValidateSpec(none), IsOk());
  none.passive = true;
  EXPECT_THAT(ValidateSpec(none), StatusIs(absl::StatusCode::kInvalidArgument, "defaults"));
  none.passive = false;
  none.orientation_name = "att";
  EXPECT_THAT(ValidateSpec(none), StatusIs(absl::StatusCode::kInvalidArgument, "defaults"));

  Spec many;
  many.items.assign(kMaxRecordItems + 1,
                    ItemSpec{ItemKind::kVector, ItemAxes::kBody, AngleUnit::kRadians, ""});
  EXPECT_THAT(ValidateSpec(many), StatusIs(absl::StatusCode::kInvalidArgument, "more than"));
}

// ------------------------------------ Catalogue -------------------------------------------

TEST(ItemKindCatalog, HasTheContractsRows) {
  ASSERT_EQ(ItemKindCatalog().size(), 4u);
  const struct {
    ItemKind kind;
    const char* name;
    int count;
    bool axial, unit, follows;
  } want[] = {{ItemKind::kVector, "vec", 3, false, false, false},
              {ItemKind::kAngularVelocity, "angvel", 3, true, true, false},
              {ItemKind::kCovariance, "cov", 9, false, false, true},
              {ItemKind::kCovariance6, "cov6", 36, true, false, false}};
  for (const auto& w : want) {
    SCOPED_TRACE(w.name);
    const ItemKindInfo& info = InfoOf(w.kind);
    EXPECT_STREQ(info.name, w.name);
    EXPECT_EQ(info.value_count, w.count);
    EXPECT_EQ(info.axial, w.axial);
    EXPECT_EQ(info.takes_unit, w.unit);
    EXPECT_EQ(info.follows_vector, w.follows);
    EXPECT_EQ(ItemKindFromName(w.name), w.kind);
    EXPECT_EQ(ItemKindName(w.kind), w.name);
    EXPECT_EQ(static_cast<int>(ItemComponentNames(w.kind).size()), w.count);
  }
  EXPECT_EQ(ItemAxesFromWord("body"), ItemAxes::kBody);
  EXPECT_EQ(ItemAxesFromWord("world"), ItemAxes::kWorld);
  EXPECT_EQ(ItemAxesFromWord("Body"), std::nullopt);
  EXPECT_EQ(ItemKindFromName("quat"), std::nullopt);
}

}  // namespace
}  // namespace orient

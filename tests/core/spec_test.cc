// Tests for orient/core/spec.h: the text spec REPR[:OPTION]...[@FRAME] of docs/conventions.md §2
// parsed and printed back for every representation, option order and frame form, and every error
// (unknown, repeated, conflicting and misplaced words) with the offending word quoted.
#include "orient/core/spec.h"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "orient/core/spec_catalog.h"
#include "tests/testing/matchers.h"
#include "tests/testing/oracle.h"

namespace orient {
namespace {

using ::orient::testing::AllTestSequences;
using ::orient::testing::InvalidArgumentQuoting;
using ::orient::testing::IsOk;
using ::orient::testing::ParseTestSpec;
using ::orient::testing::QuotesWord;
using ::orient::testing::StatusIs;
using ::orient::testing::StatusMatches;
using ::orient::testing::TestRep;
using ::orient::testing::TestSequence;
using ::orient::testing::TestSpec;
using ::testing::AnyOf;
using ::testing::ElementsAre;
using ::testing::ElementsAreArray;

Representation ToRepresentation(TestRep r) {
  switch (r) {
    case TestRep::kQuat:
      return Representation::kQuaternion;
    case TestRep::kEuler:
      return Representation::kEuler;
    case TestRep::kYpr:
      return Representation::kYpr;
    case TestRep::kRpy:
      return Representation::kRpy;
    case TestRep::kMatrix:
      return Representation::kMatrix;
    case TestRep::kAxisAngle:
      return Representation::kAxisAngle;
    case TestRep::kRotvec:
      return Representation::kRotationVector;
    case TestRep::kMrp:
      return Representation::kMrp;
  }
  return Representation::kQuaternion;
}

// Succeeds when the parsed spec means what the test's own reading of the text says.
::testing::AssertionResult Means(const Spec& s, const TestSpec& t) {
  auto fail = [&](const char* field) {
    return ::testing::AssertionFailure() << "field " << field << " wrong for " << t.Text()
                                         << " (printed back as " << FormatSpec(s) << ")";
  };
  if (s.representation != ToRepresentation(t.rep)) return fail("representation");
  if (t.rep == TestRep::kEuler) {
    if (!s.sequence.has_value()) return fail("sequence (missing)");
    if (s.sequence->ToString() != t.sequence) return fail("sequence");
  } else if (s.sequence.has_value()) {
    return fail("sequence (present)");
  }
  if (s.unit != (t.deg ? AngleUnit::kDegrees : AngleUnit::kRadians)) return fail("unit");
  if (s.quaternion_order != (t.xyzw ? QuaternionOrder::kXyzw : QuaternionOrder::kWxyz))
    return fail("quaternion_order");
  if (s.matrix_order != (t.colmajor ? MatrixOrder::kColMajor : MatrixOrder::kRowMajor))
    return fail("matrix_order");
  if (s.orthonormalize != t.orthonormalize) return fail("orthonormalize");
  if (s.passive != t.passive) return fail("passive");
  if (s.frame.has_value() != !t.frame.empty()) return fail("frame (presence)");
  if (s.frame.has_value() && s.frame->ToString() != t.frame) return fail("frame");
  return ::testing::AssertionSuccess();
}

// The option words a representation allows, as choices: each inner list is one group of
// alternatives ("" = the word left out).
std::vector<std::vector<std::string>> OptionGroups(TestRep r) {
  const std::vector<std::string> unit = {"", "rad", "deg"};
  const std::vector<std::string> passive = {"", "passive"};
  switch (r) {
    case TestRep::kQuat:
      return {{"", "wxyz", "xyzw"}, passive};
    case TestRep::kMatrix:
      return {{"", "rowmajor", "colmajor"}, {"", "orthonormalize"}, passive};
    case TestRep::kMrp:
      return {passive};
    default:
      return {unit, passive};
  }
}

// Every valid spec text: each representation (euler with all 24 sequences), each choice of
// options in every order, each form of frame.
std::vector<std::string> AllValidSpecTexts() {
  const std::vector<std::string> frames = {"",        "ned",     "ros_optical", "unity",
                                           "NED/FRD", "EUN/RUF", "SWU/BLU"};
  std::vector<std::string> heads = {"quat", "ypr", "rpy", "matrix", "axisangle", "rotvec", "mrp"};
  for (const TestSequence& s : AllTestSequences()) heads.push_back("euler:" + s.name);
  std::vector<std::string> out;
  for (const std::string& head : heads) {
    const TestSpec base = ParseTestSpec(head);
    const auto groups = OptionGroups(base.rep);
    // Walk every combination of choices.
    std::vector<size_t> pick(groups.size(), 0);
    while (true) {
      std::vector<std::string> words;
      for (size_t g = 0; g < groups.size(); ++g)
        if (!groups[g][pick[g]].empty()) words.push_back(groups[g][pick[g]]);
      std::sort(words.begin(), words.end());
      do {
        for (const std::string& frame : frames) {
          std::string text = head;
          for (const std::string& w : words) text += ":" + w;
          if (!frame.empty()) text += "@" + frame;
          out.push_back(text);
        }
      } while (std::next_permutation(words.begin(), words.end()));
      size_t g = 0;
      while (g < groups.size() && ++pick[g] == groups[g].size()) pick[g++] = 0;
      if (g == groups.size()) break;
    }
  }
  return out;
}

// ------------------------------------ Parsing ---------------------------------------------

TEST(ParseSpec, ReadsEachRepresentationWithDefaults) {
  const std::pair<const char*, Representation> cases[] = {
      {"quat", Representation::kQuaternion},
      {"euler:ZYX", Representation::kEuler},
      {"ypr", Representation::kYpr},
      {"rpy", Representation::kRpy},
      {"matrix", Representation::kMatrix},
      {"axisangle", Representation::kAxisAngle},
      {"rotvec", Representation::kRotationVector},
      {"mrp", Representation::kMrp},
  };
  for (const auto& [text, rep] : cases) {
    SCOPED_TRACE(text);
    absl::StatusOr<Spec> s = ParseSpec(text);
    ASSERT_THAT(s, IsOk());
    EXPECT_EQ(s->representation, rep);
    EXPECT_EQ(s->unit, AngleUnit::kRadians);
    EXPECT_EQ(s->quaternion_order, QuaternionOrder::kWxyz);
    EXPECT_EQ(s->matrix_order, MatrixOrder::kRowMajor);
    EXPECT_FALSE(s->orthonormalize);
    EXPECT_FALSE(s->passive);
    EXPECT_FALSE(s->frame.has_value());
    EXPECT_EQ(s->sequence.has_value(), rep == Representation::kEuler);
  }
}

TEST(ParseSpec, ReadsTheSeedExample) {
  absl::StatusOr<Spec> s = ParseSpec("euler:ZYX:deg@ned");
  ASSERT_THAT(s, IsOk());
  EXPECT_EQ(s->representation, Representation::kEuler);
  ASSERT_TRUE(s->sequence.has_value());
  EXPECT_EQ(*s->sequence, *EulerSequence::Parse("ZYX"));
  EXPECT_EQ(s->unit, AngleUnit::kDegrees);
  ASSERT_TRUE(s->frame.has_value());
  EXPECT_EQ(s->frame->preset(), "ned");
  EXPECT_EQ(FormatSpec(*s), "euler:ZYX:deg@ned");
  EXPECT_EQ(ValueCount(*s), 3);
}

TEST(ParseSpec, ReadsEveryOptionInAnyOrderAndPrintsItCanonically) {
  const std::vector<std::string> texts = AllValidSpecTexts();
  ASSERT_GT(texts.size(), 1000u);
  for (const std::string& text : texts) {
    SCOPED_TRACE(text);
    const TestSpec truth = ParseTestSpec(text);
    absl::StatusOr<Spec> s = ParseSpec(text);
    ASSERT_THAT(s, IsOk());
    ASSERT_TRUE(Means(*s, truth));
    ASSERT_THAT(ValidateSpec(*s), IsOk());
    // Printed canonically: defaults omitted; sequence, unit, order, orthonormalize,
    // passive; then the frame as written.
    const std::string printed = FormatSpec(*s);
    ASSERT_EQ(printed, truth.Text());
    absl::StatusOr<Spec> again = ParseSpec(printed);
    ASSERT_THAT(again, IsOk());
    ASSERT_TRUE(Means(*again, truth));
    ASSERT_EQ(FormatSpec(*again), printed);
  }
}

TEST(FormatSpec, OmitsDefaultWords) {
  const std::pair<const char*, const char*> cases[] = {
      {"quat:wxyz", "quat"},
      {"matrix:rowmajor", "matrix"},
      {"euler:XYZ:rad", "euler:XYZ"},
      {"ypr:rad:passive", "ypr:passive"},
      {"quat:passive:xyzw@ros", "quat:xyzw:passive@ros"},
      {"matrix:passive:orthonormalize:colmajor", "matrix:colmajor:orthonormalize:passive"},
      {"euler:zxz:passive:deg@NED/FRD", "euler:zxz:deg:passive@NED/FRD"},
  };
  for (const auto& [text, canonical] : cases) {
    absl::StatusOr<Spec> s = ParseSpec(text);
    ASSERT_THAT(s, IsOk()) << text;
    EXPECT_EQ(FormatSpec(*s), canonical) << text;
  }
}

TEST(ParseSpec, KeepsFrameAsWritten) {
  absl::StatusOr<Spec> preset = ParseSpec("quat@unreal");
  ASSERT_THAT(preset, IsOk());
  ASSERT_TRUE(preset->frame.has_value());
  EXPECT_EQ(preset->frame->preset(), "unreal");
  absl::StatusOr<Spec> triads = ParseSpec("quat@NEU/FRU");
  ASSERT_THAT(triads, IsOk());
  ASSERT_TRUE(triads->frame.has_value());
  EXPECT_EQ(triads->frame->preset(), "");
  EXPECT_EQ(triads->frame->world().letters(), "NEU");
  EXPECT_EQ(triads->frame->body().letters(), "FRU");
}

// ------------------------------------ Errors ----------------------------------------------

TEST(ParseSpec, RejectsUnknownRepresentationNamingIt) {
  for (const char* word : {"quaternion", "Quat", "eulr", "rotmat"}) {
    EXPECT_THAT(ParseSpec(word), InvalidArgumentQuoting(word));
  }
  EXPECT_THAT(ParseSpec("eulr:ZYX"), InvalidArgumentQuoting("eulr"));
  EXPECT_THAT(ParseSpec(""), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(ParseSpec, RejectsUnknownSequenceNamingIt) {
  for (const char* seq : {"ZYQ", "ZZX", "ZyX", "ZY", "XYZX", "abc"}) {
    EXPECT_THAT(ParseSpec(std::string("euler:") + seq), InvalidArgumentQuoting(seq)) << seq;
  }
  EXPECT_THAT(ParseSpec("euler:ZYQ"),
              StatusMatches(absl::StatusCode::kInvalidArgument, QuotesWord("Q")));
}

TEST(ParseSpec, RejectsEulerWithoutSequence) {
  EXPECT_THAT(ParseSpec("euler"), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(ParseSpec("euler:deg"), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(ParseSpec, RejectsUnknownOptionNamingIt) {
  const std::pair<const char*, const char*> cases[] = {
      {"quat:foo", "foo"},        {"ypr:degrees", "degrees"},
      {"euler:ZYX:grad", "grad"}, {"matrix:transpose", "transpose"},
      {"mrp:active", "active"},   {"rotvec:DEG", "DEG"},
  };
  for (const auto& [text, word] : cases) {
    EXPECT_THAT(ParseSpec(text), InvalidArgumentQuoting(word)) << text;
  }
}

TEST(ParseSpec, RejectsRepeatedOptionNamingIt) {
  const std::pair<const char*, const char*> cases[] = {
      {"ypr:deg:deg", "deg"},
      {"ypr:rad:rad", "rad"},
      {"quat:passive:passive", "passive"},
      {"quat:xyzw:xyzw", "xyzw"},
      {"matrix:orthonormalize:orthonormalize", "orthonormalize"},
      {"matrix:colmajor:passive:colmajor", "colmajor"},
  };
  for (const auto& [text, word] : cases) {
    EXPECT_THAT(ParseSpec(text), InvalidArgumentQuoting(word)) << text;
  }
}

TEST(ParseSpec, RejectsConflictingOptionsNamingThem) {
  const std::array<std::array<const char*, 3>, 5> cases = {{
      {"ypr:deg:rad", "deg", "rad"},
      {"euler:ZYX:rad:deg", "rad", "deg"},
      {"quat:wxyz:xyzw", "wxyz", "xyzw"},
      {"quat:xyzw:passive:wxyz", "xyzw", "wxyz"},
      {"matrix:rowmajor:colmajor", "rowmajor", "colmajor"},
  }};
  for (const auto& [text, first, second] : cases) {
    EXPECT_THAT(ParseSpec(text), StatusMatches(absl::StatusCode::kInvalidArgument,
                                               AnyOf(QuotesWord(first), QuotesWord(second))))
        << text;
  }
}

TEST(ParseSpec, RejectsOptionOnWrongRepresentationNamingIt) {
  const std::pair<const char*, const char*> cases[] = {
      {"quat:deg", "deg"},
      {"quat:rad", "rad"},
      {"matrix:deg", "deg"},
      {"mrp:deg", "deg"},
      {"quat:colmajor", "colmajor"},
      {"quat:rowmajor", "rowmajor"},
      {"euler:ZYX:xyzw", "xyzw"},
      {"ypr:wxyz", "wxyz"},
      {"axisangle:xyzw", "xyzw"},
      {"rotvec:colmajor", "colmajor"},
      {"ypr:orthonormalize", "orthonormalize"},
      {"quat:orthonormalize", "orthonormalize"},
      {"quat:ZYX", "ZYX"},
      {"ypr:ZYX", "ZYX"},
      {"rpy:xyz", "xyz"},
      {"matrix:ZXZ", "ZXZ"},
  };
  for (const auto& [text, word] : cases) {
    EXPECT_THAT(ParseSpec(text), InvalidArgumentQuoting(word)) << text;
  }
}

TEST(ParseSpec, RejectsEmptyWords) {
  for (const char* bad :
       {"quat:", "quat::xyzw", "ypr:deg:", "quat@", "@ned", ":deg", "quat@@ned"}) {
    EXPECT_THAT(ParseSpec(bad), StatusIs(absl::StatusCode::kInvalidArgument)) << bad;
  }
}

TEST(ParseSpec, RejectsUnknownPresetNamingIt) {
  EXPECT_THAT(ParseSpec("quat@enu"), InvalidArgumentQuoting("enu"));
  EXPECT_THAT(ParseSpec("ypr:deg@px4"), InvalidArgumentQuoting("px4"));
}

TEST(ParseSpec, RejectsUnknownFrameLetterNamingIt) {
  EXPECT_THAT(ParseSpec("quat@NEX/FRD"), InvalidArgumentQuoting("X"));
  EXPECT_THAT(ParseSpec("quat@NED/FRQ"), InvalidArgumentQuoting("Q"));
  EXPECT_THAT(ParseSpec("quat@ENU/NWU"), InvalidArgumentQuoting("N"));  // no compass on body
}

TEST(ParseSpec, RejectsFrameOfMixedHandedness) {
  EXPECT_THAT(ParseSpec("quat@ENU/FRU"), StatusIs(absl::StatusCode::kInvalidArgument));
}

// ------------------------------------ ValidateSpec ----------------------------------------

Spec Valid(const char* text) {
  absl::StatusOr<Spec> s = ParseSpec(text);
  EXPECT_THAT(s, IsOk()) << text;
  return s.ok() ? *s : Spec();
}

TEST(ValidateSpec, AcceptsDefaultSpec) { EXPECT_THAT(ValidateSpec(Spec()), IsOk()); }

TEST(ValidateSpec, RejectsEulerWithoutSequence) {
  Spec s = Valid("euler:ZYX");
  s.sequence.reset();
  EXPECT_THAT(ValidateSpec(s), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(ValidateSpec, RejectsSequenceOnOtherRepresentations) {
  for (const char* text : {"quat", "ypr", "rpy", "matrix", "mrp"}) {
    Spec s = Valid(text);
    s.sequence = *EulerSequence::Parse("ZYX");
    EXPECT_THAT(ValidateSpec(s), StatusIs(absl::StatusCode::kInvalidArgument)) << text;
  }
}

TEST(ValidateSpec, RejectsOptionsOnWrongRepresentation) {
  {
    Spec s = Valid("quat");
    s.unit = AngleUnit::kDegrees;
    EXPECT_THAT(ValidateSpec(s), StatusIs(absl::StatusCode::kInvalidArgument));
  }
  {
    Spec s = Valid("mrp");
    s.unit = AngleUnit::kDegrees;
    EXPECT_THAT(ValidateSpec(s), StatusIs(absl::StatusCode::kInvalidArgument));
  }
  {
    Spec s = Valid("matrix");
    s.quaternion_order = QuaternionOrder::kXyzw;
    EXPECT_THAT(ValidateSpec(s), StatusIs(absl::StatusCode::kInvalidArgument));
  }
  {
    Spec s = Valid("quat");
    s.matrix_order = MatrixOrder::kColMajor;
    EXPECT_THAT(ValidateSpec(s), StatusIs(absl::StatusCode::kInvalidArgument));
  }
  {
    Spec s = Valid("ypr");
    s.orthonormalize = true;
    EXPECT_THAT(ValidateSpec(s), StatusIs(absl::StatusCode::kInvalidArgument));
  }
}

// ------------------------------------ Names and counts ------------------------------------

// ------------------------------------ The catalogue --------------------------------------

TEST(SpecCatalog, HasARowPerRepresentationWithItsValues) {
  ASSERT_EQ(RepresentationCatalog().size(), AllRepresentations().size());
  for (const RepresentationInfo& r : RepresentationCatalog()) {
    SCOPED_TRACE(r.name);
    EXPECT_EQ(&InfoOf(r.representation), &r);
    EXPECT_EQ(RepresentationFromName(r.name), r.representation);
    const std::vector<std::string> names = absl::StrSplit(r.value_names, ' ');
    EXPECT_EQ(static_cast<int>(names.size()), r.value_count);
    EXPECT_NE(std::string(r.description), "");
  }
}

TEST(SpecCatalog, OptionsApplyAsTheContractSays) {
  // The test's own reading of docs/conventions.md §2 (OptionGroups above), against the table.
  const std::pair<TestRep, Representation> reps[] = {
      {TestRep::kQuat, Representation::kQuaternion},
      {TestRep::kYpr, Representation::kYpr},
      {TestRep::kRpy, Representation::kRpy},
      {TestRep::kMatrix, Representation::kMatrix},
      {TestRep::kAxisAngle, Representation::kAxisAngle},
      {TestRep::kRotvec, Representation::kRotationVector},
      {TestRep::kMrp, Representation::kMrp}};
  for (const auto& [test_rep, rep] : reps) {
    std::vector<std::string> expected;
    for (const std::vector<std::string>& group : OptionGroups(test_rep)) {
      for (const std::string& word : group) {
        if (!word.empty()) expected.push_back(word);
      }
    }
    std::vector<std::string> actual;
    for (const OptionInfo* o : OptionsFor(rep)) actual.push_back(o->word);
    std::sort(expected.begin(), expected.end());
    std::sort(actual.begin(), actual.end());
    EXPECT_EQ(actual, expected) << RepresentationName(rep);
  }
}

TEST(SpecCatalog, EachGroupHasOneDefaultAndItsWordsConflict) {
  for (const OptionInfo& o : OptionCatalog()) {
    SCOPED_TRACE(o.word);
    EXPECT_EQ(FindOption(o.word), &o);
    EXPECT_EQ(FindOption(o.group, o.value), &o);
    int defaults = o.is_default ? 1 : 0;
    for (const OptionInfo* other : ConflictsOf(o)) {
      EXPECT_EQ(other->group, o.group);
      defaults += other->is_default;
    }
    // Groups of one word (orthonormalize, passive) are off by default, with no default word.
    EXPECT_EQ(defaults, ConflictsOf(o).empty() ? 0 : 1);
  }
}

TEST(ParseSpec, AnUnknownOptionListsWhatThatRepresentationTakes) {
  EXPECT_THAT(ParseSpec("quat:wxzy"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "spec 'quat:wxzy': unknown option 'wxzy' for quat (quat takes wxyz, "
                       "xyzw, passive)"));
  EXPECT_THAT(ParseSpec("euler:ZYX:degs"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "unknown option 'degs' for euler (euler takes a sequence such as ZYX "
                       "or xyz, rad, deg, passive)"));
  EXPECT_THAT(ParseSpec("quat:ZYX"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "option 'ZYX' is an Euler sequence, which quat does not take; "
                       "euler:ZYX does"));
}

TEST(ValueNames, IgnoresAnOrderOnARepresentationItDoesNotApplyTo) {
  // A hand-built spec that ValidateSpec would refuse still gets its representation's names.
  Spec s;
  s.representation = Representation::kRotationVector;
  s.quaternion_order = QuaternionOrder::kXyzw;
  s.matrix_order = MatrixOrder::kColMajor;
  EXPECT_THAT(ValueNames(s), ElementsAre("vx", "vy", "vz"));
}

// ------------------------------------ BuildSpec -------------------------------------------

// The fields of a parsed spec, every option given explicitly only where it is not a default.
SpecFields FieldsOf(const Spec& s) {
  SpecFields f;
  f.representation = s.representation;
  if (s.sequence) {
    f.euler_axes = {s.sequence->axis(0), s.sequence->axis(1), s.sequence->axis(2)};
    f.euler_kind = s.sequence->intrinsic() ? EulerKind::kIntrinsic : EulerKind::kExtrinsic;
  }
  if (s.unit != AngleUnit::kRadians) f.unit = s.unit;
  if (s.quaternion_order != QuaternionOrder::kWxyz) f.quaternion_order = s.quaternion_order;
  if (s.matrix_order != MatrixOrder::kRowMajor) f.matrix_order = s.matrix_order;
  f.orthonormalize = s.orthonormalize;
  f.passive = s.passive;
  if (s.frame && !s.frame->preset().empty()) f.preset = s.frame->preset();
  if (s.frame && s.frame->preset().empty()) {
    f.triads = SpecFields::Triads{s.frame->world().letters(), s.frame->body().letters()};
  }
  return f;
}

TEST(BuildSpec, BuildsEveryValidSpecAsTheTextDoes) {
  for (const std::string& text : AllValidSpecTexts()) {
    SCOPED_TRACE(text);
    absl::StatusOr<Spec> parsed = ParseSpec(text);
    ASSERT_THAT(parsed, IsOk());
    absl::StatusOr<Spec> built = BuildSpec(FieldsOf(*parsed));
    ASSERT_THAT(built, IsOk());
    ASSERT_EQ(FormatSpec(*built), FormatSpec(*parsed));
  }
}

TEST(BuildSpec, AcceptsAnOptionExactlyWhereTheTextDoes) {
  // Every option on every representation, given explicitly (a default included): the
  // structured form and the text form agree on which are accepted.
  for (Representation r : AllRepresentations()) {
    for (const OptionInfo& o : OptionCatalog()) {
      std::string text(RepresentationName(r));
      SpecFields f;
      f.representation = r;
      if (r == Representation::kEuler) {
        text += ":ZYX";
        f.euler_axes = {Axis::kZ, Axis::kY, Axis::kX};
        f.euler_kind = EulerKind::kIntrinsic;
      }
      text += absl::StrCat(":", o.word);
      switch (o.group) {
        case OptionGroup::kUnit:
          f.unit = static_cast<AngleUnit>(o.value);
          break;
        case OptionGroup::kQuaternionOrder:
          f.quaternion_order = static_cast<QuaternionOrder>(o.value);
          break;
        case OptionGroup::kMatrixOrder:
          f.matrix_order = static_cast<MatrixOrder>(o.value);
          break;
        case OptionGroup::kOrthonormalize:
          f.orthonormalize = true;
          break;
        case OptionGroup::kPassive:
          f.passive = true;
          break;
      }
      SCOPED_TRACE(text);
      const absl::StatusOr<Spec> parsed = ParseSpec(text);
      const absl::StatusOr<Spec> built = BuildSpec(f);
      ASSERT_EQ(parsed.ok(), built.ok()) << built.status();
      EXPECT_EQ(parsed.ok(), OptionApplies(o, r));
      if (!built.ok()) {
        // The same reason, under the field's name.
        EXPECT_THAT(std::string(built.status().message()),
                    ::testing::StartsWith(absl::StrCat(InfoOf(o.group).field, ": option '", o.word,
                                                       "' does not apply to ")));
      }
    }
  }
}

TEST(BuildSpec, ErrorsNameTheField) {
  struct Case {
    SpecFields fields;
    const char* message;
  };
  std::vector<Case> cases(8);
  cases[0].message = "representation: not set; every spec names its representation (quat, ";
  cases[1].fields.representation = Representation::kEuler;
  cases[1].message = "euler_axes: euler needs a sequence";
  cases[2].fields.representation = Representation::kEuler;
  cases[2].fields.euler_axes = {Axis::kZ, Axis::kY, Axis::kX};
  cases[2].message = "euler_kind: not set, but euler_axes is";
  cases[3].fields.representation = Representation::kYpr;
  cases[3].fields.euler_axes = {Axis::kX, Axis::kY, Axis::kZ};
  cases[3].fields.euler_kind = EulerKind::kIntrinsic;
  cases[3].message =
      "euler_axes: option 'XYZ' does not apply to ypr, which is always intrinsic ZYX";
  cases[4].fields.representation = Representation::kEuler;
  cases[4].fields.euler_axes = {Axis::kZ, Axis::kZ, Axis::kX};
  cases[4].fields.euler_kind = EulerKind::kExtrinsic;
  cases[4].message = "euler_axes: euler sequence 'zzx'";
  cases[5].fields.representation = Representation::kQuaternion;
  cases[5].fields.preset = "ENU/FLU";
  cases[5].message = "preset: 'ENU/FLU' is not a preset name but triads";
  cases[6].fields.representation = Representation::kQuaternion;
  cases[6].fields.triads = SpecFields::Triads{"ENU", "FLX"};
  cases[6].message = "triads.body: body triad 'FLX'";
  cases[7].fields.representation = Representation::kQuaternion;
  cases[7].fields.preset = "ned";
  cases[7].fields.triads = SpecFields::Triads{"ENU", "FLU"};
  cases[7].message = "preset: set, and so are triads: give one frame";
  for (const Case& c : cases) {
    EXPECT_THAT(BuildSpec(c.fields), StatusIs(absl::StatusCode::kInvalidArgument, c.message));
  }
  SpecFields unknown;
  unknown.representation = static_cast<Representation>(42);
  EXPECT_THAT(BuildSpec(unknown), StatusIs(absl::StatusCode::kInvalidArgument,
                                           "representation: 42 is not a known value"));
}

TEST(RepresentationName, RoundTripsEveryRepresentation) {
  const std::vector<std::string> names = {"quat",   "euler",     "ypr",    "rpy",
                                          "matrix", "axisangle", "rotvec", "mrp"};
  const absl::Span<const Representation> all = AllRepresentations();
  ASSERT_EQ(all.size(), names.size());
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(static_cast<size_t>(all[i]), i) << "AllRepresentations is in enum order";
    EXPECT_EQ(RepresentationName(all[i]), names[i]);
    EXPECT_EQ(RepresentationFromName(names[i]), all[i]);
  }
  EXPECT_EQ(RepresentationFromName("quaternion"), std::nullopt);
  EXPECT_EQ(RepresentationFromName(""), std::nullopt);
}

TEST(HasAngle, IsTrueExactlyForAngleRepresentations) {
  EXPECT_TRUE(HasAngle(Representation::kEuler));
  EXPECT_TRUE(HasAngle(Representation::kYpr));
  EXPECT_TRUE(HasAngle(Representation::kRpy));
  EXPECT_TRUE(HasAngle(Representation::kAxisAngle));
  EXPECT_TRUE(HasAngle(Representation::kRotationVector));
  EXPECT_FALSE(HasAngle(Representation::kQuaternion));
  EXPECT_FALSE(HasAngle(Representation::kMatrix));
  EXPECT_FALSE(HasAngle(Representation::kMrp));
}

TEST(ValueCount, MatchesTheContractTable) {
  const std::pair<const char*, int> cases[] = {
      {"quat", 4},   {"quat:xyzw", 4}, {"euler:zxz", 3}, {"ypr", 3}, {"rpy:deg", 3},
      {"matrix", 9}, {"axisangle", 4}, {"rotvec", 3},    {"mrp", 3}, {"matrix:colmajor@ros", 9},
  };
  for (const auto& [text, count] : cases) EXPECT_EQ(ValueCount(Valid(text)), count) << text;
}

TEST(ValueNames, ListTheValuesInOrder) {
  EXPECT_THAT(ValueNames(Valid("quat")), ElementsAre("w", "x", "y", "z"));
  EXPECT_THAT(ValueNames(Valid("quat:xyzw")), ElementsAre("x", "y", "z", "w"));
  EXPECT_THAT(ValueNames(Valid("ypr")), ElementsAre("yaw", "pitch", "roll"));
  EXPECT_THAT(ValueNames(Valid("rpy")), ElementsAre("roll", "pitch", "yaw"));
  EXPECT_THAT(ValueNames(Valid("euler:ZXZ")), ElementsAre("a1", "a2", "a3"));
  EXPECT_THAT(ValueNames(Valid("matrix")),
              ElementsAreArray({"r11", "r12", "r13", "r21", "r22", "r23", "r31", "r32", "r33"}));
  EXPECT_THAT(ValueNames(Valid("matrix:colmajor")),
              ElementsAreArray({"r11", "r21", "r31", "r12", "r22", "r32", "r13", "r23", "r33"}));
  EXPECT_THAT(ValueNames(Valid("axisangle")), ElementsAre("ax", "ay", "az", "angle"));
  EXPECT_THAT(ValueNames(Valid("rotvec")), ElementsAre("vx", "vy", "vz"));
  EXPECT_THAT(ValueNames(Valid("mrp")), ElementsAre("p1", "p2", "p3"));
}

}  // namespace
}  // namespace orient

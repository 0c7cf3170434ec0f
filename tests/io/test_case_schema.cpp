// Case schema: defaults, every error kind with file:line, group, key and text, and the
// print_resolved round trip.
#include <gtest/gtest.h>

#include <sstream>

#include "io/case_schema.hpp"
#include "temp_dir.hpp"

namespace afloc::io {
namespace {

// A small schema in the shape the real one has (units in key names, one group per module).
CaseSchema test_schema() {
  CaseSchema s;
  s.group("domain", "channel size and walls", true)
      .real("length_m", std::nullopt, Range{0.0, std::nullopt, false, true}, "m", "channel length")
      .real("height_m", 1e-3, Range{0.0, std::nullopt, false, true}, "m", "channel height")
      .integer("cells_x", 40, 1, 10000, "fluid cells along x")
      .logical("periodic_x", true, "periodic in x");
  s.group("contact", "contact laws (Table 1)", true)
      .real("spring_constant_N_per_m", 1000.0, Range{0.0, std::nullopt, false, true}, "N/m", "normal spring stiffness")
      .real("restitution", 0.5, Range{0.0, 1.0, true, true}, "", "coefficient of restitution")
      .choice("normal_model", std::string("linear"), {"linear", "hertz", "none"}, "normal contact model")
      .string("label", std::string("it's a test"), "free text");
  s.group("output", "what is written when")
      .real_array("probe_xy_m", std::vector<Real>{0.0, 0.5e-3}, 2, Range{0.0, std::nullopt}, "m", "probe position")
      .real_array("times_s", std::nullopt, std::nullopt, Range{0.0, std::nullopt}, "s", "output times")
      .integer("every_steps", std::nullopt, 1, std::nullopt, "steps between outputs");
  return s;
}

const char* kGood =
    "! a test case\n"
    "&domain\n"
    "  length_m = 4e-3\n"
    "  cells_x = 80\n"
    "/\n"
    "&CONTACT Spring_Constant_N_per_m = 2000, normal_model = 'Hertz' /\n";

TEST(CaseSchema, DefaultsFilledAndGivenTracked) {
  const Case c = parse_case(kGood, "good.nml", test_schema());
  EXPECT_EQ(c.source_name(), "good.nml");
  EXPECT_TRUE(c.has("domain"));
  EXPECT_TRUE(c.has("contact"));
  EXPECT_FALSE(c.has("output"));  // optional, absent: module off
  EXPECT_EQ(c.real("domain", "length_m"), 4e-3);
  EXPECT_EQ(c.real("domain", "height_m"), 1e-3);
  EXPECT_EQ(c.integer("domain", "cells_x"), 80);
  EXPECT_TRUE(c.logical("domain", "periodic_x"));
  EXPECT_EQ(c.real("contact", "spring_constant_N_per_m"), 2000.0);  // integer accepted for a real
  EXPECT_EQ(c.string("contact", "normal_model"), "hertz");           // choice in the schema's spelling
  EXPECT_EQ(c.string("contact", "label"), "it's a test");
  EXPECT_TRUE(c.given("domain", "length_m"));
  EXPECT_FALSE(c.given("domain", "height_m"));
  EXPECT_FALSE(c.given("output", "times_s"));
  EXPECT_EQ(c.line("domain", "length_m"), 3);
  EXPECT_EQ(c.line("contact", "normal_model"), 6);
  EXPECT_EQ(c.line("domain", "height_m"), 0);
  // Accessors are case-insensitive like the file.
  EXPECT_EQ(c.real("CONTACT", "SPRING_CONSTANT_N_PER_M"), 2000.0);
}

TEST(CaseSchema, CodeErrorsAreLogicErrors) {
  const Case c = parse_case(kGood, "good.nml", test_schema());
  EXPECT_THROW(c.real("domain", "no_such_key"), std::logic_error);
  EXPECT_THROW(c.real("nope", "length_m"), std::logic_error);
  EXPECT_THROW(c.integer("domain", "length_m"), std::logic_error);   // wrong type
  EXPECT_THROW(c.real_array("output", "times_s"), std::logic_error);  // group absent
  EXPECT_THROW(c.has("nope"), std::logic_error);
}

TEST(CaseSchema, SchemaDeclarationMistakesAreLogicErrors) {
  CaseSchema s;
  GroupSpec& g = s.group("g", "doc");
  EXPECT_THROW(s.group("G", "again"), std::logic_error);
  g.real("x_m", 1.0, Range{}, "m", "x");
  EXPECT_THROW(g.real("X_m", 1.0, Range{}, "m", "x"), std::logic_error);
  EXPECT_THROW(g.real("y_m", -1.0, Range{0.0, std::nullopt}, "m", "y"), std::logic_error);
  EXPECT_THROW(g.choice("c", std::string("z"), {"a", "b"}, "c"), std::logic_error);
  EXPECT_THROW(g.real_array("a", std::vector<Real>{1.0}, 2, Range{}, "m", "a"), std::logic_error);
  EXPECT_THROW(g.integer("bad name", 1, {}, {}, "a"), std::logic_error);
}

TEST(CaseSchema, IntegerFromWholeRealButNotFromFraction) {
  const CaseSchema s = test_schema();
  EXPECT_EQ(parse_case("&domain length_m = 1 cells_x = 1e2 / &contact /", "t", s).integer("domain", "cells_x"), 100);
  EXPECT_EQ(parse_case("&domain length_m = 1 cells_x = 50.0 / &contact /", "t", s).integer("domain", "cells_x"), 50);
}

// Parses text expecting failure; returns the diagnostics.
std::vector<Diagnostic> errors_of(const std::string& text) {
  try {
    parse_case(text, "bad.nml", test_schema());
  } catch (const CaseError& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << "no CaseError for:\n" << text;
  return {};
}

// Exactly one diagnostic; checks its location and that the message contains `expected`.
void expect_one(const std::string& text, int line, const std::string& group, const std::string& key,
                const std::string& expected) {
  const std::vector<Diagnostic> ds = errors_of(text);
  ASSERT_EQ(ds.size(), 1u) << text;
  EXPECT_EQ(ds[0].file, "bad.nml");
  EXPECT_EQ(ds[0].line, line) << ds[0].message;
  EXPECT_EQ(ds[0].group, group);
  EXPECT_EQ(ds[0].key, key);
  EXPECT_NE(ds[0].message.find(expected), std::string::npos) << "message: " << ds[0].message;
}

const std::string kContact = "&contact /\n";  // line 1 when it leads

TEST(CaseErrors, UnknownGroupSuggestsClosest) {
  expect_one(kContact + "&domain length_m = 1 /\n&outptu /\n", 3, "outptu", "", "unknown group; did you mean '&output'?");
}

TEST(CaseErrors, UnknownGroupFarFromAnyNameListsTheValidGroups) {
  const std::vector<Diagnostic> ds = errors_of(kContact + "&domain length_m = 1 /\n&zzzzzzzz /\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_NE(ds[0].message.find("valid groups: &"), std::string::npos) << ds[0].message;
  EXPECT_EQ(ds[0].message.find("&,"), std::string::npos) << ds[0].message;  // no stray '&'
}

TEST(CaseErrors, UnknownKeySuggestsClosest) {
  expect_one(kContact + "&domain length_m = 1\n lenght_m = 2 /\n", 3, "domain", "lenght_m",
             "unknown key; did you mean 'length_m'?");
}

TEST(CaseErrors, KeyWithoutItsUnitSuffixSuggestsTheFullName) {
  expect_one("&domain length_m = 1 /\n&contact\n spring_constant = 5 /\n", 3, "contact", "spring_constant",
             "did you mean 'spring_constant_N_per_m'?");
}

TEST(CaseErrors, UnknownKeyFarFromAllListsTheKeys) {
  expect_one(kContact + "&domain length_m = 1, zzzzzzzzzzzz = 2 /\n", 2, "domain", "zzzzzzzzzzzz",
             "keys of this group: length_m, height_m, cells_x, periodic_x");
}

TEST(CaseErrors, StringWhereRealExpected) {
  expect_one(kContact + "&domain\n length_m = 'long' /\n", 3, "domain", "length_m",
             "expected a real number [m], found string 'long'");
}

TEST(CaseErrors, RealWithFractionWhereIntegerExpected) {
  expect_one(kContact + "&domain length_m = 1\n cells_x = 2.5 /\n", 3, "domain", "cells_x",
             "expected an integer, found real 2.5");
}

TEST(CaseErrors, LogicalExpected) {
  expect_one(kContact + "&domain length_m = 1\n periodic_x = 1 /\n", 3, "domain", "periodic_x",
             "expected .true. or .false., found integer 1");
}

TEST(CaseErrors, OneValueExpected) {
  expect_one(kContact + "&domain length_m = 1, 2 /\n", 2, "domain", "length_m", "expected one value, found 2");
}

TEST(CaseErrors, RealOutOfRangeSaysRangeAndUnit) {
  expect_one(kContact + "&domain\n length_m = -3e-3 /\n", 3, "domain", "length_m",
             "value -3e-3 m is out of range: must be > 0 m");
  expect_one("&domain length_m = 1 /\n&contact\n restitution = 1.5 /\n", 3, "contact", "restitution",
             "value 1.5 is out of range: must be in [0, 1]");
}

TEST(CaseErrors, IntegerOutOfRange) {
  expect_one(kContact + "&domain length_m = 1, cells_x = 0 /\n", 2, "domain", "cells_x",
             "value 0 is out of range: must be in [1, 10000]");
}

TEST(CaseErrors, ArrayOfWrongSize) {
  expect_one(kContact + "&domain length_m = 1 /\n&output every_steps = 1, times_s = 1\n probe_xy_m = 1, 2, 3 /\n", 4,
             "output", "probe_xy_m", "expected 2 values, found 3");
}

TEST(CaseErrors, ArrayElementOutOfRange) {
  expect_one(kContact + "&domain length_m = 1 /\n&output every_steps = 1\n times_s = 0, 1,\n -2 /\n", 5, "output",
             "times_s", "element 3 (value -2 s) is out of range: must be >= 0 s");
}

TEST(CaseErrors, ChoiceNotAmongChoicesListsThem) {
  expect_one("&domain length_m = 1 /\n&contact normal_model = 'herz' /\n", 2, "contact", "normal_model",
             "'herz' is not one of the choices: 'linear', 'hertz', 'none'; did you mean 'hertz'?");
}

TEST(CaseErrors, MissingRequiredKeyAtGroupLine) {
  expect_one(kContact + "\n&domain\n height_m = 1 /\n", 3, "domain", "length_m", "required key is missing");
}

TEST(CaseErrors, MissingRequiredKeyOfOptionalGroupThatIsPresent) {
  const std::vector<Diagnostic> ds = errors_of(kContact + "&domain length_m = 1 /\n&output\n/\n");
  ASSERT_EQ(ds.size(), 2u);
  EXPECT_EQ(ds[0].line, 3);
  EXPECT_EQ(ds[0].key, "times_s");
  EXPECT_EQ(ds[1].key, "every_steps");
}

TEST(CaseErrors, MissingRequiredGroup) {
  expect_one("&domain length_m = 1 /\n\n", 2, "contact", "", "required group is missing (contact laws (Table 1))");
}

TEST(CaseErrors, DuplicateKeyNamesBothLines) {
  expect_one(kContact + "&domain length_m = 1\n\n LENGTH_M = 2 /\n", 4, "domain", "length_m",
             "key given twice (first at line 2, again at line 4)");
}

TEST(CaseErrors, DuplicateGroupNamesFirstLine) {
  expect_one(kContact + "&domain length_m = 1 /\n&contact /\n", 3, "contact", "", "group given twice (first at line 1)");
}

TEST(CaseErrors, SyntaxErrorIsNotAlsoReportedAsMissingKey) {
  // length_m is required; its value is a syntax error: one diagnostic, not two.
  expect_one(kContact + "&domain length_m = 1.2.3 /\n", 2, "", "", "malformed number '1.2.3'");
}

TEST(CaseErrors, AllErrorsCollectedInFileOrderAndFormatted) {
  const std::string text =
      "&domain\n"
      "  length_m = -1\n"          // 2: range
      "  cells_x = 'many'\n"       // 3: type
      "/\n"
      "&contact restitution = 2\n"  // 5: range
      "  colour = 'red' /\n"       // 6: unknown key
      "&bogus /\n";                // 7: unknown group
  try {
    parse_case(text, "bad.nml", test_schema());
    FAIL() << "no CaseError";
  } catch (const CaseError& e) {
    const auto& ds = e.diagnostics();
    ASSERT_EQ(ds.size(), 5u) << e.what();
    const int lines[] = {2, 3, 5, 6, 7};
    for (std::size_t i = 0; i < ds.size(); ++i) EXPECT_EQ(ds[i].line, lines[i]) << e.what();
    std::istringstream what(e.what());
    std::string first;
    std::getline(what, first);
    EXPECT_EQ(first, "bad.nml:2: &domain length_m: value -1 m is out of range: must be > 0 m");
    EXPECT_NE(std::string(e.what()).find("bad.nml:7: &bogus: unknown group"), std::string::npos) << e.what();
    // It is an InputError, so the driver's generic handler catches it.
    const afloc::InputError* base = &e;
    EXPECT_NE(base, nullptr);
  }
}

TEST(CaseErrors, FailPointsAtTheKeyOrTheGroup) {
  const Case c = parse_case(kGood, "good.nml", test_schema());
  try {
    c.fail("domain", "cells_x", "too coarse for this length");
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_STREQ(e.what(), "good.nml:4: &domain cells_x: too coarse for this length");
  }
  try {
    c.fail("domain", "height_m", "must exceed 10 primary diameters");  // defaulted: the group's line
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_STREQ(e.what(), "good.nml:2: &domain height_m: must exceed 10 primary diameters");
  }
}

TEST(CaseErrors, LoadCaseMissingFileNamesThePath) {
  try {
    load_case("/nonexistent/folder/case.nml", test_schema());
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/folder/case.nml"), std::string::npos) << e.what();
  }
}

TEST(CaseSchema, LoadCaseReadsAFile) {
  test::TempDir dir;
  test::write_text(dir.file("c.nml"), kGood);
  const Case c = load_case(dir.file("c.nml"), test_schema());
  EXPECT_EQ(c.source_name(), dir.file("c.nml"));
  EXPECT_EQ(c.integer("domain", "cells_x"), 80);
}

TEST(CaseSchema, PrintResolvedParsesBackToAnEqualCase) {
  const CaseSchema s = test_schema();
  const std::string text =
      "&domain length_m = 0.1 cells_x = 7 periodic_x = F /\n"
      "&contact spring_constant_N_per_m = 1.2345678901234567e-7, normal_model = 'none'\n"
      "  label = 'quote '' and \"double\" ! bang' /\n"
      "&output every_steps = 3, times_s = 0, 0.1, 1e300, 2.5e-310 /\n";
  const Case original = parse_case(text, "orig.nml", s);
  const std::string resolved = original.resolved_text();
  const Case again = parse_case(resolved, "resolved.nml", s);
  EXPECT_TRUE(again == original) << resolved;
  EXPECT_EQ(again.real("contact", "spring_constant_N_per_m"), 1.2345678901234567e-7);
  EXPECT_EQ(again.real_array("output", "times_s")[3], 2.5e-310);  // subnormal survives exactly
  EXPECT_EQ(again.string("contact", "label"), "quote ' and \"double\" ! bang");
  // Everything is explicit in the resolved text: it no longer depends on the defaults.
  EXPECT_TRUE(again.given("domain", "height_m"));
  // Printing again gives the same text, apart from the source line and the "(default)" marks
  // (in the resolved file every key is explicit).
  auto body = [](std::string t) {
    t = t.substr(t.find('\n'));
    for (std::size_t p; (p = t.find(" (default)")) != std::string::npos;) t.erase(p, 10);
    return t;
  };
  EXPECT_EQ(body(again.resolved_text()), body(resolved));
}

TEST(CaseSchema, PrintResolvedCommentsAndModuleOff) {
  const Case c = parse_case(kGood, "good.nml", test_schema());
  const std::string r = c.resolved_text();
  EXPECT_NE(r.find("height_m = 0.001"), std::string::npos) << r;
  EXPECT_NE(r.find("! [m] channel height (default)"), std::string::npos) << r;
  EXPECT_NE(r.find("! [m] channel length\n"), std::string::npos) << r;  // given: no "(default)"
  EXPECT_NE(r.find("spring_constant_N_per_m = 2000.0"), std::string::npos) << r;  // reads as a real
  EXPECT_NE(r.find("! [N/m] normal spring stiffness\n"), std::string::npos) << r;
  EXPECT_NE(r.find("! &output: module off"), std::string::npos) << r;
  EXPECT_EQ(r.find("&output\n"), std::string::npos) << r;
  EXPECT_TRUE(parse_case(r, "r", test_schema()) == c);
}

// A group that takes its defaults when absent says so in the reference and the resolved case
// (it does not switch a module off); only an optional group whose keys all have defaults can.
TEST(CaseSchema, GroupThatTakesItsDefaultsWhenAbsent) {
  CaseSchema s = test_schema();
  s.group("checkpoint", "checkpoints").real("interval_s", 0.0, Range{0.0, std::nullopt}, "s", "interval").defaults_when_absent();
  EXPECT_TRUE(s.groups().back().takes_defaults_when_absent());
  EXPECT_FALSE(s.groups()[static_cast<std::size_t>(s.find("output"))].takes_defaults_when_absent());
  const std::string r = parse_case(kGood, "good.nml", s).resolved_text();
  EXPECT_NE(r.find("! &checkpoint: not in the case, every key at its default: checkpoints"), std::string::npos) << r;
  EXPECT_NE(r.find("! &output: module off"), std::string::npos) << r;
  std::ostringstream ref;
  s.print_reference(ref);
  EXPECT_NE(ref.str().find("### &checkpoint (optional: absent => every key at its default)"), std::string::npos);
  EXPECT_NE(ref.str().find("### &output (optional: absent => module off)"), std::string::npos);
  EXPECT_THROW(s.group("run", "what", true).real("t_s", 1.0, Range{}, "s", "t").defaults_when_absent(), std::logic_error);
  EXPECT_THROW(s.group("probe", "where").real("x_m", std::nullopt, Range{}, "m", "x").defaults_when_absent(),
               std::logic_error);
}

TEST(CaseSchema, DifferentValuesAreNotEqual) {
  const CaseSchema s = test_schema();
  const Case a = parse_case(kGood, "a", s);
  const Case b = parse_case(std::string(kGood) + "&output every_steps = 1 times_s = 1 /", "b", s);
  const Case c = parse_case("&domain length_m = 4e-3 cells_x = 81 / &contact spring_constant_N_per_m = 2000, normal_model = 'hertz' /", "c", s);
  const Case d = parse_case("&domain length_m = 4e-3 cells_x = 80 / &contact spring_constant_N_per_m = 2000, normal_model = 'hertz' /", "d", s);
  EXPECT_FALSE(a == b);
  EXPECT_FALSE(a == c);
  EXPECT_TRUE(a == d);
}

TEST(CaseSchema, ReferenceListsEveryKeyWithUnit) {
  std::ostringstream os;
  test_schema().print_reference(os);
  const std::string r = os.str();
  EXPECT_NE(r.find("### &domain (required)"), std::string::npos) << r;
  EXPECT_NE(r.find("| `spring_constant_N_per_m` | real | N/m | `1000.0` | > 0 | normal spring stiffness |"),
            std::string::npos)
      << r;
  EXPECT_NE(r.find("| `times_s` | real array | s | required |"), std::string::npos) << r;
}

TEST(EditDistance, Basics) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("lenght", "length"), 2u);
}

}  // namespace
}  // namespace afloc::io

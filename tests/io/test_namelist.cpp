// Namelist syntax: every accepted form, and syntax errors with file:line and what was expected.
#include <gtest/gtest.h>

#include "io/namelist.hpp"

namespace afloc::io {
namespace {

const NamelistEntry& entry(const Namelist& nl, std::size_t g, const std::string& key) {
  for (const NamelistEntry& e : nl.groups.at(g).entries)
    if (e.key == key) return e;
  throw std::runtime_error("no key " + key);
}

TEST(Namelist, GroupsKeysAndCommentsOverManyLines) {
  const Namelist nl = parse_namelist(
      "! a case file\n"
      "&DEM time_step_s = 1e-6, Count = 12 ! twelve\n"
      "   name = 'a ! not a comment'\n"
      "/\n"
      "\n"
      "&flow\n"
      "  bulk_velocity_m_per_s =\n"
      "     0.5\n"
      "/\n",
      "case.nml");
  ASSERT_EQ(nl.groups.size(), 2u);
  EXPECT_EQ(nl.groups[0].name, "dem");
  EXPECT_EQ(nl.groups[0].spelling, "DEM");
  EXPECT_EQ(nl.groups[0].line, 2);
  EXPECT_EQ(nl.groups[0].file, "case.nml");
  ASSERT_EQ(nl.groups[0].entries.size(), 3u);
  EXPECT_EQ(entry(nl, 0, "count").spelling, "Count");
  EXPECT_EQ(entry(nl, 0, "count").values.at(0).integer, 12);
  EXPECT_EQ(entry(nl, 0, "name").values.at(0).text, "a ! not a comment");
  EXPECT_EQ(entry(nl, 0, "name").line, 3);
  EXPECT_EQ(nl.groups[1].name, "flow");
  EXPECT_EQ(nl.groups[1].line, 6);
  const NamelistEntry& v = entry(nl, 1, "bulk_velocity_m_per_s");
  EXPECT_EQ(v.line, 7);
  EXPECT_EQ(v.values.at(0).line, 8);
  EXPECT_EQ(v.values.at(0).file, "case.nml");
  EXPECT_DOUBLE_EQ(v.values.at(0).real, 0.5);
}

TEST(Namelist, NumberForms) {
  const Namelist nl = parse_namelist(
      "&g a = 1e-6, b = 1.0d-6, c = 1.5E+3, d = -42, e = +7, f = .5, h = 5., i = 2D3, j = -0.25e-2 /", "t");
  const auto& g = nl.groups.at(0);
  auto value = [&](const std::string& k) { return entry(nl, 0, k).values.at(0); };
  EXPECT_EQ(g.entries.size(), 9u);
  EXPECT_EQ(value("a").kind, ValueKind::real);
  EXPECT_EQ(value("a").real, 1e-6);
  EXPECT_EQ(value("b").real, 1e-6);  // Fortran double-precision exponent
  EXPECT_EQ(value("c").real, 1500.0);
  EXPECT_EQ(value("d").kind, ValueKind::integer);
  EXPECT_EQ(value("d").integer, -42);
  EXPECT_EQ(value("d").real, -42.0);
  EXPECT_EQ(value("e").integer, 7);
  EXPECT_EQ(value("f").real, 0.5);
  EXPECT_EQ(value("h").kind, ValueKind::real);
  EXPECT_EQ(value("h").real, 5.0);
  EXPECT_EQ(value("i").real, 2000.0);
  EXPECT_EQ(value("j").real, -0.25e-2);
  EXPECT_EQ(value("d").text, "-42");
}

TEST(Namelist, LogicalForms) {
  const Namelist nl = parse_namelist(
      "&g a = .true., b = .FALSE., c = .t., d = .F., e = T, f = f, g = True /", "t");
  const std::vector<bool> expected{true, false, true, false, true, false, true};
  ASSERT_EQ(nl.groups.at(0).entries.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const NamelistValue& v = nl.groups[0].entries[i].values.at(0);
    EXPECT_EQ(v.kind, ValueKind::logical) << i;
    EXPECT_EQ(v.logical, expected[i]) << i;
  }
}

TEST(Namelist, KeyNamedLikeALogicalIsStillAKey) {
  // `t = 1`: a name followed by '=' is a key even if it spells T.
  const Namelist nl = parse_namelist("&g flag = T t = 1 /", "t");
  ASSERT_EQ(nl.groups.at(0).entries.size(), 2u);
  EXPECT_TRUE(entry(nl, 0, "flag").values.at(0).logical);
  EXPECT_EQ(entry(nl, 0, "t").values.at(0).integer, 1);
}

TEST(Namelist, StringsWithBothQuotesAndDoubledQuotes) {
  const Namelist nl = parse_namelist("&g a = 'it''s', b = \"say \"\"hi\"\"\", c = \"x'y\", d = '' /", "t");
  EXPECT_EQ(entry(nl, 0, "a").values.at(0).text, "it's");
  EXPECT_EQ(entry(nl, 0, "b").values.at(0).text, "say \"hi\"");
  EXPECT_EQ(entry(nl, 0, "c").values.at(0).text, "x'y");
  EXPECT_EQ(entry(nl, 0, "d").values.at(0).text, "");
  EXPECT_EQ(entry(nl, 0, "a").values.at(0).kind, ValueKind::string);
}

TEST(Namelist, ArraysCommaSpaceAndRepeatCounts) {
  const Namelist nl = parse_namelist(
      "&g a = 1, 2, 3\n b = 1.5 2.5\n 3.5\n c = 3*0.25, 1\n d = 2*'x' /", "t");
  const auto& a = entry(nl, 0, "a").values;
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[2].integer, 3);
  const auto& b = entry(nl, 0, "b").values;
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[2].real, 3.5);
  EXPECT_EQ(b[2].line, 3);
  const auto& c = entry(nl, 0, "c").values;
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].real, 0.25);
  EXPECT_EQ(c[2].real, 0.25);
  EXPECT_EQ(c[3].integer, 1);
  const auto& d = entry(nl, 0, "d").values;
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[1].text, "x");
}

TEST(Namelist, TrailingCommaBeforeNextKeyOrSlash) {
  const Namelist nl = parse_namelist("&g a = 1,\n b = 2, /\n&h /", "t");
  ASSERT_EQ(nl.groups.size(), 2u);
  EXPECT_EQ(nl.groups[0].entries.size(), 2u);
  EXPECT_TRUE(nl.groups[1].entries.empty());
}

TEST(Namelist, DuplicatesAreKeptForTheSchemaToReport) {
  const Namelist nl = parse_namelist("&g a = 1\n a = 2 /\n&g /", "t");
  EXPECT_EQ(nl.groups.size(), 2u);
  EXPECT_EQ(nl.groups[0].entries.size(), 2u);
}

TEST(Namelist, EmptyTextHasNoGroups) {
  EXPECT_TRUE(parse_namelist("", "t").groups.empty());
  EXPECT_TRUE(parse_namelist("! only a comment\n\n", "t").groups.empty());
}

// One syntax error: its line and message.
Diagnostic only_error(const std::string& text) {
  const NamelistParse p = parse_namelist_collect(text, "bad.nml");
  EXPECT_EQ(p.errors.size(), 1u) << text;
  if (p.errors.empty()) return {};
  EXPECT_EQ(p.errors[0].file, "bad.nml");
  return p.errors[0];
}

TEST(NamelistErrors, UnclosedString) {
  const Diagnostic d = only_error("&g\n a = 'abc\n b = 1 /");
  EXPECT_EQ(d.line, 2);
  EXPECT_NE(d.message.find("not closed"), std::string::npos) << d.message;
}

TEST(NamelistErrors, UnclosedGroup) {
  const Diagnostic d = only_error("&g a = 1\n\n");
  EXPECT_EQ(d.line, 1);
  EXPECT_EQ(d.group, "g");
  EXPECT_NE(d.message.find("expected '/'"), std::string::npos) << d.message;
}

TEST(NamelistErrors, UnclosedGroupBeforeNextGroupStillParsesTheNext) {
  const NamelistParse p = parse_namelist_collect("&g a = 1\n&h b = 2 /", "bad.nml");
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_NE(p.errors[0].message.find("before '&h' on line 2"), std::string::npos) << p.errors[0].message;
  ASSERT_EQ(p.namelist.groups.size(), 2u);
  EXPECT_EQ(p.namelist.groups[1].entries.at(0).values.at(0).integer, 2);
}

TEST(NamelistErrors, MissingEquals) {
  const Diagnostic d = only_error("&g\n a 1 /");
  EXPECT_EQ(d.line, 2);
  EXPECT_EQ(d.key, "a");
  EXPECT_NE(d.message.find("expected '='"), std::string::npos) << d.message;
}

TEST(NamelistErrors, MissingValue) {
  const Diagnostic d = only_error("&g\n a = \n/");
  EXPECT_EQ(d.line, 3);
  EXPECT_EQ(d.key, "a");
  EXPECT_NE(d.message.find("expected a value after '='"), std::string::npos) << d.message;
}

TEST(NamelistErrors, NullValueBetweenCommas) {
  const Diagnostic d = only_error("&g a = 1,, 2 /");
  EXPECT_NE(d.message.find("expected a value after ','"), std::string::npos) << d.message;
}

TEST(NamelistErrors, UnquotedString) {
  const Diagnostic d = only_error("&g\n\n model = hertz /");
  EXPECT_EQ(d.line, 3);
  EXPECT_EQ(d.key, "model");
  EXPECT_NE(d.message.find("strings must be quoted, e.g. 'hertz'"), std::string::npos) << d.message;
}

TEST(NamelistErrors, MalformedNumbers) {
  for (const char* text : {"&g a = 1.5.3 /", "&g a = 2x /", "&g a = 1e /", "&g a = 1e+ /"}) {
    const Diagnostic d = only_error(text);
    EXPECT_NE(d.message.find("malformed number"), std::string::npos) << text << ": " << d.message;
  }
}

TEST(NamelistErrors, BadLogical) {
  const Diagnostic d = only_error("&g a = .yes. /");
  EXPECT_NE(d.message.find("expected a logical .true. or .false."), std::string::npos) << d.message;
}

TEST(NamelistErrors, TextOutsideAGroup) {
  const Diagnostic d = only_error("&g a = 1 /\nb = 2\n");
  EXPECT_EQ(d.line, 2);
  EXPECT_NE(d.message.find("expected '&group'"), std::string::npos) << d.message;
}

TEST(NamelistErrors, DollarSyntaxIsRefusedWithAHint) {
  const NamelistParse p = parse_namelist_collect("$g a = 1 $end", "bad.nml");
  ASSERT_FALSE(p.errors.empty());
  EXPECT_NE(p.errors[0].message.find("write '&group ... /'"), std::string::npos) << p.errors[0].message;
}

TEST(NamelistErrors, RepeatCountWithoutValue) {
  const Diagnostic d = only_error("&g a = 3* /");
  EXPECT_NE(d.message.find("after the repeat count '3*'"), std::string::npos) << d.message;
}

TEST(NamelistErrors, IntegerTooLarge) {
  const Diagnostic d = only_error("&g a = 123456789012345678901234 /");
  EXPECT_NE(d.message.find("too large"), std::string::npos) << d.message;
}

TEST(NamelistErrors, RecoveryReportsEveryError) {
  // Three independent typos on three lines: all three are reported, in line order.
  const NamelistParse p = parse_namelist_collect("&g\n a = 1x\n b = 2\n c = hertz\n d 4\n e = 5 /", "bad.nml");
  ASSERT_EQ(p.errors.size(), 3u);
  EXPECT_EQ(p.errors[0].line, 2);
  EXPECT_EQ(p.errors[1].line, 4);
  EXPECT_EQ(p.errors[2].line, 5);
  // The good keys around them are still read.
  int good = 0;
  for (const NamelistEntry& e : p.namelist.groups.at(0).entries)
    if (e.key == "b" || e.key == "e") ++good;
  EXPECT_EQ(good, 2);
}

TEST(NamelistErrors, ThrowingFormListsAllErrorsWithFileAndLine) {
  try {
    parse_namelist("&g\n a = 1x\n b = 'open\n/", "bad.nml");
    FAIL() << "no exception";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.diagnostics().size(), 2u);
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.nml:2: "), std::string::npos) << what;
    EXPECT_NE(what.find("bad.nml:3: "), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace afloc::io

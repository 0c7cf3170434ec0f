// Hostile and mistaken input: limits that keep memory bounded, and messages that say what is
// wrong without echoing raw bytes (issue 14, "Defects found by trying bad input").
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/binary_archive.hpp"
#include "io/case_schema.hpp"
#include "io/json.hpp"
#include "io/namelist.hpp"
#include "io/run_folder.hpp"
#include "io/utf8.hpp"
#include "temp_dir.hpp"

namespace afloc::io {
namespace {

CaseSchema schema() {
  CaseSchema s;
  s.group("run", "run", true).string("name", "case", "name").real("end_time_s", 1.0, Range{}, "s", "end");
  s.group("data", "arrays").real_array("values_m", std::vector<Real>{1.0}, std::nullopt, Range{}, "m", "values");
  return s;
}

// The message of the only (or first) diagnostic of a text that must be refused.
std::vector<Diagnostic> errors_of(const std::string& text) {
  try {
    (void)parse_case(text, "t.nml", schema());
  } catch (const CaseError& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << "accepted: " << text.substr(0, 200);
  return {};
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(InputLimits, RepeatCountAboveTheLimitIsRefusedAtItsLine) {
  // 200001*1 used to expand to 200001 values before any check (99999999*1: 1.7 GB).
  const auto e = errors_of("&run /\n&data\n  values_m = 200001*1.0\n/\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].line, 3);
  EXPECT_TRUE(contains(e[0].message, "repeat count '200001*'")) << e[0].message;
  EXPECT_TRUE(contains(e[0].message, std::to_string(kMaxValues))) << e[0].message;
}

TEST(InputLimits, ValuesOfAllKeysTogetherAreBounded) {
  // each repeat count is within the limit, their sum is not
  const std::string half = std::to_string(kMaxValues / 2 + 1);
  const auto e = errors_of("&run /\n&data values_m = " + half + "*1.0, " + half + "*2.0 /\n");
  ASSERT_FALSE(e.empty());
  EXPECT_TRUE(contains(e[0].message, "more than " + std::to_string(kMaxValues) + " values")) << e[0].message;
}

TEST(InputLimits, CaseTextLongerThanTheLimitIsRefusedUnread) {
  const std::string text = "&run /\n" + std::string(kMaxCaseBytes, ' ');
  const auto e = errors_of(text);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(contains(e[0].message, "bytes a case file may have")) << e[0].message;
}

TEST(InputLimits, LongCaseFileIsRefusedBeforeItIsRead) {
  test::TempDir dir;
  const std::string path = dir.file("big.nml");
  test::write_text(path, "&run /\n" + std::string(2 * kMaxCaseBytes, '!'));
  try {
    (void)load_case(path, schema());
    FAIL();
  } catch (const CaseError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_TRUE(contains(e.what(), "longer than the " + std::to_string(kMaxCaseBytes))) << e.what();
  }
}

TEST(InputLimits, CollectedErrorsAreCappedWithANote) {
  std::string text = "&run /\n&data\n";
  for (int k = 0; k < 1000; ++k) text += "  values_m = @\n";
  text += "/\n";
  const auto e = errors_of(text);
  ASSERT_EQ(e.size(), kMaxDiagnostics + 1);
  EXPECT_TRUE(contains(e.back().message, "more errors follow")) << e.back().message;
  EXPECT_GE(e.back().line, 1);
  EXPECT_LE(e.back().line, 1003);
}

TEST(InputMessages, EndOfFileErrorsAreOnTheLastLine) {
  // found by the fuzzer: a final newline used to put "the end of the file" on a line after it
  const auto e = errors_of("&run end_time_s = ! nothing follows\n");
  ASSERT_FALSE(e.empty());
  for (const Diagnostic& d : e) EXPECT_EQ(d.line, 1) << d.message;
}

TEST(InputMessages, NanAndInfAreNotCalledUnquotedText) {
  for (const std::string word : {"nan", "inf", "Infinity"}) {
    const auto e = errors_of("&run end_time_s = " + word + " /\n");
    ASSERT_EQ(e.size(), 1u);
    EXPECT_TRUE(contains(e[0].message, "not a finite number")) << e[0].message;
    EXPECT_FALSE(contains(e[0].message, "unquoted")) << e[0].message;
  }
}

TEST(InputMessages, LeadingByteOrderMarkIsSkipped) {
  const Case c = parse_case("\xEF\xBB\xBF&run end_time_s = 2.0 /\n", "bom.nml", schema());
  EXPECT_EQ(c.real("run", "end_time_s"), 2.0);
}

TEST(InputMessages, RawBytesAreDescribedNotEchoed) {
  const auto e = errors_of(std::string("&run end_time_s = 1.0 \0 /\n", 26) + "&data \xEF\xBB\xBF /\n");
  ASSERT_GE(e.size(), 2u);
  EXPECT_TRUE(contains(e[0].message, "NUL byte (0x00")) << e[0].message;
  EXPECT_TRUE(contains(e[1].message, "non-ASCII byte 0xEF")) << e[1].message;
  for (const Diagnostic& d : e) {
    const std::string text = format_diagnostic(d);
    EXPECT_EQ(text.find('\0'), std::string::npos);
    EXPECT_TRUE(is_valid_utf8(text)) << text;
    for (const char ch : text) EXPECT_LT(static_cast<unsigned char>(ch), 0x80u) << text;
  }
}

TEST(InputMessages, StringsMustBeUtf8WithoutControlCharacters) {
  auto e = errors_of("&run name = 'caf\xE9' /\n");  // Latin-1, not UTF-8
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(contains(e[0].message, "not valid UTF-8 (byte 0xE9")) << e[0].message;
  e = errors_of("&run name = 'a\x01z' /\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(contains(e[0].message, "control byte 0x01")) << e[0].message;
  // valid UTF-8 is kept as written
  const Case c = parse_case("&run name = 'caf\xC3\xA9' /\n", "u.nml", schema());
  EXPECT_EQ(c.string("run", "name"), "caf\xC3\xA9");
}

TEST(InputMessages, FolderGivenAsCaseFileIsSaidToBeAFolder) {
  test::TempDir dir;
  try {
    (void)load_case(dir.path(), schema());
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_TRUE(contains(e.what(), "is a folder, not a case file")) << e.what();
    EXPECT_FALSE(contains(e.what(), "required group")) << e.what();
  }
}

TEST(InputMessages, UnreadableCaseFileGivesTheSystemReason) {
  test::TempDir dir;
  try {
    (void)load_case(dir.file("absent.nml"), schema());
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_TRUE(contains(e.what(), "No such file or directory")) << e.what();
  }
  if (::geteuid() == 0) GTEST_SKIP() << "root reads any file: permission denied cannot be produced";
  const std::string path = dir.file("locked.nml");
  test::write_text(path, "&run /\n");
  ::chmod(path.c_str(), 0);
  try {
    (void)load_case(path, schema());
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_TRUE(contains(e.what(), "Permission denied")) << e.what();
    EXPECT_FALSE(contains(e.what(), "does it exist")) << e.what();
  }
}

TEST(Json, BytesThatAreNotUtf8BecomeReplacementCharacters) {
  EXPECT_EQ(json_string("a\xff" "b"), "\"a\\ufffdb\"");
  EXPECT_EQ(json_string("\xC3"), "\"\\ufffd\"");                     // truncated sequence
  EXPECT_EQ(json_string("\xED\xA0\x80"), "\"\\ufffd\\ufffd\\ufffd\"");  // a surrogate, each byte replaced
  EXPECT_EQ(json_string("\xC0\xAF"), "\"\\ufffd\\ufffd\"");           // overlong '/'
  EXPECT_EQ(json_string("caf\xC3\xA9 \xF0\x9F\x99\x82"), "\"caf\xC3\xA9 \xF0\x9F\x99\x82\"");  // valid passes
}

TEST(Json, ManifestOfANonUtf8CommandLineIsValidUtf8) {
  test::TempDir dir;
  RunFolder f = RunFolder::create(dir.path(), "case");
  f.write_manifest_start("&run name = 'x' /\n", {"asphaltene-floc", "run", "caf\xE9.nml"});
  const std::string manifest = test::read_text(f.path() + "/manifest.json");
  EXPECT_TRUE(is_valid_utf8(manifest));
  EXPECT_TRUE(contains(manifest, "\"caf\\ufffd.nml\"")) << manifest;
}

TEST(CanonicalText, EqualForEqualCasesAndSkipsWhatItIsTold) {
  const Case a = parse_case("&run end_time_s = 1.0 /\n", "a.nml", schema());
  const Case b = parse_case("&run\n  name = 'case', end_time_s = 1.0\n/\n", "b.nml", schema());  // default given
  const Case c = parse_case("&run end_time_s = 2.0 /\n", "c.nml", schema());
  const Case d = parse_case("&run end_time_s = 1.0 /\n&data /\n", "d.nml", schema());
  EXPECT_EQ(a.canonical_text(), b.canonical_text());
  EXPECT_NE(a.canonical_text(), c.canonical_text());
  EXPECT_EQ(a.canonical_text({{"run", "end_time_s"}}), c.canonical_text({{"RUN", "End_Time_s"}}));
  EXPECT_NE(a.canonical_text(), d.canonical_text());  // a module switched on
  EXPECT_TRUE(contains(a.canonical_text(), "&data off\n"));
  // and it is the resolved case: parsing the resolved text back gives the same identity
  const Case back = parse_case(d.resolved_text(), "back.nml", schema());
  EXPECT_EQ(back.canonical_text(), d.canonical_text());
}

TEST(StaleTemporaries, LeftoversOfAKilledWriterAreRemovedOthersKept) {
  test::TempDir dir;
  std::filesystem::create_directory(dir.file("psd"));
  for (const char* name : {"checkpoint.bin.tmp.123.0", "psd/psd_000001.csv.tmp.9.12", "checkpoint.bin",
                           "notes.tmp.txt", "x.tmp.12", "psd/psd_000001.csv"})
    test::write_text(dir.file(name), "x");
  EXPECT_EQ(remove_stale_temporaries(dir.path()), 2u);
  EXPECT_FALSE(std::filesystem::exists(dir.file("checkpoint.bin.tmp.123.0")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("psd/psd_000001.csv.tmp.9.12")));
  for (const char* kept : {"checkpoint.bin", "notes.tmp.txt", "x.tmp.12", "psd/psd_000001.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir.file(kept))) << kept;
}

TEST(BinaryArchive, CorruptLengthsAreRefusedBeforeAllocating) {
  SectionWriter w;
  w.put<std::uint64_t>(std::uint64_t(1) << 60);  // a vector "of 2^60 doubles"
  w.put<double>(1.0);
  BinaryArchive a;
  a.add("s", w);
  const BinaryArchive b = BinaryArchive::parse(a.serialise(), "x.bin");
  auto r = b.section("s");
  EXPECT_THROW((void)r.get_vector<double>(), InputError);
  auto r2 = b.section("s");
  EXPECT_THROW((void)r2.get_string(), InputError);
}

TEST(BinaryArchive, EmptyVectorsRoundTrip) {
  SectionWriter w;
  w.put_vector(std::vector<double>{});
  w.put_string("");
  w.put_vector(std::vector<int>{7});
  BinaryArchive a;
  a.add("s", w);
  const BinaryArchive b = BinaryArchive::parse(a.serialise(), "x.bin");
  auto r = b.section("s");
  EXPECT_TRUE(r.get_vector<double>().empty());
  EXPECT_EQ(r.get_string(), "");
  EXPECT_EQ(r.get_vector<int>(), std::vector<int>{7});
  EXPECT_TRUE(r.done());
}

}  // namespace
}  // namespace afloc::io

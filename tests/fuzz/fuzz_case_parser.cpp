// Fuzz target of the case parser and schema (libFuzzer entry point; docs/case_files.md).
// Oracles, checked on every input:
//   1. no crash, no sanitizer report, and no exception other than io::CaseError;
//   2. every diagnostic names the source and a line inside the text (0: the whole file), and
//      its message is valid UTF-8 without control characters but tab (no raw bytes echoed);
//   3. an accepted case's resolved text parses back to the same case (and the same identity).
// Built with clang as a libFuzzer binary (fuzz_case_parser); under any compiler the seed corpus
// is replayed by fuzz_corpus_replay as an ordinary test.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

#include "app/case_definition.hpp"
#include "io/case_schema.hpp"
#include "io/diagnostic.hpp"
#include "io/utf8.hpp"

namespace {

[[noreturn]] void oracle_failed(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz oracle failed: %s\n%s\n", what, detail.c_str());
  std::abort();
}

int line_count(std::string_view text) {
  int lines = 0;
  for (const char c : text) lines += c == '\n' ? 1 : 0;
  return text.empty() || text.back() == '\n' ? lines : lines + 1;
}

bool printable_message(const std::string& s) {
  if (!afloc::io::is_valid_utf8(s)) return false;
  for (const char c : s)
    if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') return false;  // '\n' joins diagnostics; a tab may be quoted
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace afloc;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string source = "fuzz.nml";
  static const auto schema = std::make_shared<const io::CaseSchema>(app::case_schema());
  try {
    const io::Case c = io::parse_case(text, source, schema);
    const std::string resolved = c.resolved_text();
    try {
      const io::Case back = io::parse_case(resolved, "resolved.nml", schema);
      if (!(back == c)) oracle_failed("the resolved text parses to another case", resolved);
      if (back.canonical_text() != c.canonical_text()) oracle_failed("the resolved case has another identity", resolved);
    } catch (const io::CaseError& e) {
      oracle_failed("the resolved text of an accepted case is refused", std::string(e.what()) + "\n" + resolved);
    }
  } catch (const io::CaseError& e) {
    const int lines = line_count(text);
    for (const io::Diagnostic& d : e.diagnostics()) {
      const std::string formatted = io::format_diagnostic(d);
      if (d.file != source) oracle_failed("a diagnostic names another source", formatted);
      if (d.line < 0 || d.line > std::max(1, lines)) oracle_failed("a diagnostic's line is outside the text", formatted);
      if (!printable_message(formatted)) oracle_failed("a diagnostic echoes raw bytes", formatted);
    }
  }
  return 0;
}

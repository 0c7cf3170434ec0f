#pragma once
// Fortran namelist reader: `&group key = value, key2 = v1, v2, v3 /`.
// It knows only the syntax; what the keys mean and which values are allowed is the case schema's
// job (io/case_schema.hpp). Every value, key and group keeps its file name and line, so each
// later error can point at the text that caused it.
//
// Accepted: several groups per file, groups and keys over many lines, `!` comments to the end of
// the line (not inside strings), integers, reals (1e-6, 1.0d-6, 1.5E+3, .5, 5.), logicals
// (.true./.false./.t./.f./T/F, any case), strings in '...' or "..." (a doubled quote inside is a
// literal quote; strings are UTF-8 without control characters), lists separated by commas or
// blanks, repeat counts (3*0.0), a leading UTF-8 byte-order mark (skipped). Group and key names
// are case-insensitive and stored lowercased. Not accepted: `$group ... $end`, null values
// (`a = 1,,2`), unquoted strings, array subscripts (`a(2) = 1`).
#include <string>
#include <string_view>
#include <vector>

#include "core/real.hpp"
#include "io/diagnostic.hpp"

namespace afloc::io {

/// Limits that keep a hostile or mistaken input from exhausting memory (docs/case_files.md).
inline constexpr std::size_t kMaxCaseBytes = 1 << 18;        ///< longest case text, bytes (256 KiB)
inline constexpr std::size_t kMaxValues = 100000;            ///< most values in one case (repeat counts expanded)
inline constexpr std::size_t kMaxDiagnostics = 100;          ///< most errors reported for one case

/// The type a literal was written as.
enum class ValueKind { integer, real, logical, string };

/// One literal of a value list (repeat counts already expanded).
struct NamelistValue {
  ValueKind kind = ValueKind::integer;
  long integer = 0;      ///< the value, for kind integer
  Real real = 0;         ///< the value, for kind real; also set (converted) for kind integer
  bool logical = false;  ///< the value, for kind logical
  std::string text;      ///< for kind string its contents; otherwise the literal as written
  std::string file;      ///< source name
  int line = 0;          ///< 1-based line of the literal
};

/// `key = v1, v2, ...`
struct NamelistEntry {
  std::string key;       ///< lowercased
  std::string spelling;  ///< as written, for messages
  std::vector<NamelistValue> values;
  bool malformed = false;  ///< a syntax error was reported inside the value list; values are incomplete
  std::string file;
  int line = 0;  ///< line of the key
};

/// `&name ... /`; entries in file order, duplicates kept (the schema reports them).
struct NamelistGroup {
  std::string name;      ///< lowercased, without '&'
  std::string spelling;  ///< as written
  std::vector<NamelistEntry> entries;
  std::string file;
  int line = 0;  ///< line of `&name`
};

/// A whole namelist file.
struct Namelist {
  std::string source_name;
  int line_count = 0;  ///< number of lines of the text (for errors "at the end of the file")
  std::vector<NamelistGroup> groups;  ///< file order, duplicates kept
};

/// Result of a parse that recovers after syntax errors and goes on.
struct NamelistParse {
  Namelist namelist;               ///< everything that could be read
  std::vector<Diagnostic> errors;  ///< syntax errors in file order (empty on success)
};

/// Parses namelist text; source_name labels every location (normally the path).
/// After a syntax error it skips to the next `key =`, `/` or `&group` and continues.
NamelistParse parse_namelist_collect(std::string_view text, const std::string& source_name);

/// As parse_namelist_collect, but throws CaseError listing every syntax error.
Namelist parse_namelist(std::string_view text, const std::string& source_name);

/// "integer 3", "real 2.5", "logical .true.", "string 'abc'": for "found ..." messages.
std::string describe_value(const NamelistValue& v);

/// ASCII lowercase copy (namelist names are ASCII).
std::string to_lower_ascii(std::string_view s);

}  // namespace afloc::io

#include "io/namelist.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <system_error>

#include "io/utf8.hpp"

namespace afloc::io {

std::string to_lower_ascii(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string describe_value(const NamelistValue& v) {
  switch (v.kind) {
    case ValueKind::integer: return "integer " + v.text;
    case ValueKind::real: return "real " + v.text;
    case ValueKind::logical: return std::string("logical ") + (v.logical ? ".true." : ".false.");
    case ValueKind::string: return "string '" + v.text + "'";
  }
  return "value";
}

namespace {

// A byte shown in a message: printable ASCII as itself, anything else by its code, so that a
// NUL, a control character or half of a UTF-8 sequence never reaches the terminal raw.
std::string hex_byte(unsigned char c) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "0x%02X", static_cast<unsigned>(c));
  return buffer;
}

std::string describe_byte(unsigned char c) {
  if (c >= 0x20 && c < 0x7f) return std::string("character '") + static_cast<char>(c) + "'";
  if (c == 0) return "NUL byte (" + hex_byte(c) + "; is this a binary file?)";
  if (c < 0x20 || c == 0x7f) return "control byte " + hex_byte(c);
  return "non-ASCII byte " + hex_byte(c) + " (non-ASCII text is allowed only inside quotes)";
}

bool is_letter(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool is_name_char(char c) { return is_letter(c) || is_digit(c) || c == '_'; }

enum class Tok {
  name,         // identifier: a key, or T/F used as a logical
  value,        // number, logical or string literal (in Token::value)
  repeat,       // `N*` in front of a value
  equals,
  comma,
  slash,        // end of group
  group_start,  // `&name`
  bad,          // a lexical error, already reported
  end
};

struct Token {
  Tok kind = Tok::end;
  std::string text;  // as written (name spelling, literal text)
  int line = 0;
  NamelistValue value;  // for Tok::value
  long count = 0;       // for Tok::repeat
};

// Splits the text into tokens; lexical errors become Tok::bad tokens plus a diagnostic.
class Lexer {
 public:
  Lexer(std::string_view text, const std::string& file, std::vector<Diagnostic>& errors)
      : text_(text), file_(file), errors_(errors) {}

  std::vector<Token> run() {
    std::vector<Token> tokens;
    while (true) {
      skip_blanks_and_comments();
      if (pos_ >= text_.size()) break;
      tokens.push_back(next());
    }
    Token end;
    end.kind = Tok::end;
    end.line = std::max(1, line_count());  // the last line, not the one after a final newline
    tokens.push_back(end);
    return tokens;
  }

  int line_count() const {
    // A final line without '\n' still counts; an empty text has no lines.
    if (text_.empty()) return 0;
    return text_.back() == '\n' ? line_ - 1 : line_;
  }

 private:
  char peek(std::size_t ahead = 0) const {
    return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
  }

  void skip_blanks_and_comments() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++pos_;
      } else if (c == '!') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  Token bad(const std::string& text, const std::string& message) {
    if (errors_.size() <= kMaxDiagnostics) errors_.push_back(Diagnostic{file_, line_, "", "", message});
    Token t;
    t.kind = Tok::bad;
    t.text = text;
    t.line = line_;
    return t;
  }

  Token simple(Tok kind, std::size_t length) {
    Token t;
    t.kind = kind;
    t.text = std::string(text_.substr(pos_, length));
    t.line = line_;
    pos_ += length;
    return t;
  }

  Token value_token(NamelistValue v, std::string text) {
    Token t;
    t.kind = Tok::value;
    t.text = std::move(text);
    t.line = line_;
    v.file = file_;
    v.line = line_;
    t.value = std::move(v);
    return t;
  }

  std::string read_name() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && is_name_char(text_[pos_])) ++pos_;
    return std::string(text_.substr(start, pos_ - start));
  }

  Token next() {
    const char c = peek();
    switch (c) {
      case '=': return simple(Tok::equals, 1);
      case ',': return simple(Tok::comma, 1);
      case '/': return simple(Tok::slash, 1);
      case '&': {
        ++pos_;
        if (!is_letter(peek())) return bad("&", "expected a group name right after '&'");
        Token t;
        t.kind = Tok::group_start;
        t.line = line_;
        t.text = read_name();
        return t;
      }
      case '$': {
        ++pos_;
        read_name();
        return bad("$", "the '$group ... $end' form is not supported: write '&group ... /'");
      }
      case '\'':
      case '"': return string_literal(c);
      default: break;
    }
    if (c == '.' && is_letter(peek(1))) return dotted_logical();
    if (is_digit(c) || c == '.' || ((c == '+' || c == '-') && (is_digit(peek(1)) || peek(1) == '.')))
      return number();
    if (is_letter(c)) {
      Token t;
      t.kind = Tok::name;
      t.line = line_;
      t.text = read_name();
      return t;
    }
    ++pos_;
    const auto uc = static_cast<unsigned char>(c);
    return bad(uc >= 0x20 && uc < 0x7f ? std::string(1, c) : hex_byte(uc), "unexpected " + describe_byte(uc));
  }

  Token string_literal(char quote) {
    const int start_line = line_;
    std::string contents;
    ++pos_;
    while (true) {
      if (pos_ >= text_.size() || text_[pos_] == '\n') {
        // Strings may not span lines: an unclosed quote would otherwise swallow the rest of the file.
        line_ = start_line;
        return bad(std::string(1, quote), std::string("string opened with ") + quote +
                                              " is not closed on this line (expected " + quote + ")");
      }
      const char c = text_[pos_];
      const auto uc = static_cast<unsigned char>(c);
      if ((uc < 0x20 && c != '\t') || uc == 0x7f) {
        skip_rest_of_string(quote);
        return bad(std::string(1, quote), "string contains a " + describe_byte(uc) + ": strings hold printable text only");
      }
      const std::size_t length = utf8_sequence_length(text_, pos_);
      if (length == 0) {
        skip_rest_of_string(quote);
        return bad(std::string(1, quote),
                   "string is not valid UTF-8 (byte " + hex_byte(uc) + " does not begin a valid sequence)");
      }
      if (length > 1) {
        contents.append(text_.substr(pos_, length));
        pos_ += length;
        continue;
      }
      ++pos_;
      if (c == quote) {
        if (peek() == quote) {  // doubled quote: a literal quote character
          contents += quote;
          ++pos_;
          continue;
        }
        break;
      }
      contents += c;
    }
    NamelistValue v;
    v.kind = ValueKind::string;
    v.text = contents;
    return value_token(std::move(v), contents);
  }

  // After an error inside a string: on to its closing quote (or the end of the line).
  void skip_rest_of_string(char quote) {
    while (pos_ < text_.size() && text_[pos_] != '\n') {
      if (text_[pos_++] == quote) {
        if (peek() != quote) return;
        ++pos_;
      }
    }
  }

  Token dotted_logical() {
    const std::size_t start = pos_;
    ++pos_;
    const std::string word = to_lower_ascii(read_name());
    const bool closed = peek() == '.';
    if (closed) ++pos_;
    const std::string written(text_.substr(start, pos_ - start));
    if (!closed || (word != "true" && word != "false" && word != "t" && word != "f"))
      return bad(written, "expected a logical .true. or .false., found '" + written + "'");
    NamelistValue v;
    v.kind = ValueKind::logical;
    v.logical = word[0] == 't';
    v.text = written;
    return value_token(std::move(v), written);
  }

  Token number() {
    const std::size_t start = pos_;
    if (peek() == '+' || peek() == '-') ++pos_;
    std::size_t mantissa_digits = 0;
    bool is_real = false;
    while (is_digit(peek())) ++pos_, ++mantissa_digits;
    // `N*` (digits only, no sign) is a repeat count: `3*0.0`.
    if (peek() == '*' && mantissa_digits > 0 && is_digit(text_[start])) {
      const std::string digits(text_.substr(start, pos_ - start));
      ++pos_;
      long count = 0;
      const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), count);
      if (ec != std::errc() || count < 1 || count > static_cast<long>(kMaxValues))
        return bad(digits + "*", "repeat count '" + digits + "*' must be an integer in [1, " +
                                     std::to_string(kMaxValues) + "] (the most values a case may hold)");
      Token t;
      t.kind = Tok::repeat;
      t.text = digits + "*";
      t.line = line_;
      t.count = count;
      return t;
    }
    if (peek() == '.') {
      is_real = true;
      ++pos_;
      while (is_digit(peek())) ++pos_, ++mantissa_digits;
    }
    bool exponent_ok = true;
    const char e = peek();
    if (mantissa_digits > 0 && (e == 'e' || e == 'E' || e == 'd' || e == 'D')) {
      is_real = true;
      ++pos_;
      if (peek() == '+' || peek() == '-') ++pos_;
      exponent_ok = is_digit(peek());
      while (is_digit(peek())) ++pos_;
    }
    // A number glued to letters, dots or underscores (1.5.3, 2x, 1e) is a typo, not two tokens.
    const bool glued = is_name_char(peek()) || peek() == '.';
    while (is_name_char(peek()) || peek() == '.') ++pos_;
    const std::string written(text_.substr(start, pos_ - start));
    if (mantissa_digits == 0 || !exponent_ok || glued)
      return bad(written, "malformed number '" + written + "'");

    // from_chars wants no '+' sign and 'e' (not Fortran's 'd') as exponent letter.
    std::string normal = written;
    if (normal[0] == '+') normal.erase(0, 1);
    for (char& ch : normal)
      if (ch == 'd' || ch == 'D') ch = 'e';
    NamelistValue v;
    v.text = written;
    if (is_real) {
      Real x = 0;
      const auto [p, ec] = std::from_chars(normal.data(), normal.data() + normal.size(), x);
      if (ec == std::errc::result_out_of_range) {
        // from_chars reports underflow as out of range too; only overflow is a real problem.
        bool underflow = false;
        const std::size_t epos = normal.find_first_of("eE");
        if (epos != std::string::npos) underflow = normal.find('-', epos) != std::string::npos;
        if (!underflow) return bad(written, "real '" + written + "' is too large for double precision");
        x = 0;
      } else if (ec != std::errc() || p != normal.data() + normal.size()) {
        return bad(written, "malformed number '" + written + "'");
      }
      v.kind = ValueKind::real;
      v.real = x;
    } else {
      long n = 0;
      const auto [p, ec] = std::from_chars(normal.data(), normal.data() + normal.size(), n);
      if (ec == std::errc::result_out_of_range)
        return bad(written, "integer '" + written + "' is too large for a 64-bit integer (write it as a real, e.g. 1e20)");
      if (ec != std::errc() || p != normal.data() + normal.size())
        return bad(written, "malformed number '" + written + "'");
      v.kind = ValueKind::integer;
      v.integer = n;
      v.real = static_cast<Real>(n);
    }
    return value_token(std::move(v), written);
  }

  std::string_view text_;
  const std::string& file_;
  std::vector<Diagnostic>& errors_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

bool is_bare_logical(const std::string& name) {
  const std::string w = to_lower_ascii(name);
  return w == "t" || w == "f" || w == "true" || w == "false";
}

std::string describe_token(const Token& t) {
  switch (t.kind) {
    case Tok::name: return "'" + t.text + "'";
    case Tok::value: return describe_value(t.value);
    case Tok::repeat: return "'" + t.text + "'";
    case Tok::equals: return "'='";
    case Tok::comma: return "','";
    case Tok::slash: return "'/'";
    case Tok::group_start: return "'&" + t.text + "'";
    case Tok::bad: return "'" + t.text + "'";
    case Tok::end: return "the end of the file";
  }
  return "a token";
}

// Recursive-descent over the token list; on error, reports and resynchronises at the next
// `key =`, `/` or `&group`, so one typo does not hide the errors after it.
class Parser {
 public:
  Parser(std::vector<Token> tokens, const std::string& file, std::vector<Diagnostic>& errors)
      : tokens_(std::move(tokens)), file_(file), errors_(errors) {}

  std::vector<NamelistGroup> run() {
    std::vector<NamelistGroup> groups;
    while (cur().kind != Tok::end) {
      if (cur().kind == Tok::group_start) {
        groups.push_back(group());
        continue;
      }
      if (cur().kind != Tok::bad)
        error(cur().line, "", "", "expected '&group' to begin a namelist group, found " + describe_token(cur()));
      while (cur().kind != Tok::end && cur().kind != Tok::group_start) ++pos_;
    }
    return groups;
  }

 private:
  const Token& cur() const { return tokens_[pos_]; }
  const Token& ahead(std::size_t n) const {
    return tokens_[std::min(pos_ + n, tokens_.size() - 1)];
  }
  bool at_key() const { return cur().kind == Tok::name && ahead(1).kind == Tok::equals; }

  void error(int line, const std::string& group, const std::string& key, const std::string& message) {
    if (errors_.size() <= kMaxDiagnostics) errors_.push_back(Diagnostic{file_, line, group, key, message});
  }

  // Skip to a point where parsing can resume inside a group.
  void resync() {
    while (cur().kind != Tok::end && cur().kind != Tok::slash && cur().kind != Tok::group_start && !at_key())
      ++pos_;
  }

  NamelistGroup group() {
    NamelistGroup g;
    g.spelling = cur().text;
    g.name = to_lower_ascii(g.spelling);
    g.file = file_;
    g.line = cur().line;
    ++pos_;
    while (true) {
      const Token& t = cur();
      if (t.kind == Tok::slash) {
        ++pos_;
        return g;
      }
      if (t.kind == Tok::end || t.kind == Tok::group_start) {
        error(g.line, g.name, "",
              "group is not closed: expected '/' before " + describe_token(t) +
                  (t.kind == Tok::group_start ? " on line " + std::to_string(t.line) : std::string()));
        return g;  // a following group is still parsed
      }
      if (at_key()) {
        g.entries.push_back(entry(g.name));
        continue;
      }
      if (t.kind == Tok::name)
        error(t.line, g.name, t.text, "expected '=' after key '" + t.text + "', found " + describe_token(ahead(1)));
      else if (t.kind != Tok::bad)
        error(t.line, g.name, "", "expected a key name or '/', found " + describe_token(t));
      ++pos_;
      resync();
    }
  }

  NamelistEntry entry(const std::string& group_name) {
    NamelistEntry e;
    e.spelling = cur().text;
    e.key = to_lower_ascii(e.spelling);
    e.file = file_;
    e.line = cur().line;
    pos_ += 2;  // name and '='
    bool need_value = true;  // right after '=' or after a comma
    while (true) {
      const Token& t = cur();
      if (t.kind == Tok::value || (t.kind == Tok::name && !at_key()) || t.kind == Tok::repeat) {
        long count = 1;
        if (t.kind == Tok::repeat) {
          count = t.count;
          ++pos_;
          const Token& v = cur();
          if (v.kind != Tok::value && !(v.kind == Tok::name && is_bare_logical(v.text) && !at_key())) {
            error(v.line, group_name, e.spelling,
                  "expected a value right after the repeat count '" + t.text + "', found " + describe_token(v));
            e.malformed = true;
            resync();
            return e;
          }
        }
        std::optional<NamelistValue> v = literal(group_name, e);
        ++pos_;
        if (v && total_values_ + static_cast<std::size_t>(count) > kMaxValues) {
          error(t.line, group_name, e.spelling,
                "more than " + std::to_string(kMaxValues) + " values in the case (the most a case may hold)");
          e.malformed = true;
          resync();
          return e;
        }
        if (v) {
          total_values_ += static_cast<std::size_t>(count);
          for (long i = 0; i < count; ++i) e.values.push_back(*v);
        }
        need_value = false;
        if (cur().kind == Tok::comma) {
          ++pos_;
          // `key = 1, key2 = 2` and `key = 1, /`: a comma may end the list.
          need_value = !(at_key() || cur().kind == Tok::slash);
        }
        continue;
      }
      if (t.kind == Tok::bad) {  // already reported by the lexer; counts as the missing value
        e.malformed = true;
        need_value = false;
        ++pos_;
        if (cur().kind == Tok::comma) ++pos_;
        continue;
      }
      if (need_value || (e.values.empty() && !e.malformed)) {
        error(t.line, group_name, e.spelling,
              (e.values.empty() ? "expected a value after '=', found " : "expected a value after ',', found ") +
                  describe_token(t));
        e.malformed = true;
        if (t.kind == Tok::comma) ++pos_;
        resync();
      }
      return e;
    }
  }

  // The current token as a literal; a bare word other than T/F is reported (strings need quotes).
  std::optional<NamelistValue> literal(const std::string& group_name, NamelistEntry& e) {
    const Token& t = cur();
    if (t.kind == Tok::value) return t.value;
    if (is_bare_logical(t.text)) {
      NamelistValue v;
      v.kind = ValueKind::logical;
      v.logical = std::tolower(static_cast<unsigned char>(t.text[0])) == 't';
      v.text = t.text;
      v.file = file_;
      v.line = t.line;
      return v;
    }
    const std::string word = to_lower_ascii(t.text);
    if (word == "nan" || word == "inf" || word == "infinity")
      error(t.line, group_name, e.spelling,
            "'" + t.text + "' is not a finite number: every real in a case is finite (write e.g. 1e30 for a huge value)");
    else
      error(t.line, group_name, e.spelling,
            "unquoted text '" + t.text + "': strings must be quoted, e.g. '" + t.text + "'");
    e.malformed = true;
    return std::nullopt;
  }

  std::vector<Token> tokens_;
  const std::string& file_;
  std::vector<Diagnostic>& errors_;
  std::size_t pos_ = 0;
  std::size_t total_values_ = 0;  // values of every key so far, repeat counts expanded
};

}  // namespace

NamelistParse parse_namelist_collect(std::string_view text, const std::string& source_name) {
  NamelistParse result;
  result.namelist.source_name = source_name;
  if (text.size() > kMaxCaseBytes) {
    result.errors.push_back(Diagnostic{source_name, 0, "", "",
                                       "the case is " + std::to_string(text.size()) + " bytes long, more than the " +
                                           std::to_string(kMaxCaseBytes) + " bytes a case file may have"});
    return result;
  }
  // A UTF-8 byte-order mark (as some editors write) is not part of the text.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  Lexer lexer(text, source_name, result.errors);
  std::vector<Token> tokens = lexer.run();
  result.namelist.line_count = lexer.line_count();
  std::vector<Diagnostic> parse_errors;
  Parser parser(std::move(tokens), source_name, parse_errors);
  result.namelist.groups = parser.run();
  // Lexer errors come first in the vector; merge both lists back into file order.
  result.errors.insert(result.errors.end(), parse_errors.begin(), parse_errors.end());
  std::stable_sort(result.errors.begin(), result.errors.end(),
                   [](const Diagnostic& a, const Diagnostic& b) { return a.line < b.line; });
  return result;
}

Namelist parse_namelist(std::string_view text, const std::string& source_name) {
  NamelistParse result = parse_namelist_collect(text, source_name);
  if (!result.errors.empty()) throw CaseError(std::move(result.errors));
  return std::move(result.namelist);
}

}  // namespace afloc::io

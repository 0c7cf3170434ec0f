#include "io/case_schema.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "io/namelist.hpp"
#include "io/number_format.hpp"

namespace afloc::io {

// ---------------------------------------------------------------------------------------------
// Helpers for messages
namespace {

bool valid_name(const std::string& s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; });
}

// Items joined by sep, each between prefix and suffix ("'a', 'b'" or "&a, &b").
std::string join(const std::vector<std::string>& items, const std::string& sep, const std::string& prefix = "",
                 const std::string& suffix = "") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += sep;
    out += prefix + items[i] + suffix;
  }
  return out;
}

// The closest name for a "did you mean" hint, or "" when nothing is close enough to help.
// A name that is a declared key minus its unit suffix (spring_constant for
// spring_constant_N_per_m) is the most common slip, so a prefix match wins outright.
std::string closest(const std::string& wrong, const std::vector<std::string>& candidates) {
  const std::string w = to_lower_ascii(wrong);
  for (const std::string& c : candidates) {
    const std::string lc = to_lower_ascii(c);
    if (lc.size() > w.size() && lc.compare(0, w.size(), w) == 0 && lc[w.size()] == '_') return c;
  }
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(w, to_lower_ascii(c));
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  // More than about half the letters changed is a different word, not a typo.
  const std::size_t limit = std::max<std::size_t>(2, std::max(w.size(), best.size()) / 2);
  return best_distance <= limit ? best : std::string();
}

std::string with_unit(const std::string& number, const std::string& unit) {
  return unit.empty() ? number : number + " " + unit;
}

// "> 0 m", "in [0, 1] m", "<= 5": the allowed interval in words.
std::string describe_range(const Range& r, const std::string& unit) {
  if (r.min && r.max)
    return with_unit(std::string("in ") + (r.min_inclusive ? "[" : "(") + format_real(*r.min) + ", " +
                         format_real(*r.max) + (r.max_inclusive ? "]" : ")"),
                     unit);
  if (r.min) return with_unit(std::string(r.min_inclusive ? ">= " : "> ") + format_real(*r.min), unit);
  if (r.max) return with_unit(std::string(r.max_inclusive ? "<= " : "< ") + format_real(*r.max), unit);
  return "any value";
}

std::string describe_int_range(std::optional<long> lo, std::optional<long> hi) {
  if (lo && hi) return "in [" + std::to_string(*lo) + ", " + std::to_string(*hi) + "]";
  if (lo) return ">= " + std::to_string(*lo);
  if (hi) return "<= " + std::to_string(*hi);
  return "any integer";
}

bool in_range(Real x, const Range& r) {
  if (r.min && (r.min_inclusive ? x < *r.min : x <= *r.min)) return false;
  if (r.max && (r.max_inclusive ? x > *r.max : x >= *r.max)) return false;
  return true;
}

std::string kind_name(KeyKind k) {
  switch (k) {
    case KeyKind::real: return "real";
    case KeyKind::integer: return "integer";
    case KeyKind::logical: return "logical";
    case KeyKind::choice: return "choice";
    case KeyKind::string: return "string";
    case KeyKind::real_array: return "real array";
  }
  return "?";
}

// Namelist literal text of a value; reals always show a '.' or exponent so they read as reals.
std::string real_literal(Real x) {
  std::string s = format_real(x);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // 'n': inf / nan stay as they are
  return s;
}

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    out += c;
    if (c == '\'') out += '\'';  // a doubled quote is a literal quote in namelist strings
  }
  return out + "'";
}

std::string value_literal(const KeyValue& v) {
  struct Visitor {
    std::string operator()(Real x) const { return real_literal(x); }
    std::string operator()(long n) const { return std::to_string(n); }
    std::string operator()(bool b) const { return b ? ".true." : ".false."; }
    std::string operator()(const std::string& s) const { return quoted(s); }
    std::string operator()(const std::vector<Real>& a) const {
      std::string out;
      for (std::size_t i = 0; i < a.size(); ++i) out += (i ? ", " : "") + real_literal(a[i]);
      return out;
    }
  };
  return std::visit(Visitor{}, v);
}

}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // One row of the Wagner-Fischer table at a time.
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// ---------------------------------------------------------------------------------------------
// Schema
GroupSpec& GroupSpec::defaults_when_absent() {
  if (required_) throw std::logic_error("CaseSchema: &" + name_ + " is required: it is never absent");
  for (const KeySpec& k : keys_)
    if (!k.default_value) throw std::logic_error("CaseSchema: &" + name_ + " " + k.name + " has no default");
  defaults_when_absent_ = true;
  return *this;
}

GroupSpec::GroupSpec(std::string name, std::string doc, bool required)
    : name_(to_lower_ascii(name)), doc_(std::move(doc)), required_(required) {
  if (!valid_name(name_)) throw std::logic_error("CaseSchema: invalid group name '" + name + "'");
}

int GroupSpec::find(std::string_view key) const {
  const std::string k = to_lower_ascii(key);
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (to_lower_ascii(keys_[i].name) == k) return static_cast<int>(i);
  return -1;
}

GroupSpec& GroupSpec::add(KeySpec spec) {
  const std::string where = "CaseSchema: &" + name_ + " " + spec.name + ": ";
  if (!valid_name(spec.name)) throw std::logic_error(where + "invalid key name");
  if (find(spec.name) >= 0) throw std::logic_error(where + "key declared twice");
  keys_.push_back(std::move(spec));
  return *this;
}

GroupSpec& GroupSpec::real(const std::string& key, std::optional<Real> default_value, Range range,
                           const std::string& unit, const std::string& doc) {
  KeySpec s{key, KeyKind::real, std::nullopt, range, {}, {}, {}, {}, unit, doc};
  if (default_value) {
    if (!in_range(*default_value, range))
      throw std::logic_error("CaseSchema: &" + name_ + " " + key + ": default outside its range");
    s.default_value = *default_value;
  }
  return add(std::move(s));
}

GroupSpec& GroupSpec::integer(const std::string& key, std::optional<long> default_value, std::optional<long> min,
                              std::optional<long> max, const std::string& doc) {
  KeySpec s{key, KeyKind::integer, std::nullopt, {}, min, max, {}, {}, "", doc};
  if (default_value) {
    if ((min && *default_value < *min) || (max && *default_value > *max))
      throw std::logic_error("CaseSchema: &" + name_ + " " + key + ": default outside its range");
    s.default_value = *default_value;
  }
  return add(std::move(s));
}

GroupSpec& GroupSpec::logical(const std::string& key, std::optional<bool> default_value, const std::string& doc) {
  KeySpec s{key, KeyKind::logical, std::nullopt, {}, {}, {}, {}, {}, "", doc};
  if (default_value) s.default_value = *default_value;
  return add(std::move(s));
}

GroupSpec& GroupSpec::choice(const std::string& key, std::optional<std::string> default_value,
                             std::vector<std::string> choices, const std::string& doc) {
  if (choices.empty()) throw std::logic_error("CaseSchema: &" + name_ + " " + key + ": no choices");
  KeySpec s{key, KeyKind::choice, std::nullopt, {}, {}, {}, std::move(choices), {}, "", doc};
  if (default_value) {
    if (std::find(s.choices.begin(), s.choices.end(), *default_value) == s.choices.end())
      throw std::logic_error("CaseSchema: &" + name_ + " " + key + ": default is not one of the choices");
    s.default_value = *default_value;
  }
  return add(std::move(s));
}

GroupSpec& GroupSpec::string(const std::string& key, std::optional<std::string> default_value,
                             const std::string& doc) {
  KeySpec s{key, KeyKind::string, std::nullopt, {}, {}, {}, {}, {}, "", doc};
  if (default_value) {
    if (default_value->find('\n') != std::string::npos)
      throw std::logic_error("CaseSchema: &" + name_ + " " + key + ": default contains a newline");
    s.default_value = *default_value;
  }
  return add(std::move(s));
}

GroupSpec& GroupSpec::real_array(const std::string& key, std::optional<std::vector<Real>> default_value,
                                 std::optional<std::size_t> exact_size, Range element_range, const std::string& unit,
                                 const std::string& doc) {
  KeySpec s{key, KeyKind::real_array, std::nullopt, element_range, {}, {}, {}, exact_size, unit, doc};
  if (default_value) {
    // An empty list cannot be written in namelist syntax, so it could not be re-read from print_resolved.
    if (default_value->empty() || (exact_size && default_value->size() != *exact_size) ||
        !std::all_of(default_value->begin(), default_value->end(),
                     [&](Real x) { return in_range(x, element_range); }))
      throw std::logic_error("CaseSchema: &" + name_ + " " + key + ": default breaks its size or range");
    s.default_value = *default_value;
  }
  return add(std::move(s));
}

GroupSpec& CaseSchema::group(const std::string& name, const std::string& doc, bool required) {
  if (find(name) >= 0) throw std::logic_error("CaseSchema: group '&" + name + "' declared twice");
  groups_.emplace_back(name, doc, required);
  return groups_.back();
}

int CaseSchema::find(std::string_view name) const {
  const std::string n = to_lower_ascii(name);
  for (std::size_t i = 0; i < groups_.size(); ++i)
    if (groups_[i].name() == n) return static_cast<int>(i);
  return -1;
}

void CaseSchema::print_reference(std::ostream& os) const {
  for (const GroupSpec& g : groups_) {
    os << "### &" << g.name()
       << (g.required()                     ? " (required)"
           : g.takes_defaults_when_absent() ? " (optional: absent => every key at its default)"
                                            : " (optional: absent => module off)")
       << "\n\n"
       << g.doc() << "\n\n"
       << "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
    for (const KeySpec& k : g.keys()) {
      std::string allowed;
      switch (k.kind) {
        case KeyKind::real: allowed = describe_range(k.range, ""); break;
        case KeyKind::integer: allowed = describe_int_range(k.integer_min, k.integer_max); break;
        case KeyKind::choice: allowed = join(k.choices, ", ", "'", "'"); break;
        case KeyKind::real_array:
          allowed = (k.exact_size ? std::to_string(*k.exact_size) + " values, " : std::string()) +
                    "each " + describe_range(k.range, "");
          break;
        default: break;
      }
      os << "| `" << k.name << "` | " << kind_name(k.kind) << " | " << (k.unit.empty() ? "-" : k.unit) << " | ";
      if (k.default_value)
        os << '`' << value_literal(*k.default_value) << '`';
      else
        os << "required";
      os << " | " << allowed << " | " << k.doc << " |\n";
    }
    os << "\n";
  }
}

// ---------------------------------------------------------------------------------------------
// Checking one entry against its KeySpec
namespace {

class Checker {
 public:
  Checker(const std::string& file, std::vector<Diagnostic>& errors) : file_(file), errors_(errors) {}

  // Beyond a few times the reported number the rest would be dropped anyway (memory stays bounded).
  void error(int line, const std::string& group, const std::string& key, const std::string& message) {
    if (errors_.size() <= 4 * kMaxDiagnostics) errors_.push_back(Diagnostic{file_, line, group, key, message});
  }

  // The value for spec, or nullopt after reporting why the entry does not fit.
  std::optional<KeyValue> convert(const std::string& group, const KeySpec& spec, const NamelistEntry& e) {
    const std::vector<NamelistValue>& vs = e.values;
    auto err = [&](const std::string& message) {
      error(e.line, group, spec.name, message);
      return std::optional<KeyValue>();
    };
    if (spec.kind != KeyKind::real_array && vs.size() != 1)
      return err("expected one value, found " + std::to_string(vs.size()));
    const std::string unit_note = spec.unit.empty() ? "" : " [" + spec.unit + "]";
    switch (spec.kind) {
      case KeyKind::real: {
        const NamelistValue& v = vs[0];
        if (v.kind != ValueKind::real && v.kind != ValueKind::integer)
          return err("expected a real number" + unit_note + ", found " + describe_value(v));
        if (!in_range(v.real, spec.range))
          return err("value " + with_unit(v.text, spec.unit) + " is out of range: must be " +
                     describe_range(spec.range, spec.unit));
        return KeyValue(v.real);
      }
      case KeyKind::integer: {
        const NamelistValue& v = vs[0];
        long n = 0;
        if (v.kind == ValueKind::integer) {
          n = v.integer;
        } else if (v.kind == ValueKind::real && std::floor(v.real) == v.real && std::abs(v.real) < 9.2e18) {
          n = static_cast<long>(v.real);  // 1e3 or 1000.0: a whole number written as a real
        } else {
          return err("expected an integer, found " + describe_value(v));
        }
        if ((spec.integer_min && n < *spec.integer_min) || (spec.integer_max && n > *spec.integer_max))
          return err("value " + v.text + " is out of range: must be " +
                     describe_int_range(spec.integer_min, spec.integer_max));
        return KeyValue(n);
      }
      case KeyKind::logical: {
        const NamelistValue& v = vs[0];
        if (v.kind != ValueKind::logical) return err("expected .true. or .false., found " + describe_value(v));
        return KeyValue(v.logical);
      }
      case KeyKind::choice: {
        const NamelistValue& v = vs[0];
        const std::string choices = join(spec.choices, ", ", "'", "'");
        if (v.kind != ValueKind::string)
          return err("expected one of " + choices + " (a quoted string), found " + describe_value(v));
        const std::string lv = to_lower_ascii(v.text);
        for (const std::string& c : spec.choices)
          if (to_lower_ascii(c) == lv) return KeyValue(c);
        const std::string hint = closest(v.text, spec.choices);
        return err("'" + v.text + "' is not one of the choices: " + choices +
                   (hint.empty() ? std::string() : "; did you mean '" + hint + "'?"));
      }
      case KeyKind::string: {
        const NamelistValue& v = vs[0];
        if (v.kind != ValueKind::string) return err("expected a quoted string, found " + describe_value(v));
        return KeyValue(v.text);
      }
      case KeyKind::real_array: {
        std::vector<Real> out;
        out.reserve(vs.size());
        bool ok = true;
        for (std::size_t i = 0; i < vs.size(); ++i) {
          const NamelistValue& v = vs[i];
          if (v.kind != ValueKind::real && v.kind != ValueKind::integer) {
            error(v.line, group, spec.name,
                  "element " + std::to_string(i + 1) + ": expected a real number" + unit_note + ", found " +
                      describe_value(v));
            ok = false;
          } else if (!in_range(v.real, spec.range)) {
            error(v.line, group, spec.name,
                  "element " + std::to_string(i + 1) + " (value " + with_unit(v.text, spec.unit) +
                      ") is out of range: must be " + describe_range(spec.range, spec.unit));
            ok = false;
          }
          out.push_back(v.real);
        }
        if (spec.exact_size && vs.size() != *spec.exact_size) {
          error(e.line, group, spec.name,
                "expected " + std::to_string(*spec.exact_size) + " values, found " + std::to_string(vs.size()));
          ok = false;
        }
        if (!ok) return std::nullopt;
        return KeyValue(std::move(out));
      }
    }
    return std::nullopt;
  }

 private:
  const std::string& file_;
  std::vector<Diagnostic>& errors_;
};

std::string requirement_note(const KeySpec& spec) {
  std::string note = kind_name(spec.kind);
  if (!spec.unit.empty()) note += " [" + spec.unit + "]";
  if (spec.kind == KeyKind::choice) note += ", one of " + join(spec.choices, ", ", "'", "'");
  return note + ": " + spec.doc;
}

}  // namespace

Case parse_case(std::string_view text, const std::string& source_name, const CaseSchema& schema) {
  return parse_case(text, source_name, std::make_shared<const CaseSchema>(schema));
}

Case parse_case(std::string_view text, const std::string& source_name, std::shared_ptr<const CaseSchema> schema) {
  NamelistParse parsed = parse_namelist_collect(text, source_name);
  // A text beyond the size limit is not parsed at all: its one error says so, nothing else.
  if (text.size() > kMaxCaseBytes) throw CaseError(std::move(parsed.errors));
  std::vector<Diagnostic> errors = std::move(parsed.errors);
  Checker check(source_name, errors);

  Case c;
  c.source_name_ = source_name;
  c.schema_ = std::move(schema);
  const auto& specs = c.schema_->groups();
  c.groups_.resize(specs.size());

  std::vector<std::string> group_names;
  for (const GroupSpec& g : specs) group_names.push_back(g.name());

  for (const NamelistGroup& ng : parsed.namelist.groups) {
    const int gi = c.schema_->find(ng.name);
    if (gi < 0) {
      const std::string hint = closest(ng.name, group_names);
      check.error(ng.line, ng.spelling, "",
                  "unknown group" + (hint.empty() ? "; valid groups: " + join(group_names, ", ", "&")
                                                  : "; did you mean '&" + hint + "'?"));
      continue;
    }
    const GroupSpec& gs = specs[gi];
    Case::GroupState& state = c.groups_[gi];
    if (state.present) {
      check.error(ng.line, gs.name(), "", "group given twice (first at line " + std::to_string(state.line) + ")");
      continue;
    }
    state.present = true;
    state.line = ng.line;
    state.slots.resize(gs.keys().size());
    std::vector<std::string> key_names;
    for (const KeySpec& k : gs.keys()) key_names.push_back(k.name);

    for (const NamelistEntry& e : ng.entries) {
      const int ki = gs.find(e.key);
      if (ki < 0) {
        const std::string hint = closest(e.spelling, key_names);
        check.error(e.line, gs.name(), e.spelling,
                    "unknown key" + (hint.empty() ? (key_names.empty() ? std::string("; the group has no keys")
                                                                       : "; keys of this group: " + join(key_names, ", "))
                                                  : "; did you mean '" + hint + "'?"));
        continue;
      }
      const KeySpec& ks = gs.keys()[ki];
      Case::Slot& slot = state.slots[ki];
      if (slot.given) {
        check.error(e.line, gs.name(), ks.name,
                    "key given twice (first at line " + std::to_string(slot.line) + ", again at line " +
                        std::to_string(e.line) + ")");
        continue;
      }
      slot.given = true;
      slot.line = e.line;
      if (e.malformed) continue;  // the syntax error is reported already; its values are incomplete
      if (std::optional<KeyValue> v = check.convert(gs.name(), ks, e)) slot.value = std::move(*v);
    }
  }

  // Fill defaults; report what is required but missing.
  for (std::size_t gi = 0; gi < specs.size(); ++gi) {
    const GroupSpec& gs = specs[gi];
    Case::GroupState& state = c.groups_[gi];
    if (!state.present) {
      // No line belongs to an absent group: point at the end of the file, where it would be added.
      if (gs.required())
        check.error(std::max(1, parsed.namelist.line_count), gs.name(), "",
                    "required group is missing (" + gs.doc() + ")");
      continue;
    }
    for (std::size_t ki = 0; ki < gs.keys().size(); ++ki) {
      const KeySpec& ks = gs.keys()[ki];
      Case::Slot& slot = state.slots[ki];
      if (slot.given) continue;
      if (ks.default_value)
        slot.value = *ks.default_value;
      else
        check.error(state.line, gs.name(), ks.name, "required key is missing (" + requirement_note(ks) + ")");
    }
  }

  if (!errors.empty()) {
    std::stable_sort(errors.begin(), errors.end(),
                     [](const Diagnostic& a, const Diagnostic& b) { return a.line < b.line; });
    if (errors.size() > kMaxDiagnostics) {
      errors.resize(kMaxDiagnostics);
      errors.push_back(Diagnostic{source_name, errors.back().line, "", "",
                                  "more errors follow; the first " + std::to_string(kMaxDiagnostics) +
                                      " are listed: fix them and check again"});
    }
    throw CaseError(std::move(errors));
  }
  return c;
}

Case load_case(const std::string& path, const CaseSchema& schema) {
  auto fail = [&](const std::string& why) { throw CaseError({Diagnostic{path, 0, "", "", why}}); };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail("is a folder, not a case file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) fail(std::string("cannot open the case file: ") + std::strerror(errno));
  // Read at most one byte more than a case may have: a huge file is refused, not loaded.
  std::string text;
  char buffer[65536];
  std::size_t n = 0;
  while (text.size() <= kMaxCaseBytes && (n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
  const bool read_error = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (read_error) fail(std::string("error while reading the case file: ") + std::strerror(err));
  if (text.size() > kMaxCaseBytes)
    fail("the file is longer than the " + std::to_string(kMaxCaseBytes) + " bytes a case file may have");
  return parse_case(text, path, schema);
}

// ---------------------------------------------------------------------------------------------
// Case
std::pair<int, int> Case::locate(const char* caller, const std::string& group, const std::string& key) const {
  const int gi = schema_ ? schema_->find(group) : -1;
  if (gi < 0) throw std::logic_error(std::string("Case::") + caller + ": no group '&" + group + "' in the schema");
  const int ki = schema_->groups()[gi].find(key);
  if (ki < 0)
    throw std::logic_error(std::string("Case::") + caller + ": no key '" + key + "' in group '&" + group +
                           "' of the schema");
  return {gi, ki};
}

const Case::Slot& Case::slot(const char* caller, const std::string& group, const std::string& key, KeyKind kind,
                             KeyKind alt) const {
  const auto [gi, ki] = locate(caller, group, key);
  const KeySpec& spec = schema_->groups()[gi].keys()[ki];
  if (spec.kind != kind && spec.kind != alt)
    throw std::logic_error(std::string("Case::") + caller + ": &" + group + " " + key + " is a " +
                           kind_name(spec.kind) + " key");
  const GroupState& g = groups_[gi];
  if (!g.present)
    throw std::logic_error(std::string("Case::") + caller + ": group '&" + group +
                           "' is absent (module off); check has() first");
  return g.slots[ki];
}

bool Case::has(const std::string& group) const {
  const int gi = schema_ ? schema_->find(group) : -1;
  if (gi < 0) throw std::logic_error("Case::has: no group '&" + group + "' in the schema");
  return groups_[gi].present;
}

bool Case::given(const std::string& group, const std::string& key) const {
  const auto [gi, ki] = locate("given", group, key);
  return groups_[gi].present && groups_[gi].slots[ki].given;
}

int Case::line(const std::string& group, const std::string& key) const {
  const auto [gi, ki] = locate("line", group, key);
  return groups_[gi].present ? groups_[gi].slots[ki].line : 0;
}

Real Case::real(const std::string& group, const std::string& key) const {
  return std::get<Real>(slot("real", group, key, KeyKind::real, KeyKind::real).value);
}
long Case::integer(const std::string& group, const std::string& key) const {
  return std::get<long>(slot("integer", group, key, KeyKind::integer, KeyKind::integer).value);
}
bool Case::logical(const std::string& group, const std::string& key) const {
  return std::get<bool>(slot("logical", group, key, KeyKind::logical, KeyKind::logical).value);
}
const std::string& Case::string(const std::string& group, const std::string& key) const {
  return std::get<std::string>(slot("string", group, key, KeyKind::string, KeyKind::choice).value);
}
std::vector<Real> Case::real_array(const std::string& group, const std::string& key) const {
  return std::get<std::vector<Real>>(slot("real_array", group, key, KeyKind::real_array, KeyKind::real_array).value);
}

Diagnostic Case::diagnostic(const std::string& group, const std::string& key, const std::string& message) const {
  const auto [gi, ki] = locate("diagnostic", group, key);
  const GroupState& g = groups_[gi];
  const int at = g.present ? (g.slots[ki].line > 0 ? g.slots[ki].line : g.line) : 0;
  return Diagnostic{source_name_, at, schema_->groups()[gi].name(), schema_->groups()[gi].keys()[ki].name, message};
}

void Case::fail(const std::string& group, const std::string& key, const std::string& message) const {
  throw CaseError({diagnostic(group, key, message)});
}

void Case::print_resolved(std::ostream& os) const {
  os << "! Resolved case (every key, defaults filled in) from " << source_name_ << "\n";
  if (!schema_) return;
  const auto& specs = schema_->groups();
  for (std::size_t gi = 0; gi < specs.size(); ++gi) {
    const GroupSpec& gs = specs[gi];
    const GroupState& g = groups_[gi];
    os << "\n";
    if (!g.present) {
      if (gs.takes_defaults_when_absent())
        os << "! &" << gs.name() << ": not in the case, every key at its default: " << gs.doc() << "\n";
      else
        os << "! &" << gs.name() << ": module off (optional group not in the case): " << gs.doc() << "\n";
      continue;
    }
    os << "&" << gs.name() << "  ! " << gs.doc() << "\n";
    std::vector<std::string> assignments;
    std::size_t width = 0;
    for (std::size_t ki = 0; ki < gs.keys().size(); ++ki) {
      assignments.push_back("  " + gs.keys()[ki].name + " = " + value_literal(g.slots[ki].value));
      width = std::max(width, assignments.back().size());
    }
    for (std::size_t ki = 0; ki < gs.keys().size(); ++ki) {
      const KeySpec& ks = gs.keys()[ki];
      std::string comment = "! [" + (ks.unit.empty() ? std::string("-") : ks.unit) + "] " + ks.doc;
      if (ks.kind == KeyKind::choice) comment += "; one of " + join(ks.choices, ", ");
      if (!g.slots[ki].given) comment += " (default)";
      os << assignments[ki] << std::string(width - assignments[ki].size() + 2, ' ') << comment << "\n";
    }
    os << "/\n";
  }
}

std::string Case::resolved_text() const {
  std::ostringstream os;
  print_resolved(os);
  return os.str();
}

std::string Case::canonical_text(const std::vector<std::pair<std::string, std::string>>& skip) const {
  std::string out;
  if (!schema_) return out;
  const auto& specs = schema_->groups();
  for (std::size_t gi = 0; gi < specs.size(); ++gi) {
    const GroupSpec& gs = specs[gi];
    const GroupState& g = groups_[gi];
    if (!g.present) {
      out += "&" + gs.name() + " off\n";
      continue;
    }
    for (std::size_t ki = 0; ki < gs.keys().size(); ++ki) {
      const std::string& key = gs.keys()[ki].name;
      const bool skipped = std::any_of(skip.begin(), skip.end(), [&](const auto& k) {
        return to_lower_ascii(k.first) == gs.name() && to_lower_ascii(k.second) == to_lower_ascii(key);
      });
      if (!skipped) out += "&" + gs.name() + " " + key + " = " + value_literal(g.slots[ki].value) + "\n";
    }
  }
  return out;
}

bool operator==(const Case& a, const Case& b) {
  if (a.groups_.size() != b.groups_.size()) return false;
  for (std::size_t gi = 0; gi < a.groups_.size(); ++gi) {
    const Case::GroupState& ga = a.groups_[gi];
    const Case::GroupState& gb = b.groups_[gi];
    if (ga.present != gb.present) return false;
    if (!ga.present) continue;
    if (ga.slots.size() != gb.slots.size()) return false;
    for (std::size_t ki = 0; ki < ga.slots.size(); ++ki)
      if (!(ga.slots[ki].value == gb.slots[ki].value)) return false;
  }
  // Same group layout is not enough if the schemas differ in names: compare them too.
  if (a.schema_ && b.schema_) {
    const auto& sa = a.schema_->groups();
    const auto& sb = b.schema_->groups();
    for (std::size_t gi = 0; gi < sa.size(); ++gi) {
      if (sa[gi].name() != sb[gi].name() || sa[gi].keys().size() != sb[gi].keys().size()) return false;
      for (std::size_t ki = 0; ki < sa[gi].keys().size(); ++ki)
        if (sa[gi].keys()[ki].name != sb[gi].keys()[ki].name) return false;
    }
  }
  return true;
}

}  // namespace afloc::io

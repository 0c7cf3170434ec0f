#pragma once
// Case schema and resolved case.
// The schema declares every group (one per module) and key the code understands, with type,
// default, allowed range, unit and one line of documentation. parse_case checks a namelist file
// against it, collects every problem with its file:line, and returns a Case in which every key
// has a value (defaults filled in). A required group must be present; an optional group that is
// absent switches its module off. Key names carry their unit (diameter_m); matching is
// case-insensitive, messages and print_resolved use the spelling given in the schema.
#include <deque>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/real.hpp"
#include "io/diagnostic.hpp"

namespace afloc::io {

/// Allowed interval of a real value; an unset bound is unbounded.
struct Range {
  std::optional<Real> min, max;
  bool min_inclusive = true, max_inclusive = true;
};

/// Type of a key.
enum class KeyKind { real, integer, logical, choice, string, real_array };

/// A value of any key type: Real, long, bool, std::string (string and choice), std::vector<Real>.
using KeyValue = std::variant<Real, long, bool, std::string, std::vector<Real>>;

/// Declaration of one key.
struct KeySpec {
  std::string name;  ///< as declared (used in messages and output); matched case-insensitively
  KeyKind kind = KeyKind::real;
  std::optional<KeyValue> default_value;   ///< nullopt: required when the group is present
  Range range;                             ///< real, and each element of real_array
  std::optional<long> integer_min, integer_max;  ///< integer bounds (inclusive)
  std::vector<std::string> choices;        ///< choice
  std::optional<std::size_t> exact_size;   ///< real_array length, if fixed
  std::string unit;                        ///< real / real_array unit ("m", "N/m"); "" for dimensionless
  std::string doc;                         ///< one line
};

/// Declaration of one group; the add functions return *this to chain.
/// Declaring a key twice, or a default that breaks its own range or choices, throws std::logic_error.
class GroupSpec {
 public:
  /// Use CaseSchema::group to make one.
  GroupSpec(std::string name, std::string doc, bool required);

  // nullopt default => required when the group is present
  /// A real key with its allowed range and unit.
  GroupSpec& real(const std::string& key, std::optional<Real> default_value, Range range, const std::string& unit,
                  const std::string& doc);
  /// An integer key with inclusive bounds.
  GroupSpec& integer(const std::string& key, std::optional<long> default_value, std::optional<long> min,
                     std::optional<long> max, const std::string& doc);
  /// A logical key.
  GroupSpec& logical(const std::string& key, std::optional<bool> default_value, const std::string& doc);
  /// A quoted string that must be one of choices (matched case-insensitively, stored as declared).
  GroupSpec& choice(const std::string& key, std::optional<std::string> default_value, std::vector<std::string> choices,
                    const std::string& doc);
  /// A free quoted string.
  GroupSpec& string(const std::string& key, std::optional<std::string> default_value, const std::string& doc);
  /// A list of reals, optionally of a fixed length, each element within element_range.
  GroupSpec& real_array(const std::string& key, std::optional<std::vector<Real>> default_value,
                        std::optional<std::size_t> exact_size, Range element_range, const std::string& unit,
                        const std::string& doc);

  /// An optional group whose absence does not switch a module off: left out, every key takes
  /// its default (the code reading the case fills it from the schema; docs and the resolved
  /// case say so). Throws std::logic_error on a required group or a key without a default.
  GroupSpec& defaults_when_absent();
  bool takes_defaults_when_absent() const { return defaults_when_absent_; }  ///< see defaults_when_absent()

  const std::string& name() const { return name_; }  ///< lowercased group name
  const std::string& doc() const { return doc_; }    ///< one line on what the module does
  bool required() const { return required_; }        ///< must be present in every case
  const std::vector<KeySpec>& keys() const { return keys_; }  ///< in declaration order
  /// Index into keys() of key (case-insensitive), or -1.
  int find(std::string_view key) const;

 private:
  GroupSpec& add(KeySpec spec);

  std::string name_, doc_;
  bool required_ = false;
  bool defaults_when_absent_ = false;
  std::vector<KeySpec> keys_;
};

/// Every group the code understands.
class CaseSchema {
 public:
  // required group: must be present; optional group: absent => module off
  /// Declares a group (name case-insensitive); declaring it twice throws std::logic_error.
  /// The reference stays valid while the schema lives.
  GroupSpec& group(const std::string& name, const std::string& doc, bool required = false);

  /// In declaration order.
  const std::deque<GroupSpec>& groups() const { return groups_; }
  /// Index into groups() of name (case-insensitive), or -1.
  int find(std::string_view name) const;
  /// Reference of every group and key (type, unit, default, range, doc) as Markdown, for docs and `check`.
  void print_reference(std::ostream& os) const;

 private:
  std::deque<GroupSpec> groups_;  // deque: references returned by group() survive later additions
};

/// A checked case: every key of every present group has a value.
/// Accessors take group and key names case-insensitively. Asking for a key the schema does not
/// declare, with the wrong type, or in an absent group is a bug in the code: std::logic_error.
class Case {
 public:
  /// Source name given to parse_case (normally the path).
  const std::string& source_name() const { return source_name_; }
  /// The schema the case was checked against (its defaults fill a group the case leaves out).
  const CaseSchema* schema() const { return schema_.get(); }
  /// Group present (module switched on).
  bool has(const std::string& group) const;
  /// Key written explicitly in the file (false also when the group is absent).
  bool given(const std::string& group, const std::string& key) const;
  /// Value of a real key, default filled in.
  Real real(const std::string& group, const std::string& key) const;
  /// Value of an integer key.
  long integer(const std::string& group, const std::string& key) const;
  /// Value of a logical key.
  bool logical(const std::string& group, const std::string& key) const;
  /// Value of a string or choice key (a choice in the spelling of the schema).
  const std::string& string(const std::string& group, const std::string& key) const;
  /// Value of a real_array key.
  std::vector<Real> real_array(const std::string& group, const std::string& key) const;
  /// Line of the key in the file; 0 if defaulted or the group is absent.
  int line(const std::string& group, const std::string& key) const;
  /// A diagnostic located at this key (the group's line if defaulted): for checks across keys.
  Diagnostic diagnostic(const std::string& group, const std::string& key, const std::string& message) const;
  /// Throws CaseError with this key's file:line (the group's line if defaulted).
  [[noreturn]] void fail(const std::string& group, const std::string& key, const std::string& message) const;
  /// Every present group and key as namelist text that parses back to the same Case, each line
  /// with a `! [unit] doc (default)` comment; absent optional groups listed as "module off".
  void print_resolved(std::ostream& os) const;
  /// print_resolved into a string.
  std::string resolved_text() const;
  /// The identity of the case: one line `&group key = value` per key of every present group
  /// and `&group off` per absent one, in schema order, without comments or layout, leaving out
  /// the keys in `skip` ({group, key} pairs). Two cases are equal (ignoring `skip`) exactly when
  /// their canonical texts are; a checkpoint records it to refuse a restart with another case.
  std::string canonical_text(const std::vector<std::pair<std::string, std::string>>& skip = {}) const;

  /// Same schema groups present with the same values (lines, sources and `given` not compared).
  friend bool operator==(const Case& a, const Case& b);

 private:
  friend Case parse_case(std::string_view text, const std::string& source_name,
                         std::shared_ptr<const CaseSchema> schema);

  struct Slot {
    KeyValue value;
    bool given = false;
    int line = 0;
  };
  struct GroupState {
    bool present = false;
    int line = 0;
    std::vector<Slot> slots;  // parallel to GroupSpec::keys()
  };
  // Group and key indices, or std::logic_error naming the caller.
  std::pair<int, int> locate(const char* caller, const std::string& group, const std::string& key) const;
  const Slot& slot(const char* caller, const std::string& group, const std::string& key, KeyKind kind,
                   KeyKind alt) const;

  std::string source_name_;
  std::shared_ptr<const CaseSchema> schema_;  // a copy: the Case may outlive the caller's schema
  std::vector<GroupState> groups_;            // parallel to schema_->groups()
};

/// Checks namelist text against the schema. Collects ALL errors (syntax, unknown or duplicate
/// groups and keys, wrong types, ranges, sizes, choices, missing keys and groups), then throws
/// CaseError listing them in file order.
Case parse_case(std::string_view text, const std::string& source_name, const CaseSchema& schema);
/// As above, the Case keeping a share of schema instead of a copy (many parses of one schema).
Case parse_case(std::string_view text, const std::string& source_name, std::shared_ptr<const CaseSchema> schema);

/// Reads path and parse_case's it; a missing or unreadable file => CaseError naming the path.
Case load_case(const std::string& path, const CaseSchema& schema);

/// Levenshtein distance (used for "did you mean" suggestions).
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace afloc::io

#pragma once
// The plan of an ensemble: the base case, the swept keys and their values (`--set
// group.key=v1,v2,...`), the number of seeds, and from these the members (the product of every
// swept value and every seed) with the case text each one runs. Every override is checked by the
// case schema, with the diagnostics of a case file, before anything runs.
#include <string>
#include <vector>

#include "analysis/ensemble_folder.hpp"
#include "io/case_schema.hpp"

namespace afloc::ensemble {

/// One `--set group.key=v1,v2,...`.
struct Sweep {
  std::string group;                ///< lowercased group name as written
  std::string key;                  ///< key as written
  std::vector<std::string> values;  ///< namelist literals, one per alternative
  std::string argument;             ///< the option as given, for messages
};

/// Splits "group.key=v1,v2,..." (commas inside quotes belong to the value; a list value, for a
/// real_array key, is written with blanks: "domain.gravity_m_per_s2=-9.81 0,0 -9.81").
/// InputError naming the argument when it has no '.', no '=', or an empty value.
Sweep parse_sweep(const std::string& argument);

/// The case text `resolved_text` (a Case::resolved_text, one key per line) with `group key =
/// value` written in: the key's line replaced, or a line added to the group, or the group
/// appended when absent (which switches an optional module on). If line is given it receives the
/// line of the new assignment.
std::string apply_override(const std::string& resolved_text, const std::string& group, const std::string& key,
                           const std::string& value, int* line = nullptr);

/// Everything needed to run and rerun the ensemble.
struct Plan {
  io::Case base;                    ///< the base case
  std::vector<Sweep> sweeps;        ///< in --set order
  int seeds = 1;                    ///< replicates per group
  unsigned long long ensemble_seed = 0;  ///< S of member_seed()
  analysis::EnsembleIndex index;    ///< groups and members (path empty until the folder exists)
  std::vector<std::string> member_case_texts;  ///< per member: the resolved case it runs
};

/// Builds the plan: checks every value of every sweep against the schema (all problems
/// collected, each as "--set group.key=value: &group key: message", then one CaseError), refuses
/// sweeps of &particles seed and &run name (set per member), builds each group's case and runs
/// the scene checks of `check` on it, and lists the members: k = group * seeds + replicate.
Plan make_plan(const io::Case& base, const std::vector<Sweep>& sweeps, int seeds, unsigned long long ensemble_seed);

}  // namespace afloc::ensemble

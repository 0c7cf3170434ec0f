#pragma once
// The ensemble folder (docs/ensembles.md): the index of members and parameter groups that the
// `ensemble` command writes and that aggregation, `compare` and `sweep` read. One format, one file
// pair, both tab-separated text (fields never hold tabs or line breaks):
//   groups.tsv   group, then one column per swept key ("fluid.bulk_velocity_m_per_s") with the
//                value as written on the command line
//   members.tsv  member, group, replicate, seed, status, run_folder, reason
// Paths in members.tsv are relative to the ensemble folder.
#include <string>
#include <utility>
#include <vector>

namespace afloc::analysis {

/// One combination of swept values: the members that differ only in their seed.
struct EnsembleGroup {
  int index = 0;                                             ///< 0-based
  std::vector<std::pair<std::string, std::string>> values;  ///< ("group.key", value text) in --set order
  /// "fluid.bulk_velocity_m_per_s=0.5 fragmentation.bond_strength_N=1e-7", or "base case".
  std::string label() const;
};

/// One member: one case (its group's values) with one seed.
struct EnsembleMember {
  int index = 0;             ///< 0-based member index k (the order members are handed out)
  int group = 0;             ///< its EnsembleGroup index
  int replicate = 0;         ///< 0-based seed replicate r within the group
  unsigned long long seed = 0;  ///< &particles seed of the member (docs/ensembles.md, formula)
  std::string status = "pending";  ///< pending, running, completed, failed, interrupted
  std::string run_folder;    ///< relative to the ensemble folder ("" until the run made it)
  std::string reason;        ///< why a member failed ("" otherwise)
  /// "m0003": the stem of its case file, log and run folder.
  std::string name() const;
};

/// The whole set.
struct EnsembleIndex {
  std::string path;                    ///< the ensemble folder
  std::vector<std::string> keys;       ///< swept keys in --set order
  std::vector<EnsembleGroup> groups;   ///< by index
  std::vector<EnsembleMember> members; ///< by index
  /// Completed members of a group, by member index.
  std::vector<const EnsembleMember*> completed(int group) const;
};

/// True when path holds an ensemble index (members.tsv and groups.tsv).
bool is_ensemble_folder(const std::string& path);

/// Reads groups.tsv and members.tsv; InputError naming file:line on a malformed line.
EnsembleIndex read_ensemble_index(const std::string& path);

/// Writes groups.tsv and members.tsv atomically into index.path.
void write_ensemble_index(const EnsembleIndex& index);

}  // namespace afloc::analysis

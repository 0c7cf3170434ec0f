#include "analysis/ensemble_folder.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace afloc::analysis {

namespace {

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t tab = line.find('\t', start);
    out.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) return out;
    start = tab + 1;
  }
}

// Tabs and line breaks would break the format: a reason is free text from a log.
std::string field(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s;
}

std::vector<std::vector<std::string>> read_lines(const std::string& file, std::size_t columns_min) {
  std::ifstream in(file);
  if (!in) throw InputError("cannot open " + file + " (not an ensemble folder?)");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1) continue;  // header
    if (line.empty()) continue;
    auto cells = split_tabs(line);
    if (cells.size() < columns_min)
      throw InputError(file + ":" + std::to_string(number) + ": expected at least " + std::to_string(columns_min) +
                       " tab-separated fields, found " + std::to_string(cells.size()));
    rows.push_back(std::move(cells));
  }
  return rows;
}

long to_long(const std::string& s, const std::string& where) {
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0') throw InputError(where + ": expected an integer, found '" + s + "'");
  return static_cast<long>(v);
}

}  // namespace

std::string EnsembleGroup::label() const {
  if (values.empty()) return "base case";
  std::string out;
  for (const auto& [k, v] : values) out += (out.empty() ? "" : " ") + k + "=" + v;
  return out;
}

std::string EnsembleMember::name() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "m%04d", index);
  return buf;
}

std::vector<const EnsembleMember*> EnsembleIndex::completed(int group) const {
  std::vector<const EnsembleMember*> out;
  for (const auto& m : members)
    if (m.group == group && m.status == "completed") out.push_back(&m);
  return out;
}

bool is_ensemble_folder(const std::string& path) {
  return std::filesystem::is_regular_file(path + "/members.tsv") &&
         std::filesystem::is_regular_file(path + "/groups.tsv");
}

EnsembleIndex read_ensemble_index(const std::string& path) {
  EnsembleIndex index;
  index.path = path;
  const std::string groups_file = path + "/groups.tsv";
  {
    std::ifstream in(groups_file);
    std::string header;
    if (!in || !std::getline(in, header)) throw InputError("cannot read " + groups_file + " (not an ensemble folder?)");
    const auto names = split_tabs(header);
    index.keys.assign(names.begin() + 1, names.end());
  }
  int line = 1;
  for (const auto& cells : read_lines(groups_file, 1 + index.keys.size())) {
    ++line;
    EnsembleGroup g;
    g.index = static_cast<int>(to_long(cells[0], groups_file + ":" + std::to_string(line)));
    for (std::size_t k = 0; k < index.keys.size(); ++k) g.values.emplace_back(index.keys[k], cells[k + 1]);
    if (g.index != static_cast<int>(index.groups.size()))
      throw InputError(groups_file + ":" + std::to_string(line) + ": groups must be listed in order 0, 1, ...");
    index.groups.push_back(std::move(g));
  }
  const std::string members_file = path + "/members.tsv";
  line = 1;
  for (const auto& cells : read_lines(members_file, 7)) {
    ++line;
    const std::string where = members_file + ":" + std::to_string(line);
    EnsembleMember m;
    m.index = static_cast<int>(to_long(cells[0], where));
    m.group = static_cast<int>(to_long(cells[1], where));
    m.replicate = static_cast<int>(to_long(cells[2], where));
    m.seed = std::strtoull(cells[3].c_str(), nullptr, 10);
    m.status = cells[4];
    m.run_folder = cells[5];
    m.reason = cells[6];
    if (m.index != static_cast<int>(index.members.size()))
      throw InputError(where + ": members must be listed in order 0, 1, ...");
    if (m.group < 0 || m.group >= static_cast<int>(index.groups.size()))
      throw InputError(where + ": group " + cells[1] + " is not in groups.tsv");
    index.members.push_back(std::move(m));
  }
  return index;
}

void write_ensemble_index(const EnsembleIndex& index) {
  std::ostringstream g;
  g << "group";
  for (const auto& k : index.keys) g << '\t' << field(k);
  g << '\n';
  for (const auto& grp : index.groups) {
    g << grp.index;
    for (const auto& kv : grp.values) g << '\t' << field(kv.second);
    g << '\n';
  }
  io::write_file_atomic(index.path + "/groups.tsv", g.str());
  std::ostringstream m;
  m << "member\tgroup\treplicate\tseed\tstatus\trun_folder\treason\n";
  for (const auto& e : index.members)
    m << e.index << '\t' << e.group << '\t' << e.replicate << '\t' << e.seed << '\t' << field(e.status) << '\t'
      << field(e.run_folder) << '\t' << field(e.reason) << '\n';
  io::write_file_atomic(index.path + "/members.tsv", m.str());
}

}  // namespace afloc::analysis

#include "analysis/run_folder.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace afloc::analysis {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool parse_real(const std::string& s, Real& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && errno != ERANGE;
}

}  // namespace

const std::vector<Real>& Table::at(const std::string& name) const {
  auto it = columns.find(name);
  if (it == columns.end()) {
    std::string have;
    for (const auto& n : names) have += (have.empty() ? "" : ", ") + n;
    throw InputError("column '" + name + "' not found; columns are: " + have);
  }
  return it->second;
}

std::size_t Table::rows() const { return columns.empty() ? 0 : columns.begin()->second.size(); }

Table read_csv_table(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError("cannot open " + file);
  Table t;
  std::string line;
  int line_no = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    auto cells = split_csv(s);
    if (!header) {
      t.names = cells;
      for (const auto& n : cells) t.columns[n];
      header = true;
      continue;
    }
    if (cells.size() != t.names.size())
      throw InputError(file + ":" + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                       " values, header has " + std::to_string(t.names.size()));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      Real v = 0;
      if (!parse_real(cells[c], v))
        throw InputError(file + ":" + std::to_string(line_no) + ": '" + cells[c] + "' in column '" +
                         t.names[c] + "' is not a number");
      t.columns[t.names[c]].push_back(v);
    }
  }
  if (!header) throw InputError(file + ": no header line");
  return t;
}

PsdSnapshot read_psd_snapshot(const std::string& file) {
  PsdSnapshot snap;
  {
    std::ifstream in(file);
    if (!in) throw InputError("cannot open " + file);
    std::string first;
    std::getline(in, first);
    static const std::regex time_re(R"(^\s*#\s*time_s\s*=\s*(\S+)\s*$)");
    std::smatch m;
    if (!std::regex_match(first, m, time_re) || !parse_real(m[1].str(), snap.time_s))
      throw InputError(file + ":1: expected '# time_s = T', found '" + first + "'");
  }
  const Table t = read_csv_table(file);
  const auto& id = t.at("floc_id");
  const auto& np = t.at("primaries");
  const auto& r = t.at("radius_m");
  const auto& rr = t.at("radius_over_Rp");
  for (std::size_t i = 0; i < t.rows(); ++i) {
    FlocRecord f;
    f.floc_id = static_cast<long>(id[i]);
    f.primaries = static_cast<long>(np[i]);
    f.radius_m = r[i];
    f.radius_over_Rp = rr[i];
    if (f.primaries < 1 || !(f.radius_over_Rp > 0))
      throw InputError(file + ": floc " + std::to_string(f.floc_id) +
                       " has primaries < 1 or radius <= 0");
    snap.flocs.push_back(f);
  }
  static const std::regex index_re(R"(psd_(\d+)\.csv$)");
  std::smatch m;
  const std::string name = fs::path(file).filename().string();
  if (std::regex_search(name, m, index_re)) snap.index = std::stoi(m[1].str());
  return snap;
}

Real RunFolder::scene_value(const std::string& key) const {
  auto it = scene.find(key);
  if (it == scene.end()) throw InputError(path + "/scene.txt: key '" + key + "' not found");
  Real v = 0;
  if (!parse_real(it->second, v))
    throw InputError(path + "/scene.txt: '" + key + " = " + it->second + "' is not a number");
  return v;
}

Real RunFolder::scene_value_or(const std::string& key, Real fallback) const {
  return scene.count(key) ? scene_value(key) : fallback;
}

RunFolder read_run_folder(const std::string& path) {
  if (!fs::is_directory(path)) throw InputError("run folder '" + path + "' does not exist");
  RunFolder run;
  run.path = path;
  const fs::path scene_file = fs::path(path) / "scene.txt";
  std::ifstream in(scene_file);
  if (!in) throw InputError(scene_file.string() + " not found: is '" + path + "' a run folder?");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    const auto eq = s.find('=');
    if (eq == std::string::npos)
      throw InputError(scene_file.string() + ":" + std::to_string(line_no) + ": expected 'key = value'");
    run.scene[trim(s.substr(0, eq))] = trim(s.substr(eq + 1));
  }
  const fs::path ts = fs::path(path) / "timeseries.csv";
  if (fs::exists(ts)) run.timeseries = read_csv_table(ts.string());
  const fs::path psd_dir = fs::path(path) / "psd";
  if (fs::is_directory(psd_dir)) {
    for (const auto& e : fs::directory_iterator(psd_dir))
      if (e.path().extension() == ".csv") run.psd.push_back(read_psd_snapshot(e.path().string()));
    std::sort(run.psd.begin(), run.psd.end(),
              [](const PsdSnapshot& a, const PsdSnapshot& b) { return a.time_s < b.time_s; });
  }
  const fs::path fluid_dir = fs::path(path) / "fluid";
  if (fs::is_directory(fluid_dir)) {
    for (const auto& e : fs::directory_iterator(fluid_dir))
      if (e.path().extension() == ".vtr") run.fluid_files.push_back(e.path().string());
    std::sort(run.fluid_files.begin(), run.fluid_files.end());
  }
  return run;
}

}  // namespace afloc::analysis

#include "io/csv_reader.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>

#include "core/error.hpp"

namespace afloc::io {

std::string trim_csv_cell(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const std::size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim_csv_cell(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

namespace {

bool parse_real(const std::string& s, Real& x) {
  // from_chars reads "inf" and "nan" as well, which is what the writer emits for them.
  const char* first = s.data();
  if (!s.empty() && s[0] == '+') ++first;
  const auto [p, ec] = std::from_chars(first, s.data() + s.size(), x);
  return ec == std::errc() && p == s.data() + s.size() && !s.empty();
}

}  // namespace

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  std::string all;
  for (const std::string& c : columns) all += (all.empty() ? "" : ", ") + c;
  throw afloc::InputError(source + ": no column '" + name + "' (columns: " + all + ")");
}

bool CsvTable::has_column(const std::string& name) const {
  for (const std::string& c : columns)
    if (c == name) return true;
  return false;
}

std::vector<Real> CsvTable::values(const std::string& name) const {
  const std::size_t c = column(name);
  std::vector<Real> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(r[c]);
  return out;
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw afloc::InputError("cannot open '" + path + "' for reading");
  CsvTable table;
  table.source = path;
  std::string line;
  int line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!have_header && line.rfind("#", 0) == 0) {
      table.comments.push_back(trim_csv_cell(line.substr(1)));
      continue;
    }
    if (trim_csv_cell(line).empty()) continue;
    if (!have_header) {
      table.columns = split_csv_line(line);
      have_header = true;
      continue;
    }
    const std::vector<std::string> fields = split_csv_line(line);
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (fields.size() != table.columns.size())
      throw afloc::InputError(where + std::to_string(fields.size()) + " values for " +
                              std::to_string(table.columns.size()) + " columns");
    std::vector<Real> row(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i)
      if (!parse_real(fields[i], row[i]))
        throw afloc::InputError(where + "column '" + table.columns[i] + "': not a number: '" + fields[i] + "'");
    table.rows.push_back(std::move(row));
  }
  if (!have_header) throw afloc::InputError(path + ": no header line");
  return table;
}

}  // namespace afloc::io

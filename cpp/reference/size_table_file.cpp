#include "reference/size_table_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>

#include "core/error.hpp"
#include "io/csv_reader.hpp"

namespace afloc::reference {

std::size_t SizeTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  std::string all;
  for (const auto& c : columns) all += (all.empty() ? "" : ", ") + c;
  throw InputError(path + ": no column '" + name + "' (the header has: " + all + ")");
}

std::string SizeTable::where(std::size_t r) const { return path + ":" + std::to_string(line[r]); }

SizeTable read_size_table(const std::string& path, const std::vector<std::string>& required) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open table file '" + path + "' for reading");
  SizeTable t;
  t.path = path;
  std::string text;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    const std::string s = io::trim_csv_cell(text);
    if (s.empty() || s[0] == '#') continue;
    auto cells = io::split_csv_line(s);
    if (t.columns.empty()) {
      t.columns = std::move(cells);
      continue;
    }
    if (cells.size() != t.columns.size())
      throw InputError(path + ":" + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                       " values, but the header has " + std::to_string(t.columns.size()) + " columns");
    std::vector<Real> row;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      Real x = 0;
      const char* first = cells[c].data();
      const char* last = first + cells[c].size();
      const auto [p, ec] = std::from_chars(first, last, x);
      if (cells[c].empty() || ec != std::errc() || p != last)
        throw InputError(path + ":" + std::to_string(line_no) + ": column '" + t.columns[c] + "': '" +
                         cells[c] + "' is not a number");
      row.push_back(x);
    }
    t.rows.push_back(std::move(row));
    t.line.push_back(line_no);
  }
  if (t.columns.empty()) throw InputError(path + ": no header line (expected columns like " +
                                          (required.empty() ? std::string("?") : required.front()) + ", ...)");
  for (const auto& name : required) (void)t.column(name);
  if (t.rows.empty()) throw InputError(path + ": the table has a header but no rows");
  return t;
}

long size_at(const SizeTable& t, std::size_t r, const std::string& column) {
  const Real v = t.rows[r][t.column(column)];
  if (!(v >= 1) || v != std::floor(v) || v > 1e9)
    throw InputError(t.where(r) + ": column '" + column + "': expected a size in primaries (an integer >= 1), got " +
                     std::to_string(v));
  return static_cast<long>(v);
}

Real nonnegative_at(const SizeTable& t, std::size_t r, const std::string& column) {
  const Real v = t.rows[r][t.column(column)];
  if (!(v >= 0) || !std::isfinite(v))
    throw InputError(t.where(r) + ": column '" + column + "': expected a finite number >= 0, got " +
                     std::to_string(v));
  return v;
}

}  // namespace afloc::reference

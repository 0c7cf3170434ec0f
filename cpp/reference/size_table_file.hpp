#pragma once
// Reader of the small tables the reference models take from files: tabulated aggregation
// kernels, collision efficiencies, breakage rates and daughter distributions (formats in
// docs/reference_models.md "Tables from files"). Lines starting with '#' and blank lines are
// skipped; the first other line is a header of comma-separated column names; every later line
// holds one number per column. Errors name file:line and the column.
#include <string>
#include <vector>

#include "core/real.hpp"

namespace afloc::reference {

/// A table read from a file, with the line of every row kept for messages.
struct SizeTable {
  std::string path;                       ///< file read
  std::vector<std::string> columns;       ///< header names
  std::vector<std::vector<Real>> rows;    ///< numbers, one per column
  std::vector<int> line;                  ///< 1-based file line of each row

  /// Column index; InputError naming the file and the columns it has when absent.
  std::size_t column(const std::string& name) const;
  /// "path:line" of row r.
  std::string where(std::size_t r) const;
};

/// Reads `path` and checks that `required` columns are present. InputError with file:line on a
/// missing file, a short or long row, or a value that is not a number.
SizeTable read_size_table(const std::string& path, const std::vector<std::string>& required);

/// Value of `column` in row r as a size in primaries: an integer >= 1, else InputError naming
/// file:line and the column.
long size_at(const SizeTable& t, std::size_t r, const std::string& column);
/// Value of `column` in row r, finite and >= 0, else InputError naming file:line and the column.
Real nonnegative_at(const SizeTable& t, std::size_t r, const std::string& column);

}  // namespace afloc::reference

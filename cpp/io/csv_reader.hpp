#pragma once
// Reads the files CsvWriter writes (and `compare` needs): "# ..." comment lines, a header of
// column names, rows of numbers. Columns are looked up by name, never by position.
#include <string>
#include <vector>

#include "core/real.hpp"

namespace afloc::io {

/// A CSV file in memory.
struct CsvTable {
  std::vector<std::string> comments;   ///< leading "# " lines without the "# "
  std::vector<std::string> columns;    ///< header names, blanks around them trimmed
  std::vector<std::vector<Real>> rows;  ///< each of columns.size() values

  /// Index of a column; InputError naming the file's columns if absent.
  std::size_t column(const std::string& name) const;
  /// True if the header has this column.
  bool has_column(const std::string& name) const;
  /// All values of one column, in row order.
  std::vector<Real> values(const std::string& name) const;
  std::string source;  ///< path, for messages
};

/// A cell with the blanks, tabs and carriage returns around it removed.
std::string trim_csv_cell(const std::string& s);
/// The cells of one line, split at every comma, each trimmed (no quoting: the files have none).
std::vector<std::string> split_csv_line(const std::string& line);

/// Reads path; InputError with path:line on a missing file, a short row or a bad number.
CsvTable read_csv(const std::string& path);

}  // namespace afloc::io

#pragma once
// Column files (timeseries.csv, psd/psd_NNNNNN.csv): a header line of column names, then one row
// of numbers per call, each in the shortest text that reads back to the identical double.
// Readers look columns up by name (io/csv_reader.hpp), so later modules may append columns.
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "core/real.hpp"

namespace afloc::io {

/// Writes a CSV file row by row (comma-separated, no quoting: names are plain identifiers).
class CsvWriter {
 public:
  /// Creates (truncates) path and writes the header; InputError if it cannot be opened.
  /// Column names must be non-empty and free of commas, quotes, '#' and line breaks (std::invalid_argument).
  CsvWriter(const std::string& path, std::vector<std::string> columns);
  /// As above, with comment lines written first, each as "# line" (e.g. "time_s = 1.5").
  CsvWriter(const std::string& path, std::vector<std::string> columns, const std::vector<std::string>& comments);
  CsvWriter(CsvWriter&& other) noexcept;
  CsvWriter& operator=(CsvWriter&& other) noexcept;
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  /// Flushes and closes (errors at this point cannot be reported: call flush() to see them).
  ~CsvWriter();

  /// Appends one row; values.size() must equal the number of columns (std::invalid_argument).
  void row(std::span<const Real> values);
  /// Pushes buffered rows to the file (so a reader sees complete rows); InputError on a write failure.
  void flush();

  /// Column names in file order.
  const std::vector<std::string>& columns() const { return columns_; }
  /// The file written.
  const std::string& path() const { return path_; }

 private:
  void check_stream();

  std::string path_;
  std::vector<std::string> columns_;
  std::FILE* file_ = nullptr;
};

}  // namespace afloc::io

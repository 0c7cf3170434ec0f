#include "io/csv_writer.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "core/error.hpp"
#include "io/number_format.hpp"

namespace afloc::io {

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> columns)
    : CsvWriter(path, std::move(columns), {}) {}

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> columns,
                     const std::vector<std::string>& comments)
    : path_(path), columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("CsvWriter '" + path + "': no columns");
  for (const std::string& c : columns_)
    if (c.empty() || c.find_first_of(",\"#\n\r") != std::string::npos)
      throw std::invalid_argument("CsvWriter '" + path + "': invalid column name '" + c + "'");
  for (const std::string& c : comments)
    if (c.find_first_of("\n\r") != std::string::npos)
      throw std::invalid_argument("CsvWriter '" + path + "': comment with a line break");
  // stdio rather than iostreams: one fwrite per row from a stack buffer, no allocation per number.
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw afloc::IoError("cannot open '" + path + "' for writing: " + std::strerror(errno));
  std::string head;
  for (const std::string& c : comments) head += "# " + c + "\n";
  for (std::size_t i = 0; i < columns_.size(); ++i) head += (i ? "," : "") + columns_[i];
  head += "\n";
  std::fwrite(head.data(), 1, head.size(), file_);
  check_stream();
}

CsvWriter::CsvWriter(CsvWriter&& other) noexcept
    : path_(std::move(other.path_)), columns_(std::move(other.columns_)), file_(other.file_) {
  other.file_ = nullptr;
}

CsvWriter& CsvWriter::operator=(CsvWriter&& other) noexcept {
  if (this != &other) {
    if (file_) std::fclose(file_);
    path_ = std::move(other.path_);
    columns_ = std::move(other.columns_);
    file_ = other.file_;
    other.file_ = nullptr;
  }
  return *this;
}

CsvWriter::~CsvWriter() {
  if (file_) std::fclose(file_);
}

void CsvWriter::check_stream() {
  if (std::ferror(file_)) throw afloc::IoError("writing '" + path_ + "' failed: " + std::strerror(errno));
}

void CsvWriter::row(std::span<const Real> values) {
  if (!file_) throw std::logic_error("CsvWriter: row() on a moved-from writer");
  if (values.size() != columns_.size())
    throw std::invalid_argument("CsvWriter '" + path_ + "': row of " + std::to_string(values.size()) +
                                " values for " + std::to_string(columns_.size()) + " columns");
  char buffer[kMaxRealChars + 2];
  for (std::size_t i = 0; i < values.size(); ++i) {
    char* end = format_real_to(buffer, values[i]);
    *end++ = i + 1 < values.size() ? ',' : '\n';
    std::fwrite(buffer, 1, static_cast<std::size_t>(end - buffer), file_);
  }
  check_stream();
}

void CsvWriter::flush() {
  if (!file_) return;
  std::fflush(file_);
  check_stream();
}

}  // namespace afloc::io

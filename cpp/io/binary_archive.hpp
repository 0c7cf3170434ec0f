#pragma once
// A small binary container for checkpoints (docs/checkpoint.md):
//   magic "AFLOCCKP", format version (u32), section count (u32), then per section:
//   name length (u32), name, payload size (u64), payload, CRC-32 of the payload (u32).
// Numbers are stored in the machine's native byte order and IEEE double format; the header
// records both (a byte-order mark and sizeof(Real)) so a foreign file is refused, not misread.
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/real.hpp"

namespace afloc::io {

/// CRC-32 (IEEE 802.3 polynomial) of a byte range.
std::uint32_t crc32(const void* data, std::size_t size);

/// Builds the payload of one section.
class SectionWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    const auto* p = reinterpret_cast<const char*>(v.data());
    bytes_.insert(bytes_.end(), p, p + v.size() * sizeof(T));
  }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  [[nodiscard]] const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

/// Reads the payload of one section; throws InputError when it runs short.
class SectionReader {
 public:
  SectionReader(std::string name, std::string_view bytes) : name_(std::move(name)), bytes_(bytes) {}
  template <class T>
  T get() {
    T value;
    take(&value, sizeof(T));
    return value;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    std::vector<T> v(n);
    take(v.data(), n * sizeof(T));
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    std::string s(n, '\0');
    take(s.data(), n);
    return s;
  }
  [[nodiscard]] bool done() const { return offset_ == bytes_.size(); }

 private:
  void take(void* out, std::size_t n);
  std::string name_;
  std::string_view bytes_;
  std::size_t offset_ = 0;
};

/// A whole archive: named sections.
class BinaryArchive {
 public:
  static constexpr std::uint32_t kFormatVersion = 1;

  void add(const std::string& name, const SectionWriter& section);
  /// The archive as bytes (header, sections, checksums).
  [[nodiscard]] std::string serialise() const;
  /// Parses bytes; InputError naming `source` on a bad magic, version, byte order, size or CRC.
  static BinaryArchive parse(std::string_view bytes, const std::string& source);

  [[nodiscard]] bool has(const std::string& name) const { return sections_.count(name) > 0; }
  /// A reader of a section; InputError if it is missing.
  [[nodiscard]] SectionReader section(const std::string& name) const;

 private:
  std::map<std::string, std::string> sections_;
  std::vector<std::string> order_;
  std::string source_;
};

}  // namespace afloc::io

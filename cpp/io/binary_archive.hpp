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
    append(&value, sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    append(v.data(), v.size() * sizeof(T));
  }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    append(s.data(), s.size());
  }
  [[nodiscard]] const std::string& bytes() const { return bytes_; }

 private:
  // Appends n bytes. (vector<char>::insert of a range into an empty vector made GCC 12 warn
  // -Wstringop-overflow, a false positive: the insert reallocates first.) data may be the null
  // data() of an empty vector when n is 0, which memcpy must not be given.
  void append(const void* data, std::size_t n) {
    if (n == 0) return;
    bytes_.append(static_cast<const char*>(data), n);
  }
  std::string bytes_;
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
  /// A vector written by put_vector; its length is checked against the bytes left before
  /// anything is allocated, so a corrupt length cannot ask for gigabytes.
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    if (n > remaining() / sizeof(T)) short_section();
    std::vector<T> v(static_cast<std::size_t>(n));
    take(v.data(), v.size() * sizeof(T));
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    if (n > remaining()) short_section();
    std::string s(static_cast<std::size_t>(n), '\0');
    take(s.data(), s.size());
    return s;
  }
  [[nodiscard]] bool done() const { return offset_ == bytes_.size(); }
  /// Bytes not read yet.
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - offset_; }
  /// Name of the section (for messages).
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  void take(void* out, std::size_t n);
  [[noreturn]] void short_section() const;
  std::string name_;
  std::string_view bytes_;
  std::size_t offset_ = 0;
};

/// A whole archive: named sections.
class BinaryArchive {
 public:
  static constexpr std::uint32_t kFormatVersion = 2;  // 2: a "case" section, module sections tagged with the model name

  void add(const std::string& name, const SectionWriter& section);
  /// Adds (or replaces) a section from its payload bytes.
  void add_payload(const std::string& name, std::string payload);
  /// The archive as bytes (header, sections, checksums).
  [[nodiscard]] std::string serialise() const;
  /// Parses bytes; InputError naming `source` on a bad magic, version, byte order, size or CRC.
  static BinaryArchive parse(std::string_view bytes, const std::string& source);

  [[nodiscard]] bool has(const std::string& name) const { return sections_.count(name) > 0; }
  /// Section names in file order.
  [[nodiscard]] const std::vector<std::string>& names() const { return order_; }
  /// The payload of a section as stored (tests that corrupt one field); InputError if missing.
  [[nodiscard]] const std::string& payload(const std::string& name) const;
  /// A reader of a section; InputError if it is missing.
  [[nodiscard]] SectionReader section(const std::string& name) const;

 private:
  std::map<std::string, std::string> sections_;
  std::vector<std::string> order_;
  std::string source_;
};

}  // namespace afloc::io

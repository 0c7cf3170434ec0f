#include "io/binary_archive.hpp"

#include <array>

#include "core/error.hpp"

namespace afloc::io {
namespace {

constexpr char kMagic[8] = {'A', 'F', 'L', 'O', 'C', 'C', 'K', 'P'};
constexpr std::uint32_t kByteOrderMark = 0x01020304u;

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[n] = c;
  }
  return t;
}

template <class T>
void append(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size) {
  static const auto table = make_crc_table();
  std::uint32_t c = 0xFFFFFFFFu;
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) c = table[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void SectionReader::short_section() const {
  throw InputError("checkpoint section '" + name_ + "' is shorter than its contents");
}

void SectionReader::take(void* out, std::size_t n) {
  if (n > remaining()) short_section();
  if (n == 0) return;  // out may be the null data() of an empty vector: memcpy must not see it
  std::memcpy(out, bytes_.data() + offset_, n);
  offset_ += n;
}

void BinaryArchive::add(const std::string& name, const SectionWriter& section) {
  if (!sections_.count(name)) order_.push_back(name);
  sections_[name] = section.bytes();
}

std::string BinaryArchive::serialise() const {
  std::string out(kMagic, sizeof kMagic);
  append(out, kFormatVersion);
  append(out, kByteOrderMark);
  append(out, static_cast<std::uint32_t>(sizeof(Real)));
  append(out, static_cast<std::uint32_t>(order_.size()));
  for (const auto& name : order_) {
    const std::string& payload = sections_.at(name);
    append(out, static_cast<std::uint32_t>(name.size()));
    out += name;
    append(out, static_cast<std::uint64_t>(payload.size()));
    out += payload;
    append(out, crc32(payload.data(), payload.size()));
  }
  return out;
}

BinaryArchive BinaryArchive::parse(std::string_view bytes, const std::string& source) {
  BinaryArchive a;
  a.source_ = source;
  std::size_t at = 0;
  auto fail = [&](const std::string& why) -> void { throw InputError(source + ": not a valid checkpoint: " + why); };
  auto read = [&](void* out, std::size_t n) {
    if (at + n > bytes.size()) fail("the file is truncated");
    std::memcpy(out, bytes.data() + at, n);
    at += n;
  };
  char magic[8];
  read(magic, 8);
  if (std::memcmp(magic, kMagic, 8) != 0) fail("wrong magic (not an asphaltene-floc checkpoint)");
  std::uint32_t version = 0, bom = 0, real_size = 0, count = 0;
  read(&version, 4);
  if (version != kFormatVersion) {
    fail("format version " + std::to_string(version) + ", this build reads version " + std::to_string(kFormatVersion));
  }
  read(&bom, 4);
  if (bom != kByteOrderMark) fail("written on a machine of another byte order");
  read(&real_size, 4);
  if (real_size != sizeof(Real)) fail("written with another floating-point size");
  read(&count, 4);
  for (std::uint32_t k = 0; k < count; ++k) {
    std::uint32_t name_size = 0;
    read(&name_size, 4);
    if (name_size > 256) fail("corrupt section name");
    std::string name(name_size, '\0');
    read(name.data(), name_size);
    std::uint64_t size = 0;
    read(&size, 8);
    if (size > bytes.size()) fail("corrupt size of section '" + name + "'");
    std::string payload(size, '\0');
    read(payload.data(), size);
    std::uint32_t crc = 0;
    read(&crc, 4);
    if (crc != crc32(payload.data(), payload.size())) fail("checksum mismatch in section '" + name + "'");
    a.order_.push_back(name);
    a.sections_[name] = std::move(payload);
  }
  return a;
}

void BinaryArchive::add_payload(const std::string& name, std::string payload) {
  if (!sections_.count(name)) order_.push_back(name);
  sections_[name] = std::move(payload);
}

const std::string& BinaryArchive::payload(const std::string& name) const {
  const auto it = sections_.find(name);
  if (it == sections_.end()) throw InputError(source_ + ": checkpoint has no section '" + name + "'");
  return it->second;
}

SectionReader BinaryArchive::section(const std::string& name) const {
  const auto it = sections_.find(name);
  if (it == sections_.end()) throw InputError(source_ + ": checkpoint has no section '" + name + "'");
  return SectionReader(name, it->second);
}

}  // namespace afloc::io

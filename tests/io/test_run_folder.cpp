// Run folder: unique names, never overwriting; manifest.json content and JSON validity.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "core/error.hpp"
#include "io/json.hpp"
#include "io/run_folder.hpp"
#include "temp_dir.hpp"

namespace afloc::io {
namespace {

namespace fs = std::filesystem;

// Strict check of JSON syntax (RFC 8259 grammar, no extensions), enough to prove the
// hand-written manifest is valid; returns the top-level string fields.
class JsonChecker {
 public:
  explicit JsonChecker(std::string text) : s_(std::move(text)) {}
  std::map<std::string, std::string> check() {
    ws();
    object(true);
    ws();
    if (pos_ != s_.size()) fail("trailing content");
    return top_;
  }

 private:
  [[noreturn]] void fail(const std::string& m) { throw std::runtime_error(m + " at " + std::to_string(pos_)); }
  void ws() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\n' || s_[pos_] == '\t' || s_[pos_] == '\r')) ++pos_;
  }
  char peek() { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected ") + c);
    ++pos_;
  }
  std::string string() {
    expect('"');
    std::string out;
    while (true) {
      const char c = peek();
      if (c == '\0') fail("unclosed string");
      ++pos_;
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("raw control character in string");
      if (c == '\\') {
        const char e = peek();
        ++pos_;
        switch (e) {
          case 'n': out += '\n'; break;
          case 't': out += '\t'; break;
          case 'r': out += '\r'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case '"': out += '"'; break;
          case '\\': out += '\\'; break;
          case '/': out += '/'; break;
          case 'u': out += static_cast<char>(std::stoi(s_.substr(pos_, 4), nullptr, 16)); pos_ += 4; break;
          default: fail("bad escape");
        }
      } else {
        out += c;
      }
    }
  }
  void value(std::string* as_string) {
    ws();
    const char c = peek();
    if (c == '"') {
      const std::string v = string();
      if (as_string) *as_string = v;
    } else if (c == '{') {
      object(false);
    } else if (c == '[') {
      ++pos_;
      ws();
      if (peek() == ']') {
        ++pos_;
        return;
      }
      while (true) {
        value(nullptr);
        ws();
        if (peek() == ',') { ++pos_; continue; }
        expect(']');
        return;
      }
    } else if (s_.compare(pos_, 4, "null") == 0 || s_.compare(pos_, 4, "true") == 0) {
      pos_ += 4;
    } else if (s_.compare(pos_, 5, "false") == 0) {
      pos_ += 5;
    } else {
      const std::size_t start = pos_;
      while (pos_ < s_.size() && std::string("+-0123456789.eE").find(s_[pos_]) != std::string::npos) ++pos_;
      if (pos_ == start) fail("expected a value");
      std::size_t used = 0;
      std::stod(s_.substr(start, pos_ - start), &used);
      if (used != pos_ - start) fail("bad number");
      if (as_string) *as_string = s_.substr(start, pos_ - start);
    }
  }
  void object(bool top) {
    expect('{');
    ws();
    if (peek() == '}') {
      ++pos_;
      return;
    }
    while (true) {
      ws();
      const std::string key = string();
      ws();
      expect(':');
      std::string v;
      value(&v);
      if (top) top_[key] = v;
      ws();
      if (peek() == ',') { ++pos_; continue; }
      expect('}');
      return;
    }
  }
  std::string s_;
  std::size_t pos_ = 0;
  std::map<std::string, std::string> top_;
};

TEST(RunFolder, CreatesSubfoldersAndNeverReuses) {
  test::TempDir dir;
  const std::string base = dir.file("runs");  // created on demand
  std::set<std::string> paths;
  for (int i = 0; i < 5; ++i) {  // same second: -1, -2, ... suffixes
    const RunFolder r = RunFolder::create(base, "shear_a");
    EXPECT_TRUE(paths.insert(r.path()).second) << r.path();
    for (const char* sub : {"particles", "psd", "fluid"}) EXPECT_TRUE(fs::is_directory(r.path() + "/" + sub));
    EXPECT_EQ(fs::path(r.path()).parent_path(), fs::path(base));
    EXPECT_EQ(fs::path(r.path()).filename().string().rfind("shear_a-", 0), 0u) << r.path();
  }
  EXPECT_EQ(paths.size(), 5u);
}

TEST(RunFolder, ExistingFolderIsNotTouched) {
  test::TempDir dir;
  const RunFolder first = RunFolder::create(dir.path(), "c");
  test::write_text(first.path() + "/marker.txt", "keep me");
  const RunFolder second = RunFolder::create(dir.path(), "c");
  EXPECT_NE(second.path(), first.path());
  EXPECT_EQ(test::read_text(first.path() + "/marker.txt"), "keep me");
  EXPECT_FALSE(fs::exists(second.path() + "/marker.txt"));
}

TEST(RunFolder, NameFormat) {
  test::TempDir dir;
  const std::string name = fs::path(RunFolder::create(dir.path(), "case").path()).filename().string();
  // case-YYYYmmdd-HHMMSS
  ASSERT_EQ(name.size(), std::string("case-20261213-094105").size()) << name;
  for (std::size_t i : {5u, 6u, 7u, 8u, 9u, 10u, 11u, 12u, 14u, 15u, 16u, 17u, 18u, 19u})
    EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(name[i]))) << name;
  EXPECT_EQ(name[13], '-');
}

TEST(RunFolder, BadCaseNameRefused) {
  test::TempDir dir;
  EXPECT_THROW(RunFolder::create(dir.path(), ""), afloc::InputError);
  EXPECT_THROW(RunFolder::create(dir.path(), "a/b"), afloc::InputError);
  EXPECT_THROW(RunFolder::create(dir.path(), ".."), afloc::InputError);
}

TEST(RunFolder, ManifestStartAndEnd) {
  test::TempDir dir;
  RunFolder r = RunFolder::create(dir.path(), "c");
  const std::string resolved = "&dem\n  label = 'a \"quoted\" \\ text'\t/\n";
  r.write_manifest_start(resolved, {"asphaltene-floc", "run", "cases/a b.nml"});
  EXPECT_EQ(test::read_text(r.path() + "/case_resolved.nml"), resolved);
  auto m = JsonChecker(test::read_text(r.path() + "/manifest.json")).check();
  EXPECT_EQ(m.at("project"), "asphaltene-floc");
  EXPECT_EQ(m.at("status"), "running");
  EXPECT_EQ(m.at("case_resolved"), resolved);  // escaped and unescaped back exactly
  EXPECT_FALSE(m.at("version").empty());
  EXPECT_FALSE(m.at("git_commit").empty());
  EXPECT_NE(m.at("start_time").find('T'), std::string::npos);
  EXPECT_EQ(m.at("start_time").back(), 'Z');

  r.write_manifest_end("failed: NaN in \"velocity\"");
  const std::string text = test::read_text(r.path() + "/manifest.json");
  m = JsonChecker(text).check();
  EXPECT_EQ(m.at("status"), "failed: NaN in \"velocity\"");
  EXPECT_GE(std::stod(m.at("wall_time_s")), 0.0);
  EXPECT_GE(m.at("end_time"), m.at("start_time"));  // ISO 8601 UTC sorts as text
  for (const char* key : {"\"compiler\"", "\"cxx_standard\"", "\"build_type\"", "\"eigen\"", "\"sundials\"",
                          "\"gfortran\"", "\"host\"", "\"command_line\": [\"asphaltene-floc\", \"run\", \"cases/a b.nml\"]"})
    EXPECT_NE(text.find(key), std::string::npos) << key << "\n" << text;
}

TEST(Json, EscapesControlCharacters) {
  EXPECT_EQ(json_string("a\"b\\c\n\x01"), "\"a\\\"b\\\\c\\n\\u0001\"");
  EXPECT_EQ(iso8601_utc(std::chrono::system_clock::time_point{}), "1970-01-01T00:00:00Z");
}

}  // namespace
}  // namespace afloc::io

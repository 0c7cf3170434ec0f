// Atomic writes: the old content survives a write that fails part-way.
// The failure is real, not mocked: RLIMIT_FSIZE makes the kernel refuse write() beyond a size
// (EFBIG), exactly what a full disk or quota does to the temporary file. A read-only folder
// would not do as a test here, because tests may run as root, which ignores permissions.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <filesystem>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "temp_dir.hpp"

namespace afloc::io {
namespace {

std::size_t files_in(const std::string& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, WritesAndReplaces) {
  test::TempDir dir;
  const std::string path = dir.file("a.txt");
  write_file_atomic(path, "first");
  EXPECT_EQ(test::read_text(path), "first");
  write_file_atomic(path, "second, longer");
  EXPECT_EQ(test::read_text(path), "second, longer");
  const std::string bytes("\0\x01\xff\n\r", 5);
  write_file_atomic_binary(path, bytes);
  EXPECT_EQ(test::read_text(path), bytes);
  EXPECT_EQ(files_in(dir.path()), 1u);  // no temporary left behind
}

// Sets a file size limit for the scope and ignores SIGXFSZ (whose default action kills the process).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &old_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit r = old_;
    r.rlim_cur = bytes;
    ok_ = setrlimit(RLIMIT_FSIZE, &r) == 0;
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }
  bool ok() const { return ok_; }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
  bool ok_ = false;
};

TEST(AtomicFile, FailedWriteKeepsOldContent) {
  test::TempDir dir;
  const std::string path = dir.file("manifest.json");
  const std::string old_content = "{\"status\": \"running\"}\n";
  write_file_atomic(path, old_content);

  const std::string big(64 * 1024, 'x');
  {
    FileSizeLimit limit(4096);
    ASSERT_TRUE(limit.ok());
    try {
      write_file_atomic(path, big);
      FAIL() << "the write beyond the file size limit succeeded";
    } catch (const afloc::IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("too large"), std::string::npos) << e.what();  // strerror(EFBIG)
    }
  }
  EXPECT_EQ(test::read_text(path), old_content);
  EXPECT_EQ(files_in(dir.path()), 1u);  // the partial temporary was removed
  // With the limit lifted the same write goes through: the failure came from the limit only.
  write_file_atomic(path, big);
  EXPECT_EQ(test::read_text(path), big);
}

TEST(AtomicFile, MissingFolderIsIoErrorAndCreatesNothing) {
  test::TempDir dir;
  EXPECT_THROW(write_file_atomic(dir.file("no/such/folder/x.txt"), "x"), afloc::IoError);
  EXPECT_EQ(files_in(dir.path()), 0u);
}

}  // namespace
}  // namespace afloc::io

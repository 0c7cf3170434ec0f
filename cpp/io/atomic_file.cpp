#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "core/error.hpp"

namespace afloc::io {

namespace {

std::string system_message(int err) { return std::strerror(err); }

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// Unique within the process (counter) and across processes (pid); O_EXCL catches the rest.
std::string temp_name(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

void write_all(int fd, std::string_view content, const std::string& temp, const std::string& path) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(temp.c_str());
      throw afloc::InputError("cannot write '" + path + "': " + system_message(err));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void write_atomic(const std::string& path, std::string_view content) {
  std::string temp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    temp = temp_name(path);
    // 0666 & ~umask: the final file gets the permissions an ordinary create would give it.
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST)
      throw afloc::InputError("cannot create '" + path + "' (temporary '" + temp + "'): " + system_message(errno));
  }
  if (fd < 0) throw afloc::InputError("cannot create a temporary file next to '" + path + "'");
  write_all(fd, content, temp, path);
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    throw afloc::InputError("cannot write '" + path + "' (fsync): " + system_message(err));
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw afloc::InputError("cannot write '" + path + "' (close): " + system_message(err));
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw afloc::InputError("cannot replace '" + path + "': " + system_message(err));
  }
  // Make the rename itself durable. Failure here is not reported: the content is in place and
  // some file systems refuse fsync on folders.
  const int dir = ::open(folder_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    (void)::fsync(dir);
    ::close(dir);
  }
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view content) { write_atomic(path, content); }

void write_file_atomic_binary(const std::string& path, std::string_view bytes) { write_atomic(path, bytes); }

}  // namespace afloc::io

#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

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
      throw afloc::IoError("cannot write '" + path + "': " + system_message(err));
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
      throw afloc::IoError("cannot create '" + path + "' (temporary '" + temp + "'): " + system_message(errno));
  }
  if (fd < 0) throw afloc::IoError("cannot create a temporary file next to '" + path + "'");
  write_all(fd, content, temp, path);
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    throw afloc::IoError("cannot write '" + path + "' (fsync): " + system_message(err));
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw afloc::IoError("cannot write '" + path + "' (close): " + system_message(err));
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw afloc::IoError("cannot replace '" + path + "': " + system_message(err));
  }
  // Make the rename itself durable. Failure here is not reported: the content is in place and
  // some file systems refuse fsync on folders.
  const int dir = ::open(folder_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    (void)::fsync(dir);
    ::close(dir);
  }
}

// NAME.tmp.PID.N with PID and N decimal: the names temp_name makes.
bool is_temporary_name(const std::string& name) {
  const std::size_t at = name.rfind(".tmp.");
  if (at == std::string::npos || at == 0) return false;
  const std::string rest = name.substr(at + 5);
  const std::size_t dot = rest.find('.');
  auto digits = [](const std::string& s) {
    return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
  };
  return dot != std::string::npos && digits(rest.substr(0, dot)) && digits(rest.substr(dot + 1));
}

}  // namespace

std::size_t remove_stale_temporaries(const std::string& folder) {
  std::size_t removed = 0;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(folder, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it.depth() > 1) {
      it.disable_recursion_pending();
      continue;
    }
    std::error_code type_ec;
    if (it->is_regular_file(type_ec) && is_temporary_name(it->path().filename().string())) {
      std::error_code remove_ec;
      if (std::filesystem::remove(it->path(), remove_ec)) ++removed;
    }
  }
  return removed;
}

void write_file_atomic(const std::string& path, std::string_view content) { write_atomic(path, content); }

void write_file_atomic_binary(const std::string& path, std::string_view bytes) { write_atomic(path, bytes); }

}  // namespace afloc::io

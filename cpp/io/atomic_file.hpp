#pragma once
// Whole-file writes that never leave a half-written file behind: readers (ParaView, `compare`,
// a user's `cat`) see either the old content or the new, even if the run is killed mid-write.
#include <string>
#include <string_view>

namespace afloc::io {

/// Writes content to path atomically: a temporary file in the same folder is written, fsync'ed,
/// then renamed over path (rename within one file system is atomic in POSIX), and the folder is
/// fsync'ed so the rename survives a crash. On any failure the temporary is removed, path keeps
/// its old content (or stays absent), and afloc::InputError names the path and the system error.
void write_file_atomic(const std::string& path, std::string_view content);

/// Same as write_file_atomic for binary content (bytes written unchanged; there is no text mode on POSIX,
/// the separate name says what the caller means).
void write_file_atomic_binary(const std::string& path, std::string_view bytes);

}  // namespace afloc::io

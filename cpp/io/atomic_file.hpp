#pragma once
// Whole-file writes that never leave a half-written file behind: readers (ParaView, `compare`,
// a user's `cat`) see either the old content or the new, even if the run is killed mid-write.
#include <cstddef>
#include <string>
#include <string_view>

namespace afloc::io {

/// Writes content to path atomically: a temporary file in the same folder is written, fsync'ed,
/// then renamed over path (rename within one file system is atomic in POSIX), and the folder is
/// fsync'ed so the rename survives a crash. On any failure the temporary is removed, path keeps
/// its old content (or stays absent), and afloc::IoError names the path and the system error.
void write_file_atomic(const std::string& path, std::string_view content);

/// Same as write_file_atomic for binary content (bytes written unchanged; there is no text mode on POSIX,
/// the separate name says what the caller means).
void write_file_atomic_binary(const std::string& path, std::string_view bytes);

/// Removes the temporaries that a killed writer (SIGKILL, power loss) left behind in folder and
/// its subfolders: files named `NAME.tmp.PID.N` as the writers above make them. Call it only
/// where no write is in progress (a run folder being resumed). Returns how many were removed.
std::size_t remove_stale_temporaries(const std::string& folder);

}  // namespace afloc::io

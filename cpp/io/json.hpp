#pragma once
// The little JSON the manifest needs, written by hand: string escaping and ISO 8601 times.
#include <chrono>
#include <string>
#include <string_view>

namespace afloc::io {

/// s as a JSON string literal, with quotes: ", \ and control characters escaped; valid UTF-8
/// passes through, every byte that is not part of a valid UTF-8 sequence becomes \ufffd.
std::string json_string(std::string_view s);

/// "2026-12-13T09:41:05Z" (UTC, whole seconds).
std::string iso8601_utc(std::chrono::system_clock::time_point t);

}  // namespace afloc::io

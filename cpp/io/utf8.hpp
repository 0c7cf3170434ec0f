#pragma once
// UTF-8 validity, for text that reaches a JSON file or a terminal (RFC 3629).
#include <cstddef>
#include <string_view>

namespace afloc::io {

/// Length (1-4) of the valid UTF-8 sequence that starts at s[i], or 0 if none starts there:
/// stray continuation bytes, truncated sequences, overlong forms, surrogates and code points
/// above U+10FFFF are invalid. i must be < s.size().
std::size_t utf8_sequence_length(std::string_view s, std::size_t i);

/// True if the whole of s is valid UTF-8.
bool is_valid_utf8(std::string_view s);

}  // namespace afloc::io

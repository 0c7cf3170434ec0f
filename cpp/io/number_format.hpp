#pragma once
// Text form of a Real that reads back to the identical double.
// std::to_chars without a precision gives the shortest such text: as exact as %.17g,
// but 0.1 stays "0.1" instead of "0.10000000000000001", and it ignores the C locale.
#include <string>

#include "core/real.hpp"

namespace afloc::io {

/// Longest text format_real_to can produce ("-2.2250738585072014e-308" plus margin).
inline constexpr int kMaxRealChars = 32;

/// Writes the shortest round-trip text of v into [first, first + kMaxRealChars); returns the end.
/// No allocation: the writers call it per number.
char* format_real_to(char* first, Real v);

/// Shortest round-trip text of v, e.g. "0.1", "1e-06", "1500".
std::string format_real(Real v);

}  // namespace afloc::io

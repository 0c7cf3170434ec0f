#include "io/number_format.hpp"

#include <charconv>

namespace afloc::io {

char* format_real_to(char* first, Real v) {
  // kMaxRealChars exceeds the 24 characters the shortest form of any double needs, so this cannot fail.
  return std::to_chars(first, first + kMaxRealChars, v).ptr;
}

std::string format_real(Real v) {
  char buffer[kMaxRealChars];
  return std::string(buffer, format_real_to(buffer, v));
}

}  // namespace afloc::io

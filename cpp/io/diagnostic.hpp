#pragma once
// One located error message in a case file, and the exception that carries all of them.
// Errors are collected rather than thrown one by one, so a user fixes a case file in one pass.
#include <string>
#include <vector>

#include "core/error.hpp"

namespace afloc::io {

/// One problem in a case file: where it is (file, line), which group and key, and what is wrong.
struct Diagnostic {
  std::string file;     ///< source name of the case (a path, or a label for in-memory text)
  int line = 0;         ///< 1-based line; 0 when the problem has no line (e.g. a group absent from the code's view)
  std::string group;    ///< group name without '&' (empty for errors outside any group)
  std::string key;      ///< key name (empty for errors about a whole group)
  std::string message;  ///< what is wrong and, where possible, what was expected
};

/// "FILE:LINE: &GROUP KEY: MESSAGE"; the line, group and key parts are left out when empty.
std::string format_diagnostic(const Diagnostic& d);

/// Bad case file: what() lists every diagnostic, one per line, in the order of the file.
class CaseError : public afloc::InputError {
 public:
  /// diagnostics must not be empty.
  explicit CaseError(std::vector<Diagnostic> diagnostics);
  /// Every problem found, in file order.
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace afloc::io

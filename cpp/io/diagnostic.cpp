#include "io/diagnostic.hpp"

namespace afloc::io {

std::string format_diagnostic(const Diagnostic& d) {
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a known false positive of its string
  // inlining) on `":" + std::to_string(n)` at -O2.
  std::string out = d.file;
  if (d.line > 0) out.append(":").append(std::to_string(d.line));
  out.append(": ");
  if (!d.group.empty()) {
    out.append("&").append(d.group);
    if (!d.key.empty()) out.append(" ").append(d.key);
    out.append(": ");
  } else if (!d.key.empty()) {
    out.append(d.key).append(": ");
  }
  out.append(d.message);
  return out;
}

namespace {
std::string join_diagnostics(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (std::size_t i = 0; i < diagnostics.size(); ++i) {
    if (i > 0) out += "\n";
    out += format_diagnostic(diagnostics[i]);
  }
  return out;
}
}  // namespace

CaseError::CaseError(std::vector<Diagnostic> diagnostics)
    : afloc::InputError(join_diagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

}  // namespace afloc::io

#include "io/diagnostic.hpp"

namespace afloc::io {

std::string format_diagnostic(const Diagnostic& d) {
  std::string out = d.file;
  if (d.line > 0) out += ":" + std::to_string(d.line);
  out += ": ";
  if (!d.group.empty()) {
    out += "&" + d.group;
    if (!d.key.empty()) out += " " + d.key;
    out += ": ";
  } else if (!d.key.empty()) {
    out += d.key + ": ";
  }
  out += d.message;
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

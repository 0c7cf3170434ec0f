#include "reference/plot_script.hpp"

#include <cstdlib>
#include <filesystem>

#ifndef AFLOC_SCRIPTS_DIR
#define AFLOC_SCRIPTS_DIR "scripts/plots"
#endif

namespace afloc::reference {

namespace {

// Single-quote a word for /bin/sh.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

}  // namespace

std::string plot_scripts_dir() {
  if (const char* env = std::getenv("AFLOC_PLOT_SCRIPTS"); env && *env) return env;
  return AFLOC_SCRIPTS_DIR;
}

std::string python_with_matplotlib() {
  static const std::string found = [] {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("AFLOC_PYTHON"); env && *env) candidates.emplace_back(env);
    // Debian's interpreter first: python3-matplotlib installs there, while a python3 earlier
    // on PATH (pyenv, venv) may lack it.
    candidates.emplace_back("/usr/bin/python3");
    candidates.emplace_back("python3");
    for (const auto& py : candidates) {
      const std::string cmd =
          shell_quote(py) + " -c 'import matplotlib, numpy' >/dev/null 2>&1";
      if (std::system(cmd.c_str()) == 0) return py;
    }
    return std::string();
  }();
  return found;
}

bool run_plot_script(const std::string& script, const std::vector<std::string>& args,
                     std::ostream& log) {
  const std::string path = (std::filesystem::path(plot_scripts_dir()) / script).string();
  std::string arg_text;
  for (const auto& a : args) {
    arg_text += ' ';
    arg_text += shell_quote(a);
  }
  if (!std::filesystem::exists(path)) {
    log << "plots skipped: " << path << " not found (set AFLOC_PLOT_SCRIPTS to scripts/plots)\n";
    return false;
  }
  const std::string py = python_with_matplotlib();
  if (py.empty()) {
    log << "plots skipped: no python3 with matplotlib and numpy found; the CSV data is written. "
           "Install them (apt-get install python3-matplotlib, or scripts/bootstrap.sh) and run: "
           "python3 " << path << arg_text << "\n";
    return false;
  }
  const std::string cmd = shell_quote(py) + " " + shell_quote(path) + arg_text;
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    log << "plots: " << script << " failed (exit status " << rc << "); the CSV data is written\n";
    return false;
  }
  return true;
}

}  // namespace afloc::reference

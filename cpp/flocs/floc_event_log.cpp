#include "flocs/floc_event_log.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.hpp"

namespace afloc::flocs {

const char* FlocEventLog::header() { return "time_s,event,size_i,size_j,fragment_i,fragment_j,outcome"; }

FlocEventLog::FlocEventLog(const std::string& path, Real resume_after_s,
                           const std::string& history_path)
    : path_(path) {
  std::vector<std::string> kept;
  if (resume_after_s >= 0) {
    std::ifstream in(history_path.empty() ? path : history_path);
    std::string line;
    bool first = true;
    while (std::getline(in, line)) {
      if (first) {  // the header
        first = false;
        continue;
      }
      if (line.empty()) continue;
      // time_s is the first column; rows past the checkpoint are dropped.
      if (std::strtod(line.c_str(), nullptr) <= resume_after_s * (1 + 1e-12)) kept.push_back(line);
    }
  }
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw IoError("cannot create the event log '" + path + "': " + std::strerror(errno));
  std::fprintf(file_, "%s\n", header());
  for (const auto& l : kept) std::fprintf(file_, "%s\n", l.c_str());
}

FlocEventLog::~FlocEventLog() {
  if (file_) std::fclose(file_);
}

void FlocEventLog::on_collision(Real time_s, long size_i, long size_j, bool coalesced) {
  // %.17g: the times round-trip, so a restart filters the rows exactly.
  std::fprintf(file_, "%.17g,%d,%ld,%ld,0,0,%d\n", time_s, kEventCollision, size_i, size_j, coalesced ? 1 : 0);
  ++events_;
}

void FlocEventLog::on_break(Real time_s, long size, long fragment_i, long fragment_j, bool shearing) {
  std::fprintf(file_, "%.17g,%d,%ld,0,%ld,%ld,%d\n", time_s, kEventBreak, size, fragment_i, fragment_j,
               shearing ? kOutcomeShearing : kOutcomeStraining);
  ++events_;
}

void FlocEventLog::flush() {
  if (std::fflush(file_) != 0) throw IoError("cannot write the event log '" + path_ + "': " + std::strerror(errno));
}

}  // namespace afloc::flocs

#pragma once
// `asphaltene-floc ensemble CASE --seeds N [--set group.key=v1,v2,...]... [--processes P]
//  [--ensemble-seed S] [--output DIR] [--no-plots]` and `asphaltene-floc ensemble --restart DIR
//  [--processes P] [--no-plots]` (docs/ensembles.md).
#include <ostream>

namespace afloc::ensemble {

/// Runs the command; argv[1] is "ensemble". Returns 0 when every member completed, 2 when the
/// ensemble was stopped by a signal (resume with --restart), 3 when a member failed (the others
/// ran; the reasons are in ensemble.json and on `log`). Bad input throws (io::CaseError /
/// InputError), before anything runs.
int run_ensemble_command(int argc, char** argv, std::ostream& log);

}  // namespace afloc::ensemble

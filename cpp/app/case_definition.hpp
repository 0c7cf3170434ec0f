#pragma once
// The case-file schema: one namelist group per module of the paper, every parameter of
// Tables 2 and 3 with its SI unit in its name. An optional group left out of a case switches
// its module off (docs/case_files.md).
#include "io/case_schema.hpp"

namespace afloc::app {

/// The schema of every case (built once).
const io::CaseSchema& case_schema();

/// The built-in default case (cases/default.nml, compiled into the executable).
const char* default_case_text();

}  // namespace afloc::app

#pragma once
// The DEM's own checkpoint sections (docs/checkpoint.md): the clock and counters ("dem"), the
// primaries and bodies (every array of their field visitors, then the integer lists), and the
// contact list with its tangential histories ("contacts"). The layout is that of format
// version 2, so that checkpoints written before the DEM wrote its own sections still load. The
// modules' sections (fluid, drag, coalescence, fragmentation) are tagged with the module's
// name and written by app/checkpoint.cpp through each module's CheckpointedModule interface.
#include <string>
#include <vector>

#include "dem/dem_system.hpp"
#include "io/binary_archive.hpp"

namespace afloc::dem {

/// The sections write_checkpoint_sections adds, in file order.
const std::vector<std::string>& checkpoint_section_names();

/// Adds the DEM's sections to the archive.
void write_checkpoint_sections(const DemSystem& dem, io::BinaryArchive& archive);

/// Restores the DEM (built from the same case, primaries placed) from its sections; InputError
/// naming `path` if one is missing or short, if the primary count differs from the case's, or
/// if the contents break an invariant: every array of one length, every body and primary index
/// in range, every body's primaries list intact, a finite state, a finite non-negative time.
void read_checkpoint_sections(DemSystem& dem, const io::BinaryArchive& archive, const std::string& path);

}  // namespace afloc::dem

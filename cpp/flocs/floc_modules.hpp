#pragma once
// The driver's entry point: builds the coalescence and fragmentation modules of a case around
// one shared FlocState, each module chosen by its criterion's registry entry. A null parameters
// pointer, or the criterion "none", switches that module off (fragmentation without
// coalescence is allowed; it then has no flocs to check).
//   auto m = flocs::make_floc_modules(&coalescence, &fragmentation);
//   dem.set_coalescence(std::move(m.coalescence));
//   dem.set_fragmentation(std::move(m.fragmentation));
//   ... m.state->statistics(), m.state->bonds().bond_list() for the time series and restarts.
#include <memory>

#include "flocs/coalescence_energy_barrier.hpp"
#include "flocs/floc_state.hpp"
#include "flocs/fragmentation_bond_strength.hpp"

namespace afloc::flocs {

struct FlocModules {
  std::unique_ptr<dem::CoalescenceModel> coalescence;      ///< null if off
  std::unique_ptr<dem::FragmentationModel> fragmentation;  ///< null if off
  std::shared_ptr<FlocState> state;                        ///< always present
};

/// Throws InputError for bad parameters (see the two constructors).
FlocModules make_floc_modules(const CoalescenceParameters* coalescence,
                              const FragmentationParameters* fragmentation);

}  // namespace afloc::flocs

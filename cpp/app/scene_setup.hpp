#pragma once
// From a checked case to a ready-to-run scene: the DEM with the modules the case switches on
// (fluid sampler, drag, coalescence, fragmentation), primaries placed, derived scene measures.
// Semantic errors (a time step that does not resolve contacts, a domain too short for the
// contact search, too many primaries to place) are reported against the case key at fault.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/case_config.hpp"
#include "coupling/coupled_flow.hpp"
#include "dem/dem_system.hpp"
#include "flocs/floc_measures.hpp"
#include "flocs/floc_state.hpp"
#include "io/case_schema.hpp"

namespace afloc::app {

/// Derived quantities of the scene (scene.txt of the run folder, docs/architecture.md).
struct SceneSummary {
  std::vector<std::pair<std::string, Real>> entries;
  [[nodiscard]] std::string text() const;
};

struct Scene {
  std::unique_ptr<dem::DemSystem> dem;
  std::shared_ptr<flocs::FlocState> flocs;  ///< null when coalescence and fragmentation are off
  flocs::FlocRadius floc_radius = flocs::FlocRadius::gyration;
  Real primary_radius_m = 0;
  SceneSummary summary;
  /// The solved flow (owned by the DEM as its fluid sampler); null for a prescribed flow.
  coupling::CoupledFlow* coupled_flow = nullptr;
  Real fluid_time_step_s = 0;
  flow::StepReport start_report;  ///< the steady solve of the developed flow
};

/// Builds the scene of a case from its typed configuration (read_case_config(c)); throws
/// io::CaseError naming the key of c at fault.
Scene build_scene(const io::Case& c, const CaseConfig& config);
/// build_scene(c, read_case_config(c)).
Scene build_scene(const io::Case& c);

}  // namespace afloc::app

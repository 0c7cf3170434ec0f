#pragma once
// Drag laws as DEM modules, chosen by name (registry with a "none" entry).
#include <memory>
#include <string>
#include <vector>

#include "core/registry.hpp"
#include "dem/modules.hpp"
#include "drag/drag_correlations.hpp"

namespace afloc::drag {

/// A drag law built for a fluid; null for "none".
using DragFactory = std::unique_ptr<dem::DragLaw> (*)(const FluidProperties& fluid);
/// &drag model: "gidaspow" (Table 1, switch at eps = 0.8), "gidaspow_blend"
/// (Huilin-Gidaspow), "stokes" (dilute creeping flow), "none".
const Registry<DragFactory>& drag_law_registry();

/// drag_law_registry().at(name)(fluid): the drag law of that name; nullptr for "none". Throws
/// InputError for an unknown name.
std::unique_ptr<dem::DragLaw> make_drag_law(const std::string& name, const FluidProperties& fluid);

}  // namespace afloc::drag

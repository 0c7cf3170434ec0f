// DemSystem::reorder: the one path by which primaries and bodies are renumbered (a re-sort
// into spatial order, issue 12). Everything that holds a primary or body index is told here,
// in one pass; docs/architecture.md "Spatial order of the stores".
#include <algorithm>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "dem/dem_system.hpp"
#include "dem/renumbering.hpp"
#include "dem/spatial_order.hpp"

namespace afloc::dem {
namespace {

// The inverse of a gather order (new_index[order[k]] = k); InputError if order is not a
// permutation of 0..n-1.
std::vector<Index> inverse_of(std::span<const Index> order, std::size_t n, const char* what) {
  if (order.size() != n) {
    throw InputError(std::string("reorder: the ") + what + " order must list every one of them once");
  }
  std::vector<Index> inverse(n, kNone);
  for (std::size_t k = 0; k < n; ++k) {
    const Index old = order[k];
    if (old < 0 || static_cast<std::size_t>(old) >= n || inverse[static_cast<std::size_t>(old)] != kNone) {
      throw InputError(std::string("reorder: the ") + what + " order is not a permutation");
    }
    inverse[static_cast<std::size_t>(old)] = static_cast<Index>(k);
  }
  return inverse;
}

}  // namespace

void DemSystem::reorder(std::span<const Index> primary_order, std::span<const Index> body_order) {
  PrimaryStore& p = primaries_;
  BodyStore& b = bodies_;
  const std::vector<Index> new_primary = inverse_of(primary_order, static_cast<std::size_t>(p.size()), "primary");
  const std::vector<Index> new_body = inverse_of(body_order, static_cast<std::size_t>(b.size()), "body");
  Renumbering r;
  r.serial = ++counters_.resorts;
  r.primary_order = primary_order;
  r.new_primary = new_primary;
  r.body_order = body_order;
  r.new_body = new_body;

  // The stores: every field through the visitors, then the index fields, mapped.
  p.for_each_real_array([&](std::vector<Real>& v) { r.permute_primaries(v); });
  r.permute_primaries(p.wall_touching);
  r.permute_primaries(p.id);
  r.permute_primaries(p.fluid_rotation_rad_per_s);  // empty without a hydrodynamic torque
  r.permute_primaries(p.body);
  r.permute_primaries(p.next);
  for (Index& k : p.body) k = r.body(k);
  for (Index& i : p.next) i = r.primary(i);
  b.for_each_real_array([&](std::vector<Real>& v) { r.permute_bodies(v); });
  r.permute_bodies(b.first);
  r.permute_bodies(b.count);
  r.permute_bodies(b.fine_step);
  for (Index& i : b.first) i = r.primary(i);
  b.resize(b.size());  // the same size: a new generation, so body lists go stale

  // The DEM's own per-primary data and index lists.
  r.permute_primaries(gravity_mass_kg_);
  r.permute_primaries(rotational_resistance_N_m_s_);
  for (auto* entries : {&contact_entries_, &kick_corrections_}) {
    for (ContactEntry& e : *entries) e.primary = r.primary(e.primary);
  }
  new_contacts_.clear();  // candidate indices of the last force pass: the candidates are re-sorted
  contacts_.renumber(new_primary);
  free_.invalidate();
  for (auto* levels : {&level_scopes_, &level_sets_, &level_free_sets_}) {
    for (StepSelection& s : *levels) s.invalidate();
  }

  // The modules (the free flights are scratch of one macro step: predicted afresh at its start).
  for (CheckpointedModule* m : {static_cast<CheckpointedModule*>(fluid_.get()),
                                static_cast<CheckpointedModule*>(drag_.get()),
                                static_cast<CheckpointedModule*>(coalescence_.get()),
                                static_cast<CheckpointedModule*>(fragmentation_.get())}) {
    if (m) m->renumber(r);
  }
}

void DemSystem::reorder_spatially() {
  if (primaries_.size() == 0) return;
  // The NBS search's cell (nbs_search.cpp): a cell's neighbours are the pairs it searches.
  const Real r_max = *std::max_element(primaries_.radius_m.begin(), primaries_.radius_m.end());
  const SpatialOrder o = spatial_order(primaries_, bodies_, 2 * r_max + contacts_.skin_m());
  reorder(o.primary_order, o.body_order);
  counters_.rebuilds_at_resort = contacts_.rebuilds();
}

void DemSystem::resort_if_due() {
  const int interval = parameters_.resort_interval_rebuilds;
  if (interval > 0 &&
      contacts_.rebuilds() - counters_.rebuilds_at_resort >= static_cast<std::uint64_t>(interval)) {
    reorder_spatially();
  }
}

}  // namespace afloc::dem

#include "dem/dem_checkpoint.hpp"

#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace afloc::dem {
namespace {

// The arrays of the stores, in the order of their field visitors (format version 2).
template <class Store>
auto real_arrays(Store& p) {
  std::vector<decltype(&p.x_m)> arrays;
  p.for_each_real_array([&](auto& v) { arrays.push_back(&v); });
  return arrays;
}

[[noreturn]] void corrupt(const std::string& path, const std::string& what) {
  throw InputError(path + ": not a valid checkpoint: " + what);
}

bool valid_index(Index i, std::size_t n) { return i >= 0 && static_cast<std::size_t>(i) < n; }

// Every index of the restored stores and contact list within its range, every body's list of
// primaries intact: a file with a valid checksum but wrong contents is refused, not run.
void check_restored_dem(const DemSystem& dem, const std::string& path) {
  const PrimaryStore& p = dem.primaries();
  const BodyStore& b = dem.bodies();
  const std::size_t n = p.radius_m.size(), nb = b.mass_kg.size();
  for (auto* v : real_arrays(p))
    if (v->size() != n) corrupt(path, "the per-primary arrays differ in length");
  if (p.body.size() != n || p.next.size() != n || p.wall_touching.size() != n || p.id.size() != n)
    corrupt(path, "the per-primary arrays differ in length");
  {  // the ids name every primary once
    std::vector<std::uint8_t> seen(n, 0);
    for (const Index id : p.id) {
      if (!valid_index(id, n) || seen[static_cast<std::size_t>(id)]++)
        corrupt(path, "the primary ids are not a permutation of the primaries");
    }
  }
  for (auto* v : real_arrays(b))
    if (v->size() != nb) corrupt(path, "the per-body arrays differ in length");
  if (b.first.size() != nb || b.count.size() != nb) corrupt(path, "the per-body arrays differ in length");
  if (nb > n || (n > 0 && nb == 0)) corrupt(path, std::to_string(nb) + " bodies for " + std::to_string(n) + " primaries");
  for (std::size_t i = 0; i < n; ++i) {
    if (!valid_index(p.body[i], nb)) corrupt(path, "primary " + std::to_string(i) + " belongs to no body");
    if (p.next[i] != kNone && !valid_index(p.next[i], n))
      corrupt(path, "primary " + std::to_string(i) + " links to a primary out of range");
    if (!std::isfinite(p.x_m[i]) || !std::isfinite(p.y_m[i]) || !(p.radius_m[i] > 0) || !(p.mass_kg[i] > 0))
      corrupt(path, "primary " + std::to_string(i) + " has a non-finite position or a non-positive size");
  }
  std::size_t members = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    if (b.count[k] < 1 || static_cast<std::size_t>(b.count[k]) > n)
      corrupt(path, "body " + std::to_string(k) + " has " + std::to_string(b.count[k]) + " primaries");
    // The list from first must visit count primaries of this body and end: no cycle, no stray.
    Index i = b.first[k];
    for (Index m = 0; m < b.count[k]; ++m) {
      if (!valid_index(i, n) || p.body[static_cast<std::size_t>(i)] != static_cast<Index>(k))
        corrupt(path, "the primaries list of body " + std::to_string(k) + " is broken");
      i = p.next[static_cast<std::size_t>(i)];
    }
    if (i != kNone) corrupt(path, "the primaries list of body " + std::to_string(k) + " is longer than its count");
    members += static_cast<std::size_t>(b.count[k]);
    if (!std::isfinite(b.x_m[k]) || !std::isfinite(b.y_m[k]) || !std::isfinite(b.vx_m_per_s[k]) ||
        !std::isfinite(b.vy_m_per_s[k]) || !std::isfinite(b.omega_rad_per_s[k]) || !(b.mass_kg[k] > 0))
      corrupt(path, "body " + std::to_string(k) + " has a non-finite state or a non-positive mass");
  }
  if (members != n) corrupt(path, "the bodies hold " + std::to_string(members) + " of " + std::to_string(n) + " primaries");
  const auto& contacts = dem.contacts();
  for (const auto& c : contacts.candidates())
    if (!valid_index(c.i, n) || !valid_index(c.j, n) || c.i >= c.j)
      corrupt(path, "a contact candidate names primaries out of range");
  for (const auto* list : {&contacts.near_lower(), &contacts.near_upper()})
    for (const Index i : *list)
      if (!valid_index(i, n)) corrupt(path, "a boundary contact list names a primary out of range");
  for (const auto& [i, j] : contacts.carried())
    if (!valid_index(i, n) || !valid_index(j, n)) corrupt(path, "a carried contact names primaries out of range");
}

// A section read to its end: a longer one was written by another layout.
void expect_done(const io::SectionReader& r, const std::string& path) {
  if (!r.done()) corrupt(path, "section '" + r.name() + "' is longer than its contents (another format?)");
}

}  // namespace

const std::vector<std::string>& checkpoint_section_names() {
  static const std::vector<std::string> names{"dem", "primaries", "bodies", "contacts"};
  return names;
}

void write_checkpoint_sections(const DemSystem& dem, io::BinaryArchive& a) {
  {
    io::SectionWriter w;
    w.put(dem.time_s());
    const DemCounters& c = dem.counters();
    w.put(c.steps);
    w.put(c.collisions);
    w.put(c.wall_collisions);
    w.put(c.touching);
    w.put(c.max_overlap_fraction);
    w.put(c.macro_steps);
    w.put(c.fine_body_steps);
    w.put(c.body_macro_steps);
    w.put(c.fine_body_macro_steps);
    w.put(c.missed_contacts);
    w.put(c.fine_bodies);
    w.put(c.encounters);  // appended: a checkpoint without it restarts the count at 0
    w.put(c.resorts);  // appended: without them, no re-sort has happened
    w.put(c.rebuilds_at_resort);
    a.add("dem", w);
  }
  {
    io::SectionWriter w;
    const PrimaryStore& p = dem.primaries();
    for (auto* v : real_arrays(p)) w.put_vector(*v);
    w.put_vector(p.body);
    w.put_vector(p.next);
    w.put_vector(p.wall_touching);
    w.put_vector(p.id);  // appended: a checkpoint without ids is in creation order
    a.add("primaries", w);
  }
  {
    io::SectionWriter w;
    const BodyStore& b = dem.bodies();
    for (auto* v : real_arrays(b)) w.put_vector(*v);
    w.put_vector(b.first);
    w.put_vector(b.count);
    a.add("bodies", w);
  }
  {
    io::SectionWriter w;
    // field by field: the struct has padding bytes that must not reach the file
    const auto& cands = dem.contacts().candidates();
    std::vector<Index> ci, cj;
    std::vector<Real> xi;
    std::vector<std::uint8_t> touching;
    std::vector<Real> memory;  // the seven reals of ContactMemory per candidate
    for (const auto& c : cands) {
      ci.push_back(c.i);
      cj.push_back(c.j);
      xi.push_back(c.tangential_overlap_m);
      touching.push_back(c.touching ? 1 : 0);
      const ContactMemory& m = c.last;
      memory.insert(memory.end(), {m.overlap_m, m.normal_spring_N, m.normal_damping_N,
                                   m.tangential_spring_N, m.tangential_damping_N, m.nx, m.ny});
    }
    w.put_vector(ci);
    w.put_vector(cj);
    w.put_vector(xi);
    w.put_vector(touching);
    w.put_vector(memory);
    w.put_vector(dem.contacts().near_lower());
    w.put_vector(dem.contacts().near_upper());
    w.put(dem.contacts().rebuilds());
    std::vector<Index> carried;  // pairs flattened (std::pair is not trivially copyable)
    for (const auto& [i, j] : dem.contacts().carried()) {
      carried.push_back(i);
      carried.push_back(j);
    }
    w.put_vector(carried);
    w.put<std::uint8_t>(dem.contacts().valid() ? 1 : 0);
    w.put(dem.contacts().skin_m());  // the multi-rate step sizes the skin to its macro step
    std::vector<std::uint32_t> encounter_contacts;  // appended after the skin
    for (const auto& c : cands) encounter_contacts.push_back(c.encounter_contacts);
    w.put_vector(encounter_contacts);
    w.put(dem.contacts().merged_since_rebuild());  // appended after the encounters
    a.add("contacts", w);
  }
}

void read_checkpoint_sections(DemSystem& dem, const io::BinaryArchive& a, const std::string& path) {
  {
    auto r = a.section("primaries");
    auto& p = dem.primaries();
    const auto n = p.radius_m.size();
    for (auto* v : real_arrays(p)) *v = r.get_vector<Real>();
    p.body = r.get_vector<Index>();
    p.next = r.get_vector<Index>();
    p.wall_touching = r.get_vector<std::uint8_t>();
    if (r.done()) {
      p.id.resize(p.radius_m.size());
      std::iota(p.id.begin(), p.id.end(), Index(0));
    } else {
      p.id = r.get_vector<Index>();
    }
    expect_done(r, path);
    if (p.radius_m.size() != n) {
      throw InputError(path + ": the checkpoint holds " + std::to_string(p.radius_m.size()) +
                       " primaries, the case " + std::to_string(n) + ": not this run's checkpoint");
    }
  }
  {
    auto r = a.section("bodies");
    auto& b = dem.bodies();
    for (auto* v : real_arrays(b)) *v = r.get_vector<Real>();
    b.first = r.get_vector<Index>();
    b.count = r.get_vector<Index>();
    b.fine_step.assign(b.first.size(), 1);  // set afresh by every macro step
    expect_done(r, path);
  }
  {
    auto r = a.section("contacts");
    const auto ci = r.get_vector<Index>();
    const auto cj = r.get_vector<Index>();
    const auto xi = r.get_vector<Real>();
    const auto touching = r.get_vector<std::uint8_t>();
    const auto memory = r.get_vector<Real>();
    if (cj.size() != ci.size() || xi.size() != ci.size() || touching.size() != ci.size() ||
        memory.size() != 7 * ci.size()) {
      throw InputError(path + ": inconsistent contact section");
    }
    std::vector<ContactCandidate> candidates(ci.size());
    for (std::size_t k = 0; k < ci.size(); ++k) {
      const Real* m = memory.data() + 7 * k;
      candidates[k] = {ci[k], cj[k], xi[k], touching[k] != 0, 0u,
                       ContactMemory{m[0], m[1], m[2], m[3], m[4], m[5], m[6]}};
    }
    auto lower = r.get_vector<Index>();
    auto upper = r.get_vector<Index>();
    const auto rebuilds = r.get<std::uint64_t>();
    const auto flat = r.get_vector<Index>();
    std::vector<CandidatePair> carried;
    for (std::size_t k = 0; k + 1 < flat.size(); k += 2) carried.emplace_back(flat[k], flat[k + 1]);
    const bool valid = r.get<std::uint8_t>() != 0;
    // A checkpoint written before the skin was saved has the case's skin.
    if (!r.done()) {
      const Real skin_m = r.get<Real>();
      if (!(skin_m >= 0) || !std::isfinite(skin_m)) {
        corrupt(path, "the contact-list skin " + std::to_string(skin_m) +
                          " m is not a finite length >= 0");
      }
      dem.contacts().set_skin(skin_m);
    }
    // A checkpoint written before encounters were counted has no open encounter.
    if (!r.done()) {
      const auto encounter_contacts = r.get_vector<std::uint32_t>();
      if (encounter_contacts.size() != candidates.size()) throw InputError(path + ": inconsistent contact section");
      for (std::size_t k = 0; k < candidates.size(); ++k) candidates[k].encounter_contacts = encounter_contacts[k];
    }
    // A checkpoint written before merges kept the list has none since its rebuild.
    const std::uint64_t merged_since_rebuild = r.done() ? 0 : r.get<std::uint64_t>();
    expect_done(r, path);
    dem.contacts().restore(std::move(candidates), std::move(lower), std::move(upper), rebuilds,
                           std::move(carried), valid);
    dem.contacts().set_merged_since_rebuild(merged_since_rebuild);
  }
  {
    auto r = a.section("dem");
    dem.set_time_s(r.get<Real>());
    DemCounters& c = dem.counters();
    c.steps = r.get<std::uint64_t>();
    c.collisions = r.get<std::uint64_t>();
    c.wall_collisions = r.get<std::uint64_t>();
    c.touching = r.get<Index>();
    c.max_overlap_fraction = r.get<Real>();
    c.macro_steps = r.get<std::uint64_t>();
    c.fine_body_steps = r.get<std::uint64_t>();
    c.body_macro_steps = r.get<std::uint64_t>();
    c.fine_body_macro_steps = r.get<std::uint64_t>();
    c.missed_contacts = r.get<std::uint64_t>();
    c.fine_bodies = r.get<Index>();
    c.encounters = r.done() ? 0 : r.get<std::uint64_t>();
    c.resorts = r.done() ? 0 : r.get<std::uint64_t>();
    c.rebuilds_at_resort = r.done() ? 0 : r.get<std::uint64_t>();
    expect_done(r, path);
  }
  check_restored_dem(dem, path);
  dem.prepare_modules();  // a restart does not initialise
  if (!std::isfinite(dem.time_s()) || dem.time_s() < 0) corrupt(path, "the time is not a finite, non-negative number");
}

}  // namespace afloc::dem

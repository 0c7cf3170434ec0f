#include "app/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/binary_archive.hpp"

namespace afloc::app {
namespace {

// The arrays of the stores, in a fixed order (format version 1).
template <class Store>
auto real_arrays(Store& p) {
  std::vector<decltype(&p.x_m)> arrays;
  p.for_each_real_array([&](auto& v) { arrays.push_back(&v); });
  return arrays;
}

void put_entries(io::SectionWriter& w, const std::vector<std::pair<Real, std::string>>& e) {
  w.put<std::uint64_t>(e.size());
  for (const auto& [t, f] : e) {
    w.put(t);
    w.put_string(f);
  }
}

std::vector<std::pair<Real, std::string>> get_entries(io::SectionReader& r) {
  const auto n = r.get<std::uint64_t>();
  // each entry takes at least a time and a string length: a corrupt count is caught before allocating
  if (n > r.remaining() / (sizeof(Real) + sizeof(std::uint64_t)))
    throw InputError("checkpoint section '" + r.name() + "' is shorter than its contents");
  std::vector<std::pair<Real, std::string>> e(static_cast<std::size_t>(n));
  for (auto& [t, f] : e) {
    t = r.get<Real>();
    f = r.get_string();
  }
  return e;
}

// A module's section: the module's own name (the model chosen in its category), then its state.
template <class Module>
void put_module(io::BinaryArchive& a, const std::string& category, const Module* m) {
  if (m == nullptr) return;
  io::SectionWriter w;
  w.put_string(m->name());
  w.put_string(m->checkpoint_state());
  a.add(category, w);
}

template <class Module>
void get_module(const io::BinaryArchive& a, const std::string& category, Module* m, const std::string& path) {
  if (m == nullptr) {
    if (a.has(category))
      throw InputError(path + ": the checkpoint holds the state of a " + category +
                       " module that this case does not switch on");
    return;
  }
  if (!a.has(category))
    throw InputError(path + ": the checkpoint has no state of the " + category + " module '" + m->name() +
                     "' that this case switches on");
  auto r = a.section(category);
  const std::string written_by = r.get_string();
  if (written_by != m->name())
    throw InputError(path + ": the checkpoint's " + category + " module is '" + written_by + "', this case's is '" +
                     m->name() + "'");
  const std::string state = r.get_string();
  try {
    m->restore_state(state);
  } catch (const InputError& e) {
    throw InputError(path + ": the state of the " + category + " module '" + m->name() + "' is corrupt (" + e.what() + ")");
  }
}

// FNV-1a, 64 bits: a cheap fingerprint of the case text (not a cryptographic hash).
std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

// The first line in which two canonical case texts differ, for the refusal message.
std::pair<std::string, std::string> first_difference(const std::string& a, const std::string& b) {
  std::size_t ia = 0, ib = 0;
  while (ia < a.size() || ib < b.size()) {
    const std::size_t ea = std::min(a.find('\n', ia), a.size()), eb = std::min(b.find('\n', ib), b.size());
    const std::string la = a.substr(ia, ea - ia), lb = b.substr(ib, eb - ib);
    if (la != lb) return {la.empty() ? "(nothing)" : la, lb.empty() ? "(nothing)" : lb};
    ia = ea + 1;
    ib = eb + 1;
  }
  return {"", ""};
}

[[noreturn]] void corrupt(const std::string& path, const std::string& what) {
  throw InputError(path + ": not a valid checkpoint: " + what);
}

bool valid_index(dem::Index i, std::size_t n) { return i >= 0 && static_cast<std::size_t>(i) < n; }

// Every index of the restored stores and contact list within its range, every body's list of
// primaries intact: a file with a valid checksum but wrong contents is refused, not run.
void check_restored_dem(const dem::DemSystem& dem, const std::string& path) {
  const dem::PrimaryStore& p = dem.primaries();
  const dem::BodyStore& b = dem.bodies();
  const std::size_t n = p.radius_m.size(), nb = b.mass_kg.size();
  for (auto* v : real_arrays(p))
    if (v->size() != n) corrupt(path, "the per-primary arrays differ in length");
  if (p.body.size() != n || p.next.size() != n || p.wall_touching.size() != n)
    corrupt(path, "the per-primary arrays differ in length");
  for (auto* v : real_arrays(b))
    if (v->size() != nb) corrupt(path, "the per-body arrays differ in length");
  if (b.first.size() != nb || b.count.size() != nb) corrupt(path, "the per-body arrays differ in length");
  if (nb > n || (n > 0 && nb == 0)) corrupt(path, std::to_string(nb) + " bodies for " + std::to_string(n) + " primaries");
  for (std::size_t i = 0; i < n; ++i) {
    if (!valid_index(p.body[i], nb)) corrupt(path, "primary " + std::to_string(i) + " belongs to no body");
    if (p.next[i] != dem::kNone && !valid_index(p.next[i], n))
      corrupt(path, "primary " + std::to_string(i) + " links to a primary out of range");
    if (!std::isfinite(p.x_m[i]) || !std::isfinite(p.y_m[i]) || !(p.radius_m[i] > 0) || !(p.mass_kg[i] > 0))
      corrupt(path, "primary " + std::to_string(i) + " has a non-finite position or a non-positive size");
  }
  std::size_t members = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    if (b.count[k] < 1 || static_cast<std::size_t>(b.count[k]) > n)
      corrupt(path, "body " + std::to_string(k) + " has " + std::to_string(b.count[k]) + " primaries");
    // The list from first must visit count primaries of this body and end: no cycle, no stray.
    dem::Index i = b.first[k];
    for (dem::Index m = 0; m < b.count[k]; ++m) {
      if (!valid_index(i, n) || p.body[static_cast<std::size_t>(i)] != static_cast<dem::Index>(k))
        corrupt(path, "the primaries list of body " + std::to_string(k) + " is broken");
      i = p.next[static_cast<std::size_t>(i)];
    }
    if (i != dem::kNone) corrupt(path, "the primaries list of body " + std::to_string(k) + " is longer than its count");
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
    for (const dem::Index i : *list)
      if (!valid_index(i, n)) corrupt(path, "a boundary contact list names a primary out of range");
  for (const auto& [i, j] : contacts.carried())
    if (!valid_index(i, n) || !valid_index(j, n)) corrupt(path, "a carried contact names primaries out of range");
}

}  // namespace

std::string checkpoint_path(const std::string& run_folder) { return run_folder + "/checkpoint.bin"; }

std::string checkpoint_case_identity(const io::Case& c) { return c.canonical_text({{"run", "end_time_s"}}); }

void write_checkpoint(const std::string& run_folder, const io::Case& the_case, const Scene& scene, const DriverState& d) {
  const dem::DemSystem& dem = *scene.dem;
  io::BinaryArchive a;
  {
    io::SectionWriter w;
    const std::string identity = checkpoint_case_identity(the_case);
    w.put(fnv1a64(identity));
    w.put_string(identity);
    a.add("case", w);
  }
  {
    io::SectionWriter w;
    w.put(dem.time_s());
    const dem::DemCounters& c = dem.counters();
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
    a.add("dem", w);
  }
  {
    io::SectionWriter w;
    const dem::PrimaryStore& p = dem.primaries();
    for (auto* v : real_arrays(p)) w.put_vector(*v);
    w.put_vector(p.body);
    w.put_vector(p.next);
    w.put_vector(p.wall_touching);
    a.add("primaries", w);
  }
  {
    io::SectionWriter w;
    const dem::BodyStore& b = dem.bodies();
    for (auto* v : real_arrays(b)) w.put_vector(*v);
    w.put_vector(b.first);
    w.put_vector(b.count);
    a.add("bodies", w);
  }
  {
    io::SectionWriter w;
    // field by field: the struct has padding bytes that must not reach the file
    const auto& cands = dem.contacts().candidates();
    std::vector<dem::Index> ci, cj;
    std::vector<Real> xi;
    std::vector<std::uint8_t> touching;
    std::vector<Real> memory;  // the seven reals of ContactMemory per candidate
    for (const auto& c : cands) {
      ci.push_back(c.i);
      cj.push_back(c.j);
      xi.push_back(c.tangential_overlap_m);
      touching.push_back(c.touching ? 1 : 0);
      const dem::ContactMemory& m = c.last;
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
    std::vector<dem::Index> carried;  // pairs flattened (std::pair is not trivially copyable)
    for (const auto& [i, j] : dem.contacts().carried()) {
      carried.push_back(i);
      carried.push_back(j);
    }
    w.put_vector(carried);
    w.put<std::uint8_t>(dem.contacts().valid() ? 1 : 0);
    w.put(dem.contacts().skin_m());  // the multi-rate step sizes the skin to its macro step
    a.add("contacts", w);
  }
  put_module(a, "fluid", dem.fluid());  // category names are the section names
  put_module(a, "drag", dem.drag());
  put_module(a, "coalescence", dem.coalescence());
  put_module(a, "fragmentation", dem.fragmentation());
  {
    io::SectionWriter w;
    w.put(d.collisions_at_last_row);
    w.put(d.time_at_last_row);
    w.put(d.psd_count);
    w.put(d.fluid_steps);
    w.put(d.fluid_not_converged);
    w.put(d.last_outer_iterations);
    put_entries(w, d.particle_snapshots);
    put_entries(w, d.fluid_snapshots);
    a.add("driver", w);
  }
  io::write_file_atomic_binary(checkpoint_path(run_folder), a.serialise());
}

DriverState read_checkpoint(const std::string& run_folder, const io::Case& the_case, Scene& scene) {
  const std::string path = checkpoint_path(run_folder);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": no checkpoint to restart from");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const io::BinaryArchive a = io::BinaryArchive::parse(bytes.str(), path);
  dem::DemSystem& dem = *scene.dem;
  {
    // The case first: a checkpoint of another case is refused before any state is touched.
    auto r = a.section("case");
    const auto hash = r.get<std::uint64_t>();
    const std::string written = r.get_string();
    const std::string here = checkpoint_case_identity(the_case);
    if (hash != fnv1a64(written)) corrupt(path, "the case fingerprint does not match the case text it records");
    if (hash != fnv1a64(here) || written != here) {
      const auto [was, is] = first_difference(written, here);
      throw InputError(path + ": the checkpoint was written by another case (only &run end_time_s may change "
                       "for a restart): the checkpoint has `" + was + "`, this case `" + is + "`");
    }
  }
  {
    auto r = a.section("primaries");
    auto& p = dem.primaries();
    const auto n = p.radius_m.size();
    for (auto* v : real_arrays(p)) *v = r.get_vector<Real>();
    p.body = r.get_vector<dem::Index>();
    p.next = r.get_vector<dem::Index>();
    p.wall_touching = r.get_vector<std::uint8_t>();
    if (p.radius_m.size() != n) {
      throw InputError(path + ": the checkpoint holds " + std::to_string(p.radius_m.size()) +
                       " primaries, the case " + std::to_string(n) + ": not this run's checkpoint");
    }
  }
  {
    auto r = a.section("bodies");
    auto& b = dem.bodies();
    for (auto* v : real_arrays(b)) *v = r.get_vector<Real>();
    b.first = r.get_vector<dem::Index>();
    b.count = r.get_vector<dem::Index>();
    b.fine_step.assign(b.first.size(), 1);  // set afresh by every macro step
  }
  {
    auto r = a.section("contacts");
    const auto ci = r.get_vector<dem::Index>();
    const auto cj = r.get_vector<dem::Index>();
    const auto xi = r.get_vector<Real>();
    const auto touching = r.get_vector<std::uint8_t>();
    const auto memory = r.get_vector<Real>();
    if (cj.size() != ci.size() || xi.size() != ci.size() || touching.size() != ci.size() ||
        memory.size() != 7 * ci.size()) {
      throw InputError(path + ": inconsistent contact section");
    }
    std::vector<dem::ContactCandidate> candidates(ci.size());
    for (std::size_t k = 0; k < ci.size(); ++k) {
      const Real* m = memory.data() + 7 * k;
      candidates[k] = {ci[k], cj[k], xi[k], touching[k] != 0,
                       dem::ContactMemory{m[0], m[1], m[2], m[3], m[4], m[5], m[6]}};
    }
    auto lower = r.get_vector<dem::Index>();
    auto upper = r.get_vector<dem::Index>();
    const auto rebuilds = r.get<std::uint64_t>();
    const auto flat = r.get_vector<dem::Index>();
    std::vector<dem::CandidatePair> carried;
    for (std::size_t k = 0; k + 1 < flat.size(); k += 2) carried.emplace_back(flat[k], flat[k + 1]);
    const bool valid = r.get<std::uint8_t>() != 0;
    // A checkpoint written before the skin was saved has the parameter's skin.
    if (!r.done()) {
      const Real skin_m = r.get<Real>();
      if (!(skin_m >= 0) || !std::isfinite(skin_m)) {
        throw InputError(path + ": contact section: the contact-list skin " + std::to_string(skin_m) +
                         " m is not a finite length >= 0");
      }
      dem.contacts().set_skin(skin_m);
    }
    dem.contacts().restore(std::move(candidates), std::move(lower), std::move(upper), rebuilds,
                           std::move(carried), valid);
  }
  {
    auto r = a.section("dem");
    dem.set_time_s(r.get<Real>());
    dem::DemCounters& c = dem.counters();
    c.steps = r.get<std::uint64_t>();
    c.collisions = r.get<std::uint64_t>();
    c.wall_collisions = r.get<std::uint64_t>();
    c.touching = r.get<dem::Index>();
    c.max_overlap_fraction = r.get<Real>();
    c.macro_steps = r.get<std::uint64_t>();
    c.fine_body_steps = r.get<std::uint64_t>();
    c.body_macro_steps = r.get<std::uint64_t>();
    c.fine_body_macro_steps = r.get<std::uint64_t>();
    c.missed_contacts = r.get<std::uint64_t>();
    c.fine_bodies = r.get<dem::Index>();
  }
  get_module(a, "fluid", dem.fluid(), path);
  get_module(a, "drag", dem.drag(), path);
  get_module(a, "coalescence", dem.coalescence(), path);
  get_module(a, "fragmentation", dem.fragmentation(), path);
  check_restored_dem(dem, path);
  if (!std::isfinite(dem.time_s()) || dem.time_s() < 0) corrupt(path, "the time is not a finite, non-negative number");
  DriverState d;
  auto r = a.section("driver");
  d.collisions_at_last_row = r.get<std::uint64_t>();
  d.time_at_last_row = r.get<Real>();
  d.psd_count = r.get<std::uint64_t>();
  d.fluid_steps = r.get<std::uint64_t>();
  d.fluid_not_converged = r.get<std::uint64_t>();
  d.last_outer_iterations = r.get<std::int64_t>();
  d.particle_snapshots = get_entries(r);
  d.fluid_snapshots = get_entries(r);
  return d;
}

}  // namespace afloc::app

#include "app/checkpoint.hpp"

#include <fstream>
#include <sstream>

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
  std::vector<std::pair<Real, std::string>> e(r.get<std::uint64_t>());
  for (auto& [t, f] : e) {
    t = r.get<Real>();
    f = r.get_string();
  }
  return e;
}

void put_module(io::BinaryArchive& a, const std::string& name, const dem::CheckpointedModule* m) {
  if (m == nullptr) return;
  io::SectionWriter w;
  w.put_string(m->checkpoint_state());
  a.add(name, w);
}

void get_module(const io::BinaryArchive& a, const std::string& name, dem::CheckpointedModule* m,
                const std::string& path) {
  if (m == nullptr) return;
  if (!a.has(name)) throw InputError(path + ": the checkpoint has no state of module '" + name + "' that this case switches on");
  auto r = a.section(name);
  m->restore_state(r.get_string());
}

}  // namespace

std::string checkpoint_path(const std::string& run_folder) { return run_folder + "/checkpoint.bin"; }

void write_checkpoint(const std::string& run_folder, const Scene& scene, const DriverState& d) {
  const dem::DemSystem& dem = *scene.dem;
  io::BinaryArchive a;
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
    a.add("contacts", w);
  }
  put_module(a, "fluid", dem.fluid());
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

DriverState read_checkpoint(const std::string& run_folder, Scene& scene) {
  const std::string path = checkpoint_path(run_folder);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": no checkpoint to restart from");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const io::BinaryArchive a = io::BinaryArchive::parse(bytes.str(), path);
  dem::DemSystem& dem = *scene.dem;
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

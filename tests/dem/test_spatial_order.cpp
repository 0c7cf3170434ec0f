// Re-sorts of the stores into spatial order (DemSystem::reorder, dem/spatial_order.hpp,
// docs/architecture.md "Spatial order of the stores"):
//   - a re-sort is a pure renumbering: every primary's state looked up by its id, its body's,
//     the contact candidates with their histories, the boundary lists, the bonds and the drag
//     caches are what they were, bit for bit;
//   - a run with re-sorts follows the run without them to round-off, with the same events;
//   - the spatial order is what it claims: bodies by the Morton index of their first
//     primary's cell, each body's primaries contiguous in the order of its list.
// The restart across a re-sort is in tests/app/test_restart.cpp, one and two threads with
// re-sorts in tests/dem/test_threads.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include "app/case_definition.hpp"
#include "analysis/run_folder.hpp"
#include "app/checkpoint.hpp"
#include "app/run_driver.hpp"
#include "app/scene_setup.hpp"
#include "coupling/scene_stepper.hpp"
#include "dem/dem_checkpoint.hpp"
#include "dem/spatial_order.hpp"
#include "flocs/floc_measures.hpp"
#include "flocs/floc_state.hpp"
#include "io/binary_archive.hpp"
#include "io/case_schema.hpp"

namespace afloc::dem {
namespace {

// 300 primaries at an area fraction of 0.3 in a strong uniform shear (1e6 1/s) between two
// walls, with coalescence and fragmentation: contacts, wall contacts, merges and breakages
// within 1 us (the scene of tests/dem/test_threads.cpp).
const char* kShearScene = R"(&run end_time_s = 1e-6 /
&domain length_m = 4e-5, width_m = 2e-5, lower_boundary = 'wall', upper_boundary = 'wall' /
&fluid prescribed_profile = 'uniform_shear', shear_rate_1_per_s = 1e6 /
&particles count = 300, seed = 7 /
&contact /
&drag /
&coalescence /
&fragmentation /
)";

// The same primaries in the two-way coupled half channel (the scene of test_threads.cpp):
// the coupled flow's per-primary accumulators and velocity history are renumbered too.
const char* kCoupledScene = R"(&run end_time_s = 1e-6 /
&domain length_m = 4e-5, width_m = 2e-5 /
&fluid bulk_velocity_m_per_s = 3.0 /
&particles count = 300, seed = 7 /
&contact /
&drag /
&coalescence /
&fragmentation /
&coupling cells_x = 8, cells_y = 4, exchange = 'semi_implicit' /
)";

// The stores in creation order throughout (the case's default re-sorts).
const char* kNoResorts = "resort_interval_rebuilds = 0";

// The scene with `keys` added to &particles.
std::string with_particles(const std::string& keys, const char* scene = kShearScene) {
  std::string s = scene;
  const std::string key = "&particles ";
  s.insert(s.find(key) + key.size(), keys + ", ");
  return s;
}

// A scene being run: the DEM, its floc state and the stepper that advances it.
struct Running {
  /// start = false: a restart (the state comes from a checkpoint, nothing is initialised).
  explicit Running(const std::string& text, bool start = true)
      : c(io::parse_case(text, "spatial_order.nml", app::case_schema())),
        scene(app::build_scene(c)),
        stepper(*scene.dem, scene.coupled_flow, scene.fluid_time_step_s, Real(1e-6)) {
    if (start) stepper.start();
  }
  DemSystem& dem() { return *scene.dem; }
  void advance_to(Real t) { stepper.advance_to(t); }
  io::Case c;
  app::Scene scene;
  coupling::SceneStepper stepper;
};

// The whole state of a run as its checkpoint holds it: the DEM's sections and its modules'.
std::string checkpoint_of(const DemSystem& dem) {
  io::BinaryArchive a;
  write_checkpoint_sections(dem, a);
  auto put = [&](const char* name, const CheckpointedModule* m) {
    if (m != nullptr) a.add_payload(name, m->checkpoint_state());
  };
  put("fluid", dem.fluid());
  put("drag", dem.drag());
  put("coalescence", dem.coalescence());
  put("fragmentation", dem.fragmentation());
  return a.serialise();
}

// Everything the DEM holds about one primary, found through its id: its own arrays, its
// body's (the body named by its label), its body's list and its bonds as ids, its drag cache.
struct PrimaryState {
  std::vector<Real> reals, body_reals, drag_cache;
  std::vector<Index> list_ids, bond_ids;
  Index label = kNone, body_count = 0;
  int wall_touching = 0, fine_step = 0;
  bool operator==(const PrimaryState&) const = default;
};

// A contact candidate named by its ids (a < b), its stored normal oriented from b to a.
struct PairState {
  Index a, b;
  Real xi;
  bool touching;
  std::uint32_t encounter_contacts;
  Real overlap, normal_spring, normal_damping, tangential_spring, tangential_damping, nx, ny;
  bool operator==(const PairState&) const = default;
  bool operator<(const PairState& o) const { return std::tie(a, b) < std::tie(o.a, o.b); }
};

struct StateById {
  std::vector<PrimaryState> primaries;  // by id
  std::vector<PairState> pairs;         // sorted by ids
  std::vector<Index> near_lower, near_upper;
  std::vector<std::pair<Index, Index>> carried;
  Real time_s = 0;
  bool contacts_valid = false;
};

// The drag law's checkpoint: its two power caches, three reals per primary each (the layout
// of drag/drag_law.cpp), as each primary's six values.
std::vector<std::vector<Real>> drag_cache_by_index(const DemSystem& dem) {
  const std::string bytes = dem.drag()->checkpoint_state();
  std::vector<Real> s(bytes.size() / sizeof(Real));
  std::memcpy(s.data(), bytes.data(), s.size() * sizeof(Real));
  const auto n = static_cast<std::size_t>(dem.primaries().size());
  std::vector<std::vector<Real>> out(n);
  if (s.size() != 6 * n) return out;  // caches not sized yet
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = {s[3 * i], s[3 * i + 1], s[3 * i + 2], s[3 * (n + i)], s[3 * (n + i) + 1], s[3 * (n + i) + 2]};
  }
  return out;
}

StateById state_by_id(const DemSystem& dem, const flocs::FlocState& flocs) {
  const PrimaryStore& p = dem.primaries();
  const BodyStore& b = dem.bodies();
  const auto n = static_cast<std::size_t>(p.size());
  const std::vector<Index> label = body_labels(p, b);
  const auto drag = drag_cache_by_index(dem);
  StateById s;
  s.primaries.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    PrimaryState& e = s.primaries[static_cast<std::size_t>(p.id[i])];
    p.for_each_real_array([&](const std::vector<Real>& v) { e.reals.push_back(v[i]); });
    if (!p.fluid_rotation_rad_per_s.empty()) e.reals.push_back(p.fluid_rotation_rad_per_s[i]);
    const auto k = static_cast<std::size_t>(p.body[i]);
    b.for_each_real_array([&](const std::vector<Real>& v) { e.body_reals.push_back(v[k]); });
    for (Index q = b.first[k]; q != kNone; q = p.next[q]) e.list_ids.push_back(p.id[q]);
    if (static_cast<Index>(i) < flocs.bonds().primaries()) {  // sized at the first merge
      for (const Index q : flocs.bonds().partners(static_cast<Index>(i))) e.bond_ids.push_back(p.id[q]);
    }
    e.label = label[k];
    e.body_count = b.count[k];
    e.wall_touching = p.wall_touching[i];
    e.fine_step = b.fine_step[k];
    e.drag_cache = drag[i];
  }
  for (const ContactCandidate& c : dem.contacts().candidates()) {
    const Index a = p.id[c.i], bb = p.id[c.j];
    const Real flip = a < bb ? 1 : -1;  // n from the larger id to the smaller
    s.pairs.push_back({std::min(a, bb), std::max(a, bb), c.tangential_overlap_m, c.touching,
                       c.encounter_contacts, c.last.overlap_m, c.last.normal_spring_N,
                       c.last.normal_damping_N, c.last.tangential_spring_N,
                       c.last.tangential_damping_N, flip * c.last.nx, flip * c.last.ny});
  }
  std::sort(s.pairs.begin(), s.pairs.end());
  for (const Index i : dem.contacts().near_lower()) s.near_lower.push_back(p.id[i]);
  for (const Index i : dem.contacts().near_upper()) s.near_upper.push_back(p.id[i]);
  std::sort(s.near_lower.begin(), s.near_lower.end());
  std::sort(s.near_upper.begin(), s.near_upper.end());
  for (const auto& [i, j] : dem.contacts().carried()) {
    s.carried.emplace_back(std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j]));
  }
  std::sort(s.carried.begin(), s.carried.end());
  s.time_s = dem.time_s();
  s.contacts_valid = dem.contacts().valid();
  return s;
}

void expect_same_state(const StateById& x, const StateById& y) {
  ASSERT_EQ(x.primaries.size(), y.primaries.size());
  for (std::size_t id = 0; id < x.primaries.size(); ++id) {
    EXPECT_TRUE(x.primaries[id] == y.primaries[id]) << "primary id " << id;
  }
  EXPECT_TRUE(x.pairs == y.pairs);
  EXPECT_EQ(x.near_lower, y.near_lower);
  EXPECT_EQ(x.near_upper, y.near_upper);
  EXPECT_EQ(x.carried, y.carried);
  EXPECT_EQ(x.time_s, y.time_s);
  EXPECT_EQ(x.contacts_valid, y.contacts_valid);
}

// Tolerances of the run with re-sorts against the run without. Only summation orders differ
// (the contact forces summed onto a primary and a body in candidate order, a merged floc's
// centre of gravity and list head taken from the body of lower index), so each step adds a
// round-off of a few eps to the forces. Over the 1e4 steps of the run it accumulates to
// ~100 eps in the positions, and the contacts amplify it (stiff springs: a difference of
// position dx changes the force by k dx), more so in the velocities. Measured over 1 us:
// positions 3e-14 of the width, velocities 2e-12 of the largest speed, both integrators; the
// bounds leave a factor 30-50. A state carried to the wrong primary would be off by a
// primary spacing (~5e-2 of the width), a merge or break decided otherwise by a whole floc.
constexpr Real kPositionTolerance = 1e-12, kVelocityTolerance = 1e-10;

std::vector<Index> shuffled(Index n, std::mt19937& rng) {
  std::vector<Index> v(static_cast<std::size_t>(n));
  std::iota(v.begin(), v.end(), Index(0));
  std::shuffle(v.begin(), v.end(), rng);
  return v;
}

// A scene in the middle of its run: flocs, touching contacts, boundary neighbours.
void expect_busy_state(const StateById& s, const DemSystem& dem) {
  EXPECT_LT(dem.bodies().size(), dem.primaries().size());  // some flocs
  EXPECT_GT(std::count_if(s.pairs.begin(), s.pairs.end(), [](const PairState& c) { return c.touching; }), 0);
  EXPECT_GT(std::count_if(s.pairs.begin(), s.pairs.end(), [](const PairState& c) { return c.xi != 0; }), 0);
  EXPECT_FALSE(s.near_lower.empty());
  EXPECT_FALSE(s.near_upper.empty());
}

TEST(SpatialOrder, RandomReorderIsAPureRenumbering) {
  for (const char* integrator : {"uniform", "multirate"}) {
    SCOPED_TRACE(integrator);
    Running run(with_particles(std::string("integrator = '") + integrator + "', " + kNoResorts));
    run.advance_to(Real(4e-7));
    DemSystem& dem = run.dem();
    const StateById before = state_by_id(dem, *run.scene.flocs);
    expect_busy_state(before, dem);
    std::mt19937 rng(12);
    const std::vector<Index> primaries = shuffled(dem.primaries().size(), rng);
    const std::vector<Index> bodies = shuffled(dem.bodies().size(), rng);
    dem.reorder(primaries, bodies);
    // the ids moved with the primaries: new primary k is the one created as primaries[k]
    // (no re-sort before: the ids were the creation indices)
    EXPECT_TRUE(std::equal(primaries.begin(), primaries.end(), dem.primaries().id.begin()));
    expect_same_state(before, state_by_id(dem, *run.scene.flocs));
    // the candidates are sorted again, as a rebuild merges them
    const auto& c = dem.contacts().candidates();
    for (std::size_t k = 0; k < c.size(); ++k) {
      EXPECT_LT(c[k].i, c[k].j);
      if (k > 0) EXPECT_TRUE(std::tie(c[k - 1].i, c[k - 1].j) < std::tie(c[k].i, c[k].j));
    }
  }
}

TEST(SpatialOrder, ReorderRefusesWhatIsNotAPermutation) {
  Running run(kShearScene);
  DemSystem& dem = run.dem();
  const StateById before = state_by_id(dem, *run.scene.flocs);
  std::vector<Index> primaries(static_cast<std::size_t>(dem.primaries().size()));
  std::iota(primaries.begin(), primaries.end(), Index(0));
  std::vector<Index> bodies = primaries;  // 300 free primaries: as many bodies
  primaries[1] = 0;                      // 0 twice, 1 never
  EXPECT_THROW(dem.reorder(primaries, bodies), InputError);
  primaries[1] = 1;
  bodies.pop_back();
  EXPECT_THROW(dem.reorder(primaries, bodies), InputError);
  expect_same_state(before, state_by_id(dem, *run.scene.flocs));  // and nothing changed
}

// What a run's outcome is, by primary id: positions and velocities of the centres, and
// the event counts.
struct Outcome {
  std::vector<Real> x, y, vx, vy;  // by id
  std::vector<Index> label;        // the body label of each primary
  DemCounters counters;
  flocs::FlocStatistics flocs;
};

Outcome outcome_of(const DemSystem& dem, const flocs::FlocState& f) {
  const PrimaryStore& p = dem.primaries();
  const auto n = static_cast<std::size_t>(p.size());
  const std::vector<Index> label = body_labels(p, dem.bodies());
  Outcome o;
  o.x.resize(n);
  o.y.resize(n);
  o.vx.resize(n);
  o.vy.resize(n);
  o.label.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<std::size_t>(p.id[i]);
    const Vec2 v = dem.primary_velocity(static_cast<Index>(i));
    o.x[id] = p.x_m[i];
    o.y[id] = p.y_m[i];
    o.vx[id] = v.x();
    o.vy[id] = v.y();
    o.label[id] = label[static_cast<std::size_t>(p.body[i])];
  }
  o.counters = dem.counters();
  o.flocs = f.statistics();
  return o;
}

// Largest difference of positions (minimum image on the periodic axis) over the domain
// width, and of velocities over the largest speed.
struct Departure {
  Real position = 0, velocity = 0;
};

Departure departure(const Outcome& a, const Outcome& b, const Domain& d) {
  Departure out;
  Real v_max = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i) v_max = std::max(v_max, std::hypot(a.vx[i], a.vy[i]));
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    out.position = std::max(out.position, std::hypot(d.min_image_dx(a.x[i] - b.x[i]), a.y[i] - b.y[i]) / d.width_m);
    out.velocity = std::max(out.velocity, std::hypot(a.vx[i] - b.vx[i], a.vy[i] - b.vy[i]) / v_max);
  }
  return out;
}

void expect_same_events(const Outcome& a, const Outcome& b) {
  EXPECT_EQ(a.counters.steps, b.counters.steps);
  EXPECT_EQ(a.counters.macro_steps, b.counters.macro_steps);
  EXPECT_EQ(a.counters.collisions, b.counters.collisions);
  EXPECT_EQ(a.counters.encounters, b.counters.encounters);
  EXPECT_EQ(a.counters.wall_collisions, b.counters.wall_collisions);
  EXPECT_EQ(a.counters.fine_body_steps, b.counters.fine_body_steps);
  EXPECT_EQ(a.counters.missed_contacts, b.counters.missed_contacts);
  EXPECT_EQ(a.flocs.collision_attempts, b.flocs.collision_attempts);
  EXPECT_EQ(a.flocs.collision_successes, b.flocs.collision_successes);
  EXPECT_EQ(a.flocs.breakages, b.flocs.breakages);
  EXPECT_EQ(a.flocs.splits, b.flocs.splits);
  EXPECT_EQ(a.label, b.label);  // the same flocs, of the same primaries
}

TEST(SpatialOrder, RunWithResortsFollowsTheRunWithout) {
  for (const char* integrator : {"uniform", "multirate"}) {
    SCOPED_TRACE(integrator);
    const std::string base = std::string("integrator = '") + integrator + "'";
    Running plain(with_particles(base + ", " + kNoResorts));
    Running sorted(with_particles(base + ", resort_interval_rebuilds = 2"));
    Running shuffled_once(with_particles(base + ", " + kNoResorts));
    for (Running* r : {&plain, &sorted, &shuffled_once}) r->advance_to(Real(3e-7));  // same steps
    plain.advance_to(Real(1e-6));
    sorted.advance_to(Real(1e-6));
    std::mt19937 rng(3);
    shuffled_once.dem().reorder(shuffled(shuffled_once.dem().primaries().size(), rng),
                                shuffled(shuffled_once.dem().bodies().size(), rng));
    shuffled_once.advance_to(Real(1e-6));
    EXPECT_GT(sorted.dem().counters().resorts, 5u);
    const Outcome a = outcome_of(plain.dem(), *plain.scene.flocs);
    const Outcome b = outcome_of(sorted.dem(), *sorted.scene.flocs);
    const Outcome c = outcome_of(shuffled_once.dem(), *shuffled_once.scene.flocs);
    std::cout << integrator << ": collisions " << a.counters.collisions << ", merges "
              << a.flocs.collision_successes << ", breakages " << a.flocs.breakages << ", re-sorts "
              << sorted.dem().counters().resorts << "\n";
    for (const auto* o : {&b, &c}) {
      expect_same_events(a, *o);
      const Departure dep = departure(a, *o, plain.dem().domain());
      std::cout << "  departure: positions " << dep.position << " of the width, velocities "
                << dep.velocity << " of the largest speed\n";
      EXPECT_LT(dep.position, kPositionTolerance);
      EXPECT_LT(dep.velocity, kVelocityTolerance);
    }
    EXPECT_GT(a.flocs.collision_successes, 5u);
    EXPECT_GT(a.flocs.breakages, 0u);
  }
}

// A run checkpointed between re-sorts and resumed (app::write_checkpoint, read_checkpoint:
// the restart path, which does not initialise) equals the uninterrupted run, bit for bit, with
// re-sorts on both sides of the checkpoint: the ids, the re-sort schedule and the renumbered
// modules' state are all in the checkpoint.
TEST(SpatialOrder, CoupledRunWithResortsFollowsTheRunWithout) {
  Running plain(with_particles(kNoResorts, kCoupledScene));
  Running sorted(with_particles("resort_interval_rebuilds = 2", kCoupledScene));
  plain.advance_to(Real(1e-6));
  sorted.advance_to(Real(1e-6));
  EXPECT_GT(sorted.dem().counters().resorts, 5u);
  const Outcome a = outcome_of(plain.dem(), *plain.scene.flocs);
  const Outcome b = outcome_of(sorted.dem(), *sorted.scene.flocs);
  expect_same_events(a, b);
  const Departure dep = departure(a, b, plain.dem().domain());
  std::cout << "coupled: collisions " << a.counters.collisions << ", departure: positions "
            << dep.position << ", velocities " << dep.velocity << "\n";
  EXPECT_GT(a.counters.collisions, 20u);
  EXPECT_LT(dep.position, kPositionTolerance);
  EXPECT_LT(dep.velocity, kVelocityTolerance);
}

TEST(SpatialOrder, RestartAcrossResortsIsBitIdentical) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("afloc_test_spatial_order_" + std::to_string(::getpid()));
  for (const char* integrator : {"uniform", "multirate"}) {
    SCOPED_TRACE(integrator);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string text =
        with_particles(std::string("integrator = '") + integrator + "', resort_interval_rebuilds = 2");
    Running whole(text);
    whole.advance_to(Real(4e-7));  // lands where the checkpoint is taken, as the driver does
    whole.advance_to(Real(1e-6));
    Running first(text);
    first.advance_to(Real(4e-7));
    const std::uint64_t resorts_before = first.dem().counters().resorts;
    EXPECT_GT(resorts_before, 1u);
    app::write_checkpoint(dir.string(), first.c, first.scene, app::DriverState{});
    Running second(text, false);
    app::read_checkpoint(dir.string(), second.c, second.scene);
    second.advance_to(Real(1e-6));
    EXPECT_GT(second.dem().counters().resorts, resorts_before);
    EXPECT_EQ(second.dem().counters().resorts, whole.dem().counters().resorts);
    const std::string a = checkpoint_of(whole.dem()), b = checkpoint_of(second.dem());
    ASSERT_EQ(a.size(), b.size());
    EXPECT_TRUE(a == b) << "the resumed state differs from the uninterrupted one";
  }
  std::filesystem::remove_all(dir);
}

// What a user sees names primaries by id and flocs by label: the PSD of a state is the same
// text after a random renumbering, and the analysis reader reads it.
TEST(SpatialOrder, PsdDoesNotDependOnTheOrder) {
  Running run(kShearScene);
  run.advance_to(Real(4e-7));
  DemSystem& dem = run.dem();
  auto psd = [&] {
    std::ostringstream out;
    flocs::write_psd_csv(out, dem.time_s(), flocs::measure_flocs(dem, flocs::FlocRadius::gyration));
    return out.str();
  };
  const std::string before = psd();
  std::mt19937 rng(5);
  dem.reorder(shuffled(dem.primaries().size(), rng), shuffled(dem.bodies().size(), rng));
  EXPECT_EQ(psd(), before);
  const auto file = std::filesystem::temp_directory_path() /
                    ("afloc_test_spatial_order_psd_" + std::to_string(::getpid()) + ".csv");
  { std::ofstream(file) << before; }
  const analysis::PsdSnapshot snap = analysis::read_psd_snapshot(file.string());
  std::filesystem::remove(file);
  ASSERT_EQ(static_cast<Index>(snap.flocs.size()), dem.bodies().size());
  long members = 0;
  for (std::size_t k = 0; k < snap.flocs.size(); ++k) {
    if (k > 0) EXPECT_LT(snap.flocs[k - 1].floc_id, snap.flocs[k].floc_id);  // by label
    members += snap.flocs[k].primaries;
  }
  EXPECT_EQ(members, dem.primaries().size());
  EXPECT_LT(snap.flocs.size(), 300u);  // flocs, not only singlets
}

// A run with re-sorts writes the same snapshot and PSD files as the run without at the start
// (the initial re-sort is a pure renumbering of the placed primaries), and PSD files that the
// analysis reader reads as the same flocs later (numbers to round-off: the test above).
TEST(SpatialOrder, RunOutputsAreThoseOfTheRunWithoutResorts) {
  const auto root = std::filesystem::temp_directory_path() /
                    ("afloc_test_spatial_order_run_" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  auto run_in = [&](const std::string& keys, const std::string& dir) {
    std::string text = with_particles(keys);
    text += "&output timeseries_interval_s = 1e-7, snapshot_interval_s = 2e-7, psd_interval_s = 2e-7 /\n";
    app::RunOptions o;
    o.output_directory = (root / dir).string();
    o.quiet = true;
    o.end_time_s = Real(6e-7);
    std::ostringstream log;
    EXPECT_EQ(app::run_case(io::parse_case(text, "spatial_order.nml", app::case_schema()), o, log), 0) << log.str();
    return app::last_run_folder();
  };
  const std::string plain = run_in(kNoResorts, "plain");
  const std::string sorted = run_in("resort_interval_rebuilds = 2", "sorted");
  auto text_of = [](const std::string& file) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string first_snapshot = "/particles/particles_000000.vtp", first_psd = "/psd/psd_000000.csv";
  EXPECT_FALSE(text_of(plain + first_snapshot).empty());
  EXPECT_EQ(text_of(plain + first_snapshot), text_of(sorted + first_snapshot));
  EXPECT_EQ(text_of(plain + first_psd), text_of(sorted + first_psd));
  const analysis::RunFolder a = analysis::read_run_folder(plain), b = analysis::read_run_folder(sorted);
  ASSERT_EQ(a.psd.size(), b.psd.size());
  ASSERT_GE(a.psd.size(), 3u);
  for (std::size_t k = 0; k < a.psd.size(); ++k) {
    ASSERT_EQ(a.psd[k].flocs.size(), b.psd[k].flocs.size());
    for (std::size_t f = 0; f < a.psd[k].flocs.size(); ++f) {
      EXPECT_EQ(a.psd[k].flocs[f].floc_id, b.psd[k].flocs[f].floc_id);
      EXPECT_EQ(a.psd[k].flocs[f].primaries, b.psd[k].flocs[f].primaries);
      // a radius is a difference of positions, each within kPositionTolerance of W = 40 R_p
      EXPECT_NEAR(a.psd[k].flocs[f].radius_over_Rp, b.psd[k].flocs[f].radius_over_Rp,
                  2 * 40 * kPositionTolerance);
    }
  }
  EXPECT_LT(a.psd.back().flocs.size(), 300u);
  std::filesystem::remove_all(root);
}

TEST(SpatialOrder, BodiesFollowTheMortonIndexOfTheirFirstPrimary) {
  Running run(with_particles("resort_interval_rebuilds = 1"));
  run.advance_to(Real(4e-7));
  DemSystem& dem = run.dem();
  EXPECT_GT(dem.counters().resorts, 1u);
  dem.reorder_spatially();
  const PrimaryStore& p = dem.primaries();
  const BodyStore& b = dem.bodies();
  const Real r_max = *std::max_element(p.radius_m.begin(), p.radius_m.end());
  const Real cell = 2 * r_max + dem.contacts().skin_m();
  auto key = [&](Index k) {
    const Index i = b.first[k];
    return morton_index(static_cast<std::uint32_t>(std::floor(p.x_m[i] / cell)),
                        static_cast<std::uint32_t>(std::max(Real(0), std::floor(p.y_m[i] / cell))));
  };
  Index next_primary = 0;
  for (Index k = 0; k < b.size(); ++k) {
    if (k > 0) EXPECT_LE(key(k - 1), key(k)) << "body " << k;
    // the body's primaries are the next count[k] primaries, in the order of its list
    for (Index i = b.first[k]; i != kNone; i = p.next[i]) EXPECT_EQ(i, next_primary++);
  }
  EXPECT_EQ(next_primary, p.size());
  EXPECT_EQ(morton_index(0b11, 0b01), 0b0111u);  // column bits even, row bits odd
}

}  // namespace
}  // namespace afloc::dem

#pragma once
// The discrete phase and its time step: Eq 5-6 for free primaries, Newton and Euler for rigid
// flocs, Table 1 contacts, the boundaries of section 2.1d, and the modules a case plugs in
// (fluid sampler, drag law, coalescence, fragmentation).
//
// Time integration is velocity Verlet (symplectic for the conservative part):
//   half kick -> drift -> [contact detection, contact forces, coalescence, drag] -> half kick
//   -> fragmentation check,
// which is the order of the paper's Figure 2 for the DEM side. Velocity-dependent forces
// (damping, drag) see the end-of-step velocity predicted with the previous force, which keeps
// them second order in dt.
#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <vector>

#include "core/real.hpp"
#include "dem/contact_law.hpp"
#include "dem/contact_list.hpp"
#include "dem/domain.hpp"
#include "dem/free_flight.hpp"
#include "dem/fine_step_clusters.hpp"
#include "dem/held_floc_sample.hpp"
#include "dem/modules.hpp"
#include "dem/particle_store.hpp"
#include "dem/step_selection.hpp"

namespace afloc::dem {

/// How the bodies are advanced in time (docs/multirate.md).
enum class Integrator {
  uniform,    ///< every body at dt_p (the reference)
  multirate,  ///< free flight over macro steps, fine steps only for bodies that may touch
};

/// Settings of the multi-rate integrator.
struct MultirateParameters {
  Real macro_step_s = 1e-7;  ///< free-flight step H (at most the fluid step when coupled)
  Real margin_m = 1e-8;      ///< added to every clearance of the reach test
  Real floc_turn_per_piece_rad = 1e-4;  ///< a floc's free flight is split into pieces of this turn
  /// a free primary's flight is split into pieces where its estimated displacement error
  /// exceeds this, m (FreeFlight::displacement_tolerance_m; off by default)
  Real free_flight_displacement_tolerance_m = INFINITY;
  /// Sub-steps: the bodies that may touch within a step of length h take `sub_step_ratio`
  /// sub-steps of h / ratio, each with its own flights and reach test, down to fine steps of
  /// dt_p once a sub-step would be shorter than shortest_sub_step_s; ratio < 2: fine steps
  /// for the whole macro step (docs/multirate.md).
  int sub_step_ratio = 10;
  Real shortest_sub_step_s = 1e-9;
  /// true: a sub-step's reach margin is margin_m times its length over macro_step_s; false
  /// (the default): margin_m at every level (docs/multirate.md: the scaled margin flies
  /// bodies closer to their contacts and departs further from the uniform step)
  bool scaled_sub_step_margin = false;
  /// Fine steps over which the fluid sample (velocity, porosity, rotation) at a floc's
  /// primaries is held: taken at the first fine step of a run of fine steps, every this many
  /// steps after it and after any merge or split. The drag law is evaluated every step with
  /// the step's velocity; single primaries are sampled every step. 1 (the default): every
  /// step, as the uniform step (dem/held_floc_sample.hpp, docs/multirate.md "Held fluid
  /// sample of flocs on fine steps").
  int fine_step_fluid_hold = 1;
  /// Heavy clusters of bodies on fine steps take steps of up to this many dt_p: as many as
  /// keep every contact they may have within the span as well resolved as two single
  /// primaries at dt_p (steps per period and damping per step); a cluster whose contacts
  /// involve a single primary keeps dt_p. 1 (the default): dt_p for every body, as the uniform
  /// step (dem/fine_step_clusters.hpp, docs/multirate.md "Heavy clusters on longer fine steps").
  int fine_step_multiple_max = 1;
};

struct DemParameters {
  Domain domain;
  Integrator integrator = Integrator::uniform;
  MultirateParameters multirate;
  LinearSpringDashpot contact;            ///< primary-primary and primary-wall law
  Real time_step_s = 1e-10;               ///< dt_p (Table 2)
  Real skin_m = 0.5e-6;                   ///< Verlet skin of the contact candidate list
  /// A pair's encounter ends when its surface gap exceeds this times the pair's mean radius
  /// (R_p for equal primaries); at most skin_m (docs/model.md "Contacts and encounters").
  Real encounter_gap_over_radius = 0.1;
  Vec2 gravity_m_per_s2 = Vec2(-9.81, 0); ///< along the streamwise axis (vertical well)
  bool buoyancy = false;                  ///< subtract the displaced fluid's weight (not in Eq 5)
  Real fluid_density_kg_per_m3 = 607;     ///< for buoyancy only
  int min_steps_per_contact = 10;         ///< dt_p must resolve a contact by this many steps
  int health_check_interval = 1000;       ///< steps between NaN / overlap checks
  /// Re-sort the stores into their spatial order (dem/spatial_order.hpp) at initialise and
  /// then at the first safe point after this many contact-list rebuilds since the last
  /// re-sort: a rebuild of the uniform step, or a macro step's start; 0: never (the stores
  /// stay in creation order, and the indices add_primary returned stay valid: the default here,
  /// for code that holds them; a case re-sorts by default, docs/performance.md "Spatial order
  /// (issue 12)").
  int resort_interval_rebuilds = 0;
  Real max_overlap_fraction = 0.25;       ///< overlap / (R_i + R_j) that stops the run
};

/// Wall time spent in each part of the step, s (only when profiling is switched on).
struct DemTimers {
  double integrate = 0, contact_search = 0, contact_forces = 0, coalescence = 0, fluid_sample = 0,
         drag = 0, force_sum = 0, coupling_exchange = 0, fragmentation = 0;
  // multi-rate integrator: the free flights (prediction and commit), the reach test, the end
  // state of the free bodies (forces, exchange, fragmentation, missed-contact check); the fine
  // steps are counted in the parts above
  double free_flight = 0, reach_test = 0, free_end_state = 0;
};

/// Running counts of the discrete phase (for the time series).
struct DemCounters {
  std::uint64_t steps = 0;
  std::uint64_t collisions = 0;       ///< primary-primary contacts begun between different bodies
  /// of them the first contact of an encounter of the pair (docs/model.md "Contacts and
  /// encounters"): collisions - encounters are re-touches of pairs that had not separated
  std::uint64_t encounters = 0;
  std::uint64_t wall_collisions = 0;  ///< contacts begun with a boundary (wall or symmetry plane)
  Index touching = 0;                 ///< primary-primary contacts active at the last step
  Real max_overlap_fraction = 0;      ///< largest overlap / (R_i + R_j) since the last check
  // multi-rate integrator
  std::uint64_t macro_steps = 0;
  std::uint64_t fine_body_steps = 0;    ///< sum over fine steps of the bodies they advanced
  std::uint64_t body_macro_steps = 0;   ///< sum over macro steps of the body count
  std::uint64_t fine_body_macro_steps = 0;  ///< sum over macro steps of the fine bodies
  std::uint64_t missed_contacts = 0;    ///< overlaps found at a macro step's end involving a
                                        ///< free body: contacts the reach test missed (0)
  Index fine_bodies = 0;                ///< bodies on fine steps in the last macro step
  std::uint64_t sub_step_flights = 0;   ///< body flights taken in sub-steps (profiling)
  std::uint64_t resorts = 0;            ///< renumberings of the stores (DemSystem::reorder)
  std::uint64_t rebuilds_at_resort = 0; ///< the contact list's rebuild count at the last re-sort
  // body-seconds advanced by macro steps, and of them on fine steps of dt_p (progress line;
  // not checkpointed: they restart from zero)
  double body_seconds = 0, fine_body_seconds = 0;
  [[nodiscard]] double fine_time_share() const {
    return body_seconds > 0 ? fine_body_seconds / body_seconds : 0.0;
  }
  /// Share of the bodies on fine steps, over all macro steps so far.
  [[nodiscard]] double fine_share() const {
    return body_macro_steps ? static_cast<double>(fine_body_macro_steps) /
                                  static_cast<double>(body_macro_steps)
                            : 0.0;
  }
};

class DemSystem {
 public:
  explicit DemSystem(const DemParameters& parameters);

  /// Adds a free primary (a body of one), returns its primary index (equal to its body index
  /// until bodies merge, and to its id, PrimaryStore::id, until a re-sort renumbers it).
  Index add_primary(Real x_m, Real y_m, Real radius_m, Real density_kg_per_m3, Real vx_m_per_s,
                    Real vy_m_per_s, Real omega_rad_per_s = 0);

  void set_fluid(std::unique_ptr<FluidSampler> fluid) { fluid_ = std::move(fluid); }
  void set_drag(std::unique_ptr<DragLaw> drag) { drag_ = std::move(drag); }
  void set_coalescence(std::unique_ptr<CoalescenceModel> m) { coalescence_ = std::move(m); }
  void set_fragmentation(std::unique_ptr<FragmentationModel> m) { fragmentation_ = std::move(m); }
  /// A hydrodynamic torque on each primary (needs a fluid); none by default. Set before
  /// initialise, which sizes its per-primary resistance.
  void set_hydrodynamic_torque(std::unique_ptr<HydrodynamicTorque> m) { torque_ = std::move(m); }
  [[nodiscard]] const HydrodynamicTorque* hydrodynamic_torque() const { return torque_.get(); }

  /// Checks the time step against the contact duration (throws InputError with the numbers),
  /// builds the contact list and evaluates the initial forces. Call once after adding primaries.
  void initialise();
  /// Wires the modules to each other and sizes their per-primary data (the hydrodynamic
  /// torque's resistances and the fluid rotation it samples): part of initialise, and what a
  /// restart calls once the checkpointed state is in place (it does not initialise).
  void prepare_modules();
  /// One velocity-Verlet step of dt_s of every body.
  void step(Real dt_s);
  /// One velocity-Verlet step of dt_s of the selected bodies only (the others stand still):
  /// the multi-rate integrator's fine step. The selection's lists are kept current.
  void step_selected(Real dt_s, StepSelection& selection);
  /// Fills the selection's lists from the bodies' fine_step flags if they are stale.
  void refresh_selection(StepSelection& selection);
  /// Advances to t_end_s: steps of the particle time step (uniform) or macro steps
  /// (multi-rate), the last one shortened to land exactly on t_end_s.
  void advance_to(Real t_end_s);
  /// One macro step of H of the multi-rate integrator (docs/multirate.md): free flights,
  /// the reach test, then fine steps of dt_p for the bodies that may touch.
  void macro_step(Real H);

  /// Throws InputError if dt_s does not resolve the shortest contact (primary-primary).
  void check_time_step(Real dt_s) const;
  /// Refuses a step that does not resolve the rotational relaxation under the hydrodynamic
  /// torque (InputError).
  void check_rotational_relaxation(Real dt_s) const;
  /// Shortest contact duration among the present pairs (two lightest primaries), s.
  [[nodiscard]] Real shortest_contact_duration_s() const;

  [[nodiscard]] Real time_s() const { return time_s_; }
  void set_time_s(Real t) { time_s_ = t; }
  [[nodiscard]] Real kinetic_energy_J() const;  ///< translational + rotational, all bodies
  [[nodiscard]] Vec2 linear_momentum_kg_m_per_s() const;

  PrimaryStore& primaries() { return primaries_; }
  [[nodiscard]] const PrimaryStore& primaries() const { return primaries_; }
  BodyStore& bodies() { return bodies_; }
  [[nodiscard]] const BodyStore& bodies() const { return bodies_; }
  ContactList& contacts() { return contacts_; }
  [[nodiscard]] const ContactList& contacts() const { return contacts_; }
  [[nodiscard]] const DemParameters& parameters() const { return parameters_; }
  [[nodiscard]] const Domain& domain() const { return parameters_.domain; }
  /// Times each part of the step (two clock reads per part; off by default).
  void set_profiling(bool on) { profiling_ = on; }
  [[nodiscard]] const DemTimers& timers() const { return timers_; }
  /// The multi-rate integrator's free flights (piece counts).
  [[nodiscard]] const FreeFlight& free_flight() const { return flight_; }
  DemCounters& counters() { return counters_; }
  [[nodiscard]] const DemCounters& counters() const { return counters_; }
  FluidSampler* fluid() { return fluid_.get(); }
  DragLaw* drag() { return drag_.get(); }
  [[nodiscard]] const DragLaw* drag() const { return drag_.get(); }
  CoalescenceModel* coalescence() { return coalescence_.get(); }
  [[nodiscard]] const CoalescenceModel* coalescence() const { return coalescence_.get(); }
  FragmentationModel* fragmentation() { return fragmentation_.get(); }
  [[nodiscard]] const FragmentationModel* fragmentation() const { return fragmentation_.get(); }
  [[nodiscard]] const FluidSampler* fluid() const { return fluid_.get(); }

  /// Velocity of primary i's centre, m/s (its body's velocity plus omega x offset).
  [[nodiscard]] Vec2 primary_velocity(Index i) const;
  /// Recomputes world offsets and positions of one body's primaries from its state.
  void place_body_primaries(Index b);
  /// True if the predicted end-of-step velocity extrapolates the force (set by initialise).
  [[nodiscard]] bool extrapolates_force() const { return extrapolation_ != 0; }
  /// Evaluates the forces of the current state (used at start and after restarts).
  void compute_forces(Real dt_s);

  /// Renumbers primaries and bodies: new primary k is old primary_order[k], new body k is old
  /// body_order[k] (both permutations; InputError, before any change, if not). A pure
  /// renumbering: every per-primary and per-body array, the contact list with its histories,
  /// the selections of the multi-rate integrator and every module (CheckpointedModule::renumber)
  /// move together, and PrimaryStore::id keeps naming each primary. Call between steps.
  void reorder(std::span<const Index> primary_order, std::span<const Index> body_order);
  /// reorder into the spatial order of the current positions (dem/spatial_order.hpp).
  void reorder_spatially();

 private:
  struct Everything;  // the selection of the uniform step (dem_system.cpp)
  struct Selected;    // a StepSelection
  template <class Selection>
  void step_over(Real dt_s, Selection sel);
  template <class Selection>
  void compute_forces_over(Real dt_s, Selection sel);
  template <class Bodies>
  void half_kick(Real dt_s, Bodies bodies);
  /// The half kick's dense part for bodies[q0, q1) and its sparse contact corrections.
  template <class Bodies>
  void half_kick_dense(Real dt_s, Bodies bodies, Index q0, Index q1);
  void half_kick_sparse(Real dt_s);
  /// The fluid's exchange of the step and the second half kick in one parallel region, if the
  /// fluid allows it and the scene is large enough; false if not done.
  bool fused_exchange_half_kick(Real dt_s);
  void predict_velocities(Real dt_s);
  /// First half kick, velocity prediction and drift; true if a primary has moved more than
  /// half the skin since the contact list was built.
  template <class Bodies, class Primaries>
  bool kick_predict_drift(Real dt_s, Bodies bodies, Primaries primaries);
  template <class Pairs>
  void contact_forces(Real dt_s, Pairs pairs);
  void boundary_forces(Real dt_s, std::span<const Index> near_lower,
                       std::span<const Index> near_upper);
  template <class Bodies>
  void sum_forces_on_bodies(Bodies bodies);
  /// The dense part of the sums for bodies[q0, q1) and the sparse contact part.
  template <class Bodies>
  void sum_forces_dense(Bodies bodies, Index q0, Index q1);
  void sum_forces_sparse();
  /// Fluid sampling, drag and force sums of every primary in one parallel region, if the
  /// modules allow it and the scene is large enough; false if not done.
  bool fused_fluid_drag_sums();
  void check_health() const;
  /// reorder_spatially if re-sorts are on and the interval has passed.
  void resort_if_due();
  /// Forces of the end state of the bodies of a selection without contacts (free flights).
  void free_forces(StepSelection& selection);
  /// Overlaps of a free body with anything at the end of a macro step (should be none).
  [[nodiscard]] std::uint64_t count_missed_contacts() const;
  /// Ends the open encounters of the pairs not touching whose gap exceeds the encounter gap
  /// (the multi-rate integrator's macro-step end: pairs of free bodies are not evaluated in
  /// its fine steps).
  void close_separated_encounters();
  // the sub-steps of the multi-rate integrator (multirate_step.cpp)
  void take_flights(const FreeFlight& flight, std::span<const Index> bodies);
  StepSelection& level_selection(std::uint8_t level, bool with_contacts);
  void set_level(std::uint8_t from, std::uint8_t to);
  void forget_selections(std::uint8_t level);  ///< after flags of that level changed
  void advance_flagged(std::uint8_t level, Real t0, Real H);
  /// The flagged set of a level without its heavy clusters (the sub-steps, then fine steps).
  void advance_flagged_set(std::uint8_t level, Real t0, Real H);
  /// The set's heavy clusters on their own longer fine steps over the span (they are left
  /// flagged kHeavyDone); false if there was none (fine_step_clusters.hpp).
  bool step_heavy_clusters(std::uint8_t level, Real t0, Real H);
  /// Fine steps of dt_s (at most 1.001 dt_s, the last one shorter) of a selection from t0 to t1;
  /// steps longer than dt_p fall back to dt_p after a merge or split.
  void fine_steps(StepSelection& fine, Real t0, Real t1, Real dt_s);
  /// The smallest step multiple of the clusters of a selection over a span (fills clusters_).
  int fine_step_multiple(const StepSelection& s, Real span_s);
  /// Rewrites the flag `from` to `to` for the bodies in the scope of a level.
  void reflag_scope(std::uint8_t level, std::uint8_t from, std::uint8_t to);
  [[nodiscard]] std::uint64_t count_missed_contacts_in(const StepSelection& set,
                                                       std::uint8_t deeper) const;

  DemParameters parameters_;
  PrimaryStore primaries_;
  BodyStore bodies_;
  ContactList contacts_;
  DemCounters counters_;
  DemTimers timers_;
  bool profiling_ = false;
  Real time_s_ = 0;
  Real extrapolation_ = 1;  // 1: the velocity prediction extrapolates the force (initialise)
  std::vector<Real> gravity_mass_kg_;  // m, or m - rho_f V_p with buoyancy
  std::vector<Index> new_contacts_;
  // contact and boundary forces of this step on single primaries (sparse: few are touching)
  struct ContactEntry {
    Index primary;
    Real fx_N, fy_N, torque_Nm;
  };
  std::vector<ContactEntry> contact_entries_;
  // forces that act in this step's second half kick only: the impulse corrections of contacts
  // that began or ended inside the step (contact_law.hpp)
  std::vector<ContactEntry> kick_corrections_;
  // multi-rate integrator
  FreeFlight flight_;
  StepSelection free_{0, false};
  FreeFlight sub_flight_;
  HeldFlocSample held_sample_;  // fine steps with MultirateParameters::fine_step_fluid_hold > 1
  // heavy clusters on longer fine steps (MultirateParameters::fine_step_multiple_max > 1)
  FineClusters clusters_;
  std::vector<Index> cluster_scratch_;
  Real lightest_pair_mass_kg_ = 0;  // half the lightest primary's mass, found at first use
  // per sub-step level l: its scope (fine_step >= l) and its set (== l) with and without
  // contacts; deques, so that adding a deeper level moves no selection (they point to their
  // scopes)
  std::deque<StepSelection> level_scopes_, level_sets_, level_free_sets_;
  std::unique_ptr<FluidSampler> fluid_;
  std::unique_ptr<DragLaw> drag_;
  std::unique_ptr<CoalescenceModel> coalescence_;
  std::unique_ptr<FragmentationModel> fragmentation_;
  std::unique_ptr<HydrodynamicTorque> torque_;
  // k_i of the hydrodynamic torque per primary, N m s; empty without one
  std::vector<Real> rotational_resistance_N_m_s_;
};

}  // namespace afloc::dem

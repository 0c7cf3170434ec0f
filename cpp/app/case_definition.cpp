#include "app/case_definition.hpp"

#include <limits>

#include "app/model_registries.hpp"
#include "drag/drag_law.hpp"
#include "drag/hydrodynamic_torque.hpp"
#include "flocs/coalescence_energy_barrier.hpp"
#include "flocs/floc_measures.hpp"
#include "flocs/fragmentation_bond_strength.hpp"
#include "flow/fluid_profiles.hpp"
#include "reference/aggregation_kernels.hpp"
#include "reference/breakage_models.hpp"

namespace afloc::app {
namespace {

using io::Range;
constexpr auto kNoLimit = std::nullopt;

Range positive() { return Range{Real(0), std::nullopt, false, true}; }
Range non_negative() { return Range{Real(0), std::nullopt, true, true}; }
Range between(Real lo, Real hi, bool lo_in = true, bool hi_in = true) { return Range{lo, hi, lo_in, hi_in}; }

io::CaseSchema build() {
  io::CaseSchema s;

  s.group("run", "what to run and for how long", true)
      .string("name", "case", "name of the run folder (a time stamp is appended)")
      .real("end_time_s", std::nullopt, positive(), "s", "simulated time at which the run ends")
      .real("progress_interval_s", 10.0, positive(), "s",
            "wall time between progress lines when not on a terminal")
      .integer("threads", 1, 0, 1024,
               "threads of the DEM passes (0: every core of the machine); the results are "
               "identical for any count (docs/performance.md, Threads); `run --threads N` overrides it")
      .logical("stop_at_equilibrium", false,
               "end the run once the mean R_F/R_p of the time series reaches its dynamic equilibrium "
               "(compare's test, docs/analysis.md \"Dynamic equilibrium\"); end_time_s stays the upper bound");

  s.group("domain", "the half channel of Figure 1: x streamwise periodic, y from wall to symmetry plane", true)
      .real("length_m", 7.2e-4, positive(), "m", "streamwise period (the paper's 'height', Table 2)")
      .real("width_m", 1.2e-4, positive(), "m", "cross-stream width W, wall to symmetry plane (Table 2)")
      .real("thickness_m", 1e-6, positive(), "m", "monolayer thickness, one primary diameter (Table 2)")
      .choice("lower_boundary", "wall", boundary_kind_registry().names(), "boundary at y = 0")
      .choice("upper_boundary", "symmetry", boundary_kind_registry().names(), "boundary at y = W")
      .real_array("gravity_m_per_s2", std::vector<Real>{-9.81, 0.0}, 2, Range{}, "m/s^2",
                  "gravity vector (x, y); a vertical well: along -x");

  s.group("fluid", "the oil (Table 2) and, without &coupling, its prescribed flow", true)
      .real("density_kg_per_m3", 607.0, positive(), "kg/m^3", "oil density rho_f")
      .real("viscosity_Pa_s", 2.4e-4, positive(), "Pa s", "oil dynamic viscosity mu_f")
      .real("bulk_velocity_m_per_s", 0.75, non_negative(), "m/s", "bulk (mean) velocity U of the channel")
      .choice("prescribed_profile", "half_channel", flow::prescribed_flow_registry().names(),
              "flow used when &coupling is absent: laminar half channel u = 1.5 U (1 - (s/W)^2), "
              "uniform shear u = gamma y, or still fluid")
      .real("shear_rate_1_per_s", 0.0, non_negative(), "1/s", "gamma of the uniform_shear profile");

  s.group("particles", "asphaltene primary particles (Table 2)", true)
      .integer("count", 5000, 0, 10000000, "number of primaries")
      .real("diameter_m", 1e-6, positive(), "m", "primary diameter D_p")
      .real("density_kg_per_m3", 1200.0, positive(), "kg/m^3", "primary density rho_p")
      .real("time_step_s", 1e-10, positive(), "s", "DEM time step dt_p")
      .choice("integrator", "multirate", integrator_registry().names(),
              "every body at dt_p, or free flights over macro steps with fine steps of dt_p only "
              "for bodies that may touch (docs/multirate.md)")
      .real("macro_step_s", 1e-7, positive(), "s",
            "multirate: free-flight step H (a coupled run also ends a macro step at each fluid step); "
            "not given: 1e-7 s, or time_step_s if that is longer")
      .real("reach_margin_m", 1e-8, non_negative(), "m",
            "multirate: clearance added to every reach test (at every sub-step level, or "
            "scaled with the sub-step: sub_step_margin)")
      .integer("sub_step_ratio", 10, 0, 1000,
               "multirate: sub-steps per step for the bodies that may touch, each with its own "
               "flights and reach test (0 or 1: fine steps for the whole macro step)")
      .integer("fine_step_fluid_hold", 1, 1, 1000,
               "multirate: on fine steps of dt_p, the fluid at a floc's primaries is sampled every "
               "this many steps and held in between (the drag law is evaluated every step; single "
               "primaries are sampled every step); 1: every step, as the uniform step "
               "(docs/multirate.md \"Held fluid sample of flocs on fine steps\")")
      .integer("fine_step_multiple_max", 1, 1, 100,
               "multirate: a heavy cluster of bodies on fine steps (a large floc on the wall) takes "
               "steps of up to this many dt_p, as long as that keeps every contact it may have as well "
               "resolved as two single primaries at dt_p; 1: dt_p for every body, as the uniform "
               "step (docs/multirate.md \"Heavy clusters on longer fine steps\")")
      .real("shortest_sub_step_s", 1e-9, positive(), "s",
            "multirate: bodies that may touch within a step shorter than ratio times this take "
            "fine steps of dt_p over it; not given: 1e-9 s, or time_step_s if that is longer")
      .choice("sub_step_margin", "full", sub_step_margin_registry().names(),
              "multirate: a sub-step's reach margin is reach_margin_m itself, or reach_margin_m "
              "scaled by the sub-step's length over macro_step_s (faster, further from the "
              "uniform step: docs/multirate.md)")
      .integer("resort_interval_rebuilds", 16, 0, 1000000,
               "re-sort primaries and bodies into spatial (Morton) order at the start and after "
               "this many contact-list rebuilds; 0: never, creation order (docs/performance.md "
               "\"Spatial order (issue 12)\")")
      .integer("seed", 1, 0, std::numeric_limits<long>::max(), "seed of the random initial placement")
      .real("min_gap_m", 0.0, non_negative(), "m", "smallest surface gap at placement")
      .choice("initial_velocity", "fluid", initial_velocity_registry().names(),
              "initial velocity: the local fluid velocity, or rest");

  s.group("contact", "soft-sphere contact law of Table 1 (linear spring-dashpot, Coulomb friction)", true)
      .choice("normal_model", "linear_spring_dashpot", normal_contact_registry().names(), "normal force law")
      .real("spring_constant_N_per_m", 800.0, positive(), "N/m", "normal spring constant k_n (Table 2)")
      .real("restitution", 0.5, between(0, 1, false, true), "", "restitution coefficient e (Table 2)")
      .choice("tangential_model", "spring_dashpot_coulomb", tangential_contact_registry().names(),
              "tangential force law")
      .real("tangential_stiffness_ratio", 2.0 / 7.0, positive(), "", "k_t / k_n (docs/model.md)")
      .real("friction_coefficient", 0.64, non_negative(), "", "sliding friction coefficient mu_p (Table 2)")
      .real("skin_m", 0.5e-6, non_negative(), "m", "Verlet skin of the contact candidate list")
      .real("encounter_gap_over_Rp", 0.1, positive(), "-",
            "a pair's encounter ends when its surface gap exceeds this many primary radii (the "
            "pair's mean radius); a new contact before that is a re-touch of the same encounter "
            "(docs/model.md \"Contacts and encounters\"); at most skin_m")
      .integer("min_steps_per_contact", 10, 1, 100000,
               "a time step that resolves a contact by fewer steps is refused");

  s.group("drag", "fluid-particle drag on each primary (Table 1, Gidaspow form of docs/model.md)")
      .choice("model", "gidaspow", drag::drag_law_registry().names(),
              "Ergun / Wen-Yu switch at eps = 0.8, its smooth blend, Stokes drag, or none")
      .logical("buoyancy", false, "subtract the displaced fluid's weight (not in Eq 5)")
      .choice("hydrodynamic_torque", "none", drag::hydrodynamic_torque_registry().names(),
              "torque of the fluid on each primary about its centre, 8 pi mu R^3 (Omega_f - omega) "
              "with Omega_f half the vorticity (stokes_rotlet); none: the paper's Eq 6");

  s.group("coalescence", "attachment of colliding particles by the energy barrier (Eq 10-13)")
      .choice("criterion", "energy_barrier", flocs::coalescence_registry().names(), "attachment criterion; none: no attachment")
      .choice("kinetic_energy", "paper", flocs::kinetic_energy_registry().names(),
              "E_kin of Eq 10 as written, 1/2 (m_i + m_j)|v_i - v_j|^2, or 1/2 m_red |v_i - v_j|^2")
      .choice("energy_barrier_from", "solubility", flocs::energy_barrier_source_registry().names(),
              "U_bar from Eq 13 and the solubility parameters, or energy_barrier_J")
      .real("energy_barrier_J", 1.654e-20, positive(), "J", "U_bar when energy_barrier_from = 'value' (Table 3)")
      .real("delta_asphaltene_Pa05", 18620.0, positive(), "Pa^0.5", "asphaltene solubility parameter (Table 3)")
      .real("delta_solution_Pa05", 9490.0, positive(), "Pa^0.5", "solution solubility parameter (Table 3)")
      .real("temperature_K", 408.0, positive(), "K", "temperature T (Table 3)")
      .real("c1_Pa", 6.25e8, Range{}, "Pa", "constant C1 of Eq 13 (Table 3)")
      .real("c2", -4.562, Range{}, "", "constant C2 of Eq 13 (Table 3 prints +4.562; docs/model.md)")
      .choice("bond_rule", "touching_pair", flocs::bond_rule_registry().names(),
              "primary pairs bonded at a merge: the touching pair, or every pair within a distance")
      .real("bond_distance_factor", 1.05, between(1, 2), "",
            "within_distance: bond pairs closer than this factor times R_i + R_j")
      .choice("test_at", "every_contact", flocs::coalescence_test_at_registry().names(),
              "contacts judged by Eq 10-13: every new contact, or only the first contact of an "
              "encounter, re-touches skipped (docs/model.md \"Contacts and encounters\")")
      .real("rejoin_delay_s", 0.0, non_negative(), "s",
            "the two fragments of a split may not coalesce with each other for this long (their "
            "contacts bounce); 0: they may rejoin at once (a choice the paper leaves open: docs/flocs.md)");

  s.group("fragmentation", "breakage of flocs by internal bond forces (Eq 14-15)")
      .choice("criterion", "bond_strength", flocs::fragmentation_registry().names(), "breakage criterion; none: no breakage")
      .real("bond_strength_N", 2.76e-7, positive(), "N", "bond strength against tension and shear (Table 2)")
      .choice("normal_mode", "tension", flocs::normal_mode_registry().names(),
              "straining load of a bond: its tension only, or the magnitude of its normal force");

  s.group("coupling", "the solved flow (Eq 1-4); absent: the prescribed flow of &fluid, no CFD")
      .choice("mode", "two_way", coupling_mode_registry().names(),
              "two-way (the particles' reaction on the fluid) or one-way coupling")
      .choice("fluid_time_scheme", "euler", fluid_time_scheme_registry().names(),
              "flow library time_scheme of the fluid step: implicit Euler, or BDF2 (second order; "
              "docs/performance_flow.md, exchange session: half the dt_f error of the floc statistics)")
      .choice("exchange", "explicit", exchange_scheme_registry().names(),
              "two-way reaction on the fluid: explicit (the drag impulse of the step just done, a fixed "
              "source) or semi_implicit (plus its linearised change with the new fluid velocity, "
              "implicit; docs/coupling.md)")
      .real("fluid_time_step_s", 1e-7, positive(), "s", "fluid time step dt_f (Table 2)")
      .integer("cells_x", 144, 2, 100000, "fluid cells along the streamwise period")
      .integer("cells_y", 24, 2, 100000, "fluid cells across the width")
      .real("fluid_mass_tolerance_step", 0.0, between(0, 1, true, false), "-",
            "flow library mass_tolerance_step: a fluid step may meet continuity at this fraction "
            "of its own velocity change instead of the absolute tolerance; 0: off "
            "(docs/performance_flow.md: 1e-4 with fluid_time_dominance 0.25 halves the outer "
            "iterations and loosens the momentum exchange to 6e-5)")
      .real("fluid_time_dominance", 1.0, between(0, 1e6, false, true), "-",
            "flow library time_dominance: how long a step may be and still run as a "
            "time-dominated SIMPLEC step (1: the library's default)")
      .integer("fluid_max_outer_iterations", 50, 1, 1000,
               "flow library max_outer: SIMPLE outer iterations a fluid step may take at most (50: "
               "the library's default; 1: one momentum solve and one pressure correction a step, a "
               "projection step; docs/performance_flow.md, seventh session)")
      .choice("time_interpolation", "hold", time_interpolation_registry().names(),
              "fluid field over the DEM sub-steps: held at the start of the fluid step (Figure 2)");

  s.group("output", "what the run writes into its folder")
      .string("directory", "runs", "parent folder of the run folders")
      .real("timeseries_interval_s", 1e-6, positive(), "s", "simulated time between time-series rows")
      .real("snapshot_interval_s", 0.0, non_negative(), "s",
            "simulated time between particle (and fluid) VTK snapshots; 0: none")
      .real("psd_interval_s", 0.0, non_negative(), "s", "simulated time between PSD snapshots; 0: none")
      .choice("floc_radius", "gyration", flocs::floc_radius_registry().names(),
              "floc radius R_F of Eq 21 (docs/flocs.md)")
      .defaults_when_absent();

  s.group("checkpoint", "checkpoints for restart (docs/checkpoint.md)")
      .real("interval_s", 0.0, non_negative(), "s", "simulated time between checkpoints; 0: only on a signal")
      .defaults_when_absent();

  s.group("reference", "the population balance that compare fits beside the DEM "
                       "(docs/reference_models.md); the run itself does not read it")
      .choice("aggregation_kernel", "orthokinetic", reference::aggregation_kernel_names(),
              "aggregation kernel Q(i, j) (docs/reference_models.md)")
      .real("kernel_rate_constant_m3_per_s", 0.0, non_negative(), "m^3/s",
            "K0 of the constant, sum and product kernels")
      .string("kernel_table_file", "", "tabulated kernel: CSV size_i,size_j,kernel_m3_per_s")
      .choice("breakage_selection", "power_law", reference::breakage_selection_names(),
              "breakage selection rate S_i; compare fits its prefactor A (power_law, linear_bonds)")
      .real("breakage_shear_exponent", 1.0, non_negative(), "-", "b of S_i = A gamma^b ...")
      .real("breakage_size_exponent", 1.0, Range{}, "-", "c of the power law S_i = A gamma^b (R_i/R_p)^c")
      .string("breakage_table_file", "", "tabulated selection: CSV size,rate_1_per_s")
      .choice("daughters", "uniform", reference::daughter_distribution_names(),
              "daughter distribution of a break")
      .string("daughter_table_file", "", "tabulated daughters: CSV parent_size,fragment_size,weight")
      .defaults_when_absent();

  return s;
}

}  // namespace

const io::CaseSchema& case_schema() {
  static const io::CaseSchema schema = build();
  return schema;
}

}  // namespace afloc::app

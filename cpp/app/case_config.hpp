#pragma once
// The typed configuration of a case: one struct per namelist group, one field per key (named
// as the key, SI unit in the name), filled once from the checked case by read_case_config, the
// only code that reads case values by key. The structs declared here have no initialisers:
// every value comes from the case, or from the schema's default (case_definition.cpp, the single
// source of defaults) for a key left out, or for the whole group where an absent group takes its
// defaults (&output, &checkpoint). The module structs embedded for coalescence and fragmentation
// keep initialisers for the tests that build modules directly; every field of them is set here,
// and tests/app/test_case_config.cpp checks that the initialisers are the schema's defaults. A choice key arrives as the value its registry gives
// (model_registries.hpp and the modules' registries); the modules receive these structs, or
// their own parameter structs filled from them (scene_setup.cpp).
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "reference/aggregation_kernels.hpp"
#include "reference/breakage_models.hpp"
#include "app/model_registries.hpp"
#include "core/real.hpp"
#include "flocs/coalescence_energy_barrier.hpp"
#include "flocs/floc_measures.hpp"
#include "flocs/fragmentation_bond_strength.hpp"
#include "io/case_schema.hpp"

namespace afloc::app {

/// &run
struct RunConfig {
  std::string name;
  Real end_time_s;
  Real progress_interval_s;
  int threads;  ///< threads of the DEM passes, 0: every core (dem/parallel.hpp)
  bool stop_at_equilibrium;
};

/// &domain
struct DomainConfig {
  Real length_m, width_m, thickness_m;
  dem::BoundaryKind lower_boundary, upper_boundary;
  Vec2 gravity_m_per_s2;
};

/// &fluid (prescribed_profile is the name of a flow::prescribed_flow_registry entry)
struct FluidConfig {
  Real density_kg_per_m3, viscosity_Pa_s, bulk_velocity_m_per_s;
  std::string prescribed_profile;
  Real shear_rate_1_per_s;
};

/// &particles
struct ParticlesConfig {
  long count;
  Real diameter_m, density_kg_per_m3, time_step_s;
  dem::Integrator integrator;
  Real macro_step_s, reach_margin_m;
  long sub_step_ratio;
  long fine_step_fluid_hold;
  long fine_step_multiple_max;  ///< [-] longest fine step of a heavy cluster, in dt_p  ///< [-] fine steps a floc's fluid sample is held
  Real shortest_sub_step_s;
  bool scaled_sub_step_margin;  ///< sub_step_margin (sub_step_margin_registry)
  long resort_interval_rebuilds;  ///< contact-list rebuilds between re-sorts; 0: never
  long seed;
  Real min_gap_m;
  InitialVelocity initial_velocity;
};

/// &contact: the sub-models as registry entries, the numbers they read.
struct ContactConfig {
  ContactSubModel normal_model;
  ContactSubModel tangential_model;
  ContactSettings settings;  ///< spring_constant_N_per_m, restitution, tangential_stiffness_ratio, friction_coefficient
  Real skin_m;
  Real encounter_gap_over_Rp;  ///< in units of the pair's mean radius
  long min_steps_per_contact;
};

/// &drag (model is the name of a drag::drag_law_registry entry; "none": no drag)
struct DragConfig {
  std::string model;
  bool buoyancy;
  std::string hydrodynamic_torque;  // name in drag::hydrodynamic_torque_registry()
};

/// &coalescence: the module's parameters (criterion, kinetic_energy, bond_rule are names of
/// the flocs registries) plus how U_bar is obtained.
struct CoalescenceConfig {
  flocs::EnergyBarrierSource energy_barrier_from;
  flocs::CoalescenceParameters parameters;  ///< energy_barrier_J set only for energy_barrier_from = 'value'
};

/// &coupling
struct CouplingConfig {
  coupling::CouplingMode mode;
  coupling::ExchangeScheme exchange;  ///< how the two-way reaction enters the fluid step
  Real fluid_time_step_s;
  long cells_x, cells_y;
  Real fluid_mass_tolerance_step, fluid_time_dominance;  ///< flow library options (pf_options)
  int fluid_max_outer_iterations;  ///< pf_options max_outer: outer iterations per fluid step at most
  int fluid_time_scheme;  ///< pf_options time_scheme: PF_TIME_EULER or PF_TIME_BDF2
  TimeInterpolation time_interpolation;
};

/// &output (filled from the schema's defaults when the group is absent)
struct OutputConfig {
  std::string directory;
  Real timeseries_interval_s, snapshot_interval_s, psd_interval_s;
  flocs::FlocRadius floc_radius;
};

/// &checkpoint (filled from the schema's defaults when the group is absent)
struct CheckpointConfig {
  Real interval_s;
};

/// A whole case. An optional group whose absence switches its module off is an empty optional.
/// &reference: the population balance of compare (its breakage prefactor is fitted there)
struct ReferenceConfig {
  reference::AggregationKernelSpec aggregation;
  reference::BreakageSelectionSpec breakage;
  reference::DaughterSpec daughters;
};

struct CaseConfig {
  RunConfig run;
  DomainConfig domain;
  FluidConfig fluid;
  ParticlesConfig particles;
  ContactConfig contact;
  std::optional<DragConfig> drag;
  std::optional<CoalescenceConfig> coalescence;
  std::optional<flocs::FragmentationParameters> fragmentation;
  std::optional<CouplingConfig> coupling;
  OutputConfig output;
  CheckpointConfig checkpoint;
  ReferenceConfig reference;
};

/// The {group, key} pairs read_case_config has read (for the test that every key is read).
using KeysRead = std::set<std::pair<std::string, std::string>>;

/// Reads every key of every group of a checked case into its struct, choices through their
/// registries. Throws io::CaseError naming the key for a value no registry knows (the schema
/// and the registries disagree: a bug the schema walk of tests/app catches). Records each key
/// read in *keys_read when given.
CaseConfig read_case_config(const io::Case& c, KeysRead* keys_read = nullptr);

}  // namespace afloc::app

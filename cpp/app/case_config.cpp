#include "app/case_config.hpp"

#include <stdexcept>

#include "core/error.hpp"
#include "drag/drag_law.hpp"
#include "drag/hydrodynamic_torque.hpp"
#include "flow/fluid_profiles.hpp"

namespace afloc::app {
namespace {

// The keys of one group: from the case when the group is present, else the schema's defaults.
class GroupReader {
 public:
  GroupReader(const io::Case& c, const std::string& group, KeysRead* log) : c_(c), group_(group), log_(log) {
    const io::CaseSchema* schema = c.schema();
    const int g = schema->find(group);
    if (g < 0) throw std::logic_error("read_case_config: no group &" + group + " in the schema");
    spec_ = &schema->groups()[static_cast<std::size_t>(g)];
    present_ = c.has(group);
  }
  [[nodiscard]] bool present() const { return present_; }

  Real real(const std::string& key) { return present_ ? (mark(key), c_.real(group_, key)) : fallback<Real>(key); }
  long integer(const std::string& key) {
    return present_ ? (mark(key), c_.integer(group_, key)) : fallback<long>(key);
  }
  bool logical(const std::string& key) {
    return present_ ? (mark(key), c_.logical(group_, key)) : fallback<bool>(key);
  }
  std::string string(const std::string& key) {
    return present_ ? (mark(key), c_.string(group_, key)) : fallback<std::string>(key);
  }
  std::vector<Real> real_array(const std::string& key) {
    return present_ ? (mark(key), c_.real_array(group_, key)) : fallback<std::vector<Real>>(key);
  }
  /// A choice key looked up in its registry; a name the registry does not know is reported
  /// against the key (the schema's choices come from the same registry, so this is a bug).
  template <class Value>
  Value choice(const std::string& key, const Registry<Value>& registry) {
    const std::string name = string(key);
    const Value* v = registry.find(name);
    if (v == nullptr) {
      c_.fail(group_, key, "'" + name + "' is not a " + registry.category() + " this build knows");
    }
    return *v;
  }
  /// A choice key whose name the module itself looks up (checked here against its registry).
  template <class Value>
  std::string choice_name(const std::string& key, const Registry<Value>& registry) {
    (void)choice(key, registry);
    return string(key);
  }

 private:
  void mark(const std::string& key) {
    if (log_ != nullptr) log_->emplace(group_, key);
  }
  // An absent group that takes its defaults (GroupSpec::defaults_when_absent): the schema's
  // default. Reading a group that switches a module off while it is absent is a bug.
  template <class T>
  T fallback(const std::string& key) {
    if (!spec_->takes_defaults_when_absent())
      throw std::logic_error("read_case_config: &" + group_ + " is absent (module off) and has no values");
    const int k = spec_->find(key);
    if (k < 0) throw std::logic_error("read_case_config: no key " + key + " in &" + group_);
    const auto& d = spec_->keys()[static_cast<std::size_t>(k)].default_value;
    if (!d || !std::holds_alternative<T>(*d))
      throw std::logic_error("read_case_config: &" + group_ + " " + key + " has no default of this type");
    mark(key);
    return std::get<T>(*d);
  }

  const io::Case& c_;
  std::string group_;
  KeysRead* log_;
  const io::GroupSpec* spec_ = nullptr;
  bool present_ = false;
};

}  // namespace

CaseConfig read_case_config(const io::Case& c, KeysRead* log) {
  CaseConfig cfg;
  {
    GroupReader r(c, "run", log);
    cfg.run.name = r.string("name");
    cfg.run.end_time_s = r.real("end_time_s");
    cfg.run.progress_interval_s = r.real("progress_interval_s");
    cfg.run.threads = static_cast<int>(r.integer("threads"));
    cfg.run.stop_at_equilibrium = r.logical("stop_at_equilibrium");
  }
  {
    GroupReader r(c, "domain", log);
    auto& d = cfg.domain;
    d.length_m = r.real("length_m");
    d.width_m = r.real("width_m");
    d.thickness_m = r.real("thickness_m");
    d.lower_boundary = r.choice("lower_boundary", boundary_kind_registry());
    d.upper_boundary = r.choice("upper_boundary", boundary_kind_registry());
    const std::vector<Real> g = r.real_array("gravity_m_per_s2");
    d.gravity_m_per_s2 = Vec2(g[0], g[1]);
  }
  {
    GroupReader r(c, "fluid", log);
    auto& f = cfg.fluid;
    f.density_kg_per_m3 = r.real("density_kg_per_m3");
    f.viscosity_Pa_s = r.real("viscosity_Pa_s");
    f.bulk_velocity_m_per_s = r.real("bulk_velocity_m_per_s");
    f.prescribed_profile = r.choice_name("prescribed_profile", flow::prescribed_flow_registry());
    f.shear_rate_1_per_s = r.real("shear_rate_1_per_s");
  }
  {
    GroupReader r(c, "particles", log);
    auto& p = cfg.particles;
    p.count = r.integer("count");
    p.diameter_m = r.real("diameter_m");
    p.density_kg_per_m3 = r.real("density_kg_per_m3");
    p.time_step_s = r.real("time_step_s");
    p.integrator = r.choice("integrator", integrator_registry());
    p.macro_step_s = r.real("macro_step_s");
    p.reach_margin_m = r.real("reach_margin_m");
    p.sub_step_ratio = r.integer("sub_step_ratio");
    p.fine_step_fluid_hold = r.integer("fine_step_fluid_hold");
    p.fine_step_multiple_max = r.integer("fine_step_multiple_max");
    p.shortest_sub_step_s = r.real("shortest_sub_step_s");
    p.scaled_sub_step_margin = r.choice("sub_step_margin", sub_step_margin_registry());
    p.resort_interval_rebuilds = r.integer("resort_interval_rebuilds");
    p.seed = r.integer("seed");
    p.min_gap_m = r.real("min_gap_m");
    p.initial_velocity = r.choice("initial_velocity", initial_velocity_registry());
  }
  {
    GroupReader r(c, "contact", log);
    auto& k = cfg.contact;
    k.normal_model = r.choice("normal_model", normal_contact_registry());
    k.settings.spring_constant_N_per_m = r.real("spring_constant_N_per_m");
    k.settings.restitution = r.real("restitution");
    k.tangential_model = r.choice("tangential_model", tangential_contact_registry());
    k.settings.tangential_stiffness_ratio = r.real("tangential_stiffness_ratio");
    k.settings.friction_coefficient = r.real("friction_coefficient");
    k.skin_m = r.real("skin_m");
    k.encounter_gap_over_Rp = r.real("encounter_gap_over_Rp");
    k.min_steps_per_contact = r.integer("min_steps_per_contact");
  }
  if (GroupReader r(c, "drag", log); r.present()) {
    DragConfig d;
    d.model = r.choice_name("model", drag::drag_law_registry());
    d.buoyancy = r.logical("buoyancy");
    d.hydrodynamic_torque = r.choice_name("hydrodynamic_torque", drag::hydrodynamic_torque_registry());
    cfg.drag = d;
  }
  if (GroupReader r(c, "coalescence", log); r.present()) {
    CoalescenceConfig k;
    auto& p = k.parameters;
    p.criterion = r.choice_name("criterion", flocs::coalescence_registry());
    p.kinetic_energy = r.choice_name("kinetic_energy", flocs::kinetic_energy_registry());
    k.energy_barrier_from = r.choice("energy_barrier_from", flocs::energy_barrier_source_registry());
    const Real barrier_J = r.real("energy_barrier_J");
    if (k.energy_barrier_from == flocs::EnergyBarrierSource::value) p.energy_barrier_J = barrier_J;
    p.asphaltene_solubility_Pa05 = r.real("delta_asphaltene_Pa05");
    p.solution_solubility_Pa05 = r.real("delta_solution_Pa05");
    p.temperature_K = r.real("temperature_K");
    p.c1_Pa = r.real("c1_Pa");
    p.c2 = r.real("c2");
    p.bond_rule = r.choice_name("bond_rule", flocs::bond_rule_registry());
    p.bond_distance_factor = r.real("bond_distance_factor");
    p.test_at = r.choice_name("test_at", flocs::coalescence_test_at_registry());
    p.rejoin_delay_s = r.real("rejoin_delay_s");
    cfg.coalescence = k;
  }
  if (GroupReader r(c, "fragmentation", log); r.present()) {
    flocs::FragmentationParameters p;
    p.criterion = r.choice_name("criterion", flocs::fragmentation_registry());
    p.bond_strength_N = r.real("bond_strength_N");
    p.normal_mode = r.choice_name("normal_mode", flocs::normal_mode_registry());
    cfg.fragmentation = p;
  }
  if (GroupReader r(c, "coupling", log); r.present()) {
    CouplingConfig k;
    k.mode = r.choice("mode", coupling_mode_registry());
    k.exchange = r.choice("exchange", exchange_scheme_registry());
    k.fluid_time_scheme = r.choice("fluid_time_scheme", fluid_time_scheme_registry());
    k.fluid_time_step_s = r.real("fluid_time_step_s");
    k.cells_x = r.integer("cells_x");
    k.cells_y = r.integer("cells_y");
    k.fluid_mass_tolerance_step = r.real("fluid_mass_tolerance_step");
    k.fluid_time_dominance = r.real("fluid_time_dominance");
    k.fluid_max_outer_iterations = static_cast<int>(r.integer("fluid_max_outer_iterations"));
    k.time_interpolation = r.choice("time_interpolation", time_interpolation_registry());
    cfg.coupling = k;
  }
  {
    GroupReader r(c, "output", log);
    auto& o = cfg.output;
    o.directory = r.string("directory");
    o.timeseries_interval_s = r.real("timeseries_interval_s");
    o.snapshot_interval_s = r.real("snapshot_interval_s");
    o.psd_interval_s = r.real("psd_interval_s");
    o.floc_radius = r.choice("floc_radius", flocs::floc_radius_registry());
  }
  {
    GroupReader r(c, "checkpoint", log);
    cfg.checkpoint.interval_s = r.real("interval_s");
  }
  {
    GroupReader r(c, "reference", log);
    auto& k = cfg.reference;
    k.aggregation.name = r.string("aggregation_kernel");
    k.aggregation.rate_constant_m3_per_s = r.real("kernel_rate_constant_m3_per_s");
    k.aggregation.table_file = r.string("kernel_table_file");
    k.breakage.name = r.string("breakage_selection");
    k.breakage.shear_exponent = r.real("breakage_shear_exponent");
    k.breakage.size_exponent = r.real("breakage_size_exponent");
    k.breakage.table_file = r.string("breakage_table_file");
    k.daughters.name = r.string("daughters");
    k.daughters.table_file = r.string("daughter_table_file");
  }
  return cfg;
}

}  // namespace afloc::app

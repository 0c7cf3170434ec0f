// The typed configuration against the schema: every key the schema declares is read (no key
// that nothing reads), every choice the schema admits is an entry of its registry and every
// registry entry a choice, the modules' own defaults are the schema's, and each coalescence
// input error names the key at fault.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <variant>

#include "analysis/compare_report.hpp"
#include "reference/aggregation_kernels.hpp"
#include "reference/breakage_models.hpp"
#include "app/case_config.hpp"
#include "app/case_definition.hpp"
#include "app/model_registries.hpp"
#include "app/scene_setup.hpp"
#include "core/error.hpp"
#include "dem/dem_system.hpp"
#include "drag/drag_law.hpp"
#include "drag/hydrodynamic_torque.hpp"
#include "flow/fluid_profiles.hpp"
#include "io/case_schema.hpp"

namespace afloc::app {
namespace {

// Every group present, every key defaulted (the required keys given).
const char* kEveryGroup = R"(&run end_time_s = 1e-6 /
&domain length_m = 4e-5, width_m = 2e-5 /
&fluid bulk_velocity_m_per_s = 0.5 /
&particles count = 20 /
&contact /
&drag /
&coalescence /
&fragmentation /
&coupling cells_x = 8, cells_y = 4 /
&output /
&checkpoint /
&reference /
)";

template <class T>
T schema_default(const std::string& group, const std::string& key) {
  const io::CaseSchema& s = case_schema();
  const io::GroupSpec& g = s.groups()[static_cast<std::size_t>(s.find(group))];
  const int k = g.find(key);
  EXPECT_GE(k, 0) << group << " " << key;
  return std::get<T>(*g.keys()[static_cast<std::size_t>(k)].default_value);
}

TEST(SchemaWalk, EveryKeyOfEveryGroupIsRead) {
  const io::Case c = io::parse_case(kEveryGroup, "case.nml", case_schema());
  KeysRead read;
  (void)read_case_config(c, &read);
  std::size_t keys = 0;
  for (const io::GroupSpec& g : case_schema().groups()) {
    ASSERT_TRUE(c.has(g.name())) << "the walk needs every group present: &" << g.name();
    for (const io::KeySpec& k : g.keys()) {
      ++keys;
      EXPECT_TRUE(read.count({g.name(), k.name})) << "&" << g.name() << " " << k.name << " is read by nothing";
    }
  }
  EXPECT_EQ(read.size(), keys);  // and nothing is read that the schema does not declare
}

// Each choice key and the registry its choices come from.
std::map<std::pair<std::string, std::string>, std::vector<std::string>> registry_of_each_choice() {
  return {
      {{"domain", "lower_boundary"}, boundary_kind_registry().names()},
      {{"domain", "upper_boundary"}, boundary_kind_registry().names()},
      {{"fluid", "prescribed_profile"}, flow::prescribed_flow_registry().names()},
      {{"particles", "integrator"}, integrator_registry().names()},
      {{"particles", "sub_step_margin"}, sub_step_margin_registry().names()},
      {{"reference", "aggregation_kernel"}, reference::aggregation_kernel_names()},
      {{"reference", "breakage_selection"}, reference::breakage_selection_names()},
      {{"reference", "daughters"}, reference::daughter_distribution_names()},
      {{"particles", "initial_velocity"}, initial_velocity_registry().names()},
      {{"contact", "normal_model"}, normal_contact_registry().names()},
      {{"contact", "tangential_model"}, tangential_contact_registry().names()},
      {{"drag", "model"}, drag::drag_law_registry().names()},
      {{"drag", "hydrodynamic_torque"}, drag::hydrodynamic_torque_registry().names()},
      {{"coalescence", "criterion"}, flocs::coalescence_registry().names()},
      {{"coalescence", "kinetic_energy"}, flocs::kinetic_energy_registry().names()},
      {{"coalescence", "energy_barrier_from"}, flocs::energy_barrier_source_registry().names()},
      {{"coalescence", "bond_rule"}, flocs::bond_rule_registry().names()},
      {{"coalescence", "test_at"}, flocs::coalescence_test_at_registry().names()},
      {{"fragmentation", "criterion"}, flocs::fragmentation_registry().names()},
      {{"fragmentation", "normal_mode"}, flocs::normal_mode_registry().names()},
      {{"coupling", "mode"}, coupling_mode_registry().names()},
      {{"coupling", "exchange"}, exchange_scheme_registry().names()},
      {{"coupling", "fluid_time_scheme"}, fluid_time_scheme_registry().names()},
      {{"coupling", "time_interpolation"}, time_interpolation_registry().names()},
      {{"output", "floc_radius"}, flocs::floc_radius_registry().names()},
  };
}

TEST(SchemaWalk, EveryChoiceKeyTakesItsChoicesFromItsRegistry) {
  const auto registries = registry_of_each_choice();
  std::size_t choice_keys = 0;
  for (const io::GroupSpec& g : case_schema().groups()) {
    for (const io::KeySpec& k : g.keys()) {
      if (k.kind != io::KeyKind::choice) continue;
      ++choice_keys;
      const auto it = registries.find({g.name(), k.name});
      ASSERT_NE(it, registries.end()) << "&" << g.name() << " " << k.name << ": a choice without a registry";
      EXPECT_EQ(k.choices, it->second) << "&" << g.name() << " " << k.name;
      // and each choice, written in a case, reads into its value
      for (const std::string& choice : k.choices) {
        std::string t = kEveryGroup;
        const std::string head = "&" + g.name() + " ";
        t.insert(t.find(head) + head.size(), "\n" + k.name + " = '" + choice + "'\n");
        const io::Case c = io::parse_case(t, "case.nml", case_schema());
        EXPECT_NO_THROW((void)read_case_config(c)) << "&" << g.name() << " " << k.name << " = '" << choice << "'";
      }
    }
  }
  EXPECT_EQ(choice_keys, registries.size());
}

TEST(Registries, AnUnknownBoundaryKindIsRefusedNotTakenForSymmetry) {
  EXPECT_EQ(boundary_kind_registry().at("wall"), dem::BoundaryKind::wall);
  EXPECT_EQ(boundary_kind_registry().at("symmetry"), dem::BoundaryKind::symmetry);
  EXPECT_EQ(boundary_kind_registry().find("slip"), nullptr);
  try {
    (void)boundary_kind_registry().at("slip");
    ADD_FAILURE() << "'slip' accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown boundary kind 'slip' (one of 'wall', 'symmetry')");
  }
}

TEST(Registries, NoneSwitchesAModuleOff) {
  EXPECT_EQ(drag::make_drag_law("none", {}), nullptr);
  auto state = std::make_shared<flocs::FlocState>();
  flocs::CoalescenceParameters cq;
  cq.criterion = "none";
  EXPECT_EQ(flocs::coalescence_registry().at("none")(cq, state), nullptr);
  flocs::FragmentationParameters fq;
  fq.criterion = "none";
  EXPECT_EQ(flocs::fragmentation_registry().at("none")(fq, state), nullptr);
  cq.criterion = "energy_barrier";
  EXPECT_NE(flocs::coalescence_registry().at("energy_barrier")(cq, state), nullptr);
}

// The struct initialisers of the modules (kept for the tests and benchmarks that build modules
// without a case) are the schema's defaults: the schema stays their single source.
TEST(ModuleDefaults, AreTheSchemasDefaults) {
  const dem::DemParameters q;
  EXPECT_EQ(q.domain.length_m, schema_default<Real>("domain", "length_m"));
  EXPECT_EQ(q.domain.width_m, schema_default<Real>("domain", "width_m"));
  EXPECT_EQ(q.domain.thickness_m, schema_default<Real>("domain", "thickness_m"));
  EXPECT_EQ(q.domain.lower, boundary_kind_registry().at(schema_default<std::string>("domain", "lower_boundary")));
  EXPECT_EQ(q.domain.upper, boundary_kind_registry().at(schema_default<std::string>("domain", "upper_boundary")));
  const auto g = schema_default<std::vector<Real>>("domain", "gravity_m_per_s2");
  EXPECT_EQ(q.gravity_m_per_s2.x(), g[0]);
  EXPECT_EQ(q.gravity_m_per_s2.y(), g[1]);
  EXPECT_EQ(q.time_step_s, schema_default<Real>("particles", "time_step_s"));
  // The one default that differs on purpose: a case runs the multi-rate integrator unless it
  // asks for the uniform step, while a DemSystem built in code keeps the uniform step, the
  // reference that the tests and benchmarks compare against (docs/multirate.md).
  EXPECT_EQ(q.integrator, dem::Integrator::uniform);
  EXPECT_EQ(integrator_registry().at(schema_default<std::string>("particles", "integrator")),
            dem::Integrator::multirate);
  EXPECT_EQ(q.multirate.macro_step_s, schema_default<Real>("particles", "macro_step_s"));
  EXPECT_EQ(q.multirate.margin_m, schema_default<Real>("particles", "reach_margin_m"));
  EXPECT_EQ(q.multirate.sub_step_ratio, schema_default<long>("particles", "sub_step_ratio"));
  EXPECT_EQ(q.multirate.shortest_sub_step_s, schema_default<Real>("particles", "shortest_sub_step_s"));
  EXPECT_EQ(q.multirate.fine_step_fluid_hold, schema_default<long>("particles", "fine_step_fluid_hold"));
  EXPECT_EQ(q.multirate.fine_step_multiple_max, schema_default<long>("particles", "fine_step_multiple_max"));
  EXPECT_EQ(q.multirate.scaled_sub_step_margin,
            sub_step_margin_registry().at(schema_default<std::string>("particles", "sub_step_margin")));
  // compare's population balance (analysis::CompareOptions) when a run has no &reference
  const analysis::CompareOptions compare;
  EXPECT_EQ(compare.pbe_aggregation.name, schema_default<std::string>("reference", "aggregation_kernel"));
  EXPECT_EQ(compare.pbe_aggregation.rate_constant_m3_per_s,
            schema_default<Real>("reference", "kernel_rate_constant_m3_per_s"));
  EXPECT_EQ(compare.pbe_breakage.name, schema_default<std::string>("reference", "breakage_selection"));
  EXPECT_EQ(compare.pbe_breakage.shear_exponent, schema_default<Real>("reference", "breakage_shear_exponent"));
  EXPECT_EQ(compare.pbe_breakage.size_exponent, schema_default<Real>("reference", "breakage_size_exponent"));
  EXPECT_EQ(compare.pbe_daughters.name, schema_default<std::string>("reference", "daughters"));
  EXPECT_EQ(q.skin_m, schema_default<Real>("contact", "skin_m"));
  EXPECT_EQ(q.encounter_gap_over_radius, schema_default<Real>("contact", "encounter_gap_over_Rp"));
  EXPECT_EQ(q.min_steps_per_contact, schema_default<long>("contact", "min_steps_per_contact"));
  EXPECT_EQ(q.contact.normal_stiffness_N_per_m, schema_default<Real>("contact", "spring_constant_N_per_m"));
  EXPECT_EQ(q.buoyancy, schema_default<bool>("drag", "buoyancy"));
  EXPECT_EQ(q.fluid_density_kg_per_m3, schema_default<Real>("fluid", "density_kg_per_m3"));

  const drag::FluidProperties f;
  EXPECT_EQ(f.density_kg_per_m3, schema_default<Real>("fluid", "density_kg_per_m3"));
  EXPECT_EQ(f.viscosity_Pa_s, schema_default<Real>("fluid", "viscosity_Pa_s"));
  const flow::ProfileParameters p;
  EXPECT_EQ(p.bulk_velocity_m_per_s, schema_default<Real>("fluid", "bulk_velocity_m_per_s"));
  EXPECT_EQ(p.shear_rate_1_per_s, schema_default<Real>("fluid", "shear_rate_1_per_s"));
  EXPECT_EQ(p.width_m, schema_default<Real>("domain", "width_m"));

  const flocs::CoalescenceParameters c;
  EXPECT_EQ(c.criterion, schema_default<std::string>("coalescence", "criterion"));
  EXPECT_EQ(c.energy_barrier_J.has_value(),
            flocs::energy_barrier_source_registry().at(schema_default<std::string>("coalescence", "energy_barrier_from")) ==
                flocs::EnergyBarrierSource::value);
  EXPECT_EQ(c.asphaltene_solubility_Pa05, schema_default<Real>("coalescence", "delta_asphaltene_Pa05"));
  EXPECT_EQ(c.solution_solubility_Pa05, schema_default<Real>("coalescence", "delta_solution_Pa05"));
  EXPECT_EQ(c.temperature_K, schema_default<Real>("coalescence", "temperature_K"));
  EXPECT_EQ(c.c1_Pa, schema_default<Real>("coalescence", "c1_Pa"));
  EXPECT_EQ(c.c2, schema_default<Real>("coalescence", "c2"));
  EXPECT_EQ(c.kinetic_energy, schema_default<std::string>("coalescence", "kinetic_energy"));
  EXPECT_EQ(c.bond_rule, schema_default<std::string>("coalescence", "bond_rule"));
  EXPECT_EQ(c.bond_distance_factor, schema_default<Real>("coalescence", "bond_distance_factor"));
  EXPECT_EQ(c.test_at, schema_default<std::string>("coalescence", "test_at"));

  const flocs::FragmentationParameters fr;
  EXPECT_EQ(fr.criterion, schema_default<std::string>("fragmentation", "criterion"));
  EXPECT_EQ(fr.bond_strength_N, schema_default<Real>("fragmentation", "bond_strength_N"));
  EXPECT_EQ(fr.normal_mode, schema_default<std::string>("fragmentation", "normal_mode"));
}

TEST(CaseConfig, AnAbsentOutputOrCheckpointGroupTakesTheSchemasDefaults) {
  const io::Case c = io::parse_case("&run end_time_s = 1e-6 /\n&domain /\n&fluid /\n&particles /\n&contact /\n",
                                    "case.nml", case_schema());
  const CaseConfig cfg = read_case_config(c);
  EXPECT_EQ(cfg.output.directory, schema_default<std::string>("output", "directory"));
  EXPECT_EQ(cfg.output.timeseries_interval_s, schema_default<Real>("output", "timeseries_interval_s"));
  EXPECT_EQ(cfg.output.snapshot_interval_s, schema_default<Real>("output", "snapshot_interval_s"));
  EXPECT_EQ(cfg.output.psd_interval_s, schema_default<Real>("output", "psd_interval_s"));
  EXPECT_EQ(cfg.output.floc_radius, flocs::FlocRadius::gyration);
  EXPECT_EQ(cfg.checkpoint.interval_s, schema_default<Real>("checkpoint", "interval_s"));
  EXPECT_FALSE(cfg.drag || cfg.coalescence || cfg.fragmentation || cfg.coupling);  // modules off
}

// A scene error of the &coalescence group, or "" if the scene builds.
std::string coalescence_error(const std::string& keys) {
  const std::string text = std::string("&run end_time_s = 1e-6 /\n&domain length_m = 4e-5, width_m = 2e-5 /\n"
                                       "&fluid bulk_velocity_m_per_s = 0.5 /\n&particles count = 20 /\n&contact /\n"
                                       "&coalescence\n") + keys + "/\n";
  try {
    (void)build_scene(io::parse_case(text, "case.nml", case_schema()));
  } catch (const io::CaseError& e) {
    return e.what();
  }
  return "";
}

TEST(CoalescenceErrors, EachNamesTheKeyAtFault) {
  // line 6 opens the group; the keys follow one a line
  std::string e = coalescence_error("  c2 = -100\n");
  EXPECT_NE(e.find("case.nml:7: &coalescence c2"), std::string::npos) << e;
  EXPECT_NE(e.find("negative barrier"), std::string::npos) << e;
  // equal solubility parameters: the one written in the case is named (the other in the text)
  e = coalescence_error("  delta_asphaltene_Pa05 = 9490\n  temperature_K = 300\n");
  EXPECT_NE(e.find("case.nml:7: &coalescence delta_asphaltene_Pa05"), std::string::npos) << e;
  EXPECT_NE(e.find("delta_solution_Pa05"), std::string::npos) << e;
  e = coalescence_error("  temperature_K = 300\n  delta_solution_Pa05 = 18620\n");
  EXPECT_NE(e.find("case.nml:8: &coalescence delta_solution_Pa05"), std::string::npos) << e;
  EXPECT_EQ(coalescence_error(""), "");
}

}  // namespace
}  // namespace afloc::app

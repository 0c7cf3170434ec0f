#include "app/scene_setup.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "dem/placement.hpp"
#include "drag/drag_law.hpp"
#include "drag/hydrodynamic_torque.hpp"
#include "flocs/floc_modules.hpp"
#include "flow/fluid_profiles.hpp"
#include "io/number_format.hpp"

namespace afloc::app {
namespace {

dem::DemParameters dem_parameters(const io::Case& c, const CaseConfig& cfg) {
  dem::DemParameters q;
  q.domain.length_m = cfg.domain.length_m;
  q.domain.width_m = cfg.domain.width_m;
  q.domain.thickness_m = cfg.domain.thickness_m;
  q.domain.lower = cfg.domain.lower_boundary;
  q.domain.upper = cfg.domain.upper_boundary;
  q.gravity_m_per_s2 = cfg.domain.gravity_m_per_s2;
  q.time_step_s = cfg.particles.time_step_s;
  q.integrator = cfg.particles.integrator;
  q.multirate.macro_step_s = cfg.particles.macro_step_s;
  q.multirate.margin_m = cfg.particles.reach_margin_m;
  q.multirate.sub_step_ratio = static_cast<int>(cfg.particles.sub_step_ratio);
  q.multirate.shortest_sub_step_s = cfg.particles.shortest_sub_step_s;
  q.multirate.fine_step_fluid_hold = static_cast<int>(cfg.particles.fine_step_fluid_hold);
  q.multirate.fine_step_multiple_max = static_cast<int>(cfg.particles.fine_step_multiple_max);
  q.multirate.scaled_sub_step_margin = cfg.particles.scaled_sub_step_margin;
  // The multi-rate steps' defaults never undercut a longer particle step the case asks for: the
  // step's own checks below then name time_step_s, and the relations below name only keys the
  // case gave.
  if (!c.given("particles", "shortest_sub_step_s"))
    q.multirate.shortest_sub_step_s = std::max(q.multirate.shortest_sub_step_s, q.time_step_s);
  if (!c.given("particles", "macro_step_s"))
    q.multirate.macro_step_s = std::max(q.multirate.macro_step_s, q.time_step_s);
  q.resort_interval_rebuilds = static_cast<int>(cfg.particles.resort_interval_rebuilds);
  if (q.integrator == dem::Integrator::multirate &&
      q.multirate.shortest_sub_step_s < q.time_step_s) {
    c.fail("particles", "shortest_sub_step_s",
           "the shortest sub-step must not be shorter than the particle step time_step_s = " +
               io::format_real(q.time_step_s) + " s");
  }
  if (q.integrator == dem::Integrator::multirate && q.multirate.macro_step_s < q.time_step_s) {
    c.fail("particles", "macro_step_s",
           "the macro step must not be shorter than the particle step time_step_s = " +
               io::format_real(q.time_step_s) + " s");
  }
  q.skin_m = cfg.contact.skin_m;
  q.encounter_gap_over_radius = cfg.contact.encounter_gap_over_Rp;
  if (q.encounter_gap_over_radius * Real(0.5) * cfg.particles.diameter_m > q.skin_m) {
    c.fail("contact", c.given("contact", "encounter_gap_over_Rp") ? "encounter_gap_over_Rp" : "skin_m",
           "the encounter gap " + io::format_real(q.encounter_gap_over_radius) + " R_p = " +
               io::format_real(q.encounter_gap_over_radius * Real(0.5) * cfg.particles.diameter_m) +
               " m exceeds the contact-list skin skin_m = " + io::format_real(q.skin_m) +
               " m: a pair could leave the candidate list with its encounter open (docs/model.md)");
  }
  q.min_steps_per_contact = static_cast<int>(cfg.contact.min_steps_per_contact);
  // the normal sub-model first: the tangential one derives its stiffness and damping from it
  cfg.contact.normal_model(cfg.contact.settings, q.contact);
  cfg.contact.tangential_model(cfg.contact.settings, q.contact);
  q.fluid_density_kg_per_m3 = cfg.fluid.density_kg_per_m3;
  q.buoyancy = cfg.drag && cfg.drag->buoyancy;
  return q;
}

// Mean |du/dy| over the particle-laden band [R, W - R] (physics notes: gamma of a wall-bounded
// channel is not one number; this is the one reported and used by the reference models).
Real mean_shear_rate(const dem::FluidSampler& f, Real width, Real radius) {
  const int n = 400;
  Real sum = 0;
  for (int k = 0; k < n; ++k) {
    const Real y = radius + (width - 2 * radius) * (k + Real(0.5)) / n;
    sum += std::abs(f.shear_rate_at(0, y));
  }
  return sum / n;
}

// The solved flow of &coupling (Eq 1-4): grid, solver, bulk-velocity control.
std::unique_ptr<coupling::CoupledFlow> make_coupled_flow(const io::Case& c, const CaseConfig& cfg, const dem::DemParameters& q) {
  const CouplingConfig& k = *cfg.coupling;
  const int nx = static_cast<int>(k.cells_x);
  const int ny = static_cast<int>(k.cells_y);
  const Real d = cfg.particles.diameter_m;
  const Real dx = q.domain.length_m / nx, dy = q.domain.width_m / ny;
  if (dx < d) {
    c.fail("coupling", "cells_x", "fluid cells " + io::format_real(dx) + " m long are shorter than a primary (" +
                                      io::format_real(d) + " m): the porosity of Eq 3 needs cells a few primaries wide");
  }
  if (dy < d) {
    c.fail("coupling", "cells_y", "fluid cells " + io::format_real(dy) + " m wide are narrower than a primary (" +
                                      io::format_real(d) + " m): the porosity of Eq 3 needs cells a few primaries wide");
  }
  const Real dt_f = k.fluid_time_step_s;
  const Real u_max = 1.5 * cfg.fluid.bulk_velocity_m_per_s;
  const Real cfl = u_max * dt_f / std::min(dx, dy);
  if (cfl > 1) {
    c.fail("coupling", "fluid_time_step_s",
           "the convective Courant number u_max dt_f / dx = " + io::format_real(cfl) +
               " exceeds 1 (u_max = 1.5 U = " + io::format_real(u_max) +
               " m/s): SIMPLE's outer iterations would not converge within a step; use dt_f <= " +
               io::format_real(std::min(dx, dy) / u_max) + " s");
  }
  flow::Grid grid{nx, ny, q.domain.length_m, q.domain.width_m};
  flow::Fluid fluid{cfg.fluid.density_kg_per_m3, cfg.fluid.viscosity_Pa_s};
  auto side = [](dem::BoundaryKind kind) { return kind == dem::BoundaryKind::wall ? flow::Boundary::Wall : flow::Boundary::Symmetry; };
  flow::Boundaries bc{flow::Boundary::Periodic, flow::Boundary::Periodic, side(q.domain.lower), side(q.domain.upper)};
  pf_options options = flow::default_options();
  options.mass_tolerance_step = k.fluid_mass_tolerance_step;
  options.time_dominance = k.fluid_time_dominance;
  options.max_outer = k.fluid_max_outer_iterations;
  options.time_scheme = k.fluid_time_scheme;
  flow::PorousFlowSolver solver(grid, fluid, bc, options);
  solver.set_gravity(q.gravity_m_per_s2.x(), q.gravity_m_per_s2.y());
  solver.set_bulk_velocity(cfg.fluid.bulk_velocity_m_per_s);
  coupling::CoupledFlowParameters p;
  p.mode = k.mode;
  p.exchange = k.exchange;
  switch (k.time_interpolation) {
    case TimeInterpolation::hold:  // the DEM sub-steps see the field of the fluid step's start: what
      break;                       // CoupledFlow does (Figure 2); another entry needs its own code here
  }
  p.thickness_m = q.domain.thickness_m;
  p.fluid_density_kg_per_m3 = fluid.density_kg_per_m3;
  return std::make_unique<coupling::CoupledFlow>(std::move(solver),
                                                 coupling::CellGrid{nx, ny, q.domain.length_m, q.domain.width_m}, p);
}

}  // namespace

std::string SceneSummary::text() const {
  std::ostringstream s;
  for (const auto& [key, value] : entries) s << key << " = " << io::format_real(value) << "\n";
  return s.str();
}

Scene build_scene(const io::Case& c) { return build_scene(c, read_case_config(c)); }

Scene build_scene(const io::Case& c, const CaseConfig& cfg) {
  Scene scene;
  const dem::DemParameters q = dem_parameters(c, cfg);
  {
    // The paper's flow is laminar (Re 310-630 on 2W and U); refuse a turbulent channel.
    const Real re = cfg.fluid.density_kg_per_m3 * cfg.fluid.bulk_velocity_m_per_s * 2 * q.domain.width_m /
                    cfg.fluid.viscosity_Pa_s;
    if (re > 2300) {
      c.fail("fluid", "bulk_velocity_m_per_s",
             "the channel Reynolds number rho U 2W / mu = " + io::format_real(re) +
                 " is above 2300: the flow would be turbulent, and this model (like the paper's, "
                 "Re 310-630) is laminar");
    }
  }
  if (2 * (2 * Real(0.5) * cfg.particles.diameter_m + q.skin_m) > q.domain.length_m) {
    c.fail("domain", "length_m", "the streamwise period must hold at least two contact-search cells "
                                 "(2 x (diameter + skin))");
  }
  scene.dem = std::make_unique<dem::DemSystem>(q);
  dem::DemSystem& dem = *scene.dem;

  // The fluid: the prescribed flow of &fluid when &coupling is absent (no CFD at all), else
  // the solved flow, started developed (a steady solve at the target bulk velocity with the
  // porosity of the placed primaries) before the particles are released.
  flow::ProfileParameters profile;
  profile.bulk_velocity_m_per_s = cfg.fluid.bulk_velocity_m_per_s;
  profile.shear_rate_1_per_s = cfg.fluid.shear_rate_1_per_s;
  profile.width_m = q.domain.width_m;
  std::unique_ptr<dem::FluidSampler> fluid;
  std::unique_ptr<coupling::CoupledFlow> coupled;
  if (cfg.coupling) {
    coupled = make_coupled_flow(c, cfg, q);
    if (cfg.coupling->exchange == coupling::ExchangeScheme::semi_implicit &&
        cfg.coupling->mode == coupling::CouplingMode::two_way) {
      // the semi-implicit exchange reads the bodies' velocities and the drag law's coefficient
      if (!cfg.drag) c.fail("coupling", "exchange", "the semi-implicit exchange needs a drag law (&drag)");
      try {
        coupled->attach_exchange_inputs(dem.bodies(),
                                        drag::make_drag_law(cfg.drag->model, {cfg.fluid.density_kg_per_m3,
                                                                              cfg.fluid.viscosity_Pa_s}));
      } catch (const InputError& e) {
        c.fail("coupling", "exchange", e.what());
      }
    }
    scene.fluid_time_step_s = cfg.coupling->fluid_time_step_s;
  } else {
    const std::string& profile_name = cfg.fluid.prescribed_profile;
    const flow::PrescribedFlow& prescribed = flow::prescribed_flow_registry().at(profile_name);
    if (prescribed.needs_wall_below_symmetry_above &&
        (q.domain.lower != dem::BoundaryKind::wall || q.domain.upper != dem::BoundaryKind::symmetry)) {
      c.fail("fluid", "prescribed_profile",
             "the " + profile_name + " profile runs from a wall at y = 0 to a symmetry plane at y = W; "
             "set lower_boundary = 'wall' and upper_boundary = 'symmetry'");
    }
    fluid = prescribed.make(profile);
  }

  // Primaries: random placement without contact (Figure 2).
  const Real radius = 0.5 * cfg.particles.diameter_m;
  scene.primary_radius_m = radius;
  const Real density = cfg.particles.density_kg_per_m3;
  dem::PlacementRequest r;
  r.count = cfg.particles.count;
  r.radius_m = radius;
  r.min_gap_m = cfg.particles.min_gap_m;
  r.seed = static_cast<std::uint64_t>(cfg.particles.seed);
  std::vector<Vec2> centres;
  try {
    centres = dem::place_primaries_at_random(q.domain, r);
  } catch (const InputError& e) {
    c.fail("particles", "count", e.what());
  }
  for (const Vec2& x : centres) dem.add_primary(x.x(), x.y(), radius, density, 0, 0, 0);
  try {
    dem.check_time_step(q.time_step_s);
  } catch (const InputError& e) {
    c.fail("particles", "time_step_s", e.what());
  }
  if (!centres.empty()) {
    // Velocity Verlet on the undamped spring is stable for omega dt < 2: with few steps per
    // contact (min_steps_per_contact 1 or 2, or strong damping lengthening t_c) the check above
    // can admit a step beyond it.
    const auto& mass = dem.primaries().mass_kg;
    const Real m_eff = *std::min_element(mass.begin(), mass.end()) / 2;
    const Real limit = 2 * std::sqrt(m_eff / q.contact.normal_stiffness_N_per_m);
    if (q.time_step_s > limit) {
      c.fail("particles", "time_step_s",
             "particle time step " + io::format_real(q.time_step_s) + " s is above the stability limit of the "
             "undamped contact spring, 2 sqrt(m_eff / k_n) = " + io::format_real(limit) + " s (m_eff = " +
             io::format_real(m_eff) + " kg): the integration would diverge; use a step <= " +
             io::format_real(limit) + " s");
    }
  }
  // The particle step is checked first: a step too large for the contacts is its own fault,
  // not the fluid step's.
  if (cfg.coupling && scene.fluid_time_step_s < q.time_step_s) {
    c.fail("coupling", "fluid_time_step_s", "the fluid step must not be shorter than the particle step " +
                                                io::format_real(q.time_step_s) + " s");
  }
  if (coupled) {
    scene.start_report = coupled->start(dem.primaries());
    scene.coupled_flow = coupled.get();
    fluid = std::move(coupled);
  }
  // Initial velocities from the local fluid; a sphere in shear spins with half the vorticity,
  // omega_z = -1/2 du/dy.
  if (cfg.particles.initial_velocity == InitialVelocity::fluid) {
    auto& b = dem.bodies();
    for (dem::Index k = 0; k < b.size(); ++k) {
      b.vx_m_per_s[k] = fluid->velocity_at(b.x_m[k], b.y_m[k]);
      b.omega_rad_per_s[k] = -Real(0.5) * fluid->shear_rate_at(b.x_m[k], b.y_m[k]);
    }
  }

  const Real gamma_mean = mean_shear_rate(*fluid, q.domain.width_m, radius);
  const Real gamma_wall = std::abs(fluid->shear_rate_at(0, 0));
  dem.set_fluid(std::move(fluid));

  if (cfg.drag) {
    dem.set_drag(drag::drag_law_registry().at(cfg.drag->model)({cfg.fluid.density_kg_per_m3, cfg.fluid.viscosity_Pa_s}));
    dem.set_hydrodynamic_torque(drag::make_hydrodynamic_torque(
        cfg.drag->hydrodynamic_torque, {cfg.fluid.density_kg_per_m3, cfg.fluid.viscosity_Pa_s}));
  }

  // Flocs: coalescence and fragmentation share one state.
  const flocs::CoalescenceParameters* coalescence = cfg.coalescence ? &cfg.coalescence->parameters : nullptr;
  const flocs::FragmentationParameters* fragmentation = cfg.fragmentation ? &*cfg.fragmentation : nullptr;
  try {
    if (coalescence || fragmentation) {
      auto m = flocs::make_floc_modules(coalescence, fragmentation);
      dem.set_coalescence(std::move(m.coalescence));
      dem.set_fragmentation(std::move(m.fragmentation));
      scene.flocs = m.state;
    }
  } catch (const flocs::CoalescenceParameterError& e) {  // Eq 13 and the options (the module's constructor)
    // the first of the keys at fault that the case writes (else the first: defaulted keys
    // are reported at the group's line)
    const auto& keys = e.keys();
    const auto given = std::find_if(keys.begin(), keys.end(), [&](const std::string& k) { return c.given("coalescence", k); });
    c.fail("coalescence", given != keys.end() ? *given : keys.front(), e.what());
  }
  scene.floc_radius = cfg.output.floc_radius;

  // Derived scene measures (scene.txt).
  const Real v_p = 4 * kPi * radius * radius * radius / 3;
  const auto n = static_cast<Real>(centres.size());
  auto& e = scene.summary.entries;
  e.emplace_back("primary_radius_m", radius);
  e.emplace_back("primary_count", n);
  e.emplace_back("volume_fraction", n * v_p / q.domain.volume_m3());
  e.emplace_back("area_fraction", n * kPi * radius * radius / (q.domain.length_m * q.domain.width_m));
  e.emplace_back("mean_shear_rate_1_per_s", gamma_mean);
  e.emplace_back("wall_shear_rate_1_per_s", gamma_wall);
  e.emplace_back("bulk_velocity_m_per_s", profile.bulk_velocity_m_per_s);
  if (coalescence && dem.coalescence()) {
    e.emplace_back("energy_barrier_J", flocs::energy_barrier_J(*coalescence));
    e.emplace_back("collision_efficiency_model", flocs::model_collision_efficiency(*coalescence));
  }
  e.emplace_back("domain_volume_m3", q.domain.volume_m3());
  e.emplace_back("contact_duration_s", dem.shortest_contact_duration_s());
  e.emplace_back("particle_time_step_s", q.time_step_s);
  return scene;
}

}  // namespace afloc::app

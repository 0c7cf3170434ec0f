#pragma once
// The model categories that a case plugs into the DEM time step (style: physics is chosen by
// the case, not by if-chains in the loop). Each is called once per step on whole arrays, never
// per particle through a virtual call; an absent module is a null pointer that the step skips.
#include <memory>
#include <span>
#include <string>

#include "core/real.hpp"
#include "dem/particle_store.hpp"
#include "dem/renumbering.hpp"

namespace afloc::dem {

class DemSystem;

/// What a module must carry across a checkpoint to resume bit for bit (opaque bytes; empty
/// for a stateless module). Restarts call restore_state on a module built from the same case.
/// A module that keeps anything per primary or per body (caches, histories, index lists)
/// moves it in renumber, which DemSystem::reorder calls with the stores' own renumbering.
class CheckpointedModule {
 public:
  virtual ~CheckpointedModule() = default;
  [[nodiscard]] virtual std::string checkpoint_state() const { return {}; }
  virtual void restore_state(const std::string& /*bytes*/) {}
  /// The primaries and bodies were renumbered (DemSystem::reorder): permute what is indexed by
  /// them and map the indices stored. A module without such state ignores it.
  virtual void renumber(const Renumbering& /*r*/) {}
};

/// Fluid velocity and 3D porosity at each primary's centre (prescribed profile or solved flow).
class FluidSampler : public CheckpointedModule {
 public:
  [[nodiscard]] virtual std::string name() const = 0;
  /// Fills p.fluid_ux_m_per_s, p.fluid_uy_m_per_s and p.porosity at time t.
  virtual void sample(PrimaryStore& p, Real time_s) = 0;
  /// The same for the listed primaries only (the multi-rate integrator's fine steps); the
  /// default samples every primary, which is correct and slower.
  virtual void sample_primaries(PrimaryStore& p, std::span<const Index> /*primaries*/,
                                Real time_s) {
    sample(p, time_s);
  }
  /// Streamwise fluid velocity u(y) and its cross-stream gradient du/dy where the flow is a
  /// one-dimensional profile (used for initial velocities and scene measures); the solved
  /// flow answers from its current field averaged along x.
  [[nodiscard]] virtual Real velocity_at(Real x_m, Real y_m) const = 0;
  [[nodiscard]] virtual Real shear_rate_at(Real x_m, Real y_m) const = 0;
  /// Called once per DEM step after the forces of the step (drag included) are known, with the
  /// step's length: a solved flow accumulates the particles' reaction here (two-way coupling).
  virtual void after_forces(const PrimaryStore& /*p*/, Real /*dt_s*/) {}
  // The same exchange split into its parts, for the multi-rate integrator (docs/multirate.md):
  /// the drag impulse of one step of dt_s of the listed primaries (no clock advance);
  virtual void accumulate_step_impulse(const PrimaryStore& /*p*/,
                                       std::span<const Index> /*primaries*/, Real /*dt_s*/) {}
  /// the exact drag impulse of a free flight (jx, jy indexed by primary, N s) of the listed
  /// primaries, whose drag at the end of the flight is in p.drag_x_N, p.drag_y_N;
  virtual void accumulate_flight_impulse(const PrimaryStore& /*p*/,
                                         std::span<const Index> /*primaries*/,
                                         const Real* /*jx_N_s*/, const Real* /*jy_N_s*/) {}
  /// the length of exchange time those impulses cover (once per macro step).
  virtual void advance_exchange_time(Real /*dt_s*/) {}
  /// True if sample_range may be called from several threads at once on disjoint ranges: the
  /// uniform step then samples, applies the drag and sums the forces in one parallel region
  /// (dem/parallel.hpp). sample_range(p, b, e, t) is sample(p, t) for primaries [b, e).
  [[nodiscard]] virtual bool samples_ranges() const { return false; }
  virtual void sample_range(PrimaryStore& /*p*/, Index /*begin*/, Index /*end*/, Real /*time_s*/) {}
  /// True if after_forces(p, dt) may be taken as exchange_range(p, b, e, dt) on disjoint
  /// ranges from several threads at once, then finish_exchange(dt) on one thread.
  [[nodiscard]] virtual bool exchanges_ranges() const { return false; }
  virtual void exchange_range(const PrimaryStore& /*p*/, Index /*begin*/, Index /*end*/,
                              Real /*dt_s*/) {}
  virtual void finish_exchange(Real /*dt_s*/) {}

  /// Asks the sampler to fill p.fluid_rotation_rad_per_s too: the fluid's local rotation
  /// rate, half its vorticity (dv/dx - du/dy)/2, rad/s, at each primary's centre. Only a
  /// hydrodynamic torque needs it; without one the sampler never computes it.
  void want_rotation(bool on) { rotation_wanted_ = on; }
  [[nodiscard]] bool rotation_wanted() const { return rotation_wanted_; }

 protected:
  bool rotation_wanted_ = false;
};

/// Fluid-particle interaction force per primary (Table 1 drag).
class DragLaw : public CheckpointedModule {
 public:
  [[nodiscard]] virtual std::string name() const = 0;
  /// Fills p.drag_x_N, p.drag_y_N from the sampled fluid and the primaries' velocities.
  virtual void apply(PrimaryStore& p, const BodyStore& b) = 0;
  /// The same for the listed primaries only; the default fills every primary.
  virtual void apply_primaries(PrimaryStore& p, const BodyStore& b,
                               std::span<const Index> /*primaries*/) {
    apply(p, b);
  }
  /// True if the law is F = c(|slip|, eps) slip with a scalar c: then coefficients() gives c
  /// and a free flight can be integrated exactly with c frozen (the multi-rate integrator).
  [[nodiscard]] virtual bool has_scalar_coefficient() const { return false; }
  /// c of F = c slip, N s/m, for each listed primary i with slip speed slip_m_per_s[i] and the
  /// sampled porosity (arrays indexed by primary).
  virtual void coefficients(const PrimaryStore& /*p*/, std::span<const Index> /*primaries*/,
                            const Real* /*slip_m_per_s*/, Real* /*c_N_s_per_m*/) {}
  /// True if apply_range may be called from several threads at once on disjoint ranges, after
  /// one prepare_ranges(p) on the calling thread (sizes what apply_range writes):
  /// apply_range(p, b, begin, end) is apply(p, b) for primaries [begin, end).
  [[nodiscard]] virtual bool applies_ranges() const { return false; }
  virtual void prepare_ranges(const PrimaryStore& /*p*/) {}
  virtual void apply_range(PrimaryStore& /*p*/, const BodyStore& /*b*/, Index /*begin*/,
                           Index /*end*/) {}
};

/// Hydrodynamic torque on each primary about its own centre (absent from the paper, off by
/// default; docs/model.md "Hydrodynamic torque"): T_i = k_i (Omega_f,i - omega_i), Omega_f the
/// fluid's rotation rate at the centre (half the vorticity) and omega_i the primary's angular
/// velocity, which is its body's. The DEM adds T_i to the primary's and its body's torque.
class HydrodynamicTorque {
 public:
  virtual ~HydrodynamicTorque() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  /// The rotational resistance k of a primary of this radius, N m s.
  [[nodiscard]] virtual Real resistance_N_m_s(Real radius_m) const = 0;
};

/// Attachment of colliding particles (section 2.1b); sees the contacts that began this step.
class CoalescenceModel : public CheckpointedModule {
 public:
  [[nodiscard]] virtual std::string name() const = 0;
  /// candidate indices into the contact list of contacts that began this step.
  virtual void on_new_contacts(DemSystem& dem, std::span<const Index> new_contacts) = 0;
};

/// Breakage of flocs by internal bond forces (section 2.1c), after the velocity update.
class FragmentationModel : public CheckpointedModule {
 public:
  [[nodiscard]] virtual std::string name() const = 0;
  virtual void check(DemSystem& dem, Real dt_s) = 0;
  /// The same check for the listed bodies only (the multi-rate integrator checks a floc as
  /// often as its loads can change: every fine step in contact, every macro step otherwise).
  /// The default checks every body.
  virtual void check_bodies(DemSystem& dem, Real dt_s, std::span<const Index> /*bodies*/) {
    check(dem, dt_s);
  }
};

}  // namespace afloc::dem

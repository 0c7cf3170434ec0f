#pragma once
// Coalescence by the energy barrier (section 2.1b, Eq 10-13; Henry et al. 2013).
//   Eq 10  E_kin = 1/2 (m_i + m_j) |v_i - v_j|^2      (body masses and centre-of-gravity
//          velocities, as written; physics notes item 4), or the reduced-mass option
//          E_kin = 1/2 m_i m_j / (m_i + m_j) |v_i - v_j|^2.
//   Eq 13  U_bar / (k_B T) = C1 / (delta_asph - delta_sol)^2 + C2, with C2 = -4.562 for
//          Table 3 (physics notes item 1: U_bar = 1.654e-20 J), or U_bar given directly.
//   Eq 12  beta_model = exp(-U_bar / (k_B T)).
// On a contact begun this step between primaries of different bodies (every one, or with
// test_at = first_contact_of_encounter only the first of an encounter: docs/model.md "Contacts
// and encounters"): E_kin > U_bar merges the two bodies into one rigid floc (momentum
// conserved) and records the bond(s); otherwise the contact law acts and they bounce.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/registry.hpp"
#include "dem/modules.hpp"
#include "flocs/floc_state.hpp"

namespace afloc::flocs {

/// The struct's initialisers are the case schema's defaults (app/case_definition.cpp; a test
/// in tests/app checks that they agree): for tests and benchmarks that build modules directly.
struct CoalescenceParameters {
  /// The attachment criterion, a coalescence_registry() name ("energy_barrier", "none").
  std::string criterion = "energy_barrier";
  /// U_bar given directly, J; when empty it is computed by Eq 13 from the five below.
  std::optional<Real> energy_barrier_J;
  Real asphaltene_solubility_Pa05 = 18620;  ///< delta_asph, Pa^0.5 (Table 3)
  Real solution_solubility_Pa05 = 9490;     ///< delta_sol, Pa^0.5 (Table 3)
  Real temperature_K = 408;                 ///< T (Table 3)
  Real c1_Pa = 6.25e8;                      ///< C1 of Eq 13, Pa (Table 3)
  Real c2 = -4.562;                         ///< C2 of Eq 13 (sign: physics notes item 1)
  /// A kinetic_energy_registry() name: "paper" (Eq 10 as written) or "reduced_mass".
  std::string kinetic_energy = "paper";
  /// A bond_rule_registry() name: "touching_pair" or "within_distance" (docs/flocs.md "Bonded pairs").
  std::string bond_rule = "touching_pair";
  /// Centre distance, in units of R_i + R_j, within which "within_distance" bonds a pair (>= 1;
  /// unused by "touching_pair").
  Real bond_distance_factor = 1.05;
  /// A coalescence_test_at_registry() name: which new contacts Eq 10-13 judges,
  /// "every_contact" or "first_contact_of_encounter" (docs/model.md "Contacts and encounters").
  std::string test_at = "every_contact";
  /// After a bond breaks and its floc splits, its two fragments do not coalesce with each other
  /// for this long, s (their contacts act as for any bounce, and are not counted as collision
  /// attempts). 0: they may rejoin at once, as Eq 10-13 alone have it (docs/flocs.md).
  Real rejoin_delay_s = 0;
};

/// A bad coalescence parameter: keys() names the &coalescence case keys at fault, the one to
/// report first (the app reports the error at the first of them written in the case).
class CoalescenceParameterError : public InputError {
 public:
  CoalescenceParameterError(std::vector<std::string> keys, const std::string& message)
      : InputError(message), keys_(std::move(keys)) {}
  [[nodiscard]] const std::vector<std::string>& keys() const { return keys_; }

 private:
  std::vector<std::string> keys_;
};

/// U_bar of Eq 13, J (or the given value). Throws CoalescenceParameterError for
/// delta_asph = delta_sol, T <= 0 or a negative barrier.
Real energy_barrier_J(const CoalescenceParameters& q);
/// Collision efficiency the barrier implies, Eq 12: exp(-U_bar / (k_B T)).
Real model_collision_efficiency(const CoalescenceParameters& q);

enum class KineticEnergyForm { paper, reduced_mass };
/// &coalescence kinetic_energy: "paper", "reduced_mass".
const Registry<KineticEnergyForm>& kinetic_energy_registry();

/// Where U_bar comes from.
enum class EnergyBarrierSource {
  solubility,  ///< Eq 13 from the solubility parameters
  value,       ///< given directly (energy_barrier_J)
};
/// &coalescence energy_barrier_from: "solubility", "value".
const Registry<EnergyBarrierSource>& energy_barrier_source_registry();

/// &coalescence bond_rule: "touching_pair", "within_distance".
const Registry<BondRule>& bond_rule_registry();

/// Which new contacts the energy barrier judges.
enum class CoalescenceTestAt {
  every_contact,               ///< every contact begun between different bodies (the default)
  first_contact_of_encounter,  ///< only the first contact of an encounter; re-touches bounce
};
/// &coalescence test_at: "every_contact", "first_contact_of_encounter".
const Registry<CoalescenceTestAt>& coalescence_test_at_registry();

/// A coalescence criterion: the module built from the parameters around the shared floc state,
/// null for "none". Throws InputError for a bad parameter.
using CoalescenceFactory = std::unique_ptr<dem::CoalescenceModel> (*)(const CoalescenceParameters&,
                                                                      std::shared_ptr<FlocState>);
/// &coalescence criterion: "energy_barrier" (CoalescenceEnergyBarrier), "none".
const Registry<CoalescenceFactory>& coalescence_registry();

/// Eq 10 (or its reduced-mass form) for two bodies of masses m_i, m_j and relative speed
/// squared |v_i - v_j|^2, J.
inline Real collision_kinetic_energy_J(KineticEnergyForm form, Real m_i, Real m_j,
                                       Real relative_speed2) {
  const Real mass = form == KineticEnergyForm::paper ? m_i + m_j : m_i * m_j / (m_i + m_j);
  return Real(0.5) * mass * relative_speed2;
}

class CoalescenceEnergyBarrier final : public dem::CoalescenceModel {
 public:
  /// The shared floc state (bonds, statistics) travels with this module's checkpoint.
  [[nodiscard]] std::string checkpoint_state() const override { return state_->checkpoint_state(); }
  void restore_state(const std::string& bytes) override { state_->restore_state(bytes); }
  void renumber(const dem::Renumbering& r) override { state_->renumber(r); }
  /// Throws CoalescenceParameterError for an unknown option or a bad parameter.
  CoalescenceEnergyBarrier(const CoalescenceParameters& q, std::shared_ptr<FlocState> state);
  [[nodiscard]] std::string name() const override { return "energy_barrier"; }
  void on_new_contacts(dem::DemSystem& dem, std::span<const Index> new_contacts) override;

  [[nodiscard]] Real energy_barrier_J() const { return barrier_J_; }
  [[nodiscard]] KineticEnergyForm kinetic_energy_form() const { return form_; }
  [[nodiscard]] BondRule bond_rule() const { return rule_; }
  [[nodiscard]] CoalescenceTestAt test_at() const { return test_at_; }

 private:
  Real barrier_J_;
  KineticEnergyForm form_;
  BondRule rule_;
  CoalescenceTestAt test_at_ = CoalescenceTestAt::every_contact;
  Real distance_factor_;
  Real rejoin_delay_s_ = 0;
  std::shared_ptr<FlocState> state_;
};

}  // namespace afloc::flocs

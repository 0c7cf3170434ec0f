#include "flocs/coalescence_energy_barrier.hpp"

#include <cmath>
#include <sstream>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace afloc::flocs {
namespace {

// A registry lookup whose failure names the key.
template <class Value>
Value lookup(const Registry<Value>& r, const char* key, const std::string& name) {
  if (const Value* v = r.find(name)) return *v;
  try {
    (void)r.at(name);
  } catch (const InputError& e) {
    throw CoalescenceParameterError({key}, std::string("coalescence: ") + key + ": " + e.what());
  }
  return {};
}

std::unique_ptr<dem::CoalescenceModel> make_energy_barrier(const CoalescenceParameters& q,
                                                           std::shared_ptr<FlocState> state) {
  return std::make_unique<CoalescenceEnergyBarrier>(q, std::move(state));
}

std::unique_ptr<dem::CoalescenceModel> make_none(const CoalescenceParameters& /*q*/,
                                                 std::shared_ptr<FlocState> /*state*/) {
  return nullptr;
}

}  // namespace

const Registry<KineticEnergyForm>& kinetic_energy_registry() {
  static const Registry<KineticEnergyForm> r(
      "kinetic energy form", {{"paper", KineticEnergyForm::paper}, {"reduced_mass", KineticEnergyForm::reduced_mass}});
  return r;
}

const Registry<EnergyBarrierSource>& energy_barrier_source_registry() {
  static const Registry<EnergyBarrierSource> r(
      "energy barrier source", {{"solubility", EnergyBarrierSource::solubility}, {"value", EnergyBarrierSource::value}});
  return r;
}

const Registry<BondRule>& bond_rule_registry() {
  static const Registry<BondRule> r(
      "bond rule", {{"touching_pair", BondRule::touching_pair}, {"within_distance", BondRule::within_distance}});
  return r;
}

const Registry<CoalescenceTestAt>& coalescence_test_at_registry() {
  static const Registry<CoalescenceTestAt> r(
      "coalescence test", {{"every_contact", CoalescenceTestAt::every_contact},
                           {"first_contact_of_encounter", CoalescenceTestAt::first_contact_of_encounter}});
  return r;
}

const Registry<CoalescenceFactory>& coalescence_registry() {
  static const Registry<CoalescenceFactory> r("coalescence criterion",
                                              {{"energy_barrier", &make_energy_barrier}, {"none", &make_none}});
  return r;
}

Real energy_barrier_J(const CoalescenceParameters& q) {
  if (q.energy_barrier_J) {
    if (!(*q.energy_barrier_J >= 0)) {
      throw CoalescenceParameterError({"energy_barrier_J"}, "coalescence: the energy barrier must be >= 0 J");
    }
    return *q.energy_barrier_J;
  }
  if (!(q.temperature_K > 0)) {
    throw CoalescenceParameterError({"temperature_K"}, "coalescence: the temperature must be > 0 K");
  }
  const Real d = q.asphaltene_solubility_Pa05 - q.solution_solubility_Pa05;
  if (d == 0) {
    throw CoalescenceParameterError(
        {"delta_solution_Pa05", "delta_asphaltene_Pa05"},
        "coalescence: Eq 13 needs delta_asphaltene_Pa05 != delta_solution_Pa05 (both are " +
            std::to_string(q.solution_solubility_Pa05) + " Pa^0.5; the barrier is infinite otherwise)");
  }
  const Real reduced = q.c1_Pa / (d * d) + q.c2;  // Eq 13: U_bar / (k_B T)
  if (reduced < 0) {
    std::ostringstream msg;
    msg << "coalescence: Eq 13 gives U_bar / (k_B T) = " << reduced
        << " < 0 (C1 = " << q.c1_Pa << " Pa, C2 = " << q.c2 << ", delta_asph - delta_sol = " << d
        << " Pa^0.5): a negative barrier is not a barrier; check the sign of C2";
    throw CoalescenceParameterError({"c2", "c1_Pa", "delta_solution_Pa05", "delta_asphaltene_Pa05"}, msg.str());
  }
  return reduced * kBoltzmann_J_per_K * q.temperature_K;
}

Real model_collision_efficiency(const CoalescenceParameters& q) {
  return std::exp(-energy_barrier_J(q) / (kBoltzmann_J_per_K * q.temperature_K));
}

CoalescenceEnergyBarrier::CoalescenceEnergyBarrier(const CoalescenceParameters& q,
                                                   std::shared_ptr<FlocState> state)
    : barrier_J_(flocs::energy_barrier_J(q)), state_(std::move(state)) {
  form_ = lookup(kinetic_energy_registry(), "kinetic_energy", q.kinetic_energy);
  rule_ = lookup(bond_rule_registry(), "bond_rule", q.bond_rule);
  test_at_ = lookup(coalescence_test_at_registry(), "test_at", q.test_at);
  if (!(q.bond_distance_factor >= 1)) {
    throw CoalescenceParameterError({"bond_distance_factor"},
                                    "coalescence: bond_distance_factor must be >= 1 (it multiplies R_i + R_j)");
  }
  distance_factor_ = q.bond_distance_factor;
  if (!state_) throw InputError("coalescence: no floc state");
  if (!(q.rejoin_delay_s >= 0) || !std::isfinite(q.rejoin_delay_s)) {
    throw CoalescenceParameterError({"rejoin_delay_s"}, "coalescence: rejoin_delay_s must be >= 0 s");
  }
  rejoin_delay_s_ = q.rejoin_delay_s;
  state_->set_rejoin_delay(rejoin_delay_s_);
}

void CoalescenceEnergyBarrier::on_new_contacts(dem::DemSystem& dem,
                                               std::span<const Index> new_contacts) {
  const auto& cands = dem.contacts().candidates();
  const bool first_only = test_at_ == CoalescenceTestAt::first_contact_of_encounter;
  for (const Index c : new_contacts) {
    const dem::ContactCandidate& cc = cands[static_cast<std::size_t>(c)];
    // a re-touch of a pair that has not separated since its encounter's first contact: not a
    // new collision for Eq 10-13 (the contact law acts, as for any bounce)
    if (first_only && cc.encounter_contacts > 1) continue;
    const Index i = cc.i, j = cc.j;
    // Bodies are read now: an earlier merge of this call may have joined or renumbered them.
    const dem::BodyStore& B = dem.bodies();
    const Index bi = dem.primaries().body[i], bj = dem.primaries().body[j];
    if (bi == bj) continue;  // joined by a merge earlier in this step: not a collision any more
    // the two fragments of a recent split touching again (rejoin_delay_s): a bounce, not a
    // collision of two flocs for Eq 10-13
    if (rejoin_delay_s_ > 0 && state_->rejoins_recent_split(dem, bi, bj)) continue;
    ++state_->statistics().collision_attempts;
    // Eq 10 with the centre-of-gravity velocities at the end of the step (the predicted ones
    // that the contact force of this step also sees).
    const Real dvx = B.vx_pred_m_per_s[bi] - B.vx_pred_m_per_s[bj];
    const Real dvy = B.vy_pred_m_per_s[bi] - B.vy_pred_m_per_s[bj];
    const Real e = collision_kinetic_energy_J(form_, B.mass_kg[bi], B.mass_kg[bj],
                                              dvx * dvx + dvy * dvy);
    const Index size_i = B.count[bi], size_j = B.count[bj];  // before the merge renumbers
    const bool merged = e > barrier_J_ && state_->bond_and_merge(dem, i, j, rule_, distance_factor_);
    if (auto* o = state_->event_observer()) o->on_collision(dem.time_s(), size_i, size_j, merged);
  }
}

}  // namespace afloc::flocs

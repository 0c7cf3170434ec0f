#include "flocs/fragmentation_bond_strength.hpp"

#include "core/error.hpp"

namespace afloc::flocs {
namespace {

std::unique_ptr<dem::FragmentationModel> make_bond_strength(const FragmentationParameters& q,
                                                            std::shared_ptr<FlocState> state) {
  return std::make_unique<FragmentationBondStrength>(q, std::move(state));
}

std::unique_ptr<dem::FragmentationModel> make_none(const FragmentationParameters& /*q*/,
                                                   std::shared_ptr<FlocState> /*state*/) {
  return nullptr;
}

}  // namespace

const Registry<NormalMode>& normal_mode_registry() {
  static const Registry<NormalMode> r("normal mode",
                                      {{"tension", NormalMode::tension}, {"magnitude", NormalMode::magnitude}});
  return r;
}

const Registry<FragmentationFactory>& fragmentation_registry() {
  static const Registry<FragmentationFactory> r("fragmentation criterion",
                                                {{"bond_strength", &make_bond_strength}, {"none", &make_none}});
  return r;
}

FragmentationBondStrength::FragmentationBondStrength(const FragmentationParameters& q,
                                                     std::shared_ptr<FlocState> state)
    : strength_N_(q.bond_strength_N), state_(std::move(state)) {
  if (!(strength_N_ > 0)) throw InputError("fragmentation: the bond strength must be > 0 N");
  try {
    tension_only_ = normal_mode_registry().at(q.normal_mode) == NormalMode::tension;
  } catch (const InputError& e) {
    throw InputError(std::string("fragmentation: normal_mode: ") + e.what());
  }
  if (!state_) throw InputError("fragmentation: no floc state");
}

void FragmentationBondStrength::check(dem::DemSystem& dem, Real /*dt_s*/) {
  const Index nb = dem.bodies().size();
  judge_and_break(dem, nb, [](Index k) { return k; });
}

void FragmentationBondStrength::check_bodies(dem::DemSystem& dem, Real /*dt_s*/,
                                             std::span<const Index> bodies) {
  judge_and_break(dem, static_cast<Index>(bodies.size()),
                  [bodies](Index k) { return bodies[static_cast<std::size_t>(k)]; });
}

template <class BodyAt>
void FragmentationBondStrength::judge_and_break(dem::DemSystem& dem, Index n, BodyAt body_at) {
  state_->sync(dem);
  const dem::BodyStore& B = dem.bodies();
  breaks_.clear();
  last_max_ratio_ = 0;
  // Judge every floc on this step's state first, then break: a split appends bodies, and the
  // parts are judged from the next step on (one bond per floc per step).
  for (Index k = 0; k < n; ++k) {
    const Index b = body_at(k);
    if (B.count[b] < 2) continue;
    const WorstBond worst =
        state_->solver().worst_bond(dem, state_->bonds(), b, strength_N_, tension_only_);
    const Index wi = worst.i, wj = worst.j;
    last_max_ratio_ = std::max(last_max_ratio_, worst.ratio);
    if (worst.ratio > 1) breaks_.push_back({wi, wj, worst.shearing});
  }
  for (const Break& k : breaks_) {
    const Index b = dem.primaries().body[k.i], size = dem.bodies().count[b];
    const Index part = state_->break_bond(dem, k.i, k.j);
    if (auto* o = state_->event_observer())  // a loop bond leaves the floc whole: (size, 0)
      o->on_break(dem.time_s(), size, part == kNone ? size : dem.bodies().count[b],
                  part == kNone ? 0 : dem.bodies().count[part], k.shearing);
    auto& s = state_->statistics();
    ++(k.shearing ? s.breakages_shearing : s.breakages_straining);
  }
}

}  // namespace afloc::flocs

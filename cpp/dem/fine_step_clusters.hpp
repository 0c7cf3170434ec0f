#pragma once
// Heavy clusters on longer fine steps (MultirateParameters::fine_step_multiple_max;
// docs/multirate.md "Heavy clusters on longer fine steps").
//
// dt_p is chosen for the lightest contact of the scene: two single primaries, effective mass
// mu_ref = m_p / 2, t_c / dt_p steps per contact. A floc of hundreds of primaries resting on the
// wall is a far heavier oscillator: the rigid-body mode of a contact at the end of a lever arm
// rho has the mass 1 / (1/M + rho^2 / I), hundreds of m_p. Past about 10 ms of the paper's scene
// such flocs are most of the fine steps, and each of their steps costs all their primaries.
//
// The bodies of a fine-step set are split into clusters that cannot touch each other within
// the span (no listed pair closer than twice their speeds times the span plus the margin), and
// each cluster takes steps of n dt_p with the largest n that keeps, for every contact it may
// have in the span, at least as many steps per oscillation period and as small a damping
// decrement per step as the reference pair has at dt_p:
//   omega^2 <= k sum_c (1/mu_a + 1/mu_b)            (trace bound over the cluster's contacts c)
//   damping rate <= sum_c eta_c (1/mu_a + 1/mu_b),   eta_c = 2 zeta sqrt(k M_c)  (the dashpot of
//                                                    contact_law.hpp, on the translational mass)
// with mu_k = 1 / (1/M_k + rho_k^2 / I_k) for each body (rho_k: its farthest primary's centre
// distance plus radius; a wall is infinitely heavy). A single primary gets mu = 2 m / 7 and
// so n = 1: clusters with single primaries in their contacts step at dt_p as before.
#include <cstdint>
#include <utility>
#include <vector>

#include "dem/contact_list.hpp"
#include "dem/domain.hpp"
#include "dem/particle_store.hpp"
#include "dem/step_selection.hpp"

namespace afloc::dem {

struct FineClusters {
  std::vector<std::vector<Index>> bodies;  ///< per cluster, in the set's order of bodies
  std::vector<int> multiple;               ///< per cluster: its steps are multiple x dt_p
  /// Per body of the set (find_fine_clusters' working arrays, kept between calls).
  struct Scratch {
    std::vector<Real> inv_mu, mass, speed, omega2, rate;
    std::vector<Index> parent, cluster_of_root;
    std::vector<std::pair<Index, Index>> contacts;  // local bodies; second kNone: a boundary
  } scratch;
};

/// Splits the bodies of `set` (a selection with contacts) into clusters over a span of span_s
/// and gives each its step multiple, at most max_multiple. mu_ref_kg: the effective mass for
/// which dt_p resolves a contact (the lightest primary pair). `scratch` is per body.
void find_fine_clusters(const StepSelection& set, const PrimaryStore& p, const BodyStore& b,
                        const ContactList& contacts, const Domain& d, Real span_s, Real margin_m,
                        Real mu_ref_kg, int max_multiple, std::vector<Index>& scratch,
                        FineClusters& out);

}  // namespace afloc::dem

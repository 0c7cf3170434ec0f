// Heavy clusters on longer fine steps of the multi-rate integrator
// (MultirateParameters::fine_step_multiple_max, dem/fine_step_clusters.hpp, docs/multirate.md
// "Heavy clusters on longer fine steps"):
// * a block of 400 primaries landing on a corner on the wall takes fine steps of several dt_p,
//   and its outcome is no further from a converged reference (the uniform step at dt_p / 4)
//   than a single primary's wall impact is at dt_p: the longer steps keep its contact as well
//   resolved as the lightest contact of the scene;
// * the same block breaking at the impact stays resolved (its fragments are lighter);
// * single primaries are not affected: a scene without flocs gives the same bits.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "encounter_scene.hpp"
#include "floc_test_scene.hpp"
#include "singles_scene.hpp"

namespace afloc::flocs {
namespace {

using testing::kDensity;
using testing::kRadius;
using encounters::add_shear_and_drag;
using encounters::kShear;

dem::DemParameters scene_parameters(dem::Integrator integrator, int multiple_max, Real dt_s) {
  dem::DemParameters q = testing::frictional_parameters();
  q.domain.length_m = 80e-6;
  q.domain.width_m = 60e-6;
  q.integrator = integrator;
  q.time_step_s = dt_s;
  q.multirate.fine_step_multiple_max = multiple_max;
  return q;
}

struct Outcome {
  std::array<Real, 3> state;  // vx, vy, omega R_p of body 0, m/s
  std::uint64_t wall_contacts = 0;
  double mean_fine_step_s = 0;
};

// Adds a square block of n x n touching primaries turned by -30 degrees (a corner turning into
// the wall), its lowest corner 2 nm above the wall at x, as one rigid body, falling at
// 0.02 m/s, moving with the shear at its centre and turning at half the vorticity; returns
// its body (the last).
Index add_block_on_its_corner(dem::DemSystem& dem, int n, Real x) {
  const Real phi = -kPi / 6, c = std::cos(phi), s = std::sin(phi);
  std::vector<Vec2> at;
  Real lowest = INFINITY;
  for (int a = 0; a < n; ++a) {
    for (int k = 0; k < n; ++k) {
      const Real u = (a - 0.5 * (n - 1)) * 2 * kRadius, v = (k - 0.5 * (n - 1)) * 2 * kRadius;
      at.emplace_back(c * u - s * v, s * u + c * v);
      lowest = std::min(lowest, at.back().y());
    }
  }
  for (Vec2& p : at) p += Vec2(x, kRadius + 2e-9 - lowest);
  const Index first = dem.bodies().size();
  testing::add_at(dem, at);
  for (int k = 1; k < n * n; ++k) merge_bodies(dem, first, first + 1);
  auto& B = dem.bodies();
  B.vx_m_per_s[first] = kShear * B.y_m[first];
  B.vy_m_per_s[first] = -0.02;
  B.omega_rad_per_s[first] = -0.5 * kShear;
  return first;
}

// A block of 20 x 20 on its corner; its state 0.3 us later (the corner's impact takes about
// 4e-8 s).
Outcome block_on_its_corner(dem::Integrator integrator, int multiple_max, Real dt_s) {
  dem::DemSystem dem(scene_parameters(integrator, multiple_max, dt_s));
  (void)add_block_on_its_corner(dem, 20, 30e-6);
  add_shear_and_drag(dem);
  auto& B = dem.bodies();
  dem.initialise();
  dem.advance_to(3e-7);
  const auto& k = dem.counters();
  return {{B.vx_m_per_s[0], B.vy_m_per_s[0], B.omega_rad_per_s[0] * kRadius}, k.wall_collisions,
          k.fine_body_steps > 0 ? k.fine_body_seconds / static_cast<double>(k.fine_body_steps) : 0.0};
}

// A single primary falling on the wall at 0.02 m/s in the same shear: its state 0.3 us later.
Outcome primary_on_the_wall(Real dt_s) {
  dem::DemSystem dem(scene_parameters(dem::Integrator::uniform, 1, dt_s));
  const Real y = kRadius + 2e-9;
  dem.add_primary(30e-6, y, kRadius, kDensity, kShear * y, -0.02);
  add_shear_and_drag(dem);
  dem.initialise();
  dem.advance_to(3e-7);
  const auto& B = dem.bodies();
  return {{B.vx_m_per_s[0], B.vy_m_per_s[0], B.omega_rad_per_s[0] * kRadius}, dem.counters().wall_collisions, 0};
}

Real largest_difference(const Outcome& a, const Outcome& b) {
  Real e = 0;
  for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(a.state[k] - b.state[k]));
  return e / 0.02;  // relative to the impact speed
}

TEST(HeavyFineSteps, ABlockOnItsCornerIsAsWellResolvedAsAPrimaryAtDtp) {
  const Real dt = 1e-10;
  const Outcome reference = block_on_its_corner(dem::Integrator::uniform, 1, dt / 4);
  const Outcome uniform = block_on_its_corner(dem::Integrator::uniform, 1, dt);
  const Outcome every = block_on_its_corner(dem::Integrator::multirate, 1, dt);
  const Outcome heavy = block_on_its_corner(dem::Integrator::multirate, 20, dt);
  const Real primary_error = largest_difference(primary_on_the_wall(dt), primary_on_the_wall(dt / 4));
  const Real e_uniform = largest_difference(uniform, reference), e_every = largest_difference(every, reference),
             e_heavy = largest_difference(heavy, reference);
  std::printf("block on its corner, error of the impact speed against dt_p / 4: uniform %.3g, multi-rate %.3g, "
              "heavy steps %.3g (mean fine step %.3g s); a primary at dt_p %.3g\n",
              e_uniform, e_every, e_heavy, heavy.mean_fine_step_s, primary_error);
  ASSERT_GE(reference.wall_contacts, 1u);
  EXPECT_EQ(heavy.wall_contacts, reference.wall_contacts);
  EXPECT_GT(heavy.mean_fine_step_s, 2 * dt);  // the block did take longer steps
  EXPECT_NEAR(every.mean_fine_step_s, dt, 1e-3 * dt);
  ASSERT_GT(primary_error, 0);
  EXPECT_LT(e_heavy, primary_error);
}

// The same block with bonds of 4e-7 N, which break from the first microseconds on: its fragments are
// lighter than the block and in contact with it, and the run must stay as well resolved as the
// uniform step's: the health check, every 10 steps here, stops a run whose overlap passes 5 %
// of R_i + R_j (the uniform step's stays below 1e-3 here). This is a stress test: it does not
// reproduce the split that overlapped by 48 % in the paper's scene (docs/multirate.md), which
// was checked by running that span again.
TEST(HeavyFineSteps, ABlockBreakingOnTheWallStaysResolved) {
  auto run = [](dem::Integrator integrator, int multiple_max) {
    dem::DemParameters q = scene_parameters(integrator, multiple_max, 1e-10);
    q.max_overlap_fraction = 0.05;
    q.health_check_interval = 10;
    dem::DemSystem dem(q);
    const int n = 20;
    const Real phi = -kPi / 6, c = std::cos(phi), s = std::sin(phi);
    std::vector<Vec2> at;
    Real lowest = INFINITY;
    for (int a = 0; a < n; ++a) {
      for (int k = 0; k < n; ++k) {
        const Real u = (a - 0.5 * (n - 1)) * 2 * kRadius * (1 - 1e-4), v = (k - 0.5 * (n - 1)) * 2 * kRadius * (1 - 1e-4);
        at.emplace_back(c * u - s * v, s * u + c * v);
        lowest = std::min(lowest, at.back().y());
      }
    }
    for (Vec2& x : at) x += Vec2(30e-6, kRadius + 2e-9 - lowest);
    testing::add_at(dem, at);
    FragmentationParameters fq;
    fq.bond_strength_N = 4e-7;
    auto modules = make_floc_modules(nullptr, &fq);
    FlocState& state = *modules.state;
    dem.set_fragmentation(std::move(modules.fragmentation));
    add_shear_and_drag(dem);
    dem.initialise();
    // a spanning tree of the lattice: along each row, and the rows joined at their first primary
    for (int a = 0; a < n; ++a) {
      for (int k = 1; k < n; ++k) state.bond_and_merge(dem, a * n + k - 1, a * n + k);
      if (a > 0) state.bond_and_merge(dem, (a - 1) * n, a * n);
    }
    EXPECT_EQ(dem.bodies().size(), 1);
    auto& B = dem.bodies();
    B.vx_m_per_s[0] = B.vx_pred_m_per_s[0] = kShear * B.y_m[0];
    B.vy_m_per_s[0] = B.vy_pred_m_per_s[0] = -0.02;
    B.omega_rad_per_s[0] = B.omega_pred_rad_per_s[0] = -0.5 * kShear;
    dem.compute_forces(1e-10);
    dem.advance_to(3e-7);
    const auto& k = dem.counters();
    const double mean_step = k.fine_body_steps > 0 ? k.fine_body_seconds / static_cast<double>(k.fine_body_steps) : 0;
    return std::pair{state.statistics().breakages, mean_step};
  };
  const std::uint64_t uniform_breaks = run(dem::Integrator::uniform, 1).first;
  std::pair<std::uint64_t, double> heavy{0, 0};
  EXPECT_NO_THROW(heavy = run(dem::Integrator::multirate, 20));  // overlaps below 5 %
  std::printf("breaking block: breakages %llu uniform, %llu heavy steps (mean fine step %.3g s)\n",
              static_cast<unsigned long long>(uniform_breaks), static_cast<unsigned long long>(heavy.first),
              heavy.second);
  ASSERT_GE(uniform_breaks, 1u);
  EXPECT_GE(heavy.first, 1u);
  EXPECT_GT(heavy.second, 1.001e-10);  // some fine steps were longer than dt_p
}

// Two blocks on the wall, one heavy enough for its own fine steps over a whole macro step
// (40 x 40: a multiple above 10) and one that first takes sub-steps (20 x 20: about 7): the
// first is done while the second's sub-steps go a level deeper and take their own heavy
// steps there. Each must be stepped once over each span: both states after 0.3 us as with
// dt_p for all (within a primary's own error at dt_p; a block stepped twice would be far off).
TEST(HeavyFineSteps, TwoBlocksAtTwoLevelsAreEachSteppedOnce) {
  auto run = [](int multiple_max) {
    dem::DemParameters q = scene_parameters(dem::Integrator::multirate, multiple_max, 1e-10);
    q.domain.length_m = 160e-6;
    q.domain.width_m = 80e-6;
    dem::DemSystem dem(q);
    const Index a = add_block_on_its_corner(dem, 40, 40e-6);
    const Index b = add_block_on_its_corner(dem, 20, 120e-6);
    add_shear_and_drag(dem);
    dem.initialise();
    dem.advance_to(3e-7);
    const auto& B = dem.bodies();
    std::vector<Real> out;
    for (const Index k : {a, b}) {
      out.insert(out.end(), {B.vx_m_per_s[k], B.vy_m_per_s[k], B.omega_rad_per_s[k] * kRadius});
    }
    return std::pair{out, dem.counters().fine_body_seconds / static_cast<double>(dem.counters().fine_body_steps)};
  };
  const auto [every, every_step] = run(1);
  const auto [heavy, heavy_step] = run(20);
  const Real primary_error = largest_difference(primary_on_the_wall(1e-10), primary_on_the_wall(0.25e-10));
  Real e = 0;
  for (std::size_t k = 0; k < every.size(); ++k) e = std::max(e, std::abs(heavy[k] - every[k]) / 0.02);
  std::printf("two blocks: heavy steps against dt_p %.3g of the impact speed (mean fine step %.3g s); a primary at dt_p %.3g\n",
              e, heavy_step, primary_error);
  EXPECT_GT(heavy_step, 3e-10);
  EXPECT_LT(e, primary_error);
}

TEST(HeavyFineSteps, SinglePrimariesGiveTheSameBits) {
  auto run = [](int multiple_max) {
    return testing::singles_after_one_microsecond(scene_parameters(dem::Integrator::multirate, multiple_max, 1e-10),
                                                  16, 5e-6, 50e-6, 11);
  };
  EXPECT_EQ(run(20), run(1));
}

}  // namespace
}  // namespace afloc::flocs

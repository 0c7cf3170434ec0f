// The held fluid sample of flocs on the multi-rate integrator's fine steps
// (MultirateParameters::fine_step_fluid_hold, dem/held_floc_sample.hpp, docs/multirate.md "Held
// fluid sample of flocs on fine steps"):
// * single primaries are not affected: a scene without flocs gives the same bits for any hold;
// * a floc's impact on the wall, in a shear with Gidaspow drag, changes by an amount that
//   grows in proportion to the hold (first order in the held span) and stays far below the
//   uniform step's own error (dt_p against dt_p / 2);
// * the fluid is sampled at a floc's primaries once per hold, not every fine step.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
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

// Counts the primaries sampled on fine steps (sample_primaries) around another sampler.
class CountingFluid final : public dem::FluidSampler {
 public:
  explicit CountingFluid(std::unique_ptr<dem::FluidSampler> inner) : inner_(std::move(inner)) {}
  [[nodiscard]] std::string name() const override { return inner_->name(); }
  void sample(dem::PrimaryStore& p, Real t) override { inner_->sample(p, t); }
  void sample_primaries(dem::PrimaryStore& p, std::span<const Index> list, Real t) override {
    sampled += list.size();
    inner_->sample_primaries(p, list, t);
  }
  [[nodiscard]] Real velocity_at(Real x, Real y) const override { return inner_->velocity_at(x, y); }
  [[nodiscard]] Real shear_rate_at(Real x, Real y) const override { return inner_->shear_rate_at(x, y); }
  std::size_t sampled = 0;

 private:
  std::unique_ptr<dem::FluidSampler> inner_;
};

dem::DemParameters wall_scene(dem::Integrator integrator, int hold, Real dt_s = 1e-10) {
  dem::DemParameters q = testing::frictional_parameters();
  q.integrator = integrator;
  q.time_step_s = dt_s;
  q.multirate.fine_step_fluid_hold = hold;
  return q;
}

struct FlocImpact {
  std::array<Real, 3> state;  // vx, vy, omega R_p of the floc, m/s
  std::uint64_t wall_contacts = 0, fine_body_steps = 0;
  std::size_t sampled = 0;
};

// An L-shaped floc of four primaries 5 nm above the wall, moving with the shear at its centre
// and turning at half the vorticity: the end of its arm turns into the wall (its fall of
// 0.02 m/s relaxes in about 1e-8 s); its state 1 us later.
FlocImpact floc_on_the_wall(dem::Integrator integrator, int hold, Real dt_s = 1e-10) {
  dem::DemSystem dem(wall_scene(integrator, hold, dt_s));
  const Real y = kRadius + 5e-9;
  testing::add_at(dem, {{10e-6, y}, {10e-6 + 2 * kRadius, y}, {10e-6 + 4 * kRadius, y},
                        {10e-6 + 4 * kRadius, y + 2 * kRadius}});
  for (int k = 0; k < 3; ++k) merge_bodies(dem, 0, 1);
  flow::ProfileParameters profile;
  profile.shear_rate_1_per_s = kShear;
  auto counting = std::make_unique<CountingFluid>(flow::make_prescribed_flow("uniform_shear", profile));
  CountingFluid* fluid = counting.get();
  dem.set_fluid(std::move(counting));
  dem.set_drag(drag::make_drag_law("gidaspow", drag::FluidProperties{}));
  auto& B = dem.bodies();
  B.vx_m_per_s[0] = kShear * B.y_m[0];
  B.vy_m_per_s[0] = -0.02;
  B.omega_rad_per_s[0] = -0.5 * kShear;
  dem.initialise();
  dem.advance_to(1e-6);
  return {{B.vx_m_per_s[0], B.vy_m_per_s[0], B.omega_rad_per_s[0] * kRadius},
          dem.counters().wall_collisions, dem.counters().fine_body_steps, fluid->sampled};
}

Real largest_difference(const FlocImpact& a, const FlocImpact& b) {
  Real e = 0;
  for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(a.state[k] - b.state[k]));
  return e / 0.02;  // relative to the impact speed
}

TEST(HeldFlocSample, AFlocOnTheWallChangesInProportionToTheHoldAndFarBelowTheStepError) {
  const FlocImpact every = floc_on_the_wall(dem::Integrator::multirate, 1);
  const FlocImpact held5 = floc_on_the_wall(dem::Integrator::multirate, 5);
  const FlocImpact held10 = floc_on_the_wall(dem::Integrator::multirate, 10);
  ASSERT_GE(every.wall_contacts, 1u);  // the floc hit the wall
  ASSERT_GT(every.fine_body_steps, 100u);
  EXPECT_EQ(held10.wall_contacts, every.wall_contacts);
  EXPECT_EQ(held10.fine_body_steps, every.fine_body_steps);
  // the scale: the uniform step's own error, dt_p against dt_p / 2
  const FlocImpact uniform = floc_on_the_wall(dem::Integrator::uniform, 1, 1e-10);
  const FlocImpact uniform_half = floc_on_the_wall(dem::Integrator::uniform, 1, 0.5e-10);
  const Real e5 = largest_difference(held5, every), e10 = largest_difference(held10, every);
  const Real e_step = largest_difference(uniform, uniform_half);
  std::printf("floc on the wall, of the impact speed: held 5 %.3g, held 10 %.3g; uniform dt_p vs dt_p/2 %.3g\n",
              e5, e10, e_step);
  EXPECT_GT(e10, 0);  // the hold does change something
  EXPECT_LT(e10, 2e-6);
  EXPECT_LT(e10, 0.1 * e_step);  // measured: 1.5 % of it
  // first order in the held span: twice the hold, about twice the change
  EXPECT_GT(e10 / e5, 1.5);
  EXPECT_LT(e10 / e5, 3.0);
  // the fine steps sample the floc's four primaries once per hold instead of every step (the
  // sub-steps' flights sample them too; the hold leaves those alone)
  const double fine_primary_steps = 4.0 * static_cast<double>(every.fine_body_steps);
  EXPECT_NEAR(static_cast<double>(every.sampled - held10.sampled), 0.9 * fine_primary_steps,
              0.05 * fine_primary_steps);
}

TEST(HeldFlocSample, SinglePrimariesGiveTheSameBitsForAnyHold) {
  auto run = [](int hold) {
    return testing::singles_after_one_microsecond(wall_scene(dem::Integrator::multirate, hold), 12, 3e-6, 10e-6, 7);
  };
  const std::vector<Real> every = run(1);
  EXPECT_EQ(run(10), every);
  EXPECT_EQ(run(50), every);
}

}  // namespace
}  // namespace afloc::flocs

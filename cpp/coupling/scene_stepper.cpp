#include "coupling/scene_stepper.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"

namespace afloc::coupling {
namespace {
// Relative slack of a time comparison: times are sums of steps of 1e-10 s to 1e-7 s.
constexpr Real kTimeSlack = 1e-12;
}  // namespace

SceneStepper::SceneStepper(dem::DemSystem& dem, CoupledFlow* flow, Real fluid_time_step_s, Real end_time_s)
    : dem_(dem), flow_(flow), dt_f_(fluid_time_step_s), end_time_s_(end_time_s) {
  if (flow_ != nullptr && !(dt_f_ > 0)) {
    throw InputError("the coupled flow needs a positive fluid time step, got " + std::to_string(dt_f_) + " s");
  }
}

void SceneStepper::start() {
  dem_.initialise();
  if (flow_ != nullptr) flow_->prime(dem_.primaries());
}

Real SceneStepper::stop_time_for(Real target_s) const {
  const Real target = std::min(target_s, end_time_s_);
  if (flow_ == nullptr) return target;
  const Real boundary = dt_f_ * std::ceil(target / dt_f_ * (1 - kTimeSlack));
  return std::min(boundary, end_time_s_);
}

void SceneStepper::advance_to(Real target_s) {
  if (flow_ == nullptr) {
    dem_.advance_to(std::min(target_s, end_time_s_));
    return;
  }
  const Real stop = stop_time_for(target_s);
  while (dem_.time_s() < stop * (1 - kTimeSlack)) {
    const Real t0 = dem_.time_s();
    const Real t1 = std::min(end_time_s_, dt_f_ * (std::floor(t0 / dt_f_ * (1 + kTimeSlack)) + 1));
    dem_.advance_to(t1);
    const auto wall0 = profiling_ ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    const flow::StepReport r = flow_->fluid_step(dem_.primaries(), t1 - t0);
    if (profiling_) fluid_wall_s_ += std::chrono::duration<Real>(std::chrono::steady_clock::now() - wall0).count();
    ++counters_.steps;
    if (!r.converged) ++counters_.not_converged;
    counters_.last_outer_iterations = r.outer_iterations;
  }
}

}  // namespace afloc::coupling

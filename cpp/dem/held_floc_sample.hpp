#pragma once
// The fluid sample of flocs on the multi-rate integrator's fine steps, held over several steps
// (MultirateParameters::fine_step_fluid_hold; docs/multirate.md "Held fluid sample of flocs on
// fine steps").
//
// Why: past a few milliseconds of the paper's scene, flocs of tens of primaries touching the
// wall spend most of the run on fine steps of dt_p, and the fluid sample at every primary and
// step is a large part of that. The fluid is held over the fluid step already; what changes
// from one fine step to the next is only where a primary is, by about 1e-12 m. So a floc's
// sample (fluid velocity, porosity, rotation) is taken at the first fine step of a run of fine
// steps and every `hold` steps after it, and after any merge or split. The drag law itself is
// still evaluated at every step, with the velocity of the step: holding its coefficient too
// would miss its Reynolds-number dependence, which a contact changes within a few steps (a
// floc's impact on the wall changes by 1.4e-4 of its impact speed at a hold of 10, against
// 5e-7 for the sample alone: tests/flocs/test_held_floc_sample.cpp). Single primaries are
// sampled every step: their impact outcome is what the encounter tests compare with the
// uniform step at 1e-6.
#include <cstdint>
#include <span>
#include <vector>

#include "dem/particle_store.hpp"
#include "dem/step_selection.hpp"

namespace afloc::dem {

class HeldFlocSample {
 public:
  /// Starts a run of fine steps: the next step samples every primary.
  void start_run() { age_ = 0; }
  /// The primaries of `s` to sample in the coming step, with a hold of `hold` steps: all of
  /// them at the first step of a run, every `hold` steps and after the bodies changed (a merge
  /// or split); the single primaries only in between.
  std::span<const Index> to_sample(const StepSelection& s, const PrimaryStore& p,
                                   const BodyStore& b, int hold);

 private:
  int age_ = 0;  // steps since every primary was sampled; 0: sample every primary next
  std::uint64_t generation_ = ~std::uint64_t(0);
  const StepSelection* selection_ = nullptr;
  std::vector<Index> singles_;
};

}  // namespace afloc::dem

#include "dem/held_floc_sample.hpp"

namespace afloc::dem {

std::span<const Index> HeldFlocSample::to_sample(const StepSelection& s, const PrimaryStore& p,
                                                 const BodyStore& b, int hold) {
  if (hold <= 1) return s.primaries;
  if (age_ > 0 && age_ < hold && generation_ == b.generation() && selection_ == &s) {
    ++age_;
    return singles_;
  }
  age_ = 1;
  generation_ = b.generation();
  selection_ = &s;
  singles_.clear();
  for (const Index i : s.primaries) {
    if (b.count[p.body[i]] == 1) singles_.push_back(i);
  }
  return s.primaries;
}

}  // namespace afloc::dem

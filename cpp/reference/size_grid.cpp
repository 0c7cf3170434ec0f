#include "reference/size_grid.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace afloc::reference {

SizeGrid::SizeGrid(const SizeGridSpec& spec) : spec_(spec) {
  if (spec.largest_size < 1 || spec.largest_size > 10'000'000)
    throw InputError("size grid: largest_size must be in 1..1e7 primaries, got " + std::to_string(spec.largest_size));
  if (spec.kind == "discrete") {
    for (long x = 1; x <= spec.largest_size; ++x) pivots_.push_back(x);
  } else if (spec.kind == "geometric") {
    if (!(spec.ratio > 1) || !std::isfinite(spec.ratio))
      throw InputError("size grid 'geometric': ratio must be > 1, got " + std::to_string(spec.ratio));
    long x = 1;
    while (x < spec.largest_size) {
      pivots_.push_back(x);
      x = std::max(x + 1, std::lround(spec.ratio * static_cast<Real>(x)));
    }
    pivots_.push_back(spec.largest_size);
    discrete_ = static_cast<long>(pivots_.size()) == spec.largest_size;
  } else {
    throw InputError("size grid: kind '" + spec.kind + "' is not one of 'discrete', 'geometric'");
  }
  lower_.assign(static_cast<std::size_t>(largest() + 1), 0);
  int i = 0;
  for (long v = 1; v <= largest(); ++v) {
    while (i + 1 < size() && pivots_[static_cast<std::size_t>(i + 1)] <= v) ++i;
    lower_[static_cast<std::size_t>(v)] = i;
  }
}

void SizeGrid::locate(long v, int& lower, Real& eta) const {
  lower = lower_[static_cast<std::size_t>(v)];
  const long a = pivots_[static_cast<std::size_t>(lower)];
  if (v == a || lower + 1 >= size()) {
    eta = 1;
    return;
  }
  const long b = pivots_[static_cast<std::size_t>(lower + 1)];
  eta = static_cast<Real>(b - v) / static_cast<Real>(b - a);
}

}  // namespace afloc::reference

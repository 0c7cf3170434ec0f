#include "dem/placement.hpp"

#include <cmath>
#include <memory>
#include <random>
#include <sstream>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace afloc::dem {

struct SeededUniform::Impl {
  std::mt19937_64 engine;
};

SeededUniform::SeededUniform(std::uint64_t seed) : impl_(std::make_shared<Impl>()) {
  impl_->engine.seed(seed);
}

Real SeededUniform::next() {
  ++draws_;
  return static_cast<Real>(impl_->engine() >> 11) * 0x1.0p-53;
}

std::string SeededUniform::state() const {
  std::ostringstream s;
  s << impl_->engine;
  return s.str();
}

void SeededUniform::set_state(const std::string& text) {
  std::istringstream s(text);
  s >> impl_->engine;
}

std::vector<Vec2> place_primaries_at_random(const Domain& d, const PlacementRequest& r) {
  std::vector<Vec2> centres;
  if (r.count <= 0) return centres;
  const Real reach = 2 * r.radius_m + r.min_gap_m;  // centre distance that is allowed
  const Real y_lo = r.radius_m + r.wall_gap_m, y_hi = d.width_m - r.radius_m - r.wall_gap_m;
  if (y_hi <= y_lo) throw InputError("placement: the domain is narrower than one primary");
  const Real area_fraction = static_cast<Real>(r.count) * kPi * r.radius_m * r.radius_m /
                             (d.length_m * (y_hi - y_lo + 2 * r.radius_m));
  // Random sequential addition of discs jams at an area fraction of about 0.547.
  if (area_fraction > 0.5) {
    std::ostringstream msg;
    msg << "placement: " << r.count << " primaries of radius " << r.radius_m
        << " m cover an area fraction of " << area_fraction
        << " of the domain, above what random placement without contact can reach (about 0.5; "
           "random sequential addition jams at 0.547): use fewer primaries or a larger domain";
    throw InputError(msg.str());
  }
  const auto n_cols = static_cast<std::int64_t>(std::max(Real(1), std::floor(d.length_m / reach)));
  const auto n_rows = static_cast<std::int64_t>(std::max(Real(1), std::floor(d.width_m / reach)));
  const Real cw = d.length_m / static_cast<Real>(n_cols), ch = d.width_m / static_cast<Real>(n_rows);
  std::vector<std::vector<std::int64_t>> cells(static_cast<std::size_t>(n_cols * n_rows));
  SeededUniform u(r.seed);
  centres.reserve(static_cast<std::size_t>(r.count));
  for (std::int64_t k = 0; k < r.count; ++k) {
    bool placed = false;
    for (std::int64_t attempt = 0; attempt < r.max_attempts_per_primary && !placed; ++attempt) {
      const Real x = u.next() * d.length_m;
      const Real y = y_lo + u.next() * (y_hi - y_lo);
      const auto cx = std::min<std::int64_t>(static_cast<std::int64_t>(x / cw), n_cols - 1);
      const auto cy = std::min<std::int64_t>(static_cast<std::int64_t>(y / ch), n_rows - 1);
      bool free = true;
      for (std::int64_t dy = -1; dy <= 1 && free; ++dy) {
        const std::int64_t yy = cy + dy;
        if (yy < 0 || yy >= n_rows) continue;
        for (std::int64_t dx = -1; dx <= 1 && free; ++dx) {
          const std::int64_t xx = ((cx + dx) % n_cols + n_cols) % n_cols;
          for (const auto other : cells[static_cast<std::size_t>(yy * n_cols + xx)]) {
            const Vec2& o = centres[static_cast<std::size_t>(other)];
            const Real ddx = d.min_image_dx(x - o.x()), ddy = y - o.y();
            if (ddx * ddx + ddy * ddy < reach * reach) {
              free = false;
              break;
            }
          }
        }
      }
      if (free) {
        cells[static_cast<std::size_t>(cy * n_cols + cx)].push_back(k);
        centres.emplace_back(x, y);
        placed = true;
      }
    }
    if (!placed) {
      std::ostringstream msg;
      msg << "placement: no free spot found for primary " << k + 1 << " of " << r.count
          << " after " << r.max_attempts_per_primary
          << " attempts (area fraction " << area_fraction << "): use fewer primaries";
      throw InputError(msg.str());
    }
  }
  return centres;
}

}  // namespace afloc::dem

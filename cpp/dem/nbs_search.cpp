#include "dem/nbs_search.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace afloc::dem {
namespace {

inline bool within_reach(const PrimaryStore& p, const Domain& d, Real skin, Index a, Index b) {
  if (p.body[a] == p.body[b]) return false;  // primaries of one rigid body never touch
  const Real dx = d.min_image_dx(p.x_m[a] - p.x_m[b]);
  const Real dy = p.y_m[a] - p.y_m[b];
  const Real reach = p.radius_m[a] + p.radius_m[b] + skin;
  return dx * dx + dy * dy < reach * reach;
}

inline void push(std::vector<CandidatePair>& pairs, Index a, Index b) {
  pairs.emplace_back(std::min(a, b), std::max(a, b));
}

}  // namespace

void NbsSearch::find_pairs(const PrimaryStore& p, const Domain& d, Real skin,
                           std::vector<CandidatePair>& pairs) {
  const Index n = p.size();
  if (n < 2) return;
  Real r_max = 0, y_min = p.y_m[0], y_max = p.y_m[0];
  Real sum = 0, x_far = 0;  // sum: non-finite if any coordinate is
  for (Index i = 0; i < n; ++i) {
    r_max = std::max(r_max, p.radius_m[i]);
    y_min = std::min(y_min, p.y_m[i]);
    y_max = std::max(y_max, p.y_m[i]);
    sum += p.x_m[i] + p.y_m[i];
    x_far = std::max(x_far, std::abs(p.x_m[i]));
  }
  // A diverged motion must not size the row table (gigabytes) nor overflow a float-to-int cast.
  if (!std::isfinite(sum) || x_far > 2 * d.length_m || y_max - y_min > 3 * d.width_m + 2 * (2 * r_max + skin)) {
    std::ostringstream msg;
    msg << "contact search: primaries at y from " << y_min << " to " << y_max << " m and |x| up to " << x_far
        << " m, far outside the domain " << d.length_m << " m x " << d.width_m
        << " m: the motion diverged; the time step is too large for the forces acting (contacts or drag)";
    throw NumericalFailure(msg.str());
  }
  const Real cell = 2 * r_max + skin;  // a cell is as wide as the longest reach
  const auto n_cols = static_cast<Index>(std::max(Real(1), std::floor(d.length_m / cell)));
  if (d.length_m < 2 * cell) {
    std::ostringstream msg;
    msg << "contact search: the streamwise period " << d.length_m
        << " m is shorter than two search cells of " << cell
        << " m (largest primary diameter plus skin); make the domain longer";
    throw InputError(msg.str());
  }
  const Real col_width = d.length_m / static_cast<Real>(n_cols);
  const auto n_rows = static_cast<Index>(std::floor((y_max - y_min) / cell)) + 1;

  row_head_.assign(static_cast<std::size_t>(n_rows), kNone);
  row_next_.resize(static_cast<std::size_t>(n));
  col_of_.resize(static_cast<std::size_t>(n));
  col_next_.resize(static_cast<std::size_t>(n));
  col_head_row_.assign(static_cast<std::size_t>(n_cols), kNone);
  col_head_below_.assign(static_cast<std::size_t>(n_cols), kNone);

  for (Index i = 0; i < n; ++i) {
    const auto row = static_cast<Index>((p.y_m[i] - y_min) / cell);
    auto col = static_cast<Index>(p.x_m[i] / col_width);
    col = std::clamp<Index>(col, 0, n_cols - 1);
    col_of_[i] = col;
    row_next_[i] = row_head_[row];
    row_head_[row] = i;
  }

  // Neighbour columns, deduplicated for short periods (1 or 2 columns).
  auto wrap_col = [n_cols](Index c) { return (c % n_cols + n_cols) % n_cols; };

  for (Index row = 0; row < n_rows; ++row) {
    for (Index i = row_head_[row]; i != kNone; i = row_next_[i]) {
      const Index c = col_of_[i];
      col_next_[i] = col_head_row_[c];
      col_head_row_[c] = i;
    }
    for (Index i = row_head_[row]; i != kNone; i = row_next_[i]) {
      const Index c = col_of_[i];
      // same cell: the particles after i in its column list
      for (Index j = col_next_[i]; j != kNone; j = col_next_[j]) {
        if (within_reach(p, d, skin, i, j)) push(pairs, i, j);
      }
      // right neighbour in the same row (once per cell pair)
      if (n_cols > 2 || (n_cols == 2 && c == 0)) {
        for (Index j = col_head_row_[wrap_col(c + 1)]; j != kNone; j = col_next_[j]) {
          if (within_reach(p, d, skin, i, j)) push(pairs, i, j);
        }
      }
      // the row below: left, same and right columns
      if (row > 0) {
        Index cols[3];
        int n_nb = 0;
        for (Index dc = -1; dc <= 1; ++dc) {
          const Index cc = wrap_col(c + dc);
          if (std::find(cols, cols + n_nb, cc) == cols + n_nb) cols[n_nb++] = cc;
        }
        for (int k = 0; k < n_nb; ++k) {
          for (Index j = col_head_below_[cols[k]]; j != kNone; j = col_next_[j]) {
            if (within_reach(p, d, skin, i, j)) push(pairs, i, j);
          }
        }
      }
    }
    // Clear the lists of the row below (touching only its particles), then this row
    // becomes the row below.
    if (row > 0) {
      for (Index i = row_head_[row - 1]; i != kNone; i = row_next_[i]) {
        col_head_below_[col_of_[i]] = kNone;
      }
    }
    std::swap(col_head_row_, col_head_below_);
  }
  // leave the column heads empty for the next call
  for (Index i = row_head_[n_rows - 1]; i != kNone; i = row_next_[i]) {
    col_head_below_[col_of_[i]] = kNone;
  }
}

void find_pairs_all_pairs(const PrimaryStore& p, const Domain& d, Real skin,
                          std::vector<CandidatePair>& pairs) {
  const Index n = p.size();
  for (Index i = 0; i < n; ++i) {
    for (Index j = i + 1; j < n; ++j) {
      if (within_reach(p, d, skin, i, j)) pairs.emplace_back(i, j);
    }
  }
}

}  // namespace afloc::dem

#pragma once
// Contact candidate search by the no-binary-search (NBS) cell algorithm of Munjiza and
// Andrews (1998), as the paper uses: particles are mapped to square cells by integer
// division, linked into one singly linked list per cell row, and each row's column lists
// are built only while that row and the one below it are swept. Memory is O(N + columns),
// not O(cells), and the cost is O(N) per search with no sorting and no binary search.
// The streamwise axis is periodic: column lists wrap and separations use the minimum image.
#include <utility>
#include <vector>

#include "dem/domain.hpp"
#include "dem/particle_store.hpp"

namespace afloc::dem {

using CandidatePair = std::pair<Index, Index>;  // (i, j) with i < j

class NbsSearch {
 public:
  /// Appends to `pairs` every pair (i < j) of primaries of different bodies whose centre
  /// distance is below r_i + r_j + skin_m. Throws InputError if the period is shorter than
  /// two cells (a pair would then have two images within reach).
  void find_pairs(const PrimaryStore& p, const Domain& domain, Real skin_m,
                  std::vector<CandidatePair>& pairs);

 private:
  std::vector<Index> row_head_, row_next_, col_of_, col_next_, col_head_row_, col_head_below_;
};

/// Reference all-pairs search with the same contract, O(N^2); for tests.
void find_pairs_all_pairs(const PrimaryStore& p, const Domain& domain, Real skin_m,
                          std::vector<CandidatePair>& pairs);

}  // namespace afloc::dem

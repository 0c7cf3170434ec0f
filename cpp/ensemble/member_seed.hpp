#pragma once
// The seed of an ensemble member (docs/ensembles.md, "Seeds"): a pure function of the ensemble
// seed S and the member index k, so a member can be rerun alone, on any machine, in any order.
//   z = S + (k + 1) * 0x9E3779B97F4A7C15            (mod 2^64; the golden-ratio increment)
//   z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9
//   z = (z ^ (z >> 27)) * 0x94D049BB133111EB
//   z =  z ^ (z >> 31)                              (the SplitMix64 output function)
//   seed_k = z >> 1                                 (in [0, 2^63 - 1]: the range of &particles seed)
// Distinct k give well-separated seeds even for S = 0 and consecutive k.
#include <cstdint>

namespace afloc::ensemble {

/// &particles seed of member k of an ensemble with seed ensemble_seed.
constexpr std::uint64_t member_seed(std::uint64_t ensemble_seed, std::uint64_t member_index) {
  std::uint64_t z = ensemble_seed + (member_index + 1) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z = z ^ (z >> 31);
  return z >> 1;
}

}  // namespace afloc::ensemble

#pragma once
// Verification of the porous-flow library on plane Poiseuille flow (closed form), the report behind
// `asphaltene-floc verify flow` (docs/verification_flow.md).
#include <iosfwd>
#include <string>

#include "core/real.hpp"

namespace afloc::flow {

/// Channel layout of a Poiseuille case.
enum class PoiseuilleLayout {
  WallSymmetry,  ///< wall at y = 0, symmetry plane at y = W (the paper's half channel)
  WallWall,      ///< walls at y = 0 and y = 2W
};

/// Result of one steady Poiseuille solve.
struct PoiseuilleResult {
  int ny = 0;                      ///< cells across the solved width
  Real l2_error_rel = 0;           ///< L2 norm of (u - u_exact) / U_bulk over the cells
  Real wall_time_s = 0;            ///< wall time of the steady solve
  Real gradient_N_per_m3 = 0;      ///< driving gradient found for the bulk velocity
  int outer_iterations = 0;        ///< SIMPLE outer iterations
  bool converged = false;          ///< SIMPLE met its tolerance
};

/// Steady periodic Poiseuille flow of the paper's oil (rho 607 kg/m3, mu 2.4e-4 Pa s) in a half
/// width W = 1.2e-4 m at bulk velocity 0.75 m/s, square cells, ny cells across the solved width
/// (W for WallSymmetry, 2W for WallWall); u compared with 1.5 U (1 - (s/W)^2).
PoiseuilleResult solve_poiseuille(int ny, PoiseuilleLayout layout);

/// Grid sweep ny = 12, 24, 48, 96 of both layouts: prints the L2 error against the grid and the
/// wall time with the observed orders, writes output_dir/verification_flow.csv and, when python3
/// with matplotlib is available, output_dir/verification_flow.png. Returns 0 when every observed
/// order is within 0.25 of 2, else 1.
int run_flow_verification(std::ostream& out, const std::string& output_dir);

}  // namespace afloc::flow

/* Channel with a porous block (pure C, porous_flow.h).
 * Volume-averaged Navier-Stokes (Eq 1-2): periodic channel 4 mm x 1 mm between two walls, water
 * (rho = 1000 kg/m3, mu = 1e-3 Pa s), superficial bulk velocity 0.01 m/s held by the driving gradient;
 * a block of porosity 0.5 fills the lower-middle part. Checks: the bulk velocity is held, the mass
 * residual meets the tolerance, and the block raises the gradient above the clear channel's
 * 12 mu U / H^2 (it narrows the flow). Exit code 1 when a check fails. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "porous_flow.h"

static int check(pf_solver* s, int code, const char* what) {
  if (code < 0) {
    char msg[512];
    pf_get_last_error(s, msg, (int)sizeof msg);
    fprintf(stderr, "%s failed (%d): %s\n", what, code, msg);
    exit(1);
  }
  return code;
}

int main(void) {
  const int nx = 48, ny = 12;
  const double lx = 4e-3, h = 1e-3, rho = 1000.0, mu = 1e-3, ub = 0.01;
  const int bc[4] = {PF_BC_PERIODIC, PF_BC_PERIODIC, PF_BC_WALL, PF_BC_WALL};
  pf_options opts;
  pf_default_options(&opts);
  opts.relax_u = 0.9;
  opts.max_outer_steady = 20000;
  pf_solver* s = NULL;
  check(s, pf_create(&s, nx, ny, lx, h, rho, mu, bc, &opts), "pf_create");
  double* eps = malloc(sizeof(double) * nx * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) eps[i + nx * j] = (i >= 16 && i < 32 && j < 8) ? 0.5 : 1.0;
  check(s, pf_set_porosity(s, eps, nx * ny), "pf_set_porosity");
  check(s, pf_set_bulk_velocity(s, ub, 1), "pf_set_bulk_velocity");
  const int code = check(s, pf_solve_steady(s), "pf_solve_steady");
  double g = 0, bulk = 0, rm = 0, ru = 0, rv = 0;
  int outer = 0, linear = 0;
  pf_get_pressure_gradient(s, &g);
  pf_get_bulk_velocity(s, &bulk);
  pf_get_residuals(s, &rm, &ru, &rv);
  pf_get_iterations(s, &outer, &linear);
  /* Zero-copy read: u(i, j) at data[i + n1*j], lower bound 0. */
  double* u = NULL;
  int n1 = 0, n2 = 0;
  check(s, pf_get_field(s, PF_FIELD_U, &u, &n1, &n2), "pf_get_field");
  const double g_clear = 12 * mu * ub / (h * h);
  printf("outer %d, PCG %d, residuals mass %.2e u %.2e v %.2e\n", outer, linear, rm, ru, rv);
  printf("bulk %.6f m/s, G %.4f N/m3 (clear channel %.4f), u above the block centre %.5f m/s\n", bulk, g,
         g_clear, u[24 + n1 * 10]);
  int ok = code == PF_OK && fabs(bulk - ub) < 1e-9 && rm <= opts.tolerance && g > g_clear;
  free(eps);
  pf_destroy(&s);
  printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}

// Poiseuille grid sweep of the porous-flow library: L2 error against the grid and against wall time.
#include "flow/verify_flow.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <vector>

#include "flow/porous_flow_solver.hpp"

namespace afloc::flow {

namespace {
constexpr Real kDensity = 607.0;       // kg/m3, paper Table 2
constexpr Real kViscosity = 2.4e-4;    // Pa s, paper Table 2
constexpr Real kHalfWidth = 1.2e-4;    // m, W of the paper's half channel
constexpr Real kBulk = 0.75;           // m/s, the paper's middle velocity
}  // namespace

PoiseuilleResult solve_poiseuille(int ny, PoiseuilleLayout layout) {
  const bool half = layout == PoiseuilleLayout::WallSymmetry;
  const Real width = half ? kHalfWidth : 2 * kHalfWidth;
  const int nx = 4;  // the solution is x-independent; 4 square cells along the periodic x
  const Real dy = width / ny;
  pf_options o = default_options();
  // A 1D diffusion problem: relaxation only slows it, and SIMPLEC stays consistent with relax_u
  // near 1; the tight tolerance makes the iteration error small against the O(h^2) error at ny = 96.
  o.relax_u = 0.99;
  o.tolerance = 1e-11;
  o.max_outer_steady = 20000;
  Boundaries bc;
  bc.y_high = half ? Boundary::Symmetry : Boundary::Wall;
  PorousFlowSolver s(Grid{nx, ny, nx * dy, width}, Fluid{kDensity, kViscosity}, bc, o);
  s.set_bulk_velocity(kBulk, 1);
  const auto t0 = std::chrono::steady_clock::now();
  const StepReport r = s.solve_steady();
  const auto t1 = std::chrono::steady_clock::now();
  PoiseuilleResult res;
  res.ny = ny;
  res.wall_time_s = std::chrono::duration<Real>(t1 - t0).count();
  res.gradient_N_per_m3 = s.pressure_gradient();
  res.outer_iterations = r.outer_iterations;
  res.converged = r.converged;
  const FieldMap u = s.field(Field::U);
  const auto [xu, yu] = s.coordinates(Field::U);
  Real sum = 0;
  for (int j = 1; j <= ny; ++j) {
    const Real sdist = half ? kHalfWidth - yu(j) : yu(j) - kHalfWidth;  // distance from the centre plane
    const Real exact = 1.5 * kBulk * (1 - (sdist / kHalfWidth) * (sdist / kHalfWidth));
    for (int i = 1; i <= nx; ++i) sum += (u(i, j) - exact) * (u(i, j) - exact);
  }
  res.l2_error_rel = std::sqrt(sum / (nx * ny)) / kBulk;
  return res;
}

int run_flow_verification(std::ostream& out, const std::string& output_dir) {
  const std::vector<int> grids = {12, 24, 48, 96};
  std::filesystem::create_directories(output_dir);
  const std::string csv_path = output_dir + "/verification_flow.csv";
  std::ofstream csv(csv_path);
  csv << "layout,ny,l2_error_rel,observed_order,wall_time_s,outer_iterations,gradient_N_per_m3\n";
  int status = 0;
  out << "Plane Poiseuille flow, periodic x, bulk 0.75 m/s, W = 1.2e-4 m (steady SIMPLEC)\n";
  for (const auto layout : {PoiseuilleLayout::WallSymmetry, PoiseuilleLayout::WallWall}) {
    const char* name = layout == PoiseuilleLayout::WallSymmetry ? "wall-symmetry" : "wall-wall";
    out << "\n" << name << "\n"
        << std::setw(6) << "ny" << std::setw(14) << "L2 err / U" << std::setw(10) << "order" << std::setw(13)
        << "wall time s" << std::setw(9) << "outer" << std::setw(14) << "G N/m3\n";
    Real prev = 0;
    for (const int ny : grids) {
      const PoiseuilleResult r = solve_poiseuille(ny, layout);
      const Real order = prev > 0 ? std::log2(prev / r.l2_error_rel) : std::nan("");
      if (prev > 0 && !(std::abs(order - 2) <= 0.25)) status = 1;
      if (!r.converged) status = 1;
      out << std::setw(6) << ny << std::scientific << std::setprecision(4) << std::setw(14) << r.l2_error_rel
          << std::fixed << std::setprecision(3) << std::setw(10) << order << std::scientific
          << std::setprecision(3) << std::setw(13) << r.wall_time_s << std::setw(9) << r.outer_iterations
          << std::setw(14) << r.gradient_N_per_m3 << "\n"
          << std::defaultfloat;
      csv << name << "," << ny << "," << std::setprecision(10) << r.l2_error_rel << "," << order << ","
          << r.wall_time_s << "," << r.outer_iterations << "," << r.gradient_N_per_m3 << "\n";
      prev = r.l2_error_rel;
    }
  }
  csv.close();
  out << "\nCSV: " << csv_path << "\n";
  // Figure: only when python3 with matplotlib is there (the report itself needs neither).
  const std::string png = output_dir + "/verification_flow.png";
  const std::string script =
      "import csv,sys\n"
      "import matplotlib\nmatplotlib.use('Agg')\nimport matplotlib.pyplot as plt\n"
      "rows=list(csv.DictReader(open(sys.argv[1])))\n"
      "fig,ax=plt.subplots(1,2,figsize=(9,3.6))\n"
      "for lay in ('wall-symmetry','wall-wall'):\n"
      "  r=[x for x in rows if x['layout']==lay]\n"
      "  n=[int(x['ny']) for x in r]; e=[float(x['l2_error_rel']) for x in r]; t=[float(x['wall_time_s']) for x in r]\n"
      "  ax[0].loglog(n,e,'o-',label=lay); ax[1].loglog(t,e,'o-',label=lay)\n"
      "n=[12,96]; ax[0].loglog(n,[2e-3*(12/k)**2 for k in n],'k--',label='slope -2')\n"
      "ax[0].set_xlabel('cells across the channel'); ax[0].set_ylabel('L2 error / U bulk')\n"
      "ax[1].set_xlabel('wall time of the steady solve (s)'); ax[1].set_ylabel('L2 error / U bulk')\n"
      "for a in ax: a.grid(True,which='both',alpha=0.3); a.legend()\n"
      "fig.tight_layout(); fig.savefig(sys.argv[2],dpi=120)\n";
  const std::string script_path = output_dir + "/verification_flow_plot.py";
  std::ofstream(script_path) << script;
  // The interpreter: $AFLOC_PYTHON, else Debian's /usr/bin/python3 (where python3-matplotlib
  // installs), else the python3 on PATH; the first that imports matplotlib draws the figure.
  std::vector<std::string> pythons;
  if (const char* env = std::getenv("AFLOC_PYTHON"); env && *env) pythons.emplace_back(env);
  pythons.emplace_back("/usr/bin/python3");
  pythons.emplace_back("python3");
  bool drawn = false;
  for (const auto& py : pythons) {
    const std::string cmd = "'" + py + "' -c 'import matplotlib' >/dev/null 2>&1 && '" + py + "' '" +
                            script_path + "' '" + csv_path + "' '" + png + "' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) {
      drawn = true;
      break;
    }
  }
  if (drawn) {
    out << "Figure: " << png << "\n";
  } else {
    out << "Figure: skipped (python3 with matplotlib not found; plot script left at " << script_path << ")\n";
  }
  out << (status == 0 ? "PASS: observed order within 0.25 of 2 on every refinement\n"
                      : "FAIL: observed order off 2 by more than 0.25, or SIMPLE did not converge\n");
  return status;
}

}  // namespace afloc::flow

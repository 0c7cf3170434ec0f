// Kernel, efficiency, breakage and daughter registries: formulas, tables from files (with their
// error messages), exact conservation of the breakage matrix on discrete and sectional grids,
// and the analytic Jacobian on a sectional grid.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "reference/population_balance.hpp"

using namespace afloc;
using namespace afloc::reference;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("afloc_kernels_" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

constexpr Real kEps = std::numeric_limits<Real>::epsilon();

}  // namespace

TEST(Kernels, RegistriesListTheirNamesAndRefuseUnknownOnes) {
  EXPECT_EQ(aggregation_kernel_names(),
            (std::vector<std::string>{"none", "constant", "sum", "product", "orthokinetic", "perikinetic", "tabulated"}));
  EXPECT_EQ(breakage_selection_names(), (std::vector<std::string>{"none", "power_law", "linear_bonds", "tabulated"}));
  EXPECT_EQ(daughter_distribution_names(),
            (std::vector<std::string>{"uniform", "equal_binary", "erosion", "tabulated"}));
  AggregationKernelSpec s;
  s.name = "brownian";
  const std::string msg = error_of([&] { (void)make_aggregation_kernel(s, {}); });
  EXPECT_NE(msg.find("unknown aggregation kernel 'brownian' (one of"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'perikinetic'"), std::string::npos) << msg;
}

TEST(Kernels, FormulasOfTheFamilies) {
  KernelContext c;
  AggregationKernelSpec s;
  s.rate_constant_m3_per_s = 2e-18;
  s.name = "sum";
  EXPECT_DOUBLE_EQ(make_aggregation_kernel(s, c)->rate_m3_per_s(3, 5), 2e-18 * 8);
  s.name = "product";
  EXPECT_DOUBLE_EQ(make_aggregation_kernel(s, c)->rate_m3_per_s(3, 5), 2e-18 * 15);
  s.name = "orthokinetic";
  const Real r = c.collision_radius_m(3) + c.collision_radius_m(5);
  EXPECT_NEAR(make_aggregation_kernel(s, c)->rate_m3_per_s(3, 5), (4.0 / 3.0) * c.shear_rate_1_per_s * r * r * r,
              4 * kEps * (4.0 / 3.0) * c.shear_rate_1_per_s * r * r * r);
  s.collision_count = CollisionCount::levich;
  EXPECT_NEAR(make_aggregation_kernel(s, c)->rate_m3_per_s(3, 5), (8.0 / 3.0) * c.shear_rate_1_per_s * r * r * r,
              8 * kEps * (8.0 / 3.0) * c.shear_rate_1_per_s * r * r * r);
  // Brownian collisions of equal flocs: 8 k_B T / (3 mu), whatever their size.
  s.name = "perikinetic";
  const Real equal = 8 * kBoltzmann_J_per_K * c.temperature_K / (3 * c.viscosity_Pa_s);
  const auto peri = make_aggregation_kernel(s, c);
  EXPECT_NEAR(peri->rate_m3_per_s(1, 1), equal, 4 * kEps * equal);
  EXPECT_NEAR(peri->rate_m3_per_s(40, 40), equal, 4 * kEps * equal);
  EXPECT_GT(peri->rate_m3_per_s(1, 40), equal);  // unequal sizes collide faster
}

TEST(Kernels, TabulatedKernelAndEfficiencyFromFiles) {
  const std::string k = write_file("kernel.csv",
                                   "# a kernel table\nsize_i,size_j,kernel_m3_per_s\n1,1,1e-18\n1,4,2e-18\n4,4,4e-18\n");
  AggregationKernelSpec s;
  s.name = "tabulated";
  s.table_file = k;
  const auto kernel = make_aggregation_kernel(s, {});
  EXPECT_DOUBLE_EQ(kernel->rate_m3_per_s(1, 1), 1e-18);
  EXPECT_DOUBLE_EQ(kernel->rate_m3_per_s(4, 1), 2e-18);  // symmetric
  EXPECT_NEAR(kernel->rate_m3_per_s(2, 1), 1.5e-18, 1e-33);  // ln 2 is half way from ln 1 to ln 4
  EXPECT_DOUBLE_EQ(kernel->rate_m3_per_s(100, 100), 4e-18);  // held at the edge
  // Errors name the file and line (and the column).
  const std::string bad = write_file("bad.csv", "size_i,size_j,kernel_m3_per_s\n1,1,1e-18\n1,x,2e-18\n");
  s.table_file = bad;
  EXPECT_NE(error_of([&] { (void)make_aggregation_kernel(s, {}); }).find(bad + ":3: column 'size_j'"), std::string::npos);
  const std::string gap = write_file("gap.csv", "size_i,size_j,kernel_m3_per_s\n1,1,1e-18\n4,4,2e-18\n");
  s.table_file = gap;
  EXPECT_NE(error_of([&] { (void)make_aggregation_kernel(s, {}); }).find("pair (1, 4) is missing"), std::string::npos);
  const std::string eff = write_file("eff.csv", "size_i,size_j,efficiency\n1,1,0.5\n1,2,0.25\n2,2,1.5\n");
  CollisionEfficiencySpec e;
  e.name = "tabulated";
  e.table_file = eff;
  EXPECT_NE(error_of([&] { (void)make_collision_efficiency(e); }).find(eff + ":4: column 'efficiency'"), std::string::npos);
  // A valid per-pair efficiency multiplies the collision frequency in the population balance.
  PopulationBalanceParameters p;
  p.grid.largest_size = 2;
  p.aggregation.name = "constant";
  p.aggregation.rate_constant_m3_per_s = 1e-17;
  p.efficiency.name = "tabulated";
  p.efficiency.table_file = write_file("eff_ok.csv", "size_i,size_j,efficiency\n1,1,0.5\n1,2,0.25\n2,2,1\n");
  const PopulationBalance pbe(p);
  EXPECT_DOUBLE_EQ(pbe.kernel_m3_per_s(1, 1), 0.5e-17);
  EXPECT_DOUBLE_EQ(pbe.kernel_m3_per_s(2, 1), 0.25e-17);
  EXPECT_DOUBLE_EQ(pbe.kernel_m3_per_s(2, 2), 1e-17);
  e.name = "constant";
  e.value = 1.5;
  EXPECT_NE(error_of([&] { (void)make_collision_efficiency(e); }).find("not in [0, 1]"), std::string::npos);
}

TEST(Kernels, TabulatedBreakageFromFiles) {
  BreakageSelectionSpec b;
  b.name = "tabulated";
  b.table_file = write_file("rates.csv", "size,rate_1_per_s\n2,1\n8,4\n");
  const auto sel = make_breakage_selection(b, {});
  EXPECT_EQ(sel->rate_1_per_s(1), 0);
  EXPECT_DOUBLE_EQ(sel->rate_1_per_s(2), 1);
  EXPECT_NEAR(sel->rate_1_per_s(4), 2.5, 1e-15);  // ln 4 half way from ln 2 to ln 8
  EXPECT_DOUBLE_EQ(sel->rate_1_per_s(50), 4);
  b.table_file = write_file("rates_bad.csv", "size,rate_1_per_s\n2,1\n1,4\n");
  EXPECT_NE(error_of([&] { (void)make_breakage_selection(b, {}); }).find(":3: column 'size'"), std::string::npos);
  DaughterSpec d;
  d.name = "tabulated";
  d.table_file = write_file("daughters.csv", "parent_size,fragment_size,weight\n6,1,1\n6,5,1\n6,3,2\n");
  std::vector<Real> p;
  make_daughter_distribution(d)->split_probabilities(6, p);
  EXPECT_EQ(p, (std::vector<Real>{0.5, 0.0, 0.5}));  // (1,5) twice, (3,3) twice: normalised
  make_daughter_distribution(d)->split_probabilities(5, p);  // not in the table: uniform
  EXPECT_EQ(p, (std::vector<Real>{0.5, 0.5}));
}

TEST(Kernels, BreakageConservesNumberAndMassExactlyOnEveryGrid) {
  // Every break gives two fragments and keeps its primaries: column k of F holds 2 fragments
  // and x_k primaries, to rounding, for every daughter distribution, discrete or sectional.
  for (const char* grid : {"discrete", "geometric"})
    for (const char* daughters : {"uniform", "equal_binary", "erosion"}) {
      PopulationBalanceParameters p;
      p.grid.kind = grid;
      p.grid.largest_size = 500;
      p.grid.ratio = 1.3;
      p.aggregation.name = "none";
      p.breakage.name = "linear_bonds";
      p.breakage.prefactor = 1;
      p.daughters.name = daughters;
      const PopulationBalance pbe(p);
      const auto& x = pbe.grid().pivots();
      for (int k = 2; k <= pbe.class_count(); ++k) {
        Real number = 0, mass = 0;
        for (int i = 1; i <= k; ++i) {
          number += pbe.fragments(i, k);
          mass += static_cast<Real>(x[i - 1]) * pbe.fragments(i, k);
        }
        // Rounding of a sum of the x_k/2 splits' shares: at most (x_k/2) eps of the total.
        const Real bound = static_cast<Real>(x[k - 1]) * kEps;
        EXPECT_NEAR(number, 2, 2 * bound) << grid << " " << daughters << " parent " << x[k - 1];
        EXPECT_NEAR(mass / static_cast<Real>(x[k - 1]), 1, bound) << grid << " " << daughters;
      }
    }
}

TEST(Kernels, GeometricGridHasIntegerPivotsAndReducesToDiscrete) {
  SizeGridSpec g;
  g.kind = "geometric";
  g.ratio = 2;
  g.largest_size = 1000;
  EXPECT_EQ(SizeGrid(g).pivots(), (std::vector<long>{1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1000}));
  int i = 0;
  Real eta = 0;
  SizeGrid(g).locate(40, i, eta);  // 40 between 32 and 64: eta = 24/32 keeps number and mass
  EXPECT_EQ(i, 5);
  EXPECT_DOUBLE_EQ(eta, 0.75);
  // A ratio so close to 1 that every size is a pivot gives the discrete equations exactly.
  PopulationBalanceParameters p;
  p.grid.largest_size = 30;
  p.efficiency.value = 0.053;
  p.breakage.name = "power_law";
  p.breakage.prefactor = 1e-3;
  const PopulationBalance discrete(p);
  p.grid.kind = "geometric";
  p.grid.ratio = 1.01;
  const PopulationBalance sectional(p);
  ASSERT_EQ(sectional.class_count(), 30);
  std::vector<Real> n(30), a(30), b(30);
  for (int k = 0; k < 30; ++k) n[k] = 5.79e16 * std::exp(-0.2 * k) / 10;
  discrete.rhs(n.data(), a.data());
  sectional.rhs(n.data(), b.data());
  EXPECT_EQ(a, b);
}

TEST(Kernels, SectionalJacobianMatchesCentralDifferences) {
  PopulationBalanceParameters p;
  p.grid.kind = "geometric";
  p.grid.ratio = 1.5;
  p.grid.largest_size = 200;
  p.efficiency.value = 0.053;
  p.breakage.name = "power_law";
  p.breakage.prefactor = 1e-3;
  const PopulationBalance pbe(p);
  const int M = pbe.class_count();
  std::vector<Real> n(M), J(static_cast<std::size_t>(M) * M, 0.0), fp(M), fm(M), f0(M);
  for (int k = 0; k < M; ++k) n[k] = 5.79e16 / (k + 1) / (k + 2);
  pbe.jacobian(n.data(), J.data());
  Real jmax = 0;
  for (Real v : J) jmax = std::max(jmax, std::abs(v));
  for (int l = 0; l < M; ++l) {
    const Real h = std::cbrt(kEps) * n[l];  // truncation and rounding both ~ eps^(2/3)
    auto np = n, nm = n;
    np[l] += h;
    nm[l] -= h;
    pbe.rhs(np.data(), fp.data());
    pbe.rhs(nm.data(), fm.data());
    for (int k = 0; k < M; ++k)
      EXPECT_NEAR(J[k + l * M], (fp[k] - fm[k]) / (2 * h), 1e-8 * jmax) << "k=" << k << " l=" << l;
  }
  // Primaries are an exact invariant of the sectional right-hand side too.
  pbe.rhs(n.data(), f0.data());
  Real rate = 0, scale = 0;
  for (int k = 0; k < M; ++k) {
    rate += static_cast<Real>(pbe.grid().pivots()[k]) * f0[k];
    scale += static_cast<Real>(pbe.grid().pivots()[k]) * std::abs(f0[k]);
  }
  EXPECT_LE(std::abs(rate), 100 * kEps * scale);
}

// `compare` and `sweep` on synthetic run folders: the report, its CSVs and (with matplotlib)
// its figures come out; what the data cannot determine is reported as such; bad input gives
// exit code 1 and a message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/compare_report.hpp"
#include "reference/plot_script.hpp"
#include "synthetic_run.hpp"

using namespace afloc;
using namespace afloc::analysis;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(CompareReport, WritesReportCsvAndFiguresForASyntheticRun) {
  ::setenv("AFLOC_PLOT_SCRIPTS", AFLOC_SOURCE_DIR "/scripts/plots", 1);
  const auto dir = test::unique_dir("compare");
  test::SyntheticRun s;
  s.write_fluid = true;
  test::write_synthetic_run(dir, s);
  std::ostringstream log;
  const fs::path out = fs::path(dir) / "report";
  ASSERT_EQ(run_compare(dir, out.string(), log), 0) << log.str();
  for (const char* f : {"compare.md", "compare_timeseries.csv", "psd_histograms.csv", "psd_fits.csv",
                        "psd_fit_curves.csv", "fractal.csv", "summary.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string md = slurp(out / "compare.md");
  EXPECT_NE(md.find("## At a glance"), std::string::npos);
  EXPECT_NE(md.find("**Fit**"), std::string::npos);
  EXPECT_NE(md.find("**Prediction** (nothing fitted)"), std::string::npos);
  EXPECT_NE(md.find("| fractal dimension d_f (Eq 23) |"), std::string::npos);
  if (!reference::python_with_matplotlib().empty()) {
    for (const char* f : {"fig03_fluid_velocity.png", "fig04_mean_radius_and_primaries.png", "fig05_psd.png",
                          "fig06_lognormal_fits.png", "fig07_fractal_dimension.png", "fig12_chimmili_comparison.png",
                          "residuals.png"})
      EXPECT_TRUE(fs::exists(out / f)) << f << "\n" << log.str();
  } else {
    EXPECT_NE(log.str().find("plots skipped"), std::string::npos) << log.str();
  }
}

TEST(CompareReport, AnalysisRecoversTheSyntheticCurve) {
  const auto dir = test::unique_dir("analyse");
  test::SyntheticRun s;
  s.flocs_per_snapshot = 400;
  test::write_synthetic_run(dir, s);
  CompareOptions o;
  o.run_population_balance = false;
  const auto a = analyse_run(read_run_folder(dir), o);
  ASSERT_TRUE(a.chimmili_fit.ok) << a.chimmili_fit.message;
  // The synthetic flocs scatter log-normally about Eq 20 (scatter grows with the mean; the
  // plateau points dominate R_eq and the pooled residual variance), so the truth is (6, 0.053),
  // recovered within 3 standard errors.
  EXPECT_NEAR(a.chimmili_fit.equilibrium_radius_over_Rp, 6.0, 3 * a.chimmili_fit.equilibrium_radius_over_Rp_se);
  EXPECT_NEAR(a.chimmili_fit.collision_efficiency, 0.053, 3 * a.chimmili_fit.collision_efficiency_se);
  EXPECT_NEAR(a.measured_collision_efficiency, 0.053, 0.0005);  // successes rounded to integers
  ASSERT_TRUE(a.prediction_ok);
  EXPECT_EQ(a.chimmili_prediction_curve.size(), a.time_s.size());
  // The synthetic curve reaches its plateau: both parameters are determined.
  EXPECT_TRUE(a.chimmili_fit.equilibrium_radius_id.determined) << a.chimmili_fit.equilibrium_radius_id.reason;
  EXPECT_TRUE(a.chimmili_fit.collision_efficiency_id.determined) << a.chimmili_fit.collision_efficiency_id.reason;
  ASSERT_TRUE(a.fractal.ok) << a.fractal.message;
  EXPECT_GT(a.fractal.points_used, 5u);
  // Singlets are set apart from the PSD fits and counted.
  ASSERT_FALSE(a.psd.empty());
  EXPECT_EQ(a.psd.back().split.floc_count, 400);
  EXPECT_EQ(a.psd.back().split.floc_count - a.psd.back().split.excluded_count,
            static_cast<long>(a.psd.back().split.fitted.size()));
}

TEST(CompareReport, ARunWithoutPlateauReportsTheEquilibriumRadiusNotDetermined) {
  // Flocs that grow without slowing down: Eq 20 with R_eq/R_p = 1000 is Eq 18's exponential to
  // 1e-8 over 0.1 s (k t = 3.8, the flocs reach 3.6 R_p), so the snapshots bound R_eq only from below.
  const auto dir = test::unique_dir("no_plateau");
  test::SyntheticRun s;
  s.duration_s = 0.1;
  s.equilibrium_radius_over_Rp = 1000;
  test::write_synthetic_run(dir, s);
  CompareOptions o;
  o.run_population_balance = false;
  o.make_plots = false;
  const auto a = analyse_run(read_run_folder(dir), o);
  ASSERT_TRUE(a.chimmili_fit.ok) << a.chimmili_fit.message;
  EXPECT_FALSE(a.chimmili_fit.equilibrium_radius_id.determined)
      << a.chimmili_fit.equilibrium_radius_over_Rp << " [" << a.chimmili_fit.equilibrium_radius_id.lower_95 << ", "
      << a.chimmili_fit.equilibrium_radius_id.upper_95 << "]";
  EXPECT_TRUE(a.chimmili_fit.collision_efficiency_id.determined) << a.chimmili_fit.collision_efficiency_id.reason;
  const fs::path out = fs::path(dir) / "report";
  std::ostringstream log;
  ASSERT_EQ(run_compare(dir, out.string(), log, o), 0) << log.str();
  const std::string md = slurp(out / "compare.md");
  EXPECT_NE(md.find("| equilibrium radius R_eq, Chimmili fit | not determined: "), std::string::npos) << md;
  const std::string summary = slurp(out / "summary.csv");
  EXPECT_NE(summary.find("fit_equilibrium_radius_determined,0\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("fit_equilibrium_radius_over_Rp,nan\n"), std::string::npos) << summary;
  // Nor is the run at dynamic equilibrium (docs/analysis.md), and the report says so.
  EXPECT_FALSE(a.equilibrium.reached) << a.equilibrium.reason;
  EXPECT_FALSE(a.equilibrium.reason.empty());
  EXPECT_NE(md.find("| dynamic equilibrium of the mean R_F/R_p | " + a.equilibrium.reason), std::string::npos) << md;
  EXPECT_NE(summary.find("equilibrium_reached,0\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("equilibrium_radius_over_Rp,nan\n"), std::string::npos) << summary;
  EXPECT_NE(md.find("not a steady state: the run has not reached dynamic equilibrium"), std::string::npos) << md;
}

// With a dozen flocs left (the paper's scene past 30 ms) the report says that one merge moves
// the mean by 1/(N - 1), before its equilibrium verdict; with 150 flocs it says nothing of it.
TEST(CompareReport, AFewFlocsLeftAreReportedAsTheScenesSizeBinding) {
  CompareOptions o;
  o.run_population_balance = false;
  o.make_plots = false;
  for (const int flocs : {12, 150}) {
    SCOPED_TRACE(flocs);
    const auto dir = test::unique_dir("few_flocs_" + std::to_string(flocs));
    test::SyntheticRun s;
    s.flocs_per_snapshot = flocs;
    test::write_synthetic_run(dir, s);
    const fs::path out = fs::path(dir) / "report";
    std::ostringstream log;
    ASSERT_EQ(run_compare(dir, out.string(), log, o), 0) << log.str();
    const std::string md = slurp(out / "compare.md");
    const auto row = md.find("| few flocs: the scene's size binds | ");
    if (flocs == 150) {
      EXPECT_EQ(row, std::string::npos) << md;
      continue;
    }
    ASSERT_NE(row, std::string::npos) << md;
    const std::string line = md.substr(row, md.find('\n', row) - row);
    EXPECT_NE(line.find("| 12 flocs in the last psd/ snapshot"), std::string::npos) << line;
    EXPECT_NE(line.find("1/(N-1) = 9.09 %"), std::string::npos) << line;  // 1/11
    // and it comes before the equilibrium verdict it qualifies
    EXPECT_LT(row, md.find("| dynamic equilibrium of the mean R_F/R_p | ")) << md;
  }
}

TEST(CompareReport, PopulationBalanceIsFittedAndConservesTheCurveLength) {
  const auto dir = test::unique_dir("pbe");
  test::SyntheticRun s;
  s.snapshots = 8;
  test::write_synthetic_run(dir, s);
  CompareOptions o;
  o.pbe_max_classes = 60;
  const auto a = analyse_run(read_run_folder(dir), o);
  ASSERT_TRUE(a.pbe.ok) << a.pbe.message;
  EXPECT_EQ(a.pbe.mean_radius_over_Rp.size(), a.time_s.size());
  EXPECT_GT(a.pbe.fragmentation_prefactor, 0);
  // The fitted balance follows the DEM plateau better than no model at all (R^2 > 0).
  EXPECT_GT(a.pbe_errors.r_squared, 0.0);
}

TEST(CompareReport, PopulationBalancePrefactorIsDeterminedByAPlateauOfSixteenSnapshots) {
  // The synthetic plateau needs breakage in the balance, and 16 snapshots tell it from no
  // breakage (A = 1e-8) and from breakage that stops all growth (A = 10): neither end of the
  // search range lies inside the 95 % profile-likelihood band of A.
  const auto dir = test::unique_dir("pbe16");
  test::SyntheticRun s;
  test::write_synthetic_run(dir, s);
  CompareOptions o;
  o.pbe_max_classes = 60;
  const auto a = analyse_run(read_run_folder(dir), o);
  ASSERT_TRUE(a.pbe.ok) << a.pbe.message;
  EXPECT_EQ(a.pbe.message.find("not determined"), std::string::npos) << a.pbe.message;
}

// The population balance beside the DEM is the one the options name (the case's &reference
// group): equal binary daughters fragment a floc into two halves, not uniform sizes, so the
// fitted prefactor and the curve change, and the report names the models.
TEST(CompareReport, PopulationBalanceIsTheOneTheOptionsName) {
  const auto dir = test::unique_dir("pbe_reference");
  test::SyntheticRun s;
  s.snapshots = 8;
  test::write_synthetic_run(dir, s);
  CompareOptions o;
  o.pbe_max_classes = 60;
  const auto uniform = analyse_run(read_run_folder(dir), o);
  o.pbe_daughters.name = "equal_binary";
  const auto binary = analyse_run(read_run_folder(dir), o);
  ASSERT_TRUE(uniform.pbe.ok) << uniform.pbe.message;
  ASSERT_TRUE(binary.pbe.ok) << binary.pbe.message;
  EXPECT_NE(uniform.pbe.message.find("daughters uniform"), std::string::npos) << uniform.pbe.message;
  EXPECT_NE(binary.pbe.message.find("daughters equal_binary"), std::string::npos) << binary.pbe.message;
  EXPECT_NE(binary.pbe.fragmentation_prefactor, uniform.pbe.fragmentation_prefactor);
  // With equal binary daughters these 8 snapshots fit best with no breakage at all (the least
  // squares of the search's interior lie above the value at A = 1e-8): A is then only bounded.
  EXPECT_EQ(binary.pbe.fragmentation_prefactor, 1e-8);
  EXPECT_NE(binary.pbe.message.find("A is not determined from below"), std::string::npos) << binary.pbe.message;
  // a selection without a prefactor to fit is taken as given
  o.pbe_breakage.name = "none";
  const auto none = analyse_run(read_run_folder(dir), o);
  ASSERT_TRUE(none.pbe.ok) << none.pbe.message;
  EXPECT_NE(none.pbe.message.find("nothing fitted"), std::string::npos) << none.pbe.message;
  EXPECT_EQ(none.pbe.mean_radius_over_Rp.size(), none.time_s.size());
}

TEST(CompareReport, MissingRunFolderGivesExitCodeOneAndAMessage) {
  std::ostringstream log;
  EXPECT_EQ(run_compare("/nonexistent/afloc_run", "", log), 1);
  EXPECT_NE(log.str().find("does not exist"), std::string::npos) << log.str();
}

TEST(Sweep, ThreeVelocitiesGiveTheSweepTablesSortedByVelocity) {
  ::setenv("AFLOC_PLOT_SCRIPTS", AFLOC_SOURCE_DIR "/scripts/plots", 1);
  std::vector<std::string> dirs;
  const Real U[] = {1.0, 0.5, 0.75};
  for (int i = 0; i < 3; ++i) {
    const auto d = test::unique_dir("sweep" + std::to_string(i));
    test::SyntheticRun s;
    s.bulk_velocity_m_per_s = U[i];
    s.shear_rate_1_per_s = 1.5 * U[i] / 1.2e-4;
    s.equilibrium_radius_over_Rp = 8 - 3 * U[i];
    s.seed = 100 + i;
    test::write_synthetic_run(d, s);
    dirs.push_back(d);
  }
  const auto out = test::unique_dir("sweep_out");
  std::ostringstream log;
  ASSERT_EQ(run_sweep(dirs, out, log), 0) << log.str();
  const std::string csv = slurp(fs::path(out) / "sweep_summary.csv");
  const auto p05 = csv.find("\n0.5,"), p075 = csv.find("\n0.75,"), p1 = csv.find("\n1,");
  ASSERT_NE(p05, std::string::npos) << csv;
  EXPECT_LT(p05, p075);
  EXPECT_LT(p075, p1);
  if (!reference::python_with_matplotlib().empty())
    for (const char* f : {"fig08_mean_radius_by_velocity.png", "fig09_steady_lognormal_by_velocity.png",
                          "fig10_fractal_dimension_by_velocity.png", "fig11_chimmili_U0.5.png", "fig13_chimmili_U1.png"})
      EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f << "\n" << log.str();
  std::ostringstream log2;
  EXPECT_EQ(run_sweep({}, out, log2), 1);
}

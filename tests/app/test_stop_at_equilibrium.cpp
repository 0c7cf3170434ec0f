// &run stop_at_equilibrium (docs/analysis.md "Dynamic equilibrium"): the run tests the mean
// R_F/R_p of its time series with compare's test at the rows RunOutputs::equilibrium_check_due
// gives and ends once it has reached its plateau, with the reason and the time in the manifest;
// without the key it runs to end_time_s; a resumed run takes the same decision at the same time.
// The scene has no coalescence, so every floc is a single primary and R_F/R_p = 1 exactly: a
// plateau from the first row, which the first test (row 80) must find.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/case_definition.hpp"
#include "app/run_driver.hpp"
#include "app/run_outputs.hpp"
#include "io/case_schema.hpp"
#include "io/csv_reader.hpp"

namespace afloc::app {
namespace {

namespace fs = std::filesystem;

// 20 primaries in a prescribed flow, a row every 100 steps: 200 rows to the end time.
std::string scene(bool stop) {
  return std::string("&run end_time_s = 2e-6, stop_at_equilibrium = ") + (stop ? ".true." : ".false.") +
         R"( /
&domain length_m = 4e-5, width_m = 2e-5 /
&fluid bulk_velocity_m_per_s = 0.5 /
&particles count = 20 /
&contact /
&drag /
&output timeseries_interval_s = 1e-8 /
)";
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class StopAtEquilibrium : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("afloc_test_equilibrium_" + std::to_string(::getpid()));
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  // Runs the scene (or resumes `restart`), returns the exit status; the folder in *folder.
  int run(bool stop, const std::string& sub, std::string* folder, RunOptions o = {}) {
    o.output_directory = (root_ / sub).string();
    o.quiet = true;
    const io::Case c = o.restart_folder ? io::load_case(*o.restart_folder + "/case_resolved.nml", case_schema())
                                        : io::parse_case(scene(stop), "equilibrium.nml", case_schema());
    std::ostringstream log;
    const int status = run_case(c, o, log);
    *folder = last_run_folder();
    return status;
  }
  fs::path root_;
};

// The row count at which the first test falls, and its time (rows from t = 0 every 1e-8 s).
constexpr std::size_t kFirstCheckRows = 80;
constexpr double kFirstCheckTime_s = (kFirstCheckRows - 1) * 1e-8;

TEST(StopAtEquilibriumSchedule, TestsFromFourWindowsOfPointsThenEveryTwoPercent) {
  EXPECT_FALSE(RunOutputs::equilibrium_check_due(kFirstCheckRows - 1));
  EXPECT_TRUE(RunOutputs::equilibrium_check_due(kFirstCheckRows));
  EXPECT_FALSE(RunOutputs::equilibrium_check_due(kFirstCheckRows + 1));
  EXPECT_TRUE(RunOutputs::equilibrium_check_due(kFirstCheckRows + 10));
  // beyond 500 rows the spacing is rows / 50: the tests cost O(rows) over a run
  std::size_t due = 0, last = 0, widest = 0;
  for (std::size_t r = 1; r <= 100000; ++r) {
    if (!RunOutputs::equilibrium_check_due(r)) continue;
    if (last) widest = std::max(widest, r - last);
    last = r;
    ++due;
  }
  EXPECT_LT(due, 400u);
  EXPECT_LE(widest, 100000u / 50 + 1);
}

TEST_F(StopAtEquilibrium, RunAtItsPlateauStopsEarlyWithTheReasonInTheManifest) {
  std::string folder;
  ASSERT_EQ(run(true, "stop", &folder), 0);
  const io::CsvTable ts = io::read_csv(folder + "/timeseries.csv");
  ASSERT_EQ(ts.rows.size(), kFirstCheckRows);
  EXPECT_NEAR(ts.values("time_s").back(), kFirstCheckTime_s, 1e-12);
  const std::string m = read_text(folder + "/manifest.json");
  EXPECT_NE(m.find("\"status\": \"completed\""), std::string::npos) << m;
  EXPECT_NE(m.find("\"end_reason\": \"equilibrium reached at t = 7.9e-07 s: mean R_F/R_p plateau 1 +- 0 from t = 0 s"),
            std::string::npos)
      << m;
  const auto at = m.find("\"simulated_end_time_s\": ");
  ASSERT_NE(at, std::string::npos) << m;
  EXPECT_NEAR(std::stod(m.substr(at + 24)), kFirstCheckTime_s, 1e-15) << m;
}

TEST_F(StopAtEquilibrium, WithoutTheKeyTheRunGoesToItsEndTime) {
  std::string folder;
  ASSERT_EQ(run(false, "full", &folder), 0);
  const io::CsvTable ts = io::read_csv(folder + "/timeseries.csv");
  EXPECT_EQ(ts.rows.size(), 201u);
  EXPECT_NEAR(ts.values("time_s").back(), 2e-6, 1e-15);
  const std::string m = read_text(folder + "/manifest.json");
  EXPECT_NE(m.find("\"end_reason\": \"end time reached\""), std::string::npos) << m;
  const auto at = m.find("\"simulated_end_time_s\": ");
  ASSERT_NE(at, std::string::npos) << m;
  EXPECT_NEAR(std::stod(m.substr(at + 24)), 2e-6, 1e-15) << m;
}

TEST_F(StopAtEquilibrium, ResumedRunTakesTheSameDecisionAtTheSameTime) {
  std::string whole, split;
  ASSERT_EQ(run(true, "whole", &whole), 0);
  RunOptions first;
  first.stop_at_s = 4.05e-7;  // before the first test, between rows
  ASSERT_EQ(run(true, "split", &split, first), 2);
  RunOptions second;
  second.restart_folder = split;
  ASSERT_EQ(run(true, "split", &split, second), 0);
  const io::CsvTable a = io::read_csv(whole + "/timeseries.csv");
  const io::CsvTable b = io::read_csv(split + "/timeseries.csv");
  ASSERT_EQ(b.rows.size(), a.rows.size());
  EXPECT_EQ(b.values("time_s").back(), a.values("time_s").back());
  const auto reason = [](const std::string& m) {
    const auto at = m.find("\"end_reason\"");
    return at == std::string::npos ? std::string() : m.substr(at, m.find('\n', at) - at);
  };
  const std::string ra = reason(read_text(whole + "/manifest.json"));
  EXPECT_NE(ra.find("equilibrium reached"), std::string::npos) << ra;
  EXPECT_EQ(reason(read_text(split + "/manifest.json")), ra);
}

}  // namespace
}  // namespace afloc::app

// Ensembles of the tiny case (tests/ensemble/tiny_case.nml, about a second per member) through
// the command line, as a user runs them: a member rerun alone is bit for bit the member; a 2-rank
// MPI ensemble and a 2-process local one aggregate to identical files; an ensemble killed
// mid-run resumes (--restart) to the aggregate of the uninterrupted one; a killed member is
// reported with its reason while the others complete.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "analysis/compare_report.hpp"
#include "analysis/ensemble_folder.hpp"
#include "ensemble/member_seed.hpp"
#include "io/csv_reader.hpp"

extern char** environ;

namespace afloc::ensemble {
namespace {

namespace fs = std::filesystem;
const std::string kExe = AFLOC_EXE;
const std::string kCase = AFLOC_TINY_CASE;
const std::string kMpiexec = AFLOC_MPIEXEC;  // "" when CMake found no MPI

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class EnsembleRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("afloc_ensemble_test_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  // Runs a shell command line, output into dir_/<log>; returns the exit status.
  int shell(const std::string& command, const std::string& log) {
    const int st = std::system((command + " > " + dir_ + "/" + log + " 2>&1").c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  std::string ensemble(const std::string& options) const {
    return kExe + " ensemble " + kCase + " --no-plots " + options;
  }
  std::string dir_;
};

// Every aggregated CSV of a against b, byte for byte; returns how many were compared.
int expect_same_aggregates(const std::string& a, const std::string& b) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(a + "/aggregate")) {
    if (e.path().extension() != ".csv") continue;
    const std::string rel = fs::relative(e.path(), a).string();
    EXPECT_TRUE(fs::exists(b + "/" + rel)) << rel;
    EXPECT_EQ(read_text(e.path().string()), read_text(b + "/" + rel)) << rel;
    ++n;
  }
  return n;
}

// The time series of two runs, every column but the wall time, bit for bit.
void expect_same_series(const std::string& run_a, const std::string& run_b) {
  const io::CsvTable a = io::read_csv(run_a + "/timeseries.csv"), b = io::read_csv(run_b + "/timeseries.csv");
  ASSERT_EQ(a.columns, b.columns);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  const std::size_t wall = a.column("wall_time_s");
  for (std::size_t r = 0; r < a.rows.size(); ++r)
    for (std::size_t k = 0; k < a.columns.size(); ++k)
      if (k != wall && !(std::isnan(a.rows[r][k]) && std::isnan(b.rows[r][k])))
        EXPECT_EQ(a.rows[r][k], b.rows[r][k]) << a.columns[k] << " row " << r;
}

const char* kSweep = "--seeds 2 --set fluid.bulk_velocity_m_per_s=0.5,1.0";

TEST_F(EnsembleRun, MembersRerunAloneBitForBitAndAggregateTheirValues) {
  const std::string ens = dir_ + "/local";
  ASSERT_EQ(shell(ensemble(std::string(kSweep) + " --processes 2 --output " + ens), "local.log"), 0)
      << read_text(dir_ + "/local.log");
  const analysis::EnsembleIndex index = analysis::read_ensemble_index(ens);
  ASSERT_EQ(index.members.size(), 4u);
  const std::string manifest = read_text(ens + "/ensemble.json");
  for (const auto& m : index.members) {
    EXPECT_EQ(m.status, "completed");
    EXPECT_EQ(m.seed, member_seed(1, static_cast<std::uint64_t>(m.index)));  // default --ensemble-seed 1
    // the seed is in the member's own manifest (its resolved case) and in the ensemble's
    EXPECT_NE(read_text(ens + "/" + m.run_folder + "/manifest.json").find("seed = " + std::to_string(m.seed)),
              std::string::npos);
    EXPECT_NE(manifest.find("\"seed\": " + std::to_string(m.seed)), std::string::npos);
  }
  // Member 2 rerun alone from its case file.
  ASSERT_EQ(shell(kExe + " run " + ens + "/cases/m0002.nml --out " + dir_ + "/alone", "alone.log"), 0);
  const auto alone = fs::directory_iterator(dir_ + "/alone")->path().string();
  expect_same_series(ens + "/" + index.members[2].run_folder, alone);
  for (const auto& e : fs::directory_iterator(alone + "/psd"))
    EXPECT_EQ(read_text(e.path().string()),
              read_text(ens + "/" + index.members[2].run_folder + "/psd/" + e.path().filename().string()));
  // The aggregate of group 1 holds the mean of its two members, row by row.
  const io::CsvTable agg = io::read_csv(ens + "/aggregate/g01/timeseries.csv");
  const io::CsvTable m2 = io::read_csv(ens + "/" + index.members[2].run_folder + "/timeseries.csv");
  const io::CsvTable m3 = io::read_csv(ens + "/" + index.members[3].run_folder + "/timeseries.csv");
  const auto mean = agg.values("mean_floc_radius_over_Rp_mean");
  const auto a = m2.values("mean_floc_radius_over_Rp"), b = m3.values("mean_floc_radius_over_Rp");
  ASSERT_EQ(mean.size(), a.size());
  for (std::size_t r = 0; r < a.size(); ++r) EXPECT_DOUBLE_EQ(mean[r], (a[r] + b[r]) / 2);
  EXPECT_FALSE(agg.has_column("wall_time_s_mean"));

  // `compare` on the ensemble folder: per group, the band over seeds of the Eq 21 curve, whose
  // last point is the seed mean of the members' last-snapshot Eq 21 in measures.csv.
  analysis::CompareOptions no_plots;
  no_plots.make_plots = false;
  std::ostringstream compare_log;
  ASSERT_EQ(analysis::run_compare(ens, "", compare_log, no_plots), 0) << compare_log.str();
  const io::CsvTable bands = io::read_csv(ens + "/compare/g01/compare_bands.csv");
  const std::string measures = read_text(ens + "/aggregate/g01/measures.csv");
  const auto at = measures.find("last_psd_mean_radius_over_Rp,2,");
  ASSERT_NE(at, std::string::npos) << measures;
  const Real last_mean = std::strtod(measures.c_str() + at + std::string("last_psd_mean_radius_over_Rp,2,").size(), nullptr);
  EXPECT_DOUBLE_EQ(bands.values("radius_over_Rp_seed_mean").back(), last_mean);
  EXPECT_LT(bands.values("radius_over_Rp_lo95").back(), bands.values("radius_over_Rp_hi95").back());

  // `sweep` on the ensemble folder: one point per group (U = 0.5 and 1.0), two seeds each, bands.
  std::ostringstream sweep_log;
  ASSERT_EQ(analysis::run_sweep({ens}, dir_ + "/sweep", sweep_log), 0) << sweep_log.str();
  const io::CsvTable sweep = io::read_csv(dir_ + "/sweep/sweep_timeseries.csv");
  EXPECT_EQ(sweep.values("bulk_velocity_m_per_s").front(), 0.5);
  EXPECT_EQ(sweep.values("bulk_velocity_m_per_s").back(), 1.0);
  for (Real seeds : sweep.values("seeds")) EXPECT_EQ(seeds, 2);
  const auto lo = sweep.values("dem_mean_radius_over_Rp_lo95"), hi = sweep.values("dem_mean_radius_over_Rp_hi95");
  EXPECT_LT(lo.back(), hi.back());
}

TEST_F(EnsembleRun, MpiTwoRanksEqualsTwoLocalProcesses) {
  if (kMpiexec.empty()) GTEST_SKIP() << "built without MPI";
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  ASSERT_EQ(shell(ensemble(std::string(kSweep) + " --processes 2 --output " + dir_ + "/local"), "local.log"), 0);
  ASSERT_EQ(shell(kMpiexec + " -np 2 --oversubscribe " + ensemble(std::string(kSweep) + " --output " + dir_ + "/mpi"),
                  "mpi.log"),
            0)
      << read_text(dir_ + "/mpi.log");
  const std::string log = read_text(dir_ + "/mpi.log");
  EXPECT_NE(log.find("on rank 1"), std::string::npos) << "rank 1 ran members: " << log;
  EXPECT_NE(read_text(dir_ + "/mpi/ensemble.json").find("\"mode\": \"mpi\""), std::string::npos);
  EXPECT_EQ(expect_same_aggregates(dir_ + "/local", dir_ + "/mpi"), 7);  // groups.csv + 3 files x 2 groups
}

// Starts a command in a process group of its own (so the test can kill it with its children).
pid_t spawn_group(const std::vector<std::string>& args, const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  std::vector<std::string> storage = args;
  std::vector<char*> argv;
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, args[0].c_str(), &fa, &attr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  return pid;
}

// Polls (every 5 ms, up to 60 s) until pred() holds.
template <class Pred>
bool wait_for(Pred pred) {
  for (int i = 0; i < 12000; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST_F(EnsembleRun, KilledEnsembleResumesToTheUninterruptedAggregate) {
  const std::string whole = dir_ + "/whole", cut = dir_ + "/cut";
  ASSERT_EQ(shell(ensemble("--seeds 2 --processes 2 --output " + whole), "whole.log"), 0);
  const pid_t pid = spawn_group({kExe, "ensemble", kCase, "--no-plots", "--seeds", "2", "--processes", "2",
                                 "--output", cut},
                                dir_ + "/cut.log");
  // Kill everything (the ensemble and its members: a lost node) once a member has a checkpoint.
  const bool checkpointed = wait_for([&] {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(cut + "/members", ec))
      if (fs::exists(e.path() / "checkpoint.bin")) return true;
    return false;
  });
  ::kill(-pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(checkpointed) << read_text(dir_ + "/cut.log");
  ASSERT_TRUE(WIFSIGNALED(st));
  int unfinished = 0;
  for (const auto& e : fs::directory_iterator(cut + "/members"))
    unfinished += read_text((e.path() / "manifest.json").string()).find("\"completed\"") == std::string::npos;
  ASSERT_GT(unfinished, 0) << "the kill came after the members ended: nothing to resume";

  ASSERT_EQ(shell(kExe + " ensemble --restart " + cut + " --no-plots", "restart.log"), 0)
      << read_text(dir_ + "/restart.log");
  const std::string log = read_text(dir_ + "/restart.log");
  EXPECT_EQ(log.find(" 0 resumed from their checkpoints"), std::string::npos) << log;
  EXPECT_EQ(expect_same_aggregates(whole, cut), 4);  // groups.csv + 3 files of the one group
}

// A folder written by an older build: its case files have no line for a key added since. It
// resumes (the key takes its default), and a folder whose case was edited is still refused.
TEST_F(EnsembleRun, FolderOfAnOlderBuildResumesAndAnEditedOneIsRefused) {
  const std::string ens = dir_ + "/older";
  ASSERT_EQ(shell(ensemble("--seeds 1 --processes 1 --output " + ens), "first.log"), 0) << read_text(dir_ + "/first.log");
  auto drop_line = [](const std::string& path, const std::string& key) {
    std::string text = read_text(path);
    const std::size_t at = text.find("  " + key + " = ");
    ASSERT_NE(at, std::string::npos) << path;
    text.erase(at, text.find('\n', at) + 1 - at);
    std::ofstream(path) << text;
  };
  for (const auto& e : fs::directory_iterator(ens + "/cases")) drop_line(e.path().string(), "resort_interval_rebuilds");
  drop_line(ens + "/base_case.nml", "resort_interval_rebuilds");
  EXPECT_EQ(shell(kExe + " ensemble --restart " + ens + " --no-plots", "older.log"), 0) << read_text(dir_ + "/older.log");
  // a value changed in a member's case
  const std::string member = ens + "/cases/" + fs::directory_iterator(ens + "/cases")->path().filename().string();
  std::string text = read_text(member);
  text.replace(text.find("&particles"), 10, "&particles\n  resort_interval_rebuilds = 3");
  std::ofstream(member) << text;
  EXPECT_EQ(shell(kExe + " ensemble --restart " + ens + " --no-plots", "edited.log"), 1);
  EXPECT_NE(read_text(dir_ + "/edited.log").find("differs from the case the ensemble definition gives"), std::string::npos)
      << read_text(dir_ + "/edited.log");
}

TEST_F(EnsembleRun, SigtermStopsTheMembersWithCheckpointsAndRestartCompletes) {
  const std::string ens = dir_ + "/ens";
  const pid_t pid = spawn_group({kExe, "ensemble", kCase, "--no-plots", "--seeds", "2", "--processes", "2",
                                 "--output", ens},
                                dir_ + "/ens.log");
  ASSERT_TRUE(wait_for([&] {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(ens + "/members", ec))
      if (fs::exists(e.path() / "checkpoint.bin")) return true;
    return false;
  }));
  ::kill(pid, SIGTERM);  // the ensemble only: it passes the stop on to its members
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 2) << read_text(dir_ + "/ens.log");
  const analysis::EnsembleIndex index = analysis::read_ensemble_index(ens);
  // Every member not completed is interrupted, none failed: also one that the stop reached
  // before it had installed its handler (just started: ended by the SIGTERM itself, with no
  // checkpoint), which the restart starts afresh.
  int interrupted = 0, with_checkpoint = 0;
  for (const auto& m : index.members) {
    EXPECT_NE(m.status, "failed") << m.name() << ": " << m.reason;
    if (m.status != "interrupted") continue;
    ++interrupted;
    with_checkpoint += !m.run_folder.empty() && fs::exists(ens + "/" + m.run_folder + "/checkpoint.bin");
  }
  ASSERT_GT(interrupted, 0) << read_text(dir_ + "/ens.log");
  EXPECT_NE(read_text(dir_ + "/ens.log").find("resume with: asphaltene-floc ensemble --restart"), std::string::npos);
  ASSERT_EQ(shell(kExe + " ensemble --restart " + ens + " --no-plots", "restart.log"), 0);
  EXPECT_NE(read_text(dir_ + "/restart.log").find(std::to_string(with_checkpoint) + " resumed from their checkpoints"),
            std::string::npos) << read_text(dir_ + "/restart.log");
  for (const auto& m : analysis::read_ensemble_index(ens).members) EXPECT_EQ(m.status, "completed");
}

TEST_F(EnsembleRun, KilledMemberIsReportedAndTheOthersComplete) {
  const std::string ens = dir_ + "/ens";
  const pid_t pid = spawn_group({kExe, "ensemble", kCase, "--no-plots", "--seeds", "3", "--processes", "1",
                                 "--output", ens},
                                dir_ + "/ens.log");
  // Member 0's process id, from the ensemble's manifest while it runs.
  long member_pid = 0;
  wait_for([&] {
    const std::string j = read_text(ens + "/ensemble.json");
    const auto line = j.find("{\"member\": 0,");
    if (line == std::string::npos) return false;
    const auto p = j.find("\"pid\": ", line);
    if (p == std::string::npos || p > j.find('\n', line)) return false;
    member_pid = std::atol(j.c_str() + p + 7);
    return member_pid > 0;
  });
  ASSERT_GT(member_pid, 0);
  ::kill(static_cast<pid_t>(member_pid), SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 3) << "a failed member makes the ensemble exit with 3";
  const analysis::EnsembleIndex index = analysis::read_ensemble_index(ens);
  EXPECT_EQ(index.members[0].status, "failed");
  EXPECT_EQ(index.members[0].reason.rfind("killed by signal 9", 0), 0u) << index.members[0].reason;
  EXPECT_EQ(index.members[1].status, "completed");
  EXPECT_EQ(index.members[2].status, "completed");
  EXPECT_NE(read_text(dir_ + "/ens.log").find("member m0000 failed: killed by signal 9"), std::string::npos);
  EXPECT_NE(read_text(ens + "/aggregate/g00/measures.csv").find("final_floc_count,2,"), std::string::npos)
      << "the two completed members are aggregated";
  // --restart runs the failed member again and leaves the others as they are.
  ASSERT_EQ(shell(kExe + " ensemble --restart " + ens + " --no-plots", "restart.log"), 0);
  EXPECT_NE(read_text(dir_ + "/restart.log").find("2 members completed (kept)"), std::string::npos);
  EXPECT_NE(read_text(ens + "/aggregate/g00/measures.csv").find("final_floc_count,3,"), std::string::npos);
}

}  // namespace
}  // namespace afloc::ensemble

// Failures of a run and requests it refuses (issue 14): input errors before anything is
// written; once the run has started every failure closes the manifest with its status and
// reason, writes what can be written and returns its exit code; restarts refuse checkpoints of
// another case, corrupt indices and end times already passed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/case_definition.hpp"
#include "app/checkpoint.hpp"
#include "app/run_driver.hpp"
#include "app/scene_setup.hpp"
#include "core/error.hpp"
#include "io/binary_archive.hpp"
#include "io/case_schema.hpp"
#include "io/csv_reader.hpp"

namespace afloc::app {
namespace {

namespace fs = std::filesystem;

// 40 primaries in a prescribed flow: a few milliseconds per 10^3 steps.
const char* kBase = R"(&run end_time_s = 3e-7 /
&domain length_m = 4e-5, width_m = 2e-5 /
&fluid bulk_velocity_m_per_s = 0.5 /
&particles count = 40 /
&contact /
EXTRA
)";

std::string scene(const std::string& extra) {
  std::string s = kBase;
  s.replace(s.find("EXTRA"), 5, extra);
  return s;
}

io::Case parse(const std::string& text) { return io::parse_case(text, "failure.nml", case_schema()); }

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

class RunFailures : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("afloc_test_failures_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Runs a case (or restarts a folder) quietly; log and diagnostics kept for the assertions.
  int run(const io::Case& c, RunOptions o) {
    o.output_directory = root_.string();
    o.quiet = true;
    log_.str("");
    diagnostics_.str("");
    o.diagnostics = &diagnostics_;
    return run_case(c, o, log_);
  }
  int run_text(const std::string& text, RunOptions o = {}) { return run(parse(text), std::move(o)); }
  int restart(const std::string& folder, RunOptions o = {}) {
    o.restart_folder = folder;
    return run(io::load_case(folder + "/case_resolved.nml", case_schema()), std::move(o));
  }
  // A run stopped (checkpoint written) at t = 1e-7 s; returns its folder.
  std::string stopped_run(const std::string& extra = "") {
    RunOptions o;
    o.stop_at_s = 1e-7;
    EXPECT_EQ(run_text(scene(extra), o), exit_code::stopped) << log_.str() << diagnostics_.str();
    return last_run_folder();
  }
  std::string manifest() const { return read_text(last_run_folder() + "/manifest.json"); }
  bool no_run_folder() const { return !fs::exists(root_) || fs::is_empty(root_); }

  fs::path root_;
  std::ostringstream log_, diagnostics_;
};

// ---- failures during the run -----------------------------------------------------------------

TEST_F(RunFailures, DivergingDragIsANumericalFailureOnStderr) {
  // Stokes drag relaxes a primary in rho_p D^2 / (18 mu) = 7e-14 s, far below the 1e-10 s step:
  // the explicit update diverges. It used to end in std::length_error from the contact search.
  // The uniform step: the multi-rate integrator's free flights are exact for this drag, so the
  // same case runs there (a body on fine steps would diverge like this one).
  std::string text = scene("&drag model = 'stokes' /\n");
  text.replace(text.find("&fluid "), 7, "&fluid viscosity_Pa_s = 10.0, ");
  text.replace(text.find("count = 40"), 10, "count = 40, integrator = 'uniform'");
  const int status = run_text(text);
  EXPECT_EQ(status, exit_code::numerical) << log_.str();
  EXPECT_TRUE(contains(diagnostics_.str(), "numerical failure")) << diagnostics_.str();
  EXPECT_FALSE(contains(log_.str(), "numerical failure:")) << "the diagnosis belongs on stderr: " << log_.str();
  EXPECT_TRUE(contains(manifest(), "\"status\": \"failed: numerical failure")) << manifest();
  EXPECT_FALSE(fs::exists(last_run_folder() + "/checkpoint.bin")) << "no checkpoint of a diverged state";
}

TEST_F(RunFailures, HugeInitialVelocityIsANumericalFailure) {
  // Viscous enough to stay laminar (Re < 2300) at 5e4 m/s: primaries jump ten diameters a step
  // (uniform), or a hundred periods a macro step (multi-rate, which used to end in an internal
  // error from the contact search sized to the flight).
  for (const std::string integrator : {"uniform", "multirate"}) {
    SCOPED_TRACE(integrator);
    std::string text = scene("");
    text.replace(text.find("bulk_velocity_m_per_s = 0.5"), 27, "bulk_velocity_m_per_s = 5e4, viscosity_Pa_s = 1.0");
    text.replace(text.find("count = 40"), 10, "count = 40, integrator = '" + integrator + "'");
    const int status = run_text(text);
    EXPECT_EQ(status, exit_code::numerical) << log_.str() << diagnostics_.str();
    EXPECT_TRUE(contains(manifest(), "failed: numerical failure")) << manifest();
    fs::remove_all(root_);
  }
}

TEST_F(RunFailures, FailedWriteClosesTheManifestWritesACheckpointAndResumes) {
  const std::string folder = stopped_run("&output timeseries_interval_s = 1e-7, psd_interval_s = 1e-7 /\n");
  // The PSD folder replaced by a file: the next PSD write fails (root ignores permissions, not this).
  fs::remove_all(folder + "/psd");
  std::ofstream(folder + "/psd") << "in the way\n";
  RunOptions o;
  o.end_time_s = 3e-7;
  EXPECT_EQ(restart(folder, o), exit_code::io) << log_.str() << diagnostics_.str();
  EXPECT_TRUE(contains(diagnostics_.str(), "I/O failure")) << diagnostics_.str();
  EXPECT_TRUE(contains(manifest(), "\"status\": \"failed: I/O failure")) << manifest();
  EXPECT_TRUE(contains(manifest(), "checkpoint written at t = 2e-07 s")) << manifest();
  // with the folder back, the run resumes from that checkpoint and completes
  fs::remove(folder + "/psd");
  fs::create_directory(folder + "/psd");
  EXPECT_EQ(restart(folder, o), exit_code::ok) << log_.str() << diagnostics_.str();
  EXPECT_TRUE(contains(log_.str(), "at t = 2e-07 s")) << log_.str();
  const io::CsvTable t = io::read_csv(folder + "/timeseries.csv");
  EXPECT_EQ(t.values("time_s").back(), 3e-7);
}

// ---- requests refused before anything is written ----------------------------------------------

void expect_refused_at(const io::CaseError& e, const std::string& group, const std::string& key,
                       const std::string& words) {
  ASSERT_EQ(e.diagnostics().size(), 1u) << e.what();
  EXPECT_EQ(e.diagnostics()[0].group, group) << e.what();
  EXPECT_EQ(e.diagnostics()[0].key, key) << e.what();
  EXPECT_TRUE(contains(e.what(), words)) << e.what();
}

TEST_F(RunFailures, OutputIntervalBelowTheTimeStepIsRefused) {
  try {
    run_text(scene("&output timeseries_interval_s = 1e-12 /\n"));
    FAIL() << "accepted";
  } catch (const io::CaseError& e) {
    expect_refused_at(e, "output", "timeseries_interval_s", "shorter than the particle time step");
  }
  EXPECT_TRUE(no_run_folder());
}

TEST_F(RunFailures, OutputVolumeIsBounded) {
  RunOptions o;
  o.end_time_s = 1e-2;
  try {
    run_text(scene("&output timeseries_interval_s = 1e-9 /\n"), o);  // 10^7 rows
    FAIL() << "accepted";
  } catch (const io::CaseError& e) {
    expect_refused_at(e, "output", "timeseries_interval_s", "more than the 1e+06");
  }
  try {
    run_text(scene("&output snapshot_interval_s = 1e-7 /\n"), o);  // 10^5 snapshots
    FAIL() << "accepted";
  } catch (const io::CaseError& e) {
    expect_refused_at(e, "output", "snapshot_interval_s", "more than the 10000");
  }
  EXPECT_TRUE(no_run_folder());
}

TEST_F(RunFailures, HugeProgressIntervalIsRefused) {
  std::string text = scene("");
  text.replace(text.find("end_time_s = 3e-7"), 17, "end_time_s = 3e-7, progress_interval_s = 1e300");
  try {
    run_text(text);
    FAIL() << "accepted";
  } catch (const io::CaseError& e) {
    expect_refused_at(e, "run", "progress_interval_s", "at most");
  }
}

TEST_F(RunFailures, NonFiniteEndTimeIsRefused) {
  RunOptions o;
  o.end_time_s = INFINITY;
  EXPECT_THROW(run_text(scene(""), o), InputError);
  EXPECT_TRUE(no_run_folder());
}

TEST(CaseRefusals, StepAboveTheSpringStabilityLimitIsRefusedWithOneStepPerContact) {
  // t_c = 2.0e-9 s admits 1.5e-9 s at one step per contact; 2 sqrt(m_eff/k_n) = 1.25e-9 s.
  const std::string text = "&run end_time_s = 1e-6 /\n&domain /\n&fluid /\n"
                           "&particles count = 10, time_step_s = 1.5e-9 /\n&contact min_steps_per_contact = 1 /\n";
  try {
    (void)build_scene(parse(text));
    FAIL() << "accepted";
  } catch (const io::CaseError& e) {
    expect_refused_at(e, "particles", "time_step_s", "stability limit");
  }
}

TEST(CaseRefusals, TooLargeParticleStepIsReportedAgainstTheParticleStep) {
  const std::string text = "&run end_time_s = 1e-6 /\n&domain /\n&fluid /\n"
                           "&particles count = 10, time_step_s = 1e-6 /\n&contact /\n&coupling /\n";
  try {
    (void)build_scene(parse(text));
    FAIL() << "accepted";
  } catch (const io::CaseError& e) {
    ASSERT_FALSE(e.diagnostics().empty());
    EXPECT_EQ(e.diagnostics()[0].group, "particles") << e.what();
    EXPECT_EQ(e.diagnostics()[0].key, "time_step_s") << e.what();
  }
}

// Soft springs (k_n = 0.8 N/m: t_c = 6.6e-8 s) admit a particle step of 5e-9 s, longer than the
// default shortest sub-step (1e-9 s) of the multi-rate integrator.
const char* kSoftSpringsMultirate = "&run end_time_s = 1e-6 /\n&domain length_m = 4e-5, width_m = 2e-5 /\n"
                                    "&fluid /\n&particles count = 10, integrator = 'multirate', "
                                    "time_step_s = 5e-9 EXTRA /\n&contact spring_constant_N_per_m = 0.8 /\n";

TEST(CaseRefusals, MultirateStepsNotGivenFollowALongerParticleStep) {
  std::string text = kSoftSpringsMultirate;
  text.replace(text.find("EXTRA"), 5, "");
  const Scene scene = build_scene(parse(text));
  EXPECT_EQ(scene.dem->parameters().multirate.shortest_sub_step_s, 5e-9);
  EXPECT_EQ(scene.dem->parameters().multirate.macro_step_s, 1e-7);
}

TEST(CaseRefusals, AGivenSubStepShorterThanTheParticleStepIsRefusedAgainstItself) {
  std::string text = kSoftSpringsMultirate;
  text.replace(text.find("EXTRA"), 5, ", shortest_sub_step_s = 1e-9");
  try {
    (void)build_scene(parse(text));
    FAIL() << "accepted";
  } catch (const io::CaseError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u) << e.what();
    EXPECT_EQ(e.diagnostics()[0].key, "shortest_sub_step_s") << e.what();
  }
}

// ---- restarts -------------------------------------------------------------------------------

TEST_F(RunFailures, CheckpointOfAnotherCaseIsRefusedNamingTheDifference) {
  const std::string a = stopped_run();
  const std::string b = stopped_run();
  ASSERT_NE(a, b);
  // b's case differs from a's in one value; the primary count is the same
  std::string text = read_text(b + "/case_resolved.nml");
  const std::size_t at = text.find("spring_constant_N_per_m = 800.0");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 31, "spring_constant_N_per_m = 900.0");
  std::ofstream(b + "/case_resolved.nml") << text;
  try {
    restart(b);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "written by another case")) << e.what();
    EXPECT_TRUE(contains(e.what(), "`&contact spring_constant_N_per_m` is 800.0 in the checkpoint, 900.0 in this case"))
        << e.what();
  }
  // the end time alone may change
  text = read_text(a + "/case_resolved.nml");
  text.replace(text.find("end_time_s = 3e-07"), 18, "end_time_s = 2e-07");
  std::ofstream(a + "/case_resolved.nml") << text;
  EXPECT_EQ(restart(a), exit_code::ok) << log_.str() << diagnostics_.str();
}

// Rewrites one section of a checkpoint through `edit` (the CRC is recomputed: only the
// contents are wrong).
template <class Edit>
void rewrite_section(const std::string& folder, const std::string& name, Edit edit) {
  const std::string path = checkpoint_path(folder);
  const io::BinaryArchive a = io::BinaryArchive::parse(read_text(path), path);
  io::BinaryArchive b;
  for (const std::string& n : a.names()) {
    if (n != name) {
      b.add_payload(n, a.payload(n));
      continue;
    }
    io::SectionWriter w;
    auto r = a.section(n);
    edit(r, w);
    b.add(n, w);
  }
  std::ofstream(path, std::ios::binary) << b.serialise();
}

// A checkpoint written before a key existed (its case text lacks the key's line) is refused
// naming that key, not the line that happens to follow it.
TEST_F(RunFailures, CheckpointWithoutAKeyOfThisBuildNamesTheKey) {
  const std::string folder = stopped_run();
  rewrite_section(folder, "case", [](io::SectionReader& r, io::SectionWriter& w) {
    (void)r.get<std::uint64_t>();
    std::string text = r.get_string();
    const std::string line = "&particles resort_interval_rebuilds = 16\n";
    const std::size_t at = text.find(line);
    ASSERT_NE(at, std::string::npos) << text;
    text.erase(at, line.size());
    std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64, the fingerprint the checkpoint keeps
    for (const char c : text) {
      h ^= static_cast<unsigned char>(c);
      h *= 0x100000001b3ull;
    }
    w.put(h);
    w.put_string(text);
  });
  try {
    restart(folder);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "this case has `&particles resort_interval_rebuilds = 16`, which the checkpoint does not"))
        << e.what();
    EXPECT_FALSE(contains(e.what(), "seed")) << e.what();
  }
}

// The same checkpoint resumes when the restart case leaves the key out too (a run folder of an
// older build: its case_resolved.nml has no line for the key): the key takes this build's
// default, which keeps the older behaviour. The resumed run must equal an uninterrupted one.
TEST_F(RunFailures, CheckpointOfAnOlderBuildResumesWithAnAddedKeyAtItsDefault) {
  const std::string folder = stopped_run();
  const std::string key_line = "&particles resort_interval_rebuilds = 16\n";
  rewrite_section(folder, "case", [&](io::SectionReader& r, io::SectionWriter& w) {
    (void)r.get<std::uint64_t>();
    std::string text = r.get_string();
    const std::size_t at = text.find(key_line);
    ASSERT_NE(at, std::string::npos) << text;
    text.erase(at, key_line.size());
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const char c : text) {
      h ^= static_cast<unsigned char>(c);
      h *= 0x100000001b3ull;
    }
    w.put(h);
    w.put_string(text);
  });
  std::string resolved = read_text(folder + "/case_resolved.nml");
  const std::size_t at = resolved.find("  resort_interval_rebuilds = ");
  ASSERT_NE(at, std::string::npos) << resolved;
  resolved.erase(at, resolved.find('\n', at) + 1 - at);
  std::ofstream(folder + "/case_resolved.nml") << resolved;
  RunOptions o;
  o.end_time_s = 3e-7;
  ASSERT_EQ(restart(folder, o), exit_code::ok) << log_.str() << diagnostics_.str();
  // the reference: the same case run through to 3e-7 s without a stop
  RunOptions whole;
  whole.end_time_s = 3e-7;
  ASSERT_EQ(run_text(scene(""), whole), exit_code::ok) << log_.str() << diagnostics_.str();
  const std::string reference = last_run_folder();
  ASSERT_NE(reference, folder);
  const io::CsvTable resumed = io::read_csv(folder + "/timeseries.csv");
  const io::CsvTable through = io::read_csv(reference + "/timeseries.csv");
  ASSERT_EQ(resumed.values("time_s"), through.values("time_s"));
  EXPECT_EQ(resumed.values("kinetic_energy_J"), through.values("kinetic_energy_J"));
  EXPECT_EQ(resumed.values("collisions_total"), through.values("collisions_total"));
  // a value the checkpoint does not record is still refused once the case gives it
  std::ofstream(folder + "/case_resolved.nml")
      << resolved.replace(resolved.find("&particles"), 10, "&particles\n  resort_interval_rebuilds = 8");
  try {
    restart(folder, o);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "this case has `&particles resort_interval_rebuilds = 8`")) << e.what();
  }
}

// A branch (run CASE --from RUN): a new folder that continues RUN's state with this case. With
// the same case it continues exactly as a restart would; with another value it runs and the
// log names the difference; the source folder is left as it was.
TEST_F(RunFailures, BranchContinuesTheStateInANewFolderAndLeavesTheSourceAlone) {
  const std::string rows = "&output timeseries_interval_s = 5e-8 /\n";
  const std::string source = stopped_run(rows);
  const std::string checkpoint_before = read_text(checkpoint_path(source));
  const std::string series_before = read_text(source + "/timeseries.csv");
  RunOptions o;
  o.end_time_s = 3e-7;
  o.branch_from = source;
  ASSERT_EQ(run_text(scene(rows), o), exit_code::ok) << log_.str() << diagnostics_.str();
  const std::string same = last_run_folder();
  ASSERT_NE(same, source);
  EXPECT_TRUE(contains(log_.str(), "branched from " + source + " at t = 1e-07 s")) << log_.str();
  EXPECT_TRUE(contains(log_.str(), "differs from the source's in: nothing")) << log_.str();
  // the reference: the same case run through without a stop
  RunOptions whole;
  whole.end_time_s = 3e-7;
  ASSERT_EQ(run_text(scene(rows), whole), exit_code::ok) << log_.str() << diagnostics_.str();
  const io::CsvTable through = io::read_csv(last_run_folder() + "/timeseries.csv");
  const io::CsvTable branched = io::read_csv(same + "/timeseries.csv");
  // the branch's series is the source's history up to the checkpoint, then its own rows: the
  // uninterrupted run's, bit for bit
  EXPECT_EQ(branched.values("time_s"), through.values("time_s"));
  EXPECT_EQ(branched.values("kinetic_energy_J"), through.values("kinetic_energy_J"));
  EXPECT_EQ(branched.values("collisions_total"), through.values("collisions_total"));
  // another value of a numerical key: it runs, and the log says what differs
  o.end_time_s = 2e-7;
  ASSERT_EQ(run_text(scene("&output timeseries_interval_s = 2.5e-8 /\n"), o), exit_code::ok)
      << log_.str() << diagnostics_.str();
  EXPECT_TRUE(contains(log_.str(), "`&output timeseries_interval_s`")) << log_.str();
  EXPECT_EQ(io::read_csv(last_run_folder() + "/timeseries.csv").values("time_s"),
            (std::vector<Real>{0, 5e-8, 1e-7, 1.25e-7, 1.5e-7, 1.75e-7, 2e-7}));
  // the source is untouched
  EXPECT_EQ(read_text(checkpoint_path(source)), checkpoint_before);
  EXPECT_EQ(read_text(source + "/timeseries.csv"), series_before);
}

// A branch whose case the checkpoint cannot serve (a module the source did not have) is
// refused before its folder is created.
TEST_F(RunFailures, BranchThatTheCheckpointCannotServeLeavesNoFolder) {
  const std::string source = stopped_run();
  const auto folders = [&] {
    std::size_t n = 0;
    for (const auto& entry : fs::directory_iterator(root_)) n += entry.is_directory() ? 1 : 0;
    return n;
  };
  const std::size_t before = folders();
  RunOptions o;
  o.end_time_s = 3e-7;
  o.branch_from = source;
  try {
    run_text(scene("&coalescence /\n"), o);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "coalescence")) << e.what();
  }
  EXPECT_EQ(folders(), before);
  // and a branch that would end before its start
  o.end_time_s = 5e-8;
  try {
    run_text(scene(""), o);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "nothing to run")) << e.what();
  }
  EXPECT_EQ(folders(), before);
}

TEST_F(RunFailures, CheckpointWithAnIndexOutOfRangeIsRefused) {
  const std::string folder = stopped_run();
  fs::copy_file(checkpoint_path(folder), folder + "/good.bin");
  // primaries: the real arrays of the store's field list, then the owning body of each primary
  int real_arrays = 0;
  dem::PrimaryStore{}.for_each_real_array([&](auto&) { ++real_arrays; });
  rewrite_section(folder, "primaries", [real_arrays](io::SectionReader& r, io::SectionWriter& w) {
    for (int k = 0; k < real_arrays; ++k) w.put_vector(r.get_vector<Real>());
    auto body = r.get_vector<dem::Index>();
    body[3] = 1000000;
    w.put_vector(body);
    w.put_vector(r.get_vector<dem::Index>());
    w.put_vector(r.get_vector<std::uint8_t>());
  });
  try {
    restart(folder);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "primary 3 belongs to no body")) << e.what();
  }
  // a body list that loops back on itself
  fs::copy_file(folder + "/good.bin", checkpoint_path(folder), fs::copy_options::overwrite_existing);
  rewrite_section(folder, "primaries", [real_arrays](io::SectionReader& r, io::SectionWriter& w) {
    for (int k = 0; k < real_arrays; ++k) w.put_vector(r.get_vector<Real>());
    w.put_vector(r.get_vector<dem::Index>());
    auto next = r.get_vector<dem::Index>();
    next[5] = 5;
    w.put_vector(next);
    w.put_vector(r.get_vector<std::uint8_t>());
  });
  try {
    restart(folder);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "longer than its count")) << e.what();
  }
  // a boundary contact list naming a primary that does not exist
  fs::copy_file(folder + "/good.bin", checkpoint_path(folder), fs::copy_options::overwrite_existing);
  rewrite_section(folder, "contacts", [](io::SectionReader& r, io::SectionWriter& w) {
    for (int k = 0; k < 2; ++k) w.put_vector(r.get_vector<dem::Index>());
    w.put_vector(r.get_vector<Real>());
    w.put_vector(r.get_vector<std::uint8_t>());
    w.put_vector(r.get_vector<Real>());  // the contacts' force memory (ContactMemory)
    auto lower = r.get_vector<dem::Index>();
    lower.push_back(-7);
    w.put_vector(lower);
    w.put_vector(r.get_vector<dem::Index>());
    w.put(r.get<std::uint64_t>());
    w.put_vector(r.get_vector<dem::Index>());
    w.put(r.get<std::uint8_t>());
  });
  try {
    restart(folder);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "boundary contact list")) << e.what();
  }
  // the intact checkpoint still restarts
  fs::copy_file(folder + "/good.bin", checkpoint_path(folder), fs::copy_options::overwrite_existing);
  EXPECT_EQ(restart(folder), exit_code::ok) << log_.str() << diagnostics_.str();
}

// Every section of a checkpoint is read by someone and read to its end: a section nothing
// reads (another version's), or a DEM section longer than its layout, is refused by name.
TEST_F(RunFailures, CheckpointWithASectionNothingReadsIsRefused) {
  const std::string folder = stopped_run();
  const std::string path = checkpoint_path(folder);
  const std::string good = read_text(path);
  {
    io::BinaryArchive a = io::BinaryArchive::parse(good, path);
    io::SectionWriter w;
    w.put<std::uint64_t>(7);
    a.add("thermostat", w);
    std::ofstream(path, std::ios::binary) << a.serialise();
  }
  try {
    restart(folder);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "section 'thermostat' that nothing in this build reads")) << e.what();
  }
  std::ofstream(path, std::ios::binary) << good;
  rewrite_section(folder, "bodies", [](io::SectionReader& r, io::SectionWriter& w) {
    while (r.remaining() > 0) w.put(r.get<std::uint8_t>());
    w.put<std::uint8_t>(0);
  });
  try {
    restart(folder);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "section 'bodies' is longer than its contents")) << e.what();
  }
  std::ofstream(path, std::ios::binary) << good;
  EXPECT_EQ(restart(folder), exit_code::ok) << log_.str() << diagnostics_.str();
}

TEST_F(RunFailures, RestartWithAnEndTimeAlreadyPassedSaysSo) {
  const std::string folder = stopped_run();
  RunOptions o;
  o.end_time_s = 0.5e-7;
  try {
    restart(folder, o);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "nothing to run")) << e.what();
    EXPECT_TRUE(contains(e.what(), "t = 1e-07 s")) << e.what();
  }
  EXPECT_TRUE(contains(manifest(), "\"status\": \"interrupted\"")) << "the refused restart changed nothing";
}

TEST_F(RunFailures, TemporariesOfAKilledCheckpointWriteAreRemovedOnRestart) {
  const std::string folder = stopped_run();
  const std::string leftover = checkpoint_path(folder) + ".tmp.4242.0";
  std::ofstream(leftover) << "half a checkpoint";
  EXPECT_EQ(restart(folder), exit_code::ok) << log_.str() << diagnostics_.str();
  EXPECT_FALSE(fs::exists(leftover));
}

}  // namespace
}  // namespace afloc::app

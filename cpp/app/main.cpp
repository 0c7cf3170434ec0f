// asphaltene-floc: command-line driver.
//   asphaltene-floc run [CASE] [--out DIR] [--end-time SECONDS] [--threads N]
//   asphaltene-floc run --restart RUN [--end-time SECONDS] [--threads N]
//   asphaltene-floc run CASE --from RUN [--out DIR] [--end-time SECONDS] [--threads N]
//   asphaltene-floc check [CASE]
//   asphaltene-floc compare RUN [--out DIR]
//   asphaltene-floc sweep RUN... [--out DIR]
//   asphaltene-floc ensemble CASE --seeds N [--set group.key=v1,v2]... (docs/ensembles.md)
//   asphaltene-floc verify flow|reference [--out DIR]
//   asphaltene-floc keys
// Exit codes (app/run_driver.hpp exit_code): 0 success, 1 bad input or usage, 2 stopped by a
// signal, 3 numerical failure, 4 internal error, 5 I/O failure.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "analysis/compare_report.hpp"
#include "app/case_config.hpp"
#include "app/case_definition.hpp"
#include "app/run_driver.hpp"
#include "app/scene_setup.hpp"
#include "core/error.hpp"
#include "ensemble/ensemble_command.hpp"
#include "flow/verify_flow.hpp"
#include "io/build_info.hpp"
#include "io/case_schema.hpp"
#include "reference/work_precision.hpp"

namespace {

using namespace afloc;

constexpr const char* kUsage = R"(asphaltene-floc: DEM-CFD simulation of asphaltene flocculation in a 2D shear flow

usage:
  asphaltene-floc run [CASE] [--out DIR] [--end-time SECONDS] [--threads N]
      run a case file (namelist); without CASE, the built-in default case; --threads
      overrides &run threads (0: every core; the results are the same for any count)
  asphaltene-floc run --restart RUN [--end-time SECONDS] [--threads N]
      resume a stopped run from its checkpoint (SIGINT / SIGTERM write one)
  asphaltene-floc run CASE --from RUN [--out DIR] [--end-time SECONDS] [--threads N]
      a branch: a new run of CASE from the state in RUN's checkpoint (CASE may change
      parameters; the differences are printed)
  asphaltene-floc check [CASE]
      validate a case and print it resolved (every default filled in, with units)
  asphaltene-floc keys
      list every group and key of a case file with type, unit, default and range
  asphaltene-floc compare RUN [--out DIR]
      compare a run with the Chimmili model and the population balance (report in RUN/compare)
  asphaltene-floc sweep RUN... [--out DIR]
      velocity sweep over several runs (Figures 8-10); a RUN may be an ensemble folder
  asphaltene-floc ensemble [CASE] --seeds N [--set group.key=v1,v2,...]... [--processes P]
                  [--ensemble-seed S] [--output DIR] [--no-plots]
  asphaltene-floc ensemble --restart DIR [--processes P]
      seeds x swept values as parallel runs (local processes, or MPI ranks under mpirun),
      aggregated with 95 % bands (docs/ensembles.md)
  asphaltene-floc verify flow|reference [--out DIR]
      error-against-run-time reports of the flow solver and of the reference models
  asphaltene-floc --version

exit codes: 0 success, 1 bad input or usage, 2 stopped by a signal, 3 numerical failure,
  4 internal error, 5 I/O failure (a file that cannot be read or written)
)";

struct Arguments {
  std::vector<std::string> positional;
  std::optional<std::string> out;
  std::optional<Real> end_time;
  std::optional<std::string> restart;
  std::optional<std::string> from;
  std::optional<int> threads;
};

Arguments parse_arguments(int argc, char** argv, int first) {
  Arguments a;
  for (int k = first; k < argc; ++k) {
    const std::string arg = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw InputError("option " + arg + " needs a value");
      return argv[++k];
    };
    if (arg == "--out") {
      a.out = value();
    } else if (arg == "--restart") {
      a.restart = value();
    } else if (arg == "--from") {
      a.from = value();
    } else if (arg == "--end-time") {
      const std::string v = value();
      char* end = nullptr;
      const Real t = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(t > 0) || !std::isfinite(t)) {
        throw InputError("--end-time expects a positive, finite time in seconds, got '" + v + "'" +
                         (end != v.c_str() && *end == '\0' && t > 0 ? " (beyond double precision)" : ""));
      }
      a.end_time = t;
    } else if (arg == "--threads") {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != '\0' || n < 0 || n > 1024) {
        throw InputError("--threads expects a whole number from 0 (every core) to 1024, got '" + v + "'");
      }
      a.threads = static_cast<int>(n);
    } else if (arg.rfind("--", 0) == 0) {
      throw InputError("unknown option '" + arg + "' (see asphaltene-floc --help)");
    } else {
      a.positional.push_back(arg);
    }
  }
  return a;
}

// compare's population balance from the &reference group of the run's case (a run folder's
// case_resolved.nml, an ensemble folder's base_case.nml); its defaults when neither exists.
analysis::CompareOptions compare_options_of(const std::string& folder) {
  analysis::CompareOptions o;  // its defaults are the schema's (tests/app)
  for (const char* name : {"case_resolved.nml", "base_case.nml"}) {
    const std::filesystem::path path = std::filesystem::path(folder) / name;
    if (!std::filesystem::exists(path)) continue;
    const app::ReferenceConfig r = app::read_case_config(io::load_case(path.string(), app::case_schema())).reference;
    o.pbe_aggregation = r.aggregation;
    o.pbe_breakage = r.breakage;
    o.pbe_daughters = r.daughters;
    break;
  }
  return o;
}

io::Case load(const std::vector<std::string>& positional) {
  if (positional.empty()) return io::parse_case(app::default_case_text(), "<built-in default case>", app::case_schema());
  if (positional.size() > 1) throw InputError("expected one case file, got " + std::to_string(positional.size()));
  return io::load_case(positional[0], app::case_schema());
}

int command(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 1;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kUsage;
    return 0;
  }
  if (cmd == "--version") {
    const io::BuildInfo b = io::build_info();
    std::cout << "asphaltene-floc " << b.version << " (" << b.git_commit << ")\n";
    return 0;
  }
  if (cmd == "ensemble") return ensemble::run_ensemble_command(argc, argv, std::cout);
  const Arguments a = parse_arguments(argc, argv, 2);
  if (cmd == "run") {
    if (a.restart && !a.positional.empty()) {
      throw InputError("run --restart DIR takes the case from DIR/case_resolved.nml: give no case file");
    }
    const io::Case c = a.restart ? io::load_case(*a.restart + "/case_resolved.nml", app::case_schema())
                                 : load(a.positional);
    app::RunOptions options;
    options.restart_folder = a.restart;
    options.branch_from = a.from;
    options.output_directory = a.out;
    options.end_time_s = a.end_time;
    options.threads = a.threads;
    options.command_line.assign(argv, argv + argc);
    return app::run_case(c, options, std::cout);
  }
  if (cmd == "check") {
    const io::Case c = load(a.positional);
    app::check_run_request(c, a.end_time.value_or(app::read_case_config(c).run.end_time_s));  // output intervals and volume
    (void)app::build_scene(c);  // semantic checks: time step, placement, domain
    c.print_resolved(std::cout);
    std::cerr << c.source_name() << ": the case is valid\n";
    return 0;
  }
  if (cmd == "keys") {
    app::case_schema().print_reference(std::cout);
    return 0;
  }
  if (cmd == "compare") {
    if (a.positional.size() != 1) throw InputError("compare expects one run folder");
    return analysis::run_compare(a.positional[0], a.out.value_or(""), std::cout,
                                 compare_options_of(a.positional[0]));
  }
  if (cmd == "sweep") {
    if (a.positional.empty()) throw InputError("sweep expects run folders");
    return analysis::run_sweep(a.positional, a.out.value_or("sweep"), std::cout);
  }
  if (cmd == "verify") {
    if (a.positional.size() != 1) throw InputError("verify expects 'flow' or 'reference'");
    const std::string what = a.positional[0];
    if (what == "flow") return flow::run_flow_verification(std::cout, a.out.value_or("verify_flow"));
    if (what == "reference") {
      return reference::run_reference_verification(std::cout, a.out.value_or("verify_reference"));
    }
    throw InputError("verify expects 'flow' or 'reference', got '" + what + "'");
  }
  throw InputError("unknown command '" + cmd + "' (see asphaltene-floc --help)");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return command(argc, argv);
  } catch (const io::CaseError& e) {
    std::cerr << e.what() << "\nthe case has errors: the run does not start\n";
    return app::exit_code::bad_input;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return app::exit_code::bad_input;
  } catch (const NumericalFailure& e) {
    std::cerr << "numerical failure: " << e.what() << "\n";
    return app::exit_code::numerical;
  } catch (const IoError& e) {
    std::cerr << "I/O failure: " << e.what() << "\n";
    return app::exit_code::io;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return app::exit_code::internal;
  }
}

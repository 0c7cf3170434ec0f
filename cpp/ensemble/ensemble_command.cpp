#include "ensemble/ensemble_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "analysis/ensemble_folder.hpp"
#include "analysis/ensemble_report.hpp"
#include "app/case_definition.hpp"
#include "core/error.hpp"
#include "ensemble/ensemble_plan.hpp"
#include "ensemble/member_runner.hpp"
#include "io/atomic_file.hpp"
#include "io/build_info.hpp"
#include "io/case_schema.hpp"
#include "io/json.hpp"
#include "io/number_format.hpp"
#include "io/run_folder.hpp"

namespace fs = std::filesystem;

namespace afloc::ensemble {

namespace {

struct Options {
  std::optional<std::string> case_file;
  int seeds = 1;
  bool seeds_given = false;
  std::vector<Sweep> sweeps;
  std::optional<int> processes;
  unsigned long long ensemble_seed = 1;
  std::optional<std::string> restart;
  std::optional<std::string> output;
  bool plots = true;
};

long parse_whole(const std::string& option, const std::string& v, long min) {
  char* end = nullptr;
  const long long n = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || n < min)
    throw InputError(option + " expects a whole number >= " + std::to_string(min) + ", got '" + v + "'");
  return static_cast<long>(n);
}

Options parse_options(const std::vector<std::string>& args) {
  Options o;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= args.size()) throw InputError("option " + a + " needs a value");
      return args[++k];
    };
    if (a == "--seeds") {
      o.seeds = static_cast<int>(parse_whole(a, value(), 1));
      o.seeds_given = true;
    } else if (a == "--set") {
      o.sweeps.push_back(parse_sweep(value()));
    } else if (a == "--processes") {
      o.processes = static_cast<int>(parse_whole(a, value(), 1));
    } else if (a == "--ensemble-seed") {
      const std::string v = value();
      char* end = nullptr;
      o.ensemble_seed = std::strtoull(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || v[0] == '-')
        throw InputError("--ensemble-seed expects a whole number >= 0, got '" + v + "'");
    } else if (a == "--restart") {
      o.restart = value();
    } else if (a == "--output" || a == "--out") {
      o.output = value();
    } else if (a == "--no-plots") {
      o.plots = false;
    } else if (a.rfind("--", 0) == 0) {
      throw InputError("unknown option '" + a + "' of ensemble (see asphaltene-floc --help)");
    } else if (o.case_file) {
      throw InputError("ensemble expects one case file, got '" + *o.case_file + "' and '" + a + "'");
    } else {
      o.case_file = a;
    }
  }
  return o;
}

// The ensemble's own arguments, saved for --restart (one per line; no value holds a line break).
std::vector<std::string> definition_arguments(const Options& o) {
  std::vector<std::string> a{"--seeds", std::to_string(o.seeds), "--ensemble-seed", std::to_string(o.ensemble_seed)};
  for (const auto& s : o.sweeps) {
    a.push_back("--set");
    a.push_back(s.argument);
  }
  return a;
}

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y%m%d-%H%M%S", &utc);
  return buffer;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Status recorded by the member's run in its manifest.json ("" when there is none).
std::string run_status(const std::string& run_folder) {
  std::ifstream in(run_folder + "/manifest.json");
  std::string line;
  while (std::getline(in, line)) {
    const auto p = line.find("\"status\": \"");
    if (p != std::string::npos) {
      const auto start = p + 11;
      return line.substr(start, line.find('"', start) - start);
    }
  }
  return "";
}

// The member's run folder: members/<name>-<time stamp>; the newest if several ("" if none).
std::string find_run_folder(const std::string& ensemble, const std::string& name) {
  std::string best;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(ensemble + "/members", ec)) {
    const std::string f = e.path().filename().string();
    if (e.is_directory() && f.rfind(name + "-", 0) == 0 && f > best) best = f;
  }
  return best.empty() ? "" : "members/" + best;
}

struct Bookkeeping {
  std::map<int, std::string> where;
  std::map<int, double> wall_time_s;
  std::map<int, long> pid;  // of running members on this machine
};

void write_manifest(const Plan& plan, const Options& o, const std::vector<std::string>& command_line,
                    const std::string& mode, int workers, const Bookkeeping& book, const std::string& status) {
  const io::BuildInfo& b = io::build_info();
  std::string j = "{\n";
  auto field = [&](const std::string& name, const std::string& value, bool last = false) {
    j += "  \"" + name + "\": " + value + (last ? "\n" : ",\n");
  };
  std::string cmd = "[";
  for (std::size_t i = 0; i < command_line.size(); ++i) cmd += (i ? ", " : "") + io::json_string(command_line[i]);
  field("project", io::json_string(b.project));
  field("version", io::json_string(b.version));
  field("git_commit", io::json_string(b.git_commit));
  field("host", io::json_string(io::host_name()));
  field("command_line", cmd + "]");
  field("updated", io::json_string(io::iso8601_utc(std::chrono::system_clock::now())));
  field("status", io::json_string(status));
  field("mode", io::json_string(mode));
  field("workers", std::to_string(workers));
  field("seeds", std::to_string(o.seeds));
  field("ensemble_seed", std::to_string(o.ensemble_seed));
  field("seed_formula", io::json_string("splitmix64(ensemble_seed + (k + 1) * 0x9E3779B97F4A7C15) >> 1, k = member index"));
  std::string keys = "[";
  for (std::size_t i = 0; i < plan.index.keys.size(); ++i) keys += (i ? ", " : "") + io::json_string(plan.index.keys[i]);
  field("swept_keys", keys + "]");
  std::string groups = "[";
  for (const auto& g : plan.index.groups) {
    groups += std::string(g.index ? "," : "") + "\n    {\"group\": " + std::to_string(g.index) + ", \"values\": {";
    for (std::size_t i = 0; i < g.values.size(); ++i)
      groups += (i ? ", " : "") + io::json_string(g.values[i].first) + ": " + io::json_string(g.values[i].second);
    groups += "}, \"aggregate\": " + io::json_string("aggregate/g" + std::string(g.index < 10 ? "0" : "") +
                                                     std::to_string(g.index)) + "}";
  }
  field("groups", groups + "\n  ]");
  std::string members = "[";
  for (const auto& m : plan.index.members) {
    auto w = book.where.find(m.index);
    auto t = book.wall_time_s.find(m.index);
    auto pid = book.pid.find(m.index);
    members += std::string(m.index ? "," : "") + "\n    {\"member\": " + std::to_string(m.index) +
               ", \"group\": " + std::to_string(m.group) + ", \"replicate\": " + std::to_string(m.replicate) +
               ", \"seed\": " + std::to_string(m.seed) + ", \"case\": " + io::json_string("cases/" + m.name() + ".nml") +
               ", \"log\": " + io::json_string("logs/" + m.name() + ".log") +
               ", \"run_folder\": " + (m.run_folder.empty() ? "null" : io::json_string(m.run_folder)) +
               ", \"status\": " + io::json_string(m.status) +
               ", \"reason\": " + (m.reason.empty() ? "null" : io::json_string(m.reason)) +
               ", \"where\": " + (w == book.where.end() ? "null" : io::json_string(w->second)) +
               ", \"pid\": " + (pid == book.pid.end() ? "null" : std::to_string(pid->second)) +
               ", \"wall_time_s\": " + (t == book.wall_time_s.end() ? "null" : io::format_real(t->second)) + "}";
  }
  field("members", members + "\n  ]", true);
  j += "}\n";
  io::write_file_atomic(plan.index.path + "/ensemble.json", j);
}

// Prepares the folder (fresh) or reads it back (restart); returns the plan and the commands to run.
struct Prepared {
  Options options;
  Plan plan;
  std::vector<MemberCommand> commands;
};

Prepared prepare(const Options& given, std::ostream& log) {
  Prepared p;
  p.options = given;
  Options& o = p.options;
  std::string dir;
  if (o.restart) {
    if (o.case_file || !o.sweeps.empty() || o.seeds_given || o.output)
      throw InputError("ensemble --restart DIR takes its case, seeds and --set values from DIR: give none of them");
    dir = *o.restart;
    if (!analysis::is_ensemble_folder(dir)) throw InputError("'" + dir + "' is not an ensemble folder (no members.tsv)");
    std::vector<std::string> args;
    std::istringstream in(read_text(dir + "/arguments.txt"));
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) args.push_back(line);
    Options saved = parse_options(args);
    o.seeds = saved.seeds;
    o.ensemble_seed = saved.ensemble_seed;
    o.sweeps = saved.sweeps;
    const io::Case base = io::load_case(dir + "/base_case.nml", app::case_schema());
    p.plan = make_plan(base, o.sweeps, o.seeds, o.ensemble_seed);
    // Compared as cases, not as texts: a folder written by an older build lacks the lines of
    // the keys added since, which take their defaults (the behaviour of that build), and its
    // members resume from their checkpoints the same way (docs/checkpoint.md).
    for (std::size_t k = 0; k < p.plan.member_case_texts.size(); ++k) {
      const std::string file = dir + "/cases/" + p.plan.index.members[k].name() + ".nml";
      const io::Case stored = io::parse_case(read_text(file), file, app::case_schema());
      const io::Case planned = io::parse_case(p.plan.member_case_texts[k], file, app::case_schema());
      if (stored.canonical_text({}) != planned.canonical_text({}))
        throw InputError(file + " differs from the case the ensemble definition gives: the folder was edited "
                         "or made by another version; it cannot be resumed");
    }
  } else {
    const io::Case base = o.case_file ? io::load_case(*o.case_file, app::case_schema())
                                      : io::parse_case(app::default_case_text(), "<built-in default case>",
                                                       app::case_schema());
    p.plan = make_plan(base, o.sweeps, o.seeds, o.ensemble_seed);  // every check before anything is written
    dir = o.output.value_or("ensembles/" + base.string("run", "name") + "-" + utc_stamp());
    if (analysis::is_ensemble_folder(dir))
      throw InputError("'" + dir + "' holds an ensemble already: resume it with --restart " + dir +
                       ", or give another --output");
    for (const char* sub : {"cases", "logs", "members", "aggregate"}) fs::create_directories(dir + "/" + sub);
    io::write_file_atomic(dir + "/base_case.nml", base.resolved_text());
    std::string args;
    for (const auto& a : definition_arguments(o)) args += a + "\n";
    io::write_file_atomic(dir + "/arguments.txt", args);
    for (std::size_t k = 0; k < p.plan.member_case_texts.size(); ++k)
      io::write_file_atomic(dir + "/cases/" + p.plan.index.members[k].name() + ".nml", p.plan.member_case_texts[k]);
  }
  p.plan.index.path = dir;
  std::size_t skipped = 0, resumed = 0;
  for (auto& m : p.plan.index.members) {
    MemberCommand c;
    c.member = m.index;
    c.log_file = dir + "/logs/" + m.name() + ".log";
    m.run_folder = find_run_folder(dir, m.name());
    const std::string folder = m.run_folder.empty() ? "" : dir + "/" + m.run_folder;
    if (!folder.empty() && run_status(folder) == "completed") {
      m.status = "completed";
      ++skipped;
      continue;
    }
    if (!folder.empty() && fs::exists(folder + "/checkpoint.bin")) {
      c.args = {"run", "--restart", folder};
      ++resumed;
    } else {
      c.args = {"run", dir + "/cases/" + m.name() + ".nml", "--out", dir + "/members"};
    }
    m.status = "pending";
    p.commands.push_back(std::move(c));
  }
  if (o.restart)
    log << "ensemble " << dir << ": " << skipped << " members completed (kept), " << resumed
        << " resumed from their checkpoints, " << p.commands.size() - resumed << " started afresh\n";
  else
    log << "ensemble " << dir << ": " << p.plan.index.groups.size() << " groups x " << o.seeds << " seeds = "
        << p.plan.index.members.size() << " members\n";
  analysis::write_ensemble_index(p.plan.index);
  return p;
}

int finish(Prepared& p, bool not_stopped, const std::vector<std::string>& command_line, const std::string& mode,
           int workers, const Bookkeeping& book, std::ostream& log) {
  int failed = 0, incomplete = 0;
  for (const auto& m : p.plan.index.members) {
    if (m.status == "failed") ++failed;
    else if (m.status != "completed") ++incomplete;
  }
  const std::string status = !not_stopped || incomplete > 0 ? "interrupted"
                             : failed > 0                   ? "completed with failed members"
                                                            : "completed";
  write_manifest(p.plan, p.options, command_line, mode, workers, book, status);
  analysis::write_ensemble_index(p.plan.index);
  const int aggregated = analysis::aggregate_ensemble(p.plan.index.path, log, p.options.plots);
  log << "ensemble " << status << ": " << p.plan.index.members.size() - failed - incomplete << " completed, "
      << failed << " failed, " << incomplete << " not finished; " << aggregated << " groups aggregated in "
      << p.plan.index.path << "/aggregate\n";
  if (incomplete > 0) {
    log << "resume with: asphaltene-floc ensemble --restart " << p.plan.index.path << "\n";
    return 2;
  }
  return failed > 0 ? 3 : 0;
}

}  // namespace

int run_ensemble_command(int argc, char** argv, std::ostream& log) {
  const std::vector<std::string> args(argv + 2, argv + argc);
  const std::vector<std::string> command_line(argv, argv + argc);
  const Options options = parse_options(args);
  const std::string exe = self_executable();
  Bookkeeping book;

  // Callbacks on the process that hands out the members: keep the index and manifest current.
  auto callbacks = [&](Prepared& p, const std::string& mode, int workers) {
    auto on_start = [&p, &book, &log, &command_line, mode, workers](int k, const std::string& where, long pid) {
      auto& m = p.plan.index.members[static_cast<std::size_t>(k)];
      m.status = "running";
      m.reason.clear();
      book.where[k] = where;
      if (pid > 0) book.pid[k] = pid;
      log << "member " << m.name() << " (group " << m.group << ", seed " << m.seed << ") started on " << where << "\n";
      analysis::write_ensemble_index(p.plan.index);
      write_manifest(p.plan, p.options, command_line, mode, workers, book, "running");
    };
    auto on_finish = [&p, &book, &log, &command_line, mode, workers](const MemberOutcome& o, const std::string& where) {
      auto& m = p.plan.index.members[static_cast<std::size_t>(o.member)];
      m.status = o.status();
      m.run_folder = find_run_folder(p.plan.index.path, m.name());
      m.reason = m.status == "completed" ? "" : failure_reason(o, p.plan.index.path + "/logs/" + m.name() + ".log");
      book.where[o.member] = where;
      book.wall_time_s[o.member] = o.wall_time_s;
      book.pid.erase(o.member);
      log << "member " << m.name() << " " << m.status << (m.reason.empty() ? "" : ": " + m.reason) << " ("
          << io::format_real(std::round(o.wall_time_s * 100) / 100) << " s on " << where << ")\n";
      analysis::write_ensemble_index(p.plan.index);
      write_manifest(p.plan, p.options, command_line, mode, workers, book, "running");
    };
    return std::make_pair(StartCallback(on_start), FinishCallback(on_finish));
  };

  if (launched_by_mpi()) {
#ifdef AFLOC_HAVE_MPI
    MpiSession mpi;
    if (mpi.rank() != 0) {
      if (mpi.broadcast("").empty()) return 1;  // rank 0 refused the input and says why
      run_mpi(mpi, exe, {}, {}, {});
      return 0;
    }
    Prepared p;
    try {
      if (options.processes)
        throw InputError("--processes applies to a local ensemble; under mpirun every rank runs one member at a "
                         "time: start one rank per core (mpirun -np N)");
      p = prepare(options, log);
    } catch (...) {
      mpi.broadcast("");
      throw;
    }
    mpi.broadcast("go");
    const StopSignals stop;
    write_manifest(p.plan, p.options, command_line, "mpi", mpi.size(), book, "running");
    auto [on_start, on_finish] = callbacks(p, "mpi", mpi.size());
    const bool ok = run_mpi(mpi, exe, p.commands, on_start, on_finish);
    return finish(p, ok, command_line, "mpi", mpi.size(), book, log);
#else
    throw InputError("this asphaltene-floc was built without MPI (CMake found none), so it cannot spread an "
                     "ensemble over mpirun's ranks: run it without mpirun (members then run as local processes), "
                     "or install libopenmpi-dev and configure again");
#endif
  }
  Prepared p = prepare(options, log);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int processes = options.processes.value_or(static_cast<int>(cores));
  const StopSignals stop;
  write_manifest(p.plan, p.options, command_line, "local", processes, book, "running");
  auto [on_start, on_finish] = callbacks(p, "local", processes);
  const bool ok = run_local(exe, p.commands, processes, on_start, on_finish);
  return finish(p, ok, command_line, "local", processes, book, log);
}

}  // namespace afloc::ensemble

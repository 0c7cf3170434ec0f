#include "app/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "dem/dem_checkpoint.hpp"
#include "io/atomic_file.hpp"
#include "io/binary_archive.hpp"

namespace afloc::app {
namespace {

void put_entries(io::SectionWriter& w, const std::vector<std::pair<Real, std::string>>& e) {
  w.put<std::uint64_t>(e.size());
  for (const auto& [t, f] : e) {
    w.put(t);
    w.put_string(f);
  }
}

std::vector<std::pair<Real, std::string>> get_entries(io::SectionReader& r) {
  const auto n = r.get<std::uint64_t>();
  // each entry takes at least a time and a string length: a corrupt count is caught before allocating
  if (n > r.remaining() / (sizeof(Real) + sizeof(std::uint64_t)))
    throw InputError("checkpoint section '" + r.name() + "' is shorter than its contents");
  std::vector<std::pair<Real, std::string>> e(static_cast<std::size_t>(n));
  for (auto& [t, f] : e) {
    t = r.get<Real>();
    f = r.get_string();
  }
  return e;
}

// A module's section: the module's own name (the model chosen in its category), then its state.
template <class Module>
void put_module(io::BinaryArchive& a, const std::string& category, const Module* m) {
  if (m == nullptr) return;
  io::SectionWriter w;
  w.put_string(m->name());
  w.put_string(m->checkpoint_state());
  a.add(category, w);
}

template <class Module>
void get_module(const io::BinaryArchive& a, const std::string& category, Module* m, const std::string& path) {
  if (m == nullptr) {
    if (a.has(category))
      throw InputError(path + ": the checkpoint holds the state of a " + category +
                       " module that this case does not switch on");
    return;
  }
  if (!a.has(category))
    throw InputError(path + ": the checkpoint has no state of the " + category + " module '" + m->name() +
                     "' that this case switches on");
  auto r = a.section(category);
  const std::string written_by = r.get_string();
  if (written_by != m->name())
    throw InputError(path + ": the checkpoint's " + category + " module is '" + written_by + "', this case's is '" +
                     m->name() + "'");
  const std::string state = r.get_string();
  try {
    m->restore_state(state);
  } catch (const InputError& e) {
    throw InputError(path + ": the state of the " + category + " module '" + m->name() + "' is corrupt (" + e.what() + ")");
  }
}

// FNV-1a, 64 bits: a cheap fingerprint of the case text (not a cryptographic hash).
std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

// How two canonical case texts (one "&group key = value" or "&group off" line each) differ, key
// by key, for the refusal message: a value that changed, a key or group on one side only (a
// checkpoint of an older build lacks the keys added since). At most three, then a count.
std::string case_differences(const std::string& written, const std::string& here, bool branch = false) {
  auto entries = [](const std::string& text) {
    std::vector<std::pair<std::string, std::string>> out;  // (key, value), in the text's order
    std::size_t at = 0;
    while (at < text.size()) {
      const std::size_t end = std::min(text.find('\n', at), text.size());
      const std::string line = text.substr(at, end - at);
      at = end + 1;
      if (line.empty()) continue;
      const std::size_t eq = line.find(" = ");
      if (eq != std::string::npos) {
        out.emplace_back(line.substr(0, eq), line.substr(eq + 3));
      } else {
        const std::size_t space = line.rfind(' ');
        out.emplace_back(line.substr(0, space), space == std::string::npos ? "" : line.substr(space + 1));
      }
    }
    return out;
  };
  const auto was = entries(written), is = entries(here);
  auto find = [](const auto& list, const std::string& key) -> const std::string* {
    for (const auto& [k, v] : list) {
      if (k == key) return &v;
    }
    return nullptr;
  };
  std::vector<std::string> found;
  for (const auto& [key, value] : was) {
    const std::string* now = find(is, key);
    if (now == nullptr) {
      found.push_back("the checkpoint has `" + key + " = " + value + "`, which this case does not know");
    } else if (*now != value) {
      found.push_back("`" + key + "` is " + value + " in the checkpoint, " + *now + " in this case");
    }
  }
  for (const auto& [key, value] : is) {
    if (find(was, key) == nullptr) {
      found.push_back("this case has `" + key + " = " + value + "`, which the checkpoint does not" +
                      (branch ? std::string(" (a key added since it was written)")
                              : std::string(" (a key added since it was written?)")));
    }
  }
  std::string out;
  for (std::size_t n = 0; n < found.size() && n < 3; ++n) out += (n ? "; " : "") + found[n];
  if (found.size() > 3) out += "; and " + std::to_string(found.size() - 3) + " more";
  return out;
}

// This case's identity as a checkpoint written by `written` would record it: the keys added to
// the schema since that checkpoint (no line in its text), which this case leaves at their
// defaults, are left out. A key is added with the default that keeps the behaviour of the
// builds before it, so such a checkpoint resumes exactly; a key that the restart case gives,
// or one that the checkpoint records, still counts (docs/io.md "Restarts").
std::string identity_against(const std::string& written, const io::Case& c) {
  std::vector<std::pair<std::string, std::string>> skip{{"run", "end_time_s"}, {"run", "threads"}};
  for (const io::GroupSpec& g : c.schema()->groups()) {
    if (!c.has(g.name())) continue;
    for (const io::KeySpec& k : g.keys()) {
      const std::string line_start = "&" + g.name() + " " + k.name + " = ";
      const bool recorded = written.starts_with(line_start) || written.find("\n" + line_start) != std::string::npos;
      if (!recorded && !c.given(g.name(), k.name)) skip.emplace_back(g.name(), k.name);
    }
  }
  return c.canonical_text(skip);
}

// The module categories, each a section tagged with its module's name (put_module).
const std::vector<std::string> kModuleSections{"fluid", "drag", "coalescence", "fragmentation"};

[[noreturn]] void corrupt(const std::string& path, const std::string& what) {
  throw InputError(path + ": not a valid checkpoint: " + what);
}

}  // namespace

std::string checkpoint_path(const std::string& run_folder) { return run_folder + "/checkpoint.bin"; }

// The thread count is not part of the identity: results do not depend on it (dem/parallel.hpp),
// so a run checkpointed on one thread resumes on two.
std::string checkpoint_case_identity(const io::Case& c) {
  return c.canonical_text({{"run", "end_time_s"}, {"run", "threads"}});
}

void write_checkpoint(const std::string& run_folder, const io::Case& the_case, const Scene& scene, const DriverState& d) {
  const dem::DemSystem& dem = *scene.dem;
  io::BinaryArchive a;
  {
    io::SectionWriter w;
    const std::string identity = checkpoint_case_identity(the_case);
    w.put(fnv1a64(identity));
    w.put_string(identity);
    a.add("case", w);
  }
  dem::write_checkpoint_sections(dem, a);
  put_module(a, "fluid", dem.fluid());  // category names are the section names
  put_module(a, "drag", dem.drag());
  put_module(a, "coalescence", dem.coalescence());
  put_module(a, "fragmentation", dem.fragmentation());
  {
    io::SectionWriter w;
    w.put(d.collisions_at_last_row);
    w.put(d.time_at_last_row);
    w.put(d.psd_count);
    w.put(d.fluid.steps);
    w.put(d.fluid.not_converged);
    w.put(d.fluid.last_outer_iterations);
    put_entries(w, d.particle_snapshots);
    put_entries(w, d.fluid_snapshots);
    w.put(d.encounters_at_last_row);  // appended (a checkpoint without it: 0)
    a.add("driver", w);
  }
  io::write_file_atomic_binary(checkpoint_path(run_folder), a.serialise());
}

DriverState read_checkpoint(const std::string& run_folder, const io::Case& the_case, Scene& scene,
                            std::string* differences) {
  const std::string path = checkpoint_path(run_folder);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": no checkpoint to restart from");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const io::BinaryArchive a = io::BinaryArchive::parse(bytes.str(), path);
  dem::DemSystem& dem = *scene.dem;
  {
    // The case first: a checkpoint of another case is refused before any state is touched.
    auto r = a.section("case");
    const auto hash = r.get<std::uint64_t>();
    const std::string written = r.get_string();
    const std::string here = identity_against(written, the_case);
    if (hash != fnv1a64(written)) corrupt(path, "the case fingerprint does not match the case text it records");
    if (differences != nullptr) {
      *differences = written == here ? std::string() : case_differences(written, here, true);
    } else if (hash != fnv1a64(here) || written != here) {
      throw InputError(path + ": the checkpoint was written by another case (only &run end_time_s and threads may "
                       "change for a restart): " + case_differences(written, here));
    }
  }
  dem::read_checkpoint_sections(dem, a, path);
  get_module(a, "fluid", dem.fluid(), path);
  get_module(a, "drag", dem.drag(), path);
  get_module(a, "coalescence", dem.coalescence(), path);
  get_module(a, "fragmentation", dem.fragmentation(), path);
  // Every section is someone's: the case, the DEM, a module of this case (get_module refuses a
  // module this case does not switch on), the driver. Any other was written by something
  // this build does not know, and its state would be lost silently.
  for (const std::string& name : a.names()) {
    const auto& dem_sections = dem::checkpoint_section_names();
    const bool known = name == "case" || name == "driver" ||
                       std::find(dem_sections.begin(), dem_sections.end(), name) != dem_sections.end() ||
                       std::find(kModuleSections.begin(), kModuleSections.end(), name) != kModuleSections.end();
    if (!known)
      throw InputError(path + ": the checkpoint holds a section '" + name +
                       "' that nothing in this build reads (written by another version?)");
  }
  DriverState d;
  auto r = a.section("driver");
  d.collisions_at_last_row = r.get<std::uint64_t>();
  d.time_at_last_row = r.get<Real>();
  d.psd_count = r.get<std::uint64_t>();
  d.fluid.steps = r.get<std::uint64_t>();
  d.fluid.not_converged = r.get<std::uint64_t>();
  d.fluid.last_outer_iterations = r.get<std::int64_t>();
  d.particle_snapshots = get_entries(r);
  d.fluid_snapshots = get_entries(r);
  if (!r.done()) d.encounters_at_last_row = r.get<std::uint64_t>();
  return d;
}

}  // namespace afloc::app

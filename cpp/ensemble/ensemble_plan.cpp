#include "ensemble/ensemble_plan.hpp"

#include <algorithm>
#include <sstream>

#include "app/case_definition.hpp"
#include "app/scene_setup.hpp"
#include "core/error.hpp"
#include "ensemble/member_seed.hpp"
#include "io/namelist.hpp"

namespace afloc::ensemble {

namespace {

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// The schema's spelling of a group.key, for messages ("" when not declared: the schema reports it).
bool is_member_key(const Sweep& s, const char* group, const char* key) {
  return io::to_lower_ascii(s.group) == group && io::to_lower_ascii(s.key) == key;
}

}  // namespace

Sweep parse_sweep(const std::string& argument) {
  Sweep s;
  s.argument = argument;
  const std::size_t eq = argument.find('=');
  const std::size_t dot = argument.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
    throw InputError("--set expects group.key=v1,v2,... (e.g. fluid.bulk_velocity_m_per_s=0.5,1.0), got '" +
                     argument + "'");
  s.group = io::to_lower_ascii(argument.substr(0, dot));
  s.key = argument.substr(dot + 1, eq - dot - 1);
  const std::string values = argument.substr(eq + 1);
  std::string current;
  char quote = 0;
  for (char c : values) {
    if (quote) {
      if (c == quote) quote = 0;
      current += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      current += c;
    } else if (c == ',') {
      s.values.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  s.values.push_back(current);
  for (const auto& v : s.values)
    if (v.find_first_not_of(" \t") == std::string::npos)
      throw InputError("--set " + argument + ": an empty value (two commas in a row, or a comma at an end)");
  return s;
}

std::string apply_override(const std::string& resolved_text, const std::string& group, const std::string& key,
                           const std::string& value, int* line) {
  const io::Namelist nl = io::parse_namelist(resolved_text, "<resolved case>");
  std::vector<std::string> lines = split_lines(resolved_text);
  const std::string g = io::to_lower_ascii(group), k = io::to_lower_ascii(key);
  const std::string assignment = "  " + key + " = " + value;
  for (const io::NamelistGroup& ng : nl.groups) {
    if (ng.name != g) continue;
    for (const io::NamelistEntry& e : ng.entries) {
      if (e.key != k) continue;
      // A resolved case writes each key on a line of its own: the whole line is the assignment.
      lines[static_cast<std::size_t>(e.line - 1)] = assignment;
      if (line) *line = e.line;
      return join_lines(lines);
    }
    lines.insert(lines.begin() + ng.line, assignment);  // right after the "&group" line
    if (line) *line = ng.line + 1;
    return join_lines(lines);
  }
  lines.push_back("&" + group);
  lines.push_back(assignment);
  lines.push_back("/");
  if (line) *line = static_cast<int>(lines.size()) - 1;
  return join_lines(lines);
}

Plan make_plan(const io::Case& base, const std::vector<Sweep>& sweeps, int seeds, unsigned long long ensemble_seed) {
  if (seeds < 1) throw InputError("--seeds expects a whole number >= 1");
  const std::string base_text = base.resolved_text();
  std::vector<io::Diagnostic> problems;
  for (const Sweep& s : sweeps) {
    if (is_member_key(s, "particles", "seed"))
      problems.push_back({"--set " + s.argument, 0, "particles", "seed",
                          "the seed of each member is derived from --ensemble-seed and the member index: "
                          "use --seeds N and --ensemble-seed S instead"});
    if (is_member_key(s, "run", "name"))
      problems.push_back({"--set " + s.argument, 0, "run", "name", "the ensemble names its members (m0000, m0001, ...)"});
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j)
        if (s.values[j] == s.values[i])
          problems.push_back({"--set " + s.argument, 0, s.group, s.key, "value '" + s.values[i] + "' given twice"});
      // The same checks as a case file: the value written into the base case and parsed back.
      try {
        (void)io::parse_case(apply_override(base_text, s.group, s.key, s.values[i]), "--set", app::case_schema());
      } catch (const io::CaseError& e) {
        for (io::Diagnostic d : e.diagnostics()) {
          d.file = "--set " + s.group + "." + s.key + "=" + s.values[i];
          d.line = 0;
          problems.push_back(std::move(d));
        }
      }
    }
  }
  for (std::size_t i = 0; i < sweeps.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (sweeps[j].group == sweeps[i].group && io::to_lower_ascii(sweeps[j].key) == io::to_lower_ascii(sweeps[i].key))
        problems.push_back({"--set " + sweeps[i].argument, 0, sweeps[i].group, sweeps[i].key,
                            "key swept twice (also in --set " + sweeps[j].argument + ")"});
  if (!problems.empty()) throw io::CaseError(std::move(problems));

  Plan plan{base, sweeps, seeds, ensemble_seed, {}, {}};
  for (const Sweep& s : sweeps) plan.index.keys.push_back(s.group + "." + s.key);
  // Groups: every combination of values, the first --set varying slowest.
  std::size_t combinations = 1;
  for (const Sweep& s : sweeps) combinations *= s.values.size();
  std::vector<std::string> group_texts;
  for (std::size_t g = 0; g < combinations; ++g) {
    analysis::EnsembleGroup group;
    group.index = static_cast<int>(g);
    std::string text = base_text;
    std::size_t rest = g;
    std::vector<std::size_t> choice(sweeps.size());
    for (std::size_t s = sweeps.size(); s-- > 0;) {
      choice[s] = rest % sweeps[s].values.size();
      rest /= sweeps[s].values.size();
    }
    for (std::size_t s = 0; s < sweeps.size(); ++s) {
      const std::string& v = sweeps[s].values[choice[s]];
      group.values.emplace_back(plan.index.keys[s], v);
      text = apply_override(text, sweeps[s].group, sweeps[s].key, v);
    }
    // The checks `check` makes (time step, placement, domain), once per group, before any run.
    const std::string source = "ensemble group " + std::to_string(g) + " (" + group.label() + ")";
    try {
      const io::Case c = io::parse_case(text, source, app::case_schema());
      (void)app::build_scene(c);
    } catch (const io::CaseError& e) {
      // The lines are those of a generated text: name the group and its values instead.
      std::vector<io::Diagnostic> ds = e.diagnostics();
      for (auto& d : ds) d.line = 0;
      throw io::CaseError(std::move(ds));
    }
    plan.index.groups.push_back(std::move(group));
    group_texts.push_back(text);
  }
  for (std::size_t g = 0; g < combinations; ++g)
    for (int r = 0; r < seeds; ++r) {
      analysis::EnsembleMember m;
      m.index = static_cast<int>(g) * seeds + r;
      m.group = static_cast<int>(g);
      m.replicate = r;
      m.seed = member_seed(ensemble_seed, static_cast<std::uint64_t>(m.index));
      std::string text = apply_override(group_texts[g], "particles", "seed", std::to_string(m.seed));
      std::string quoted_name = m.name();  // built in place: GCC 12 warns falsely on "'" + std::string&&
      quoted_name.insert(0, 1, '\'');
      quoted_name.push_back('\'');
      text = apply_override(text, "run", "name", quoted_name);
      const io::Case c = io::parse_case(text, m.name() + ".nml", app::case_schema());
      plan.member_case_texts.push_back(c.resolved_text());
      plan.index.members.push_back(std::move(m));
    }
  return plan;
}

}  // namespace afloc::ensemble

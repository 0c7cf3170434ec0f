// The ensemble plan (ensemble/ensemble_plan.hpp): member seeds by the documented formula, the
// --set syntax, overrides written into the case text, diagnostics of bad keys and values before
// anything runs, and the members as the product of values and seeds.
#include <gtest/gtest.h>

#include <csignal>
#include <set>

#include "app/case_definition.hpp"
#include "core/error.hpp"
#include "ensemble/ensemble_plan.hpp"
#include "ensemble/member_process.hpp"
#include "ensemble/member_seed.hpp"
#include "io/case_schema.hpp"

namespace afloc::ensemble {
namespace {

const char* kCase = R"(&run end_time_s = 1e-6 /
&domain length_m = 4e-5, width_m = 2e-5 /
&fluid /
&particles count = 20 /
&contact /
)";

io::Case base() { return io::parse_case(kCase, "base.nml", app::case_schema()); }

TEST(MemberSeed, IsSplitMix64OfTheEnsembleSeedAndIndex) {
  // SplitMix64 from state 0 first returns 0xE220A8397B1DCDAF (the published reference sequence);
  // member 0 of ensemble seed 0 is that output shifted into [0, 2^63).
  EXPECT_EQ(member_seed(0, 0), 0xE220A8397B1DCDAFULL >> 1);
  // Member k of seed S is the (k+1)-th output of SplitMix64 from state S: 0x6E789E6AA1B965F4 is
  // the second output from state 0.
  EXPECT_EQ(member_seed(0, 1), 0x6E789E6AA1B965F4ULL >> 1);
  std::set<std::uint64_t> seen;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const std::uint64_t s = member_seed(42, k);
    EXPECT_LE(s, static_cast<std::uint64_t>(std::numeric_limits<long>::max()));
    seen.insert(s);
  }
  EXPECT_EQ(seen.size(), 1000u);
}

TEST(Sweep, ParsesGroupKeyAndValues) {
  const Sweep s = parse_sweep("Fluid.bulk_velocity_m_per_s=0.5,0.75, 1.0");
  EXPECT_EQ(s.group, "fluid");
  EXPECT_EQ(s.key, "bulk_velocity_m_per_s");
  EXPECT_EQ(s.values, (std::vector<std::string>{"0.5", "0.75", " 1.0"}));
  const Sweep q = parse_sweep("run.name='a,b','c'");  // commas inside quotes belong to the value
  EXPECT_EQ(q.values, (std::vector<std::string>{"'a,b'", "'c'"}));
  EXPECT_THROW(parse_sweep("fluid=1"), InputError);
  EXPECT_THROW(parse_sweep("fluid.bulk_velocity_m_per_s"), InputError);
  EXPECT_THROW(parse_sweep("fluid.bulk_velocity_m_per_s=1,,2"), InputError);
}

TEST(Sweep, OverrideReplacesAddsOrAppends) {
  const std::string text = base().resolved_text();
  auto reparsed = [](const std::string& t) { return io::parse_case(t, "t", app::case_schema()); };
  EXPECT_DOUBLE_EQ(reparsed(apply_override(text, "fluid", "bulk_velocity_m_per_s", "0.25")).real("fluid", "bulk_velocity_m_per_s"), 0.25);
  // an absent optional group is switched on with the key
  const io::Case on = reparsed(apply_override(text, "fragmentation", "bond_strength_N", "1e-7"));
  ASSERT_TRUE(on.has("fragmentation"));
  EXPECT_DOUBLE_EQ(on.real("fragmentation", "bond_strength_N"), 1e-7);
  EXPECT_FALSE(base().has("fragmentation"));
}

std::string diagnostics_of(const std::vector<Sweep>& sweeps) {
  try {
    (void)make_plan(base(), sweeps, 2, 1);
  } catch (const io::CaseError& e) {
    return e.what();
  }
  return "";
}

TEST(Plan, BadKeysAndValuesGetTheCaseFileDiagnostics) {
  const std::string m = diagnostics_of({parse_sweep("fluid.bulk_velocity=1"), parse_sweep("contact.restitution=0.5,2"),
                                        parse_sweep("flud.viscosity_Pa_s=1"), parse_sweep("particles.count=abc")});
  EXPECT_NE(m.find("--set fluid.bulk_velocity=1: &fluid bulk_velocity: unknown key; did you mean 'bulk_velocity_m_per_s'?"),
            std::string::npos) << m;
  EXPECT_NE(m.find("--set contact.restitution=2: &contact restitution: value 2 is out of range: must be in (0, 1]"),
            std::string::npos) << m;
  EXPECT_NE(m.find("unknown group; did you mean '&fluid'?"), std::string::npos) << m;
  EXPECT_NE(m.find("--set particles.count=abc: &particles count: unquoted text 'abc'"), std::string::npos) << m;
  EXPECT_EQ(m.find("restitution=0.5:"), std::string::npos) << "a valid value is not reported";
  EXPECT_NE(diagnostics_of({parse_sweep("particles.seed=1,2")}).find("--ensemble-seed"), std::string::npos);
}

TEST(Plan, MembersAreTheProductOfValuesAndSeeds) {
  const Plan p = make_plan(base(), {parse_sweep("fluid.bulk_velocity_m_per_s=0.5,1.0"), parse_sweep("contact.restitution=0.3,0.6,0.9")},
                           3, 77);
  ASSERT_EQ(p.index.groups.size(), 6u);
  ASSERT_EQ(p.index.members.size(), 18u);
  for (const auto& m : p.index.members) {
    EXPECT_EQ(m.index, m.group * 3 + m.replicate);
    EXPECT_EQ(m.seed, member_seed(77, static_cast<std::uint64_t>(m.index)));
    const io::Case c = io::parse_case(p.member_case_texts[static_cast<std::size_t>(m.index)], "m", app::case_schema());
    EXPECT_EQ(static_cast<std::uint64_t>(c.integer("particles", "seed")), m.seed);
    EXPECT_EQ(c.string("run", "name"), m.name());
    // the first --set varies slowest
    EXPECT_DOUBLE_EQ(c.real("fluid", "bulk_velocity_m_per_s"), m.group < 3 ? 0.5 : 1.0);
    EXPECT_DOUBLE_EQ(c.real("contact", "restitution"), 0.3 * (m.group % 3 + 1));
  }
  EXPECT_EQ(p.index.groups[4].label(), "fluid.bulk_velocity_m_per_s=1.0 contact.restitution=0.6");
}

// A member's status from how it ended: a member that the ensemble's forwarded stop ends by
// the signal itself (it had not yet installed its handler) was interrupted, not failed; the
// same signal from elsewhere is a failure.
TEST(MemberOutcome, AForwardedStopThatKillsAMemberIsAnInterruption) {
  MemberOutcome o;
  o.exit_status = 0;
  o.signal = 0;
  EXPECT_EQ(o.status(), "completed");
  o.exit_status = 2;
  EXPECT_EQ(o.status(), "interrupted");
  o.exit_status = -1;
  o.signal = SIGTERM;
  EXPECT_EQ(o.status(), "failed");
  o.stop_forwarded = true;
  EXPECT_EQ(o.status(), "interrupted");
  o.signal = SIGKILL;
  EXPECT_EQ(o.status(), "failed");
  o.signal = 0;
  o.exit_status = 3;
  EXPECT_EQ(o.status(), "failed");
}

}  // namespace
}  // namespace afloc::ensemble

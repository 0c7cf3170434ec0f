// Bad cases are refused before the run starts, with file:line, group, key and the reason;
// extreme scenes either run or are refused with a clear reason.
#include <gtest/gtest.h>

#include <string>

#include "app/case_definition.hpp"
#include "app/scene_setup.hpp"
#include "io/case_schema.hpp"

namespace afloc::app {
namespace {

const char* kBase = R"(&run end_time_s = 1e-6 /
&domain length_m = 4e-5, width_m = 2e-5 /
&fluid bulk_velocity_m_per_s = 0.5 /
&particles count = 20 /
&contact /
&drag /
)";

std::string scene_error(const std::string& extra, const std::string& replace_from = "",
                        const std::string& replace_to = "") {
  std::string text = std::string(kBase) + extra;
  if (!replace_from.empty()) text.replace(text.find(replace_from), replace_from.size(), replace_to);
  try {
    const io::Case c = io::parse_case(text, "case.nml", case_schema());
    (void)build_scene(c);
  } catch (const io::CaseError& e) {
    return e.what();
  }
  return "";
}

TEST(CaseErrors, MisspelledKeyNamesTheLineAndTheClosestKey) {
  const std::string e = scene_error("&coalescence\n  energy_barier_J = 1e-20\n/\n");
  EXPECT_NE(e.find("case.nml:8: &coalescence energy_barier_J"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'energy_barrier_J'"), std::string::npos) << e;
}

TEST(CaseErrors, TimeStepThatDoesNotResolveContactsIsRefusedAtItsKey) {
  const std::string e = scene_error("", "count = 20", "count = 20, time_step_s = 1e-9");
  EXPECT_NE(e.find("case.nml:4: &particles time_step_s"), std::string::npos) << e;
  EXPECT_NE(e.find("t_c = 2.016e-09 s"), std::string::npos) << e;
}

TEST(CaseErrors, TurbulentBulkVelocityIsRefused) {
  // the paper's width: Re = rho U 2W / mu = 6070 at 10 m/s
  std::string text = std::string(kBase);
  text.replace(text.find("width_m = 2e-5"), 14, "width_m = 1.2e-4");
  text.replace(text.find("bulk_velocity_m_per_s = 0.5"), 27, "bulk_velocity_m_per_s = 10.0");
  std::string e;
  try {
    (void)build_scene(io::parse_case(text, "case.nml", case_schema()));
  } catch (const io::CaseError& err) {
    e = err.what();
  }
  EXPECT_NE(e.find("&fluid bulk_velocity_m_per_s"), std::string::npos) << e;
  EXPECT_NE(e.find("turbulent"), std::string::npos) << e;
}

TEST(CaseErrors, AreaFractionNearJammingIsRefused) {
  const std::string e = scene_error("", "count = 20", "count = 600");  // area fraction 0.59
  EXPECT_NE(e.find("&particles count"), std::string::npos) << e;
  EXPECT_NE(e.find("jams"), std::string::npos) << e;
}

TEST(CaseErrors, FluidStepBeyondTheCourantLimitIsRefused) {
  const std::string e = scene_error("&coupling fluid_time_step_s = 1e-5, cells_x = 8, cells_y = 4 /\n");
  EXPECT_NE(e.find("&coupling fluid_time_step_s"), std::string::npos) << e;
  EXPECT_NE(e.find("Courant"), std::string::npos) << e;
}

TEST(CaseErrors, FluidCellsSmallerThanAPrimaryAreRefused) {
  const std::string e = scene_error("&coupling cells_x = 80, cells_y = 4 /\n");
  EXPECT_NE(e.find("&coupling cells_x"), std::string::npos) << e;
}

TEST(CaseErrors, ShippedCasesAreValid) {
  for (const char* name : {"default", "paper_u050", "paper_u075", "paper_u100"}) {
    const std::string path = std::string(AFLOC_SOURCE_DIR) + "/cases/" + name + ".nml";
    EXPECT_NO_THROW((void)io::load_case(path, case_schema())) << path;
  }
  EXPECT_NO_THROW((void)io::parse_case(default_case_text(), "default", case_schema()));
}

}  // namespace
}  // namespace afloc::app

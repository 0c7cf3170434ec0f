// A particle time step that does not resolve the contact duration is refused before the run,
// with the numbers that show why.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "dem_test_scene.hpp"

namespace afloc::dem {
namespace {

TEST(TimeStepGuard, RefusesAStepAboveAFractionOfTheContactDuration) {
  DemParameters q = testing::frictionless_parameters(0.5, 1e-9);  // t_c = 2e-9 s: 2 steps
  q.min_steps_per_contact = 10;
  DemSystem dem(q);
  dem.add_primary(10e-6, 10e-6, testing::kRadius, testing::kDensity, 0, 0);
  try {
    dem.initialise();
    FAIL() << "a 1e-9 s step was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("1e-09 s"), std::string::npos) << what;       // the step
    EXPECT_NE(what.find("t_c = 2.016e-09 s"), std::string::npos) << what;  // the contact time
    EXPECT_NE(what.find("<= 2.016e-10 s"), std::string::npos) << what;     // the limit
  }
}

TEST(TimeStepGuard, AcceptsThePaperStep) {
  DemParameters q = testing::frictionless_parameters(0.5, 1e-10);
  q.min_steps_per_contact = 10;
  DemSystem dem(q);
  dem.add_primary(10e-6, 10e-6, testing::kRadius, testing::kDensity, 0, 0);
  EXPECT_NO_THROW(dem.initialise());
}

}  // namespace
}  // namespace afloc::dem

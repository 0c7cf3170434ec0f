// Floc growth in the paper's scene (floc_channel_scene.hpp, primaries at random): runs the DEM
// with coalescence and fragmentation on and prints the floc time series (the run-folder
// columns of issue 4) every interval, then writes the last PSD snapshot.
//   flocs_channel_growth [end_time_s = 1e-4] [interval_s = 1e-5] [psd_path = psd_final.csv]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "floc_channel_scene.hpp"
#include "flocs/floc_measures.hpp"

int main(int argc, char** argv) {
  using namespace afloc;
  const Real t_end = argc > 1 ? std::atof(argv[1]) : 1e-4;
  const Real interval = argc > 2 ? std::atof(argv[2]) : 1e-5;
  const std::string psd_path = argc > 3 ? argv[3] : "psd_final.csv";
  bench::FlocChannel s = bench::make_floc_channel(5000, 1);
  const auto wall0 = std::chrono::steady_clock::now();
  std::printf(
      "time_s,floc_count,mean_primaries_per_floc,mean_floc_radius_over_Rp,collision_attempts,"
      "collision_successes,collision_efficiency,bonds,breakages,wall_s\n");
  for (Real t = 0;; t += interval) {
    if (t > 0) s.dem->advance_to(t);
    const auto m = flocs::measure_flocs(*s.dem, flocs::FlocRadius::gyration);
    const auto& st = s.state->statistics();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    std::printf("%.6e,%d,%.6f,%.6f,%llu,%llu,%.4f,%lld,%llu,%.1f\n", t, m.floc_count,
                m.mean_primaries_per_floc, m.mean_floc_radius_over_Rp,
                static_cast<unsigned long long>(st.collision_attempts),
                static_cast<unsigned long long>(st.collision_successes), st.collision_efficiency(),
                static_cast<long long>(s.state->bonds().bond_count()),
                static_cast<unsigned long long>(st.breakages), wall);
    std::fflush(stdout);
    if (t >= t_end * (1 - 1e-9)) {
      flocs::write_psd_file(psd_path, t, m);
      break;
    }
  }
  std::printf("# coalescence %.3f s, fragmentation %.3f s of %.1f s wall\n", s.times->coalescence_s,
              s.times->fragmentation_s,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
  return 0;
}

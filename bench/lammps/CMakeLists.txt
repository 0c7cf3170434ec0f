# Side by side with LAMMPS (issue 12): the data-file writer that gives LAMMPS our seeded
# starting state; run_side_by_side.sh runs bench_dem_channel, bench_flocs_channel and lmp.
add_executable(write_lammps_data write_lammps_data.cpp)
target_link_libraries(write_lammps_data PRIVATE afloc_bench_flocs_scene afloc_flocs afloc_dem
  afloc_drag afloc_flow)

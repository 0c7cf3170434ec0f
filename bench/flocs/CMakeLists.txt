# Flocs (issue 4): the paper's 5000 primaries in the prescribed half channel with coalescence
# and fragmentation on (benchmark), and a growth run that prints the floc time series.
add_library(afloc_bench_flocs_scene INTERFACE)
target_include_directories(afloc_bench_flocs_scene INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(bench_flocs_channel bench_flocs_channel.cpp)
target_link_libraries(bench_flocs_channel PRIVATE afloc_bench_flocs_scene afloc_flocs afloc_dem
  afloc_drag afloc_flow benchmark::benchmark)

add_executable(flocs_channel_growth flocs_channel_growth.cpp)
target_link_libraries(flocs_channel_growth PRIVATE afloc_bench_flocs_scene afloc_flocs afloc_dem
  afloc_drag afloc_flow)

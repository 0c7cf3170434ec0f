# Examples of the porous-flow library, built against the INSTALLED package (find_package), as any
# other project would: tests/flow/install_examples.cmake installs, configures, builds and runs them.
cmake_minimum_required(VERSION 3.20)
project(porousflow_examples LANGUAGES C Fortran)
find_package(PorousFlow REQUIRED)
enable_testing()

add_executable(lid_driven_cavity lid_driven_cavity.f90)
target_link_libraries(lid_driven_cavity PRIVATE PorousFlow::porousflow)
add_test(NAME lid_driven_cavity COMMAND lid_driven_cavity)

add_executable(porous_block_channel porous_block_channel.c)
target_link_libraries(porous_block_channel PRIVATE PorousFlow::porousflow m)
add_test(NAME porous_block_channel COMMAND porous_block_channel)

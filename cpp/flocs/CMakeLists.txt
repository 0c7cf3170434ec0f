# Rigid multi-sphere flocs (Eq 7-9), coalescence by the energy barrier (Eq 10-13),
# fragmentation by internal bond forces (Eq 14-15), floc measures (Eq 21-22). docs/flocs.md.
add_library(afloc_flocs
  bond_graph.cpp
  rigid_floc.cpp
  bond_forces.cpp
  floc_state.cpp
  coalescence_energy_barrier.cpp
  fragmentation_bond_strength.cpp
  floc_measures.cpp
  floc_event_log.cpp
  floc_modules.cpp)
target_link_libraries(afloc_flocs PUBLIC afloc_dem afloc_io afloc_core Eigen3::Eigen)
target_compile_options(afloc_flocs PRIVATE ${AFLOC_WARNINGS})

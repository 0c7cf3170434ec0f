afloc_add_gtest(test_flocs_unit LABEL unit
  SOURCES test_bond_graph.cpp test_floc_measures.cpp test_encounters.cpp
  LIBS afloc_flocs afloc_dem afloc_drag afloc_flow)
afloc_add_gtest(test_flocs_verification LABEL verification
  SOURCES test_rigid_floc.cpp test_coalescence.cpp test_bond_forces.cpp test_fragmentation.cpp
          test_floc_rotation.cpp test_multirate_flocs.cpp test_hydrodynamic_torque.cpp
          test_held_floc_sample.cpp test_heavy_fine_steps.cpp
  LIBS afloc_flocs afloc_dem afloc_drag afloc_flow)
# The 10,000-encounter comparison of the multi-rate integrator (about 25 s): slow label.
afloc_add_gtest(test_flocs_slow LABEL slow
  SOURCES test_multirate_flocs.cpp
  LIBS afloc_flocs afloc_dem afloc_drag afloc_flow)
target_compile_definitions(test_flocs_slow PRIVATE AFLOC_SLOW_ENCOUNTERS)

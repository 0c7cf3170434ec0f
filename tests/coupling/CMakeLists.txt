afloc_add_gtest(test_coupling_unit LABEL unit
  SOURCES test_porosity.cpp test_staggered_transfer.cpp test_sampling.cpp test_scene_stepper.cpp
  LIBS afloc_coupling afloc_dem afloc_flow_solver)
afloc_add_gtest(test_coupling_verification LABEL verification
  SOURCES test_momentum_exchange.cpp test_semi_implicit_exchange.cpp test_coupled_poiseuille.cpp
          test_dense_cell_exchange.cpp
  LIBS afloc_coupling afloc_dem afloc_drag afloc_flow)

add_library(afloc_dem
  particle_store.cpp
  nbs_search.cpp
  contact_list.cpp
  dem_system.cpp
  dem_reorder.cpp
  free_flight.cpp
  held_floc_sample.cpp
  fine_step_clusters.cpp
  reach_test.cpp
  multirate_step.cpp
  placement.cpp
  parallel.cpp
  body_merge.cpp
  spatial_order.cpp
  dem_checkpoint.cpp)
target_link_libraries(afloc_dem PUBLIC afloc_core afloc_io)  # afloc_io: the checkpoint archive
target_compile_options(afloc_dem PRIVATE ${AFLOC_WARNINGS})
if(OpenMP_CXX_FOUND)  # PUBLIC: the drag and coupling passes thread through dem/parallel.hpp
  target_link_libraries(afloc_dem PUBLIC OpenMP::OpenMP_CXX)
endif()

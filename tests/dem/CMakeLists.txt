afloc_add_gtest(test_dem_unit LABEL unit
  SOURCES test_nbs_search.cpp test_time_step_guard.cpp test_placement.cpp test_drag_cache.cpp test_body_merge.cpp
  LIBS afloc_dem afloc_drag afloc_flow)
afloc_add_gtest(test_dem_verification LABEL verification
  SOURCES test_normal_contact.cpp test_tangential_contact.cpp test_energy_conservation.cpp
          test_periodic_contact.cpp test_drag_relaxation.cpp test_multirate.cpp test_contact_onset.cpp
  LIBS afloc_dem afloc_drag afloc_flow)
# Threads (dem/parallel.hpp): one and two threads give bit-identical runs.
afloc_add_gtest(test_threads LABEL unit
  SOURCES test_threads.cpp
  LIBS afloc_app)
# Re-sorts of the stores into spatial order (dem/spatial_order.hpp, DemSystem::reorder).
# and the contact list kept across merges (dem/contact_list.hpp).
afloc_add_gtest(test_spatial_order LABEL unit
  SOURCES test_spatial_order.cpp test_contact_list_across_merges.cpp
  LIBS afloc_app afloc_analysis)

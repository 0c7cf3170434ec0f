afloc_add_gtest(test_app_cases LABEL unit
  SOURCES test_case_errors.cpp
  LIBS afloc_app)
afloc_add_gtest(test_app_runs LABEL verification
  SOURCES test_scene_runs.cpp test_restart.cpp
  LIBS afloc_app)

# Every shipped case validates.
file(GLOB afloc_cases ${PROJECT_SOURCE_DIR}/cases/*.nml)
foreach(case_file ${afloc_cases})
  get_filename_component(case_name ${case_file} NAME_WE)
  add_test(NAME cli_check_${case_name} COMMAND asphaltene-floc check ${case_file})
  set_tests_properties(cli_check_${case_name} PROPERTIES LABELS unit)
endforeach()
# A misspelled key is refused with its line and the closest valid key.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/misspelled.nml
  "&run end_time_s = 1e-6 /\n&domain /\n&fluid /\n&particles count = 10 /\n&contact\n  spring_constnt_N_per_m = 800\n/\n")
add_test(NAME cli_check_rejects_misspelled_key
  COMMAND asphaltene-floc check ${CMAKE_CURRENT_BINARY_DIR}/misspelled.nml)
set_tests_properties(cli_check_rejects_misspelled_key PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "misspelled.nml:6: &contact spring_constnt_N_per_m: unknown key; did you mean 'spring_constant_N_per_m'")
add_test(NAME cli_check_exit_code_on_error
  COMMAND asphaltene-floc check ${CMAKE_CURRENT_BINARY_DIR}/misspelled.nml)
set_tests_properties(cli_check_exit_code_on_error PROPERTIES LABELS unit WILL_FAIL TRUE)

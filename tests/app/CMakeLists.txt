afloc_add_gtest(test_app_cases LABEL unit
  SOURCES test_case_errors.cpp test_case_config.cpp
  LIBS afloc_app afloc_analysis)
afloc_add_gtest(test_app_failures LABEL unit
  SOURCES test_run_failures.cpp
  LIBS afloc_app)
afloc_add_gtest(test_app_equilibrium LABEL unit
  SOURCES test_stop_at_equilibrium.cpp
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

# An end time that is not finite is refused (exit code 1) instead of running forever.
foreach(bad inf 1e400 nan)
  add_test(NAME cli_run_refuses_end_time_${bad}
    COMMAND sh -c "out=$('$<TARGET_FILE:asphaltene-floc>' run --end-time ${bad} --out '${CMAKE_CURRENT_BINARY_DIR}/cli_refused' 2>&1); rc=$?; echo \"$out\"; test $rc -eq 1 && echo \"$out\" | grep -q 'positive, finite time'")
  set_tests_properties(cli_run_refuses_end_time_${bad} PROPERTIES LABELS unit TIMEOUT 30)
endforeach()
# A folder given as the case file is said to be one (it used to read as an empty case).
add_test(NAME cli_check_folder_as_case
  COMMAND sh -c "out=$('$<TARGET_FILE:asphaltene-floc>' check '${CMAKE_CURRENT_BINARY_DIR}' 2>&1); rc=$?; echo \"$out\"; test $rc -eq 1 && echo \"$out\" | grep -q 'is a folder, not a case file'")
set_tests_properties(cli_check_folder_as_case PROPERTIES LABELS unit)

# The three paper cases run end to end with the coupled flow (a microsecond each: 10^4 DEM
# steps of 5000 primaries and 10 fluid steps), and `compare` writes its report on a shortened
# run of the built-in default case.
foreach(case_name paper_u050 paper_u075 paper_u100)
  add_test(NAME cli_run_${case_name}
    COMMAND asphaltene-floc run ${PROJECT_SOURCE_DIR}/cases/${case_name}.nml --end-time 1e-6
            --out ${CMAKE_CURRENT_BINARY_DIR}/cli_runs)
  set_tests_properties(cli_run_${case_name} PROPERTIES LABELS verification
    PASS_REGULAR_EXPRESSION "run completed: 10000 DEM steps")
endforeach()
add_test(NAME cli_run_default_short
  COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/cli_default' && '$<TARGET_FILE:asphaltene-floc>' run --end-time 2e-5 --out '${CMAKE_CURRENT_BINARY_DIR}/cli_default'")
set_tests_properties(cli_run_default_short PROPERTIES LABELS verification FIXTURES_SETUP default_run
  PASS_REGULAR_EXPRESSION "run completed")
add_test(NAME cli_compare_default
  COMMAND sh -c "asphaltene_floc='$<TARGET_FILE:asphaltene-floc>'; run=$(ls -d ${CMAKE_CURRENT_BINARY_DIR}/cli_default/default-* | tail -n 1); \"$asphaltene_floc\" compare \"$run\" && test -s \"$run/compare/compare.md\" && test -s \"$run/compare/summary.csv\"")
set_tests_properties(cli_compare_default PROPERTIES LABELS verification FIXTURES_REQUIRED default_run)
# compare reads its population balance from the run's &reference group: a name there that no
# registry knows stops compare with the file, line, group and key.
add_test(NAME cli_compare_reference_group
  COMMAND sh -c "exe='$<TARGET_FILE:asphaltene-floc>'; src=$(ls -d ${CMAKE_CURRENT_BINARY_DIR}/cli_default/default-* | tail -n 1); dst='${CMAKE_CURRENT_BINARY_DIR}/cli_reference'; rm -rf \"$dst\" && cp -r \"$src\" \"$dst\" && rm -rf \"$dst/compare\" && printf \"&reference\\n  daughters = 'halves'\\n/\\n\" >> \"$dst/case_resolved.nml\"; out=$(\"$exe\" compare \"$dst\" 2>&1); rc=$?; echo \"$out\"; test $rc -ne 0 && echo \"$out\" | grep -q 'case_resolved.nml:[0-9]*: &reference daughters'")
set_tests_properties(cli_compare_reference_group PROPERTIES LABELS verification FIXTURES_REQUIRED default_run)

# SIGINT stops a run cleanly: exit status 2, a checkpoint, "interrupted" in the manifest; the
# run then resumes from that checkpoint.
# The restart ends 2e-5 s past the stop read from the run's log (cli_sigint.sh), whatever the
# speed of the machine: a restart that ends before its checkpoint is refused with exit 1
# (docs/checkpoint.md).
add_test(NAME cli_sigint_checkpoint_and_resume
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_sigint.sh $<TARGET_FILE:asphaltene-floc> ${CMAKE_CURRENT_BINARY_DIR}/cli_sigint)
set_tests_properties(cli_sigint_checkpoint_and_resume PROPERTIES LABELS verification TIMEOUT 300)

# The whole built-in default case and its comparison report (about a minute): left out of CI.
add_test(NAME slow_default_case_and_compare
  COMMAND sh -c "dir='${CMAKE_CURRENT_BINARY_DIR}/slow_default'; exe='$<TARGET_FILE:asphaltene-floc>'; rm -rf \"$dir\"; \"$exe\" run --out \"$dir\" && run=$(ls -d \"$dir\"/default-* | tail -n 1) && \"$exe\" compare \"$run\" && test -s \"$run/compare/fig04_mean_radius_and_primaries.png\"")
set_tests_properties(slow_default_case_and_compare PROPERTIES LABELS slow TIMEOUT 900)

# docs/results.md's pipeline (scripts/results/): the verdict logic on synthetic inputs (unit),
# and the whole study in its reduced mode into a temporary folder (slow: about 5 CPU minutes;
# needs python3-matplotlib and python3-numpy, installed by scripts/bootstrap.sh).
set(afloc_results_python /usr/bin/python3)
if(NOT EXISTS ${afloc_results_python})
  set(afloc_results_python python3)
endif()
add_test(NAME results.verdict_logic
  COMMAND ${afloc_results_python} -m unittest -v test_verdicts
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(results.verdict_logic PROPERTIES LABELS unit TIMEOUT 60 ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)

add_test(NAME results.reduced_study
  COMMAND sh -c "dir='${CMAKE_CURRENT_BINARY_DIR}/reduced_study'; rm -rf \"$dir\" && bash '${PROJECT_SOURCE_DIR}/scripts/results/run_study.sh' --reduced --out \"$dir\" --binary '$<TARGET_FILE:asphaltene-floc>' && ${afloc_results_python} '${PROJECT_SOURCE_DIR}/scripts/results/make_results.py' --study \"$dir\" && ${afloc_results_python} '${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.py' \"$dir/tables\" \"$dir/figures\"")
set_tests_properties(results.reduced_study PROPERTIES LABELS slow TIMEOUT 3600 ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)

add_test(NAME results.assemble_study
  COMMAND ${afloc_results_python} -m unittest -v test_assemble_study
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(results.assemble_study PROPERTIES LABELS unit TIMEOUT 60 ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)

# ctest script: install the porousflow component, then build and run examples/ against it.
file(REMOVE_RECURSE ${PREFIX} ${EXAMPLES_BUILD})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --component porousflow --prefix ${PREFIX})
run(${CMAKE_COMMAND} -S ${EXAMPLES_SRC} -B ${EXAMPLES_BUILD} -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_Fortran_COMPILER=${Fortran_COMPILER})
run(${CMAKE_COMMAND} --build ${EXAMPLES_BUILD})
run(${CMAKE_CTEST_COMMAND} --test-dir ${EXAMPLES_BUILD} --output-on-failure)

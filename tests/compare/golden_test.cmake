# One golden regression check: run MODEL on CASE into OUT, diff against GOLDEN.
# cmake -DSX=... -DMODEL=analytic|ode|linkage -DCASE=... -DGOLDEN=... -DOUT=... -P golden_test.cmake
file(REMOVE_RECURSE ${OUT})
set(run_args ${MODEL} ${CASE} -o ${OUT})
if(MODEL STREQUAL "analytic" OR MODEL STREQUAL "linkage")
  list(APPEND run_args -q)
elseif(MODEL STREQUAL "ode")
  file(READ ${GOLDEN}/dt.txt dt)
  string(STRIP "${dt}" dt)
  list(APPEND run_args --dt ${dt})
endif()
execute_process(COMMAND ${SX} ${run_args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE errout)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${SX} ${run_args}: exit ${rc}\n${out}${errout}")
endif()
execute_process(COMMAND ${SX} diff ${OUT} ${GOLDEN} --subset --tolerances ${GOLDEN}/tolerances.csv --top 8
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE errout)
message("${out}${errout}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "golden mismatch (exit ${rc}): if the change is intended, regenerate "
                      "with tools/regen-golden.sh and commit the new data/golden/")
endif()

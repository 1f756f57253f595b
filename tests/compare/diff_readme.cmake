# The README's diff example as a user runs it:
#   cmake -DSX=scissor-xval -DCASES=data/cases -DOUT=DIR -P diff_readme.cmake
# `diff out/paper out/ode --rel 1e-3` of the analytic paper case against `ode --dt 1e-4`
# passes (exit 0): the pinned hinges (exactly 0 in one run, ~1e-8 off in the other) are
# within the magnitude floor. Without the floor (--floor 0) it fails, and so do a
# relative test far below the ODE model's error (--rel 1e-7 on one force column) and a
# different mechanism (the slider-mass case): exit 1.
file(REMOVE_RECURSE ${OUT})
function(run expect)
  execute_process(COMMAND ${SX} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL ${expect})
    message(FATAL_ERROR "scissor-xval ${ARGN}: exit ${rc}, expected ${expect}\n${out}${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()
run(0 analytic ${CASES}/paper.ini -o ${OUT}/paper -q)
run(0 ode ${CASES}/paper.ini -o ${OUT}/ode --dt 1e-4)
run(0 analytic ${CASES}/slider-mass.ini -o ${OUT}/slider -q)
run(0 diff ${OUT}/paper ${OUT}/ode --rel 1e-3)
if(NOT last_out MATCHES "^PASS: 0 of 129 columns" OR NOT last_out MATCHES "floors")
  message(FATAL_ERROR "unexpected output:\n${last_out}")
endif()
run(0 diff ${OUT}/paper ${OUT}/ode --rel 1e-3 -q)
if(last_out MATCHES "floors")
  message(FATAL_ERROR "-q printed more than the summary:\n${last_out}")
endif()
run(1 diff ${OUT}/paper ${OUT}/ode --rel 1e-3 --floor 0 -q)
run(1 diff ${OUT}/paper ${OUT}/ode --rel 1e-7 --columns k_1_fx -q)
run(1 diff ${OUT}/paper ${OUT}/slider --rel 1e-3 -q)
run(2 diff ${OUT}/paper ${OUT}/ode --floor 2)

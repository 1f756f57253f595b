# Golden regression: one CTest entry per case and model. A fresh run is diffed
# against data/golden/<case>/<model>/ on the golden's time grid (diff --subset: the
# golden keeps every 20th sample plus the stop row; the fresh run is not decimated),
# with the per-column tolerances in data/golden/<case>/<model>/tolerances.csv.
# Regenerate on purpose with tools/regen-golden.sh (see data/golden/README.md).
add_executable(sx-golden sx_golden.c)
target_link_libraries(sx-golden PRIVATE sx_compare)

file(GLOB SX_GOLDEN_CASES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/cases/*.ini)
set(SX_GOLDEN_MODELS analytic)
if(SX_WITH_ODE)
  list(APPEND SX_GOLDEN_MODELS ode)
endif()
foreach(case_file ${SX_GOLDEN_CASES})
  get_filename_component(case ${case_file} NAME_WE)
  # units of their own ([unit.T]): only the general IC solver models them
  file(STRINGS ${case_file} unit_sections REGEX "^\\[unit\\.")
  # every case also by the general IC solver (linkage/): units of their own by it alone
  set(models ${SX_GOLDEN_MODELS} linkage)
  if(unit_sections)
    set(models linkage)
  endif()
  foreach(model ${models})
    set(golden ${PROJECT_SOURCE_DIR}/data/golden/${case}/${model})
    set(test golden.${model}.${case})
    add_test(NAME ${test}
             COMMAND ${CMAKE_COMMAND} -DSX=$<TARGET_FILE:scissor-xval> -DMODEL=${model}
                     -DCASE=${case_file} -DGOLDEN=${golden}
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/golden-runs/${case}/${model}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/golden_test.cmake)
    if(NOT EXISTS ${golden}/trajectory.csv)
      # No golden data (the model could not run this case when it was regenerated):
      # reported as "Disabled", never silently passed.
      set_tests_properties(${test} PROPERTIES DISABLED TRUE)
    endif()
  endforeach()
endforeach()

add_custom_target(regen-golden
  COMMAND ${PROJECT_SOURCE_DIR}/tools/regen-golden.sh ${CMAKE_BINARY_DIR}
  DEPENDS scissor-xval sx-golden
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "Regenerating data/golden/ from fresh runs (on purpose only)"
  USES_TERMINAL)

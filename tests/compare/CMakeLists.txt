# Tests of compare/: the diff engine (library and CLI exit codes), golden regression.
add_executable(test_compare_diff test_diff.c)
target_link_libraries(test_compare_diff PRIVATE sx_compare)
target_include_directories(test_compare_diff PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)

set(SX_DIFF_FIXTURES ${CMAKE_CURRENT_BINARY_DIR}/diff-fixtures)
add_test(NAME compare.diff.library COMMAND test_compare_diff ${SX_DIFF_FIXTURES})
set_tests_properties(compare.diff.library PROPERTIES FIXTURES_SETUP diff_fixtures)

# CLI exit codes: 0 pass, 1 fail, 2 bad input.
function(sx_diff_cli_test name expect)
  add_test(NAME compare.diff.cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXPECT=${expect} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake
                   $<TARGET_FILE:scissor-xval> diff ${ARGN})
  set_tests_properties(compare.diff.cli.${name} PROPERTIES FIXTURES_REQUIRED diff_fixtures)
endfunction()
sx_diff_cli_test(same 0 ${SX_DIFF_FIXTURES}/same-a ${SX_DIFF_FIXTURES}/same-b --abs 0 --rel 0)
sx_diff_cli_test(off 1 ${SX_DIFF_FIXTURES}/same-a ${SX_DIFF_FIXTURES}/off)
sx_diff_cli_test(off-abs 0 ${SX_DIFF_FIXTURES}/same-a ${SX_DIFF_FIXTURES}/off --abs 2e-6)
sx_diff_cli_test(off-columns 0 ${SX_DIFF_FIXTURES}/same-a ${SX_DIFF_FIXTURES}/off --columns "omega,*_fx")
sx_diff_cli_test(grid 2 ${SX_DIFF_FIXTURES}/same-a ${SX_DIFF_FIXTURES}/grid)
sx_diff_cli_test(badcol 2 ${SX_DIFF_FIXTURES}/same-a ${SX_DIFF_FIXTURES}/badcol)
sx_diff_cli_test(nan 2 ${SX_DIFF_FIXTURES}/same-a ${SX_DIFF_FIXTURES}/nan)
sx_diff_cli_test(missing 2 ${SX_DIFF_FIXTURES}/same-a ${SX_DIFF_FIXTURES}/nosuch)
sx_diff_cli_test(badglob 2 ${SX_DIFF_FIXTURES}/same-a ${SX_DIFF_FIXTURES}/off --columns "nosuch")
sx_diff_cli_test(usage 2 ${SX_DIFF_FIXTURES}/same-a)
sx_diff_cli_test(help 0 --help)

# diff on another tool's results (foreign-style files generated from analytic runs)
add_executable(test_compare_foreign test_foreign.c)
target_link_libraries(test_compare_foreign PRIVATE sx_compare)
target_include_directories(test_compare_foreign PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME compare.diff.foreign
         COMMAND test_compare_foreign ${PROJECT_SOURCE_DIR}/data/cases/units-1.ini
                 ${CMAKE_CURRENT_BINARY_DIR}/diff-foreign)
# the same from the CLI: exit codes, notes, --require, FILE:LINE errors, grids, floors
add_test(NAME compare.diff.foreign-cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/diff_foreign_cli.sh $<TARGET_FILE:scissor-xval>
                 ${PROJECT_SOURCE_DIR}/data/cases)

# diff passes only what it compared (rows outside the other run's span,
# columns a run lacks, the unit rule of compare --external, --tolerances globs, the
# zero quantities of the static case, --csv number text)
add_test(NAME compare.diff.coverage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/diff_coverage_cli.sh $<TARGET_FILE:scissor-xval>
                 ${PROJECT_SOURCE_DIR}/data/cases)

add_executable(test_compare_study test_study.c)
target_link_libraries(test_compare_study PRIVATE sx_compare)
target_include_directories(test_compare_study PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests
                           ${PROJECT_SOURCE_DIR}/compare) # study_internal.h
add_test(NAME compare.study.rk4 COMMAND test_compare_study ${PROJECT_SOURCE_DIR}/data/cases/paper.ini)

add_executable(test_compare_probe test_probe.c)
target_link_libraries(test_compare_probe PRIVATE sx_compare)
target_include_directories(test_compare_probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME compare.probe COMMAND test_compare_probe ${PROJECT_SOURCE_DIR}/data/cases/paper.ini)

find_program(SX_GNUPLOT gnuplot)
if(SX_GNUPLOT)
  add_test(NAME compare.smoke
           COMMAND ${CMAKE_COMMAND} -DSX=$<TARGET_FILE:scissor-xval>
                   -DCASE=${PROJECT_SOURCE_DIR}/data/cases/units-1.ini
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/compare-smoke
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_smoke.cmake)
  set(SX_PAPER_PLOTS "")
else()
  set(SX_PAPER_PLOTS -DNO_GNUPLOT=1)
endif()
# the paper case over the default ladder passes its [tolerances] (exit 0) and writes
# the report (and the plots, with gnuplot)
add_test(NAME compare.paper
         COMMAND ${CMAKE_COMMAND} -DSX=$<TARGET_FILE:scissor-xval> -DDT=default
                 ${SX_PAPER_PLOTS}
                 -DCASE=${PROJECT_SOURCE_DIR}/data/cases/paper.ini
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/compare-paper
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_smoke.cmake)
# the README's diff example (analytic vs ode --dt 1e-4 at --rel 1e-3) passes
add_test(NAME compare.diff.readme
         COMMAND ${CMAKE_COMMAND} -DSX=$<TARGET_FILE:scissor-xval>
                 -DCASES=${PROJECT_SOURCE_DIR}/data/cases
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/diff-readme
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/diff_readme.cmake)
add_test(NAME compare.smoke.no-gnuplot
         COMMAND ${CMAKE_COMMAND} -DSX=$<TARGET_FILE:scissor-xval> -DNO_GNUPLOT=1
                 -DCASE=${PROJECT_SOURCE_DIR}/data/cases/units-1.ini
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/compare-smoke-no-gnuplot
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_smoke.cmake)

include(${CMAKE_CURRENT_SOURCE_DIR}/golden.cmake)
# compare on the motion-mode example (short ladder) and the diff of the two
# models' inverse dynamics (drive force, base wrench, orders, stop at T)
add_test(NAME compare.smooth
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_smooth_test.sh
                 $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data/cases)
# the README's "Smooth deployment" example (scissor-xval drives on paper.ini) against
# the independent figures
add_test(NAME compare.smooth-deployment
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/smooth_deployment_test.sh
                 $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR})
# scissor-xval drives on six units under gravity against the direct runs
# (summary.json's peaks, an awk binning of their forces.csv for the envelope)
# Figs. 5-8 and the trajectory figure draw and key every engine that ran; Fig. 8
# every joint group (plots.gp against the run directories)
add_test(NAME compare.figures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_figures_test.sh
                 $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data/cases)
add_test(NAME compare.drives
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/drives_test.sh
                 $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data/cases)

# the multi-engine study (ODE and the RK4 self-check): work-precision.csv
# against the runs' files, the cheapest-run sentence, --external, jobs 1 vs 2
add_executable(test_compare_engines test_engines.c)
target_link_libraries(test_compare_engines PRIVATE sx_compare)
target_include_directories(test_compare_engines PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests
                                                        ${PROJECT_SOURCE_DIR}/compare) # models.h
add_test(NAME compare.engines COMMAND test_compare_engines ${PROJECT_SOURCE_DIR}/data/cases/paper.ini
         ${CMAKE_CURRENT_BINARY_DIR}/engines-work)
# compare --external with a foreign-style run (columns dropped, reordered, extra, comments,
# another grid, no stop flag) against a direct computation; a coarser grid; bad DIRs
add_test(NAME compare.external
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/external_test.sh
                 $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data/cases)
# the CLI: --engines subsets, bad names and options (exit 2), --external, the report
add_test(NAME compare.engines.cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_engines_test.sh
                 $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data/cases)
# compare says what it found: -q's verdict line, a second study into the same
# directory, a static case (scales, rounding, the audit), eq. 35's residuals, floors
add_test(NAME compare.findings
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_findings_test.sh
                 $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data/cases)
# compare resumes: an identical study reuses every run (files and tables
# unchanged), damaged runs, another ladder, case or --fresh do not reuse
add_test(NAME compare.resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_resume_test.sh
                 $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data/cases)

# Without ODE (SX_WITH_ODE=OFF) the tests above that run it (the default ladder, ode
# runs in their scripts, the probe) are reported as "Disabled", never silently passed.
if(NOT SX_WITH_ODE)
  set(sx_needs_ode compare.diff.coverage compare.probe compare.paper compare.diff.readme
                   compare.smoke.no-gnuplot compare.smooth compare.engines compare.external
                   compare.engines.cli compare.findings compare.resume)
  if(SX_GNUPLOT)
    list(APPEND sx_needs_ode compare.smoke)
  endif()
  set_tests_properties(${sx_needs_ode} PROPERTIES DISABLED TRUE)
elseif(NOT SX_WITH_MUJOCO)
  set_tests_properties(compare.engines.cli PROPERTIES DISABLED TRUE) # --engines mujoco
endif()
# drives with ODE and MuJoCo beside the analytic model; compare's figures of three engines
if(NOT SX_WITH_ODE OR NOT SX_WITH_SIMBODY OR NOT SX_WITH_MUJOCO)
  set_tests_properties(compare.smooth-deployment compare.figures PROPERTIES DISABLED TRUE)
endif()
# every module in layers: no include or call circle between their files
# (the include graph and the call graph of the objects just built, nm), no public
# header over 300 lines, no function over 100 (scripts/include-graph; main had five call
# circles, compare.h 894 lines, sx_compare_study_run 266; then sx_linkage_solve 190,
# sx_result_read 148, the scissor linkage's build 129 outside compare/ and cli/)
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME compare.layers
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/include-graph
                   ${PROJECT_BINARY_DIR} --module compare --module cli --module mechanism
                   --module analytic --module linkage --module benchmark --module odesim
                   --module mujoco --module simbody --module sweep --module drives
                   --module clearance --max-header-lines 300 --max-function-lines 100)
endif()

# diff compares the units' own angles (theta_2..theta_N, omega_2..omega_N) of a case with
# units of their own as columns of their own
add_test(NAME compare.diff.unit-angles
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/diff_unit_angles.sh $<TARGET_FILE:scissor-xval>
                 ${PROJECT_SOURCE_DIR}/data/cases)
# the general IC solver as one more model of compare: side by side on equal units, the
# reference on units of their own (the engines that refuse such a case skipped, listed)
add_test(NAME compare.linkage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_linkage_test.sh $<TARGET_FILE:scissor-xval>
                 ${PROJECT_SOURCE_DIR}/data/cases)
if(NOT SX_WITH_ODE)
  set_tests_properties(compare.linkage PROPERTIES DISABLED TRUE) # --engines ode,linkage
endif()
# compare LINKAGE_FILE: the general IC solver the reference, every engine's ladder from the
# linkage, errors.csv recomputed from the runs' CSVs, bad input, SIGINT
add_test(NAME compare.linkage-file
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_linkage_file_test.sh
                 $<TARGET_FILE:scissor-xval> ${PROJECT_SOURCE_DIR}/data/linkages)
# the row matching of a linkage compare: a run with fewer rows fails, one row after an
# engine's earlier input stop does not, errors of a known perturbation
add_executable(test_linkage_compare test_linkage_compare.c)
target_link_libraries(test_linkage_compare PRIVATE sx_compare)
target_include_directories(test_linkage_compare PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME compare.linkage-file.diff COMMAND test_linkage_compare
         ${PROJECT_SOURCE_DIR}/data/linkages/four-bar.ini)
if(NOT (SX_WITH_ODE AND SX_WITH_SIMBODY AND SX_WITH_MUJOCO))
  set_tests_properties(compare.linkage-file PROPERTIES DISABLED TRUE) # every engine's rows
endif()
list(APPEND SX_UNIT_TESTS compare.linkage-file.diff)
sx_test_properties() # labels and timeouts of every test of this directory (tests/CMakeLists.txt)

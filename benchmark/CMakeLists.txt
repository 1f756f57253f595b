# Published benchmark problems (Andrews' mechanism, A Coruna/IFToMM A01, A02, the double
# four-bar) as linkages, their references and their authors' scoring (benchmark.h).
add_library(sx_benchmark STATIC problems.c reference.c score.c andrews_ode.c)
sx_library_headers(sx_benchmark benchmark.h)
target_link_libraries(sx_benchmark PUBLIC sx_mechanism PkgConfig::GSL ${MATH_LIBRARY})

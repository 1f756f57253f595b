# The general influence-coefficient solver for any planar one-degree-of-freedom linkage
# (mechanism/mechanism_linkage.h): beside analytic/, which stays the paper's closed form.
add_library(sx_linkage_ic STATIC constraints.c position.c ic.c eom.c reactions.c solve.c output.c)
sx_library_headers(sx_linkage_ic linkage_solver.h)
target_link_libraries(sx_linkage_ic PUBLIC sx_mechanism PkgConfig::GSL PkgConfig::CJSON ${MATH_LIBRARY})
target_compile_definitions(sx_linkage_ic PRIVATE SX_LINKAGE_VERSION="${PROJECT_VERSION}")

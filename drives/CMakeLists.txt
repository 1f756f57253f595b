# drives/: a case's own drive against prescribed profiles (the analytic model and the
# engines of compare's registry), the force envelopes, their tables and figures.
add_library(sx_drives STATIC drives.c envelope.c write.c)
sx_library_headers(sx_drives drives.h)
target_link_libraries(sx_drives PUBLIC sx_mechanism sx_analytic sx_compare ${MATH_LIBRARY})

/* plots.c -- gnuplot figures of the study (PNG + SVG). */
#include "compare.h"

sx_status sx_compare_plots_make(const sx_compare_study *s, const char *dir, int *made,
                                char *warning, size_t warnlen)
{
    (void)s;
    (void)dir;
    *made = 0;
    snprintf(warning, warnlen, "plots not made: not implemented yet");
    return SX_OK;
}

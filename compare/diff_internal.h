/* diff_internal.h -- what diff.c, foreign.c and resample.c share (not public). */
#ifndef SX_DIFF_INTERNAL_H
#define SX_DIFF_INTERNAL_H

#include "compare.h"

/* The stored value of a column at a row, NULL for the derived ones (a joint's
 * magnitude, t_stop). */
double *sx_compare_slot(sx_result *r, const sx_compare_column *col, size_t row);

/* Row j of r appended to o: its time and every stored column of all[0..n). */
sx_status sx_compare_row_append(sx_result *o, const sx_result *r, size_t j,
                                const sx_compare_column *all, size_t n);

/* A result with every stored value NaN and `rows` rows at the times t. */
sx_result *sx_compare_nan_result(const sx_topology *topo, const double *t, size_t rows);

/* present[] completed: a magnitude is present when its fx and fy are. */
void sx_compare_present_derived(const sx_compare_column *all, size_t n, unsigned char *present);

/* Appends "FILE: NAMES" to t, the columns of result file `file` selected by `columns`
 * (NULL: all) that present[] lacks ("FILE: all N columns", or "FILE: K of N columns,
 * all but NAMES" when that is shorter); returns how many it lacks (0: nothing
 * appended). present NULL: none lacking. */
size_t sx_compare_missing_in_file(sx_text *t, const unsigned char *present,
                                  const sx_compare_column *all, size_t n, const char *columns,
                                  int file);

#endif /* SX_DIFF_INTERNAL_H */

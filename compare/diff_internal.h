/* diff_internal.h -- what the diff layer's files share (not installed): the column
 * model (columns.c) and the row matching (rows.c), used by diff.c, foreign.c,
 * resample.c, golden.c, and by the study (study.c, external.c) one layer up. */
#ifndef SX_DIFF_INTERNAL_H
#define SX_DIFF_INTERNAL_H

#include "compare_diff.h"

/* The stored value of a column at a row, NULL for the derived ones (a joint's
 * magnitude, t_stop). */
double *sx_compare_slot(sx_result *r, const sx_compare_column *col, size_t row);

/* Row j of r appended to o: its time and every stored column of all[0..n). */
sx_status sx_compare_row_append(sx_result *o, const sx_result *r, size_t j,
                                const sx_compare_column *all, size_t n);

/* A result with every stored value NaN and `rows` rows at the times t; unit_angles 1: it
 * keeps the units' own angles (sx_result_unit_angles_enable). */
sx_result *sx_compare_nan_result(const sx_topology *topo, const double *t, size_t rows,
                                 int unit_angles);

/* 1 when result r (present[c] its mask, NULL: every column) has column col (= all[c]): a
 * unit angle only when r keeps the units' own angles. */
int sx_compare_has_column(const sx_result *r, const unsigned char *present,
                          const sx_compare_column *col, size_t c);

/* present[] completed: a magnitude is present when its fx and fy are. */
void sx_compare_present_derived(const sx_compare_column *all, size_t n, unsigned char *present);

/* Appends "FILE: NAMES" to t, the columns of result file `file` selected by `columns`
 * (NULL: all) that present[] lacks ("FILE: all N columns", or "FILE: K of N columns,
 * all but NAMES" when that is shorter); returns how many it lacks (0: nothing
 * appended). present NULL: none lacking. */
size_t sx_compare_missing_in_file(sx_text *t, const unsigned char *present,
                                  const sx_compare_column *all, size_t n, const char *columns,
                                  int file);

/* One glob (no commas) against one name, with sx_compare_glob_match's rule. */
int sx_compare_glob_one(const char *pat, const char *name);

/* ---------------------------------------------------------------- rows.c */

/* 1 if t lies inside the window [opt->t_min, opt->t_max] (NaN: open), within time_tol. */
int sx_compare_in_window(const sx_compare_diff_options *opt, double t);

/* First and last time of r's rows inside the window; 0 when it has none. */
int sx_compare_window_span(const sx_result *r, const sx_compare_diff_options *opt,
                           double span[2]);

/* Match the rows of two runs (compare_diff.h, "Row matching"): fills d->span_t,
 * d->pair_a/pair_b (malloc'ed), d->matched, d->stop_pair and the counts of rows
 * without a partner by reason; rows outside the window take no part. SX_ERR_INPUT for
 * a grid mismatch or no common time (the message names the row). */
sx_status sx_compare_match_rows(const sx_compare_input *ia, const sx_compare_input *ib,
                                const sx_compare_diff_options *opt, sx_compare_diff *d,
                                char *err, size_t errlen);

#endif /* SX_DIFF_INTERNAL_H */

/* sweep_internal.h -- shared between run.c and merge.c. */
#ifndef SX_SWEEP_INTERNAL_H
#define SX_SWEEP_INTERNAL_H

#include "sweep.h"

/* What a results file holds, case by case. */
typedef struct sx_sweep_seen {
    long total;             /* cases of the sweep */
    unsigned char *state;   /* [total]: 0 no result, 1 done, 2 done and failed */
    long first_failed;      /* the lowest failed index, -1 if none */
    char first_failure[400]; /* "case I: its error" */
} sx_sweep_seen;

/* Read path (a results.jsonl; missing is empty) and mark seen->state for every result
 * line of sweep `id` (another sweep's line is SX_ERR_INPUT). A torn last line, a line
 * that is not a complete result and a case recorded although its run was interrupted
 * are skipped with a message on stderr (quiet: silently); with `repair` the file is
 * rewritten without them (the torn line cut, the others dropped; the caller holds the
 * directory's lock exclusively). */
sx_status sx_sweep_scan_results(const char *dir, const char *id, int repair, int quiet,
                                sx_sweep_seen *seen, char *err, size_t errlen);

/* The tally of the cases first, first + step, ... below seen->total. */
void sx_sweep_tally_cases(const sx_sweep_seen *seen, long first, long step, sx_sweep_tally *t);

#endif

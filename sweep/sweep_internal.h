/* sweep_internal.h -- shared between run.c and merge.c. */
#ifndef SX_SWEEP_INTERNAL_H
#define SX_SWEEP_INTERNAL_H

#include "sweep.h"

/* Read path (a results.jsonl; missing is empty), cut a torn last line (a killed
 * writer), check every line belongs to sweep `id` (NULL: take the id of the first
 * line), and mark seen[index]. */
sx_status sx_sweep_scan_results(const char *path, const char *id, long total,
                                unsigned char *seen, long *present, char *err, size_t errlen);

#endif

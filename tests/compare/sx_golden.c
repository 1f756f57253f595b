/* sx_golden.c -- write golden data from a result directory (used by
 * tools/regen-golden.sh; not installed):
 *   sx-golden RUN_DIR GOLDEN_DIR [--every N] [--rel-to-peak X] [--note TEXT]
 * keeps every N-th sample (default 20) plus the stop row and writes tolerances.csv
 * with one line per column (see sx_compare_golden_write). */
#include "compare.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

/* Tolerance sizes. The analytic runs integrate with rk8pd at 1e-12; rerunning the
 * paper case at 1e-13 moves every column by <= 3e-13 of its peak, and by <= ~1e-12 of
 * the value where it is largest (near theta_stop); compiler/libm differences are
 * smaller still. abs = 1e-11 x the peak of the column's quantity group (all forces,
 * all hinge positions, ...) covers zero crossings with a margin of ~30;
 * rel = 1e-9 covers the large values with a margin of ~1000. A change of the physics
 * (e.g. dropping the r^2/4 term of the pole inertia, 5e-5 relative) fails clearly, and
 * a 1e-7 relative change of any value above 1e-4 of its group's peak is caught. */
#define GOLDEN_REL_TO_PEAK 1e-11
#define GOLDEN_REASON                                                                   \
    "Sizes: rk8pd at 1e-12; rerunning at 1e-13 moves each column by <= 3e-13 of its\n"   \
    "peak. abs = 1e-11 x group peak covers zero crossings (margin ~30), rel = 1e-9 the large\n" \
    "values (margin ~1000); a 1e-7 relative change above 1e-4 of the peak is caught."
#define GOLDEN_ABS_FLOOR 1e-15 /* columns identically zero (e.g. j_11_x) */
#define GOLDEN_REL 1e-9        /* numdiff rel, same size as the peak-relative abs */

/* Remove wall-clock figures at any depth (they change from run to run). */
static void strip_timing(cJSON *o)
{
    static const char *const keys[] = {"wall_time_s", "wall_seconds", "us_per_step"};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        cJSON_DeleteItemFromObject(o, keys[k]);
    }
    for (cJSON *child = o->child; child != NULL; child = child->next) {
        if (cJSON_IsObject(child)) {
            strip_timing(child);
        }
    }
}

/* Copy RUN_DIR/summary.json without its wall times (so that regenerating unchanged
 * data leaves the file unchanged). A run without summary.json is fine. */
static sx_status copy_summary(const char *run_dir, const char *golden_dir, char *err,
                              size_t errlen)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", run_dir, SX_SUMMARY_FILE);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return SX_OK;
    }
    char *text = malloc(1 << 20);
    size_t n = text ? fread(text, 1, (1 << 20) - 1, f) : 0;
    fclose(f);
    if (text == NULL) {
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    text[n] = '\0';
    cJSON *o = cJSON_Parse(text);
    free(text);
    if (o == NULL) {
        snprintf(err, errlen, "%.900s: not valid JSON", path);
        return SX_ERR_INPUT;
    }
    strip_timing(o);
    char *out = cJSON_Print(o);
    cJSON_Delete(o);
    sx_status st = out ? sx_write_file_atomic(golden_dir, SX_SUMMARY_FILE, out, err, errlen)
                       : SX_ERR_NOMEM;
    free(out);
    return st;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: sx-golden RUN_DIR GOLDEN_DIR [--every N] [--rel-to-peak X] "
                        "[--note TEXT]\n");
        return 2;
    }
    size_t every = 20;
    double rel_to_peak = GOLDEN_REL_TO_PEAK;
    const char *note = "Golden data written by tools/regen-golden.sh (sx-golden).";
    for (int i = 3; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--every") == 0) {
            every = (size_t)strtoul(argv[i + 1], NULL, 10);
        } else if (strcmp(argv[i], "--rel-to-peak") == 0) {
            rel_to_peak = strtod(argv[i + 1], NULL);
        } else if (strcmp(argv[i], "--note") == 0) {
            note = argv[i + 1];
        } else {
            fprintf(stderr, "sx-golden: unknown option '%s'\n", argv[i]);
            return 2;
        }
    }
    char full_note[2048];
    snprintf(full_note, sizeof full_note, "%s\n%s", note, GOLDEN_REASON);
    char err[SX_ERRLEN];
    sx_result *r = NULL;
    sx_topology *topo = NULL;
    sx_status st = sx_result_read(argv[1], &r, &topo, err, sizeof err);
    if (st == SX_OK) {
        st = sx_compare_golden_write(r, topo, argv[2], every, rel_to_peak, GOLDEN_ABS_FLOOR,
                                     GOLDEN_REL, full_note, err, sizeof err);
    }
    if (st == SX_OK) {
        st = copy_summary(argv[1], argv[2], err, sizeof err);
    }
    if (st != SX_OK) {
        fprintf(stderr, "sx-golden: %s\n", err);
    }
    sx_result_destroy(r);
    sx_topology_destroy(topo);
    return sx_status_exit_code(st);
}

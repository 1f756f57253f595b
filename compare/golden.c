/* golden.c -- decimated golden data with per-column tolerances. */
#include "compare_golden.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void copy_row(const sx_result *in, size_t k, sx_result *out, size_t row,
                     const sx_topology *topo)
{
    out->t[row] = in->t[k];
    out->theta[row] = in->theta[k];
    out->omega[row] = in->omega[k];
    out->delta[row] = in->delta[k];
    memcpy(sx_result_hinge(out, row, 0), sx_result_hinge(in, k, 0),
           (size_t)topo->point_count * SX_HINGE_FIELDS * sizeof(double));
    memcpy(sx_result_force(out, row, 0), sx_result_force(in, k, 0),
           (size_t)topo->joint_count * 2 * sizeof(double));
    out->prism_x[row] = in->prism_x[k];
    out->drive_force[row] = in->drive_force[k];
    memcpy(sx_result_base(out, row), sx_result_base(in, k), SX_BASE_FIELDS * sizeof(double));
    if (in->unit_angles) { /* theta_2..theta_N, omega_2..omega_N */
        memcpy(sx_result_unit_angle(out, row, 2), sx_result_unit_angle(in, k, 2),
               2 * (size_t)(in->units - 1) * sizeof(double));
    }
}

sx_status sx_compare_decimate(const sx_result *in, const sx_topology *topo, size_t every,
                              sx_result **out, char *err, size_t errlen)
{
    *out = NULL;
    if (every < 1 || in->rows < 1) {
        snprintf(err, errlen, "decimate: expected every >= 1 and a non-empty result");
        return SX_ERR_INPUT;
    }
    sx_result *r = sx_result_create(topo);
    if (r == NULL || (in->unit_angles && sx_result_unit_angles_enable(r) != SX_OK)) {
        sx_result_destroy(r);
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    for (size_t k = 0; k < in->rows; k++) {
        if (k % every != 0 && k != in->rows - 1) {
            continue;
        }
        size_t row = 0;
        if (sx_result_append(r, &row) != SX_OK) {
            sx_result_destroy(r);
            snprintf(err, errlen, "out of memory");
            return SX_ERR_NOMEM;
        }
        copy_row(in, k, r, row, topo);
    }
    *out = r;
    return SX_OK;
}

sx_status sx_compare_golden_write(const sx_result *r, const sx_topology *topo, const char *dir,
                                  size_t every, double rel_to_peak, double abs_floor,
                                  double rel_tol, const char *note, char *err, size_t errlen)
{
    sx_result *dec = NULL;
    sx_status st = sx_compare_decimate(r, topo, every, &dec, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    st = sx_result_write(dec, topo, dir, err, errlen);
    sx_result_destroy(dec);
    if (st != SX_OK) {
        return st;
    }
    /* Peaks over the full run: diff the run with itself to list the columns. */
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    sx_compare_diff *d = NULL;
    st = sx_compare_diff_results(r, r, topo, &opt, &d, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    size_t cap = strlen(note ? note : "") + 2 * 4096 + d->column_count * 128, len = 0;
    char *buf = malloc(cap);
    if (buf == NULL) {
        sx_compare_diff_destroy(d);
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    buf[0] = '\0';
    const char *p = note ? note : "";
    while (*p) { /* each line of the note as a comment */
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        len += (size_t)snprintf(buf + len, cap - len, "# %.*s\n", (int)n, p);
        p += n + (nl != NULL);
    }
    len += (size_t)snprintf(buf + len, cap - len,
                            "# abs = %g x the peak |value| over the full run of the column's group "
                            "(theta; omega; delta;\n# t_stop; hinge positions; velocities; "
                            "accelerations; forces), at least %g; rel = %g;\n# a value passes if |a-b| <= abs or |a-b| <= rel * "
                            "max(|a|,|b|).\ncolumn,abs,rel\n",
                            rel_to_peak, abs_floor, rel_tol);
    /* Scale of each quantity group: columns that are zero up to rounding (e.g. the
     * x forces of the static case, 1e-14 N) take the scale of their group. */
    for (size_t c = 0; c < d->column_count && len < cap; c++) {
        const sx_compare_column *col = &d->columns[c];
        double abs_tol = fmax(abs_floor, rel_to_peak * d->group_peak[col->group]);
        len += (size_t)snprintf(buf + len, cap - len, "%s,%.3g,%.3g\n", col->name, abs_tol,
                                rel_tol);
    }
    sx_compare_diff_destroy(d);
    st = sx_write_file_atomic(dir, "tolerances.csv", buf, err, errlen);
    free(buf);
    return st;
}

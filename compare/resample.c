/* resample.c -- a result resampled onto other times, column by column, with GSL's
 * natural cubic spline, and an estimate of the error it adds. */
#include "diff_internal.h"
#include "compare_foreign.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { GHOSTS = 3 }; /* extrapolated knots beyond each end */

/* The cubic through (x[0..3], y[0..3]) at t (Lagrange). */
static double cubic_at(const double *x, const double *y, double t)
{
    double v = 0.0;
    for (int i = 0; i < 4; i++) {
        double w = y[i];
        for (int j = 0; j < 4; j++) {
            w *= j == i ? 1.0 : (t - x[j]) / (x[i] - x[j]);
        }
        v += w;
    }
    return v;
}

/* Interpolate (x, y) of n >= 4 knots at the m times t into v; 0 on a GSL failure. The
 * natural spline's end condition (y'' = 0) is wrong for a motion that ends
 * accelerating (O(h^2) there); GHOSTS knots extrapolated on each side by the cubic
 * through the four end knots move it out of the data, where its effect falls ~0.27x per
 * knot. xs, ys: room for n + 2 GHOSTS. */
static int interpolate(const double *x, const double *y, size_t n, const double *t, size_t m,
                       double *v, double *xs, double *ys)
{
    const double hl = (x[3] - x[0]) / 3.0, hr = (x[n - 1] - x[n - 4]) / 3.0;
    for (int g = 0; g < GHOSTS; g++) {
        xs[g] = x[0] - hl * (GHOSTS - g);
        ys[g] = cubic_at(x, y, xs[g]);
        xs[GHOSTS + n + (size_t)g] = x[n - 1] + hr * (g + 1);
        ys[GHOSTS + n + (size_t)g] = cubic_at(x + n - 4, y + n - 4, xs[GHOSTS + n + (size_t)g]);
    }
    memcpy(xs + GHOSTS, x, n * sizeof *x);
    memcpy(ys + GHOSTS, y, n * sizeof *y);
    const size_t ns = n + 2 * GHOSTS;
    gsl_interp *ip = gsl_interp_alloc(gsl_interp_cspline, ns);
    gsl_interp_accel *acc = gsl_interp_accel_alloc();
    int ok = ip != NULL && acc != NULL && gsl_interp_init(ip, xs, ys, ns) == GSL_SUCCESS;
    for (size_t k = 0; ok && k < m; k++) {
        ok = gsl_interp_eval_e(ip, xs, ys, t[k], acc, &v[k]) == GSL_SUCCESS;
    }
    gsl_interp_accel_free(acc);
    gsl_interp_free(ip);
    return ok;
}

sx_status sx_compare_resample(const sx_result *in, const sx_topology *topo,
                              const unsigned char *present, const double *t, size_t m,
                              sx_result **out, double *estimate, char *err, size_t errlen)
{
    *out = NULL;
    const size_t n = in->rows, total = sx_compare_columns(topo, NULL);
    if (n < 3) {
        snprintf(err, errlen, "resample: %zu rows; expected at least 3 (cubic spline)", n);
        return SX_ERR_INPUT;
    }
    for (size_t k = 0; k < m; k++) {
        if (!(t[k] >= in->t[0] && t[k] <= in->t[n - 1]) || (k > 0 && !(t[k] > t[k - 1]))) {
            snprintf(err, errlen,
                     "resample: time %zu (t = %.17g); expected increasing times "
                     "inside the run's [%.17g, %.17g] s",
                     k + 1, t[k], in->t[0], in->t[n - 1]);
            return SX_ERR_INPUT;
        }
    }
    sx_compare_column *all = calloc(total, sizeof *all);
    /* the knots of the coarse interpolant: every other row and the last */
    const size_t nh = (n + 1) / 2 + (n % 2 == 0);
    double *y = malloc((n + nh + m + m) * sizeof *y);
    double *xh = malloc(nh * sizeof *xh);
    double *xs = malloc(2 * (n + 2 * GHOSTS) * sizeof *xs);
    sx_result *r = sx_compare_nan_result(topo, t, m, in->unit_angles);
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    sx_status st = all && y && xh && xs && r ? SX_OK : SX_ERR_NOMEM;
    /* pointers into the blocks only once they exist (no arithmetic on NULL) */
    double *ys = NULL, *yh = NULL, *v = NULL, *vh = NULL;
    if (st == SX_OK) {
        sx_compare_columns(topo, all);
        ys = xs + n + 2 * GHOSTS;
        yh = y + n;
        v = yh + nh;
        vh = v + m;
    }
    for (size_t k = 0; st == SX_OK && k < nh; k++) {
        xh[k] = in->t[k + 1 < nh ? 2 * k : n - 1];
    }
    for (size_t c = 0; st == SX_OK && c < total; c++) {
        if (estimate != NULL) {
            estimate[c] = NAN;
        }
        if ((present != NULL && !present[c]) || sx_compare_slot(r, &all[c], 0) == NULL) {
            continue;
        }
        for (size_t k = 0; k < n; k++) {
            y[k] = sx_compare_value(in, &all[c], k);
        }
        for (size_t k = 0; k < nh; k++) {
            yh[k] = y[k + 1 < nh ? 2 * k : n - 1];
        }
        if (!interpolate(in->t, y, n, t, m, v, xs, ys)) {
            snprintf(err, errlen, "resample: column '%s': GSL's cubic spline failed", all[c].name);
            st = SX_ERR_NUMERIC;
            break;
        }
        double est = NAN;
        if (estimate != NULL && nh >= 4 && interpolate(xh, yh, nh, t, m, vh, xs, ys)) {
            est = 0.0;
            for (size_t k = 0; k < m; k++) {
                est = fmax(est, fabs(v[k] - vh[k]));
            }
        }
        for (size_t k = 0; k < m; k++) {
            *sx_compare_slot(r, &all[c], k) = v[k];
        }
        if (estimate != NULL) {
            estimate[c] = est;
        }
    }
    /* a magnitude's estimate: that of the worse of its fx, fy */
    for (size_t c = 0; st == SX_OK && estimate != NULL && c < total; c++) {
        if (all[c].kind == SX_COMPARE_KIND_FORCE && all[c].field == SX_FORCE_MAG) {
            estimate[c] = fmax(estimate[c - 2], estimate[c - 1]);
        }
    }
    gsl_set_error_handler(old);
    if (st == SX_ERR_NOMEM) {
        snprintf(err, errlen, "out of memory");
    }
    free(all);
    free(y);
    free(xh);
    free(xs);
    if (st != SX_OK) {
        sx_result_destroy(r);
        return st;
    }
    *out = r;
    return SX_OK;
}

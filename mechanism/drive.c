/* drive.c -- the drive laws of [drive]: the constant slider force, the force table F(t)
 * (read here, piecewise linear, held outside), and the prescribed motions theta(t). */
#include "mechanism.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double pi = 3.14159265358979323846;

const char *sx_drive_mode_name(sx_drive_mode m)
{
    switch (m) {
    case SX_DRIVE_FORCE: return "force";
    case SX_DRIVE_TABLE: return "table";
    case SX_DRIVE_MOTION: return "motion";
    }
    return "unknown";
}

const char *sx_motion_profile_name(sx_motion_profile p)
{
    switch (p) {
    case SX_MOTION_CYCLOIDAL: return "cycloidal";
    case SX_MOTION_QUINTIC: return "quintic";
    }
    return "unknown";
}

const char *sx_stop_reason_name(sx_stop_reason r)
{
    static const char *const names[] = {
#define SX_STOP_REASON_TEXT(name, text) text,
        SX_STOP_REASON_LIST(SX_STOP_REASON_TEXT)
#undef SX_STOP_REASON_TEXT
    };
    return (size_t)r < sizeof names / sizeof names[0] ? names[r] : "unknown";
}

sx_stop_reason sx_stop_reason_of(const sx_case *c, int by_theta, double t_stop)
{
    if (by_theta) {
        return SX_STOP_THETA;
    }
    return c->drive_mode == SX_DRIVE_MOTION && t_stop == c->motion_time ? SX_STOP_MOTION_TIME
                                                                        : SX_STOP_T_END;
}

int sx_motion_cut_short(const sx_case *c, char *msg, size_t msglen)
{
    if (msglen > 0) {
        msg[0] = '\0';
    }
    if (c->drive_mode != SX_DRIVE_MOTION || !(c->t_end < c->motion_time)) {
        return 0;
    }
    double theta, omega, delta;
    sx_motion_eval(c, c->t_end, &theta, &omega, &delta);
    snprintf(msg, msglen,
             "the prescribed motion is cut short: [run] t_end = %g s is before [drive] "
             "motion_time = %g s, so the run stops at t_end with theta = %.6g rad, not at "
             "theta_stop = %g rad (set t_end >= motion_time for the whole deployment)",
             c->t_end, c->motion_time, theta, c->theta_stop);
    return 1;
}

double sx_drive_force(const sx_case *c, double t)
{
    if (c->drive_mode == SX_DRIVE_FORCE) {
        return c->slider_force;
    }
    if (c->drive_mode != SX_DRIVE_TABLE || c->force_table_rows < 1) {
        return NAN;
    }
    const double *tt = c->force_table_t, *ff = c->force_table_f;
    const int n = c->force_table_rows;
    if (!(t > tt[0])) {
        return ff[0];
    }
    if (!(t < tt[n - 1])) {
        return ff[n - 1];
    }
    int lo = 0, hi = n - 1; /* tt[lo] < t < tt[hi] */
    while (hi - lo > 1) {
        const int mid = lo + (hi - lo) / 2;
        if (tt[mid] <= t) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    const double u = (t - tt[lo]) / (tt[hi] - tt[lo]);
    return ff[lo] + u * (ff[hi] - ff[lo]);
}

int sx_drive_breakpoints(const sx_case *c, const double **t)
{
    if (c->drive_mode != SX_DRIVE_TABLE) {
        *t = NULL;
        return 0;
    }
    *t = c->force_table_t;
    return c->force_table_rows;
}

void sx_force_table_mean_preserving(const double *t, const double *F, size_t n, double *out)
{
    for (size_t k = 0; k < n; k++) {
        const size_t i = k == 0 ? 1 : (k == n - 1 ? n - 2 : k); /* node of the difference */
        const double hl = t[i] - t[i - 1], hr = t[i + 1] - t[i];
        const double d2 = 2.0 * ((F[i + 1] - F[i]) / hr - (F[i] - F[i - 1]) / hl) / (hl + hr);
        const double h = k == 0 ? t[1] - t[0]
                         : k == n - 1 ? t[n - 1] - t[n - 2]
                                      : 0.5 * (t[k + 1] - t[k - 1]);
        out[k] = F[k] - h * h * d2 / 12.0;
    }
}

void sx_motion_eval(const sx_case *c, double t, double *theta, double *omega, double *delta)
{
    const double T = c->motion_time, span = c->theta_stop - c->theta0;
    const double u = t <= 0.0 ? 0.0 : t >= T ? 1.0 : t / T;
    double s = u, ds = 0.0, dds = 0.0; /* s(u), s'(u), s''(u) */
    if (u > 0.0 && u < 1.0) {
        if (c->motion_profile == SX_MOTION_QUINTIC) {
            s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
            ds = 30.0 * u * u * (1.0 - u) * (1.0 - u);
            dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
        } else {
            s = u - sin(2.0 * pi * u) / (2.0 * pi);
            ds = 1.0 - cos(2.0 * pi * u);
            dds = 2.0 * pi * sin(2.0 * pi * u);
        }
    }
    *theta = u >= 1.0 ? c->theta_stop : c->theta0 + span * s;
    *omega = span * ds / T;
    *delta = span * dds / (T * T);
}

/* A table cell: leading/trailing blanks allowed, else a finite number only. */
static int cell_number(char *text, double *out)
{
    while (*text == ' ' || *text == '\t') {
        text++;
    }
    size_t n = strlen(text);
    while (n > 0 && (text[n - 1] == ' ' || text[n - 1] == '\t')) {
        text[--n] = '\0';
    }
    if (n == 0) {
        return 0;
    }
    char *end = NULL;
    errno = 0;
    const double v = strtod(text, &end);
    if (*end != '\0' || errno == ERANGE || !isfinite(v)) {
        return 0;
    }
    *out = v;
    return 1;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') {
        s++;
    }
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' ||
                     s[n - 1] == '\n')) {
        s[--n] = '\0';
    }
    return s;
}

sx_status sx_force_table_read(sx_case *c, char *err, size_t errlen)
{
    const char *path = c->force_table_path;
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        snprintf(err, errlen, "%s: cannot open force table: %s", path, strerror(errno));
        return SX_ERR_IO;
    }
    char line[512];
    int lineno = 0, header = 0, rows = 0, last_line = 0;
    sx_status st = SX_OK;
    while (st == SX_OK && fgets(line, sizeof line, f) != NULL) {
        lineno++;
        if (strchr(line, '\n') == NULL && !feof(f)) {
            snprintf(err, errlen, "%s:%d: t: line longer than %zu characters; expected t,F",
                     path, lineno, sizeof line - 2);
            st = SX_ERR_INPUT;
            break;
        }
        char *text = trim(line);
        if (*text == '\0' || *text == '#') {
            continue; /* blank lines and comments */
        }
        if (!header) {
            char *comma = strchr(text, ',');
            if (comma == NULL || (*comma = '\0', strcmp(trim(text), "t") != 0) ||
                strcmp(trim(comma + 1), "F") != 0) {
                snprintf(err, errlen, "%s:%d: t: expected the header 't,F'", path, lineno);
                st = SX_ERR_INPUT;
            }
            header = 1;
            continue;
        }
        char *comma = strchr(text, ',');
        if (comma == NULL || strchr(comma + 1, ',') != NULL) {
            snprintf(err, errlen, "%s:%d: F: expected two cells t,F, got '%s'", path, lineno,
                     text);
            st = SX_ERR_INPUT;
            break;
        }
        *comma = '\0';
        double t = 0.0, F = 0.0;
        if (!cell_number(text, &t)) {
            snprintf(err, errlen, "%s:%d: t: expected a finite time in s, got '%s'", path,
                     lineno, text);
            st = SX_ERR_INPUT;
        } else if (!cell_number(comma + 1, &F)) {
            snprintf(err, errlen, "%s:%d: F: expected a finite force in N, got '%s'", path,
                     lineno, comma + 1);
            st = SX_ERR_INPUT;
        } else if (rows == 0 && !(t >= 0.0)) {
            snprintf(err, errlen, "%s:%d: t: expected a first time >= 0 s, got %s", path, lineno,
                     text);
            st = SX_ERR_INPUT;
        } else if (rows > 0 && !(t > c->force_table_t[rows - 1])) {
            snprintf(err, errlen,
                     "%s:%d: t: expected times strictly increasing (above %.17g on line %d), "
                     "got %s",
                     path, lineno, c->force_table_t[rows - 1], last_line, text);
            st = SX_ERR_INPUT;
        } else if (rows == SX_FORCE_TABLE_MAX) {
            snprintf(err, errlen, "%s:%d: t: expected at most %d rows", path, lineno,
                     SX_FORCE_TABLE_MAX);
            st = SX_ERR_INPUT;
        } else {
            c->force_table_t[rows] = t;
            c->force_table_f[rows] = F;
            rows++;
            last_line = lineno;
        }
    }
    if (st == SX_OK && ferror(f)) {
        snprintf(err, errlen, "%s: read error", path);
        st = SX_ERR_IO;
    }
    fclose(f);
    if (st == SX_OK && rows < 2) {
        snprintf(err, errlen, "%s:%d: F: expected at least two rows t,F after the header, got %d",
                 path, lineno > 0 ? lineno : 1, rows);
        st = SX_ERR_INPUT;
    }
    c->force_table_rows = st == SX_OK ? rows : 0;
    return st;
}

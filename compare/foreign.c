/* foreign.c -- the tolerant reader of another tool's results: columns by name in any
 * order, '#' comments, blank lines and spaces around names and numbers, files or
 * columns missing (NaN), the stop row only where summary.json flags it. */
#include "diff_internal.h"
#include "compare_foreign.h"

#include <cjson/cJSON.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct ftable {
    char path[4200];
    int cols;
    char **names;
    int header_line;
    size_t rows;
    double *v;  /* rows x cols */
    int *lines; /* file line of each row */
} ftable;

static void ftable_free(ftable *t)
{
    for (int c = 0; t->names != NULL && c < t->cols; c++) {
        free(t->names[c]);
    }
    free(t->names);
    free(t->v);
    free(t->lines);
    t->names = NULL;
    t->v = NULL;
    t->lines = NULL;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') {
        s++;
    }
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r')) {
        s[--n] = '\0';
    }
    return s;
}

/* Read a CSV file; 0 with t->cols = 0 when it does not exist. header_only: stop after
 * the header. */
/* The header line p (comma-separated names, spaces trimmed) into t->names. */
static sx_status ftable_header(ftable *t, char *p, const char *path, int lineno, char *err,
                               size_t errlen)
{
    int cols = 1;
    for (const char *q = p; *q; q++) {
        cols += *q == ',';
    }
    t->names = calloc((size_t)cols, sizeof *t->names);
    if (t->names == NULL) {
        return SX_ERR_NOMEM;
    }
    t->cols = cols;
    t->header_line = lineno;
    sx_status st = SX_OK;
    for (int c = 0; c < cols && st == SX_OK; c++) {
        char *comma = strchr(p, ',');
        if (comma != NULL) {
            *comma = '\0';
        }
        char *name = trim(p);
        if (*name == '\0') {
            snprintf(err, errlen, "%s:%d: column %d: expected a column name", path, lineno,
                     c + 1);
            st = SX_ERR_INPUT;
        } else if ((t->names[c] = strdup(name)) == NULL) {
            st = SX_ERR_NOMEM;
        }
        p = comma != NULL ? comma + 1 : p + strlen(p);
    }
    return st;
}

/* One data row p (t->cols numbers) appended to t (rows grown by doubling, *rcap). */
static sx_status ftable_row(ftable *t, char *p, size_t *rcap, const char *path, int lineno,
                            char *err, size_t errlen)
{
    if (t->rows == *rcap) {
        *rcap = *rcap ? 2 * *rcap : 256;
        double *v = realloc(t->v, *rcap * (size_t)t->cols * sizeof *v);
        t->v = v != NULL ? v : t->v;
        int *l = realloc(t->lines, *rcap * sizeof *l);
        t->lines = l != NULL ? l : t->lines;
        if (v == NULL || l == NULL) {
            return SX_ERR_NOMEM;
        }
    }
    double *row = t->v + t->rows * (size_t)t->cols;
    t->lines[t->rows] = lineno;
    for (int c = 0; c < t->cols; c++) {
        char *comma = strchr(p, ',');
        if (comma == NULL && c < t->cols - 1) {
            snprintf(err, errlen,
                     "%s:%d: column '%s': expected a number (the row has %d "
                     "of %d columns)",
                     path, lineno, t->names[c + 1], c + 1, t->cols);
            return SX_ERR_INPUT;
        }
        if (comma != NULL && c == t->cols - 1) {
            snprintf(err, errlen,
                     "%s:%d: column '%s': expected the end of the row (the "
                     "header has %d columns)",
                     path, lineno, t->names[c], t->cols);
            return SX_ERR_INPUT;
        }
        if (comma != NULL) {
            *comma = '\0';
        }
        char *cell = trim(p), *end = NULL;
        errno = 0;
        double v = strtod(cell, &end);
        if (end == cell || *end != '\0' || !isfinite(v)) {
            snprintf(err, errlen, "%s:%d: column '%s': expected a finite number, got '%s'",
                     path, lineno, t->names[c], cell);
            return SX_ERR_INPUT;
        }
        row[c] = v;
        p = comma != NULL ? comma + 1 : p + strlen(p);
    }
    t->rows++;
    return SX_OK;
}

static sx_status ftable_read(const char *path, ftable *t, int header_only, char *err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    snprintf(t->path, sizeof t->path, "%s", path);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        if (errno == ENOENT) {
            return SX_OK;
        }
        snprintf(err, errlen, "%s:0: cannot open: %s", path, strerror(errno));
        return SX_ERR_INPUT;
    }
    char *line = NULL;
    size_t cap = 0, rcap = 0;
    ssize_t len;
    int lineno = 0;
    sx_status st = SX_OK;
    while (st == SX_OK && (len = getline(&line, &cap, f)) >= 0) {
        lineno++;
        if (memchr(line, '\0', (size_t)len) != NULL) {
            snprintf(err, errlen, "%s:%d: contains a NUL byte; expected a text CSV file", path,
                     lineno);
            st = SX_ERR_INPUT;
            break;
        }
        line[strcspn(line, "\n")] = '\0';
        char *p = trim(line);
        if (*p == '\0' || *p == '#') {
            continue;
        }
        if (t->names == NULL) {
            st = ftable_header(t, p, path, lineno, err, errlen);
            if (header_only) {
                break;
            }
            continue;
        }
        st = ftable_row(t, p, &rcap, path, lineno, err, errlen);
    }
    free(line);
    fclose(f);
    if (st == SX_OK && t->names == NULL) {
        snprintf(err, errlen, "%s:%d: no header line; expected column names (t, ...)", path,
                 lineno);
        st = SX_ERR_INPUT;
    }
    if (st == SX_ERR_NOMEM) {
        snprintf(err, errlen, "%s: out of memory", path);
    }
    if (st != SX_OK) {
        ftable_free(t);
    }
    return st;
}

/* The unit t of a point or joint name (k_t, i_t2, j_t2, i_11, j_11) at the start of
 * name, followed by '_'; 0 if it is none. */
static int name_unit(const char *name)
{
    if ((name[0] != 'i' && name[0] != 'j' && name[0] != 'k') || name[1] != '_' ||
        !isdigit((unsigned char)name[2])) {
        return 0;
    }
    char *end = NULL;
    long v = strtol(name + 2, &end, 10);
    if (*end != '_' || v <= 0 || v > 100000) {
        return 0;
    }
    if (name[0] == 'k') {
        return (int)v;
    }
    return v % 10 == 2 || v == 11 ? (v == 11 ? 1 : (int)(v / 10)) : 0;
}

int sx_compare_run_units(const char *dir, int *own, char *file, size_t filelen)
{
    int units = 0;
    ftable t[SX_RESULT_FILES];
    if (file != NULL && filelen > 0) {
        file[0] = '\0';
    }
    for (int i = 0; i < SX_RESULT_FILES; i++) {
        char path[4200], err[SX_ERRLEN];
        snprintf(path, sizeof path, "%s/%s", dir, sx_result_file_names[i]);
        if (ftable_read(path, &t[i], 1, err, sizeof err) != SX_OK) {
            memset(&t[i], 0, sizeof t[i]);
            continue;
        }
        for (int c = 0; c < t[i].cols; c++) {
            int u = name_unit(t[i].names[c]);
            if (u > units) {
                units = u;
                if (file != NULL && filelen > 0) {
                    snprintf(file, filelen, "%s", path);
                }
            }
        }
    }
    if (own != NULL) { /* the headers exactly ours for that count, in our order */
        *own = 0;
        sx_topology *topo = units > 0 ? sx_topology_create(units) : NULL;
        const size_t n = topo != NULL ? sx_compare_columns(topo, NULL) : 0;
        sx_compare_column *all = n > 0 ? calloc(n, sizeof *all) : NULL;
        if (all != NULL) {
            sx_compare_columns(topo, all);
            int same = 1, col[SX_RESULT_FILES] = {1, 1, 1};
            for (int i = 0; i < SX_RESULT_FILES; i++) {
                same &= t[i].cols > 0 && strcmp(t[i].names[0], "t") == 0;
            }
            for (size_t k = 0; k < n && same; k++) {
                const int f = (int)all[k].file;
                if (all[k].kind == SX_COMPARE_KIND_UNIT_ANGLE) { /* there when units differ */
                    col[f] += col[f] < t[f].cols && strcmp(t[f].names[col[f]], all[k].name) == 0;
                } else if (all[k].kind != SX_COMPARE_KIND_STOP_TIME) {
                    same = col[f] < t[f].cols && strcmp(t[f].names[col[f]], all[k].name) == 0;
                    col[f]++;
                }
            }
            for (int i = 0; i < SX_RESULT_FILES && same; i++) {
                same = col[i] == t[i].cols;
            }
            *own = same;
        }
        free(all);
        sx_topology_destroy(topo);
    }
    for (int i = 0; i < SX_RESULT_FILES; i++) {
        ftable_free(&t[i]);
    }
    return units;
}

int sx_compare_foreign_units(const char *dir)
{
    return sx_compare_run_units(dir, NULL, NULL, 0);
}

/* The column of `name`, or -1; -2 (message in err) for a name that starts with a point
 * or joint of the topology but has no field of ours (a misspelt column). */
static long find_column(const sx_compare_column *all, size_t n, const sx_topology *topo,
                        const ftable *t, int c, char *err, size_t errlen)
{
    const char *name = t->names[c];
    for (size_t k = 0; k < n; k++) {
        if (all[k].kind != SX_COMPARE_KIND_STOP_TIME && strcmp(all[k].name, name) == 0) {
            return (long)k;
        }
    }
    for (int p = 0; p < topo->point_count; p++) {
        size_t len = strlen(topo->points[p].name);
        if (strncmp(name, topo->points[p].name, len) == 0 && name[len] == '_') {
            const char *pt = topo->points[p].name;
            snprintf(err, errlen,
                     "%s:%d: column '%s': expected one of %s_x, %s_y, %s_vx, "
                     "%s_vy, %s_ax, %s_ay (a hinge) or %s_fx, %s_fy, %s_mag (a joint)",
                     t->path, t->header_line, name, pt, pt, pt, pt, pt, pt, pt, pt, pt);
            return -2;
        }
    }
    return -1;
}

/* 1 if DIR/summary.json flags a stop row at time t_last (its stop.t). */
static int summary_flags_stop(const char *dir, double t_last)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, SX_SUMMARY_FILE);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return 0;
    }
    char *text = NULL;
    size_t cap = 0;
    ssize_t len = getdelim(&text, &cap, '\0', f);
    fclose(f);
    int flagged = 0;
    cJSON *j = len > 0 ? cJSON_Parse(text) : NULL;
    const cJSON *stop = cJSON_GetObjectItemCaseSensitive(j, "stop");
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(stop, "t");
    if (cJSON_IsNumber(t) && fabs(t->valuedouble - t_last) <= 1e-9 * fmax(1.0, fabs(t_last))) {
        flagged = 1;
    }
    cJSON_Delete(j);
    free(text);
    return flagged;
}

/* "FILE: NAME" appended to the list of extras (truncated when full). */
static void add_extra(char *buf, size_t len, const char *file, const char *name)
{
    size_t used = strlen(buf);
    if (used + 1 < len) {
        snprintf(buf + used, len - used, "%s%s: %s", used > 0 ? ", " : "", file, name);
    }
}

/* The three files of dir read (ftable_read), each column mapped to ours (map[i][c]: the
 * index into all, -1 for t and the extras, which go to extra), present[] set. */
static sx_status read_tables(const char *dir, const sx_topology *topo,
                             const sx_compare_column *all, size_t n, ftable *tab, long **map,
                             unsigned char *present, char *extra, size_t extra_len, char *err,
                             size_t errlen)
{
    sx_status st = SX_OK;
    for (int i = 0; i < SX_RESULT_FILES && st == SX_OK; i++) {
        char path[4200];
        snprintf(path, sizeof path, "%s/%s", dir, sx_result_file_names[i]);
        st = ftable_read(path, &tab[i], 0, err, errlen);
        if (st == SX_OK && i == SX_FILE_TRAJECTORY && tab[i].cols == 0) {
            snprintf(err, errlen,
                     "%s:0: cannot open: expected a trajectory.csv with columns "
                     "t, theta, ... (hinges.csv and forces.csv are optional)",
                     path);
            st = SX_ERR_INPUT;
        }
        if (st != SX_OK || tab[i].cols == 0) {
            continue;
        }
        map[i] = malloc((size_t)tab[i].cols * sizeof *map[i]);
        if (map[i] == NULL) {
            snprintf(err, errlen, "out of memory");
            st = SX_ERR_NOMEM;
            break;
        }
        int has_t = 0;
        for (int c = 0; c < tab[i].cols && st == SX_OK; c++) {
            map[i][c] = -1;
            if (strcmp(tab[i].names[c], "t") == 0) {
                has_t++;
                continue;
            }
            long k = find_column(all, n, topo, &tab[i], c, err, errlen);
            if (k == -2) {
                st = SX_ERR_INPUT;
            } else if (k >= 0 && present[k]) {
                snprintf(err, errlen,
                         "%s:%d: column '%s': expected once per run (a second "
                         "time here)",
                         tab[i].path, tab[i].header_line, tab[i].names[c]);
                st = SX_ERR_INPUT;
            } else if (k >= 0) {
                present[k] = 1;
                map[i][c] = k;
            } else if (extra != NULL) {
                add_extra(extra, extra_len, sx_result_file_names[i], tab[i].names[c]);
            }
        }
        if (st == SX_OK && has_t != 1) {
            snprintf(err, errlen, "%s:%d: column 't': expected one time column, found %d",
                     tab[i].path, tab[i].header_line, has_t);
            st = SX_ERR_INPUT;
        }
    }
    return st;
}

/* The times of trajectory.csv (increasing), the other files' rows on the same times:
 * *times_out malloc'ed (also on a failure after it was made). */
static sx_status read_times(const ftable *tab, double **times_out, char *err, size_t errlen)
{
    *times_out = NULL;
    /* the time column of each file */
    int tcol[SX_RESULT_FILES] = {0, 0, 0};
    for (int i = 0; i < SX_RESULT_FILES; i++) {
        for (int c = 0; c < tab[i].cols; c++) {
            tcol[i] = strcmp(tab[i].names[c], "t") == 0 ? c : tcol[i];
        }
    }
    const ftable *tr = &tab[SX_FILE_TRAJECTORY];
    if (tr->rows == 0) {
        snprintf(err, errlen, "%s:%d: column 't': expected data rows after the header", tr->path,
                 tr->header_line);
        return SX_ERR_INPUT;
    }
    double *times = malloc(tr->rows * sizeof *times);
    if (times == NULL) {
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    *times_out = times;
    sx_status st = SX_OK;
    for (size_t k = 0; k < tr->rows; k++) {
        times[k] = tr->v[k * (size_t)tr->cols + (size_t)tcol[0]];
        if (k > 0 && !(times[k] > times[k - 1])) {
            snprintf(err, errlen,
                     "%s:%d: column 't': expected times increasing, got %.17g "
                     "after %.17g",
                     tr->path, tr->lines[k], times[k], times[k - 1]);
            st = SX_ERR_INPUT;
        }
    }
    for (int i = 1; i < SX_RESULT_FILES && st == SX_OK; i++) {
        if (tab[i].cols > 0 && tab[i].rows != tr->rows) {
            snprintf(err, errlen,
                     "%s:%d: column 't': expected %zu rows as in trajectory.csv, "
                     "got %zu",
                     tab[i].path, tab[i].header_line, tr->rows, tab[i].rows);
            st = SX_ERR_INPUT;
        }
        for (size_t k = 0; k < tab[i].rows && st == SX_OK; k++) {
            double ti = tab[i].v[k * (size_t)tab[i].cols + (size_t)tcol[i]];
            if (fabs(ti - times[k]) > 1e-12 * fmax(1.0, fabs(times[k]))) {
                snprintf(err, errlen,
                         "%s:%d: column 't': expected %.17g as in trajectory.csv, "
                         "got %.17g",
                         tab[i].path, tab[i].lines[k], times[k], ti);
                st = SX_ERR_INPUT;
            }
        }
    }
    return st;
}

/* The mapped columns' values into r (NaN stays where a run lacks a column). */
static void fill_columns(sx_result *r, const ftable *tab, long *const *map,
                         const sx_compare_column *all)
{
    for (int i = 0; i < SX_RESULT_FILES; i++) {
        for (int c = 0; c < tab[i].cols; c++) {
            /* a magnitude is not stored: it is derived from fx, fy (sx_compare_value) */
            if (map[i][c] < 0 || sx_compare_slot(r, &all[map[i][c]], 0) == NULL) {
                continue;
            }
            for (size_t k = 0; k < tab[i].rows; k++) {
                *sx_compare_slot(r, &all[map[i][c]], k) =
                    tab[i].v[k * (size_t)tab[i].cols + (size_t)c];
            }
        }
    }
}

sx_status sx_compare_foreign_read(const char *dir, const sx_topology *topo, sx_result **out,
                                  unsigned char *present, int *has_stop_row, char *extra,
                                  size_t extra_len, char *err, size_t errlen)
{
    *out = NULL;
    *has_stop_row = 0;
    if (extra != NULL && extra_len > 0) {
        extra[0] = '\0';
    }
    const size_t n = sx_compare_columns(topo, NULL);
    sx_compare_column *all = calloc(n, sizeof *all);
    if (all == NULL) {
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    sx_compare_columns(topo, all);
    /* Our own format (the strict reader): the last row is the stop instant. */
    sx_result *own = NULL;
    sx_topology *own_topo = NULL;
    char own_err[SX_ERRLEN];
    if (sx_result_read(dir, &own, &own_topo, own_err, sizeof own_err) == SX_OK &&
        own_topo->units == topo->units) {
        sx_topology_destroy(own_topo);
        for (size_t k = 0; k < n; k++) { /* the units' own angles when it keeps them */
            present[k] = (unsigned char)sx_compare_has_column(own, NULL, &all[k], k);
        }
        *has_stop_row = 1;
        *out = own;
        free(all);
        return SX_OK;
    }
    sx_result_destroy(own);
    sx_topology_destroy(own_topo);
    const int units = sx_compare_foreign_units(dir);
    if (units > topo->units) { /* fewer: a run with only some units' columns */
        snprintf(err, errlen, "%s: its columns name %d units (k_%d); expected %d", dir, units,
                 units, topo->units);
        free(all);
        return SX_ERR_INPUT;
    }

    ftable tab[SX_RESULT_FILES];
    memset(tab, 0, sizeof tab);
    long *map[SX_RESULT_FILES] = {NULL, NULL, NULL};
    sx_result *r = NULL;
    memset(present, 0, n);
    sx_status st = read_tables(dir, topo, all, n, tab, map, present, extra, extra_len, err,
                               errlen);
    if (st != SX_OK) {
        goto done;
    }
    const ftable *tr = &tab[SX_FILE_TRAJECTORY];
    double *times = NULL;
    st = read_times(tab, &times, err, errlen);
    if (st == SX_OK) {
        int unit_angles = 0; /* a foreign run with some of the units' own angles */
        for (size_t k = 0; k < n; k++) {
            unit_angles |= present[k] && all[k].kind == SX_COMPARE_KIND_UNIT_ANGLE;
        }
        r = sx_compare_nan_result(topo, times, tr->rows, unit_angles);
        if (r == NULL) {
            snprintf(err, errlen, "out of memory");
            st = SX_ERR_NOMEM;
        }
    }
    if (st == SX_OK) {
        fill_columns(r, tab, map, all);
    }
    free(times);
    if (st == SX_OK) {
        sx_compare_present_derived(all, n, present);
        *has_stop_row = summary_flags_stop(dir, r->t[r->rows - 1]);
        for (size_t k = 0; k < n; k++) {
            if (all[k].kind == SX_COMPARE_KIND_STOP_TIME) {
                present[k] = (unsigned char)*has_stop_row;
            }
        }
    }
done:
    for (int i = 0; i < SX_RESULT_FILES; i++) {
        ftable_free(&tab[i]);
        free(map[i]);
    }
    free(all);
    if (st != SX_OK) {
        sx_result_destroy(r);
        return st;
    }
    *out = r;
    return SX_OK;
}

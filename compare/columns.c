/* columns.c -- the column model of the common result format: every column of
 * trajectory.csv, hinges.csv and forces.csv for a topology (plus the pseudo-column
 * t_stop), its quantity group and unit, its value in a result, and the column globs.
 * What diff.c, foreign.c, resample.c and golden.c share. */
#include "diff_internal.h"

#include <fnmatch.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const group_names[SX_COMPARE_GROUP_COUNT][2] = {
    {"theta", "rad"},       {"omega", "rad/s"},    {"delta", "rad/s^2"},
    {"t_stop", "s"},        {"position", "m"},     {"velocity", "m/s"},
    {"acceleration", "m/s^2"}, {"force", "N"},       {"drive_force", "N"},
    {"base_force", "N"},    {"base_moment", "N m"}};

const char *sx_compare_group_name(sx_compare_group g)
{
    return g < SX_COMPARE_GROUP_COUNT ? group_names[g][0] : "?";
}

const char *sx_compare_group_unit(sx_compare_group g)
{
    return g < SX_COMPARE_GROUP_COUNT ? group_names[g][1] : "?";
}

/* The group of a column of this kind and field. */
static sx_compare_group column_group(sx_compare_kind kind, int field)
{
    switch (kind) {
    case SX_COMPARE_KIND_THETA:
        return SX_COMPARE_GROUP_THETA;
    case SX_COMPARE_KIND_OMEGA:
        return SX_COMPARE_GROUP_OMEGA;
    case SX_COMPARE_KIND_DELTA:
        return SX_COMPARE_GROUP_DELTA;
    case SX_COMPARE_KIND_STOP_TIME:
        return SX_COMPARE_GROUP_TIME;
    case SX_COMPARE_KIND_HINGE: /* x, y | vx, vy | ax, ay */
        return (sx_compare_group)(SX_COMPARE_GROUP_POSITION + field / 2);
    case SX_COMPARE_KIND_DRIVE:
        return SX_COMPARE_GROUP_DRIVE;
    case SX_COMPARE_KIND_BASE:
        return field == SX_BASE_MZ ? SX_COMPARE_GROUP_BASE_MOMENT : SX_COMPARE_GROUP_BASE_FORCE;
    case SX_COMPARE_KIND_UNIT_ANGLE:
        return field == 0 ? SX_COMPARE_GROUP_THETA : SX_COMPARE_GROUP_OMEGA;
    case SX_COMPARE_KIND_FORCE:
    case SX_COMPARE_KIND_PRISM:
        break;
    }
    return SX_COMPARE_GROUP_FORCE;
}

/* The unit a field name stands for ("x": m, ..., "mz": N m), NULL for none. */
static const char *field_unit(const char *field)
{
    static const char *const fields[][2] = {
        {"x", "m"},      {"y", "m"},      {"vx", "m/s"}, {"vy", "m/s"}, {"ax", "m/s^2"},
        {"ay", "m/s^2"}, {"fx", "N"},     {"fy", "N"},   {"mag", "N"},  {"mz", "N m"}};
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++) {
        if (strcmp(field, fields[k][0]) == 0) {
            return fields[k][1];
        }
    }
    return NULL;
}

/* The unit of a column by its name: prism_x is a force, the others by their field. */
static const char *name_unit(const char *name)
{
    if (strcmp(name, SX_PRISM_COLUMN) == 0) {
        return "N";
    }
    const char *us = strrchr(name, '_');
    return us != NULL ? field_unit(us + 1) : NULL;
}

/* One glob against one name, with the rule of compare.h (a literal field after a
 * wildcard keeps to its unit). */
int sx_compare_glob_one(const char *pat, const char *name)
{
    if (fnmatch(pat, name, 0) != 0) {
        return 0;
    }
    const char *us = strrchr(pat, '_');
    if (us == NULL || strpbrk(us, "*?[") != NULL || strpbrk(pat, "*?[") == NULL) {
        return 1;
    }
    const char *want = field_unit(us + 1), *have = name_unit(name);
    return want == NULL || (have != NULL && strcmp(want, have) == 0);
}

int sx_compare_glob_match(const char *globs, const char *name)
{
    if (globs == NULL || *globs == '\0') {
        return 1;
    }
    const char *p = globs;
    while (*p) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        char pat[128];
        if (len > 0 && len < sizeof pat) {
            memcpy(pat, p, len);
            pat[len] = '\0';
            if (sx_compare_glob_one(pat, name)) {
                return 1;
            }
        }
        p += len;
        if (*p == ',') {
            p++;
        }
    }
    return 0;
}

double *sx_compare_slot(sx_result *r, const sx_compare_column *col, size_t row)
{
    switch (col->kind) {
    case SX_COMPARE_KIND_THETA:
        return &r->theta[row];
    case SX_COMPARE_KIND_OMEGA:
        return &r->omega[row];
    case SX_COMPARE_KIND_DELTA:
        return &r->delta[row];
    case SX_COMPARE_KIND_HINGE:
        return &sx_result_hinge(r, row, col->index)[col->field];
    case SX_COMPARE_KIND_FORCE:
        return col->field == SX_FORCE_MAG ? NULL : &sx_result_force(r, row, col->index)[col->field];
    case SX_COMPARE_KIND_PRISM:
        return &r->prism_x[row];
    case SX_COMPARE_KIND_DRIVE:
        return &r->drive_force[row];
    case SX_COMPARE_KIND_BASE:
        return &sx_result_base(r, row)[col->field];
    case SX_COMPARE_KIND_UNIT_ANGLE:
        return r->unit_angles ? &sx_result_unit_angle(r, row, col->index)[col->field] : NULL;
    case SX_COMPARE_KIND_STOP_TIME:
        break;
    }
    return NULL;
}

sx_result *sx_compare_nan_result(const sx_topology *topo, const double *t, size_t rows,
                                 int unit_angles)
{
    sx_result *r = sx_result_create(topo);
    if (r == NULL || (unit_angles && sx_result_unit_angles_enable(r) != SX_OK) ||
        sx_result_reserve(r, rows) != SX_OK) {
        sx_result_destroy(r);
        return NULL;
    }
    for (size_t k = 0; k < rows; k++) {
        size_t row = 0;
        if (sx_result_append(r, &row) != SX_OK) {
            sx_result_destroy(r);
            return NULL;
        }
        r->t[row] = t[k];
        r->theta[row] = r->omega[row] = r->delta[row] = r->prism_x[row] = NAN;
        r->drive_force[row] = NAN;
        double *h = sx_result_hinge(r, row, 0), *f = sx_result_force(r, row, 0);
        for (int i = 0; i < topo->point_count * SX_HINGE_FIELDS; i++) {
            h[i] = NAN;
        }
        for (int i = 0; i < topo->joint_count * 2; i++) {
            f[i] = NAN;
        }
        for (int i = 0; i < SX_BASE_FIELDS; i++) {
            sx_result_base(r, row)[i] = NAN;
        }
        for (int u = 2; r->unit_angles && u <= r->units; u++) {
            sx_result_unit_angle(r, row, u)[0] = sx_result_unit_angle(r, row, u)[1] = NAN;
        }
    }
    return r;
}

void sx_compare_present_derived(const sx_compare_column *all, size_t n, unsigned char *present)
{
    for (size_t c = 2; c < n; c++) {
        if (all[c].kind == SX_COMPARE_KIND_FORCE && all[c].field == SX_FORCE_MAG) {
            present[c] = present[c - 2] && present[c - 1];
        }
    }
}

double sx_compare_value(const sx_result *r, const sx_compare_column *col, size_t row)
{
    switch (col->kind) {
    case SX_COMPARE_KIND_THETA:
        return r->theta[row];
    case SX_COMPARE_KIND_OMEGA:
        return r->omega[row];
    case SX_COMPARE_KIND_DELTA:
        return r->delta[row];
    case SX_COMPARE_KIND_HINGE:
        return sx_result_hinge(r, row, col->index)[col->field];
    case SX_COMPARE_KIND_FORCE: {
        const double *f = sx_result_force(r, row, col->index);
        return col->field == SX_FORCE_MAG ? hypot(f[0], f[1]) : f[col->field];
    }
    case SX_COMPARE_KIND_PRISM:
        return r->prism_x[row];
    case SX_COMPARE_KIND_STOP_TIME:
        return r->t[r->rows - 1];
    case SX_COMPARE_KIND_DRIVE:
        return r->drive_force[row];
    case SX_COMPARE_KIND_BASE:
        return sx_result_base(r, row)[col->field];
    case SX_COMPARE_KIND_UNIT_ANGLE:
        return r->unit_angles ? sx_result_unit_angle(r, row, col->index)[col->field] : NAN;
    }
    return NAN;
}

size_t sx_compare_columns(const sx_topology *topo, sx_compare_column *cols)
{
    size_t n = 0;
#define ADD(nm_fmt, file_, kind_, index_, field_, ...)                                    \
    do {                                                                                 \
        if (cols != NULL) {                                                              \
            memset(&cols[n], 0, sizeof cols[n]);                                         \
            snprintf(cols[n].name, sizeof cols[n].name, nm_fmt, __VA_ARGS__);            \
            cols[n].file = file_;                                                        \
            cols[n].kind = kind_;                                                        \
            cols[n].index = index_;                                                      \
            cols[n].field = field_;                                                      \
            cols[n].group = column_group(kind_, field_);                                 \
        }                                                                                \
        n++;                                                                             \
    } while (0)
    ADD("%s", SX_COMPARE_TRAJECTORY, SX_COMPARE_KIND_THETA, 0, 0, sx_trajectory_column_names[1]);
    ADD("%s", SX_COMPARE_TRAJECTORY, SX_COMPARE_KIND_OMEGA, 0, 0, sx_trajectory_column_names[2]);
    ADD("%s", SX_COMPARE_TRAJECTORY, SX_COMPARE_KIND_DELTA, 0, 0, sx_trajectory_column_names[3]);
    ADD("%s", SX_COMPARE_TRAJECTORY, SX_COMPARE_KIND_DRIVE, 0, 0, sx_trajectory_column_names[4]);
    ADD("%s", SX_COMPARE_TRAJECTORY, SX_COMPARE_KIND_STOP_TIME, 0, 0, "t_stop");
    for (int q = 0; q < 2; q++) { /* trajectory.csv's order: theta_2..theta_N, omega_2.. */
        for (int u = 2; u <= topo->units; u++) {
            ADD("%s_%d", SX_COMPARE_TRAJECTORY, SX_COMPARE_KIND_UNIT_ANGLE, u, q,
                sx_trajectory_column_names[1 + q], u);
        }
    }
    for (int p = 0; p < topo->point_count; p++) {
        for (int q = 0; q < SX_HINGE_FIELDS; q++) {
            ADD("%s_%s", SX_COMPARE_HINGES, SX_COMPARE_KIND_HINGE, p, q, topo->points[p].name,
                sx_hinge_field_names[q]);
        }
    }
    for (int j = 0; j < topo->joint_count; j++) {
        for (int q = 0; q < SX_FORCE_FIELDS; q++) {
            ADD("%s_%s", SX_COMPARE_FORCES, SX_COMPARE_KIND_FORCE, j, q, topo->joints[j].name,
                sx_force_field_names[q]);
        }
    }
    ADD("%s", SX_COMPARE_FORCES, SX_COMPARE_KIND_PRISM, 0, 0, SX_PRISM_COLUMN);
    for (int q = 0; q < SX_BASE_FIELDS; q++) {
        ADD("%s", SX_COMPARE_FORCES, SX_COMPARE_KIND_BASE, 0, q, sx_base_column_names[q]);
    }
#undef ADD
    return n;
}

size_t sx_compare_missing_in_file(sx_text *t, const unsigned char *present,
                                  const sx_compare_column *all, size_t n, const char *columns,
                                  int file)
{
    size_t want = 0, lack = 0;
    for (size_t c = 0; c < n; c++) {
        if (all[c].file == (sx_compare_file)file && all[c].kind != SX_COMPARE_KIND_STOP_TIME &&
            sx_compare_glob_match(columns, all[c].name)) {
            want++;
            lack += present != NULL && !present[c];
        }
    }
    if (lack == 0) {
        return 0;
    }
    sx_text_printf(t, "%s:", sx_result_file_names[file]);
    /* the shorter list: the ones it lacks, or all but the ones it has */
    const int all_but = lack > 3 && want - lack < lack;
    if (lack == want && want > 3) {
        sx_text_printf(t, " all %zu columns", want);
    } else if (all_but) {
        sx_text_printf(t, " %zu of %zu columns, all but", lack, want);
    }
    for (size_t c = 0; c < n && !(lack == want && want > 3); c++) {
        if (all[c].file == (sx_compare_file)file && all[c].kind != SX_COMPARE_KIND_STOP_TIME &&
            sx_compare_glob_match(columns, all[c].name) && !present[c] == !all_but) {
            sx_text_printf(t, " %s", all[c].name);
        }
    }
    return lack;
}

int sx_compare_has_column(const sx_result *r, const unsigned char *present,
                          const sx_compare_column *col, size_t c)
{
    return (present == NULL || present[c]) &&
           (col->kind != SX_COMPARE_KIND_UNIT_ANGLE || r->unit_angles);
}

sx_status sx_compare_row_append(sx_result *o, const sx_result *r, size_t j,
                                const sx_compare_column *all, size_t n)
{
    size_t row = 0;
    sx_status st = sx_result_append(o, &row);
    if (st != SX_OK) {
        return st;
    }
    o->t[row] = r->t[j];
    for (size_t c = 0; c < n; c++) {
        double *v = sx_compare_slot(o, &all[c], row);
        if (v != NULL) {
            *v = sx_compare_value(r, &all[c], j);
        }
    }
    return SX_OK;
}


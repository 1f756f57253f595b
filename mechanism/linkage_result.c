#define _DEFAULT_SOURCE /* MAP_ANONYMOUS, madvise, MADV_HUGEPAGE */
/* linkage_result.c -- the samples of a linkage run (mechanism_linkage_result.h): allocation, the
 * general output files (one header line, every number the shortest text that reads back
 * exactly, each file written to a temporary file and renamed) and the summary's
 * model-independent part. */
#include "mechanism_linkage_result.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef __linux__
#include <sys/mman.h>
#endif

/* The per-sample arrays of bodies, points and reactions (as sx_result's, result.c;
 * megabytes: ~2.4 kB a row on the paper case) are zeroed blocks. Above BLOCK_MAP_MIN
 * bytes an anonymous mapping of whole huge pages, advised for transparent huge pages: a
 * run writes them row by row, and in 4 kB pages that is one page fault every two rows
 * (the paper case: 1550 faults, ~9 % of the `linkage` command on a virtual machine), in
 * 2 MB pages a handful. The mapping's pages are zero without being touched (calloc's
 * promise, and the rows never reached are never touched). *mapped: the mapping's length,
 * 0 for calloc's block. */
#define BLOCK_MAP_MIN ((size_t)4 << 20)
#define BLOCK_HUGE_PAGE ((size_t)2 << 20)

static double *block_zeroed(size_t count, size_t *mapped)
{
    *mapped = 0;
    if (count > (SIZE_MAX - BLOCK_HUGE_PAGE) / sizeof(double))
        return NULL;
    const size_t bytes = (count ? count : 1) * sizeof(double);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (bytes >= BLOCK_MAP_MIN) {
        /* a whole number of huge pages: the kernel then aligns the mapping to them */
        const size_t len = (bytes + BLOCK_HUGE_PAGE - 1) / BLOCK_HUGE_PAGE * BLOCK_HUGE_PAGE;
        void *m = mmap(NULL, len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (m != MAP_FAILED) {
            (void)madvise(m, len, MADV_HUGEPAGE); /* advice: 4 kB pages if refused */
            *mapped = len;
            return m;
        }
    }
#endif
    return calloc(1, bytes);
}

static void block_free(double *d, size_t mapped)
{
#ifdef __linux__
    if (d != NULL && mapped != 0) {
        munmap(d, mapped);
        return;
    }
#endif
    (void)mapped;
    free(d);
}

void sx_linkage_result_destroy(sx_linkage_result *r)
{
    if (r == NULL)
        return;
    free(r->t);
    free(r->input);
    block_free(r->body, r->mapped[0]);
    block_free(r->point, r->mapped[1]);
    block_free(r->reaction, r->mapped[2]);
    free(r->drive);
    free(r->input_force);
    free(r->energy);
    free(r);
}

static sx_linkage_result *result_create(const sx_linkage *L, size_t rows, size_t kinematics)
{
    sx_linkage_result *r = calloc(1, sizeof *r);
    if (r == NULL)
        return NULL;
    r->last_kinematics = kinematics < rows;
    r->body_count = L->body_count;
    r->point_count = L->point_count;
    r->joint_count = L->joint_count;
    r->capacity = rows;
    r->t = malloc(rows * sizeof *r->t);
    r->input = malloc(rows * 3 * sizeof *r->input);
    r->body = block_zeroed(kinematics * (size_t)L->body_count * SX_LB_FIELDS, &r->mapped[0]);
    r->point =
        block_zeroed(kinematics * (size_t)(L->point_count ? L->point_count : 1) * SX_HINGE_FIELDS,
                     &r->mapped[1]);
    r->reaction = block_zeroed(rows * (size_t)(L->joint_count ? L->joint_count : 1) * SX_LJ_FIELDS,
                               &r->mapped[2]);
    r->drive = malloc(rows * sizeof *r->drive);
    r->input_force = malloc(rows * sizeof *r->input_force);
    r->energy = malloc(rows * sizeof *r->energy);
    if (!r->t || !r->input || !r->body || !r->point || !r->reaction || !r->drive ||
        !r->input_force || !r->energy) {
        sx_linkage_result_destroy(r);
        return NULL;
    }
    return r;
}

sx_linkage_result *sx_linkage_result_create(const sx_linkage *L, size_t rows)
{
    return result_create(L, rows, rows);
}

sx_linkage_result *sx_linkage_result_create_last(const sx_linkage *L, size_t rows)
{
    return result_create(L, rows, 1);
}

static const char *const body_fields[SX_LB_FIELDS] = {"x",  "y",  "phi", "vx",   "vy",
                                                      "omega", "ax", "ay", "alpha"};
static const char *const reaction_fields[SX_LJ_FIELDS] = {"fx", "fy", "mz"};

/* ",NUMBER" (or "NUMBER" first in a row) straight into the buffer: sx_format_double's
 * text, NUL-terminated as sx_text_printf leaves it (a printf per number was a third of
 * the command's time). */
static void put_value(sx_text *b, double v, int comma)
{
    if (b->failed)
        return;
    if (b->s == NULL || b->cap - b->len < 32) {
        size_t cap = b->cap ? 2 * b->cap : 1 << 16;
        char *t = realloc(b->s, cap);
        if (t == NULL) {
            b->failed = 1;
            return;
        }
        b->s = t;
        b->cap = cap;
    }
    if (comma)
        b->s[b->len++] = ',';
    const int n = sx_format_double(v, b->s + b->len, (int)(b->cap - b->len));
    b->len += n > 0 ? (size_t)n : 0;
    b->s[b->len] = '\0';
}

static void put_number(sx_text *b, double v)
{
    put_value(b, v + 0.0, 1);
}

static void put_time(sx_text *b, double t)
{
    put_value(b, t, 0);
}

static sx_status write_bodies(const sx_linkage *L, const sx_linkage_result *r, const char *dir,
                              char *err, size_t errlen)
{
    sx_text b = {0};
    sx_text_printf(&b, "t");
    for (int k = 1; k < L->body_count; k++)
        for (int f = 0; f < SX_LB_FIELDS; f++)
            sx_text_printf(&b, ",%s_%s", L->bodies[k].name, body_fields[f]);
    sx_text_printf(&b, "\n");
    for (size_t row = 0; row < r->rows; row++) {
        put_time(&b, r->t[row]);
        for (int k = 1; k < L->body_count; k++) {
            const double *v = sx_linkage_result_body(r, row, k);
            for (int f = 0; f < SX_LB_FIELDS; f++)
                put_number(&b, v[f]);
        }
        sx_text_printf(&b, "\n");
    }
    return sx_text_write(&b, dir, "bodies.csv", err, errlen);
}

static sx_status write_points(const sx_linkage *L, const sx_linkage_result *r, const char *dir,
                              char *err, size_t errlen)
{
    sx_text b = {0};
    sx_text_printf(&b, "t");
    for (int p = 0; p < L->point_count; p++)
        for (int f = 0; f < SX_HINGE_FIELDS; f++)
            sx_text_printf(&b, ",%s@%s_%s", L->points[p].name, L->bodies[L->points[p].body].name,
                           sx_hinge_field_names[f]);
    sx_text_printf(&b, "\n");
    for (size_t row = 0; row < r->rows; row++) {
        put_time(&b, r->t[row]);
        for (int p = 0; p < L->point_count; p++) {
            const double *v = sx_linkage_result_point(r, row, p);
            for (int f = 0; f < SX_HINGE_FIELDS; f++)
                put_number(&b, v[f]);
        }
        sx_text_printf(&b, "\n");
    }
    return sx_text_write(&b, dir, "points.csv", err, errlen);
}

static sx_status write_reactions(const sx_linkage *L, const sx_linkage_result *r,
                                 const char *dir, char *err, size_t errlen)
{
    sx_text b = {0};
    sx_text_printf(&b, "t");
    for (int j = 0; j < L->joint_count; j++)
        for (int f = 0; f < SX_LJ_FIELDS; f++)
            sx_text_printf(&b, ",%s_%s", L->joints[j].name, reaction_fields[f]);
    sx_text_printf(&b, "\n");
    for (size_t row = 0; row < r->rows; row++) {
        put_time(&b, r->t[row]);
        for (int j = 0; j < L->joint_count; j++) {
            const double *v = sx_linkage_result_reaction(r, row, j);
            for (int f = 0; f < SX_LJ_FIELDS; f++)
                put_number(&b, v[f]);
        }
        sx_text_printf(&b, "\n");
    }
    return sx_text_write(&b, dir, "reactions.csv", err, errlen);
}

static sx_status write_input(const sx_linkage_result *r, const char *dir, char *err,
                             size_t errlen)
{
    sx_text b = {0};
    sx_text_printf(&b, "t,s,s_rate,s_accel,drive,input_force,energy\n");
    for (size_t row = 0; row < r->rows; row++) {
        put_time(&b, r->t[row]);
        for (int c = 0; c < 3; c++)
            put_number(&b, r->input[3 * row + c]);
        put_number(&b, r->drive[row]);
        put_number(&b, r->input_force[row]);
        put_number(&b, r->energy[row]);
        sx_text_printf(&b, "\n");
    }
    return sx_text_write(&b, dir, "input.csv", err, errlen);
}

sx_status sx_linkage_result_write_csv(const sx_linkage *L, const sx_linkage_result *r,
                                      const char *dir, char *err, size_t errlen)
{
    if (r == NULL || r->rows == 0) {
        snprintf(err, errlen, "no rows to write");
        return SX_ERR_NUMERIC;
    }
    sx_status st = write_bodies(L, r, dir, err, errlen);
    if (st == SX_OK)
        st = write_points(L, r, dir, err, errlen);
    if (st == SX_OK)
        st = write_reactions(L, r, dir, err, errlen);
    if (st == SX_OK)
        st = write_input(r, dir, err, errlen);
    return st;
}

static const char *input_kind_name(sx_link_input_kind k)
{
    switch (k) {
    case SX_INPUT_JOINT_ANGLE: return "joint angle";
    case SX_INPUT_JOINT_SLIDE: return "joint slide";
    case SX_INPUT_BODY_ANGLE: return "body angle";
    }
    return "unknown";
}

cJSON *sx_linkage_summary_stop(cJSON *o, sx_stop_reason reason, double t_stop,
                               const sx_linkage_result *r)
{
    const double *in = r->input + 3 * (r->rows - 1);
    cJSON *stop = sx_summary_stop(o, reason, t_stop, in[0], in[1], in[2], r->rows);
    cJSON_AddNumberToObject(stop, "s", in[0]);
    cJSON_AddNumberToObject(stop, "s_rate", in[1]);
    cJSON_AddNumberToObject(stop, "s_accel", in[2]);
    return stop;
}

void sx_linkage_summary_add_result(cJSON *o, const sx_linkage *L, const sx_linkage_result *r)
{
    cJSON *lk = cJSON_AddObjectToObject(o, "linkage");
    cJSON_AddStringToObject(lk, "path", L->path);
    cJSON_AddStringToObject(lk, "name", L->name);
    cJSON_AddNumberToObject(lk, "bodies", L->body_count - 1);
    cJSON_AddNumberToObject(lk, "points", L->point_count);
    cJSON_AddNumberToObject(lk, "joints", L->joint_count);
    cJSON_AddNumberToObject(lk, "loads", L->load_count);
    cJSON *in = cJSON_AddObjectToObject(lk, "input");
    cJSON_AddStringToObject(in, "kind", input_kind_name(L->input.kind));
    cJSON_AddStringToObject(in, "of", L->input.kind == SX_INPUT_BODY_ANGLE
                                          ? L->bodies[L->input.index].name
                                          : L->joints[L->input.index].name);
    cJSON_AddNumberToObject(in, "value", L->input.value);
    cJSON_AddNumberToObject(in, "rate", L->input.rate);
    if (isfinite(L->input.stop))
        cJSON_AddNumberToObject(in, "stop", L->input.stop);
    cJSON_AddStringToObject(lk, "drive", L->drive.site == SX_DRIVE_SITE_NONE
                                             ? "none"
                                             : sx_drive_mode_name(L->drive.mode));
    /* per-joint peaks of |(fx, fy)| */
    cJSON *joints = cJSON_AddArrayToObject(o, "joints");
    int peak_joint = -1;
    double peak = 0.0, peak_t = 0.0;
    for (int j = 0; j < L->joint_count; j++) {
        size_t best = 0;
        double mag = -1.0;
        for (size_t row = 0; row < r->rows; row++) {
            const double *v = sx_linkage_result_reaction(r, row, j);
            const double m = hypot(v[0], v[1]);
            if (m > mag)
                mag = m, best = row;
        }
        const double *v = sx_linkage_result_reaction(r, best, j);
        cJSON *jo = cJSON_CreateObject();
        cJSON_AddStringToObject(jo, "joint", L->joints[j].name);
        cJSON_AddNumberToObject(jo, "magnitude", mag);
        cJSON_AddNumberToObject(jo, "fx", v[0]);
        cJSON_AddNumberToObject(jo, "fy", v[1]);
        cJSON_AddNumberToObject(jo, "mz", v[2]);
        cJSON_AddNumberToObject(jo, "t", r->t[best]);
        cJSON_AddNumberToObject(jo, "row", (double)best);
        cJSON_AddItemToArray(joints, jo);
        if (mag > peak)
            peak = mag, peak_joint = j, peak_t = r->t[best];
    }
    cJSON *pk = cJSON_AddObjectToObject(o, "peak_force");
    cJSON_AddStringToObject(pk, "joint", peak_joint >= 0 ? L->joints[peak_joint].name : "");
    cJSON_AddNumberToObject(pk, "magnitude", peak);
    cJSON_AddNumberToObject(pk, "t", peak_t);
    size_t dmax = 0;
    for (size_t row = 0; row < r->rows; row++)
        if (fabs(r->drive[row]) > fabs(r->drive[dmax]))
            dmax = row;
    cJSON *dp = cJSON_AddObjectToObject(o, "drive");
    cJSON_AddNumberToObject(dp, "peak", r->drive[dmax]);
    cJSON_AddNumberToObject(dp, "t", r->t[dmax]);
}

/* linkage_scissor_result.c -- a linkage run of a scissor case in the scissor result format
 * (mechanism_linkage_result.h). */
#include "mechanism_linkage_result.h"

#include "mechanism_linkage_scissor.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The linkage point of each topology point: the first on a moving body of that name. */
static int map_points(const sx_topology *topo, const sx_linkage *L, int *point_of, char *err,
                      size_t errlen)
{
    for (int p = 0; p < topo->point_count; p++) {
        point_of[p] = -1;
        for (int k = 0; k < L->point_count && point_of[p] < 0; k++) {
            if (L->points[k].body != SX_LINK_GROUND &&
                strcmp(L->points[k].name, topo->points[p].name) == 0) {
                point_of[p] = k;
            }
        }
        if (point_of[p] < 0) {
            snprintf(err, errlen, "linkage '%s': no moving body carries the scissor point %s",
                     L->name, topo->points[p].name);
            return 0;
        }
    }
    return 1;
}

sx_status sx_linkage_scissor_map(const sx_topology *topo, const sx_linkage *L, int *point_of,
                                 int *joint_of, int *guide, char *err, size_t errlen)
{
    if (!map_points(topo, L, point_of, err, errlen)) {
        return SX_ERR_INPUT;
    }
    for (int j = 0; j < topo->joint_count; j++) {
        joint_of[j] = sx_linkage_find_joint(L, topo->joints[j].name);
        if (joint_of[j] < 0) {
            snprintf(err, errlen, "linkage '%s': no joint %s", L->name, topo->joints[j].name);
            return SX_ERR_INPUT;
        }
    }
    *guide = sx_linkage_find_joint(L, SX_SCISSOR_GUIDE_JOINT);
    if (*guide < 0) {
        snprintf(err, errlen, "linkage '%s': no joint %s", L->name, SX_SCISSOR_GUIDE_JOINT);
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

void sx_linkage_scissor_sink_free(sx_linkage_scissor_sink *s)
{
    free(s->point_of);
    free(s->joint_of);
    free(s->hinges);
    free(s->forces);
    memset(s, 0, sizeof *s);
}

sx_status sx_linkage_scissor_sink_init(sx_linkage_scissor_sink *s, const sx_case *c,
                                       const sx_topology *topo, const sx_linkage *L, sx_result *out,
                                       char *err, size_t errlen)
{
    memset(s, 0, sizeof *s);
    const int N = c->units;
    if (topo->units != N || out->units != N || out->rows != 0 || L->body_count != 2 * N + 2) {
        snprintf(err, errlen, "linkage '%s': not the linkage of this %d-unit case (%d bodies)",
                 L->name, N, L->body_count);
        return SX_ERR_INPUT;
    }
    s->c = c, s->topo = topo, s->L = L, s->out = out, s->guide = -1;
    s->point_of = malloc((size_t)topo->point_count * sizeof *s->point_of);
    s->joint_of = malloc((size_t)topo->joint_count * sizeof *s->joint_of);
    s->hinges = malloc((size_t)topo->point_count * SX_HINGE_FIELDS * sizeof *s->hinges);
    s->forces = malloc((size_t)topo->joint_count * 2 * sizeof *s->forces);
    sx_status st = s->point_of && s->joint_of && s->hinges && s->forces ? SX_OK : SX_ERR_NOMEM;
    if (st == SX_OK) {
        st = sx_linkage_scissor_map(topo, L, s->point_of, s->joint_of, &s->guide, err, errlen);
    }
    if (st == SX_OK && !sx_case_units_equal(c, NULL, NULL)) {
        st = sx_result_unit_angles_enable(out);
    }
    if (st == SX_ERR_NOMEM) {
        snprintf(err, errlen, "linkage '%s': out of memory", L->name);
    }
    if (st != SX_OK) {
        sx_linkage_scissor_sink_free(s);
    }
    return st;
}

sx_status sx_linkage_scissor_sink_row(void *sink, const sx_linkage_result *lr, size_t k, char *err,
                                      size_t errlen)
{
    sx_linkage_scissor_sink *s = sink;
    const sx_topology *topo = s->topo;
    sx_result *out = s->out;
    const size_t kin = sx_linkage_result_kinematics_row(lr, k);
    /* a first row: room for every row the run can have (untouched pages cost nothing) */
    sx_status st =
        out->rows < out->capacity
            ? SX_OK
            : sx_result_reserve(out, lr->capacity > out->rows ? lr->capacity : out->rows + 1);
    for (int p = 0; p < topo->point_count && st == SX_OK; p++) {
        memcpy(s->hinges + (size_t)p * SX_HINGE_FIELDS,
               sx_linkage_result_point(lr, kin, s->point_of[p]),
               SX_HINGE_FIELDS * sizeof *s->hinges);
    }
    for (int j = 0; j < topo->joint_count && st == SX_OK; j++) {
        const double *f = sx_linkage_result_reaction(lr, k, s->joint_of[j]);
        s->forces[2 * j] = f[SX_LJ_FX];
        s->forces[2 * j + 1] = f[SX_LJ_FY];
    }
    if (st == SX_OK) {
        const sx_row_values v = {.t = lr->t[k],
                                 .theta = lr->input[3 * k],
                                 .omega = lr->input[3 * k + 1],
                                 .delta = lr->input[3 * k + 2],
                                 .prism_x = sx_linkage_result_reaction(lr, k, s->guide)[SX_LJ_FX],
                                 .drive_force = lr->drive != NULL ? lr->drive[k] : 0.0,
                                 .hinges = s->hinges,
                                 .forces = s->forces};
        st = sx_result_append_values(out, topo, &v);
    }
    for (int t = 2; st == SX_OK && out->unit_angles && t <= s->c->units; t++) {
        const double *a = sx_linkage_result_body(lr, kin, sx_scissor_body_pole(t, SX_POLE_A));
        const double *b = sx_linkage_result_body(lr, kin, sx_scissor_body_pole(t, SX_POLE_B));
        double *u = sx_result_unit_angle(out, out->rows - 1, t);
        u[0] = a[SX_LB_PHI] - b[SX_LB_PHI];
        u[1] = a[SX_LB_OMEGA] - b[SX_LB_OMEGA];
    }
    if (st == SX_ERR_NOMEM) {
        snprintf(err, errlen, "linkage '%s': out of memory (%zu rows)", s->L->name, k + 1);
    }
    return st;
}

sx_status sx_linkage_scissor_result(const sx_case *c, const sx_topology *topo, const sx_linkage *L,
                                    const sx_linkage_result *lr, sx_result *out, char *err,
                                    size_t errlen)
{
    if (lr->body_count != L->body_count || lr->point_count != L->point_count ||
        lr->joint_count != L->joint_count || lr->last_kinematics) {
        snprintf(err, errlen, "linkage '%s': not the linkage of this %d-unit case (%d bodies)",
                 L->name, c->units, L->body_count);
        return SX_ERR_INPUT;
    }
    sx_linkage_scissor_sink s;
    sx_status st = sx_linkage_scissor_sink_init(&s, c, topo, L, out, err, errlen);
    if (st == SX_OK) {
        st = sx_result_reserve(out, lr->rows);
        if (st == SX_ERR_NOMEM) {
            snprintf(err, errlen, "linkage '%s': out of memory (%zu rows)", L->name, lr->rows);
        }
    }
    for (size_t k = 0; k < lr->rows && st == SX_OK; k++) {
        st = sx_linkage_scissor_sink_row(&s, lr, k, err, errlen);
    }
    sx_linkage_scissor_sink_free(&s); /* (init leaves nothing to free when it fails) */
    return st;
}

sx_status sx_linkage_scissor_write(const sx_case *c, const sx_linkage *L,
                                   const sx_linkage_result *lr, const char *dir, char *err,
                                   size_t errlen)
{
    sx_topology *topo = sx_topology_create(c->units);
    sx_result *res = topo != NULL ? sx_result_create(topo) : NULL;
    sx_status st = res != NULL ? SX_OK : SX_ERR_NOMEM;
    if (st == SX_OK) {
        st = sx_linkage_scissor_result(c, topo, L, lr, res, err, errlen);
    } else {
        snprintf(err, errlen, "%s: out of memory", dir);
    }
    if (st == SX_OK) {
        st = sx_result_write(res, topo, dir, err, errlen);
    }
    sx_result_destroy(res);
    sx_topology_destroy(topo);
    return st;
}

int sx_linkage_scissor_joint(const sx_topology *topo, const sx_linkage *L, int lj)
{
    const char *name = lj >= 0 && lj < L->joint_count ? L->joints[lj].name : "";
    if (strcmp(name, SX_SCISSOR_GUIDE_JOINT) == 0)
        name = "i_11";
    for (int j = 0; j < topo->joint_count; j++)
        if (strcmp(topo->joints[j].name, name) == 0)
            return j;
    return 0;
}

/* model.c -- the solids of a case, their placement at theta, the checked pairs and their
 * congruence classes, and the closest pair at one angle. */
#include "clearance_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { NAME_MAX_LEN = 32, PAIR_NAME_LEN = 2 * NAME_MAX_LEN + 2 };

struct sx_clearance_model {
    sx_case c; /* copy, [geometry] defaults filled */
    sx_topology *topo;
    int solid_count, pole_count;
    sx_clearance_solid *solids;
    int *pin_joint;             /* joint index of each pin solid, -1 for poles */
    char (*names)[NAME_MAX_LEN];
    unsigned char *jointed;     /* [solid_count][solid_count] */
    int *pair_of;               /* [solid_count][solid_count] -> pair or -1 */
    int pair_count;
    int (*pairs)[2];
    char (*pair_names)[PAIR_NAME_LEN];
    double *radius;             /* bounding-ball radius of each solid */
    int *pair_class;            /* lowest pair congruent to each pair at every theta */
    int *class_size;            /* pairs in the class of a class's lowest pair, else 0 */
    int seed_pair;              /* closest pair of the last sx_clearance_at */
    double theta;               /* current placement, NaN before the first */
    sx_clearance_sample *sweep; /* the last sx_clearance_sweep's rows (trajectory cache) */
    size_t sweep_samples;
    sx_clearance_range range;   /* and its usable range */
};

static const double PI = 3.14159265358979323846;

static void fail(char *err, size_t errlen, const char *msg)
{
    if (err != NULL && errlen > 0) {
        snprintf(err, errlen, "%s", msg);
    }
}

void sx_clearance_destroy(sx_clearance_model *m)
{
    if (m == NULL) {
        return;
    }
    sx_topology_destroy(m->topo);
    free(m->solids);
    free(m->pin_joint);
    free(m->names);
    free(m->jointed);
    free(m->pair_of);
    free(m->pairs);
    free(m->pair_names);
    free(m->radius);
    free(m->pair_class);
    free(m->class_size);
    free(m->sweep);
    free(m);
}

static void mark_jointed(sx_clearance_model *m, int a, int b)
{
    if (a < 0 || b < 0) {
        return;
    }
    m->jointed[a * m->solid_count + b] = 1;
    m->jointed[b * m->solid_count + a] = 1;
}

/* Congruence of pairs: the chain's units are translated copies of one another and
 * its mirror image (y -> h - y, z -> -z: a rotation by pi about X) swaps a_t and b_t,
 * so many pairs have one distance at every theta. A pair is congruent to an earlier
 * one when a translation, possibly with that rotation and with the two solids
 * swapped, carries one onto the other. Every point of the chain is linear in
 * (sin theta/2, cos theta/2) (docs/model.md), so agreement at two angles with independent
 * such vectors holds at all; three are checked. Distances of congruent pairs agree to
 * the bisection tolerance, far inside SX_CLEARANCE_TIE_TOL, so computing one per class
 * keeps every minimum and its pair (the lowest index among ties). */
#define CONGRUENCE_TOL 1e-12

static int close3(const double a[3], const double b[3], double sign)
{
    return fabs(a[0] - sign * b[0]) <= CONGRUENCE_TOL &&
           fabs(a[1] - sign * b[1]) <= CONGRUENCE_TOL && fabs(a[2] - sign * b[2]) <= CONGRUENCE_TOL;
}

/* Solid q is solid p moved by the rotation (flip: (x, y, z) -> (x, -y, -z)) up to the
 * sign of its axes (every shape is symmetric under axis -> -axis). */
static int same_solid(const sx_clearance_solid *p, const sx_clearance_solid *q, int flip)
{
    if (p->shape != q->shape || fabs(p->half_length - q->half_length) > CONGRUENCE_TOL ||
        p->radius != q->radius || p->half_width != q->half_width ||
        p->half_depth != q->half_depth) {
        return 0; /* half_length: the hinge distance, l to rounding */
    }
    const double f = flip ? -1.0 : 1.0;
    const double axis[3] = {p->axis[0], f * p->axis[1], f * p->axis[2]};
    const double side[3] = {p->side[0], f * p->side[1], f * p->side[2]};
    return (close3(q->axis, axis, 1.0) || close3(q->axis, axis, -1.0)) &&
           (p->shape != SX_CLEARANCE_BOX || close3(q->side, side, 1.0) ||
            close3(q->side, side, -1.0));
}

static int congruent_now(const sx_clearance_model *m, int p, int q, int flip, int swap)
{
    const sx_clearance_solid *pa = &m->solids[m->pairs[p][0]], *pb = &m->solids[m->pairs[p][1]];
    const sx_clearance_solid *qa = &m->solids[m->pairs[q][swap]];
    const sx_clearance_solid *qb = &m->solids[m->pairs[q][1 - swap]];
    const double f = flip ? -1.0 : 1.0;
    const double dp[3] = {pb->center[0] - pa->center[0], f * (pb->center[1] - pa->center[1]),
                          f * (pb->center[2] - pa->center[2])};
    const double dq[3] = {qb->center[0] - qa->center[0], qb->center[1] - qa->center[1],
                          qb->center[2] - qa->center[2]};
    /* the offset first: it tells most pairs apart */
    return close3(dq, dp, 1.0) && same_solid(pa, qa, flip) && same_solid(pb, qb, flip);
}

static sx_status find_classes(sx_clearance_model *m)
{
    static const double probe[3] = {0.7, 1.9, 2.6};
    const size_t n = (size_t)m->pair_count + 1;
    m->pair_class = malloc(n * sizeof *m->pair_class);
    m->class_size = calloc(n, sizeof *m->class_size);
    unsigned char *ok = malloc(n * n * 4); /* [p][q][flip][swap] still congruent */
    if (m->pair_class == NULL || m->class_size == NULL || ok == NULL) {
        free(ok);
        return SX_ERR_NOMEM;
    }
    memset(ok, 1, n * n * 4);
    for (int k = 0; k < 3; k++) {
        sx_clearance_place(m, probe[k]);
        for (int q = 0; q < m->pair_count; q++) {
            for (int p = 0; p < q; p++) {
                unsigned char *o = ok + ((size_t)p * n + (size_t)q) * 4;
                for (int v = 0; v < 4; v++) {
                    o[v] = o[v] && congruent_now(m, p, q, v >> 1, v & 1);
                }
            }
        }
    }
    for (int q = 0; q < m->pair_count; q++) {
        m->pair_class[q] = q;
        for (int p = 0; p < q && m->pair_class[q] == q; p++) {
            const unsigned char *o = ok + ((size_t)p * n + (size_t)q) * 4;
            if (m->pair_class[p] == p && (o[0] || o[1] || o[2] || o[3])) {
                m->pair_class[q] = p;
            }
        }
        m->class_size[m->pair_class[q]]++;
    }
    free(ok);
    m->theta = NAN;
    return SX_OK;
}

sx_status sx_clearance_create(const sx_case *c, sx_clearance_model **out, char *err,
                              size_t errlen)
{
    *out = NULL;
    sx_clearance_model *m = calloc(1, sizeof *m);
    if (m == NULL) {
        fail(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    m->c = *c;
    sx_case_geometry_defaults(&m->c);
    sx_status st = sx_case_validate(&m->c, err, errlen);
    if (st != SX_OK) {
        sx_clearance_destroy(m);
        return st;
    }
    m->topo = sx_topology_create(m->c.units);
    if (m->topo == NULL) {
        sx_clearance_destroy(m);
        fail(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    const sx_topology *topo = m->topo;
    m->pole_count = topo->pole_count;
    m->solid_count = topo->pole_count + topo->joint_count;
    const size_t n = (size_t)m->solid_count;
    m->solids = calloc(n, sizeof *m->solids);
    m->pin_joint = calloc(n, sizeof *m->pin_joint);
    m->names = calloc(n, sizeof *m->names);
    m->jointed = calloc(n * n, 1);
    m->pair_of = calloc(n * n, sizeof *m->pair_of);
    m->pairs = calloc(n * (n - 1) / 2 + 1, sizeof *m->pairs);
    m->pair_names = calloc(n * (n - 1) / 2 + 1, sizeof *m->pair_names);
    m->radius = calloc(n, sizeof *m->radius);
    if (m->solids == NULL || m->pin_joint == NULL || m->names == NULL ||
        m->jointed == NULL || m->pair_of == NULL || m->pairs == NULL || m->pair_names == NULL ||
        m->radius == NULL) {
        sx_clearance_destroy(m);
        fail(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    for (int i = 0; i < m->pole_count; i++) {
        m->pin_joint[i] = -1;
        snprintf(m->names[i], NAME_MAX_LEN, "%s", topo->poles[i].name);
    }
    for (int j = 0; j < topo->joint_count; j++) {
        int s = m->pole_count + j;
        m->pin_joint[s] = j;
        snprintf(m->names[s], NAME_MAX_LEN, "pin_%s", topo->joints[j].name);
        const sx_joint *jt = &topo->joints[j];
        /* the two members of a joint touch by design; so do the pin and each pole */
        if (jt->first >= 0 && jt->second >= 0) {
            mark_jointed(m, jt->first, jt->second);
        }
        mark_jointed(m, s, jt->first);
        mark_jointed(m, s, jt->second);
    }
    for (int i = 0; i < m->solid_count; i++) {
        m->jointed[i * m->solid_count + i] = 1;
    }
    for (size_t k = 0; k < n * n; k++) {
        m->pair_of[k] = -1;
    }
    for (int i = 0; i < m->solid_count; i++) {
        for (int j = i + 1; j < m->solid_count; j++) {
            if (m->jointed[i * m->solid_count + j]) {
                continue;
            }
            int p = m->pair_count++;
            m->pairs[p][0] = i;
            m->pairs[p][1] = j;
            snprintf(m->pair_names[p], PAIR_NAME_LEN, "%s/%s", m->names[i], m->names[j]);
            m->pair_of[i * m->solid_count + j] = p;
            m->pair_of[j * m->solid_count + i] = p;
        }
    }
    m->theta = NAN;
    m->seed_pair = -1;
    if (find_classes(m) != SX_OK) {
        sx_clearance_destroy(m);
        fail(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    *out = m;
    return SX_OK;
}

int sx_clearance_solid_count(const sx_clearance_model *m)
{
    return m->solid_count;
}

const char *sx_clearance_solid_name(const sx_clearance_model *m, int solid)
{
    return (solid >= 0 && solid < m->solid_count) ? m->names[solid] : "none";
}

const sx_clearance_solid *sx_clearance_solid_get(const sx_clearance_model *m, int solid)
{
    return &m->solids[solid];
}

int sx_clearance_jointed(const sx_clearance_model *m, int a, int b)
{
    return m->jointed[a * m->solid_count + b];
}

int sx_clearance_pair_count(const sx_clearance_model *m)
{
    return m->pair_count;
}

void sx_clearance_pair(const sx_clearance_model *m, int pair, int *a, int *b)
{
    *a = m->pairs[pair][0];
    *b = m->pairs[pair][1];
}

const char *sx_clearance_pair_name(const sx_clearance_model *m, int pair)
{
    return (pair >= 0 && pair < m->pair_count) ? m->pair_names[pair] : "none";
}

int sx_clearance_pair_find(const sx_clearance_model *m, int a, int b)
{
    if (a < 0 || b < 0 || a >= m->solid_count || b >= m->solid_count) {
        return -1;
    }
    return m->pair_of[a * m->solid_count + b];
}

const sx_case *sx_clearance_case(const sx_clearance_model *m)
{
    return &m->c;
}

static double bounding_radius(const sx_clearance_solid *s);

sx_status sx_clearance_place(sx_clearance_model *m, double theta)
{
    if (!(theta > 0.0 && theta < PI)) {
        return SX_ERR_INPUT;
    }
    if (theta == m->theta) {
        return SX_OK;
    }
    const sx_case *c = &m->c;
    const sx_topology *topo = m->topo;
    for (int i = 0; i < m->pole_count; i++) {
        const sx_pole *pole = &topo->poles[i];
        double p0[2], p1[2];
        sx_reference_point(c, topo, theta, pole->start, p0);
        sx_reference_point(c, topo, theta, pole->end, p1);
        sx_clearance_solid *s = &m->solids[i];
        memset(s, 0, sizeof *s);
        const double dx = p1[0] - p0[0], dy = p1[1] - p0[1];
        const double len = sqrt(dx * dx + dy * dy); /* = l */
        s->center[0] = 0.5 * (p0[0] + p1[0]);
        s->center[1] = 0.5 * (p0[1] + p1[1]);
        s->center[2] = pole->family == SX_POLE_A ? 0.5 * c->layer_gap : -0.5 * c->layer_gap;
        s->axis[0] = dx / len;
        s->axis[1] = dy / len;
        s->side[0] = -s->axis[1];
        s->side[1] = s->axis[0];
        s->half_length = 0.5 * len;
        s->radius = c->pole_radius;
        s->half_width = 0.5 * c->pole_width;
        s->half_depth = 0.5 * c->pole_depth;
        switch (c->pole_section) {
        case SX_SECTION_CAPSULE:
            s->shape = SX_CLEARANCE_CAPSULE;
            break;
        case SX_SECTION_CYLINDER:
            s->shape = SX_CLEARANCE_CYLINDER;
            break;
        case SX_SECTION_BOX:
            s->shape = SX_CLEARANCE_BOX;
            break;
        }
    }
    for (int s_i = m->pole_count; s_i < m->solid_count; s_i++) {
        const sx_joint *jt = &topo->joints[m->pin_joint[s_i]];
        double p[2];
        sx_reference_point(c, topo, theta, jt->point, p);
        sx_clearance_solid *s = &m->solids[s_i];
        memset(s, 0, sizeof *s);
        s->shape = SX_CLEARANCE_CYLINDER;
        s->center[0] = p[0];
        s->center[1] = p[1];
        s->axis[2] = 1.0;
        s->side[0] = 1.0;
        s->half_length = 0.5 * c->pin_length;
        s->radius = c->pin_radius;
    }
    for (int i = 0; i < m->solid_count; i++) {
        m->radius[i] = bounding_radius(&m->solids[i]);
    }
    m->theta = theta;
    return SX_OK;
}

sx_status sx_clearance_pair_query(const sx_clearance_model *m, int a, int b,
                                  sx_clearance_contact *out)
{
    if (sx_clearance_pair_find(m, a, b) < 0 || isnan(m->theta)) {
        return SX_ERR_INPUT;
    }
    return sx_clearance_query(&m->solids[a], &m->solids[b], out);
}

/* Radius of a ball about the centre that holds the solid. */
static double bounding_radius(const sx_clearance_solid *s)
{
    switch (s->shape) {
    case SX_CLEARANCE_CAPSULE:
        return s->half_length + s->radius;
    case SX_CLEARANCE_CYLINDER:
        return sqrt(s->half_length * s->half_length + s->radius * s->radius);
    case SX_CLEARANCE_BOX:
        break;
    }
    return sqrt(s->half_length * s->half_length + s->half_width * s->half_width +
                s->half_depth * s->half_depth);
}

/* Lower bound from the bounding balls (one square root). */
static double sphere_bound(const sx_clearance_model *m, int pair)
{
    const sx_clearance_solid *a = &m->solids[m->pairs[pair][0]];
    const sx_clearance_solid *b = &m->solids[m->pairs[pair][1]];
    const double dx = b->center[0] - a->center[0], dy = b->center[1] - a->center[1],
                 dz = b->center[2] - a->center[2];
    return sqrt(dx * dx + dy * dy + dz * dz) - m->radius[m->pairs[pair][0]] -
           m->radius[m->pairs[pair][1]];
}

/* Running minimum with ties to the lower pair index. */
static void take(double d, int pair, double *best, int *best_pair)
{
    if (*best_pair < 0 || d < *best - SX_CLEARANCE_TIE_TOL) {
        *best = d;
        *best_pair = pair;
    } else if (d <= *best + SX_CLEARANCE_TIE_TOL) {
        if (pair < *best_pair) {
            *best_pair = pair;
        }
        if (d < *best) {
            *best = d;
        }
    }
}

sx_status sx_clearance_at(sx_clearance_model *m, double theta, sx_clearance_sample *out)
{
    sx_status st = sx_clearance_place(m, theta);
    if (st != SX_OK) {
        return st;
    }
    double best = INFINITY;
    int best_pair = -1;
    int interfering = 0;
    /* seed the minimum with the last closest pair: most pairs then fail the bounds */
    int seed = m->seed_pair >= 0 && m->seed_pair < m->pair_count ? m->seed_pair : 0;
    for (int k = -1; k < m->pair_count; k++) {
        const int p = k < 0 ? seed : k;
        if ((k >= 0 && p == seed) || m->class_size[p] == 0) {
            continue; /* the seed is done; a congruent pair's class is computed once */
        }
        const int weight = m->class_size[p];
        const sx_clearance_solid *sa = &m->solids[m->pairs[p][0]];
        const sx_clearance_solid *sb = &m->solids[m->pairs[p][1]];
        if (k >= 0) {
            double ball = sphere_bound(m, p);
            if (ball > best + SX_CLEARANCE_TIE_TOL && ball > 0.0) {
                continue; /* apart, and not the closest */
            }
        }
        double lower = sx_clearance_lower_bound(sa, sb);
        if (k >= 0 && lower > best + SX_CLEARANCE_TIE_TOL) {
            if (lower <= 0.0) {
                interfering += weight * sx_clearance_intersect(sa, sb); /* not closest */
            }
            continue;
        }
        double d = 0.0;
        int hit = 0, calls = 0;
        st = sx_clearance_distance_bounded(sa, sb, lower, &d, &hit, &calls);
        if (st != SX_OK) {
            return st;
        }
        interfering += weight * hit;
        take(d, p, &best, &best_pair);
    }
    m->seed_pair = best_pair;
    out->theta = theta;
    out->min_distance = best;
    out->pair = best_pair;
    out->interfering = interfering;
    return SX_OK;
}

int sx_clearance_interfering_pairs(sx_clearance_model *m, double theta, int *pairs, int max)
{
    if (sx_clearance_place(m, theta) != SX_OK) {
        return 0;
    }
    int count = 0;
    for (int p = 0; p < m->pair_count; p++) {
        const sx_clearance_solid *sa = &m->solids[m->pairs[p][0]];
        const sx_clearance_solid *sb = &m->solids[m->pairs[p][1]];
        if (sx_clearance_lower_bound(sa, sb) > 0.0) {
            continue;
        }
        if (sx_clearance_intersect(sa, sb)) {
            if (count < max && pairs != NULL) {
                pairs[count] = p;
            }
            count++;
        }
    }
    return count;
}

/* 1 if any pair interferes at theta (0 and pi interfere by definition). */
int sx_clearance_any_interference(sx_clearance_model *m, double theta)
{
    if (!(theta > 0.0 && theta < PI)) {
        return 1;
    }
    sx_clearance_place(m, theta);
    for (int p = 0; p < m->pair_count; p++) {
        const sx_clearance_solid *sa = &m->solids[m->pairs[p][0]];
        const sx_clearance_solid *sb = &m->solids[m->pairs[p][1]];
        if (m->class_size[p] > 0 && sx_clearance_lower_bound(sa, sb) <= 0.0 &&
            sx_clearance_intersect(sa, sb)) {
            return 1;
        }
    }
    return 0;
}

const sx_clearance_sample *sx_clearance_cached_sweep(const sx_clearance_model *m, size_t *samples,
                                                     sx_clearance_range *range)
{
    *samples = m->sweep_samples;
    if (range != NULL) {
        *range = m->range;
    }
    return m->sweep;
}

void sx_clearance_cache_sweep(sx_clearance_model *m, const sx_clearance_sample *rows,
                              size_t samples, const sx_clearance_range *range)
{
    sx_clearance_sample *keep = realloc(m->sweep, samples * sizeof *keep);
    if (keep != NULL) { /* no cache when out of memory: the trajectory samples its own */
        memcpy(keep, rows, samples * sizeof *keep);
        m->sweep = keep;
        m->sweep_samples = samples;
        m->range = *range;
    }
}

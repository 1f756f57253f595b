/* query.c -- support functions and the libccd queries: intersection, penetration,
 * and the signed distance by bisection on an inflated support. */
#include "clearance_internal.h"

#include <ccd/ccd.h>
#include <ccd/vec3.h>
#include <math.h>
#include <string.h>

/* libccd's tests are absolute (|x|^2 < DBL_EPSILON); in coordinates scaled by 2^20
 * (exact in binary) they act below 1.5e-8 / 2^20 = 1.4e-14 m. */
#define QUERY_SCALE 1048576.0
/* libccd works in a frame turned by 0.5 rad about (1, 2, 3): symmetric, axis-aligned
 * inputs would otherwise put the origin exactly on a GJK simplex face, where libccd
 * reports a touching contact of depth 0 for solids that overlap. */
static const double QUERY_FRAME[3][3] = {
    {0.88632666461248899, -0.36690738911144433, 0.28249603787013322},
    {0.40188379999990925, 0.91255897277883768, -0.075667248519194874},
    {-0.23003142153743583, 0.18059648118458965, 0.95627948638941884},
};

/* libccd direction -> world direction: R^T v */
static void dir_from_ccd(const ccd_vec3_t *v, double out[3])
{
    const double d[3] = {ccdVec3X(v), ccdVec3Y(v), ccdVec3Z(v)};
    for (int i = 0; i < 3; i++) {
        out[i] = QUERY_FRAME[0][i] * d[0] + QUERY_FRAME[1][i] * d[1] + QUERY_FRAME[2][i] * d[2];
    }
}

/* GJK iterations before EPA; GJK on these shapes converges in well under 100. */
#define QUERY_MAX_ITERATIONS 1000UL
/* EPA stops when a new support point improves the depth by less than this (scaled
 * units: 2^20 * 1e-10 m). */
#define QUERY_EPA_TOLERANCE (QUERY_SCALE * 1e-10)
/* MPR stops refining a portal that a new support point passes by less than this
 * (scaled: 1e-14 m), two orders below the distance tolerance. */
#define QUERY_MPR_TOLERANCE (QUERY_SCALE * 1e-14)
/* First step of the bracket search above a lower bound, m. */
#define QUERY_FIRST_STEP 1e-9
/* Bracket search growth and bound on steps (16^20 * 1e-9 m is far beyond any solid). */
#define QUERY_GROWTH 16.0
#define QUERY_MAX_GROWTH_STEPS 20
#define QUERY_MAX_BISECTIONS 200
/* Erosion stops this fraction short of the bare cores (segments): MPR needs volume. */
#define QUERY_CORE_MARGIN 1e-6

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

void sx_clearance_solid_support(const sx_clearance_solid *s, double inflate, const double dir[3],
                                double out[3])
{
    const double len = sqrt(dot3(dir, dir));
    double u[3] = {1.0, 0.0, 0.0};
    if (len > 0.0) {
        u[0] = dir[0] / len;
        u[1] = dir[1] / len;
        u[2] = dir[2] / len;
    }
    const double da = dot3(u, s->axis);
    const double sa = da >= 0.0 ? s->half_length : -s->half_length;
    for (int k = 0; k < 3; k++) {
        out[k] = s->center[k] + sa * s->axis[k];
    }
    double ball = inflate;
    switch (s->shape) {
    case SX_CLEARANCE_CAPSULE:
        ball += s->radius;
        break;
    case SX_CLEARANCE_CYLINDER: {
        /* rim point from the components along side and axis x side: exactly in the end
         * plane even when u is within 1e-10 of the axis (u - (u.a) a would leave an axial
         * error of 1e-16 / |perp| and tilt flat ends by up to ~1e-10 m) */
        const double depth_dir[3] = {s->axis[1] * s->side[2] - s->axis[2] * s->side[1],
                                     s->axis[2] * s->side[0] - s->axis[0] * s->side[2],
                                     s->axis[0] * s->side[1] - s->axis[1] * s->side[0]};
        const double us = dot3(u, s->side), ud = dot3(u, depth_dir);
        const double pl = sqrt(us * us + ud * ud);
        if (pl > 0.0) {
            for (int k = 0; k < 3; k++) {
                out[k] += s->radius * (us * s->side[k] + ud * depth_dir[k]) / pl;
            }
        }
        break;
    }
    case SX_CLEARANCE_BOX: {
        const double depth_dir[3] = {s->axis[1] * s->side[2] - s->axis[2] * s->side[1],
                                     s->axis[2] * s->side[0] - s->axis[0] * s->side[2],
                                     s->axis[0] * s->side[1] - s->axis[1] * s->side[0]};
        const double sw = dot3(u, s->side) >= 0.0 ? s->half_width : -s->half_width;
        const double sd = dot3(u, depth_dir) >= 0.0 ? s->half_depth : -s->half_depth;
        for (int k = 0; k < 3; k++) {
            out[k] += sw * s->side[k] + sd * depth_dir[k];
        }
        break;
    }
    }
    if (ball < 0.0) {
        ball = 0.0;
    }
    for (int k = 0; k < 3; k++) {
        out[k] += ball * u[k];
    }
}

/* The object libccd sees: a solid, its inflation, and the local frame of the call. */
/* The object libccd sees: a solid, its inflation (m), and the solid moved once into the
 * frame of the call (centred between the pair, turned, scaled), so that a support
 * point costs no transformation. */
typedef struct query_obj {
    const sx_clearance_solid *solid; /* world frame, m */
    sx_clearance_solid local;        /* libccd frame */
    double inflate;                  /* m */
    double origin[3];                /* world point at the libccd origin */
} query_obj;

static void turn(const double in[3], double out[3])
{
    for (int i = 0; i < 3; i++) {
        out[i] = QUERY_FRAME[i][0] * in[0] + QUERY_FRAME[i][1] * in[1] + QUERY_FRAME[i][2] * in[2];
    }
}

static void make_local(query_obj *o)
{
    const sx_clearance_solid *s = o->solid;
    sx_clearance_solid *l = &o->local;
    *l = *s;
    double d[3] = {s->center[0] - o->origin[0], s->center[1] - o->origin[1],
                   s->center[2] - o->origin[2]};
    turn(d, l->center);
    for (int k = 0; k < 3; k++) {
        l->center[k] *= QUERY_SCALE;
    }
    turn(s->axis, l->axis);
    turn(s->side, l->side);
    l->half_length = s->half_length * QUERY_SCALE;
    l->radius = s->radius * QUERY_SCALE;
    l->half_width = s->half_width * QUERY_SCALE;
    l->half_depth = s->half_depth * QUERY_SCALE;
}

static void query_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *vec)
{
    const query_obj *o = obj;
    const double d[3] = {ccdVec3X(dir), ccdVec3Y(dir), ccdVec3Z(dir)};
    double p[3];
    sx_clearance_solid_support(&o->local, o->inflate * QUERY_SCALE, d, p);
    ccdVec3Set(vec, p[0], p[1], p[2]);
}

/* MPR's interior points: off the axis, to opposite sides for the two solids, so that
 * the portal's centre ray is never collinear with coaxial solids. */
static void query_center_offset(const query_obj *o, double sign, ccd_vec3_t *center)
{
    const sx_clearance_solid *s = &o->local;
    double off = 0.0;
    switch (s->shape) {
    case SX_CLEARANCE_CAPSULE:
        off = 0.5 * (s->radius + o->inflate * QUERY_SCALE);
        break;
    case SX_CLEARANCE_CYLINDER:
        off = 0.5 * s->radius;
        break;
    case SX_CLEARANCE_BOX:
        off = 0.5 * s->half_width;
        break;
    }
    if (off < 0.0) {
        off = 0.0;
    }
    off *= sign;
    ccdVec3Set(center, s->center[0] + off * s->side[0], s->center[1] + off * s->side[1],
               s->center[2] + off * s->side[2]);
}

static void query_center1(const void *obj, ccd_vec3_t *center)
{
    query_center_offset(obj, 1.0, center);
}

static void query_center2(const void *obj, ccd_vec3_t *center)
{
    query_center_offset(obj, -1.0, center);
}

/* Start GJK along the line of centres (the Minkowski difference's likely side). */
static void query_first_dir(const void *obj1, const void *obj2, ccd_vec3_t *dir)
{
    const query_obj *a = obj1;
    const query_obj *b = obj2;
    double d[3];
    for (int k = 0; k < 3; k++) {
        d[k] = b->local.center[k] - a->local.center[k];
    }
    if (dot3(d, d) == 0.0) {
        d[0] = 1.0;
    }
    ccdVec3Set(dir, d[0], d[1], d[2]);
}

static void query_setup(const sx_clearance_solid *a, const sx_clearance_solid *b, query_obj *oa,
                        query_obj *ob, ccd_t *ccd)
{
    oa->solid = a;
    ob->solid = b;
    oa->inflate = 0.0;
    ob->inflate = 0.0;
    for (int k = 0; k < 3; k++) {
        double o = 0.5 * (a->center[k] + b->center[k]); /* origin between the centres */
        oa->origin[k] = o;
        ob->origin[k] = o;
    }
    make_local(oa);
    make_local(ob);
    CCD_INIT(ccd);
    ccd->first_dir = query_first_dir;
    ccd->support1 = query_support;
    ccd->support2 = query_support;
    ccd->center1 = query_center1;
    ccd->center2 = query_center2;
    ccd->max_iterations = QUERY_MAX_ITERATIONS;
    ccd->epa_tolerance = QUERY_EPA_TOLERANCE;
    ccd->mpr_tolerance = QUERY_MPR_TOLERANCE;
}

/* The intersection predicate of every query: MPR. libccd's GJK boolean is not used
 * for distances: its touching test (ccdVec3PointTriDist2 < DBL_EPSILON, a squared
 * distance formed by cancellation of terms of the size of the solids) reports
 * contact up to sqrt(DBL_EPSILON) x size early, about 8e-9 m for these 0.5 m poles
 * (measured on rotated parallel capsules). MPR decides on a plane distance instead,
 * and with mpr_tolerance 1e-14 m its refinement stops only that close to the surface. */
static int predicate(query_obj *oa, query_obj *ob, const ccd_t *ccd)
{
    return ccdMPRIntersect(oa, ob, ccd) ? 1 : 0;
}

/* Ball margin of a solid: the part of it that can be eroded exactly. */
static double margin(const sx_clearance_solid *s)
{
    return s->shape == SX_CLEARANCE_CAPSULE ? s->radius : 0.0;
}

/* Intersection with a total inflation t shared between the solids: t >= 0 half each;
 * t < 0 erodes the margins in proportion (|t| <= margin(a) + margin(b)). */
static int intersect_inflated(query_obj *oa, query_obj *ob, const ccd_t *ccd, double t)
{
    if (t >= 0.0) {
        oa->inflate = 0.5 * t;
        ob->inflate = 0.5 * t;
    } else {
        double ma = margin(oa->solid);
        double mb = margin(ob->solid);
        double share = ma / (ma + mb);
        oa->inflate = t * share;
        ob->inflate = t - oa->inflate;
    }
    return predicate(oa, ob, ccd);
}

/* Lower bound on the signed distance from separating directions: along w,
 * sigma >= min_B x.w - max_A x.w (exact for any unit w). */
static double lower_bound_along(const sx_clearance_solid *a, const sx_clearance_solid *b,
                                const double w[3])
{
    double pa[3], pb[3];
    const double mw[3] = {-w[0], -w[1], -w[2]};
    sx_clearance_solid_support(a, 0.0, w, pa);
    sx_clearance_solid_support(b, 0.0, mw, pb);
    return dot3(pb, w) - dot3(pa, w);
}

static void normalize3(double v[3])
{
    double n = sqrt(dot3(v, v));
    if (n > 0.0) {
        v[0] /= n;
        v[1] /= n;
        v[2] /= n;
    }
}

/* Best of a few candidate separating directions: the line of centres, Z, the part of
 * the centre offset square to each solid's axis, and the common normal of the axes.
 * Exact for parallel poles and for a pin square to a pole. */
double sx_clearance_lower_bound(const sx_clearance_solid *a, const sx_clearance_solid *b)
{
    double d[3] = {b->center[0] - a->center[0], b->center[1] - a->center[1],
                   b->center[2] - a->center[2]};
    double cand[5][3];
    int n = 0;
    if (dot3(d, d) > 0.0) {
        memcpy(cand[n], d, sizeof cand[n]);
        normalize3(cand[n]);
        n++;
    }
    cand[n][0] = 0.0;
    cand[n][1] = 0.0;
    cand[n][2] = d[2] >= 0.0 ? 1.0 : -1.0;
    n++;
    /* axis normals: d minus its component along each axis */
    const sx_clearance_solid *s2[2] = {a, b};
    for (int i = 0; i < 2; i++) {
        double da = dot3(d, s2[i]->axis);
        double v[3] = {d[0] - da * s2[i]->axis[0], d[1] - da * s2[i]->axis[1],
                       d[2] - da * s2[i]->axis[2]};
        if (dot3(v, v) > 0.0) {
            normalize3(v);
            memcpy(cand[n], v, sizeof cand[n]);
            n++;
        }
    }
    /* common normal of the two axes, oriented from a to b */
    double cx[3] = {a->axis[1] * b->axis[2] - a->axis[2] * b->axis[1],
                    a->axis[2] * b->axis[0] - a->axis[0] * b->axis[2],
                    a->axis[0] * b->axis[1] - a->axis[1] * b->axis[0]};
    if (dot3(cx, cx) > 1e-24) {
        normalize3(cx);
        if (dot3(cx, d) < 0.0) {
            cx[0] = -cx[0];
            cx[1] = -cx[1];
            cx[2] = -cx[2];
        }
        memcpy(cand[n], cx, sizeof cand[n]);
        n++;
    }
    double best = -INFINITY;
    for (int i = 0; i < n; i++) {
        double lb = lower_bound_along(a, b, cand[i]);
        if (lb > best) {
            best = lb;
        }
    }
    return best;
}

/* sigma = inf { t : intersect(t) } on [lo, hi], where intersect(hi) holds and
 * intersect(lo) holds too unless lo_known says it was found false (or is certified).
 * The lower bound is often exact (parallel faces, a pin square to a pole): then two
 * libccd calls at bound -+ tol/2 settle it. Otherwise an upward search from the
 * highest known free t in steps growing 16-fold, then bisection to the tolerance.
 * *cores_overlap is set when intersect(lo) holds (no bracket on [lo, hi]). */
static sx_status solve(query_obj *oa, query_obj *ob, const ccd_t *ccd, double lo, int lo_known,
                       double bound, double hi, double *sigma, int *calls, int *cores_overlap)
{
    const double h = 0.5 * SX_CLEARANCE_DISTANCE_TOL;
    *cores_overlap = 0;
    if (bound - h > lo && bound + h < hi) {
        (*calls)++;
        if (intersect_inflated(oa, ob, ccd, bound + h)) {
            hi = bound + h;
            (*calls)++;
            if (!intersect_inflated(oa, ob, ccd, bound - h)) {
                *sigma = bound;
                return SX_OK;
            }
            /* libccd touches below the bound (MPR's rounding on sliver portals, ~1e-11 m):
             * step down from it, 4-fold, for a free t */
            hi = bound - h;
            double down = SX_CLEARANCE_DISTANCE_TOL;
            for (int k = 0; k < QUERY_MAX_GROWTH_STEPS; k++) {
                double t = bound - h - down;
                if (t <= lo) {
                    break;
                }
                (*calls)++;
                if (!intersect_inflated(oa, ob, ccd, t)) {
                    lo = t;
                    lo_known = 1;
                    break;
                }
                hi = t;
                down *= 4.0;
            }
        } else {
            lo = bound + h;
            lo_known = 1;
        }
    }
    if (!lo_known) {
        (*calls)++;
        if (intersect_inflated(oa, ob, ccd, lo)) {
            *cores_overlap = 1;
            return SX_OK;
        }
    }
    /* upward search for a short bracket */
    double step = QUERY_FIRST_STEP;
    for (int k = 0; k < QUERY_MAX_GROWTH_STEPS && hi - lo > step; k++) {
        double t = lo + step;
        (*calls)++;
        if (intersect_inflated(oa, ob, ccd, t)) {
            hi = t;
            break;
        }
        lo = t;
        step *= QUERY_GROWTH;
    }
    for (int k = 0; k < QUERY_MAX_BISECTIONS && hi - lo > SX_CLEARANCE_DISTANCE_TOL; k++) {
        double mid = 0.5 * (lo + hi);
        (*calls)++;
        if (intersect_inflated(oa, ob, ccd, mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    if (!(hi - lo <= SX_CLEARANCE_DISTANCE_TOL)) {
        return SX_ERR_NUMERIC;
    }
    *sigma = 0.5 * (lo + hi);
    return SX_OK;
}

int sx_clearance_intersect(const sx_clearance_solid *a, const sx_clearance_solid *b)
{
    query_obj oa, ob;
    ccd_t ccd;
    query_setup(a, b, &oa, &ob, &ccd);
    return predicate(&oa, &ob, &ccd);
}

/* Signed distance, with the intersection flag at t = 0 and the work count. */
static sx_status signed_distance(const sx_clearance_solid *a, const sx_clearance_solid *b,
                                 double lower, double *sigma, int *intersect, int *calls)
{
    query_obj oa, ob;
    ccd_t ccd;
    query_setup(a, b, &oa, &ob, &ccd);
    /* inflated by the distance of the centres, the solids certainly touch */
    double d[3] = {b->center[0] - a->center[0], b->center[1] - a->center[1],
                   b->center[2] - a->center[2]};
    const double hi_limit = sqrt(dot3(d, d)) + QUERY_FIRST_STEP;
    int cores_overlap = 0;
    if (lower > 0.0) {
        *intersect = 0; /* a separating plane: certified apart */
    } else {
        (*calls)++;
        *intersect = intersect_inflated(&oa, &ob, &ccd, 0.0);
    }
    if (!*intersect) {
        sx_status st = solve(&oa, &ob, &ccd, 0.0, 1, lower, hi_limit, sigma, calls, &cores_overlap);
        return st;
    }
    const double erode = margin(a) + margin(b);
    if (erode > 0.0) {
        /* eroded at most to shy of the cores (segments): MPR needs volume */
        sx_status st = solve(&oa, &ob, &ccd, -erode * (1.0 - QUERY_CORE_MARGIN), 0, lower, 0.0,
                             sigma, calls, &cores_overlap);
        if (st != SX_OK || !cores_overlap) {
            return st;
        }
    }
    /* the cores overlap: the depth is EPA's */
    oa.inflate = 0.0;
    ob.inflate = 0.0;
    ccd_real_t depth = 0.0;
    ccd_vec3_t dir, pos;
    (*calls)++;
    int rc = ccdGJKPenetration(&oa, &ob, &ccd, &depth, &dir, &pos);
    if (rc != 0) {
        return SX_ERR_NUMERIC;
    }
    *sigma = -(double)depth / QUERY_SCALE;
    return SX_OK;
}

/* Squared distance of the segments p1 + s d1 and p2 + t d2, s, t in [0, 1] (closest
 * points by clamped parameters: Ericson, Real-Time Collision Detection, 5.1.9). */
static double segment_distance2(const double p1[3], const double d1[3], const double p2[3],
                                const double d2[3])
{
    const double r[3] = {p1[0] - p2[0], p1[1] - p2[1], p1[2] - p2[2]};
    const double a = dot3(d1, d1), e = dot3(d2, d2), f = dot3(d2, r);
    double s = 0.0, t = 0.0;
    if (a > 0.0 && e > 0.0) {
        const double b = dot3(d1, d2), c = dot3(d1, r), denom = a * e - b * b;
        s = denom > 0.0 ? fmin(fmax((b * f - c * e) / denom, 0.0), 1.0) : 0.0;
        t = (b * s + f) / e;
        if (t < 0.0) {
            t = 0.0;
            s = fmin(fmax(-c / a, 0.0), 1.0);
        } else if (t > 1.0) {
            t = 1.0;
            s = fmin(fmax((b - c) / a, 0.0), 1.0);
        }
    } else if (e > 0.0) {
        t = fmin(fmax(f / e, 0.0), 1.0);
    } else if (a > 0.0) {
        s = fmin(fmax(-dot3(d1, r) / a, 0.0), 1.0);
    }
    double g[3];
    for (int k = 0; k < 3; k++) {
        g[k] = r[k] + s * d1[k] - t * d2[k];
    }
    return dot3(g, g);
}

/* Two capsules whose cores (segments) do not meet: the signed distance is the cores'
 * distance less both radii, in closed form (to rounding, not to the bisection's
 * 1e-12 m). 0 when the cores meet (the depth then needs EPA). */
static int capsule_distance(const sx_clearance_solid *a, const sx_clearance_solid *b,
                            double *distance)
{
    if (a->shape != SX_CLEARANCE_CAPSULE || b->shape != SX_CLEARANCE_CAPSULE) {
        return 0;
    }
    double pa[3], da[3], pb[3], db[3];
    for (int k = 0; k < 3; k++) {
        pa[k] = a->center[k] - a->half_length * a->axis[k];
        da[k] = 2.0 * a->half_length * a->axis[k];
        pb[k] = b->center[k] - b->half_length * b->axis[k];
        db[k] = 2.0 * b->half_length * b->axis[k];
    }
    const double core = sqrt(segment_distance2(pa, da, pb, db));
    if (!(core > 0.0)) {
        return 0;
    }
    *distance = core - a->radius - b->radius;
    return 1;
}

sx_status sx_clearance_distance_bounded(const sx_clearance_solid *a, const sx_clearance_solid *b,
                                        double lower, double *distance, int *intersect,
                                        int *calls)
{
    if (capsule_distance(a, b, distance)) { /* the sweep's pole pairs: no libccd call */
        *intersect = *distance <= 0.0;
        return SX_OK;
    }
    return signed_distance(a, b, lower, distance, intersect, calls);
}

sx_status sx_clearance_distance(const sx_clearance_solid *a, const sx_clearance_solid *b,
                                double *distance)
{
    int intersect = 0, calls = 0;
    return signed_distance(a, b, sx_clearance_lower_bound(a, b), distance, &intersect, &calls);
}

sx_status sx_clearance_query(const sx_clearance_solid *a, const sx_clearance_solid *b,
                             sx_clearance_contact *out)
{
    memset(out, 0, sizeof *out);
    int calls = 0;
    sx_status st = signed_distance(a, b, sx_clearance_lower_bound(a, b), &out->distance,
                                   &out->intersect, &calls);
    out->bisections = calls;
    if (st != SX_OK) {
        return st;
    }
    if (!out->intersect) {
        return SX_OK;
    }
    out->depth = out->distance < 0.0 ? -out->distance : 0.0;
    query_obj oa, ob;
    ccd_t ccd;
    query_setup(a, b, &oa, &ob, &ccd);
    ccd_real_t depth = 0.0;
    ccd_vec3_t dir, pos;
    out->bisections++;
    if (ccdGJKPenetration(&oa, &ob, &ccd, &depth, &dir, &pos) != 0) {
        return SX_OK; /* touching to within libccd's EPA: no direction */
    }
    double v[3], pw[3];
    dir_from_ccd(&dir, v);
    normalize3(v);
    dir_from_ccd(&pos, pw);
    for (int k = 0; k < 3; k++) {
        out->direction[k] = v[k];
        out->position[k] = pw[k] / QUERY_SCALE + oa.origin[k];
    }
    return SX_OK;
}

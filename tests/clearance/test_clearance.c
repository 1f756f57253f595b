/* test_clearance.c -- the clearance module against closed forms.
 *
 * 1. Pair distances of capsules (parallel, end to end, crossing, skew), cylinders
 *    (offset, coaxial, rim to rim), boxes and pin-pole pairs against their closed
 *    forms, in several rigid frames, both argument orders.
 * 2. Penetration: capsule depths exact (eroded cores), cylinder depth and direction (EPA).
 * 3. The paper case: same-layer neighbour clearance (l/2) sin(theta) - 2r, top/bottom
 *    hinge pin gap l sin(theta/2) - 2 r_pin, pin row gap l cos(theta/2) - 2 r_pin; the
 *    usable range against theta = asin(4r/l) and pi - asin(4r/l); a pin-limited variant
 *    against 2 asin(2 r_pin/l) and 2 acos(2 r_pin/l).
 * 4. Mirror symmetry y -> h - y, z -> -z (a_t <-> b_t, pin_i <-> pin_j); no pair of a
 *    solid with itself or with a jointed neighbour.
 * 5. Trajectory minimum and the theta0 / theta_stop warning; [geometry] case keys.
 */
#include "clearance.h"
#include "clearance_internal.h" /* the sweep's capsule closed form */
#include "sx_test.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Clearance against closed forms. The bisection runs to 1e-12 m; MPR's portal planes
 * through sliver triangles on long capsules add up to a few 1e-12 m (largest measured
 * 4.9e-12 m, printed at the end): 10x that. */
#define CLOSED_FORM_TOL 5e-11
/* Capsule penetration depths come from the same bisection on eroded cores. */
#define CAPSULE_DEPTH_TOL 1e-9
/* Depths of flat-sided solids come from libccd's EPA, stopped at 1e-10 m of progress
 * per step on a curved (cylinder) surface; its facets leave 2.35e-9 m (measured, the
 * worst case here): 10x that. */
#define EPA_DEPTH_TOL 2.5e-8
/* EPA's contact normal on a curved surface: facet angle, about sqrt(1e-6 m / 2 mm). */
#define EPA_DIRECTION_TOL 3e-2
/* Ends of the usable range: bisection to 1e-12 rad plus the 1e-12 m distance
 * tolerance divided by d(clearance)/d(theta) ~ 0.25 m/rad; measured 6.6e-13 rad at
 * most: 10x that. */
#define RANGE_TOL 7e-12
/* Mirror images: two independent bisections (1e-12 m each) and rounding. */
#define SYMMETRY_TOL 1e-11

static const double PI = 3.14159265358979323846;

/* Largest error against a closed-form distance, reported at the end. */
static double largest_error = 0.0;

static void note_error(double observed, double expected)
{
    double e = fabs(observed - expected);
    if (e > largest_error) {
        largest_error = e;
    }
}

/* ---------------------------------------------------------------- shapes */

static sx_clearance_solid capsule(double cx, double cy, double cz, double ax, double ay,
                                  double az, double half_length, double radius)
{
    sx_clearance_solid s;
    memset(&s, 0, sizeof s);
    s.shape = SX_CLEARANCE_CAPSULE;
    double n = sqrt(ax * ax + ay * ay + az * az);
    s.center[0] = cx;
    s.center[1] = cy;
    s.center[2] = cz;
    s.axis[0] = ax / n;
    s.axis[1] = ay / n;
    s.axis[2] = az / n;
    /* side: any unit vector square to the axis */
    double t[3] = {fabs(s.axis[0]) < 0.9 ? 1.0 : 0.0, fabs(s.axis[0]) < 0.9 ? 0.0 : 1.0, 0.0};
    double ta = t[0] * s.axis[0] + t[1] * s.axis[1];
    for (int i = 0; i < 3; i++) {
        s.side[i] = t[i] - ta * s.axis[i];
    }
    double sn = sqrt(s.side[0] * s.side[0] + s.side[1] * s.side[1] + s.side[2] * s.side[2]);
    for (int i = 0; i < 3; i++) {
        s.side[i] /= sn;
    }
    s.half_length = half_length;
    s.radius = radius;
    return s;
}

static sx_clearance_solid cylinder(double cx, double cy, double cz, double ax, double ay,
                                   double az, double half_length, double radius)
{
    sx_clearance_solid s = capsule(cx, cy, cz, ax, ay, az, half_length, radius);
    s.shape = SX_CLEARANCE_CYLINDER;
    return s;
}

/* Axis-aligned box: axis X, side Y, depth Z. */
static sx_clearance_solid box(double cx, double cy, double cz, double hx, double hy, double hz)
{
    sx_clearance_solid s;
    memset(&s, 0, sizeof s);
    s.shape = SX_CLEARANCE_BOX;
    s.center[0] = cx;
    s.center[1] = cy;
    s.center[2] = cz;
    s.axis[0] = 1.0;
    s.side[1] = 1.0;
    s.half_length = hx;
    s.half_width = hy;
    s.half_depth = hz;
    return s;
}

/* Rodrigues rotation matrix about a unit axis. */
static void rotation(const double axis[3], double angle, double R[3][3])
{
    double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    double k[3] = {axis[0] / n, axis[1] / n, axis[2] / n};
    double c = cos(angle), s = sin(angle), v = 1.0 - c;
    R[0][0] = c + k[0] * k[0] * v;
    R[0][1] = k[0] * k[1] * v - k[2] * s;
    R[0][2] = k[0] * k[2] * v + k[1] * s;
    R[1][0] = k[1] * k[0] * v + k[2] * s;
    R[1][1] = c + k[1] * k[1] * v;
    R[1][2] = k[1] * k[2] * v - k[0] * s;
    R[2][0] = k[2] * k[0] * v - k[1] * s;
    R[2][1] = k[2] * k[1] * v + k[0] * s;
    R[2][2] = c + k[2] * k[2] * v;
}

static void apply(double R[3][3], const double t[3], const double in[3], double out[3],
                  int translate)
{
    for (int i = 0; i < 3; i++) {
        out[i] = R[i][0] * in[0] + R[i][1] * in[1] + R[i][2] * in[2] + (translate ? t[i] : 0.0);
    }
}

static sx_clearance_solid moved(const sx_clearance_solid *s, double R[3][3], const double t[3])
{
    sx_clearance_solid o = *s;
    apply(R, t, s->center, o.center, 1);
    apply(R, t, s->axis, o.axis, 0);
    apply(R, t, s->side, o.side, 0);
    return o;
}

/* A few rigid frames: identity, two rotations, translations up to a few metres. */
enum { FRAME_COUNT = 4 };
static void frame(int k, double R[3][3], double t[3])
{
    static const double axes[FRAME_COUNT][3] = {{0, 0, 1}, {1, 1, 1}, {0.3, -0.5, 0.8}, {-2, 1, 0.1}};
    static const double angles[FRAME_COUNT] = {0.0, 0.7, 2.1, -1.3};
    static const double shifts[FRAME_COUNT][3] = {{0, 0, 0}, {0.4, -0.2, 0.1}, {2.0, 1.5, -0.3}, {-1.0, 0.25, 3.0}};
    rotation(axes[k], angles[k], R);
    for (int i = 0; i < 3; i++) {
        t[i] = shifts[k][i];
    }
}

/* Distance in every frame and both orders against the closed form. */
static void check_distance(const char *what, const sx_clearance_solid *a, const sx_clearance_solid *b,
                           double expected, double tol)
{
    for (int k = 0; k < FRAME_COUNT; k++) {
        double R[3][3], t[3];
        frame(k, R, t);
        sx_clearance_solid ma = moved(a, R, t), mb = moved(b, R, t);
        double d = NAN;
        sx_status st = sx_clearance_distance(&ma, &mb, &d);
        sx_test_true(st == SX_OK, "%s frame %d: distance status %d", what, k, (int)st);
        sx_test_abs(d, expected, tol, "%s frame %d", what, k);
        note_error(d, expected);
        st = sx_clearance_distance(&mb, &ma, &d);
        sx_test_true(st == SX_OK, "%s frame %d swapped: status %d", what, k, (int)st);
        sx_test_abs(d, expected, tol, "%s frame %d swapped", what, k);
        note_error(d, expected);
        sx_test_true(sx_clearance_intersect(&ma, &mb) == (expected <= 0.0),
                     "%s frame %d: intersect flag", what, k);
    }
}

static void test_capsules(void)
{
    const double r1 = 0.002, r2 = 0.003, hl = 0.25;
    /* parallel, side by side, overlapping along the axis: d - r1 - r2 */
    const double offsets[] = {0.0051, 0.006, 0.01, 0.1, 0.4};
    for (size_t i = 0; i < sizeof offsets / sizeof offsets[0]; i++) {
        double d = offsets[i];
        sx_clearance_solid a = capsule(0, 0, 0, 1, 0, 0, hl, r1);
        sx_clearance_solid b = capsule(0.1, d, 0, 1, 0, 0, hl, r2);
        char what[64];
        snprintf(what, sizeof what, "parallel capsules d=%g", d);
        check_distance(what, &a, &b, d - r1 - r2, CLOSED_FORM_TOL);
        /* the same parallel pair as the chain has it: axis at theta/2 in the plane */
        double th = 0.3;
        sx_clearance_solid c = capsule(0, 0, 0, cos(th), sin(th), 0, hl, r1);
        sx_clearance_solid e = capsule(0.05 * cos(th) - d * sin(th), 0.05 * sin(th) + d * cos(th), 0,
                                       cos(th), sin(th), 0, hl, r2);
        snprintf(what, sizeof what, "tilted parallel capsules d=%g", d);
        check_distance(what, &c, &e, d - r1 - r2, CLOSED_FORM_TOL);
    }
    /* parallel, end to end with a lateral offset: sqrt(gap^2 + d^2) - r1 - r2 */
    {
        const double gap = 0.01, d = 0.004;
        sx_clearance_solid a = capsule(0, 0, 0, 1, 0, 0, hl, r1);
        sx_clearance_solid b = capsule(2 * hl + gap, d, 0, 1, 0, 0, hl, r2);
        check_distance("capsules end to end", &a, &b, sqrt(gap * gap + d * d) - r1 - r2,
                       CLOSED_FORM_TOL);
        sx_clearance_solid c = capsule(2 * hl + 0.002, 0, 0, 1, 0, 0, hl, r2);
        check_distance("coaxial capsules", &a, &c, 0.002 - r1 - r2, CLOSED_FORM_TOL);
    }
    /* crossing in parallel planes z = 0 and z = h: h - r1 - r2 */
    {
        const double h = 0.0071;
        sx_clearance_solid a = capsule(0, 0, 0, 1, 0, 0, hl, r1);
        sx_clearance_solid b = capsule(0.03, -0.02, h, cos(1.1), sin(1.1), 0, hl, r2);
        check_distance("crossing capsules", &a, &b, h - r1 - r2, CLOSED_FORM_TOL);
    }
    /* general skew: |w . (u1 x u2)| / |u1 x u2| - r1 - r2, closest points interior */
    {
        double u1[3] = {1, 0.2, -0.1}, u2[3] = {0.3, 1, 0.6};
        double n1 = sqrt(u1[0] * u1[0] + u1[1] * u1[1] + u1[2] * u1[2]);
        double n2 = sqrt(u2[0] * u2[0] + u2[1] * u2[1] + u2[2] * u2[2]);
        for (int i = 0; i < 3; i++) {
            u1[i] /= n1;
            u2[i] /= n2;
        }
        const double c1[3] = {0.0, 0.0, 0.0}, c2[3] = {0.02, -0.01, 0.013};
        double n[3] = {u1[1] * u2[2] - u1[2] * u2[1], u1[2] * u2[0] - u1[0] * u2[2],
                       u1[0] * u2[1] - u1[1] * u2[0]};
        double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        double w[3] = {c2[0] - c1[0], c2[1] - c1[1], c2[2] - c1[2]};
        double line = fabs(w[0] * n[0] + w[1] * n[1] + w[2] * n[2]) / nn;
        /* closest-point parameters of the two lines, must lie inside both segments */
        double b = u1[0] * u2[0] + u1[1] * u2[1] + u1[2] * u2[2];
        double dd = u1[0] * w[0] + u1[1] * w[1] + u1[2] * w[2];
        double ee = u2[0] * w[0] + u2[1] * w[1] + u2[2] * w[2];
        double s1 = (dd - b * ee) / (1 - b * b), s2 = (b * dd - ee) / (1 - b * b);
        sx_test_true(fabs(s1) < hl && fabs(s2) < hl, "skew capsules: closest points interior");
        sx_clearance_solid a = capsule(c1[0], c1[1], c1[2], u1[0], u1[1], u1[2], hl, r1);
        sx_clearance_solid e = capsule(c2[0], c2[1], c2[2], u2[0], u2[1], u2[2], hl, r2);
        check_distance("skew capsules", &a, &e, line - r1 - r2, CLOSED_FORM_TOL);
    }
}

/* Closest distance of segments p1 + s d1, p2 + t d2 (s, t in [0, 1]): the clamped
 * closed form (Ericson, Real-Time Collision Detection, 5.1.9). */
static double segment_distance(const double p1[3], const double d1[3], const double p2[3],
                               const double d2[3])
{
    double r[3] = {p1[0] - p2[0], p1[1] - p2[1], p1[2] - p2[2]};
    double a = d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2];
    double e = d2[0] * d2[0] + d2[1] * d2[1] + d2[2] * d2[2];
    double f = d2[0] * r[0] + d2[1] * r[1] + d2[2] * r[2];
    double c = d1[0] * r[0] + d1[1] * r[1] + d1[2] * r[2];
    double b = d1[0] * d2[0] + d1[1] * d2[1] + d1[2] * d2[2];
    double denom = a * e - b * b;
    double sp = denom > 0.0 ? (b * f - c * e) / denom : 0.0;
    sp = sp < 0.0 ? 0.0 : (sp > 1.0 ? 1.0 : sp);
    double tp = (b * sp + f) / e;
    if (tp < 0.0) {
        tp = 0.0;
        sp = -c / a;
    } else if (tp > 1.0) {
        tp = 1.0;
        sp = (b - c) / a;
    }
    sp = sp < 0.0 ? 0.0 : (sp > 1.0 ? 1.0 : sp);
    double q[3];
    for (int i = 0; i < 3; i++) {
        q[i] = p1[i] + sp * d1[i] - p2[i] - tp * d2[i];
    }
    return sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
}

/* Deterministic uniform numbers in [0, 1) (64-bit LCG, Knuth's MMIX constants). */
static double uniform(unsigned long long *state)
{
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*state >> 11) / 9007199254740992.0;
}

/* Random capsule pairs of the chain's sizes, apart and overlapping (cores apart):
 * near-parallel, crossing, end cap to side, end to end. */
static void test_random_capsules(void)
{
    enum { PAIRS = 400 };
    unsigned long long state = 20261212ULL;
    for (int k = 0; k < PAIRS; k++) {
        double c1[3], c2[3], u1[3], u2[3];
        for (int i = 0; i < 3; i++) {
            c1[i] = 0.05 * (uniform(&state) - 0.5);
            c2[i] = c1[i] + 0.04 * (uniform(&state) - 0.5);
            u1[i] = uniform(&state) - 0.5;
            u2[i] = uniform(&state) - 0.5;
        }
        if (k % 4 == 0) { /* near-parallel: the chain's same-layer neighbours */
            for (int i = 0; i < 3; i++) {
                u2[i] = u1[i] + 1e-4 * (uniform(&state) - 0.5);
            }
        }
        double n1 = sqrt(u1[0] * u1[0] + u1[1] * u1[1] + u1[2] * u1[2]);
        double n2 = sqrt(u2[0] * u2[0] + u2[1] * u2[1] + u2[2] * u2[2]);
        const double h1 = 0.005 + 0.25 * uniform(&state), h2 = 0.005 + 0.25 * uniform(&state);
        const double r1 = 0.001 + 0.004 * uniform(&state), r2 = 0.001 + 0.004 * uniform(&state);
        double p1[3], d1[3], p2[3], d2[3];
        for (int i = 0; i < 3; i++) {
            u1[i] /= n1;
            u2[i] /= n2;
            p1[i] = c1[i] - h1 * u1[i];
            d1[i] = 2.0 * h1 * u1[i];
            p2[i] = c2[i] - h2 * u2[i];
            d2[i] = 2.0 * h2 * u2[i];
        }
        double core = segment_distance(p1, d1, p2, d2);
        if (core < 1e-6) {
            continue; /* cores (nearly) crossing: the depth is EPA's, no closed form */
        }
        sx_clearance_solid a = capsule(c1[0], c1[1], c1[2], u1[0], u1[1], u1[2], h1, r1);
        sx_clearance_solid b = capsule(c2[0], c2[1], c2[2], u2[0], u2[1], u2[2], h2, r2);
        double d = NAN;
        sx_status st = sx_clearance_distance(&a, &b, &d);
        sx_test_true(st == SX_OK, "random capsules %d: status", k);
        sx_test_abs(d, core - r1 - r2, CLOSED_FORM_TOL, "random capsules %d", k);
        note_error(d, core - r1 - r2);
        /* the sweep's path (sx_clearance_distance_bounded): the closed form, against
         * libccd's bisection (1e-12 m each, 1e-11 m) and the segment distance here */
        double fast = NAN;
        int hit = -1, calls = 0;
        st = sx_clearance_distance_bounded(&a, &b, sx_clearance_lower_bound(&a, &b), &fast, &hit,
                                           &calls);
        sx_test_true(st == SX_OK && calls == 0 && hit == (fast <= 0.0),
                     "random capsules %d: closed-form path", k);
        sx_test_abs(fast, d, SYMMETRY_TOL, "random capsules %d: closed form vs libccd", k);
        sx_test_abs(fast, core - r1 - r2, 1e-15, "random capsules %d: closed form", k);
    }
}

static void test_cylinders_boxes(void)
{
    const double r1 = 0.001, r2 = 0.0015, hl = 0.005;
    /* parallel axes, overlapping along them: radial distance - r1 - r2 */
    {
        sx_clearance_solid a = cylinder(0, 0, 0, 0, 0, 1, hl, r1);
        sx_clearance_solid b = cylinder(0.004, 0.003, 0.002, 0, 0, 1, hl, r2);
        check_distance("offset cylinders", &a, &b, 0.005 - r1 - r2, CLOSED_FORM_TOL);
    }
    /* parallel axes, axial gap, radially apart: rim to rim */
    {
        const double gz = 0.0007, dr = 0.004;
        sx_clearance_solid a = cylinder(0, 0, 0, 0, 0, 1, hl, r1);
        sx_clearance_solid b = cylinder(dr, 0, 2 * hl + gz, 0, 0, 1, hl, r2);
        double radial = dr - r1 - r2;
        check_distance("cylinders rim to rim", &a, &b, sqrt(radial * radial + gz * gz),
                       CLOSED_FORM_TOL);
        /* radially overlapping, axial gap: face to face */
        sx_clearance_solid c = cylinder(0.001, 0, 2 * hl + gz, 0, 0, 1, hl, r2);
        check_distance("cylinders face to face", &a, &c, gz, CLOSED_FORM_TOL);
    }
    /* pin (cylinder along Z) and pole capsule along X at lateral distance d */
    {
        const double d = 0.0042, rp = 0.002;
        sx_clearance_solid pin = cylinder(0, 0, 0, 0, 0, 1, hl, r1);
        sx_clearance_solid pole = capsule(0.1, d, 0.003, 1, 0, 0, 0.25, rp);
        check_distance("pin and capsule", &pin, &pole, d - r1 - rp, CLOSED_FORM_TOL);
        sx_clearance_solid cyl = cylinder(0.1, d, 0.003, 1, 0, 0, 0.25, rp);
        check_distance("pin and cylinder pole", &pin, &cyl, d - r1 - rp, CLOSED_FORM_TOL);
    }
    /* boxes: face gap and edge to edge */
    {
        sx_clearance_solid a = box(0, 0, 0, 0.25, 0.002, 0.002);
        sx_clearance_solid b = box(0.1, 0.0071, 0, 0.25, 0.002, 0.002);
        check_distance("boxes face to face", &a, &b, 0.0071 - 0.004, CLOSED_FORM_TOL);
        sx_clearance_solid c = box(0.503, 0.0061, 0.0, 0.25, 0.002, 0.002);
        check_distance("boxes edge to edge", &a, &c, sqrt(0.003 * 0.003 + 0.0021 * 0.0021),
                       CLOSED_FORM_TOL);
    }
}

static void test_penetration(void)
{
    /* overlapping parallel capsules: depth r1 + r2 - d, normal along the offset */
    const double r1 = 0.002, r2 = 0.003, d = 0.0032;
    sx_clearance_solid a = capsule(0, 0, 0, 1, 0, 0, 0.25, r1);
    sx_clearance_solid b = capsule(0.1, d, 0, 1, 0, 0, 0.25, r2);
    sx_clearance_contact ct;
    sx_status st = sx_clearance_query(&a, &b, &ct);
    sx_test_true(st == SX_OK && ct.intersect, "capsule overlap: intersect");
    sx_test_abs(ct.depth, r1 + r2 - d, CAPSULE_DEPTH_TOL, "capsule overlap: depth");
    sx_test_abs(ct.distance, d - r1 - r2, CAPSULE_DEPTH_TOL, "capsule overlap: signed distance");
    sx_test_abs(fabs(ct.direction[1]), 1.0, EPA_DIRECTION_TOL, "capsule overlap: direction");
    /* overlapping cylinders with parallel axes: EPA depth */
    sx_clearance_solid c = cylinder(0, 0, 0, 0, 0, 1, 0.005, 0.001);
    sx_clearance_solid e = cylinder(0.0015, 0, 0.001, 0, 0, 1, 0.005, 0.001);
    st = sx_clearance_query(&c, &e, &ct);
    sx_test_true(st == SX_OK && ct.intersect, "cylinder overlap: intersect");
    sx_test_abs(ct.depth, 0.002 - 0.0015, EPA_DEPTH_TOL, "cylinder overlap: depth");
    sx_test_abs(fabs(ct.direction[0]), 1.0, EPA_DIRECTION_TOL, "cylinder overlap: direction");
    /* apart: no depth, no direction */
    sx_clearance_solid f = capsule(0.1, 0.01, 0, 1, 0, 0, 0.25, r2);
    st = sx_clearance_query(&a, &f, &ct);
    sx_test_true(st == SX_OK && !ct.intersect && ct.depth == 0.0, "apart: no depth");
}

/* ---------------------------------------------------------------- the chain */

static int solid_index(const sx_clearance_model *m, const char *name)
{
    for (int i = 0; i < sx_clearance_solid_count(m); i++) {
        if (strcmp(sx_clearance_solid_name(m, i), name) == 0) {
            return i;
        }
    }
    return -1;
}

static double pair_distance(sx_clearance_model *m, const char *na, const char *nb)
{
    sx_clearance_contact ct;
    int a = solid_index(m, na), b = solid_index(m, nb);
    if (sx_clearance_pair_query(m, a, b, &ct) != SX_OK) {
        return NAN;
    }
    return ct.distance;
}

static sx_clearance_model *paper_model(sx_case *c)
{
    char err[SX_ERRLEN];
    if (sx_case_read(SX_DATA_DIR "/cases/paper.ini", c, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return NULL;
    }
    sx_clearance_model *m = NULL;
    if (sx_clearance_create(c, &m, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return NULL;
    }
    return m;
}

static void test_chain_closed_forms(void)
{
    sx_case c;
    sx_clearance_model *m = paper_model(&c);
    sx_test_true(m != NULL, "paper case model");
    if (m == NULL) {
        return;
    }
    const double l = c.pole_length, r = c.pole_radius, rp = c.pin_radius;
    const double thetas[] = {0.02, 0.1, 0.7, PI / 2, 2.5, 3.1};
    for (size_t i = 0; i < sizeof thetas / sizeof thetas[0]; i++) {
        const double th = thetas[i];
        sx_test_true(sx_clearance_place(m, th) == SX_OK, "place %g", th);
        /* same-layer neighbours: parallel axes (l/2) sin(theta) apart */
        const double same_layer = 0.5 * l * sin(th) - 2.0 * r;
        static const char *const neighbours[][2] = {{"a_1", "a_2"}, {"a_2", "a_3"}, {"a_3", "a_4"},
                                                    {"b_1", "b_2"}, {"b_2", "b_3"}, {"b_3", "b_4"}};
        for (size_t k = 0; k < 6; k++) {
            double d = pair_distance(m, neighbours[k][0], neighbours[k][1]);
            sx_test_abs(d, same_layer, CLOSED_FORM_TOL, "theta %g: %s/%s", th, neighbours[k][0],
                        neighbours[k][1]);
            note_error(d, same_layer);
        }
        /* top and bottom hinge pins of a column: l sin(theta/2) apart */
        sx_test_abs(pair_distance(m, "pin_i_11", "pin_j_11"), l * sin(0.5 * th) - 2.0 * rp,
                    CLOSED_FORM_TOL, "theta %g: pin_i_11/pin_j_11", th);
        sx_test_abs(pair_distance(m, "pin_i_22", "pin_j_22"), l * sin(0.5 * th) - 2.0 * rp,
                    CLOSED_FORM_TOL, "theta %g: pin_i_22/pin_j_22", th);
        /* neighbouring pins of a row: the pitch l cos(theta/2) apart */
        sx_test_abs(pair_distance(m, "pin_i_11", "pin_i_12"), l * cos(0.5 * th) - 2.0 * rp,
                    CLOSED_FORM_TOL, "theta %g: pin_i_11/pin_i_12", th);
        sx_test_abs(pair_distance(m, "pin_k_2", "pin_k_3"), l * cos(0.5 * th) - 2.0 * rp,
                    CLOSED_FORM_TOL, "theta %g: pin_k_2/pin_k_3", th);
        /* a pin and the next same-layer pole: (l/2) sin(theta) - r - r_pin */
        sx_test_abs(pair_distance(m, "pin_i_12", "a_2"), 0.5 * l * sin(th) - r - rp,
                    CLOSED_FORM_TOL, "theta %g: pin_i_12/a_2", th);
        /* poles of different layers without a joint: at least the free layer gap */
        sx_test_true(pair_distance(m, "a_1", "b_3") >= c.layer_gap - 2.0 * r - CLOSED_FORM_TOL,
                     "theta %g: a_1/b_3 at least the layer gap", th);
    }
    sx_clearance_destroy(m);
}

static void test_paper_range(void)
{
    sx_case c;
    sx_clearance_model *m = paper_model(&c);
    if (m == NULL) {
        sx_test_true(0, "paper case model");
        return;
    }
    const double l = c.pole_length, r = c.pole_radius;
    /* default pins (r/2) are thinner than the poles, so the poles limit both ends:
     * (l/2) sin(theta) = 2r */
    sx_test_true(c.pin_radius < r, "default pins thinner than poles");
    const double lim = asin(4.0 * r / l);
    sx_clearance_range range;
    sx_status st = sx_clearance_sweep(m, SX_CLEARANCE_DEFAULT_SAMPLES, NULL, &range);
    sx_test_true(st == SX_OK && range.found, "paper sweep");
    sx_test_abs(range.theta_min, lim, RANGE_TOL, "paper theta_min = asin(4r/l)");
    sx_test_abs(range.theta_max, PI - lim, RANGE_TOL, "paper theta_max = pi - asin(4r/l)");
    sx_test_true(strcmp(sx_clearance_pair_name(m, range.pair_min), "a_1/a_2") == 0,
                 "paper theta_min limited by a_1/a_2, got %s",
                 sx_clearance_pair_name(m, range.pair_min));
    sx_test_true(strcmp(sx_clearance_pair_name(m, range.pair_max), "a_1/a_2") == 0,
                 "paper theta_max limited by a_1/a_2, got %s",
                 sx_clearance_pair_name(m, range.pair_max));
    /* all six same-layer neighbour pairs together, nothing else */
    sx_test_true(range.ties_min == 6, "6 pairs at theta_min, got %d", range.ties_min);
    sx_test_true(range.ties_max == 6, "6 pairs at theta_max, got %d", range.ties_max);
    char msg[512];
    sx_test_true(sx_clearance_check_case(m, &range, &c, msg, sizeof msg) == 0 && msg[0] == '\0',
                 "paper theta0 and theta_stop inside the usable range");
    /* outside: warnings naming the limiting pair */
    sx_case bad = c;
    bad.theta_stop = 0.5 * lim;
    bad.theta0 = PI - 0.5 * lim;
    int w = sx_clearance_check_case(m, &range, &bad, msg, sizeof msg);
    sx_test_true(w == 2, "two warnings, got %d", w);
    sx_test_true(strstr(msg, "theta_stop") != NULL && strstr(msg, "theta0") != NULL &&
                     strstr(msg, "a_1/a_2") != NULL,
                 "warning names the angle and the pair: %s", msg);
    sx_clearance_destroy(m);

    /* pins thicker than the poles (r_pin = 1.5 r) limit both ends instead:
     * l sin(theta/2) = 2 r_pin (top/bottom pins of a column) and
     * l cos(theta/2) = 2 r_pin (neighbouring pins of a row) */
    sx_case thick = c;
    thick.pin_radius = 1.5 * r;
    thick.pin_length = NAN;
    char err[SX_ERRLEN];
    st = sx_clearance_create(&thick, &m, err, sizeof err);
    sx_test_true(st == SX_OK, "thick-pin model: %s", st == SX_OK ? "" : err);
    if (st != SX_OK) {
        return;
    }
    const double rp = thick.pin_radius;
    st = sx_clearance_sweep(m, SX_CLEARANCE_DEFAULT_SAMPLES, NULL, &range);
    sx_test_true(st == SX_OK && range.found, "thick-pin sweep");
    sx_test_abs(range.theta_min, 2.0 * asin(2.0 * rp / l), RANGE_TOL,
                "thick pins: theta_min = 2 asin(2 r_pin/l)");
    sx_test_abs(range.theta_max, 2.0 * acos(2.0 * rp / l), RANGE_TOL,
                "thick pins: theta_max = 2 acos(2 r_pin/l)");
    sx_test_true(strcmp(sx_clearance_pair_name(m, range.pair_min), "pin_i_12/pin_j_12") == 0,
                 "thick pins: theta_min by pin_i_12/pin_j_12, got %s",
                 sx_clearance_pair_name(m, range.pair_min));
    sx_test_true(strcmp(sx_clearance_pair_name(m, range.pair_max), "pin_k_1/pin_k_2") == 0,
                 "thick pins: theta_max by pin_k_1/pin_k_2, got %s",
                 sx_clearance_pair_name(m, range.pair_max));
    /* N columns with a top and a bottom pin; three rows of N pins, N-1 gaps each */
    sx_test_true(range.ties_min == c.units, "thick pins: %d column pairs, got %d", c.units,
                 range.ties_min);
    sx_test_true(range.ties_max == 3 * (c.units - 1), "thick pins: %d row pairs, got %d",
                 3 * (c.units - 1), range.ties_max);
    sx_clearance_destroy(m);

    /* flat-ended sections: cylinders of radius r give the same limits; boxes of
     * in-plane width w meet at (l/2) sin(theta) = w */
    const sx_pole_section sections[2] = {SX_SECTION_CYLINDER, SX_SECTION_BOX};
    const double expected_min[2] = {lim, asin(2.0 * 0.006 / l)};
    for (int k = 0; k < 2; k++) {
        sx_case flat = c;
        flat.pole_section = sections[k];
        flat.pole_width = 0.006;
        st = sx_clearance_create(&flat, &m, err, sizeof err);
        sx_test_true(st == SX_OK, "section %d model", k);
        if (st != SX_OK) {
            continue;
        }
        st = sx_clearance_sweep(m, SX_CLEARANCE_DEFAULT_SAMPLES, NULL, &range);
        sx_test_true(st == SX_OK && range.found, "section %d sweep", k);
        sx_test_abs(range.theta_min, expected_min[k], RANGE_TOL, "section %d theta_min", k);
        sx_test_abs(range.theta_max, PI - expected_min[k], RANGE_TOL, "section %d theta_max", k);
        sx_test_true(strcmp(sx_clearance_pair_name(m, range.pair_min), "a_1/a_2") == 0,
                     "section %d limited by a_1/a_2, got %s", k,
                     sx_clearance_pair_name(m, range.pair_min));
        sx_clearance_destroy(m);
    }
}

/* Mirror y -> h - y, z -> -z: a_t <-> b_t, pin_i_* <-> pin_j_*, pin_k_* fixed. */
static int mirror_solid(const sx_clearance_model *m, int s)
{
    char name[64];
    snprintf(name, sizeof name, "%s", sx_clearance_solid_name(m, s));
    char *p = name[0] == 'p' ? name + 4 : name;
    if (*p == 'a') {
        *p = 'b';
    } else if (*p == 'b') {
        *p = 'a';
    } else if (*p == 'i') {
        *p = 'j';
    } else if (*p == 'j') {
        *p = 'i';
    }
    return solid_index(m, name);
}

static void test_symmetry_and_joints(void)
{
    sx_case c;
    sx_clearance_model *m = paper_model(&c);
    if (m == NULL) {
        sx_test_true(0, "paper case model");
        return;
    }
    const int n = sx_clearance_solid_count(m);
    sx_topology *topo = sx_topology_create(c.units);
    /* 2N poles + 3N pins; every pair minus the 3N-2 pole-pole joints and the pins'
     * 2 (3N-2) + 2 pole contacts */
    const int N = c.units;
    sx_test_true(n == 5 * N, "solid count %d", n);
    sx_test_true(sx_clearance_pair_count(m) == n * (n - 1) / 2 - (3 * N - 2) - (2 * (3 * N - 2) + 2),
                 "pair count %d", sx_clearance_pair_count(m));
    for (int p = 0; p < sx_clearance_pair_count(m); p++) {
        int a, b;
        sx_clearance_pair(m, p, &a, &b);
        sx_test_true(a != b && !sx_clearance_jointed(m, a, b), "pair %d is not jointed", p);
    }
    sx_test_true(sx_clearance_place(m, 1.0) == SX_OK, "place");
    sx_clearance_contact ct;
    for (int s = 0; s < n; s++) {
        sx_test_true(sx_clearance_pair_query(m, s, s, &ct) == SX_ERR_INPUT,
                     "%s with itself refused", sx_clearance_solid_name(m, s));
    }
    for (int j = 0; j < topo->joint_count; j++) {
        const sx_joint *jt = &topo->joints[j];
        char pin[32];
        snprintf(pin, sizeof pin, "pin_%s", jt->name);
        int ps = solid_index(m, pin);
        sx_test_true(ps >= 0, "pin at %s", jt->name);
        int members[2] = {jt->first, jt->second};
        for (int k = 0; k < 2; k++) {
            if (members[k] < 0) {
                continue;
            }
            sx_test_true(sx_clearance_pair_query(m, ps, members[k], &ct) == SX_ERR_INPUT &&
                             sx_clearance_pair_find(m, ps, members[k]) < 0,
                         "%s and its pole %s refused", pin, topo->poles[members[k]].name);
        }
        if (jt->first >= 0 && jt->second >= 0) {
            sx_test_true(sx_clearance_pair_query(m, jt->first, jt->second, &ct) == SX_ERR_INPUT,
                         "jointed poles at %s refused", jt->name);
        }
    }
    const double thetas[] = {0.012, 0.3, 1.9, 3.13};
    for (size_t i = 0; i < sizeof thetas / sizeof thetas[0]; i++) {
        sx_clearance_place(m, thetas[i]);
        for (int p = 0; p < sx_clearance_pair_count(m); p++) {
            int a, b;
            sx_clearance_pair(m, p, &a, &b);
            int ma = mirror_solid(m, a), mb = mirror_solid(m, b);
            int q = sx_clearance_pair_find(m, ma, mb);
            sx_test_true(q >= 0, "mirror of %s is a pair", sx_clearance_pair_name(m, p));
            if (q < p) {
                continue; /* each mirror couple once */
            }
            sx_clearance_contact c1, c2;
            sx_clearance_pair_query(m, a, b, &c1);
            sx_clearance_pair_query(m, ma, mb, &c2);
            sx_test_abs(c1.distance, c2.distance, SYMMETRY_TOL, "theta %g: %s vs mirror %s",
                        thetas[i], sx_clearance_pair_name(m, p), sx_clearance_pair_name(m, q));
        }
    }
    sx_topology_destroy(topo);
    sx_clearance_destroy(m);
}

static void test_trajectory(void)
{
    sx_case c;
    sx_clearance_model *m = paper_model(&c);
    if (m == NULL) {
        sx_test_true(0, "paper case model");
        return;
    }
    sx_topology *topo = sx_topology_create(c.units);
    sx_result *res = sx_result_create(topo);
    const double thetas[] = {3.0, 2.0, 1.0, 0.05, 0.2};
    for (size_t i = 0; i < 5; i++) {
        size_t row = 0;
        sx_result_append(res, &row);
        res->t[row] = 0.1 * (double)i;
        res->theta[row] = thetas[i];
    }
    sx_clearance_extreme ex;
    sx_status st = sx_clearance_trajectory(m, res, &ex);
    sx_test_true(st == SX_OK, "trajectory status");
    sx_test_true(ex.row == 3, "minimum at row 3, got %zu", ex.row);
    sx_test_abs(ex.t, 0.1 * 3.0, 0.0, "minimum instant");
    sx_test_abs(ex.min_distance, 0.5 * c.pole_length * sin(0.05) - 2.0 * c.pole_radius,
                CLOSED_FORM_TOL, "minimum clearance along the trajectory");
    sx_test_true(ex.interfering_rows == 0, "no interfering rows");

    /* the one-call report for summary.json */
    cJSON *json = NULL;
    char warn[512], err[SX_ERRLEN];
    sx_status rs = sx_clearance_report(&c, res, 200, &json, warn, sizeof warn, err, sizeof err);
    sx_test_true(rs == SX_OK && json != NULL, "report status");
    if (json != NULL) {
        cJSON *t = cJSON_GetObjectItem(cJSON_GetObjectItem(json, "trajectory"), "min_clearance");
        sx_test_abs(cJSON_IsNumber(t) ? t->valuedouble : NAN, ex.min_distance, 0.0,
                    "report: trajectory minimum");
        sx_test_true(cJSON_GetArraySize(cJSON_GetObjectItem(json, "warnings")) == 0 &&
                         warn[0] == '\0',
                     "report: no warnings for the paper case");
        cJSON_Delete(json);
    }
    sx_case bad = c;
    bad.theta_stop = 0.01;
    rs = sx_clearance_report(&bad, NULL, 200, &json, warn, sizeof warn, err, sizeof err);
    sx_test_true(rs == SX_OK && json != NULL, "report status without a trajectory");
    if (json != NULL) {
        sx_test_true(cJSON_GetArraySize(cJSON_GetObjectItem(json, "warnings")) == 1 &&
                         strstr(warn, "theta_stop") != NULL &&
                         cJSON_GetObjectItem(json, "trajectory") == NULL,
                     "report: one warning, no trajectory: %s", warn);
        cJSON_Delete(json);
    }
    sx_result_destroy(res);
    sx_topology_destroy(topo);
    sx_clearance_destroy(m);
}

/* sx_clearance_at computes one pair per congruence class: its minimum, pair and
 * interference count against every pair queried on its own (sx_clearance_pair_query,
 * sx_clearance_interfering_pairs), on the paper chain, eight units and box poles. */
static void test_congruent_pairs(void)
{
    static const char *const cases[] = {"paper.ini", "units-8.ini", "paper.ini"};
    static const double thetas[] = {0.012, 0.03, 0.4, 1.3, 2.2, 3.1, 3.13};
    for (int i = 0; i < 3; i++) {
        sx_case c;
        char path[1024], err[SX_ERRLEN];
        snprintf(path, sizeof path, "%s/cases/%s", SX_DATA_DIR, cases[i]);
        sx_test_true(sx_case_read(path, &c, err, sizeof err) == SX_OK, "%s", err);
        if (i == 2) {
            c.pole_section = SX_SECTION_BOX;
            c.pole_width = 0.004;
            c.pole_depth = 0.003;
        }
        sx_clearance_model *m = NULL;
        sx_test_true(sx_clearance_create(&c, &m, err, sizeof err) == SX_OK, "%s", err);
        if (m == NULL) {
            continue;
        }
        for (size_t k = 0; k < sizeof thetas / sizeof thetas[0]; k++) {
            sx_clearance_sample s;
            sx_test_true(sx_clearance_at(m, thetas[k], &s) == SX_OK, "at %g", thetas[k]);
            double best = INFINITY;
            int best_pair = -1;
            for (int p = 0; p < sx_clearance_pair_count(m); p++) {
                int a, b;
                sx_clearance_contact ct;
                sx_clearance_pair(m, p, &a, &b);
                sx_clearance_pair_query(m, a, b, &ct);
                if (ct.distance < best - SX_CLEARANCE_TIE_TOL) {
                    best = ct.distance;
                    best_pair = p;
                }
            }
            sx_test_abs(s.min_distance, best, SYMMETRY_TOL, "%s sect %d theta %g: minimum",
                        cases[i], i, thetas[k]);
            sx_test_true(s.pair == best_pair, "%s theta %g: pair %s, every pair: %s", cases[i],
                         thetas[k], sx_clearance_pair_name(m, s.pair),
                         sx_clearance_pair_name(m, best_pair));
            sx_test_true(s.interfering == sx_clearance_interfering_pairs(m, thetas[k], NULL, 0),
                         "%s theta %g: %d interfering pairs", cases[i], thetas[k], s.interfering);
        }
        sx_clearance_destroy(m);
    }
}

/* The sparse sweep of summary.json's block against the full sweep: the same range,
 * limiting pairs and minimum over the free grid angles, to the bit, on every case of
 * data/cases (and box poles), on grids that are and are not multiples of its stride;
 * and a fraction of the angles computed. */
static void test_sparse_sweep(void)
{
    static const char *const cases[] = {"paper.ini",       "units-1.ini",   "units-8.ini",
                                        "folding.ini",     "tip-load.ini",  "slider-mass.ini",
                                        "paper-omega0.ini", "static-equilibrium.ini", "paper.ini"};
    static const size_t grids[] = {SX_CLEARANCE_DEFAULT_SAMPLES, 200, 37};
    const int n_cases = (int)(sizeof cases / sizeof cases[0]);
    for (int i = 0; i < n_cases; i++) {
        sx_case c;
        char path[1024], err[SX_ERRLEN];
        snprintf(path, sizeof path, "%s/cases/%s", SX_DATA_DIR, cases[i]);
        sx_test_true(sx_case_read(path, &c, err, sizeof err) == SX_OK, "%s", err);
        if (i == n_cases - 1) {
            c.pole_section = SX_SECTION_BOX;
            c.pole_width = 0.004;
            c.pole_depth = 0.003;
        }
        sx_clearance_model *m = NULL;
        sx_test_true(sx_clearance_create(&c, &m, err, sizeof err) == SX_OK, "%s", err);
        for (size_t g = 0; m != NULL && g < sizeof grids / sizeof grids[0]; g++) {
            sx_clearance_range full, part;
            size_t evaluated = 0;
            sx_test_true(sx_clearance_sweep(m, grids[g], NULL, &full) == SX_OK &&
                             sx_clearance_sweep_sparse(m, grids[g], &part, &evaluated) == SX_OK,
                         "%s: sweeps of %zu", cases[i], grids[g]);
            const char *what = cases[i];
            sx_test_true(full.found == 1 && part.found == full.found, "%s %zu: found", what,
                         grids[g]);
            sx_test_abs(part.theta_min, full.theta_min, 0.0, "%s %zu: theta_min", what, grids[g]);
            sx_test_abs(part.theta_max, full.theta_max, 0.0, "%s %zu: theta_max", what, grids[g]);
            sx_test_abs(part.theta_min_out, full.theta_min_out, 0.0, "%s %zu: theta_min_out",
                        what, grids[g]);
            sx_test_abs(part.theta_max_out, full.theta_max_out, 0.0, "%s %zu: theta_max_out",
                        what, grids[g]);
            sx_test_true(part.pair_min == full.pair_min && part.pair_max == full.pair_max &&
                             part.ties_min == full.ties_min && part.ties_max == full.ties_max,
                         "%s %zu: limiting pairs", what, grids[g]);
            sx_test_abs(part.min_distance, full.min_distance, 0.0, "%s %zu: min_distance", what,
                        grids[g]);
            sx_test_abs(part.min_distance_theta, full.min_distance_theta, 0.0,
                        "%s %zu: min_distance_theta", what, grids[g]);
            sx_test_true(part.min_distance_pair == full.min_distance_pair,
                         "%s %zu: min_distance_pair", what, grids[g]);
            sx_test_true(evaluated >= grids[g] / 8 && evaluated < grids[g] / 4 + 40,
                         "%s %zu: %zu angles computed", what, grids[g], evaluated);
        }
        sx_clearance_destroy(m);
    }
}

/* The minimum along a run is taken over the theta interval it covers (cached sweep
 * angles, the ends, a golden-section search about each local minimum). Against the
 * old per-row minimum (sx_clearance_at at every row): never above it (1e-11 m: two
 * bisections), and below it by at most what the row sampling misses; against a dense
 * scan of 20000 angles: never above it; at the deployed end of the paper case
 * against the closed form (l/2) sin(theta) - 2r of a_1/a_2. */
static void test_trajectory_interval(void)
{
    sx_case c;
    sx_clearance_model *m = paper_model(&c);
    if (m == NULL) {
        sx_test_true(0, "paper case model");
        return;
    }
    sx_clearance_range range;
    sx_test_true(sx_clearance_sweep(m, SX_CLEARANCE_DEFAULT_SAMPLES, NULL, &range) == SX_OK,
                 "sweep");
    sx_topology *topo = sx_topology_create(c.units);
    const double ends[3][2] = {{3.0415926535897931, 0.1}, {1.2, 0.02}, {0.3, 3.13}};
    for (int e = 0; e < 3; e++) {
        sx_result *res = sx_result_create(topo);
        const size_t rows = 2677;
        for (size_t k = 0; k < rows; k++) { /* slow start, fast end, as a deployment */
            size_t row = 0;
            sx_result_append(res, &row);
            const double f = (double)k / (double)(rows - 1);
            res->t[row] = 1e-3 * (double)k;
            res->theta[row] = ends[e][0] + (ends[e][1] - ends[e][0]) * f * f * f;
        }
        double per_row = INFINITY, dense = INFINITY;
        size_t per_row_at = 0;
        for (size_t k = 0; k < rows; k++) {
            sx_clearance_sample s;
            sx_clearance_at(m, res->theta[k], &s);
            if (s.min_distance < per_row - SX_CLEARANCE_TIE_TOL) {
                per_row = s.min_distance;
                per_row_at = k;
            }
        }
        for (int k = 0; k <= 20000; k++) {
            sx_clearance_sample s;
            sx_clearance_at(m, ends[e][0] + (ends[e][1] - ends[e][0]) * k / 20000.0, &s);
            dense = fmin(dense, s.min_distance);
        }
        sx_clearance_extreme ex;
        sx_test_true(sx_clearance_trajectory(m, res, &ex) == SX_OK, "trajectory %d", e);
        sx_test_true(ex.min_distance <= per_row + SX_CLEARANCE_TIE_TOL &&
                         ex.min_distance >= per_row - 1e-6,
                     "run %d: interval minimum %.17g vs per-row %.17g", e, ex.min_distance,
                     per_row);
        sx_test_true(ex.min_distance <= dense + SX_CLEARANCE_TIE_TOL,
                     "run %d: interval minimum %.17g vs 20000 angles %.17g", e, ex.min_distance,
                     dense);
        printf("run %d: interval minimum %.12g m at theta %.9g (row %zu), per-row %.12g m (row "
               "%zu), dense %.12g m\n",
               e, ex.min_distance, ex.theta, ex.row, per_row, per_row_at, dense);
        if (e == 0) {
            sx_test_true(ex.row == per_row_at, "run 0: row of the minimum");
            sx_test_abs(ex.min_distance, 0.5 * c.pole_length * sin(0.1) - 2.0 * c.pole_radius,
                        CLOSED_FORM_TOL, "run 0: a_1/a_2 at theta_stop, closed form");
        }
        sx_result_destroy(res);
    }
    sx_topology_destroy(topo);
    sx_clearance_destroy(m);
}

static void test_case_keys(void)
{
    const char *path = "test_clearance_geometry.ini";
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        sx_test_true(0, "write temp case");
        return;
    }
    fputs("[mechanism]\nunits = 2\npole_length = 0.5\npole_radius = 0.002\npole_mass = 1\n"
          "[load]\nslider_force = -1\n[initial]\ntheta = 1\n[run]\ntheta_stop = 0.5\nt_end = 1\n"
          "[geometry]\npole_section = box\nlayer_gap = 0.01\npole_width = 0.003\n"
          "pin_radius = 0.0005\n",
          f);
    fclose(f);
    sx_case c;
    char err[SX_ERRLEN];
    sx_status st = sx_case_read(path, &c, err, sizeof err);
    sx_test_true(st == SX_OK, "geometry case: %s", st == SX_OK ? "" : err);
    sx_test_true(c.pole_section == SX_SECTION_BOX, "pole_section box");
    sx_test_abs(c.layer_gap, 0.01, 0.0, "layer_gap");
    sx_test_abs(c.pole_width, 0.003, 0.0, "pole_width");
    sx_test_abs(c.pole_depth, 0.004, 0.0, "pole_depth default 2r");
    sx_test_abs(c.pin_length, 0.014, 1e-15, "pin_length default layer_gap + 2r");
    f = fopen(path, "w");
    fputs("[mechanism]\nunits = 2\npole_length = 0.5\npole_radius = 0.002\npole_mass = 1\n"
          "[load]\nslider_force = -1\n[initial]\ntheta = 1\n[run]\ntheta_stop = 0.5\nt_end = 1\n"
          "[geometry]\npole_section = tube\n",
          f);
    fclose(f);
    st = sx_case_read(path, &c, err, sizeof err);
    sx_test_true(st == SX_ERR_INPUT && strstr(err, ":14: pole_section: expected capsule") != NULL,
                 "bad pole_section message: %s", err);
    f = fopen(path, "w");
    fputs("[mechanism]\nunits = 2\npole_length = 0.5\npole_radius = 0.002\npole_mass = 1\n"
          "[load]\nslider_force = -1\n[initial]\ntheta = 1\n[run]\ntheta_stop = 0.5\nt_end = 1\n"
          "[geometry]\npin_radius = -1\n",
          f);
    fclose(f);
    st = sx_case_read(path, &c, err, sizeof err);
    sx_test_true(st == SX_ERR_INPUT && strstr(err, ":14: pin_radius: expected a radius > 0") != NULL,
                 "bad pin_radius message: %s", err);
    remove(path);
}

int main(void)
{
    test_capsules();
    test_random_capsules();
    test_cylinders_boxes();
    test_penetration();
    test_chain_closed_forms();
    test_paper_range();
    test_symmetry_and_joints();
    test_trajectory();
    test_congruent_pairs();
    test_sparse_sweep();
    test_trajectory_interval();
    test_case_keys();
    printf("test_clearance: largest error against closed-form distances %.3g m (tolerance %.3g m)\n",
           largest_error, CLOSED_FORM_TOL);
    return sx_test_summary("test_clearance");
}

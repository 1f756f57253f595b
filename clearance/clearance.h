/* clearance.h -- pole interference and hinge clearance of the scissor chain (libccd).
 *
 * Problem: the dynamics (analytic/, odesim/) treat poles as lines; a real chain has
 * poles and hinge pins with thickness. Near both singular ends they collide:
 * same-layer poles of neighbouring units as the chain folds (theta -> pi), top and
 * bottom hinges of a unit as it deploys flat (theta -> 0). This module places convex
 * solids on the mechanism of docs/model.md at a given theta and asks libccd, for
 * every pair of solids that do not share a joint: do they intersect, how deep and in
 * which direction if so, and how far apart (clearance) if not. Over theta in (0, pi)
 * it finds the usable range [theta_min, theta_max] where no two solids interfere and
 * the pairs that limit each end; along a trajectory (sx_result) the minimum clearance
 * and its instant.
 *
 * Frames and units: the fixed frame of docs/model.md (XOY the plane of motion, Z out of
 * it, origin at j_11), SI units (m, rad). Positions come from the shared closed forms
 * sx_reference_point() (the mechanism description, not a model's output).
 *
 * Solids (case section [geometry], see mechanism.h for keys and defaults):
 *   - pole a_t / b_t: from its start to its end hinge point (length l), centred on
 *     the pivot, in the front layer z = +layer_gap/2 (a-poles) or the back layer
 *     z = -layer_gap/2 (b-poles). Section: capsule of radius r (hemispherical ends
 *     beyond the hinge points), cylinder of radius r (flat ends at the hinge points)
 *     or box pole_width (in plane) x pole_depth (along Z).
 *   - hinge pin at every revolute joint point (pivots k_t, inner hinges i_t2 / j_t2,
 *     i_11, j_11; the free ends i_N2, j_N2 have no joint and no pin): cylinder of
 *     radius pin_radius and length pin_length along Z, centred on z = 0.
 *   Pairs that share a joint (the two poles of a joint, a pin and the poles it
 *   carries) and a solid with itself are never checked.
 *
 * Queries (libccd 2.x, double precision): support functions for each solid;
 * intersection by ccdMPRIntersect; penetration direction and contact point by
 * ccdGJKPenetration (EPA). libccd has no distance query, so the signed distance
 * sigma (clearance > 0 when apart, minus the penetration depth when overlapping) is
 * found by bisection on an inflated support: A + ball(t/2) and B + ball(t/2)
 * intersect exactly when t >= sigma, to SX_CLEARANCE_DISTANCE_TOL. A lower bound
 * from separating planes (support functions only) brackets it; when that bound is
 * exact (parallel poles, a pin square to a pole) two libccd calls at bound -+ tol/2
 * settle it. For overlapping solids with a spherical margin (capsules) the same
 * bisection runs on the eroded cores, so capsule penetration depths are exact too;
 * otherwise the depth is EPA's (to ~1e-8 m). Each libccd call works in coordinates
 * centred between the two solids, turned by a fixed rotation (no axis-aligned ties)
 * and scaled by 2^20, so libccd's absolute DBL_EPSILON tests act far below 1e-12 m.
 * GJK's boolean is not used for distances: its touching shortcut reports contact up
 * to ~8e-9 m early for 0.5 m poles (query.c). The closest pair at an angle
 * (sx_clearance_at, the sweep, the trajectory minimum) takes two capsules whose cores do
 * not meet in closed form (segment distance less the radii) instead; one pair per class
 * of pairs congruent at every theta is computed. Accuracy against closed forms: the
 * largest error in the tests is 4.9e-12 m (test_clearance prints it).
 *
 * Scale: a broad phase (the solids' axis-aligned boxes at each angle, sorted along X,
 * swept and pruned) keeps only the pairs whose boxes come within the current bound, so
 * a pair left out cannot be the closest, interfere or tie (exact, for any geometry);
 * pairs are indexed by rank, not stored, and congruence classes follow from the chain's
 * structure: time and memory linear in N (4096 units: 2.1e8 pairs, 1000 angles in
 * ~2 s, 12 MB). Pair names (sx_clearance_pair_name) are made on demand. 
 *
 * Checked against (tests/clearance/): closed-form distances of parallel, skew and
 * crossing capsules, offset and coaxial cylinders and boxes (1e-9 m); the usable range
 * of data/cases/paper.ini against the closed-form limits (same-layer neighbour axis
 * distance (l/2) sin(theta), top/bottom hinge gap l sin(theta/2), pin row gap
 * l cos(theta/2)); mirror symmetry y -> h - y, z -> -z (a_t <-> b_t); no pair with
 * itself or a jointed neighbour.
 */
#ifndef SX_CLEARANCE_H
#define SX_CLEARANCE_H

#include "mechanism.h"

/* Bisection tolerance of every distance, m. */
#define SX_CLEARANCE_DISTANCE_TOL 1e-12
/* Bisection tolerance of the ends of the usable range, rad. */
#define SX_CLEARANCE_THETA_TOL 1e-12
/* Two pair distances closer than this are a tie (the lower pair index is named), m. */
#define SX_CLEARANCE_TIE_TOL 1e-11
/* Default number of sweep angles over (0, pi). */
#define SX_CLEARANCE_DEFAULT_SAMPLES 1000

/* ---------------------------------------------------------------- one solid */

typedef enum sx_clearance_shape {
    SX_CLEARANCE_CAPSULE = 0,  /* segment +- half_length along axis, swept ball of radius */
    SX_CLEARANCE_CYLINDER = 1, /* flat-ended cylinder of radius, half_length along axis */
    SX_CLEARANCE_BOX = 2       /* half_length along axis, half_width along side,
                                  half_depth along axis x side */
} sx_clearance_shape;

/* A convex solid in the fixed frame. Invariants: axis and side unit and orthogonal,
 * all half sizes and radius >= 0. */
typedef struct sx_clearance_solid {
    sx_clearance_shape shape;
    double center[3];
    double axis[3];
    double side[3];     /* box only: width direction */
    double half_length; /* along axis */
    double radius;      /* capsule, cylinder */
    double half_width;  /* box */
    double half_depth;  /* box */
} sx_clearance_solid;

/* Farthest point of the solid inflated by `inflate` (a ball of that radius; a
 * negative value erodes a capsule's ball, at most by its radius) along dir. */
void sx_clearance_solid_support(const sx_clearance_solid *s, double inflate,
                                const double dir[3], double out[3]);

/* Result of a pair query. */
typedef struct sx_clearance_contact {
    int intersect;       /* 1: the solids overlap (touching counts) */
    double distance;     /* signed: clearance >= 0 apart, -depth overlapping, m */
    double depth;        /* penetration depth, 0 when apart, m */
    double direction[3]; /* overlapping: unit, moving B by depth along it separates them;
                            zero when apart */
    double position[3];  /* overlapping: contact point (libccd's); zero when apart */
    int bisections;      /* libccd intersection calls used (work counter) */
} sx_clearance_contact;

/* 1 if the solids intersect (ccdMPRIntersect; touching counts), 0 if not. */
int sx_clearance_intersect(const sx_clearance_solid *a, const sx_clearance_solid *b);

/* Signed distance only (clearance, or minus the depth), to SX_CLEARANCE_DISTANCE_TOL.
 * SX_ERR_NUMERIC when libccd gives no consistent bracket. */
sx_status sx_clearance_distance(const sx_clearance_solid *a, const sx_clearance_solid *b,
                                double *distance);

/* Full query: intersection, signed distance, and for overlaps depth, direction and
 * contact point (ccdGJKPenetration). */
sx_status sx_clearance_query(const sx_clearance_solid *a, const sx_clearance_solid *b,
                             sx_clearance_contact *out);

/* ---------------------------------------------------------------- the chain */

/* Solids of a case, placed at one theta at a time. */
typedef struct sx_clearance_model sx_clearance_model;

/* Build the solids and the pair list of a validated case (derived [geometry]
 * defaults filled if NaN). SX_ERR_INPUT (message in err) on bad geometry. */
sx_status sx_clearance_create(const sx_case *c, sx_clearance_model **out, char *err,
                              size_t errlen);
void sx_clearance_destroy(sx_clearance_model *m); /* NULL is a no-op */

/* Solids: poles in topology order (a_1, b_1, a_2, ...), then one pin per joint in
 * forces.csv order. Names "a_1", "pin_k_1", "pin_i_12", ... */
int sx_clearance_solid_count(const sx_clearance_model *m);
const char *sx_clearance_solid_name(const sx_clearance_model *m, int solid);
/* The solid as placed by the last sx_clearance_place. */
const sx_clearance_solid *sx_clearance_solid_get(const sx_clearance_model *m, int solid);

/* 1 if the two solids share a joint (or are the same solid): never checked. */
int sx_clearance_jointed(const sx_clearance_model *m, int solid_a, int solid_b);

/* Checked pairs (i < j, not jointed), in order of i then j. */
int sx_clearance_pair_count(const sx_clearance_model *m);
void sx_clearance_pair(const sx_clearance_model *m, int pair, int *solid_a, int *solid_b);
/* "a_1/a_2" ("none" for -1): made on demand in a small ring of buffers, valid for the
 * next 7 calls (copy it to keep it). */
const char *sx_clearance_pair_name(const sx_clearance_model *m, int pair);
/* Pair index of two solids (either order), -1 if they are not a checked pair. */
int sx_clearance_pair_find(const sx_clearance_model *m, int solid_a, int solid_b);

/* Place every solid at theta in (0, pi). SX_ERR_INPUT outside. */
sx_status sx_clearance_place(sx_clearance_model *m, double theta);

/* Query one pair of solids at the current placement. SX_ERR_INPUT for a solid with
 * itself or a jointed pair (they have no clearance). */
sx_status sx_clearance_pair_query(const sx_clearance_model *m, int solid_a, int solid_b,
                                  sx_clearance_contact *out);

/* The closest pair at one angle. */
typedef struct sx_clearance_sample {
    double theta;        /* rad */
    double min_distance; /* signed, m: smallest over all checked pairs */
    int pair;            /* the pair attaining it (lowest index among ties) */
    int interfering;     /* number of pairs that intersect */
} sx_clearance_sample;

/* Place at theta and find the closest pair (pairs whose support-function lower bound
 * is above the running minimum are skipped: exact, not approximate; one pair per class
 * of congruent pairs is computed, see model.c). */
sx_status sx_clearance_at(sx_clearance_model *m, double theta, sx_clearance_sample *out);

/* Pairs listed by name at each end of the usable range (the count is always exact). */
#define SX_CLEARANCE_MAX_LISTED 32

/* The usable range: the longest interference-free theta interval of the sweep, its
 * ends refined by bisection to SX_CLEARANCE_THETA_TOL (theta = 0 and pi always
 * interfere: pins coincide there). */
typedef struct sx_clearance_range {
    int found;             /* 0 when every sweep angle interferes */
    double theta_min, theta_max; /* rad */
    int pair_min, pair_max;      /* the first pair that interferes beyond each end */
    int ties_min, ties_max;      /* pairs interfering there or within SX_CLEARANCE_TIE_TOL of it */
    int listed_min[SX_CLEARANCE_MAX_LISTED]; /* the first of them, by pair index */
    int listed_max[SX_CLEARANCE_MAX_LISTED];
    double theta_min_out, theta_max_out; /* interfering angles just beyond each end */
    double min_distance;         /* smallest clearance over the free sweep angles, m */
    double min_distance_theta;   /* where, rad */
    int min_distance_pair;
} sx_clearance_range;

/* Sweep `samples` angles theta_k = pi (k+1)/(samples+1), k = 0..samples-1, writing
 * one row each into rows (caller-allocated, `samples` long; may be NULL), and find
 * the usable range. */
sx_status sx_clearance_sweep(sx_clearance_model *m, size_t samples,
                             sx_clearance_sample *rows, sx_clearance_range *range);

/* The same usable range (and the same minimum over the free grid angles) from part of
 * the grid: every 8th angle, then all angles between two of them that differ in
 * interference and about each local minimum of the free ones (~180 of 1000 for the
 * paper case). Exact when interference changes at most once between two of the coarse
 * angles and each minimum of the free ones lies next to a coarse local minimum (tests/
 * clearance: equal to the full sweep on every case of data/cases). For summary.json's
 * clearance block; *evaluated gets the number of angles computed. */
sx_status sx_clearance_sweep_sparse(sx_clearance_model *m, size_t samples,
                                    sx_clearance_range *range, size_t *evaluated);

/* Pairs interfering at theta (up to max written into pairs); returns their count. */
int sx_clearance_interfering_pairs(sx_clearance_model *m, double theta, int *pairs, int max);

/* Minimum clearance along a trajectory (one theta per sx_result row). The
 * configuration depends on theta alone, so this is the minimum over the theta interval
 * the rows cover: the interval's ends, the angles of the model's last sweep inside it
 * (or 256 own angles when none was run) and a golden-section search (to ~1e-10 rad)
 * about each local minimum of them. It is never above the minimum over the rows
 * (to SX_CLEARANCE_TIE_TOL) and lower by what the rows' sampling misses
 * (tests/clearance: the paper case's runs agree with the per-row figure to 1e-11 m).
 * Ties go to the earliest instant. */
typedef struct sx_clearance_extreme {
    double min_distance; /* signed, m */
    size_t row;          /* the row nearest in theta to where it is attained */
    double t, theta;     /* s (linear in theta between the rows), rad */
    int pair;
    size_t interfering_rows; /* rows where some pair intersects (rows inside the cached
                                usable range count as free) */
} sx_clearance_extreme;

sx_status sx_clearance_trajectory(sx_clearance_model *m, const sx_result *r,
                                  sx_clearance_extreme *out);

/* Warn when the case's theta0 or theta_stop lies outside the usable range: returns
 * the number of such angles (0, 1 or 2) and writes one line per angle into msg
 * naming the limiting pair; msg is "" when it returns 0. */
int sx_clearance_check_case(const sx_clearance_model *m, const sx_clearance_range *range,
                            const sx_case *c, char *msg, size_t msglen);

/* Write dir/clearance.csv (theta,min_clearance,limiting_pair; %.17g) and
 * dir/clearance.json (geometry, usable range, limiting pairs, settings, timing, and the
 * trajectory minimum when traj is not NULL) atomically. sweep_seconds < 0 leaves the
 * timing out. */
sx_status sx_clearance_write(const sx_clearance_model *m, const sx_case *c,
                             const sx_clearance_sample *rows, size_t samples,
                             const sx_clearance_range *range, const sx_clearance_extreme *traj,
                             double sweep_seconds, const char *dir, char *err, size_t errlen);

struct cJSON;
/* The range and the trajectory extreme (may be NULL) as JSON for summary.json. */
struct cJSON *sx_clearance_to_json(const sx_clearance_model *m, const sx_clearance_range *range,
                                   const sx_clearance_extreme *traj);

/* One call for a model run's summary.json: build the solids of c, sweep `samples`
 * angles (0: the default 1000), take the minimum clearance along r (may be NULL) and
 * check theta0 / theta_stop. *json (caller frees with cJSON_Delete) gets
 * {"usable_range": {...}, "trajectory": {...}, "warnings": ["..."], "sweep_samples": n};
 * warn (may be NULL) the warning lines, "" when there are none. */
sx_status sx_clearance_report(const sx_case *c, const sx_result *r, size_t samples,
                              struct cJSON **json, char *warn, size_t warnlen, char *err,
                              size_t errlen);

#endif /* SX_CLEARANCE_H */

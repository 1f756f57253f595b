/* test_broad_phase.c -- the clearance of long chains and the broad phase.
 *
 * 1. Long chains (public API): 100 and 4096 units (the case file's largest) build
 *    (the first version asked for a table quadratic in the pairs: 62 GB at 100 units,
 *    "out of memory"); the number of checked pairs against its count 5N(5N-1)/2 -
 *    (9N - 4) jointed; the usable range at 100 units against asin(4r/l) and
 *    pi - asin(4r/l) with its 2(N - 1) same-layer neighbour pairs; at 4096 units the
 *    closest pair at several angles equal to the 4-unit chain's (the closest pairs are
 *    the first unit's; a far unit adds none), and every one of the 2(N - 1) neighbour
 *    pairs found interfering just below the usable range.
 * 2. The broad phase against the all-pairs reference path (sx_clearance_set_all_pairs:
 *    every pair in index order, the first version's numerical congruence classes) on
 *    1, 2, 4, 8 and 16 units and on unequal geometries (tip load, folding, slider mass,
 *    box and cylinder poles, fat pins, no layer gap, thick poles): every pair's class
 *    and class size, every row of a full sweep, the usable range with its limiting pairs,
 *    the sparse sweep and the touching and interfering pairs at a few angles, to the bit.
 */
#include "clearance.h"
#include "clearance_internal.h"
#include "sx_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.14159265358979323846;
/* Ends of the usable range against the closed form (test_clearance's RANGE_TOL;
 * measured here 7.0e-13 rad at most). */
#define RANGE_TOL 7e-12

static int read_case(const char *name, sx_case *c)
{
    char path[1024], err[SX_ERRLEN];
    snprintf(path, sizeof path, "%s/cases/%s", SX_DATA_DIR, name);
    if (sx_case_read(path, c, err, sizeof err) != SX_OK) {
        sx_test_true(0, "%s", err);
        return 0;
    }
    return 1;
}

static sx_clearance_model *chain(const sx_case *base, int units)
{
    sx_case c = *base;
    c.units = units;
    c.sample_interval = units > 64 ? 0.01 : c.sample_interval; /* the kept-sample limit */
    sx_clearance_model *m = NULL;
    char err[SX_ERRLEN] = "";
    sx_status st = sx_clearance_create(&c, &m, err, sizeof err);
    sx_test_true(st == SX_OK, "%d units: %s (%s)", units, sx_status_message(st), err);
    return m;
}

static void test_long_chains(void)
{
    sx_case c;
    if (!read_case("paper.ini", &c)) {
        return;
    }
    const double theta_min = asin(4.0 * c.pole_radius / c.pole_length);
    sx_clearance_model *m = chain(&c, 100);
    if (m != NULL) {
        const long long n = 500, expected = n * (n - 1) / 2 - (9 * 100 - 4);
        sx_test_true(sx_clearance_pair_count(m) == expected, "100 units: %d pairs, expected %lld",
                     sx_clearance_pair_count(m), expected);
        sx_clearance_range range;
        sx_test_true(sx_clearance_sweep(m, 200, NULL, &range) == SX_OK, "100 units: sweep");
        sx_test_true(range.found, "100 units: a usable range");
        sx_test_abs(range.theta_min, theta_min, RANGE_TOL, "100 units: theta_min");
        sx_test_abs(range.theta_max, PI - theta_min, RANGE_TOL, "100 units: theta_max");
        sx_test_true(range.ties_min == 2 * 99 && range.ties_max == 2 * 99,
                     "100 units: %d and %d limiting pairs, expected %d", range.ties_min,
                     range.ties_max, 2 * 99);
        sx_test_true(strcmp(sx_clearance_pair_name(m, range.pair_min), "a_1/a_2") == 0,
                     "100 units: limited by %s", sx_clearance_pair_name(m, range.pair_min));
        sx_clearance_destroy(m);
    }
    sx_clearance_model *big = chain(&c, 4096), *small = chain(&c, 4);
    if (big != NULL && small != NULL) {
        const long long n = 5 * 4096, expected = n * (n - 1) / 2 - (9 * 4096 - 4);
        sx_test_true(sx_clearance_pair_count(big) == expected,
                     "4096 units: %d pairs, expected %lld", sx_clearance_pair_count(big),
                     expected);
        static const double thetas[] = {0.01, 0.02, 0.3, 1.5, 2.8, 3.13};
        for (size_t k = 0; k < sizeof thetas / sizeof thetas[0]; k++) {
            sx_clearance_sample sb, ss;
            sx_test_true(sx_clearance_at(big, thetas[k], &sb) == SX_OK &&
                             sx_clearance_at(small, thetas[k], &ss) == SX_OK,
                         "theta %g: closest pairs", thetas[k]);
            sx_test_abs(sb.min_distance, ss.min_distance, 0.0, "theta %g: 4096 against 4 units",
                        thetas[k]);
            char name_b[80], name_s[80];
            snprintf(name_b, sizeof name_b, "%s", sx_clearance_pair_name(big, sb.pair));
            snprintf(name_s, sizeof name_s, "%s", sx_clearance_pair_name(small, ss.pair));
            sx_test_true(strcmp(name_b, name_s) == 0, "theta %g: %s, 4 units %s", thetas[k],
                         name_b, name_s);
            sx_test_true((sb.interfering > 0) == (ss.interfering > 0),
                         "theta %g: interference %d, 4 units %d", thetas[k], sb.interfering,
                         ss.interfering);
        }
        int first[4];
        const int count = sx_clearance_interfering_pairs(big, theta_min - 1e-6, first, 4);
        sx_test_true(count == 2 * 4095, "4096 units below theta_min: %d interfering pairs, "
                                        "expected %d", count, 2 * 4095);
        sx_test_true(count >= 1 && strcmp(sx_clearance_pair_name(big, first[0]), "a_1/a_2") == 0,
                     "4096 units: first interfering pair %s",
                     count >= 1 ? sx_clearance_pair_name(big, first[0]) : "none");
        sx_test_true(sx_clearance_interfering_pairs(big, theta_min + 1e-6, NULL, 0) == 0,
                     "4096 units: free just above theta_min");
    }
    sx_clearance_destroy(big);
    sx_clearance_destroy(small);
}

/* ---------------------------------------------------------------- against all pairs */

static void same_range(const char *what, const sx_clearance_range *a,
                       const sx_clearance_range *b)
{
    sx_test_true(a->found == b->found, "%s: found", what);
    sx_test_abs(a->theta_min, b->theta_min, 0.0, "%s: theta_min", what);
    sx_test_abs(a->theta_max, b->theta_max, 0.0, "%s: theta_max", what);
    sx_test_abs(a->theta_min_out, b->theta_min_out, 0.0, "%s: theta_min_out", what);
    sx_test_abs(a->theta_max_out, b->theta_max_out, 0.0, "%s: theta_max_out", what);
    sx_test_true(a->pair_min == b->pair_min && a->pair_max == b->pair_max &&
                     a->ties_min == b->ties_min && a->ties_max == b->ties_max,
                 "%s: limiting pairs %d %d (%d, %d), all pairs %d %d (%d, %d)", what, a->pair_min,
                 a->pair_max, a->ties_min, a->ties_max, b->pair_min, b->pair_max, b->ties_min,
                 b->ties_max);
    sx_test_true(memcmp(a->listed_min, b->listed_min, sizeof a->listed_min) == 0 &&
                     memcmp(a->listed_max, b->listed_max, sizeof a->listed_max) == 0,
                 "%s: listed limiting pairs", what);
    sx_test_abs(a->min_distance, b->min_distance, 0.0, "%s: min_distance", what);
    sx_test_abs(a->min_distance_theta, b->min_distance_theta, 0.0, "%s: min_distance_theta",
                what);
    sx_test_true(a->min_distance_pair == b->min_distance_pair, "%s: min_distance_pair", what);
}

typedef struct variant {
    const char *name, *file;
    int units; /* 0: the case file's */
    int section; /* -1: the case file's */
    double pole_radius, layer_gap, pin_radius; /* NaN: the case file's (or derived) */
} variant;

static void compare_with_all_pairs(const variant *v)
{
    sx_case c;
    if (!read_case(v->file, &c)) {
        return;
    }
    if (v->units > 0) {
        c.units = v->units;
    }
    if (v->section >= 0) {
        c.pole_section = (sx_pole_section)v->section;
        c.pole_width = 2.5 * c.pole_radius;
        c.pole_depth = 1.5 * c.pole_radius;
    }
    if (!isnan(v->pole_radius)) {
        c.pole_radius = v->pole_radius;
    }
    if (!isnan(v->layer_gap)) {
        c.layer_gap = v->layer_gap;
    }
    if (!isnan(v->pin_radius)) {
        c.pin_radius = v->pin_radius;
    }
    sx_clearance_model *fast = NULL, *ref = NULL;
    char err[SX_ERRLEN] = "";
    if (sx_clearance_create(&c, &fast, err, sizeof err) != SX_OK ||
        sx_clearance_create(&c, &ref, err, sizeof err) != SX_OK ||
        sx_clearance_set_all_pairs(ref, 1) != SX_OK) {
        sx_test_true(0, "%s: %s", v->name, err);
        sx_clearance_destroy(fast);
        sx_clearance_destroy(ref);
        return;
    }
    /* the classes from the chain's structure against the numerical ones */
    int class_mismatch = 0;
    for (int p = 0; p < sx_clearance_pair_count(fast); p++) {
        int rf, sf, rr, sr;
        sx_clearance_pair_class(fast, p, &rf, &sf);
        sx_clearance_pair_class(ref, p, &rr, &sr);
        if (rf != rr || sf != sr) {
            if (class_mismatch++ == 0) {
                sx_test_true(0, "%s: pair %s: class %s of %d, reference %s of %d", v->name,
                             sx_clearance_pair_name(fast, p), sx_clearance_pair_name(fast, rf), sf,
                             sx_clearance_pair_name(fast, rr), sr);
            }
        }
    }
    sx_test_true(class_mismatch == 0, "%s: %d pairs in another class", v->name, class_mismatch);
    /* a full sweep, row by row, and its range */
    const size_t samples = c.units > 8 ? 100 : 200;
    sx_clearance_sample *rf = calloc(samples, sizeof *rf), *rr = calloc(samples, sizeof *rr);
    sx_clearance_range gf, gr;
    if (rf == NULL || rr == NULL || sx_clearance_sweep(fast, samples, rf, &gf) != SX_OK ||
        sx_clearance_sweep(ref, samples, rr, &gr) != SX_OK) {
        sx_test_true(0, "%s: sweeps", v->name);
    } else {
        int rows_off = 0;
        for (size_t k = 0; k < samples; k++) {
            if (rf[k].min_distance != rr[k].min_distance || rf[k].pair != rr[k].pair ||
                rf[k].interfering != rr[k].interfering) {
                if (rows_off++ == 0) {
                    sx_test_true(0, "%s theta %.17g: %.17g %s (%d interfering), all pairs %.17g "
                                    "%s (%d)", v->name, rf[k].theta, rf[k].min_distance,
                                 sx_clearance_pair_name(fast, rf[k].pair), rf[k].interfering,
                                 rr[k].min_distance, sx_clearance_pair_name(ref, rr[k].pair),
                                 rr[k].interfering);
                }
            }
        }
        sx_test_true(rows_off == 0, "%s: %d of %zu sweep rows differ", v->name, rows_off,
                     samples);
        char what[128];
        snprintf(what, sizeof what, "%s full sweep", v->name);
        same_range(what, &gf, &gr);
        sx_test_true(gf.found, "%s: a usable range", v->name);
    }
    free(rf);
    free(rr);
    sx_clearance_range pf, pr;
    size_t ef = 0, er = 0;
    if (sx_clearance_sweep_sparse(fast, 1000, &pf, &ef) != SX_OK ||
        sx_clearance_sweep_sparse(ref, 1000, &pr, &er) != SX_OK) {
        sx_test_true(0, "%s: sparse sweeps", v->name);
    } else {
        char what[128];
        snprintf(what, sizeof what, "%s sparse sweep", v->name);
        same_range(what, &pf, &pr);
        sx_test_true(ef == er, "%s: %zu angles evaluated, all pairs %zu", v->name, ef, er);
    }
    /* every pair near touching at angles where many interfere (both ends) */
    static const double thetas[] = {0.005, 0.0159, 0.5, 3.0, 3.1259, 3.137};
    for (size_t k = 0; k < sizeof thetas / sizeof thetas[0]; k++) {
        int lf[SX_CLEARANCE_MAX_LISTED], lr[SX_CLEARANCE_MAX_LISTED];
        memset(lf, 0xff, sizeof lf);
        memset(lr, 0xff, sizeof lr);
        const int nf = sx_clearance_touching_pairs(fast, thetas[k], 1e-3, lf, 
                                                   SX_CLEARANCE_MAX_LISTED);
        const int nr = sx_clearance_touching_pairs(ref, thetas[k], 1e-3, lr,
                                                   SX_CLEARANCE_MAX_LISTED);
        sx_test_true(nf == nr && memcmp(lf, lr, sizeof lf) == 0,
                     "%s theta %g: %d pairs within 1 mm, all pairs %d", v->name, thetas[k], nf, nr);
        const int jf = sx_clearance_interfering_pairs(fast, thetas[k], lf, 8);
        const int jr = sx_clearance_interfering_pairs(ref, thetas[k], lr, 8);
        sx_test_true(jf == jr && memcmp(lf, lr, 8 * sizeof lf[0]) == 0,
                     "%s theta %g: %d interfering pairs, all pairs %d", v->name, thetas[k], jf, jr);
    }
    sx_clearance_destroy(fast);
    sx_clearance_destroy(ref);
}

static void test_against_all_pairs(void)
{
    const double no = NAN;
    const variant variants[] = {
        {"1 unit", "paper.ini", 1, -1, no, no, no},
        {"2 units", "paper.ini", 2, -1, no, no, no},
        {"4 units", "paper.ini", 4, -1, no, no, no},
        {"8 units", "paper.ini", 8, -1, no, no, no},
        {"16 units", "paper.ini", 16, -1, no, no, no},
        {"tip load", "tip-load.ini", 0, -1, no, no, no},
        {"folding", "folding.ini", 0, -1, no, no, no},
        {"slider mass", "slider-mass.ini", 0, -1, no, no, no},
        {"box poles, 5 units", "paper.ini", 5, SX_SECTION_BOX, no, no, no},
        {"cylinder poles, fat pins, 3 units", "paper.ini", 3, SX_SECTION_CYLINDER, no, no, 0.004},
        {"no layer gap, 6 units", "paper.ini", 6, -1, no, 0.0, no},
        {"thick poles, 7 units", "paper.ini", 7, -1, 0.03, no, no},
    };
    for (size_t k = 0; k < sizeof variants / sizeof variants[0]; k++) {
        compare_with_all_pairs(&variants[k]);
    }
}

int main(void)
{
    test_long_chains();
    test_against_all_pairs();
    return sx_test_summary("test_broad_phase");
}

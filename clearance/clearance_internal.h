/* clearance_internal.h -- functions shared between the private files of clearance/. */
#ifndef SX_CLEARANCE_INTERNAL_H
#define SX_CLEARANCE_INTERNAL_H

#include "clearance.h"

/* A lower bound on the signed distance from a few candidate separating directions
 * (support functions only, no libccd call). */
double sx_clearance_lower_bound(const sx_clearance_solid *a, const sx_clearance_solid *b);

/* Signed distance given a lower bound; intersect gets the flag at zero inflation and
 * calls the number of libccd calls made. Two capsules whose cores do not meet take a
 * closed form (segment distance less the radii) instead of libccd: what
 * sx_clearance_at, the sweep and the trajectory minimum use. sx_clearance_distance and
 * sx_clearance_query always go through libccd. */
sx_status sx_clearance_distance_bounded(const sx_clearance_solid *a, const sx_clearance_solid *b,
                                        double lower, double *distance, int *intersect,
                                        int *calls);

/* The model's copy of its case ([geometry] defaults filled in). */
const sx_case *sx_clearance_case(const sx_clearance_model *m);

/* 1 if any pair interferes at theta (0 and pi interfere by definition). */
int sx_clearance_any_interference(sx_clearance_model *m, double theta);

/* The last sweep's rows and range, kept in the model (sweep.c's trajectory minimum);
 * NULL before the first sweep. */
const sx_clearance_sample *sx_clearance_cached_sweep(const sx_clearance_model *m, size_t *samples,
                                                     sx_clearance_range *range);
void sx_clearance_cache_sweep(sx_clearance_model *m, const sx_clearance_sample *rows,
                              size_t samples, const sx_clearance_range *range);

/* Pairs interfering at theta or within tol of touching (every pair, not one per class):
 * their number, the lowest max of them ascending in pairs (the limiting pairs). */
int sx_clearance_touching_pairs(sx_clearance_model *m, double theta, double tol, int *pairs,
                                int max);

/* SX_OK, or the first allocation failure met inside a broad phase (sticky): the sweeps
 * return it. */
sx_status sx_clearance_failure(const sx_clearance_model *m);

/* The reference path, for tests: with on, every query loops over all pairs in index
 * order and takes the congruence classes from the first version's numerical test (one
 * motion carries a pair onto an earlier one at three angles), O(P^2) time and O(P)
 * memory for P pairs: small chains only (N = 16: 3e3 pairs). Off (the default): the
 * broad phase and the classes from the chain's structure. */
sx_status sx_clearance_set_all_pairs(sx_clearance_model *m, int on);

/* The class of a pair: its lowest pair and the number of pairs in it (the reference
 * path's when on). */
void sx_clearance_pair_class(sx_clearance_model *m, int pair, int *rep, int *size);

#endif

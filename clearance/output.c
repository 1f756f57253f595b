/* output.c -- clearance.csv, clearance.json and the summary.json fragment. */
#include "clearance_internal.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const section_names[] = {"capsule", "cylinder", "box"};

/* A number, or null when it is not finite (JSON has no NaN). */
static void add_number(cJSON *o, const char *key, double v)
{
    if (isfinite(v)) {
        cJSON_AddNumberToObject(o, key, v);
    } else {
        cJSON_AddNullToObject(o, key);
    }
}

static void add_pair(const sx_clearance_model *m, cJSON *o, const char *key, int pair)
{
    if (pair >= 0) {
        cJSON_AddStringToObject(o, key, sx_clearance_pair_name(m, pair));
    } else {
        cJSON_AddNullToObject(o, key);
    }
}

static void add_list(const sx_clearance_model *m, cJSON *o, const char *key, const int *pairs,
                     int count)
{
    cJSON *a = cJSON_AddArrayToObject(o, key);
    for (int k = 0; k < count && k < SX_CLEARANCE_MAX_LISTED; k++) {
        cJSON_AddItemToArray(a, cJSON_CreateString(sx_clearance_pair_name(m, pairs[k])));
    }
}

cJSON *sx_clearance_to_json(const sx_clearance_model *m, const sx_clearance_range *range,
                            const sx_clearance_extreme *traj)
{
    cJSON *o = cJSON_CreateObject();
    if (o == NULL) {
        return NULL;
    }
    if (range != NULL) {
        cJSON *r = cJSON_AddObjectToObject(o, "usable_range");
        cJSON_AddBoolToObject(r, "found", range->found);
        add_number(r, "theta_min", range->theta_min);
        add_number(r, "theta_max", range->theta_max);
        add_pair(m, r, "limiting_pair_min", range->pair_min);
        cJSON_AddNumberToObject(r, "interfering_pairs_at_min", range->ties_min);
        add_list(m, r, "limiting_pairs_min", range->listed_min, range->ties_min);
        add_number(r, "theta_min_interfering", range->theta_min_out);
        add_pair(m, r, "limiting_pair_max", range->pair_max);
        cJSON_AddNumberToObject(r, "interfering_pairs_at_max", range->ties_max);
        add_list(m, r, "limiting_pairs_max", range->listed_max, range->ties_max);
        add_number(r, "theta_max_interfering", range->theta_max_out);
        add_number(r, "min_clearance_in_sweep", range->min_distance);
        add_number(r, "min_clearance_theta", range->min_distance_theta);
        add_pair(m, r, "min_clearance_pair", range->min_distance_pair);
    }
    if (traj != NULL) {
        cJSON *t = cJSON_AddObjectToObject(o, "trajectory");
        add_number(t, "min_clearance", traj->min_distance);
        add_number(t, "t", traj->t);
        add_number(t, "theta", traj->theta);
        cJSON_AddNumberToObject(t, "row", (double)traj->row);
        add_pair(m, t, "pair", traj->pair);
        cJSON_AddNumberToObject(t, "interfering_rows", (double)traj->interfering_rows);
    }
    return o;
}

sx_status sx_clearance_write(const sx_clearance_model *m, const sx_case *c,
                             const sx_clearance_sample *rows, size_t samples,
                             const sx_clearance_range *range, const sx_clearance_extreme *traj,
                             double sweep_seconds, const char *dir, char *err, size_t errlen)
{
    sx_status st = sx_mkdir_p(dir, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    /* clearance.csv: one header line, %.17g, a pair name per row */
    const size_t line_max = 128;
    size_t cap = (samples + 1) * line_max + 64;
    char *csv = malloc(cap);
    if (csv == NULL) {
        snprintf(err, errlen, "%s/clearance.csv: out of memory", dir);
        return SX_ERR_NOMEM;
    }
    size_t used = (size_t)snprintf(csv, cap, "theta,min_clearance,limiting_pair\n");
    for (size_t k = 0; k < samples && used < cap; k++) {
        used += (size_t)snprintf(csv + used, cap - used, "%.17g,%.17g,%s\n", rows[k].theta,
                                 rows[k].min_distance, sx_clearance_pair_name(m, rows[k].pair));
    }
    st = sx_write_file_atomic(dir, "clearance.csv", csv, err, errlen);
    free(csv);
    if (st != SX_OK) {
        return st;
    }

    const sx_case *g = sx_clearance_case(m);
    cJSON *o = cJSON_CreateObject();
    if (o == NULL) {
        snprintf(err, errlen, "%s/clearance.json: out of memory", dir);
        return SX_ERR_NOMEM;
    }
    cJSON_AddStringToObject(o, "case", c->path);
    cJSON *geo = cJSON_AddObjectToObject(o, "geometry");
    cJSON_AddStringToObject(geo, "pole_section", section_names[g->pole_section]);
    cJSON_AddNumberToObject(geo, "pole_length", g->pole_length);
    cJSON_AddNumberToObject(geo, "pole_radius", g->pole_radius);
    cJSON_AddNumberToObject(geo, "pole_width", g->pole_width);
    cJSON_AddNumberToObject(geo, "pole_depth", g->pole_depth);
    cJSON_AddNumberToObject(geo, "layer_gap", g->layer_gap);
    cJSON_AddNumberToObject(geo, "pin_radius", g->pin_radius);
    cJSON_AddNumberToObject(geo, "pin_length", g->pin_length);
    cJSON_AddNumberToObject(geo, "solids", sx_clearance_solid_count(m));
    cJSON_AddNumberToObject(geo, "checked_pairs", sx_clearance_pair_count(m));
    cJSON *set = cJSON_AddObjectToObject(o, "settings");
    cJSON_AddNumberToObject(set, "samples", (double)samples);
    cJSON_AddStringToObject(set, "theta_grid", "pi*(k+1)/(samples+1), k = 0..samples-1");
    cJSON_AddNumberToObject(set, "distance_tolerance", SX_CLEARANCE_DISTANCE_TOL);
    cJSON_AddNumberToObject(set, "theta_tolerance", SX_CLEARANCE_THETA_TOL);
    cJSON_AddNumberToObject(set, "tie_tolerance", SX_CLEARANCE_TIE_TOL);
    cJSON_AddStringToObject(set, "method",
                            "libccd ccdMPRIntersect, bisection on an inflated support; "
                            "ccdGJKPenetration (EPA) for depths of cylinders and boxes");
    if (sweep_seconds >= 0.0) {
        cJSON_AddNumberToObject(o, "sweep_seconds", sweep_seconds);
    }
    cJSON *part = sx_clearance_to_json(m, range, traj);
    cJSON_AddItemToObject(o, "usable_range", cJSON_DetachItemFromObject(part, "usable_range"));
    if (traj != NULL) {
        cJSON_AddItemToObject(o, "trajectory", cJSON_DetachItemFromObject(part, "trajectory"));
    }
    cJSON_Delete(part);
    char msg[1024];
    int warnings = sx_clearance_check_case(m, range, c, msg, sizeof msg);
    cJSON *chk = cJSON_AddObjectToObject(o, "case_check");
    cJSON_AddNumberToObject(chk, "theta0", c->theta0);
    cJSON_AddNumberToObject(chk, "theta_stop", c->theta_stop);
    cJSON_AddNumberToObject(chk, "warnings", warnings);
    cJSON_AddStringToObject(chk, "message", msg);
    char *text = cJSON_Print(o);
    cJSON_Delete(o);
    if (text == NULL) {
        snprintf(err, errlen, "%s/clearance.json: out of memory", dir);
        return SX_ERR_NOMEM;
    }
    size_t tl = strlen(text);
    char *with_nl = malloc(tl + 2);
    if (with_nl == NULL) {
        cJSON_free(text);
        snprintf(err, errlen, "%s/clearance.json: out of memory", dir);
        return SX_ERR_NOMEM;
    }
    memcpy(with_nl, text, tl);
    with_nl[tl] = '\n';
    with_nl[tl + 1] = '\0';
    cJSON_free(text);
    st = sx_write_file_atomic(dir, "clearance.json", with_nl, err, errlen);
    free(with_nl);
    return st;
}

sx_status sx_clearance_report(const sx_case *c, const sx_result *r, size_t samples, cJSON **json,
                              char *warn, size_t warnlen, char *err, size_t errlen)
{
    *json = NULL;
    if (warn != NULL && warnlen > 0) {
        warn[0] = '\0';
    }
    if (samples == 0) {
        samples = SX_CLEARANCE_DEFAULT_SAMPLES;
    }
    if (getenv("SX_CLEARANCE_FAULT") != NULL) { /* the callers' error path, for tests */
        snprintf(err, errlen, "out of memory (injected: SX_CLEARANCE_FAULT is set)");
        return SX_ERR_NOMEM;
    }
    sx_clearance_model *m = NULL;
    sx_status st = sx_clearance_create(c, &m, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_clearance_range range;
    size_t evaluated = 0;
    st = sx_clearance_sweep_sparse(m, samples, &range, &evaluated);
    if (st != SX_OK) {
        snprintf(err, errlen, "clearance sweep failed: %s", sx_status_message(st));
        sx_clearance_destroy(m);
        return st;
    }
    sx_clearance_extreme traj;
    int have_traj = 0;
    if (r != NULL && r->rows > 0) {
        st = sx_clearance_trajectory(m, r, &traj);
        if (st != SX_OK) {
            snprintf(err, errlen, "clearance along the trajectory failed: %s",
                     sx_status_message(st));
            sx_clearance_destroy(m);
            return st;
        }
        have_traj = 1;
    }
    char msg[1024];
    sx_clearance_check_case(m, &range, c, msg, sizeof msg);
    cJSON *o = sx_clearance_to_json(m, &range, have_traj ? &traj : NULL);
    if (o == NULL) {
        snprintf(err, errlen, "clearance: out of memory");
        sx_clearance_destroy(m);
        return SX_ERR_NOMEM;
    }
    cJSON *w = cJSON_AddArrayToObject(o, "warnings");
    for (char *line = msg, *next; *line != '\0'; line = next) {
        next = strchr(line, '\n');
        if (next == NULL) {
            next = line + strlen(line);
        } else {
            *next++ = '\0';
        }
        cJSON_AddItemToArray(w, cJSON_CreateString(line));
        if (warn != NULL && warnlen > 0) {
            size_t used = strlen(warn);
            snprintf(warn + used, warnlen - used, "%s\n", line);
        }
    }
    cJSON_AddNumberToObject(o, "sweep_samples", (double)samples);
    cJSON_AddNumberToObject(o, "sweep_evaluated", (double)evaluated);
    *json = o;
    sx_clearance_destroy(m);
    return SX_OK;
}

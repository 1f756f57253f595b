/* report.c -- the study's tables: errors.csv, convergence.csv, joints.csv,
 * theta-bins.csv, errors.json, report.md, and the terminal summary. */
#include "compare_report.h"
#include "study_internal.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static const char *ladder_name(const sx_compare_study *s)
{
    return s->primary;
}

/* A CSV number at full precision, "n/a" when not finite (an absent column: pandas and
 * gnuplot's `set datafile missing "n/a"` read it as missing). */
static void csv_num(sx_text *b, double v)
{
    char t[32];
    if (isnan(v)) {
        sx_text_printf(b, ",n/a");
    } else {
        sx_format_double(v, t, sizeof t); /* the shortest text that reads back, as mechanism/ */
        sx_text_printf(b, ",%s", t);
    }
}

/* A CSV number, shortest round trip, "nan" when NaN (convergence.csv and the other
 * tables that always wrote it so). */
static const char *num(double v, char *buf)
{
    sx_format_double(v, buf, 32);
    return buf;
}

/* JSON number that is null when not finite (JSON has no NaN). */
static void json_num(cJSON *o, const char *name, double v)
{
    if (isfinite(v)) {
        cJSON_AddNumberToObject(o, name, v);
    } else {
        cJSON_AddNullToObject(o, name);
    }
}

/* errors.csv's columns for one engine's runs (errors.csv: the primary's ladder;
 * errors-<engine>.csv: the others', the same columns). */
static void csv_errors_levels(const sx_compare_level *levels, size_t count, sx_text *b)
{
    sx_text_printf(b, "dt,label,t_stop,stop_time_err");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        const char *n = sx_compare_quantity_name((sx_compare_quantity)q);
        sx_text_printf(b, ",%s_max_abs,%s_rel,%s_t,%s_theta", n, n, n, n);
    }
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        const char *n = sx_compare_quantity_name((sx_compare_quantity)q);
        sx_text_printf(b, ",%s_grid_max_abs,%s_grid_rel,%s_stop_err", n, n, n);
    }
    sx_text_printf(b, ",constraint_separation,energy_residual,wall_time_s,steps");
    for (int q = SX_COMPARE_Q_POSITION; q < SX_COMPARE_Q_COUNT; q++) {
        sx_text_printf(b, ",%s_where", sx_compare_quantity_name((sx_compare_quantity)q));
    }
    sx_text_printf(b, ",settings\n");
    for (size_t k = 0; k < count; k++) {
        const sx_compare_level *lv = &levels[k];
        char t[32];
        sx_text_printf(b, "%s,%s", num(lv->run.dt, t), lv->run.label);
        csv_num(b, lv->run.t_stop);
        csv_num(b, lv->stop_time_err);
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            csv_num(b, lv->err[q].max_abs);
            csv_num(b, lv->err[q].rel);
            csv_num(b, lv->err[q].t);
            csv_num(b, lv->err[q].theta);
        }
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            csv_num(b, lv->err_grid[q].max_abs);
            csv_num(b, lv->err_grid[q].rel);
            csv_num(b, lv->stop_err[q]);
        }
        csv_num(b, lv->run.constraint_separation);
        csv_num(b, lv->run.energy_residual);
        csv_num(b, lv->run.wall_time_s);
        sx_text_printf(b, ",%ld", lv->run.steps);
        for (int q = SX_COMPARE_Q_POSITION; q < SX_COMPARE_Q_COUNT; q++) {
            sx_text_printf(b, ",%s", lv->err[q].where);
        }
        sx_text_printf(b, ",%s\n", lv->run.settings);
    }
}

static void csv_errors(const sx_compare_study *s, sx_text *b)
{
    csv_errors_levels(s->levels, s->level_count, b);
}

/* work-precision.csv: one row per run of every engine (and the external run). */
static void csv_work_precision(const sx_compare_study *s, sx_text *b)
{
    sx_text_printf(b, "engine,setting,wall_s,steps,theta_err,force_rel_err,variant,us_per_step,"
                      "label,position_err,stop_time_err,wrong_motion\n");
    for (size_t e = 0; e < s->engine_count; e++) {
        const sx_compare_engine_runs *er = &s->engines[e];
        for (size_t k = 0; k < er->count; k++) {
            const sx_compare_level *lv = &er->levels[k];
            double us = lv->run.steps > 0 ? 1e6 * lv->run.wall_time_s / (double)lv->run.steps : NAN;
            double theta = lv->err[SX_COMPARE_Q_THETA].max_abs;
            sx_text_printf(b, "%s", er->name);
            csv_num(b, er->rungs[k].setting);
            csv_num(b, lv->run.wall_time_s);
            if (lv->run.steps >= 0) {
                sx_text_printf(b, ",%ld", lv->run.steps);
            } else {
                sx_text_printf(b, ",n/a");
            }
            csv_num(b, theta);
            csv_num(b, lv->err[SX_COMPARE_Q_FORCE].rel);
            sx_text_printf(b, ",%s", er->rungs[k].variant);
            csv_num(b, us);
            sx_text_printf(b, ",%s", lv->run.label);
            csv_num(b, lv->err[SX_COMPARE_Q_POSITION].max_abs);
            csv_num(b, lv->stop_time_err);
            sx_text_printf(b, ",%d\n", theta > SX_COMPARE_WRONG_MOTION_RAD);
        }
    }
}

/* engines.csv: the finest runs of every pair of engines, b minus a. */
static void csv_engines(const sx_compare_study *s, sx_text *b)
{
    sx_text_printf(b, "engine_a,engine_b,label_a,label_b,theta_abs,position_abs,velocity_abs,"
                      "force_abs,force_rel,stop_time_diff,force_rel_ref_a,force_rel_ref_b\n");
    for (size_t k = 0; k < s->pair_count; k++) {
        const sx_compare_engine_pair *p = &s->pairs[k];
        const sx_compare_engine_runs *a = &s->engines[p->a], *e = &s->engines[p->b];
        const sx_compare_level *la = &a->levels[a->finest], *lb = &e->levels[e->finest];
        sx_text_printf(b, "%s,%s,%s,%s", a->name, e->name, la->run.label, lb->run.label);
        csv_num(b, p->err[SX_COMPARE_Q_THETA].max_abs);
        csv_num(b, p->err[SX_COMPARE_Q_POSITION].max_abs);
        csv_num(b, p->err[SX_COMPARE_Q_VELOCITY].max_abs);
        csv_num(b, p->err[SX_COMPARE_Q_FORCE].max_abs);
        csv_num(b, p->err[SX_COMPARE_Q_FORCE].rel);
        csv_num(b, p->stop_time_diff);
        csv_num(b, la->err[SX_COMPARE_Q_FORCE].rel);
        csv_num(b, lb->err[SX_COMPARE_Q_FORCE].rel);
        sx_text_printf(b, "\n");
    }
}

static void csv_convergence(const sx_compare_study *s, sx_text *b)
{
    sx_text_printf(b, "dt_coarse,dt_fine");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        sx_text_printf(b, ",order_%s", sx_compare_quantity_name((sx_compare_quantity)q));
    }
    for (int j = 0; j < s->topo->joint_count; j++) {
        sx_text_printf(b, ",order_force_%s", s->topo->joints[j].name);
    }
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        sx_text_printf(b, ",order_grid_%s", sx_compare_quantity_name((sx_compare_quantity)q));
    }
    for (int j = 0; j < s->topo->joint_count; j++) {
        sx_text_printf(b, ",order_grid_force_%s", s->topo->joints[j].name);
    }
    sx_text_printf(b, "\n");
    size_t nj = (size_t)s->topo->joint_count;
    for (size_t k = 0; k + 1 < s->level_count; k++) {
        char t[32], u[32];
        sx_text_printf(b, "%s,%s", num(s->levels[k].run.dt, t), num(s->levels[k + 1].run.dt, u));
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            sx_text_printf(b, ",%s", num(s->order[k][q], t));
        }
        for (size_t j = 0; j < nj; j++) {
            sx_text_printf(b, ",%s", num(s->joint_order[k * nj + j], t));
        }
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            sx_text_printf(b, ",%s", num(s->order_grid[k][q], t));
        }
        for (size_t j = 0; j < nj; j++) {
            sx_text_printf(b, ",%s", num(s->joint_order_grid[k * nj + j], t));
        }
        sx_text_printf(b, "\n");
    }
}

static double finest_joint_order(const sx_compare_study *s, int j)
{
    if (s->level_count < 2) {
        return NAN;
    }
    return s->joint_order[(s->level_count - 2) * (size_t)s->topo->joint_count + (size_t)j];
}

static double finest_joint_order_grid(const sx_compare_study *s, int j)
{
    if (s->level_count < 2) {
        return NAN;
    }
    return s->joint_order_grid[(s->level_count - 2) * (size_t)s->topo->joint_count + (size_t)j];
}

static void csv_joints(const sx_compare_study *s, sx_text *b)
{
    sx_text_printf(b, "joint,max_abs,peak,rel,t_at_max,theta_at_max,stop_err,order_finest,"
                 "order_grid_finest\n");
    for (int j = 0; j < s->topo->joint_count; j++) {
        const sx_compare_joint_error *e = &s->joints[j];
        char v[8][32];
        sx_text_printf(b, "%s,%s,%s,%s,%s,%s,%s,%s,%s\n", e->joint, num(e->max_abs, v[0]),
                       num(e->peak, v[1]), num(e->rel, v[2]), num(e->t, v[3]),
                       num(e->theta, v[4]), num(e->stop_err, v[5]),
                       num(finest_joint_order(s, j), v[6]), num(finest_joint_order_grid(s, j), v[7]));
    }
}

static void csv_bins(const sx_compare_study *s, sx_text *b)
{
    sx_text_printf(b, "theta_lo,theta_hi,theta_mid,rows");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        const char *n = sx_compare_quantity_name((sx_compare_quantity)q);
        sx_text_printf(b, ",%s_err,%s_peak,%s_rel", n, n, n);
    }
    sx_text_printf(b, "\n");
    for (int i = 0; i < SX_COMPARE_THETA_BINS; i++) {
        const sx_compare_theta_bin *bin = &s->bins[i];
        char v[3][32];
        sx_text_printf(b, "%s,%s,%s,%zu", num(bin->theta_lo, v[0]), num(bin->theta_hi, v[1]),
                       num(0.5 * (bin->theta_lo + bin->theta_hi), v[2]), bin->rows);
        const sx_compare_error *fin = s->levels[s->level_count - 1].err;
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            /* a quantity zero in the reference: relative to its scale, as errors.csv */
            double den = fin[q].zero_ref ? fin[q].scale : bin->peak[q];
            double rel = den > 0.0 ? bin->err[q] / den : 0.0;
            sx_text_printf(b, ",%s,%s,%s", num(bin->err[q], v[0]), num(bin->peak[q], v[1]),
                           num(rel, v[2]));
        }
        sx_text_printf(b, "\n");
    }
}

/* errors.json: the reference and the primary ladder's errors. */
static void json_levels(cJSON *o, const sx_compare_study *s)
{
    cJSON *ref = cJSON_AddObjectToObject(o, "reference");
    cJSON_AddStringToObject(ref, "label", s->reference.label);
    json_num(ref, "t_stop", s->reference.t_stop);
    json_num(ref, "energy_residual", s->reference.energy_residual);
    json_num(ref, "wall_time_s", s->reference.wall_time_s);
    cJSON_AddStringToObject(ref, "settings", s->reference.settings);
    cJSON *levels = cJSON_AddArrayToObject(o, "errors");
    for (size_t k = 0; k < s->level_count; k++) {
        const sx_compare_level *lv = &s->levels[k];
        cJSON *l = cJSON_CreateObject();
        cJSON_AddStringToObject(l, "label", lv->run.label);
        json_num(l, "dt", lv->run.dt);
        json_num(l, "t_stop", lv->run.t_stop);
        json_num(l, "stop_time_err", lv->stop_time_err);
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            cJSON *e = cJSON_AddObjectToObject(l, sx_compare_quantity_name((sx_compare_quantity)q));
            json_num(e, "max_abs", lv->err[q].max_abs);
            json_num(e, "peak", lv->err[q].peak);
            json_num(e, "rel", lv->err[q].rel);
            json_num(e, "scale", lv->err[q].scale); /* rel = max_abs / scale */
            cJSON_AddBoolToObject(e, "zero_in_reference", lv->err[q].zero_ref);
            json_num(e, "t", lv->err[q].t);
            json_num(e, "theta", lv->err[q].theta);
            cJSON_AddStringToObject(e, "where", lv->err[q].where);
            json_num(e, "grid_max_abs", lv->err_grid[q].max_abs);
            json_num(e, "grid_rel", lv->err_grid[q].rel);
            json_num(e, "stop_err", lv->stop_err[q]);
        }
        json_num(l, "constraint_separation", lv->run.constraint_separation);
        json_num(l, "energy_residual", lv->run.energy_residual);
        json_num(l, "wall_time_s", lv->run.wall_time_s);
        cJSON_AddNumberToObject(l, "steps", (double)lv->run.steps);
        cJSON_AddStringToObject(l, "settings", lv->run.settings);
        cJSON_AddItemToArray(levels, l);
    }
}

/* errors.json: the observed orders. */
static void json_convergence(cJSON *o, const sx_compare_study *s)
{
    size_t nj = (size_t)s->topo->joint_count;
    cJSON *conv = cJSON_AddArrayToObject(o, "convergence");
    for (size_t k = 0; k + 1 < s->level_count; k++) {
        cJSON *c = cJSON_CreateObject();
        json_num(c, "dt_coarse", s->levels[k].run.dt);
        json_num(c, "dt_fine", s->levels[k + 1].run.dt);
        cJSON *ord = cJSON_AddObjectToObject(c, "order");
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            json_num(ord, sx_compare_quantity_name((sx_compare_quantity)q), s->order[k][q]);
        }
        cJSON *jo = cJSON_AddObjectToObject(c, "order_force_joint");
        for (size_t j = 0; j < nj; j++) {
            json_num(jo, s->topo->joints[j].name, s->joint_order[k * nj + j]);
        }
        cJSON *og = cJSON_AddObjectToObject(c, "order_grid");
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            json_num(og, sx_compare_quantity_name((sx_compare_quantity)q), s->order_grid[k][q]);
        }
        cJSON *jg = cJSON_AddObjectToObject(c, "order_grid_force_joint");
        for (size_t j = 0; j < nj; j++) {
            json_num(jg, s->topo->joints[j].name, s->joint_order_grid[k * nj + j]);
        }
        cJSON *ar = cJSON_AddArrayToObject(c, "grid_at_rounding"); /* orders left null */
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            if (s->order_grid_rounding[k][q]) {
                cJSON_AddItemToArray(
                    ar, cJSON_CreateString(sx_compare_quantity_name((sx_compare_quantity)q)));
            }
        }
        cJSON_AddItemToArray(conv, c);
    }
}

/* errors.json: the ladders' floors and the Richardson estimate. */
static void json_floors(cJSON *o, const sx_compare_study *s)
{
    cJSON *floors = cJSON_AddArrayToObject(o, "floors");
    for (size_t f = 0; f < s->floor_count; f++) {
        const sx_compare_floor *fl = &s->floors[f];
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "engine", s->engines[fl->engine].name);
        cJSON_AddStringToObject(x, "quantity",
                                sx_compare_quantity_name((sx_compare_quantity)fl->quantity));
        json_num(x, "below_setting", fl->setting);
        json_num(x, "error_floor_rel", fl->err_floor);
        json_num(x, "order", fl->order);
        cJSON_AddItemToArray(floors, x);
    }
    cJSON *rich = cJSON_AddObjectToObject(o, "richardson");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        cJSON *r = cJSON_AddObjectToObject(rich, sx_compare_quantity_name((sx_compare_quantity)q));
        json_num(r, "estimate", s->richardson[q]);
        json_num(r, "order_used", s->richardson_order[q]);
        json_num(r, "actual_grid", s->levels[s->level_count - 1].err_grid[q].max_abs);
    }
}

/* errors.json: the joints and the theta bins at the finest dt. */
static void json_joints(cJSON *o, const sx_compare_study *s)
{
    size_t nj = (size_t)s->topo->joint_count;
    cJSON *joints = cJSON_AddArrayToObject(o, "joints_finest");
    for (size_t j = 0; j < nj; j++) {
        const sx_compare_joint_error *e = &s->joints[j];
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "joint", e->joint);
        json_num(x, "max_abs", e->max_abs);
        json_num(x, "peak", e->peak);
        json_num(x, "rel", e->rel);
        json_num(x, "t", e->t);
        json_num(x, "theta", e->theta);
        json_num(x, "stop_err", e->stop_err);
        json_num(x, "order_finest", finest_joint_order(s, (int)j));
        json_num(x, "order_grid_finest", finest_joint_order_grid(s, (int)j));
        cJSON_AddItemToArray(joints, x);
    }
    cJSON *bins = cJSON_AddArrayToObject(o, "theta_bins_finest");
    for (int i = 0; i < SX_COMPARE_THETA_BINS; i++) {
        const sx_compare_theta_bin *bin = &s->bins[i];
        cJSON *x = cJSON_CreateObject();
        json_num(x, "theta_lo", bin->theta_lo);
        json_num(x, "theta_hi", bin->theta_hi);
        cJSON_AddNumberToObject(x, "rows", (double)bin->rows);
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            cJSON *e = cJSON_AddObjectToObject(x, sx_compare_quantity_name((sx_compare_quantity)q));
            json_num(e, "max_abs", bin->err[q]);
            json_num(e, "peak", bin->peak[q]);
        }
        cJSON_AddItemToArray(bins, x);
    }
}

/* errors.json: the verdict and its checks. */
static void json_verdict(cJSON *o, const sx_compare_study *s)
{
    cJSON *ver = cJSON_AddObjectToObject(o, "verdict");
    cJSON_AddBoolToObject(ver, "pass", s->pass);
    cJSON *checks = cJSON_AddArrayToObject(ver, "checks");
    for (size_t k = 0; k < s->check_count; k++) {
        const sx_compare_check *c = &s->checks[k];
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "name", c->name);
        json_num(x, "value", c->value);
        json_num(x, "limit", c->limit);
        cJSON_AddBoolToObject(x, "pass", c->pass);
        cJSON_AddStringToObject(x, "detail", c->detail);
        cJSON_AddItemToArray(checks, x);
    }
}

/* errors.json: every engine's runs, the skipped engines, the engine pairs. */
static void json_engines(cJSON *o, const sx_compare_study *s)
{
    cJSON *engines = cJSON_AddArrayToObject(o, "engines");
    for (size_t e = 0; e < s->engine_count; e++) {
        const sx_compare_engine_runs *er = &s->engines[e];
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "engine", er->name);
        cJSON_AddStringToObject(x, "title", er->title);
        cJSON_AddBoolToObject(x, "external", er->external);
        cJSON_AddStringToObject(x, "finest", er->levels[er->finest].run.label);
        cJSON *runs = cJSON_AddArrayToObject(x, "runs");
        for (size_t k = 0; k < er->count; k++) {
            const sx_compare_level *lv = &er->levels[k];
            cJSON *r = cJSON_CreateObject();
            cJSON_AddStringToObject(r, "label", lv->run.label);
            cJSON_AddStringToObject(r, "variant", er->rungs[k].variant);
            json_num(r, "setting", er->rungs[k].setting);
            json_num(r, "wall_s", lv->run.wall_time_s);
            cJSON_AddNumberToObject(r, "steps", (double)lv->run.steps);
            json_num(r, "theta_err", lv->err[SX_COMPARE_Q_THETA].max_abs);
            json_num(r, "position_err", lv->err[SX_COMPARE_Q_POSITION].max_abs);
            json_num(r, "force_rel_err", lv->err[SX_COMPARE_Q_FORCE].rel);
            json_num(r, "stop_time_err", lv->stop_time_err);
            cJSON_AddBoolToObject(r, "wrong_motion",
                                  lv->err[SX_COMPARE_Q_THETA].max_abs > SX_COMPARE_WRONG_MOTION_RAD);
            cJSON_AddItemToArray(runs, r);
        }
        cJSON_AddItemToArray(engines, x);
    }
    cJSON *skipped = cJSON_AddArrayToObject(o, "engines_skipped");
    for (size_t k = 0; k < s->skipped_count; k++) {
        cJSON_AddItemToArray(skipped, cJSON_CreateString(s->skipped[k]));
    }
    cJSON *pairs = cJSON_AddArrayToObject(o, "engine_pairs");
    for (size_t k = 0; k < s->pair_count; k++) {
        const sx_compare_engine_pair *p = &s->pairs[k];
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "a", s->engines[p->a].levels[s->engines[p->a].finest].run.label);
        cJSON_AddStringToObject(x, "b", s->engines[p->b].levels[s->engines[p->b].finest].run.label);
        json_num(x, "theta_abs", p->err[SX_COMPARE_Q_THETA].max_abs);
        json_num(x, "position_abs", p->err[SX_COMPARE_Q_POSITION].max_abs);
        json_num(x, "force_abs", p->err[SX_COMPARE_Q_FORCE].max_abs);
        json_num(x, "force_rel", p->err[SX_COMPARE_Q_FORCE].rel);
        json_num(x, "stop_time_diff", p->stop_time_diff);
        cJSON_AddItemToArray(pairs, x);
    }
}

static cJSON *json_study(const sx_compare_study *s)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "tool", "scissor-xval compare");
    cJSON_AddItemToObject(o, "case", sx_case_to_json(&s->mech));
    cJSON_AddStringToObject(o, "ladder_model", ladder_name(s));
    json_levels(o, s);
    json_convergence(o, s);
    json_floors(o, s);
    json_joints(o, s);
    json_verdict(o, s);
    json_engines(o, s);
    json_num(o, "wall_time_s", s->wall_time_s);
    return o;
}

/* ---------------------------------------------------------------- engines in words */

/* The accuracies of the cheapest-run sentence: worst hinge-force error / its peak. */
static const double force_levels[] = {1e-2, 1e-4, 1e-6, 1e-8};
#define FORCE_LEVEL_COUNT (sizeof force_levels / sizeof force_levels[0])

/* "ODE dt 3.125e-05 s", "MuJoCo defaults dt 0.002 s", "Simbody accuracy 1e-08",
 * "theirs (external)". */
static void run_name(const sx_compare_engine_runs *er, size_t k, char *buf, size_t len)
{
    const sx_compare_rung *r = &er->rungs[k];
    if (er->external) {
        snprintf(buf, len, "%s (external)", er->title);
        return;
    }
    char variant[24] = "";
    if (strcmp(r->variant, er->main_variant) != 0) {
        snprintf(variant, sizeof variant, " %s", r->variant);
    }
    if (er->fixed_step) {
        snprintf(buf, len, "%s%s dt %g s", er->title, variant, r->setting);
    } else {
        snprintf(buf, len, "%s%s accuracy %g", er->title, variant, r->setting);
    }
}

static int wrong_motion(const sx_compare_level *lv)
{
    return lv->err[SX_COMPARE_Q_THETA].max_abs > SX_COMPARE_WRONG_MOTION_RAD;
}

/* The cheapest run (of engine `only`, or of any when only < 0) whose force error is
 * at most `level` of peak and whose motion is right; 0 when none. */
static int cheapest_run(const sx_compare_study *s, double level, long only, size_t *e_out,
                        size_t *k_out)
{
    int found = 0;
    double best = INFINITY;
    for (size_t e = 0; e < s->engine_count; e++) {
        const sx_compare_engine_runs *er = &s->engines[e];
        if (only >= 0 && (size_t)only != e) {
            continue;
        }
        for (size_t k = 0; k < er->count; k++) {
            const sx_compare_level *lv = &er->levels[k];
            double f = lv->err[SX_COMPARE_Q_FORCE].rel;
            if (!(f <= level) || wrong_motion(lv) || !isfinite(lv->run.wall_time_s)) {
                continue;
            }
            if (lv->run.wall_time_s < best) {
                best = lv->run.wall_time_s;
                *e_out = e;
                *k_out = k;
                found = 1;
            }
        }
    }
    return found;
}

const char *sx_compare_engines_headline(const sx_compare_study *s, char *buf, size_t len)
{
    sx_text t = {0};
    sx_text_printf(&t, "cheapest run with the worst hinge force within");
    for (size_t i = 0; i < FORCE_LEVEL_COUNT; i++) {
        size_t e, k;
        if (cheapest_run(s, force_levels[i], -1, &e, &k)) {
            char name[96];
            run_name(&s->engines[e], k, name, sizeof name);
            sx_text_printf(&t, "%s %g of its peak: %s (%.3g s)", i ? ";" : "", force_levels[i],
                           name, s->engines[e].levels[k].run.wall_time_s);
        } else {
            sx_text_printf(&t, "%s %g of its peak: none of the runs", i ? ";" : "",
                           force_levels[i]);
        }
    }
    sx_text_printf(&t, ".");
    for (size_t e = 0; e < s->engine_count; e++) {
        const sx_compare_engine_runs *er = &s->engines[e];
        for (size_t k = 0; k < er->count; k++) {
            const sx_compare_level *lv = &er->levels[k];
            if (wrong_motion(lv)) {
                char name[96];
                run_name(er, k, name, sizeof name);
                sx_text_printf(&t, " %s: theta off by %.2g rad: a wrong motion.", name,
                               lv->err[SX_COMPARE_Q_THETA].max_abs);
            }
        }
    }
    for (size_t k = 0; k < s->skipped_count; k++) {
        sx_text_printf(&t, " Skipped %s.", s->skipped[k]);
    }
    snprintf(buf, len, "%s", t.s != NULL && !t.failed ? t.s : "");
    free(t.s);
    return buf;
}

/* An observed order as text: "1.998", "at rounding", "nan". */
static const char *order_text(const sx_compare_study *s, size_t k, int q, int grid, char *buf,
                              size_t len)
{
    if (grid ? s->order_grid_rounding[k][q] : s->order_rounding[k][q]) {
        snprintf(buf, len, "at rounding");
    } else {
        snprintf(buf, len, "%.3f", grid ? s->order_grid[k][q] : s->order[k][q]);
    }
    return buf;
}

/* "dt < 0.0005 s" or "accuracy < 1e-08" of a floor. */
static void floor_setting(const sx_compare_engine_runs *er, double h, char *buf, size_t len)
{
    if (er->fixed_step) {
        snprintf(buf, len, "dt < %g s", h);
    } else {
        snprintf(buf, len, "accuracy < %g", h);
    }
}

const char *sx_compare_floors_headline(const sx_compare_study *s, char *buf, size_t len)
{
    sx_text t = {0};
    for (size_t f = 0; f < s->floor_count; f++) {
        const sx_compare_floor *fl = &s->floors[f];
        const sx_compare_engine_runs *er = &s->engines[fl->engine];
        char at[64];
        floor_setting(er, fl->setting, at, sizeof at);
        sx_text_printf(&t, "%s%s: %s error does not fall below %.2g of its %s at %s (order "
                       "%.2f from there): a floor", f ? "; " : "", er->title,
                       sx_compare_quantity_name((sx_compare_quantity)fl->quantity), fl->err_floor,
                       er->levels[er->finest].err_grid[fl->quantity].zero_ref ? "scale" : "peak",
                       at, fl->order);
    }
    if (s->floor_count > 0) {
        sx_text_printf(&t, ".");
    }
    snprintf(buf, len, "%s", t.s != NULL && !t.failed ? t.s : "");
    free(t.s);
    return buf;
}

const char *sx_compare_stop_headline(const sx_compare_study *s, char *buf, size_t len)
{
    sx_text t = {0};
    const char *ref_reason = s->reference.stopped_at_theta ? "theta_stop" : "t_end";
    for (size_t e = 0; e < s->engine_count; e++) {
        const sx_compare_engine_runs *er = &s->engines[e];
        const sx_compare_level *lv = &er->levels[er->finest];
        if (er->external || lv->run.stopped_at_theta == s->reference.stopped_at_theta) {
            continue; /* an external run's reason is not known */
        }
        char name[96];
        run_name(er, er->finest, name, sizeof name);
        if (t.len == 0) {
            sx_text_printf(&t, "the reference ends at %s (t = %.12g s)", ref_reason,
                           s->reference.t_stop);
        }
        sx_text_printf(&t, "; %s at %s (t = %.12g s, %.2g s %s)", name,
                       lv->run.stopped_at_theta ? "theta_stop" : "t_end", lv->run.t_stop,
                       fabs(lv->stop_time_err), lv->stop_time_err < 0.0 ? "earlier" : "later");
    }
    if (t.len > 0) {
        sx_text_printf(&t, ": the stop rows are of different events (theta_stop falls at "
                           "t_end, or a run is too slow), the stop-row errors say little.");
    }
    snprintf(buf, len, "%s", t.s != NULL && !t.failed ? t.s : "");
    free(t.s);
    return buf;
}

const char *sx_compare_verdict_line(const sx_compare_study *s, char *buf, size_t len)
{
    sx_text t = {0};
    sx_text_printf(&t, "verdict: %s (%s, whole study %.3f s)", s->pass ? "PASS" : "FAIL",
                   s->check_count ? "against [tolerances]" : "no [tolerances] in the case",
                   s->wall_time_s);
    int n = 0;
    for (size_t k = 0; k < s->check_count; k++) {
        const sx_compare_check *c = &s->checks[k];
        if (c->pass) {
            continue;
        }
        if (isnan(c->value)) {
            sx_text_printf(&t, "%s %s not measured (%s)", n++ ? "," : "; failed:", c->name,
                           c->detail);
            continue;
        }
        sx_text_printf(&t, "%s %s %.4g %s %.4g (%s)", n++ ? "," : "; failed:", c->name,
                       c->value,
                       strcmp(c->name, "order_min") == 0 || strcmp(c->name, "order_floor") == 0
                           ? "<"
                           : ">",
                       c->limit, c->detail);
    }
    snprintf(buf, len, "%s", t.s != NULL && !t.failed ? t.s : "");
    free(t.s);
    return buf;
}

/* "1.2e-05" or "n/a" */
static const char *fmt_e(double v, char *buf, size_t len)
{
    if (isnan(v)) {
        snprintf(buf, len, "n/a");
    } else {
        snprintf(buf, len, "%.3e", v);
    }
    return buf;
}

/* report.md's Engines: the cheapest run reaching each force accuracy, overall and per
 * engine. */
static void md_engines_cheapest(const sx_compare_study *s, sx_text *b)
{
    sx_text_printf(b, "| accuracy (force err / peak) | cheapest run | wall (s) |");
    for (size_t e = 0; e < s->engine_count; e++) {
        sx_text_printf(b, " cheapest of %s |", s->engines[e].title);
    }
    sx_text_printf(b, "\n|---|---|---|");
    for (size_t e = 0; e < s->engine_count; e++) {
        sx_text_printf(b, "---|");
    }
    sx_text_printf(b, "\n");
    for (size_t i = 0; i < FORCE_LEVEL_COUNT; i++) {
        size_t e, k;
        char name[96] = "none";
        double wall = NAN;
        if (cheapest_run(s, force_levels[i], -1, &e, &k)) {
            run_name(&s->engines[e], k, name, sizeof name);
            wall = s->engines[e].levels[k].run.wall_time_s;
        }
        sx_text_printf(b, "| %g | %s | %.3g |", force_levels[i], name, wall);
        for (size_t x = 0; x < s->engine_count; x++) {
            if (cheapest_run(s, force_levels[i], (long)x, &e, &k)) {
                run_name(&s->engines[e], k, name, sizeof name);
                sx_text_printf(b, " %s (%.3g s) |", name, s->engines[e].levels[k].run.wall_time_s);
            } else {
                sx_text_printf(b, " none |");
            }
        }
        sx_text_printf(b, "\n");
    }
}

/* report.md's Engines: every run's cost and errors. */
static void md_engines_runs(const sx_compare_study *s, sx_text *b)
{
    sx_text_printf(b, "\nRuns with theta off by more than %g rad are wrong motions and "
                      "never count as reaching an accuracy.\n\n"
                      "| run | wall (s) | steps | us/step | theta err (rad) | position err (m) | "
                      "force err / peak | t_stop err (s) | motion |\n"
                      "|---|---|---|---|---|---|---|---|---|\n",
                   SX_COMPARE_WRONG_MOTION_RAD);
    for (size_t e = 0; e < s->engine_count; e++) {
        const sx_compare_engine_runs *er = &s->engines[e];
        for (size_t k = 0; k < er->count; k++) {
            const sx_compare_level *lv = &er->levels[k];
            char name[96], a[24], p[24], f[24], t[24];
            run_name(er, k, name, sizeof name);
            double us = lv->run.steps > 0 ? 1e6 * lv->run.wall_time_s / (double)lv->run.steps : NAN;
            char wall[24] = "n/a", steps[24] = "n/a", usps[24] = "n/a"; /* an external run */
            if (!isnan(lv->run.wall_time_s)) {
                snprintf(wall, sizeof wall, "%.3g", lv->run.wall_time_s);
            }
            if (lv->run.steps >= 0) {
                snprintf(steps, sizeof steps, "%ld", lv->run.steps);
            }
            if (!isnan(us)) {
                snprintf(usps, sizeof usps, "%.3g", us);
            }
            sx_text_printf(b, "| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", name, wall,
                           steps, usps,
                           fmt_e(lv->err[SX_COMPARE_Q_THETA].max_abs, a, sizeof a),
                           fmt_e(lv->err[SX_COMPARE_Q_POSITION].max_abs, p, sizeof p),
                           fmt_e(lv->err[SX_COMPARE_Q_FORCE].rel, f, sizeof f),
                           fmt_e(lv->stop_time_err, t, sizeof t),
                           wrong_motion(lv) ? "**wrong**" : "right");
        }
    }
}

/* report.md's Engines: the finest runs engine against engine. */
static void md_engines_pairs(const sx_compare_study *s, sx_text *b)
{
    if (s->pair_count > 0) {
        sx_text_printf(b, "\n### Engine against engine\n\nThe finest run of each engine "
                          "against the other's, without the reference: how closely two "
                          "engines agree bounds what the harness can validate on a mechanism "
                          "that has no analytic solution. Force relative to the larger peak "
                          "of the two; next to it each run's own error against the "
                          "reference.\n\n| pair | theta (rad) | position (m) | force (N) | "
                          "force / peak | t_stop diff (s) | A vs ref. | B vs ref. |\n"
                          "|---|---|---|---|---|---|---|---|\n");
        for (size_t k = 0; k < s->pair_count; k++) {
            const sx_compare_engine_pair *pr = &s->pairs[k];
            const sx_compare_engine_runs *ea = &s->engines[pr->a], *eb = &s->engines[pr->b];
            char na[96], nb[96], v[7][24];
            run_name(ea, ea->finest, na, sizeof na);
            run_name(eb, eb->finest, nb, sizeof nb);
            sx_text_printf(b, "| %s (B) vs %s (A) | %s | %s | %s | %s | %s | %s | %s |\n", nb,
                           na,
                           fmt_e(pr->err[SX_COMPARE_Q_THETA].max_abs, v[0], 24),
                           fmt_e(pr->err[SX_COMPARE_Q_POSITION].max_abs, v[1], 24),
                           fmt_e(pr->err[SX_COMPARE_Q_FORCE].max_abs, v[2], 24),
                           fmt_e(pr->err[SX_COMPARE_Q_FORCE].rel, v[3], 24),
                           fmt_e(pr->stop_time_diff, v[4], 24),
                           fmt_e(ea->levels[ea->finest].err[SX_COMPARE_Q_FORCE].rel, v[5], 24),
                           fmt_e(eb->levels[eb->finest].err[SX_COMPARE_Q_FORCE].rel, v[6], 24));
        }
    }
}

static void md_engines(const sx_compare_study *s, sx_text *b, int plots)
{
    sx_text_printf(b, "## Engines\n\nEvery engine's ladder against the %s reference "
                      "(work-precision.csv: one row per run; errors.csv: %s's ladder, "
                      "errors-<engine>.csv: the others', the same columns; engines.csv: engine "
                      "against engine).\n\n",
                   strcmp(s->reference.label, "linkage") == 0 ? "general IC (linkage)" : "analytic",
                   s->primary_title);
    for (size_t k = 0; k < s->skipped_count; k++) {
        sx_text_printf(b, "- skipped (cannot model this case): %s\n", s->skipped[k]);
    }
    if (s->skipped_count > 0) {
        sx_text_printf(b, "\n");
    }
    char head[4096];
    sx_compare_engines_headline(s, head, sizeof head);
    sx_text_printf(b, "In words: the %s\n\n", head);
    md_engines_cheapest(s, b);
    md_engines_runs(s, b);
    md_engines_pairs(s, b);
    if (s->external_notes != NULL) {
        sx_text_printf(b, "\n%s", s->external_notes);
    }
    if (plots) {
        sx_text_printf(b, "\n![Work-precision](plots/work-precision.png)\n\n"
                          "[SVG](plots/work-precision.svg)\n");
    }
    sx_text_printf(b, "\n");
}

/* The title, the findings, the case and the models. */
static void md_head(const sx_compare_study *s, sx_text *b, const sx_compare_findings *findings)
{
    const sx_case *c = &s->mech;
    const sx_compare_level *fin = &s->levels[s->level_count - 1];
    char drive[640];
    if (c->drive_mode == SX_DRIVE_FORCE) {
        snprintf(drive, sizeof drive, "F = %g N", c->slider_force);
    } else if (c->drive_mode == SX_DRIVE_TABLE) {
        snprintf(drive, sizeof drive, "F(t) from %s (%d rows)", c->force_table_path,
                 c->force_table_rows);
    } else {
        snprintf(drive, sizeof drive, "prescribed %s motion over T = %g s (F by inverse dynamics)",
                 sx_motion_profile_name(c->motion_profile), c->motion_time);
    }
    sx_text_printf(b, "# Cross-validation report: %s\n", c->path);
    if (findings != NULL && findings->count > 0) { /* the findings in words, on top */
        sx_text_printf(b, "\n## Findings\n\n");
        for (size_t k = 0; k < findings->count; k++) {
            sx_text_printf(b, "- **%s:** %s\n", findings->items[k].label,
                           findings->items[k].text);
        }
    }
    sx_text_printf(b, "\n");
    const int general = strcmp(s->reference.label, "linkage") == 0; /* units of their own */
    char ladder[256];
    if (fin->run.dt > 0.0) {
        snprintf(ladder, sizeof ladder, "at fixed step dt, %zu time steps from %g s to %g s",
                 s->level_count, s->levels[0].run.dt, fin->run.dt);
    } else { /* an accuracy ladder (Simbody, the general IC solver) */
        snprintf(ladder, sizeof ladder, "over %zu accuracy settings, %s to %s", s->level_count,
                 s->levels[0].run.label, fin->run.label);
    }
    sx_text_printf(b,
              "Reference: %s (%s, tolerance %g%s), "
              "t_stop = %.10g s, energy residual %.3g.\n"
              "Ladder model: **%s** %s.\n"
              "N = %d units, l = %g m, m = %g kg, %s, theta0 = %.10g rad, "
              "theta_stop = %g rad.\n\n",
              general ? "the general influence-coefficient solver of linkage/"
                      : "the analytic influence-coefficient solution",
              general ? "rk8pd" : sx_integrator_name(c->integrator), c->tolerance,
              general ? "; the closed form does not model units of their own" : "",
              s->reference.t_stop, s->reference.energy_residual,
              strcmp(s->primary, "ode") == 0   ? "ODE multibody model"
              : strcmp(s->primary, "rk4") == 0 ? "analytic EOM with RK4 (self-check)"
                                               : s->primary_title,
              ladder, c->units, c->pole_length, c->pole_mass, drive, c->theta0, c->theta_stop);
    sx_text_printf(b, "Ladder model settings at the finest dt: %s.\n\n", fin->run.settings);
    char stop[2048];
    if (*sx_compare_stop_headline(s, stop, sizeof stop)) {
        sx_text_printf(b, "Stop: %c%s\n\n", 'T', stop + 1);
    }
}

/* The verdict and its checks. */
static void md_verdict(const sx_compare_study *s, sx_text *b)
{
    const sx_compare_level *fin = &s->levels[s->level_count - 1];
    sx_text_printf(b, "## Verdict: %s\n\n", s->pass ? "PASS" : "FAIL");
    if (s->check_count == 0) {
        sx_text_printf(b, "The case file has no [tolerances] section: nothing to check.\n\n");
    } else {
        sx_text_printf(b, "Against [tolerances] of the case file, at the finest dt = %g s:\n\n"
                     "| check | measured | limit | decided by | result |\n|---|---|---|---|---|\n",
                  fin->run.dt);
        for (size_t k = 0; k < s->check_count; k++) {
            const sx_compare_check *ck = &s->checks[k];
            char v[32];
            if (isnan(ck->value)) {
                snprintf(v, sizeof v, "n/a");
            } else {
                snprintf(v, sizeof v, "%.4g", ck->value);
            }
            sx_text_printf(b, "| %s | %s | %.4g | %s | %s |\n", ck->name, v, ck->limit,
                      ck->detail, ck->pass ? "pass" : "**FAIL**");
        }
        sx_text_printf(b, "\n");
    }
}

/* The error tables (max abs, relative to peak) and the worst columns. */
static void md_errors(const sx_compare_study *s, sx_text *b)
{
    const sx_compare_level *fin = &s->levels[s->level_count - 1];
    sx_text_printf(b, "## Error table (model vs reference, max over the run)\n\n"
                 "rel = max abs error / peak magnitude of the quantity over the run. Hinge "
                 "quantities: worst x/y column of any hinge point; force: worst joint force "
                 "vector |F_model - F_ref|; drive_force: the force on K0 along +Y (in motion "
                 "mode the inverse dynamics of each model: the ODE's servo force); base_force: "
                 "the vector (base_fx, base_fy) the mechanism exerts on the base; base_moment: "
                 "base_mz about O. Full precision in errors.csv.\n\n");
    static const char *const units[SX_COMPARE_Q_COUNT] = {
        "rad", "rad/s", "rad/s^2", "m", "m/s", "m/s^2", "N", "N", "N", "N m"};
    sx_text_printf(b, "Max abs error:\n\n| dt (s) | t_stop err (s) |");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        sx_text_printf(b, " %s (%s) |", sx_compare_quantity_name((sx_compare_quantity)q), units[q]);
    }
    sx_text_printf(b, " separation (m) | energy res. | wall (s) |\n|---|---|");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        sx_text_printf(b, "---|");
    }
    sx_text_printf(b, "---|---|---|\n");
    for (size_t k = 0; k < s->level_count; k++) {
        const sx_compare_level *lv = &s->levels[k];
        sx_text_printf(b, "| %g | %.3e |", lv->run.dt, lv->stop_time_err);
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            sx_text_printf(b, " %.3e |", lv->err[q].max_abs);
        }
        sx_text_printf(b, " %.3g | %.3g | %.3f |\n", lv->run.constraint_separation,
                  lv->run.energy_residual, lv->run.wall_time_s);
    }
    sx_text_printf(b, "\nRelative to the peak magnitude over the run (the peak: ");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        if (fin->err[q].zero_ref) { /* 0 at rest: its scale from the case instead */
            sx_text_printf(b, "%s 0 in the reference, relative to its scale %.4g",
                           sx_compare_quantity_name((sx_compare_quantity)q), fin->err[q].scale);
        } else {
            sx_text_printf(b, "%s %.4g", sx_compare_quantity_name((sx_compare_quantity)q),
                           fin->err[q].peak);
        }
        sx_text_printf(b, "%s", q + 1 < SX_COMPARE_Q_COUNT ? ", " : "):\n\n| dt (s) |");
    }
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        sx_text_printf(b, " %s |", sx_compare_quantity_name((sx_compare_quantity)q));
    }
    sx_text_printf(b, "\n|---|");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        sx_text_printf(b, "---|");
    }
    sx_text_printf(b, "\n");
    for (size_t k = 0; k < s->level_count; k++) {
        const sx_compare_level *lv = &s->levels[k];
        sx_text_printf(b, "| %g |", lv->run.dt);
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            sx_text_printf(b, " %.3e |", lv->err[q].rel);
        }
        sx_text_printf(b, "\n");
    }
    sx_text_printf(b, "\nWorst columns at the finest dt:");
    for (int q = SX_COMPARE_Q_POSITION; q < SX_COMPARE_Q_COUNT; q++) {
        sx_text_printf(b, " %s: %s (t = %.4f s, theta = %.4f);",
                  sx_compare_quantity_name((sx_compare_quantity)q), fin->err[q].where,
                  fin->err[q].t, fin->err[q].theta);
    }
}

/* The observed orders (sample grid, all rows) and the ladders that stop converging. */
static void md_convergence(const sx_compare_study *s, sx_text *b)
{
    size_t nj = (size_t)s->topo->joint_count;
    sx_text_printf(b, "\n\n## Convergence\n\nObserved order p = log2(e(h)/e(h/2)) between "
                 "successive dt (convergence.csv also has every joint). On the **sample grid** "
                 "(the stop rows left out: each model places its stop row by its own event "
                 "location, the ODE model by linear interpolation between steps, so that "
                 "row's error depends on where theta_stop falls within a step; the stop rows "
                 "are tabulated below). The verdict's order_min uses this table.\n\n| dt | ");
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1) {
            sx_text_printf(b, "\nOver all rows, stop rows included:\n\n| dt | ");
        }
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            sx_text_printf(b, "%s | ", sx_compare_quantity_name((sx_compare_quantity)q));
        }
        sx_text_printf(b, "min over joints |\n|---|");
        for (int q = 0; q <= SX_COMPARE_Q_COUNT; q++) {
            sx_text_printf(b, "---|");
        }
        sx_text_printf(b, "\n");
        for (size_t k = 0; k + 1 < s->level_count; k++) {
            sx_text_printf(b, "| %g -> %g | ", s->levels[k].run.dt, s->levels[k + 1].run.dt);
            for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
                char o[32];
                sx_text_printf(b, "%s | ", order_text(s, k, q, pass == 0, o, sizeof o));
            }
            double pmin = INFINITY;
            for (size_t j = 0; j < nj; j++) { /* fmin skips the joints at rounding (NaN) */
                pmin = fmin(pmin, pass == 0 ? s->joint_order_grid[k * nj + j]
                                            : s->joint_order[k * nj + j]);
            }
            if (isinf(pmin)) {
                sx_text_printf(b, "at rounding |\n");
            } else {
                sx_text_printf(b, "%.3f |\n", pmin);
            }
        }
    }
    sx_text_printf(b, "\n\"at rounding\": the finer error is at most %g (1e3 eps) times the "
                   "quantity's scale (its peak, or, for a quantity zero in the reference, the "
                   "scale from the case), and an order from it would be noise.\n",
                   SX_COMPARE_ROUNDING);
    sx_text_printf(b, "\n### Ladders that stop converging\n\nEvery engine's main ladder, every "
                   "quantity on the sample grid: from the first rung after which the error "
                   "never falls below err(h) (h_finest / h)^%g (an accuracy ladder: below "
                   "err(h) / %g), the error has a floor (a finding; with [tolerances] "
                   "order_min, a floor in the primary's theta or force fails the check "
                   "order_floor).\n\n", SX_COMPARE_FLOOR_ORDER, SX_COMPARE_FLOOR_FACTOR);
    if (s->floor_count == 0) {
        sx_text_printf(b, "None: every error falls with the setting (or reaches rounding).\n");
    } else {
        sx_text_printf(b, "| engine | quantity | below | error floor (rel) | order from there |\n"
                          "|---|---|---|---|---|\n");
        for (size_t f = 0; f < s->floor_count; f++) {
            const sx_compare_floor *fl = &s->floors[f];
            char at[64];
            floor_setting(&s->engines[fl->engine], fl->setting, at, sizeof at);
            sx_text_printf(b, "| %s | %s | %s | %.3e | %.2f |\n", s->engines[fl->engine].title,
                           sx_compare_quantity_name((sx_compare_quantity)fl->quantity), at,
                           fl->err_floor, fl->order);
        }
    }
}

/* The stop rows' errors and the Richardson estimate. */
static void md_stop_rows(const sx_compare_study *s, sx_text *b)
{
    const sx_compare_level *fin = &s->levels[s->level_count - 1];
    sx_text_printf(b, "\nErrors at the stop rows alone (the stop instants of the two runs, "
                 "t_stop err apart):\n\n| dt | t_stop err (s) |");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        sx_text_printf(b, " %s |", sx_compare_quantity_name((sx_compare_quantity)q));
    }
    sx_text_printf(b, "\n|---|---|");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        sx_text_printf(b, "---|");
    }
    sx_text_printf(b, "\n");
    for (size_t k = 0; k < s->level_count; k++) {
        sx_text_printf(b, "| %g | %.3e |", s->levels[k].run.dt, s->levels[k].stop_time_err);
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            sx_text_printf(b, " %.3e |", s->levels[k].stop_err[q]);
        }
        sx_text_printf(b, "\n");
    }
    sx_text_printf(b, "\nRichardson estimate of the remaining error at dt = %g s on the sample "
                 "grid, from the model's own runs (|y(h) - y(2h)| / (2^p - 1), p from the three "
                 "finest runs), next to the actual error against the reference:\n\n"
                 "| quantity | estimate | actual | ratio | p used |\n|---|---|---|---|---|\n",
              fin->run.dt);
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        double act = fin->err_grid[q].max_abs;
        sx_text_printf(b, "| %s | %.3e | %.3e | %.3f | %.3f |\n",
                  sx_compare_quantity_name((sx_compare_quantity)q), s->richardson[q], act,
                  act > 0.0 ? s->richardson[q] / act : NAN, s->richardson_order[q]);
    }
}

/* The joint forces and the theta bins at the finest dt. */
static void md_joints(const sx_compare_study *s, sx_text *b)
{
    const sx_compare_level *fin = &s->levels[s->level_count - 1];
    size_t nj = (size_t)s->topo->joint_count;
    sx_text_printf(b, "\n## Joint forces at the finest dt (dt = %g s)\n\n"
                 "| joint | max abs (N) | peak (N) | rel | t (s) | theta (rad) | at stop (N) | "
                 "order (all rows) | order (grid) |\n|---|---|---|---|---|---|---|---|---|\n",
              fin->run.dt);
    for (size_t j = 0; j < nj; j++) {
        const sx_compare_joint_error *e = &s->joints[j];
        sx_text_printf(b, "| %s | %.3e | %.4g | %.3e | %.4f | %.4f | %.3e | %.3f | %.3f |\n",
                  e->joint, e->max_abs, e->peak, e->rel, e->t, e->theta, e->stop_err,
                  finest_joint_order(s, (int)j), finest_joint_order_grid(s, (int)j));
    }
    sx_text_printf(b, "\n## Errors by theta at the finest dt\n\nMax abs error within each bin of "
                 "the reference theta, and relative to the bin's own peak.\n\n"
                 "| theta (rad) | rows | theta err | omega err | delta err | accel. err | "
                 "force err (N) | force rel |\n|---|---|---|---|---|---|---|---|\n");
    for (int i = SX_COMPARE_THETA_BINS - 1; i >= 0; i--) {
        const sx_compare_theta_bin *bin = &s->bins[i];
        const sx_compare_error *ff = &fin->err[SX_COMPARE_Q_FORCE];
        double fden = ff->zero_ref ? ff->scale : bin->peak[SX_COMPARE_Q_FORCE];
        double frel = fden > 0.0 ? bin->err[SX_COMPARE_Q_FORCE] / fden : 0.0;
        sx_text_printf(b, "| %.3f-%.3f | %zu | %.3e | %.3e | %.3e | %.3e | %.3e | %.3e |\n",
                  bin->theta_lo, bin->theta_hi, bin->rows, bin->err[SX_COMPARE_Q_THETA],
                  bin->err[SX_COMPARE_Q_OMEGA], bin->err[SX_COMPARE_Q_DELTA],
                  bin->err[SX_COMPARE_Q_ACCELERATION], bin->err[SX_COMPARE_Q_FORCE], frel);
    }
}

/* The plots (links), the audit and probe sections, the files. */
static void md_plots(const sx_compare_study *s, sx_text *b, int plots, const char *plots_note)
{
    sx_text_printf(b, "\n## Plots\n\n");
    if (plots_note != NULL && *plots_note) {
        sx_text_printf(b, "%s\n\n", plots_note);
    }
    if (plots) {
        static const char *const figs[][2] = {
            {"fig5-displacement", "Paper Fig. 5: hinge displacement x, y vs t"},
            {"fig6-velocity", "Paper Fig. 6: hinge velocity vx, vy vs t"},
            {"fig7-acceleration", "Paper Fig. 7: hinge acceleration ax, ay vs t"},
            {"fig8-force", "Paper Fig. 8: constraint force fx, fy vs t"},
            {"trajectory", "theta, omega, delta vs t"},
            {"convergence", "Error vs dt (log-log) with reference slopes"},
            {"force-error-theta", "Joint force error vs theta at the finest dt"},
        };
        for (size_t k = 0; k < sizeof figs / sizeof figs[0]; k++) {
            sx_text_printf(b, "### %s\n\n![%s](plots/%s.png)\n\n[SVG](plots/%s.svg)\n\n", figs[k][1],
                      figs[k][1], figs[k][0], figs[k][0]);
        }
    }
    sx_text_printf(b, "## Paper audit\n\nEq. 35 as printed (long and short forms) against the IC "
                 "solution and the ODE model, term by term, and the section-4 claim: "
                 "[audit.md](audit.md) (not written with --no-audit).\n\n"
                 "## Force probe\n\nODE's one-step joint feedback from exact states against "
                 "the analytic hinge forces, at rest and moving, over a ladder of probe steps "
                 "and of CFM: [probe.md](probe.md) (ODE ladder only; not written with "
                 "--no-probe).\n\n");
    sx_text_printf(b, "## Files\n\n- `analytic/`, `%s-dt*/`: the runs (common result format, "
                 "summary.json), one directory per run of every engine\n- `errors.csv`, "
                 "`convergence.csv`, `joints.csv`, `theta-bins.csv`: the tables at full "
                 "precision\n- `errors-<engine>.csv`, `work-precision.csv`, `engines.csv`: "
                 "the other engines' errors, every run's cost and errors, engine against "
                 "engine\n- `errors.json`: all of them and the verdict\n\nWhole study: "
                 "%.3f s.\n",
              ladder_name(s), s->wall_time_s);
}

static void md_report(const sx_compare_study *s, sx_text *b, int plots, const char *plots_note,
                      const sx_compare_findings *findings)
{
    md_head(s, b, findings);
    md_verdict(s, b);
    md_engines(s, b, plots);
    md_errors(s, b);
    md_convergence(s, b);
    md_stop_rows(s, b);
    md_joints(s, b);
    md_plots(s, b, plots, plots_note);
}

sx_status sx_compare_tables_write(const sx_compare_study *s, const char *dir, char *err,
                                  size_t errlen)
{
    sx_text b = {0};
    csv_errors(s, &b);
    sx_status st = sx_text_write(&b, dir, "errors.csv", err, errlen);
    for (size_t e = 1; st == SX_OK && e < s->engine_count; e++) {
        char name[64];
        snprintf(name, sizeof name, "errors-%s.csv", s->engines[e].name);
        csv_errors_levels(s->engines[e].levels, s->engines[e].count, &b);
        st = sx_text_write(&b, dir, name, err, errlen);
    }
    if (st == SX_OK) {
        csv_work_precision(s, &b);
        st = sx_text_write(&b, dir, "work-precision.csv", err, errlen);
    }
    if (st == SX_OK) {
        csv_engines(s, &b);
        st = sx_text_write(&b, dir, "engines.csv", err, errlen);
    }
    if (st == SX_OK) {
        csv_convergence(s, &b);
        st = sx_text_write(&b, dir, "convergence.csv", err, errlen);
    }
    if (st == SX_OK) {
        csv_joints(s, &b);
        st = sx_text_write(&b, dir, "joints.csv", err, errlen);
    }
    if (st == SX_OK) {
        csv_bins(s, &b);
        st = sx_text_write(&b, dir, "theta-bins.csv", err, errlen);
    }
    if (st == SX_OK) {
        cJSON *o = json_study(s);
        char *text = o ? cJSON_Print(o) : NULL;
        cJSON_Delete(o);
        st = text ? sx_write_file_atomic(dir, "errors.json", text, err, errlen) : SX_ERR_NOMEM;
        free(text);
    }
    free(b.s);
    return st;
}

sx_status sx_compare_report_write(const sx_compare_study *s, const char *dir, int plots,
                                  const char *plots_note, const sx_compare_findings *findings,
                                  char *err, size_t errlen)
{
    sx_text b = {0};
    md_report(s, &b, plots, plots_note, findings);
    return sx_text_write(&b, dir, "report.md", err, errlen);
}

void sx_compare_study_print(const sx_compare_study *s, FILE *out)
{
    fprintf(out, "%-12s %10s", "dt", "t_stop_err");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        fprintf(out, " %11.11s", sx_compare_quantity_name((sx_compare_quantity)q));
    }
    fprintf(out, " %8s\n", "wall_s");
    for (size_t k = 0; k < s->level_count; k++) {
        const sx_compare_level *lv = &s->levels[k];
        fprintf(out, "%-12g %10.3e", lv->run.dt, lv->stop_time_err);
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            fprintf(out, " %11.3e", lv->err[q].rel);
        }
        fprintf(out, " %8.3f\n", lv->run.wall_time_s);
    }
    fprintf(out, "(relative to peak");
    const sx_compare_level *fin = &s->levels[s->level_count - 1];
    for (int q = 0, n = 0; q < SX_COMPARE_Q_COUNT; q++) {
        if (fin->err[q].zero_ref) { /* at rest: relative to the case's scale */
            fprintf(out, "%s%s", n++ ? ", " : "; zero in the reference, relative to its scale: ",
                    sx_compare_quantity_name((sx_compare_quantity)q));
        }
    }
    fprintf(out, ")\n");
    if (s->level_count >= 2) {
        for (int g = 0; g < 2; g++) {
            fprintf(out, "order, two finest dt, %s:", g == 0 ? "sample grid" : "all rows   ");
            for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
                size_t k = s->level_count - 2;
                if (g == 0 ? s->order_grid_rounding[k][q] : s->order_rounding[k][q]) {
                    fprintf(out, " %s at-rounding", sx_compare_quantity_name((sx_compare_quantity)q));
                } else {
                    fprintf(out, " %s %.2f", sx_compare_quantity_name((sx_compare_quantity)q),
                            g == 0 ? s->order_grid[k][q] : s->order[k][q]);
                }
            }
            fprintf(out, "\n");
        }
    }
    for (size_t k = 0; k < s->check_count; k++) {
        const sx_compare_check *c = &s->checks[k];
        if (isnan(c->value)) {
            fprintf(out, "  %-18s %12s  limit %-10.4g %-22s %s\n", c->name, "n/a", c->limit,
                    c->detail, c->pass ? "pass" : "FAIL");
        } else {
            fprintf(out, "  %-18s %12.4g  limit %-10.4g %-22s %s\n", c->name, c->value, c->limit,
                    c->detail, c->pass ? "pass" : "FAIL");
        }
    }
    if (s->engine_count > 1) { /* every engine's runs: the work-precision table */
        fprintf(out, "%-28s %10s %10s %12s %12s\n", "run", "wall_s", "steps", "theta_err",
                "force_rel");
        for (size_t e = 0; e < s->engine_count; e++) {
            const sx_compare_engine_runs *er = &s->engines[e];
            for (size_t k = 0; k < er->count; k++) {
                const sx_compare_level *lv = &er->levels[k];
                char wall[24] = "n/a", steps[24] = "n/a"; /* an external run's may be unknown */
                if (!isnan(lv->run.wall_time_s)) {
                    snprintf(wall, sizeof wall, "%.3f", lv->run.wall_time_s);
                }
                if (lv->run.steps >= 0) {
                    snprintf(steps, sizeof steps, "%ld", lv->run.steps);
                }
                fprintf(out, "%-28s %10s %10s %12.3e %12.3e%s\n", lv->run.label, wall, steps,
                        lv->err[SX_COMPARE_Q_THETA].max_abs, lv->err[SX_COMPARE_Q_FORCE].rel,
                        wrong_motion(lv) ? "  wrong motion" : "");
            }
        }
    }
    char line[2048];
    fprintf(out, "%s\n", sx_compare_verdict_line(s, line, sizeof line));
}

/* ---------------------------------------------------------------- headline */

void sx_compare_findings_add(sx_compare_findings *f, const char *label, const char *text)
{
    if (f->count < SX_COMPARE_FINDINGS_MAX) {
        sx_compare_finding *item = &f->items[f->count++];
        snprintf(item->label, sizeof item->label, "%s", label);
        snprintf(item->text, sizeof item->text, "%s", text);
    }
}

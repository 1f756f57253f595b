/* summary.c -- summary.json of a MuJoCo run, shaped like odesim's (the clearance block
 * is the caller's). */
#include "mujocosim.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>

/* summary.json's settings object, its first keys (both summaries). */
static cJSON *add_settings(cJSON *o, const sx_mujoco_options *opt, double sample_interval)
{
    cJSON *set = cJSON_AddObjectToObject(o, "settings");
    cJSON_AddStringToObject(set, "settings", sx_mujoco_settings_name(opt->settings));
    cJSON_AddStringToObject(set, "integrator", sx_mujoco_integrator_name(opt->integrator));
    cJSON_AddNumberToObject(set, "dt", opt->dt);
    cJSON_AddNumberToObject(set, "sample_interval", sample_interval);
    return set;
}

/* The tuned settings of the linkage model (linkage_model.c), the one every run builds. */
static void add_tuned_settings(cJSON *set, const sx_mujoco_options *opt)
{
    cJSON_AddStringToObject(set, "solver", "Newton");
    cJSON_AddNumberToObject(set, "tolerance", SX_MUJOCO_TOLERANCE);
    cJSON_AddNumberToObject(set, "iterations", SX_MUJOCO_ITERATIONS);
    cJSON_AddNumberToObject(set, "solref_timeconst",
                            opt->timeconst > 0.0 ? opt->timeconst
                                                 : SX_MUJOCO_LINKAGE_TIMECONST_PER_DT * opt->dt);
    cJSON_AddNumberToObject(set, "solref_dampratio", SX_MUJOCO_DAMPRATIO);
    cJSON_AddNumberToObject(set, "solimp", SX_MUJOCO_SOLIMP);
    cJSON_AddStringToObject(set, "refsafe", "disabled");
    cJSON_AddNumberToObject(set, "invweight0_scale", SX_MUJOCO_LINKAGE_INVWEIGHT_SCALE);
    cJSON_AddStringToObject(set, "convective_term", "added to the connects' efc_aref");
}

void sx_mujoco_run_warning(const sx_case *c, const sx_topology *topo, const sx_mujoco_stats *s,
                           char *buf, size_t len)
{
    buf[0] = '\0';
    const double limit = SX_MUJOCO_VIOLATION_WARN * c->pole_length;
    if (s->run.max_separation > limit) {
        snprintf(buf, len,
                 "the closure at %s is violated by %.3g m at t = %.6g s (more than %g of the "
                 "pole length): this is not the mechanism's motion",
                 topo->joints[s->run.max_separation_joint].name, s->run.max_separation,
                 s->run.max_separation_t, SX_MUJOCO_VIOLATION_WARN);
    } else if (s->warnings > 0) {
        snprintf(buf, len, "MuJoCo raised %ld warnings", s->warnings);
    }
}

cJSON *sx_mujoco_summary_json(const char *tool, const sx_case *c, const sx_topology *topo,
                              const sx_mujoco_options *opt, const sx_mujoco_stats *s,
                              const sx_result *r)
{
    cJSON *o = sx_summary_create(tool, "mujoco");
    if (o == NULL) {
        return NULL;
    }
    cJSON_AddStringToObject(o, "engine", s->version);
    sx_summary_case(o, c);
    cJSON *set = add_settings(o, opt, c->sample_interval);
    const int tuned = opt->settings == SX_MUJOCO_TUNED;
    char line[256];
    sx_mujoco_settings_line(opt, line, sizeof line);
    cJSON_AddStringToObject(set, "line", line);
    if (tuned) {
        add_tuned_settings(set, opt); /* a case's model is its linkage's */
    } else {
        cJSON_AddStringToObject(set, "solver", "MuJoCo's defaults (solref 0.02 1, solimp 0.9 "
                                               "0.95 0.001, Newton tol 1e-8, refsafe on)");
    }
    cJSON_AddStringToObject(set, "k0", c->slider_mass > 0.0
                                           ? "body on a slide joint"
                                           : "1e-9 kg body on a slide joint, its weight cancelled");
    cJSON_AddStringToObject(set, "sampling",
                            "mj_forward at each step instant t_n; linear interpolation onto the "
                            "grid; the stop row one step from the state before the crossing, refined "
                            "to theta_stop");
    sx_summary_stop(o, s->run.stop_reason, s->run.t_stop, s->run.theta_stop, s->run.omega_stop,
                    s->run.delta_stop, r->rows);
    cJSON *steps = cJSON_AddObjectToObject(o, "steps");
    cJSON_AddNumberToObject(steps, "taken", (double)s->run.steps);
    cJSON_AddNumberToObject(steps, "rows", (double)r->rows);
    cJSON_AddNumberToObject(steps, "us_per_step", s->run.us_per_step);
    cJSON_AddNumberToObject(steps, "max_solver_iterations", s->max_solver_iterations);
    cJSON *h = cJSON_AddObjectToObject(o, "checks");
    if (isfinite(s->run.energy_residual)) {
        cJSON_AddNumberToObject(h, "energy_residual", s->run.energy_residual);
    } else {
        cJSON_AddNullToObject(h, "energy_residual");
    }
    cJSON_AddNumberToObject(h, "k0_residual_max", s->run.k0_residual_max);
    cJSON_AddNumberToObject(h, "max_constraint_violation", s->run.max_separation);
    cJSON_AddStringToObject(h, "max_constraint_violation_joint",
                            topo->joints[s->run.max_separation_joint].name);
    cJSON_AddNumberToObject(h, "max_constraint_violation_t", s->run.max_separation_t);
    cJSON_AddNumberToObject(h, "mujoco_warnings", (double)s->warnings);
    sx_summary_force_peaks(o, r, topo, s->run.peak_force_joint, s->run.peak_force,
                           s->run.peak_force_t);
    cJSON *timing = cJSON_AddObjectToObject(o, "wall_time_s");
    cJSON_AddNumberToObject(timing, "solve", s->run.wall_seconds);
    cJSON *warnings = sx_summary_warnings(o, c);
    char text[256];
    sx_mujoco_run_warning(c, topo, s, text, sizeof text);
    if (text[0] != '\0') {
        cJSON_AddItemToArray(warnings, cJSON_CreateString(text));
    }
    return o;
}

cJSON *sx_mujoco_linkage_summary_json(const char *tool, const sx_linkage *L,
                                      const sx_mujoco_options *opt, const sx_mujoco_stats *s,
                                      const sx_linkage_result *r)
{
    cJSON *o = sx_summary_create(tool, "mujoco");
    if (o == NULL) {
        return NULL;
    }
    cJSON_AddStringToObject(o, "engine", s->version);
    sx_linkage_summary_add_result(o, L, r);
    cJSON *set = add_settings(o, opt, L->sample_interval);
    cJSON_AddNumberToObject(set, "t_end", L->t_end);
    char line[256];
    sx_mujoco_linkage_settings_line(opt, line, sizeof line);
    cJSON_AddStringToObject(set, "line", line);
    if (opt->settings == SX_MUJOCO_TUNED) {
        add_tuned_settings(set, opt);
    }
    cJSON_AddStringToObject(set, "model", "kinematic tree of the bodies (spanning tree of the "
                                          "joint graph), connect equalities closing the loops");
    sx_linkage_summary_stop(o, s->run.stop_reason, s->run.t_stop, r);
    cJSON *steps = cJSON_AddObjectToObject(o, "steps");
    cJSON_AddNumberToObject(steps, "taken", (double)s->run.steps);
    cJSON_AddNumberToObject(steps, "stop_steps", (double)s->stop_steps);
    cJSON_AddNumberToObject(steps, "rows", (double)r->rows);
    cJSON_AddNumberToObject(steps, "us_per_step", s->run.us_per_step);
    cJSON_AddNumberToObject(steps, "max_solver_iterations", s->max_solver_iterations);
    cJSON *h = cJSON_AddObjectToObject(o, "checks");
    if (isfinite(s->run.energy_residual)) {
        cJSON_AddNumberToObject(h, "energy_residual", s->run.energy_residual);
    } else {
        cJSON_AddNullToObject(h, "energy_residual");
    }
    cJSON_AddNumberToObject(h, "max_constraint_violation", s->run.max_separation);
    if (s->run.max_separation_joint >= 0) {
        cJSON_AddStringToObject(h, "max_constraint_violation_joint",
                                L->joints[s->run.max_separation_joint].name);
        cJSON_AddNumberToObject(h, "max_constraint_violation_t", s->run.max_separation_t);
    }
    cJSON_AddNumberToObject(h, "mujoco_warnings", (double)s->warnings);
    cJSON *timing = cJSON_AddObjectToObject(o, "wall_time_s");
    cJSON_AddNumberToObject(timing, "solve", s->run.wall_seconds);
    cJSON *warnings = cJSON_AddArrayToObject(o, "warnings");
    if (s->warnings > 0) {
        char text[64];
        snprintf(text, sizeof text, "MuJoCo raised %ld warnings", s->warnings);
        cJSON_AddItemToArray(warnings, cJSON_CreateString(text));
    }
    return o;
}

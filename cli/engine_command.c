/* engine_command.c -- the skeleton of scissor-xval ode, simbody and mujoco
 * (engine_command.h): every step of the command but the engine's own parts. */
#include "engine_command.h"

#include "mechanism.h"
#include "mechanism_linkage_scissor.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* What the progress line shows: the engine and the case (NULL) or the linkage run; shown:
 * 1 once a line is on the terminal. */
typedef struct progress_line {
    const char *engine;
    const sx_case *c;
    const sx_linkage *L;
    int shown;
} progress_line;

/* A progress line on a terminal's stderr, rewritten in place: a case in motion mode ends
 * at the profile's end T (or t_end, if earlier), otherwise at theta_stop, at the latest
 * t_end; a linkage at its [input] stop, at the latest t_end (motion mode: T). */
static void show_progress(void *ctx, double t, long steps)
{
    progress_line *p = ctx;
    const sx_case *c = p->c;
    p->shown = 1;
    if (c != NULL && c->drive_mode == SX_DRIVE_MOTION && c->motion_time <= c->t_end) {
        fprintf(stderr, "\r%s: t = %.3f s of %g s (motion_time), %ld steps", p->engine, t,
                c->motion_time, steps);
    } else {
        const sx_linkage *L = p->L;
        const double end = c != NULL                           ? c->t_end
                           : L->drive.mode == SX_DRIVE_MOTION ? fmin(L->t_end, L->drive.motion_time)
                                                               : L->t_end;
        fprintf(stderr, "\r%s: t = %.3f s of at most %g s, %ld steps", p->engine, t, end, steps);
    }
    fflush(stderr);
}

/* The progress display on when stderr is a terminal and the engine shows one. */
static void progress_on(const sx_cli_engine *e, void *self, progress_line *p)
{
    if (e->set_progress != NULL && isatty(STDERR_FILENO)) {
        e->set_progress(self, show_progress, p);
    }
}

/* The progress line cleared after a run that showed one. */
static void progress_off(const progress_line *p)
{
    if (p->shown) {
        fputs("\r\033[K", stderr);
    }
}

/* A run's failure on stderr, "PATH: what" (the path once when the message names it). */
static void run_error(const char *path, const char *err)
{
    if (strstr(err, path) != NULL) {
        fprintf(stderr, "%s\n", err);
    } else {
        fprintf(stderr, "%s: %s\n", path, err);
    }
}

/* A linkage run's files into dir: bodies.csv, points.csv, reactions.csv, input.csv, for
 * a case c (NULL: none) analytic's trajectory.csv, hinges.csv, forces.csv, and
 * summary.json last (not after a signal). */
static sx_status write_linkage(const sx_cli_engine *e, void *self, const char *dir,
                               const sx_linkage *L, const sx_case *c, const sx_linkage_result *r,
                               char *err, size_t errlen)
{
    sx_status st = sx_mkdir_p(dir, err, errlen);
    if (st == SX_OK) {
        st = sx_linkage_result_write_csv(L, r, dir, err, errlen);
    }
    if (st == SX_OK && c != NULL) {
        st = sx_linkage_scissor_write(c, L, r, dir, err, errlen);
    }
    if (st != SX_OK) {
        return st;
    }
    cJSON *summary = e->linkage_summary(self, L, r);
    if (summary == NULL) {
        snprintf(err, errlen, "summary.json: out of memory");
        return SX_ERR_NOMEM;
    }
    if (c != NULL) {
        sx_summary_case(summary, c); /* the case it was built from */
    }
    st = sx_cli_write_summary(summary, dir, err, errlen);
    cJSON_Delete(summary);
    return st;
}

/* The run of a linkage L read from path, or built from the case c (NULL: none). */
static int linkage_run(const sx_cli_engine *e, void *self, const sx_cli_common *co,
                       const char *path, const sx_linkage *L, const sx_case *c)
{
    int rc = e->check_linkage != NULL ? e->check_linkage(self, path, L) : 0;
    if (rc == 0 && !co->no_write) {
        rc = sx_cli_output_check(co, co->output);
    }
    if (rc != 0) {
        return rc;
    }
    progress_line p = {.engine = e->name, .L = L};
    progress_on(e, self, &p);
    char err[SX_ERRLEN];
    sx_linkage_result *r = NULL;
    sx_interrupt_install();
    sx_status st = e->run_linkage(self, L, &r, err, sizeof err);
    progress_off(&p);
    if (st != SX_OK) {
        run_error(path, err);
        rc = sx_status_exit_code(st);
    }
    if (rc == 0 && e->judge_linkage != NULL) {
        rc = e->judge_linkage(self, path, L);
    }
    if (rc == 0 && !co->no_write &&
        (st = write_linkage(e, self, co->output, L, c, r, err, sizeof err)) != SX_OK) {
        sx_cli_error("%s", err);
        rc = sx_status_exit_code(st);
    }
    if (rc == 0 && !co->quiet) {
        e->linkage_print(self, path, L, r, co);
    }
    if (rc == 0 && e->linkage_warnings != NULL) {
        e->linkage_warnings(self, path, L);
    }
    sx_linkage_result_destroy(r);
    return rc;
}

/* A linkage file (c NULL) or the linkage of the case c with units of their own. */
static int linkage_command(const sx_cli_engine *e, void *self, const sx_cli_common *co,
                           const char *path, const sx_case *c)
{
    char err[SX_ERRLEN];
    sx_linkage *L = NULL;
    const sx_status st = c == NULL ? sx_linkage_read(path, &L, err, sizeof err)
                                   : sx_linkage_from_case(c, &L, err, sizeof err);
    if (st != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return c == NULL ? 2 : sx_status_exit_code(st); /* an unreadable file is bad input */
    }
    const int rc = linkage_run(e, self, co, path, L, c);
    sx_linkage_destroy(L);
    return rc;
}

/* The run of a case c read from path: trajectory.csv, hinges.csv, forces.csv and
 * summary.json (with the clearance block unless co->no_clearance). */
static int case_run(const sx_cli_engine *e, void *self, const sx_cli_common *co,
                    const char *path, const sx_case *c)
{
    int rc = e->check_case(self, path, c);
    if (rc != 0) {
        return rc;
    }
    sx_topology *topo;
    sx_result *res;
    if ((rc = sx_cli_run_buffers(co, c, &topo, &res)) != 0) {
        return rc;
    }
    progress_line p = {.engine = e->name, .c = c};
    progress_on(e, self, &p);
    char err[SX_ERRLEN];
    sx_interrupt_install();
    const sx_status st = e->run_case(self, c, topo, res, err, sizeof err);
    progress_off(&p);
    if (st != SX_OK) {
        run_error(c->path, err);
        rc = sx_status_exit_code(st);
    }
    if (rc == 0 && e->judge_case != NULL) {
        rc = e->judge_case(self, path, c, topo);
    }
    if (rc == 0 && !co->no_write) {
        rc = sx_cli_write_run(co, c, topo, res, e->case_summary(self, c, topo, res));
    }
    if (rc == 0 && !co->quiet) {
        e->case_print(self, path, topo, res, co);
    }
    if (rc == 0) {
        sx_cli_case_warnings(e->name, path, c);
        if (e->case_warnings != NULL) {
            e->case_warnings(self, path, c, topo);
        }
    }
    sx_result_destroy(res);
    sx_topology_destroy(topo);
    return rc;
}

int sx_cli_engine_command(const sx_cli_engine *e, void *self, int argc, char **argv)
{
    sx_cli_common co = {.output = e->default_output};
    int rc = sx_cli_options(argc, argv, e->longopts, &co, e->option, self, e->usage);
    if (rc >= 0) {
        return rc;
    }
    const char *path = sx_cli_case_operand(argc, argv, e->name, e->usage);
    if (path == NULL) {
        return 2;
    }
    const int linkage_file = !sx_cli_is_case_file(path);
    if (e->ready != NULL && (rc = e->ready(self, linkage_file)) != 0) {
        return rc;
    }
    if (linkage_file) {
        return linkage_command(e, self, &co, path, NULL);
    }
    sx_case c;
    if ((rc = sx_cli_read_case(path, &c)) != 0) {
        return rc;
    }
    if (!sx_case_units_equal(&c, NULL, NULL)) {
        if (e->own_units_as_linkage &&
            !(e->own_units_motion_as_case && c.drive_mode == SX_DRIVE_MOTION)) {
            if (e->check_own_units != NULL && (rc = e->check_own_units(self, path, &c)) != 0) {
                return rc;
            }
            return linkage_command(e, self, &co, path, &c);
        }
        co.no_clearance = 1; /* clearance places the solids of equal units only */
    }
    return case_run(e, self, &co, path, &c);
}

void sx_cli_print_case_stop(const sx_run_stats *s, int digits)
{
    printf("  stop: %s at t = %.*g s, theta = %.*g rad, omega = %.9g rad/s\n",
           sx_stop_reason_name(s->stop_reason), digits, s->t_stop, digits, s->theta_stop,
           s->omega_stop);
}

void sx_cli_print_input_stop(sx_stop_reason reason, double t, double s, double rate, int digits)
{
    printf("  stop: %s at t = %.*g s, input = %.*g, rate = %.9g\n", sx_stop_reason_name(reason),
           digits, t, digits, s, rate);
}

void sx_cli_print_peak_force(const sx_run_stats *s, const char *joint)
{
    printf("  largest joint force: %.6g N at %s, t = %.6g s\n", s->peak_force, joint,
           s->peak_force_t);
}

void sx_cli_print_steps(const sx_run_stats *s, int with_wall, const sx_cli_common *co)
{
    printf("  %ld steps, %.3g us/step", s->steps, s->us_per_step);
    if (with_wall) {
        printf(", %.3g s", s->wall_seconds);
    }
    printf("%s%s\n", co->no_write ? "" : "; wrote ", co->no_write ? "" : co->output);
}

const char *sx_cli_linkage_counts(const sx_linkage *L, char *buf, size_t len)
{
    snprintf(buf, len, "%d moving bod%s, %d joint%s", L->body_count - 1,
             L->body_count == 2 ? "y" : "ies", L->joint_count, L->joint_count == 1 ? "" : "s");
    return buf;
}

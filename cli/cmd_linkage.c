/* cmd_linkage.c -- `scissor-xval linkage`: the general influence-coefficient solver for
 * any planar one-degree-of-freedom linkage (linkage/, docs/linkage.md). */
#include "commands.h"
#include "mechanism_linkage_scissor.h"
#include "linkage_solver.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void linkage_usage(FILE *out)
{
    fputs("usage: scissor-xval linkage LINKAGE_FILE|CASE [-o DIR] [--tolerance TOL]\n"
          "                            [--progress] [--general-files] [--no-write] [-q]\n\n"
          "Solve a planar linkage of one degree of freedom (a linkage file,\n"
          "docs/linkage.md, or a scissor case file, docs/model.md) with the general\n"
          "influence-coefficient method: position analysis by Newton on the loop equations,\n"
          "first- and second-order coefficients from the differentiated constraints, the\n"
          "equation of motion by virtual work integrated by rk8pd, every joint's reaction\n"
          "by Newton-Euler. Writes DIR/bodies.csv (pose, velocity and acceleration of every\n"
          "body's centre of mass), points.csv (every named point), reactions.csv (every\n"
          "joint: fx, fy, mz on its first member by its second, at its first point),\n"
          "input.csv (t, s, s_rate, s_accel, drive, input_force, energy) and summary.json\n"
          "(stop, steps, checks, peaks).\n\n"
          "  -o, --output DIR      output directory (default out/linkage)\n"
          "  --tolerance TOL       rk8pd absolute and relative tolerance (file: [run]\n"
          "                        tolerance, default 1e-12; the range [1e-15, 1e-3])\n"
          "  --progress            a progress line on stderr at every tenth of the run\n"
          "  --general-files       a scissor case file: also write bodies.csv, points.csv,\n"
          "                        reactions.csv and input.csv (a linkage file always does)\n"
          "  --no-write            solve but write nothing\n"
          "  -q, --quiet           no summary on stdout\n"
          "  -h, --help            this help\n\n"
          "A mechanism that is not one-degree-of-freedom is refused with its counts and\n"
          "Jacobian rank, an initial configuration that cannot be assembled with the joint\n"
          "left open; a singular configuration during the run stops it (t, input, rank).\n"
          "A scissor case file (one with [mechanism]) is built as its linkage (poles a_t,\n"
          "b_t, slide block K0; units of their own from [unit.T] sections) and writes\n"
          "analytic's trajectory.csv, hinges.csv and forces.csv (the same columns;\n"
          "trajectory.csv with theta_2..theta_N, omega_2..omega_N when the units differ) and\n"
          "summary.json; the general files only with --general-files (they hold the same\n"
          "motion and forces by body and joint, twice the bytes; without the option\n"
          "those of an earlier run in DIR are removed, so that DIR holds one run).\n\n"
          "Exit status: 0 success, 1 numerical or output failure (a singular configuration\n"
          "included), 2 bad input, 130 interrupted (SIGINT/SIGTERM; no output file is left\n"
          "half-written).\n",
          out);
}

/* A scissor case: its linkage (sx_linkage_from_case) in *L, the case in *c (allocated);
 * 0, or 2 with the message printed. */
static int read_case_linkage(const char *path, sx_case **c, sx_linkage **L)
{
    *c = malloc(sizeof **c); /* ~160 KB with its force table and unit sections */
    if (*c == NULL) {
        sx_cli_error("linkage: out of memory");
        return 1;
    }
    int code = sx_cli_read_case(path, *c);
    char err[SX_ERRLEN];
    if (code == 0) {
        sx_status st = sx_linkage_from_case(*c, L, err, sizeof err);
        if (st != SX_OK) {
            fprintf(stderr, "%s\n", err);
            code = sx_status_exit_code(st);
        }
    }
    if (code != 0) {
        free(*c);
        *c = NULL;
    }
    return code;
}

/* A scissor case's run without --general-files: the general CSVs of an earlier run in
 * dir go (they would not be this run's). */
static sx_status remove_general_files(const char *dir, char *err, size_t errlen)
{
    static const char *const names[] = {"bodies.csv", "points.csv", "reactions.csv", "input.csv"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, names[k]);
        if (remove(path) != 0 && errno != ENOENT) {
            snprintf(err, errlen, "%.900s: cannot remove an earlier run's file: %s", path,
                     strerror(errno));
            return SX_ERR_IO;
        }
    }
    return SX_OK;
}

/* A singular solve of a scissor case with units of their own: err (its "input = "
 * theta_1) gets the unit whose triangle closes flat there. */
static void flat_unit_hint(const sx_case *c, char *err, size_t errlen)
{
    const char *at = strstr(err, "input = ");
    if (at != NULL && !sx_case_units_equal(c, NULL, NULL)) {
        /* units of their own: name the unit whose triangle closes flat there */
        double angle = NAN;
        const int unit = sx_scissor_flattest_unit(c, strtod(at + 8, NULL), &angle);
        const size_t n = strlen(err);
        if (isnan(angle)) {
            snprintf(err + n, errlen - n,
                     "; [unit.%d]: unit %d's triangle closes flat here: the chain cannot close "
                     "beyond this theta_1 (docs/model.md)",
                     unit, unit);
        } else {
            snprintf(err + n, errlen - n,
                     "; [unit.%d]: unit %d stands nearest to flat, at theta_%d = %.9g rad "
                     "(docs/model.md)",
                     unit, unit, unit, angle);
        }
    }
}

/* A scissor case's files only (no --general-files): each row mapped onto the scissor
 * result as the run records it (sx_linkage_scissor_sink_row), the run keeping no bodies and
 * points beyond the row's own: the memory of one result, not of two. */
typedef struct scissor_stream {
    sx_topology *topo;
    sx_result *out;
    sx_linkage_scissor_sink sink;
} scissor_stream;

static void stream_free(scissor_stream *s)
{
    sx_linkage_scissor_sink_free(&s->sink);
    sx_result_destroy(s->out);
    sx_topology_destroy(s->topo);
}

static sx_status stream_setup(scissor_stream *s, const sx_case *c, const sx_linkage *L,
                              sx_linkage_options *opt, char *err, size_t errlen)
{
    s->topo = sx_topology_create(c->units);
    s->out = s->topo != NULL ? sx_result_create(s->topo) : NULL;
    if (s->out == NULL) {
        snprintf(err, errlen, "linkage: out of memory");
        return SX_ERR_NOMEM;
    }
    opt->row_sink = sx_linkage_scissor_sink_row;
    opt->sink_ctx = &s->sink;
    opt->last_kinematics = 1;
    return sx_linkage_scissor_sink_init(&s->sink, c, s->topo, L, s->out, err, errlen);
}

/* The files of a run into dir: a scissor case's three files (the streamed rows', or
 * mapped from res), the general CSVs (a linkage file, or --general-files), summary.json
 * last (not written after a signal) with a case's echo. */
static sx_status write_outputs(const sx_case *c, const sx_linkage *L, const sx_linkage_result *res,
                               const sx_linkage_stats *stats, const scissor_stream *stream,
                               int general_files, const char *dir, char *err, size_t errlen)
{
    sx_status st = SX_OK;
    if (stream->out != NULL) { /* the rows mapped as they came */
        st = sx_result_write(stream->out, stream->topo, dir, err, errlen);
    } else if (c != NULL) {
        st = sx_linkage_scissor_write(c, L, res, dir, err, errlen);
    }
    if (st == SX_OK && c != NULL && !general_files) {
        st = remove_general_files(dir, err, errlen);
    }
    if (st != SX_OK || c == NULL) {
        return st != SX_OK ? st : sx_linkage_result_write(L, res, stats, dir, err, errlen);
    }
    if (general_files) {
        st = sx_linkage_result_write_csv(L, res, dir, err, errlen);
    }
    cJSON *summary = st == SX_OK ? sx_linkage_summary_json(L, res, stats) : NULL;
    if (st == SX_OK && summary == NULL) {
        snprintf(err, errlen, "summary.json: out of memory");
        st = SX_ERR_NOMEM;
    }
    if (st == SX_OK) {
        sx_summary_case(summary, c); /* the case's echo, as analytic's and the engines' */
        st = sx_cli_write_summary(summary, dir, err, errlen);
    }
    cJSON_Delete(summary);
    return st;
}

/* The solve in lines on stdout (without -q). */
static void linkage_print(const sx_linkage *L, const char *path, const sx_linkage_result *res,
                          const sx_linkage_stats *stats, int no_write, const char *dir)
{
    const size_t last = res->rows - 1;
    printf("linkage %s (%d moving bod%s, %d joint%s): stopped at %s\n",
           L->name[0] ? L->name : path, L->body_count - 1, L->body_count == 2 ? "y" : "ies",
           L->joint_count, L->joint_count == 1 ? "" : "s", sx_stop_reason_name(stats->stop_reason));
    printf("  t_stop = %.12g s, input = %.12g, rate = %.12g\n", stats->t_stop,
           res->input[3 * last], res->input[3 * last + 1] + 0.0);
    printf("  constraint rank %d, %d degree(s) of freedom%s\n", stats->constraint_rank,
           stats->degrees_of_freedom,
           stats->redundant ? "; redundant joints: minimum-norm reactions" : "");
    printf("  energy residual %.3g (scale %.3g J), constraint residual %.3g m\n",
           stats->energy_residual, stats->energy_scale, stats->max_constraint_residual);
    printf("  %ld steps (%ld rejected), %ld evaluations, %ld Newton iterations\n",
           stats->steps, stats->rejected, stats->evaluations, stats->newton_iterations);
    printf("  %zu rows, solve %.3f ms%s%s\n", res->rows, 1e3 * stats->wall_seconds,
           no_write ? "" : ", written to ", no_write ? "" : dir);
}

int sx_cmd_linkage(int argc, char **argv)
{
    enum { OPT_TOLERANCE = SX_CLI_OPT_OWN, OPT_PROGRESS, OPT_GENERAL_FILES };
    static const struct option longopts[] = {
        SX_CLI_COMMON_LONGOPTS,
        SX_CLI_NO_WRITE_LONGOPT,
        {"tolerance", required_argument, NULL, OPT_TOLERANCE},
        {"progress", no_argument, NULL, OPT_PROGRESS},
        {"general-files", no_argument, NULL, OPT_GENERAL_FILES},
        {NULL, 0, NULL, 0}};
    sx_cli_common co = {.output = "out/linkage"};
    double tolerance = NAN;
    int progress = 0, general_files = 0, ch;
    optind = 1;
    while ((ch = sx_cli_next_option(argc, argv, SX_CLI_COMMON_SHORTOPTS, longopts, &co)) != -1) {
        switch (ch) {
        case OPT_TOLERANCE:
            if (!sx_cli_parse_positive("--tolerance", optarg, &tolerance))
                return 2;
            if (!(tolerance >= 1e-15 && tolerance <= 1e-3)) {
                sx_cli_error("--tolerance: expected a tolerance in [1e-15, 1e-3], got '%s'",
                             optarg);
                return 2;
            }
            break;
        case OPT_PROGRESS: progress = 1; break;
        case OPT_GENERAL_FILES:
            general_files = 1;
            break;
        default: return sx_cli_usage_exit(ch, linkage_usage);
        }
    }
    if (optind != argc - 1) {
        sx_cli_error("linkage: expected exactly one LINKAGE_FILE or CASE");
        linkage_usage(stderr);
        return 2;
    }
    const char *path = argv[optind];
    char err[SX_ERRLEN];
    sx_linkage *L = NULL;
    sx_case *c = NULL; /* a scissor case file's case */
    sx_status st = SX_OK;
    if (sx_cli_is_case_file(path)) {
        const int rc = read_case_linkage(path, &c, &L);
        if (rc != 0) {
            return rc;
        }
    } else if ((st = sx_linkage_read(path, &L, err, sizeof err)) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 2; /* a file that cannot be read is bad input too */
    }
    int code = 0;
    if (!co.no_write && (code = sx_cli_output_check(&co, co.output)) != 0) {
        sx_linkage_destroy(L);
        free(c);
        return code;
    }
    sx_linkage_options opt = sx_linkage_options_default();
    opt.tolerance = tolerance;
    opt.progress = progress;
    scissor_stream stream = {0};
    if (c != NULL && !general_files && !co.no_write) {
        st = stream_setup(&stream, c, L, &opt, err, sizeof err);
    }
    opt.last_kinematics |= co.no_write; /* no file wants every row's bodies and points */
    sx_linkage_result *res = NULL;
    sx_linkage_stats stats;
    memset(&stats, 0, sizeof stats);
    sx_interrupt_install();
    if (st == SX_OK) {
        st = sx_linkage_solve(L, &opt, &res, &stats, err, sizeof err);
    }
    if (st == SX_ERR_SINGULAR && c != NULL) {
        flat_unit_hint(c, err, sizeof err);
    }
    if (st != SX_OK) {
        fprintf(stderr, "%s\n", err);
        code = sx_status_exit_code(st);
    }
    if (code == 0 && !co.no_write) {
        st = write_outputs(c, L, res, &stats, &stream, general_files, co.output, err, sizeof err);
        if (st != SX_OK) {
            sx_cli_error("%s", err);
            code = sx_status_exit_code(st);
        }
    }
    if (code == 0 && !co.quiet) {
        linkage_print(L, path, res, &stats, co.no_write, co.output);
    }
    sx_linkage_result_destroy(res);
    stream_free(&stream);
    sx_linkage_destroy(L);
    free(c);
    return code;
}

/* cmd_sweep.c -- `scissor-xval sweep` and `scissor-xval merge`. */
#include "commands.h"
#include "sweep.h"

#include <getopt.h>
#include <stdlib.h>
#include <string.h>

static void sweep_usage(FILE *out)
{
    fputs("usage: scissor-xval sweep SPEC [-o DIR] [--jobs J] [--shard K/M] [-q]\n\n"
          "Run every case of a sweep file (a base case and the keys to vary; see README)\n"
          "and append one JSON line per case to DIR/results.jsonl. An interrupted sweep\n"
          "resumes where it stopped when run again with the same DIR.\n\n"
          "  -o, --output DIR   output directory (default out/sweep)\n"
          "  -j, --jobs J       worker processes on this machine (default 1)\n"
          "  --shard K/M        run only the cases i with i mod M == K-1 (K = 1..M): one\n"
          "                     slice of a sweep spread over a cluster; join the slices\n"
          "                     with 'scissor-xval merge'\n"
          "  -q, --quiet        no progress line (it is shown only on a terminal)\n"
          "  -h, --help         this help\n\n"
          "Exit status: 0 all cases of the shard done, 1 failure, 2 bad input, 130 interrupted.\n",
          out);
}

static int parse_shard(const char *text, int *k, int *m)
{
    char *end = NULL;
    long a = strtol(text, &end, 10);
    if (end == text || *end != '/') {
        return 0;
    }
    const char *rest = end + 1;
    long b = strtol(rest, &end, 10);
    if (end == rest || *end != '\0' || b < 1 || b > 1000000 || a < 1 || a > b) {
        return 0;
    }
    *k = (int)a;
    *m = (int)b;
    return 1;
}

int sx_cmd_sweep(int argc, char **argv)
{
    static const struct option longopts[] = {SX_CLI_COMMON_LONGOPTS,
                                             {"jobs", required_argument, NULL, 'j'},
                                             {"shard", required_argument, NULL, 's'},
                                             {NULL, 0, NULL, 0}};
    sx_cli_common co = {.output = "out/sweep"};
    sx_sweep_options opt = {1, 1, 1, 1};
    int ch;
    optind = 1;
    while ((ch = sx_cli_next_option(argc, argv, "j:" SX_CLI_COMMON_SHORTOPTS, longopts, &co)) != -1) {
        switch (ch) {
        case 'j': {
            char *end = NULL;
            long j = strtol(optarg, &end, 10);
            if (end == optarg || *end != '\0' || j < 1 || j > 256) {
                sx_cli_error("--jobs: expected a number of processes from 1 to 256, got '%s'",
                             optarg);
                return 2;
            }
            opt.jobs = (int)j;
            break;
        }
        case 's':
            if (!parse_shard(optarg, &opt.shard, &opt.shards)) {
                sx_cli_error("--shard: expected K/M with 1 <= K <= M, got '%s'", optarg);
                return 2;
            }
            break;
        case 'h':
            sweep_usage(stdout);
            return 0;
        default:
            sweep_usage(stderr);
            return 2;
        }
    }
    if (optind != argc - 1) {
        sx_cli_error("sweep: expected exactly one SPEC file");
        sweep_usage(stderr);
        return 2;
    }
    const char *outdir = co.output;
    opt.progress = !co.quiet;
    char err[SX_ERRLEN];
    sx_sweep *s = NULL;
    sx_status st = sx_sweep_read(argv[optind], &s, err, sizeof err);
    if (st != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    int rc = sx_cli_output_ready(outdir);
    if (rc != 0) {
        sx_sweep_destroy(s);
        return rc;
    }
    sx_interrupt_install();
    long done = 0, shard_total = 0;
    st = sx_sweep_run(s, &opt, outdir, &done, &shard_total, err, sizeof err);
    if (st != SX_OK) {
        sx_cli_error("%s", err);
    } else if (opt.progress) {
        printf("sweep %s: shard %d/%d, %ld of %ld cases done (%ld in the whole sweep), "
               "results in %s/results.jsonl\n",
               s->id, opt.shard, opt.shards, done, shard_total, s->total, outdir);
    }
    sx_sweep_destroy(s);
    return sx_status_exit_code(st);
}

static void merge_usage(FILE *out)
{
    fputs("usage: scissor-xval merge INPUT... [-o DIR] [-q]\n\n"
          "Join the results of one sweep (result directories or results.jsonl files of any\n"
          "jobs and shards) into DIR/sweep.csv and DIR/sweep.md, one row per case in index\n"
          "order: the same table as a single-machine run.\n\n"
          "  -o, --output DIR   output directory (default out/sweep)\n"
          "  -q, --quiet        nothing on stdout\n"
          "  -h, --help         this help\n\n"
          "Exit status: 0 complete, 1 cases missing (the table is written), 2 bad input.\n",
          out);
}

int sx_cmd_merge(int argc, char **argv)
{
    static const struct option longopts[] = {SX_CLI_COMMON_LONGOPTS, {NULL, 0, NULL, 0}};
    sx_cli_common co = {.output = "out/sweep"};
    int ch;
    optind = 1;
    while ((ch = sx_cli_next_option(argc, argv, SX_CLI_COMMON_SHORTOPTS, longopts, &co)) != -1) {
        switch (ch) {
        case 'h':
            merge_usage(stdout);
            return 0;
        default:
            merge_usage(stderr);
            return 2;
        }
    }
    const char *outdir = co.output;
    if (optind >= argc) {
        sx_cli_error("merge: expected at least one INPUT");
        merge_usage(stderr);
        return 2;
    }
    char err[SX_ERRLEN];
    long rows = 0, missing = 0;
    sx_status st = sx_sweep_merge((const char *const *)(argv + optind), argc - optind, outdir,
                                  &rows, &missing, err, sizeof err);
    if (st != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return sx_status_exit_code(st);
    }
    if (!co.quiet) {
        printf("merge: %ld cases into %s/sweep.csv and sweep.md", rows, outdir);
        if (missing > 0) {
            printf(", %ld MISSING", missing);
        }
        printf("\n");
    }
    if (missing > 0) {
        sx_cli_error("%ld cases of the sweep are missing; run the missing shards", missing);
        return 1;
    }
    return 0;
}

/* test_result_read.c -- sx_result_read tells bad input (exit 2) from a failed read
 * (exit 1): a directory in place of a CSV and a chain longer than a case may describe
 * are bad input; a read that fails (EIO: /proc/self/mem at offset 0) is an I/O error. */
#include "mechanism.h"
#include "sx_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char dir[] = "/tmp/sx_test_result_read.XXXXXX";

static void path_of(char *buf, size_t len, const char *name)
{
    snprintf(buf, len, "%s/%s", dir, name);
}

static void write_text(const char *name, const char *text)
{
    char p[256];
    path_of(p, sizeof p, name);
    FILE *f = fopen(p, "w");
    if (f == NULL) {
        perror(p);
        exit(1);
    }
    fputs(text, f);
    fclose(f);
}

/* A header of 1 + 6 (3 N + 2) columns and one row of zeros: N units' hinges. */
static void write_hinges(int units)
{
    char p[256];
    path_of(p, sizeof p, "hinges.csv");
    FILE *f = fopen(p, "w");
    const int cols = 1 + 6 * (3 * units + 2);
    for (int c = 0; c < cols; c++) {
        fprintf(f, c ? ",c%d" : "t", c);
    }
    fputc('\n', f);
    for (int c = 0; c < cols; c++) {
        fputs(c ? ",0" : "0", f);
    }
    fputc('\n', f);
    fclose(f);
}

static sx_status read_dir(char *err, size_t errlen)
{
    sx_result *r = NULL;
    sx_topology *topo = NULL;
    const sx_status st = sx_result_read(dir, &r, &topo, err, errlen);
    sx_result_destroy(r);
    sx_topology_destroy(topo);
    return st;
}

int main(void)
{
    if (mkdtemp(dir) == NULL) {
        perror("mkdtemp");
        return 1;
    }
    char err[SX_ERRLEN], p[256];
    write_text("trajectory.csv", "t,theta,omega,delta,drive_force\n0,3,0,0,-40\n");
    write_text("forces.csv", "t\n0\n");

    /* more units than a case file may have: refused from the header, bad input */
    write_hinges(SX_UNITS_MAX + 1);
    sx_status st = read_dir(err, sizeof err);
    sx_test_true(st == SX_ERR_INPUT && sx_status_exit_code(st) == 2 &&
                     strstr(err, "at most 4096") != NULL,
                 "4097 units refused as bad input: status %d, '%s'", (int)st, err);
    write_hinges(1);

    /* a directory in place of trajectory.csv: bad input, said so */
    path_of(p, sizeof p, "trajectory.csv");
    unlink(p);
    mkdir(p, 0755);
    st = read_dir(err, sizeof err);
    sx_test_true(st == SX_ERR_INPUT && strstr(err, "is a directory") != NULL,
                 "a directory named trajectory.csv: status %d, '%s'", (int)st, err);
    rmdir(p);

    /* a read that fails: an I/O error (exit 1), not bad input */
    sx_test_true(symlink("/proc/self/mem", p) == 0, "symlink to /proc/self/mem");
    st = read_dir(err, sizeof err);
    sx_test_true(st == SX_ERR_IO && sx_status_exit_code(st) == 1 &&
                     strstr(err, "read failed") != NULL,
                 "a failed read is an I/O error: status %d, '%s'", (int)st, err);
    unlink(p);

    const char *names[] = {"hinges.csv", "forces.csv"};
    for (int i = 0; i < 2; i++) {
        path_of(p, sizeof p, names[i]);
        unlink(p);
    }
    rmdir(dir);
    return sx_test_summary("test_result_read");
}

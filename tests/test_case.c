/* test_case.c -- the case-file reader: a valid file reads back exactly, and every
 * class of bad input gets SX_ERR_INPUT with "FILE:LINE: key: ..." on the right line. */
#include "mechanism.h"
#include "sx_test.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *const valid_lines[] = {
    "; comment",              /* 1 */
    "[mechanism]",            /* 2 */
    "units = 4",              /* 3 */
    "pole_length = 0.5",      /* 4 */
    "pole_radius = 0.002",    /* 5 */
    "pole_mass = 1.0",        /* 6 */
    "slider_mass = 0.0",      /* 7 */
    "[load]",                 /* 8 */
    "slider_force = -40",     /* 9 */
    "[initial]",              /* 10 */
    "theta = 3.0",            /* 11 */
    "omega = 0",              /* 12 */
    "[run]",                  /* 13 */
    "theta_stop = 0.1",       /* 14 */
    "t_end = 5",              /* 15 */
};
#define VALID_COUNT (int)(sizeof valid_lines / sizeof valid_lines[0])

static char path[256];

/* Write the valid file with line `replace` (1-based) replaced by `text` (NULL: drop it),
 * and `extra` appended (may be NULL). */
static void write_case(int replace, const char *text, const char *extra)
{
    FILE *f = fopen(path, "w");
    for (int i = 1; i <= VALID_COUNT; i++) {
        if (i == replace) {
            if (text != NULL) {
                fprintf(f, "%s\n", text);
            }
        } else {
            fprintf(f, "%s\n", valid_lines[i - 1]);
        }
    }
    if (extra != NULL) {
        fputs(extra, f);
    }
    fclose(f);
}

static void expect_error(int replace, const char *text, const char *extra, int line,
                         const char *key, const char *what)
{
    write_case(replace, text, extra);
    sx_case c;
    char err[SX_ERRLEN] = "";
    sx_status st = sx_case_read(path, &c, err, sizeof err);
    char prefix[512];
    snprintf(prefix, sizeof prefix, "%s:%d: %s", path, line, key);
    sx_test_true(st == SX_ERR_INPUT, "'%s': status %d, expected bad input", text ? text : "(dropped)", st);
    sx_test_true(strncmp(err, prefix, strlen(prefix)) == 0, "'%s': message '%s' starts with '%s'",
                 text ? text : "(dropped)", err, prefix);
    sx_test_true(strstr(err, what) != NULL, "'%s': message '%s' says '%s'", text ? text : "(dropped)",
                 err, what);
    sx_test_true(strchr(err, '\n') == NULL, "one-line message");
}

int main(void)
{
    snprintf(path, sizeof path, "/tmp/sx-test-case-%d.ini", (int)getpid());
    /* valid file, indented keys allowed */
    write_case(3, "   units = 4", NULL);
    sx_case c;
    char err[SX_ERRLEN] = "";
    sx_test_true(sx_case_read(path, &c, err, sizeof err) == SX_OK, "valid case reads: %s", err);
    sx_test_true(c.units == 4, "units");
    sx_test_abs(c.pole_length, 0.5, 0, "pole_length");
    sx_test_abs(c.slider_force, -40.0, 0, "slider_force");
    sx_test_abs(c.sample_interval, 0.001, 0, "default sample_interval");
    sx_test_abs(c.tolerance, 1e-12, 0, "default tolerance");
    sx_test_rel(sx_case_pole_inertia(&c), 1.0 * (0.25 / 12 + 0.000004 / 4), 1e-15, "pole inertia");
    /* density instead of mass: m = rho pi r^2 l */
    write_case(6, "pole_density = 7800", NULL);
    sx_test_true(sx_case_read(path, &c, err, sizeof err) == SX_OK, "density case reads: %s", err);
    sx_test_rel(c.pole_mass, 7800 * 3.14159265358979323846 * 0.002 * 0.002 * 0.5, 1e-15,
                "mass from density");

    expect_error(3, "unitz = 4", NULL, 3, "unitz", "unknown key");
    expect_error(0, NULL, "[mechanism]\nunits = 5\n", 17, "units", "duplicated");
    expect_error(3, NULL, NULL, 2, "units", "missing");
    expect_error(9, NULL, NULL, 8, "slider_force", "missing");
    expect_error(3, "units = four", NULL, 3, "units", "integer");
    expect_error(4, "pole_length = 0.5m", NULL, 4, "pole_length", "number");
    expect_error(4, "pole_length = nan", NULL, 4, "pole_length", "finite");
    expect_error(4, "pole_length = inf", NULL, 4, "pole_length", "finite");
    expect_error(4, "pole_length = 1e400", NULL, 4, "pole_length", "finite");
    expect_error(4, "pole_length =", NULL, 4, "pole_length", "number");
    expect_error(3, "units = 0", NULL, 3, "units", "from 1");
    expect_error(4, "pole_length = 0", NULL, 4, "pole_length", "> 0");
    expect_error(5, "pole_radius = -1", NULL, 5, "pole_radius", "> 0");
    expect_error(5, "pole_radius = 0.25", NULL, 5, "pole_radius", "2*pole_radius");
    expect_error(6, "pole_mass = 0", NULL, 6, "pole_mass", "> 0");
    expect_error(6, NULL, NULL, 2, "pole_mass", "exactly one");
    expect_error(7, "pole_density = 7800", NULL, 7, "pole_density", "exactly one");
    expect_error(7, "slider_mass = -0.1", NULL, 7, "slider_mass", ">= 0");
    expect_error(11, "theta = 0", NULL, 11, "theta", "(0, pi)");
    expect_error(11, "theta = 3.2", NULL, 11, "theta", "(0, pi)");
    expect_error(14, "theta_stop = 3.0", NULL, 14, "theta_stop", "different");
    expect_error(14, "theta_stop = -0.1", NULL, 14, "theta_stop", "(0, pi)");
    expect_error(15, "t_end = 0", NULL, 15, "t_end", "> 0");
    expect_error(0, NULL, "sample_interval = 0\n", 16, "sample_interval", "> 0");
    expect_error(0, NULL, "integrator = euler\n", 16, "integrator", "rk8pd or rk4");
    expect_error(0, NULL, "[rnu]\nt_end = 1\n", 17, "[rnu]", "unknown section");
    expect_error(1, "units = 4", NULL, 1, "units", "outside any section");
    expect_error(13, "[run", NULL, 13, "syntax", "expected");
    char longline[400];
    memset(longline, 'x', sizeof longline);
    longline[sizeof longline - 1] = '\0';
    expect_error(1, longline, NULL, 1, "line longer", "characters");

    /* the value echoed as typed, not as %.17g of the double */
    expect_error(4, "pole_length = -0.1", NULL, 4, "pole_length", "got -0.1");
    expect_error(11, "theta = 3.2000", NULL, 11, "theta", "got 3.2000");
    expect_error(5, "pole_radius = 0.3", NULL, 5, "pole_radius", "(0.5 m), got 0.3");
    expect_error(14, "theta_stop = 3.0e0", NULL, 14, "theta_stop", "[initial] theta (3.0)");
    /* sx_case_validate (no text): the shortest text of the number */
    write_case(0, NULL, NULL);
    sx_test_true(sx_case_read(path, &c, err, sizeof err) == SX_OK, "valid case reads: %s", err);
    c.slider_mass = -0.1;
    sx_test_true(sx_case_validate(&c, err, sizeof err) == SX_ERR_INPUT, "validate refuses");
    sx_test_true(strstr(err, "slider_mass: expected a mass >= 0 kg, got -0.1") != NULL &&
                     strstr(err, "-0.10000000000000001") == NULL,
                 "validate message '%s' shows -0.1", err);

    /* "did you mean" for a misspelled key or section; none for a far-off name */
    expect_error(4, "pole_lenght = 0.5", NULL, 4, "pole_lenght", "did you mean pole_length?");
    expect_error(15, "t_ned = 5", NULL, 15, "t_ned", "did you mean t_end?");
    expect_error(7, "theta_stpo = 0.1", NULL, 7, "theta_stpo", "did you mean [run] theta_stop?");
    expect_error(2, "[mechansim]", NULL, 3, "[mechansim]", "did you mean [mechanism]?");
    write_case(3, "colour = 4", NULL);
    sx_case_read(path, &c, err, sizeof err);
    sx_test_true(strstr(err, "colour: unknown key in [mechanism]") != NULL &&
                     strstr(err, "did you mean") == NULL,
                 "no suggestion for a far-off key: '%s'", err);
    /* a known key in the wrong section, and a deleted section header */
    expect_error(10, NULL, NULL, 10, "theta",
                 "belongs in [initial] (is the [initial] header missing?)");
    expect_error(0, NULL, "slider_force = 1\n", 16, "slider_force", "it belongs in [load]");
    /* a whole section missing: the required key names the section */
    {
        write_case(8, NULL, NULL);
        FILE *f = fopen(path, "w");
        for (int i = 1; i <= VALID_COUNT; i++) {
            if (i != 8 && i != 9) {
                fprintf(f, "%s\n", valid_lines[i - 1]);
            }
        }
        fclose(f);
        sx_test_true(sx_case_read(path, &c, err, sizeof err) == SX_ERR_INPUT, "no [load]");
        sx_test_true(strstr(err, "slider_force: missing; this key is required and the section "
                                 "[load] is missing") != NULL,
                     "missing section message '%s'", err);
    }

    /* an empty file, or one of comments and blank lines only, says so */
    const char *const empties[] = {"", "\n\n", "; nothing here\n  \n# nor here\n"};
    for (size_t i = 0; i < sizeof empties / sizeof empties[0]; i++) {
        FILE *f = fopen(path, "w");
        fputs(empties[i], f);
        fclose(f);
        sx_status st = sx_case_read(path, &c, err, sizeof err);
        char want[300];
        snprintf(want, sizeof want, "%s: empty file", path);
        sx_test_true(st == SX_ERR_INPUT && strncmp(err, want, strlen(want)) == 0,
                     "empty file %zu: status %d, message '%s'", i, st, err);
    }
    sx_test_true(sx_case_parse_text("mem.ini", "", 0, &c, err, sizeof err) == SX_ERR_INPUT &&
                     strncmp(err, "mem.ini: empty file", 19) == 0,
                 "empty text: '%s'", err);

    /* a missing file is an I/O error naming the file, with no line number */
    sx_test_true(sx_case_read("/nonexistent/case.ini", &c, err, sizeof err) == SX_ERR_IO,
                 "missing file");
    sx_test_true(strcmp(err, "/nonexistent/case.ini: cannot open case file: No such file or "
                             "directory") == 0,
                 "missing file message '%s'", err);
    /* a directory as the case file */
    char dir[300];
    snprintf(dir, sizeof dir, "%s.d", path);
    sx_test_true(mkdir(dir, 0700) == 0, "mkdir %s", dir);
    sx_test_true(sx_case_read(dir, &c, err, sizeof err) == SX_ERR_IO, "directory refused");
    char want[400];
    snprintf(want, sizeof want, "%s: is a directory; expected a case file", dir);
    sx_test_true(strncmp(err, want, strlen(want)) == 0, "directory message '%s'", err);
    rmdir(dir);
    unlink(path);
    return sx_test_summary("test_case");
}

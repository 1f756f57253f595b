/* test_linkage_read.c -- the linkage file reader (mechanism/linkage_read.c): a four-bar
 * read back with its counts, names and values; each kind of mistake refused with one
 * line "NAME:LINE: key: ..." that echoes the value and suggests the name meant. */
#include "mechanism_linkage.h"
#include "sx_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char base[] =
    "[linkage]\n"                                   /* 1 */
    "name = fb\n"                                   /* 2 */
    "gravity_y = -9.81\n"                           /* 3 */
    "[ground]\n"                                    /* 4 */
    "point.O = 0 0\n"                               /* 5 */
    "point.D = 2 0\n"                               /* 6 */
    "[body crank]\n"                                /* 7 */
    "mass = 1\n"                                    /* 8 */
    "inertia = 0.0833\n"                            /* 9 */
    "com = 0.5 0\n"                                 /* 10 */
    "pose = 0 0 1\n"                                /* 11 */
    "point.O = 0 0\n"                               /* 12 */
    "point.A = 1 0\n"                               /* 13 */
    "[joint O]\n"                                   /* 14 */
    "type = revolute\n"                             /* 15 */
    "first = crank.O\n"                             /* 16 */
    "second = ground.O\n"                           /* 17 */
    "[input]\n"                                     /* 18 */
    "joint = O\n"                                   /* 19 */
    "value = 1\n"                                   /* 20 */
    "[load push]\n"                                 /* 21 */
    "type = force\n"                                /* 22 */
    "at = crank.A\n"                                /* 23 */
    "force = 0, -3\n"                               /* 24 */
    "[run]\n"                                       /* 25 */
    "t_end = 1\n";                                  /* 26 */

/* base with `from` replaced by `to` (first occurrence), parsed; the message in err. */
static sx_status variant(const char *from, const char *to, char *err, size_t errlen)
{
    char text[4096];
    const char *at = strstr(base, from);
    if (at == NULL) {
        snprintf(err, errlen, "test bug: '%s' not in the base text", from);
        return SX_ERR_NUMERIC;
    }
    snprintf(text, sizeof text, "%.*s%s%s", (int)(at - base), base, to, at + strlen(from));
    sx_linkage *L = NULL;
    sx_status st = sx_linkage_parse_text("t.ini", text, strlen(text), &L, err, errlen);
    sx_linkage_destroy(L);
    return st;
}

static void refused(const char *from, const char *to, const char *expected)
{
    char err[SX_ERRLEN] = "";
    sx_status st = variant(from, to, err, sizeof err);
    sx_test_true(st == SX_ERR_INPUT, "'%s' -> '%s' refused (status %d)", from, to, (int)st);
    sx_test_true(strstr(err, expected) != NULL, "'%s' -> '%s': message '%s' has '%s'", from, to,
                 err, expected);
    sx_test_true(strchr(err, '\n') == NULL, "one line: %s", err);
}

int main(void)
{
    char err[SX_ERRLEN] = "";
    sx_linkage *L = NULL;
    sx_status st = sx_linkage_parse_text("t.ini", base, strlen(base), &L, err, sizeof err);
    sx_test_true(st == SX_OK && L != NULL, "base reads: %s", err);
    if (L != NULL) {
        sx_test_true(strcmp(L->name, "fb") == 0, "name");
        sx_test_true(L->body_count == 2 && L->point_count == 4 && L->joint_count == 1 &&
                         L->load_count == 1, "counts");
        sx_test_rel(L->gravity[1], -9.81, 0.0, "gravity_y");
        sx_test_rel(L->bodies[1].pose[2], 1.0, 0.0, "pose phi");
        sx_test_true(L->bodies[1].pose_given, "pose given");
        sx_test_true(L->input.kind == SX_INPUT_JOINT_ANGLE && L->input.index == 0, "input");
        sx_test_true(isnan(L->input.stop), "no stop");
        sx_test_rel(L->loads[0].value[1], -3.0, 0.0, "force fy (comma separated)");
        sx_test_true(L->loads[0].point[0] == sx_linkage_find_point(L, 1, "A"), "force at crank.A");
        sx_test_rel(L->sample_interval, 0.001, 0.0, "sample_interval default");
        sx_test_rel(L->tolerance, 1e-12, 0.0, "tolerance default");
    }
    sx_linkage_destroy(L);

    refused("mass = 1", "mas = 1", "t.ini:8: mas: unknown key in [body crank]; did you mean mass?");
    refused("[body crank]", "[bdy crank]", "t.ini:7: [bdy crank]: unknown section; did you mean [body NAME]?");
    refused("first = crank.O", "first = crnk.O", "t.ini:16: first: no body 'crnk'; did you mean crank?");
    refused("first = crank.O", "first = crank.X", "t.ini:16: first: body 'crank' has no point 'X' (its points: O, A)");
    refused("first = crank.O", "first = crankO", "t.ini:16: first: expected BODY.POINT");
    refused("mass = 1", "mass = abc", "t.ini:8: mass: expected a mass >= 0 kg, got 'abc'");
    refused("mass = 1", "mass = -1", "t.ini:8: mass: expected a mass >= 0 kg, got '-1'");
    refused("type = revolute", "type = revolut", "t.ini:15: type: expected revolute, prismatic or fixed, got 'revolut'");
    refused("value = 1\n", "", "t.ini:18: value: missing in [input]");
    refused("joint = O\n", "joint = P\n", "t.ini:19: joint: no joint 'P'");
    refused("t_end = 1", "t_end = 0", "t.ini:26: t_end: expected a time > 0 s, got '0'");
    refused("t_end = 1", "t_end = 1\nt_end = 2", "t.ini:27: t_end: duplicated key (first given on line 26)");
    refused("[run]", "[joint O]", "t.ini:25: [joint O]: section given twice (first on line 14)");
    refused("at = crank.A", "body = crank", "t.ini:23: body: not a key of a force load");
    refused("gravity_y = -9.81", "t_end = 3", "t.ini:3: t_end: unknown key in [linkage]; it belongs in [run]");
    refused("com = 0.5 0", "com = 0.5", "t.ini:10: com: expected the centre of mass x y");
    refused("[input]", "[input main]", "t.ini:18: [input main]: [input] takes no name");
    st = sx_linkage_parse_text("e.ini", "", 0, &L, err, sizeof err);
    sx_test_true(st == SX_ERR_INPUT && L == NULL && strstr(err, "e.ini: empty file") != NULL,
                 "empty: %s", err);
    st = sx_linkage_read("/nonexistent/x.ini", &L, err, sizeof err);
    sx_test_true(st == SX_ERR_IO && strstr(err, "cannot open") != NULL, "missing file: %s", err);
    return sx_test_summary("test_linkage_read");
}

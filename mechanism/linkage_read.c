/* linkage_read.c -- read a linkage file (docs/linkage.md) into an sx_linkage.
 *
 * Two passes: the INI reader (sx_ini_parse, libinih) collects every section and key with
 * its line, checking the section kinds and key names as they come (unknown ones refused
 * with "did you mean"); then the sections are built in the order ground and bodies,
 * joints, input, drive, loads, so that a joint may name a body defined after it. Every
 * message is one line "FILE:LINE: key: what was expected", the value echoed as typed. */
#include "mechanism_linkage.h"
#include "mechanism_internal.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum section_kind { SEC_LINKAGE, SEC_GROUND, SEC_BODY, SEC_JOINT, SEC_INPUT, SEC_DRIVE, SEC_LOAD,
                    SEC_RUN, SEC_KINDS };

typedef struct kind_spec {
    const char *name;
    int named;               /* 1: [kind NAME] */
    int points;              /* 1: takes point.P keys */
    const char *const *keys; /* NULL-terminated */
} kind_spec;

static const char *const linkage_keys[] = {"name", "gravity_x", "gravity_y", NULL};
static const char *const ground_keys[] = {NULL};
static const char *const body_keys[] = {"mass", "inertia", "com", "pose", NULL};
static const char *const joint_keys[] = {"type", "first", "second", "axis", "keep_angle", "angle",
                                         NULL};
static const char *const input_keys[] = {"joint", "body", "value", "rate", "stop", NULL};
static const char *const drive_keys[] = {"mode", "at", "direction", "joint", "body", "magnitude",
                                         "table", "profile", "motion_time", NULL};
static const char *const load_keys[] = {"type", "at", "force", "body", "torque", "joint", "first",
                                        "second", "stiffness", "free_angle", "rest_length",
                                        "damping", NULL};
static const char *const run_keys[] = {"t_end", "sample_interval", "tolerance", NULL};

static const kind_spec kinds[SEC_KINDS] = {
    [SEC_LINKAGE] = {"linkage", 0, 0, linkage_keys}, [SEC_GROUND] = {"ground", 0, 1, ground_keys},
    [SEC_BODY] = {"body", 1, 1, body_keys},          [SEC_JOINT] = {"joint", 1, 0, joint_keys},
    [SEC_INPUT] = {"input", 0, 0, input_keys},       [SEC_DRIVE] = {"drive", 0, 0, drive_keys},
    [SEC_LOAD] = {"load", 1, 0, load_keys},          [SEC_RUN] = {"run", 0, 0, run_keys},
};

typedef struct entry {
    int section; /* index into sections */
    char key[48];
    char value[200];
    int line;
} entry;

typedef struct section {
    int kind;
    char name[SX_LINK_NAMELEN];
    int line;
    int first, count; /* its entries (contiguous: the INI reader gives them in order) */
} section;

typedef struct reader {
    const char *path;
    char *err;
    size_t errlen;
    int error;
    section *sections;
    int section_count, section_cap;
    entry *entries;
    int entry_count, entry_cap;
    int current; /* section of the keys being read, -1 before any */
    sx_linkage *L;
} reader;

static void fail_at(reader *r, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void fail_at(reader *r, int line, const char *fmt, ...)
{
    if (r->error)
        return;
    r->error = 1;
    int n = snprintf(r->err, r->errlen, "%s:%d: ", r->path, line);
    if (n < 0 || (size_t)n >= r->errlen)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->err + n, r->errlen - (size_t)n, fmt, ap);
    va_end(ap);
}

/* ---------------------------------------------------------------- names */

static int key_known(const kind_spec *k, const char *key)
{
    if (k->points && strncmp(key, "point.", 6) == 0)
        return 1;
    for (int i = 0; k->keys[i]; i++)
        if (strcmp(k->keys[i], key) == 0)
            return 1;
    return 0;
}

/* ---------------------------------------------------------------- pass 1: collect */

static void on_section(void *user, const char *text, int line)
{
    reader *r = user;
    if (r->error)
        return;
    char kind[32] = "", name[64] = "";
    int fields = sscanf(text, "%31s %63s", kind, name);
    char rest[8] = "";
    if (fields == 2 && sscanf(text, "%*s %*s %7s", rest) == 1) {
        fail_at(r, line, "[%s]: expected [KIND] or [KIND NAME], a name without blanks", text);
        return;
    }
    int k = -1;
    for (int i = 0; i < SEC_KINDS; i++)
        if (strcmp(kinds[i].name, kind) == 0)
            k = i;
    if (k < 0) {
        for (int i = 0; i < SEC_KINDS && k < 0; i++)
            if (sx_name_is_typo(kind, kinds[i].name)) {
                fail_at(r, line, "[%s]: unknown section; did you mean [%s%s]?", text, kinds[i].name,
                        kinds[i].named ? " NAME" : "");
                return;
            }
        fail_at(r, line, "[%s]: unknown section; expected linkage, ground, body NAME, joint NAME, "
                "input, drive, load NAME or run", text);
        return;
    }
    if (kinds[k].named && fields < 2) {
        fail_at(r, line, "[%s]: expected a name: [%s NAME]", text, kind);
        return;
    }
    if (!kinds[k].named && fields == 2) {
        fail_at(r, line, "[%s]: [%s] takes no name", text, kind);
        return;
    }
    if (strlen(name) >= SX_LINK_NAMELEN) {
        fail_at(r, line, "[%s]: name longer than %d characters", text, SX_LINK_NAMELEN - 1);
        return;
    }
    if (kinds[k].named && (strcmp(name, "ground") == 0 && k == SEC_BODY)) {
        fail_at(r, line, "[%s]: 'ground' is the fixed frame's name; use [ground] for its points",
                text);
        return;
    }
    for (int i = 0; i < r->section_count; i++)
        if (r->sections[i].kind == k && strcmp(r->sections[i].name, name) == 0) {
            fail_at(r, line, "[%s]: section given twice (first on line %d)", text,
                    r->sections[i].line);
            return;
        }
    if (r->section_count == r->section_cap) {
        int cap = r->section_cap ? 2 * r->section_cap : 16;
        section *p = realloc(r->sections, (size_t)cap * sizeof *p);
        if (p == NULL) {
            fail_at(r, line, "out of memory");
            return;
        }
        r->sections = p;
        r->section_cap = cap;
    }
    section *s = &r->sections[r->section_count];
    s->kind = k;
    memcpy(s->name, name, strlen(name) + 1); /* shorter than SX_LINK_NAMELEN: checked above */
    s->line = line;
    s->first = r->entry_count;
    s->count = 0;
    r->current = r->section_count++;
}

static int on_key(void *user, const char *sec, const char *key, const char *value, int line)
{
    reader *r = user;
    (void)sec;
    if (r->error)
        return 1;
    if (r->current < 0) {
        fail_at(r, line, "%s: key outside any section; expected a [section] first", key);
        return 1;
    }
    section *s = &r->sections[r->current];
    const kind_spec *k = &kinds[s->kind];
    if (!key_known(k, key)) {
        const char *near = NULL;
        for (int i = 0; k->keys[i] && !near; i++)
            if (sx_name_is_typo(key, k->keys[i]))
                near = k->keys[i];
        if (near == NULL && k->points && sx_name_is_typo(key, "point"))
            near = "point.NAME";
        if (near != NULL) {
            fail_at(r, line, "%s: unknown key in [%s%s%s]; did you mean %s?", key, k->name,
                    k->named ? " " : "", s->name, near);
        } else {
            const char *home = NULL;
            for (int i = 0; i < SEC_KINDS && !home; i++)
                if (key_known(&kinds[i], key))
                    home = kinds[i].name;
            if (home != NULL)
                fail_at(r, line, "%s: unknown key in [%s%s%s]; it belongs in [%s]", key, k->name,
                        k->named ? " " : "", s->name, home);
            else
                fail_at(r, line, "%s: unknown key in [%s%s%s]", key, k->name, k->named ? " " : "",
                        s->name);
        }
        return 1;
    }
    for (int i = s->first; i < s->first + s->count; i++)
        if (strcmp(r->entries[i].key, key) == 0) {
            fail_at(r, line, "%s: duplicated key (first given on line %d)", key, r->entries[i].line);
            return 1;
        }
    if (strlen(key) >= sizeof r->entries[0].key || strlen(value) >= sizeof r->entries[0].value) {
        fail_at(r, line, "%s: key or value too long", key);
        return 1;
    }
    if (r->entry_count == r->entry_cap) {
        int cap = r->entry_cap ? 2 * r->entry_cap : 64;
        entry *p = realloc(r->entries, (size_t)cap * sizeof *p);
        if (p == NULL) {
            fail_at(r, line, "out of memory");
            return 1;
        }
        r->entries = p;
        r->entry_cap = cap;
    }
    entry *e = &r->entries[r->entry_count++];
    e->section = r->current;
    snprintf(e->key, sizeof e->key, "%s", key);
    snprintf(e->value, sizeof e->value, "%s", value);
    e->line = line;
    s->count++;
    return 0;
}

/* ---------------------------------------------------------------- pass 2: values */

static const entry *find(const reader *r, const section *s, const char *key)
{
    for (int i = s->first; i < s->first + s->count; i++)
        if (strcmp(r->entries[i].key, key) == 0)
            return &r->entries[i];
    return NULL;
}

static const char *label(const section *s, char buf[80])
{
    snprintf(buf, 80, "[%s%s%s]", kinds[s->kind].name, s->name[0] ? " " : "", s->name);
    return buf;
}

/* A required key, else an error at the section's header. */
static const entry *need(reader *r, const section *s, const char *key, const char *what)
{
    const entry *e = find(r, s, key);
    char buf[80];
    if (e == NULL)
        fail_at(r, s->line, "%s: missing in %s; expected %s", key, label(s, buf), what);
    return e;
}

/* Up to n numbers separated by blanks or commas; returns how many were read (-1: junk). */
static int parse_numbers(const char *text, double *out, int n)
{
    int count = 0;
    const char *p = text;
    while (*p) {
        while (*p == ' ' || *p == '\t' || *p == ',')
            p++;
        if (!*p)
            break;
        if (count == n)
            return -1;
        char *end = NULL;
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(v))
            return -1;
        if (*end && *end != ' ' && *end != '\t' && *end != ',')
            return -1;
        out[count++] = v;
        p = end;
    }
    return count;
}

static int number(reader *r, const entry *e, double *out, const char *what)
{
    if (e == NULL)
        return 0;
    if (parse_numbers(e->value, out, 1) != 1) {
        fail_at(r, e->line, "%s: expected %s, got '%s'", e->key, what, e->value);
        return 0;
    }
    return 1;
}

static int vector(reader *r, const entry *e, double *out, int n, const char *what)
{
    if (e == NULL)
        return 0;
    if (parse_numbers(e->value, out, n) != n) {
        fail_at(r, e->line, "%s: expected %s, got '%s'", e->key, what, e->value);
        return 0;
    }
    return 1;
}

/* An optional number with a default and a range check (lo <= v, strict when strict). */
static void optional(reader *r, const section *s, const char *key, double *out, double def,
                     double lo, int strict, const char *what)
{
    const entry *e = find(r, s, key);
    *out = def;
    if (e == NULL || !number(r, e, out, what))
        return;
    if (*out < lo || (strict && *out == lo))
        fail_at(r, e->line, "%s: expected %s, got '%s'", key, what, e->value);
}

static int choice(reader *r, const entry *e, const char *const *names, int count,
                  const char *expected)
{
    for (int i = 0; i < count; i++)
        if (strcmp(e->value, names[i]) == 0)
            return i;
    fail_at(r, e->line, "%s: expected %s, got '%s'", e->key, expected, e->value);
    return -1;
}

/* A body by name ("ground" is body 0), with "did you mean". */
static int body_ref(reader *r, const entry *e, const char *name)
{
    int b = sx_linkage_find_body(r->L, name);
    if (b >= 0)
        return b;
    for (int k = 0; k < r->L->body_count; k++)
        if (sx_name_is_typo(name, r->L->bodies[k].name)) {
            fail_at(r, e->line, "%s: no body '%s'; did you mean %s?", e->key, name,
                    r->L->bodies[k].name);
            return -1;
        }
    fail_at(r, e->line, "%s: no body '%s'; expected the name of a [body NAME] or ground", e->key,
            name);
    return -1;
}

/* "BODY.POINT" -> point index. */
static int point_ref(reader *r, const entry *e)
{
    if (e == NULL)
        return -1;
    const char *dot = strrchr(e->value, '.');
    if (dot == NULL || dot == e->value || !dot[1]) {
        fail_at(r, e->line, "%s: expected BODY.POINT (e.g. crank.A, ground.O), got '%s'", e->key,
                e->value);
        return -1;
    }
    char body[SX_LINK_NAMELEN * 2];
    snprintf(body, sizeof body, "%.*s", (int)(dot - e->value), e->value);
    const int b = body_ref(r, e, body);
    if (b < 0)
        return -1;
    int p = sx_linkage_find_point(r->L, b, dot + 1);
    if (p >= 0)
        return p;
    char names[256] = "";
    size_t used = 0;
    for (int k = 0; k < r->L->point_count; k++) {
        if (r->L->points[k].body != b)
            continue;
        if (sx_name_is_typo(dot + 1, r->L->points[k].name)) {
            fail_at(r, e->line, "%s: body '%s' has no point '%s'; did you mean %s.%s?", e->key, body,
                    dot + 1, body, r->L->points[k].name);
            return -1;
        }
        int n = snprintf(names + used, sizeof names - used, "%s%s", used ? ", " : "",
                         r->L->points[k].name);
        if (n > 0 && used + (size_t)n < sizeof names)
            used += (size_t)n;
    }
    fail_at(r, e->line, "%s: body '%s' has no point '%s' (its points: %s)", e->key, body, dot + 1,
            used ? names : "none");
    return -1;
}

static int joint_ref(reader *r, const entry *e)
{
    int j = sx_linkage_find_joint(r->L, e->value);
    if (j >= 0)
        return j;
    for (int k = 0; k < r->L->joint_count; k++)
        if (sx_name_is_typo(e->value, r->L->joints[k].name)) {
            fail_at(r, e->line, "%s: no joint '%s'; did you mean %s?", e->key, e->value,
                    r->L->joints[k].name);
            return -1;
        }
    fail_at(r, e->line, "%s: no joint '%s'; expected the name of a [joint NAME]", e->key, e->value);
    return -1;
}

/* A direction: any nonzero vector, normalised. */
static int direction(reader *r, const entry *e, double out[2])
{
    if (!vector(r, e, out, 2, "a direction x y (not both 0)"))
        return 0;
    const double n = hypot(out[0], out[1]);
    if (!(n > 0.0)) {
        fail_at(r, e->line, "%s: expected a direction x y (not both 0), got '%s'", e->key, e->value);
        return 0;
    }
    out[0] /= n;
    out[1] /= n;
    return 1;
}

static void points_of(reader *r, const section *s, int body)
{
    for (int i = s->first; i < s->first + s->count && !r->error; i++) {
        const entry *e = &r->entries[i];
        if (strncmp(e->key, "point.", 6) != 0)
            continue;
        const char *name = e->key + 6;
        if (!*name || strlen(name) >= SX_LINK_NAMELEN || strchr(name, '.')) {
            fail_at(r, e->line, "%s: expected point.NAME, a name of 1 to %d characters without '.'",
                    e->key, SX_LINK_NAMELEN - 1);
            return;
        }
        double xy[2];
        if (!vector(r, e, xy, 2, "a point x y in the body frame (m)"))
            return;
        if (sx_linkage_add_point(r->L, body, name, xy[0], xy[1]) < 0)
            fail_at(r, e->line, "%s: too many points (at most %d)", e->key, SX_LINK_ITEMS_MAX);
    }
}

static void build_body(reader *r, const section *s)
{
    double mass = 0, inertia = 0, com[2] = {0, 0};
    const entry *e = need(r, s, "mass", "a mass >= 0 kg");
    if (number(r, e, &mass, "a mass >= 0 kg") && mass < 0)
        fail_at(r, e->line, "mass: expected a mass >= 0 kg, got '%s'", e->value);
    e = need(r, s, "inertia", "a moment of inertia >= 0 kg m^2 about the centre of mass");
    if (number(r, e, &inertia, "a moment of inertia >= 0 kg m^2") && inertia < 0)
        fail_at(r, e->line, "inertia: expected a moment of inertia >= 0 kg m^2, got '%s'", e->value);
    if ((e = find(r, s, "com")) != NULL)
        vector(r, e, com, 2, "the centre of mass x y in the body frame (m)");
    if (r->error)
        return;
    int b = sx_linkage_add_body(r->L, s->name, mass, inertia, com[0], com[1]);
    if (b < 0) {
        fail_at(r, s->line, "too many bodies (at most %d)", SX_LINK_BODIES_MAX - 1);
        return;
    }
    if ((e = find(r, s, "pose")) != NULL &&
        vector(r, e, r->L->bodies[b].pose, 3, "the initial pose x y phi (m, m, rad)"))
        r->L->bodies[b].pose_given = 1;
    points_of(r, s, b);
}

static void build_joint(reader *r, const section *s)
{
    static const char *const types[] = {"revolute", "prismatic", "fixed"};
    const entry *te = need(r, s, "type", "revolute, prismatic or fixed");
    if (te == NULL)
        return;
    int type = choice(r, te, types, 3, "revolute, prismatic or fixed");
    int p0 = point_ref(r, need(r, s, "first", "BODY.POINT of the first member"));
    int p1 = r->error ? -1 : point_ref(r, need(r, s, "second", "BODY.POINT of the second member"));
    if (r->error)
        return;
    if (r->L->points[p0].body == r->L->points[p1].body) {
        fail_at(r, find(r, s, "second")->line, "second: joins body '%s' to itself; expected a "
                "point of another body", r->L->bodies[r->L->points[p0].body].name);
        return;
    }
    const entry *ax = find(r, s, "axis"), *ka = find(r, s, "keep_angle"), *an = find(r, s, "angle");
    double axis[2] = {1, 0};
    if (type == SX_LINK_PRISMATIC) {
        if (!direction(r, need(r, s, "axis", "the slide direction x y in the second member's frame"),
                       axis))
            return;
    } else if (ax != NULL) {
        fail_at(r, ax->line, "axis: only a prismatic joint has an axis (this one is %s)",
                types[type]);
        return;
    }
    int keep = 1;
    if (ka != NULL) {
        static const char *const yn[] = {"no", "yes", "false", "true", "0", "1"};
        int v = choice(r, ka, yn, 6, "yes or no");
        if (v < 0)
            return;
        keep = v % 2;
        if (type != SX_LINK_PRISMATIC) {
            fail_at(r, ka->line, "keep_angle: only a prismatic joint takes it (this one is %s)",
                    types[type]);
            return;
        }
    }
    int k = type == SX_LINK_PRISMATIC ? sx_linkage_add_prismatic(r->L, s->name, p0, p1, axis[0],
                                                                 axis[1], keep)
            : sx_linkage_add_revolute(r->L, s->name, p0, p1);
    if (k < 0) {
        fail_at(r, s->line, "too many joints (at most %d)", SX_LINK_ITEMS_MAX);
        return;
    }
    r->L->joints[k].type = (sx_link_joint_type)type;
    if (an != NULL) {
        if (type == SX_LINK_REVOLUTE || (type == SX_LINK_PRISMATIC && !keep)) {
            fail_at(r, an->line, "angle: only a fixed joint or a prismatic one with keep_angle "
                    "holds an angle");
            return;
        }
        number(r, an, &r->L->joints[k].angle, "the held angle phi(first) - phi(second) in rad");
    }
}

static void build_input(reader *r, const section *s)
{
    sx_link_input *in = &r->L->input;
    const entry *j = find(r, s, "joint"), *b = find(r, s, "body");
    if ((j == NULL) == (b == NULL)) {
        fail_at(r, j && b ? b->line : s->line, "%s: expected exactly one of joint = NAME or body "
                "= NAME", j && b ? "body" : "joint");
        return;
    }
    if (j != NULL) {
        int k = joint_ref(r, j);
        if (k < 0)
            return;
        if (r->L->joints[k].type == SX_LINK_FIXED) {
            fail_at(r, j->line, "joint: '%s' is a fixed joint; expected a revolute (angle) or "
                    "prismatic (slide) joint", j->value);
            return;
        }
        in->kind = r->L->joints[k].type == SX_LINK_REVOLUTE ? SX_INPUT_JOINT_ANGLE
                                                            : SX_INPUT_JOINT_SLIDE;
        in->index = k;
    } else {
        int k = body_ref(r, b, b->value);
        if (k < 0)
            return;
        if (k == SX_LINK_GROUND) {
            fail_at(r, b->line, "body: expected a moving body, got the ground");
            return;
        }
        in->kind = SX_INPUT_BODY_ANGLE;
        in->index = k;
    }
    number(r, need(r, s, "value", "the input's value at t = 0 (rad or m)"), &in->value,
           "the input's value at t = 0 (rad or m)");
    optional(r, s, "rate", &in->rate, 0.0, -INFINITY, 0, "a finite rate (rad/s or m/s)");
    const entry *st = find(r, s, "stop");
    in->stop = NAN;
    if (st != NULL && number(r, st, &in->stop, "the input value where the run stops") &&
        in->stop == in->value)
        fail_at(r, st->line, "stop: expected a value different from value (%s)",
                find(r, s, "value")->value);
}

/* The force table t,F through the case reader's rules (sx_force_table_read), its path
 * relative to the linkage file's folder. */
static void read_table(reader *r, const entry *e)
{
    sx_case *c = calloc(1, sizeof *c);
    if (c == NULL) {
        fail_at(r, e->line, "table: out of memory");
        return;
    }
    const char *slash = strrchr(r->path, '/');
    if (e->value[0] != '/' && slash != NULL)
        snprintf(c->force_table_path, sizeof c->force_table_path, "%.*s/%s",
                 (int)(slash - r->path), r->path, e->value);
    else
        snprintf(c->force_table_path, sizeof c->force_table_path, "%s", e->value);
    struct stat info;
    char inner[SX_ERRLEN];
    if (stat(c->force_table_path, &info) == 0 && !S_ISREG(info.st_mode)) {
        fail_at(r, e->line, "table: '%s' is not a regular file; expected a CSV file t,F", e->value);
    } else {
        sx_status st = sx_force_table_read(c, inner, sizeof inner);
        if (st == SX_ERR_IO)
            fail_at(r, e->line, "table: %s", inner);
        else if (st != SX_OK && !r->error) {
            r->error = 1;
            snprintf(r->err, r->errlen, "%s", inner);
        }
    }
    sx_link_drive *d = &r->L->drive;
    if (!r->error) {
        d->table_rows = c->force_table_rows;
        d->table_t = malloc((size_t)d->table_rows * sizeof *d->table_t);
        d->table_f = malloc((size_t)d->table_rows * sizeof *d->table_f);
        if (!d->table_t || !d->table_f) {
            fail_at(r, e->line, "table: out of memory");
        } else {
            memcpy(d->table_t, c->force_table_t, (size_t)d->table_rows * sizeof(double));
            memcpy(d->table_f, c->force_table_f, (size_t)d->table_rows * sizeof(double));
            snprintf(d->table_path, sizeof d->table_path, "%s", c->force_table_path);
        }
    }
    free(c);
}

static void build_drive(reader *r, const section *s)
{
    sx_link_drive *d = &r->L->drive;
    const entry *e;
    d->mode = SX_DRIVE_FORCE;
    if ((e = find(r, s, "mode")) != NULL) {
        static const char *const modes[] = {"force", "table", "motion"};
        int v = choice(r, e, modes, 3, "force, table or motion");
        d->mode = v >= 0 ? (sx_drive_mode)v : d->mode;
    }
    const entry *at = find(r, s, "at"), *j = find(r, s, "joint"), *b = find(r, s, "body");
    if ((at != NULL) + (j != NULL) + (b != NULL) != 1) {
        fail_at(r, s->line, "drive: expected exactly one of at = BODY.POINT (with direction), "
                "joint = NAME or body = NAME");
        return;
    }
    if (at != NULL) {
        d->site = SX_DRIVE_SITE_POINT;
        d->point = point_ref(r, at);
        if (!r->error)
            direction(r, need(r, s, "direction", "the force's direction x y (fixed frame)"),
                      d->direction);
    } else if (j != NULL) {
        d->site = SX_DRIVE_SITE_JOINT;
        d->joint = joint_ref(r, j);
        if (!r->error && r->L->joints[d->joint].type == SX_LINK_FIXED)
            fail_at(r, j->line, "joint: '%s' is fixed; expected a revolute or prismatic joint",
                    j->value);
    } else {
        d->site = SX_DRIVE_SITE_BODY;
        d->body = body_ref(r, b, b->value);
        if (d->body == SX_LINK_GROUND)
            fail_at(r, b->line, "body: expected a moving body, got the ground");
    }
    if (r->error)
        return;
    if (d->mode == SX_DRIVE_FORCE) {
        number(r, need(r, s, "magnitude", "the drive's force (N) or torque (N m)"), &d->magnitude,
               "the drive's force (N) or torque (N m)");
    } else if (d->mode == SX_DRIVE_TABLE) {
        if ((e = need(r, s, "table", "a CSV file t,F")) != NULL)
            read_table(r, e);
    } else {
        if ((e = find(r, s, "profile")) != NULL) {
            static const char *const profiles[] = {"cycloidal", "quintic"};
            int v = choice(r, e, profiles, 2, "cycloidal or quintic");
            d->profile = v >= 0 ? (sx_motion_profile)v : d->profile;
        }
        optional(r, s, "motion_time", &d->motion_time, NAN, 0.0, 1, "a time > 0 s");
        if (!r->error && isnan(d->motion_time))
            need(r, s, "motion_time", "the time T > 0 s of the profile (mode = motion)");
        if (!r->error && isnan(r->L->input.stop))
            fail_at(r, s->line, "mode: motion needs [input] stop, the value the profile ends at");
    }
    static const char *const mode_keys[3][3] = {{"magnitude", NULL, NULL}, {"table", NULL, NULL},
                                               {"profile", "motion_time", NULL}};
    static const char *const all[] = {"magnitude", "table", "profile", "motion_time"};
    for (int k = 0; k < 4 && !r->error; k++) {
        const entry *x = find(r, s, all[k]);
        int ok = 0;
        for (int m = 0; m < 3 && mode_keys[d->mode][m]; m++)
            ok |= strcmp(mode_keys[d->mode][m], all[k]) == 0;
        if (x != NULL && !ok)
            fail_at(r, x->line, "%s: not a key of mode = %s", all[k], sx_drive_mode_name(d->mode));
    }
    if (!r->error && at == NULL && (e = find(r, s, "direction")) != NULL)
        fail_at(r, e->line, "direction: only a drive at = BODY.POINT takes a direction");
}

static void build_load(reader *r, const section *s)
{
    static const char *const types[] = {"force", "torque", "torsion", "spring"};
    /* the keys of each type besides "type" */
    static const char *const type_keys[4][5] = {
        {"at", "force", NULL},
        {"body", "torque", NULL},
        {"joint", "stiffness", "free_angle", "damping", NULL},
        {"first", "second", "stiffness", "rest_length", "damping"}};
    const entry *te = need(r, s, "type", "force, torque, torsion or spring");
    if (te == NULL)
        return;
    int type = choice(r, te, types, 4, "force, torque, torsion or spring");
    if (type < 0)
        return;
    for (int i = s->first; i < s->first + s->count; i++) {
        const entry *e = &r->entries[i];
        int ok = strcmp(e->key, "type") == 0;
        for (int k = 0; k < 5 && type_keys[type][k]; k++)
            ok |= strcmp(e->key, type_keys[type][k]) == 0;
        if (!ok) {
            fail_at(r, e->line, "%s: not a key of a %s load (its keys: type, %s%s%s%s%s%s%s%s%s)",
                    e->key, types[type], type_keys[type][0],
                    type_keys[type][1] ? ", " : "", type_keys[type][1] ? type_keys[type][1] : "",
                    type_keys[type][2] ? ", " : "", type_keys[type][2] ? type_keys[type][2] : "",
                    type_keys[type][3] ? ", " : "", type_keys[type][3] ? type_keys[type][3] : "",
                    type_keys[type][4] ? ", " : "", type_keys[type][4] ? type_keys[type][4] : "");
            return;
        }
    }
    sx_link_load ld;
    memset(&ld, 0, sizeof ld);
    snprintf(ld.name, sizeof ld.name, "%s", s->name);
    ld.type = (sx_link_load_type)type;
    ld.point[0] = ld.point[1] = ld.body = ld.joint = -1;
    const entry *e;
    switch (ld.type) {
    case SX_LOAD_POINT_FORCE:
        ld.point[0] = point_ref(r, need(r, s, "at", "BODY.POINT where the force acts"));
        if (!r->error)
            vector(r, need(r, s, "force", "the force fx fy (N, fixed frame)"), ld.value, 2,
                   "the force fx fy (N, fixed frame)");
        break;
    case SX_LOAD_BODY_TORQUE:
        if ((e = need(r, s, "body", "the body the torque acts on")) != NULL)
            ld.body = body_ref(r, e, e->value);
        if (!r->error && ld.body == SX_LINK_GROUND)
            fail_at(r, e->line, "body: expected a moving body, got the ground");
        if (!r->error)
            number(r, need(r, s, "torque", "the torque (N m, counter-clockwise)"), &ld.value[0],
                   "the torque (N m)");
        break;
    case SX_LOAD_TORSION:
        if ((e = need(r, s, "joint", "a revolute joint")) != NULL)
            ld.joint = joint_ref(r, e);
        if (!r->error && r->L->joints[ld.joint].type != SX_LINK_REVOLUTE)
            fail_at(r, e->line, "joint: '%s' is not revolute; a torsion spring needs a revolute "
                    "joint", e->value);
        optional(r, s, "stiffness", &ld.stiffness, 0.0, 0.0, 0, "a stiffness >= 0 N m/rad");
        optional(r, s, "free_angle", &ld.free_value, 0.0, -INFINITY, 0, "a finite angle in rad");
        optional(r, s, "damping", &ld.damping, 0.0, 0.0, 0, "a damping >= 0 N m s/rad");
        break;
    case SX_LOAD_SPRING:
        ld.point[0] = point_ref(r, need(r, s, "first", "BODY.POINT of one end"));
        if (!r->error)
            ld.point[1] = point_ref(r, need(r, s, "second", "BODY.POINT of the other end"));
        optional(r, s, "stiffness", &ld.stiffness, 0.0, 0.0, 0, "a stiffness >= 0 N/m");
        if (!r->error)
            need(r, s, "rest_length", "the spring's rest length >= 0 m");
        optional(r, s, "rest_length", &ld.free_value, 0.0, 0.0, 0, "a rest length >= 0 m");
        optional(r, s, "damping", &ld.damping, 0.0, 0.0, 0, "a damping >= 0 N s/m");
        break;
    }
    if (!r->error && sx_linkage_add_load(r->L, &ld) < 0)
        fail_at(r, s->line, "too many loads (at most %d)", SX_LINK_ITEMS_MAX);
}

static const section *the(const reader *r, int kind)
{
    for (int i = 0; i < r->section_count; i++)
        if (r->sections[i].kind == kind)
            return &r->sections[i];
    return NULL;
}

static void build(reader *r)
{
    sx_linkage *L = r->L;
    const section *s = the(r, SEC_LINKAGE);
    if (s != NULL) {
        const entry *e = find(r, s, "name");
        if (e != NULL)
            snprintf(L->name, sizeof L->name, "%.63s", e->value);
        optional(r, s, "gravity_x", &L->gravity[0], 0.0, -INFINITY, 0, "a finite number (m/s^2)");
        optional(r, s, "gravity_y", &L->gravity[1], 0.0, -INFINITY, 0, "a finite number (m/s^2)");
    }
    if ((s = the(r, SEC_GROUND)) != NULL)
        points_of(r, s, SX_LINK_GROUND);
    for (int i = 0; i < r->section_count && !r->error; i++)
        if (r->sections[i].kind == SEC_BODY)
            build_body(r, &r->sections[i]);
    for (int i = 0; i < r->section_count && !r->error; i++)
        if (r->sections[i].kind == SEC_JOINT)
            build_joint(r, &r->sections[i]);
    if (r->error)
        return;
    if (L->body_count < 2) {
        fail_at(r, 1, "body: no [body NAME] section; expected at least one moving body");
        return;
    }
    if ((s = the(r, SEC_INPUT)) == NULL) {
        fail_at(r, 1, "input: missing; expected an [input] section (joint = NAME or body = NAME, "
                "value)");
        return;
    }
    build_input(r, s);
    if (!r->error && (s = the(r, SEC_DRIVE)) != NULL)
        build_drive(r, s);
    for (int i = 0; i < r->section_count && !r->error; i++)
        if (r->sections[i].kind == SEC_LOAD)
            build_load(r, &r->sections[i]);
    if (r->error)
        return;
    if ((s = the(r, SEC_RUN)) == NULL) {
        fail_at(r, 1, "run: missing; expected a [run] section with t_end");
        return;
    }
    const entry *e = need(r, s, "t_end", "the end time > 0 s");
    if (number(r, e, &L->t_end, "a time > 0 s") && !(L->t_end > 0))
        fail_at(r, e->line, "t_end: expected a time > 0 s, got '%s'", e->value);
    optional(r, s, "sample_interval", &L->sample_interval, 0.001, 0.0, 1, "a time > 0 s");
    optional(r, s, "tolerance", &L->tolerance, 1e-12, 1e-15, 0, "a tolerance in [1e-15, 1e-3]");
    if (!r->error && L->tolerance > 1e-3)
        fail_at(r, find(r, s, "tolerance")->line, "tolerance: expected a tolerance in [1e-15, "
                "1e-3], got '%s'", find(r, s, "tolerance")->value);
}

static sx_status parse(FILE *file, const char *name, sx_linkage **out, char *err, size_t errlen)
{
    *out = NULL;
    reader r;
    memset(&r, 0, sizeof r);
    r.path = name;
    r.err = err;
    r.errlen = errlen;
    r.current = -1;
    sx_status st = sx_ini_parse(file, name, on_key, on_section, &r, err, errlen);
    if (st == SX_OK && r.error)
        st = SX_ERR_INPUT;
    if (st == SX_OK && r.section_count == 0) {
        snprintf(err, errlen, "%s: empty file (no sections); expected [body NAME], [joint NAME], "
                 "[input] and [run] sections (docs/linkage.md)", name);
        st = SX_ERR_INPUT;
    }
    if (st == SX_OK) {
        r.L = sx_linkage_create("");
        if (r.L == NULL) {
            snprintf(err, errlen, "%s: out of memory", name);
            st = SX_ERR_NOMEM;
        } else {
            snprintf(r.L->path, sizeof r.L->path, "%s", name);
            build(&r);
            if (r.error)
                st = SX_ERR_INPUT;
            else
                st = sx_linkage_check(r.L, err, errlen);
        }
    }
    free(r.sections);
    free(r.entries);
    if (st != SX_OK) {
        sx_linkage_destroy(r.L);
        return st;
    }
    *out = r.L;
    return SX_OK;
}

sx_status sx_linkage_read(const char *path, sx_linkage **out, char *err, size_t errlen)
{
    *out = NULL;
    FILE *file = fopen(path, "r");
    if (file == NULL) {
        snprintf(err, errlen, "%s: cannot open linkage file: %s", path, strerror(errno));
        return SX_ERR_IO;
    }
    struct stat info;
    if (fstat(fileno(file), &info) == 0 && S_ISDIR(info.st_mode)) {
        fclose(file);
        snprintf(err, errlen, "%s: is a directory; expected a linkage file (.ini)", path);
        return SX_ERR_IO;
    }
    sx_status st = parse(file, path, out, err, errlen);
    fclose(file);
    return st;
}

sx_status sx_linkage_parse_text(const char *name, const char *text, size_t len, sx_linkage **out,
                                char *err, size_t errlen)
{
    *out = NULL;
    if (len == 0) {
        text = "\n";
        len = 1;
    }
    FILE *file = fmemopen((void *)(uintptr_t)text, len, "r");
    if (file == NULL) {
        snprintf(err, errlen, "%s:0: cannot read text: %s", name, strerror(errno));
        return SX_ERR_IO;
    }
    sx_status st = parse(file, name, out, err, errlen);
    fclose(file);
    return st;
}

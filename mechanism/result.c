/* result.c -- the common result format: rows on the sample grid, CSV out and in,
 * atomic file writes (temporary file, then rename). */
#include "mechanism.h"

#include <errno.h>
#include <pthread.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

sx_result *sx_result_create(const sx_topology *topo)
{
    sx_result *r = calloc(1, sizeof *r);
    if (r == NULL) {
        return NULL;
    }
    r->units = topo->units;
    r->point_count = topo->point_count;
    r->joint_count = topo->joint_count;
    return r;
}

void sx_result_destroy(sx_result *r)
{
    if (r == NULL) {
        return;
    }
    free(r->t);
    free(r->theta);
    free(r->omega);
    free(r->delta);
    free(r->hinge);
    free(r->force);
    free(r->prism_x);
    free(r);
}

static int grow(double **p, size_t count)
{
    double *q = realloc(*p, count * sizeof *q);
    if (q == NULL) {
        return 0;
    }
    *p = q;
    return 1;
}

sx_status sx_result_reserve(sx_result *r, size_t rows)
{
    if (rows <= r->capacity) {
        return SX_OK;
    }
    size_t cap = rows;
    size_t hp = (size_t)r->point_count * SX_HINGE_FIELDS;
    size_t fj = (size_t)r->joint_count * 2;
    if (!grow(&r->t, cap) || !grow(&r->theta, cap) || !grow(&r->omega, cap) ||
        !grow(&r->delta, cap) || !grow(&r->hinge, cap * hp) || !grow(&r->force, cap * fj) ||
        !grow(&r->prism_x, cap)) {
        return SX_ERR_NOMEM;
    }
    r->capacity = cap;
    return SX_OK;
}

sx_status sx_result_append(sx_result *r, size_t *row)
{
    if (r->rows == r->capacity &&
        sx_result_reserve(r, r->capacity ? 2 * r->capacity : 256) != SX_OK) {
        return SX_ERR_NOMEM;
    }
    size_t k = r->rows++;
    r->t[k] = r->theta[k] = r->omega[k] = r->delta[k] = r->prism_x[k] = 0.0;
    memset(sx_result_hinge(r, k, 0), 0, (size_t)r->point_count * SX_HINGE_FIELDS * sizeof(double));
    memset(sx_result_force(r, k, 0), 0, (size_t)r->joint_count * 2 * sizeof(double));
    *row = k;
    return SX_OK;
}

double sx_sample_time(const sx_case *c, long k)
{
    return (double)k * c->sample_interval;
}

sx_status sx_mkdir_p(const char *dir, char *err, size_t errlen)
{
    char buf[4096];
    if (snprintf(buf, sizeof buf, "%s", dir) >= (int)sizeof buf) {
        snprintf(err, errlen, "%s: directory name too long", dir);
        return SX_ERR_IO;
    }
    for (char *p = buf + 1; *p; p++) {
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                snprintf(err, errlen, "%s: cannot create directory: %s", buf, strerror(errno));
                return SX_ERR_IO;
            }
            *p = '/';
        }
    }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
        snprintf(err, errlen, "%s: cannot create directory: %s", buf, strerror(errno));
        return SX_ERR_IO;
    }
    struct stat st;
    if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s: not a directory", buf);
        return SX_ERR_IO;
    }
    return SX_OK;
}

/* A file being written: temp name in the target directory, renamed on commit. */
typedef struct atomic_file {
    FILE *f;
    int direct; /* the final name is a device, FIFO or open file (/dev/full, /dev/stdout):
                 * appended to in place, never replaced */
    char tmp[4096];
    char final[4096];
} atomic_file;

static sx_status atomic_open(atomic_file *af, const char *dir, const char *name, char *err,
                             size_t errlen)
{
    if (snprintf(af->final, sizeof af->final, "%s/%s", dir, name) >= (int)sizeof af->final ||
        snprintf(af->tmp, sizeof af->tmp, "%s/.%s.partial.XXXXXX", dir, name) >=
            (int)sizeof af->tmp) {
        snprintf(err, errlen, "%s/%s: path too long", dir, name);
        return SX_ERR_IO;
    }
    /* A symbolic link is kept: a link to a regular file has that file replaced, a link
     * to anything else (/dev/stdout -> a pipe or terminal) and a device or FIFO
     * (/dev/full) are written in place, never renamed over. */
    struct stat sb;
    af->direct = 0;
    if (lstat(af->final, &sb) == 0 && S_ISLNK(sb.st_mode)) {
        /* stat follows the kernel's magic links (/proc/self/fd/1 -> pipe:[..]) too; a
         * link into /proc (/dev/stdout) names an open file: written in place */
        char target[16] = "";
        const ssize_t tn = readlink(af->final, target, sizeof target - 1);
        const int proc = tn >= 6 && strncmp(target, "/proc/", 6) == 0;
        char *real = !proc && stat(af->final, &sb) == 0 && S_ISREG(sb.st_mode)
                         ? realpath(af->final, NULL)
                         : NULL;
        if (real != NULL) {
            const char *slash = strrchr(real, '/');
            const int cut = slash ? (int)(slash - real) : 0;
            if (snprintf(af->final, sizeof af->final, "%s", real) >= (int)sizeof af->final ||
                snprintf(af->tmp, sizeof af->tmp, "%.*s/.%s.partial.XXXXXX", cut, real,
                         slash ? slash + 1 : real) >= (int)sizeof af->tmp) {
                free(real);
                snprintf(err, errlen, "%s/%s: path too long", dir, name);
                return SX_ERR_IO;
            }
        } else if (stat(af->final, &sb) == 0) {
            af->direct = 1; /* not a regular file, or one realpath cannot name */
        }
        free(real);
    } else if (stat(af->final, &sb) == 0 && !S_ISREG(sb.st_mode) && !S_ISDIR(sb.st_mode)) {
        af->direct = 1;
    }
    if (af->direct) {
        /* after what this process has printed so far (/dev/stdout into a file) */
        fflush(stdout);
        af->f = fopen(af->final, "a");
        if (af->f == NULL) {
            snprintf(err, errlen, "%s: cannot open for writing: %s", af->final, strerror(errno));
            return SX_ERR_IO;
        }
        return SX_OK;
    }
    int fd = mkstemp(af->tmp);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot create file: %s", af->final, strerror(errno));
        return SX_ERR_IO;
    }
    fchmod(fd, 0644);
    af->f = fdopen(fd, "w");
    if (af->f == NULL) {
        close(fd);
        unlink(af->tmp);
        snprintf(err, errlen, "%s: cannot open file: %s", af->final, strerror(errno));
        return SX_ERR_IO;
    }
    /* one write(2) per MiB rather than per 4 KiB: the CSVs are megabytes */
    setvbuf(af->f, NULL, _IOFBF, (size_t)1 << 20);
    return SX_OK;
}

static sx_status atomic_commit(atomic_file *af, char *err, size_t errlen)
{
    /* No fsync: rename(2) already guarantees that a crash of the process never leaves
     * a partial file under the final name; fsync (tens of ms here) would only add
     * durability across a power loss. */
    int bad = ferror(af->f) || fflush(af->f) != 0;
    int saved = errno;
    if (fclose(af->f) != 0 && !bad) {
        bad = 1;
        saved = errno;
    }
    af->f = NULL;
    if (bad) {
        if (!af->direct) {
            unlink(af->tmp);
        }
        snprintf(err, errlen, "%s: write failed: %s", af->final, strerror(saved ? saved : EIO));
        return SX_ERR_IO;
    }
    if (af->direct) {
        return SX_OK;
    }
    if (rename(af->tmp, af->final) != 0) {
        saved = errno;
        unlink(af->tmp);
        snprintf(err, errlen, "%s: cannot rename into place: %s", af->final, strerror(saved));
        return SX_ERR_IO;
    }
    return SX_OK;
}

sx_status sx_write_file_atomic(const char *dir, const char *name, const char *text, char *err,
                               size_t errlen)
{
    atomic_file af;
    sx_status st = sx_mkdir_p(dir, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    st = atomic_open(&af, dir, name, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    fputs(text, af.f);
    return atomic_commit(&af, err, errlen);
}

void sx_text_printf(sx_text *b, const char *fmt, ...)
{
    for (;;) {
        if (b->failed) {
            return;
        }
        va_list ap;
        va_start(ap, fmt);
        const size_t room = b->s ? b->cap - b->len : 0;
        const int n = vsnprintf(b->s ? b->s + b->len : NULL, room, fmt, ap);
        va_end(ap);
        if (n < 0) {
            b->failed = 1;
            return;
        }
        if (b->s != NULL && (size_t)n < room) {
            b->len += (size_t)n;
            return;
        }
        size_t cap = b->cap ? 2 * b->cap : 8192;
        while (cap <= b->len + (size_t)n) {
            cap *= 2;
        }
        char *ns = realloc(b->s, cap);
        if (ns == NULL) {
            b->failed = 1;
            return;
        }
        b->s = ns;
        b->cap = cap;
    }
}

sx_status sx_text_write(sx_text *b, const char *dir, const char *name, char *err,
                        size_t errlen)
{
    sx_status st;
    if (b->failed) {
        snprintf(err, errlen, "%s/%s: out of memory", dir, name);
        st = SX_ERR_NOMEM;
    } else {
        st = sx_write_file_atomic(dir, name, b->s ? b->s : "", err, errlen);
    }
    free(b->s);
    memset(b, 0, sizeof *b);
    return st;
}

static const char *const hinge_suffix[SX_HINGE_FIELDS] = {"x", "y", "vx", "vy", "ax", "ay"};
static const char *const force_suffix[2] = {"fx", "fy"};

/* The CSV bodies are formatted in memory, the rows split between the calling thread
 * and one helper thread (the number text is most of the cost of writing a result:
 * ~100 ns per value, ~130 values per row at N = 4), then written in order. */
enum { CSV_TRAJECTORY = 0, CSV_HINGES = 1, CSV_FORCES = 2 };

/* Room in a CSV body (an sx_text) for `values` more numbers and a newline. */
static int text_reserve(sx_text *b, size_t values)
{
    size_t need = b->len + values * 26 + 2; /* ",-1.2345678901234567e-308" is 25 */
    if (need <= b->cap) {
        return 1;
    }
    size_t cap = b->cap ? b->cap : 1 << 16;
    while (cap < need) {
        cap *= 2;
    }
    char *t = realloc(b->s, cap);
    if (t == NULL) {
        return 0;
    }
    b->s = t;
    b->cap = cap;
    return 1;
}

static void text_put(sx_text *b, double v, int first)
{
    if (!first) {
        b->s[b->len++] = ',';
    }
    int n = sx_format_double(v, b->s + b->len, (int)(b->cap - b->len));
    b->len += n > 0 ? (size_t)n : 0;
}

/* Values per row of a file (t included). */
static size_t csv_values(int kind, const sx_topology *topo)
{
    switch (kind) {
    case CSV_TRAJECTORY: return 4;
    case CSV_HINGES: return 1 + (size_t)topo->point_count * SX_HINGE_FIELDS;
    default: return 2 + (size_t)topo->joint_count * 3;
    }
}

/* Rows [k0, k1) of a file, each ",NUMBER" per value and a newline. */
static int csv_format_rows(const sx_result *r, const sx_topology *topo, int kind, size_t k0,
                           size_t k1, sx_text *b)
{
    const size_t values = csv_values(kind, topo);
    for (size_t k = k0; k < k1; k++) {
        if (!text_reserve(b, values)) {
            return 0;
        }
        text_put(b, r->t[k], 1);
        if (kind == CSV_TRAJECTORY) {
            text_put(b, r->theta[k], 0);
            text_put(b, r->omega[k], 0);
            text_put(b, r->delta[k], 0);
        } else if (kind == CSV_HINGES) {
            const double *h = sx_result_hinge(r, k, 0);
            for (size_t i = 0; i + 1 < values; i++) {
                text_put(b, h[i], 0);
            }
        } else {
            for (int j = 0; j < topo->joint_count; j++) {
                const double *fo = sx_result_force(r, k, j);
                text_put(b, fo[0], 0);
                text_put(b, fo[1], 0);
                text_put(b, hypot(fo[0], fo[1]), 0);
            }
            text_put(b, r->prism_x[k], 0);
        }
        b->s[b->len++] = '\n';
    }
    return 1;
}

/* The second halves of the three files, formatted in order by a helper thread while
 * this thread formats the first halves and writes each file as soon as both of its
 * halves are ready. */
typedef struct csv_helper {
    const sx_result *r;
    const sx_topology *topo;
    size_t split;            /* first row of the helper's part */
    sx_text text[3];        /* its part of each file */
    int ok[3];
    int ready;               /* files whose part is done (under lock) */
    int stop;                /* the writer gave up: finish early (under lock) */
    pthread_mutex_t lock;
    pthread_cond_t done;
} csv_helper;

static void *csv_helper_run(void *arg)
{
    csv_helper *h = arg;
    for (int kind = 0; kind < 3; kind++) {
        pthread_mutex_lock(&h->lock);
        const int stop = h->stop;
        pthread_mutex_unlock(&h->lock);
        const int ok = !stop && csv_format_rows(h->r, h->topo, kind, h->split, h->r->rows,
                                                &h->text[kind]);
        pthread_mutex_lock(&h->lock);
        h->ok[kind] = ok;
        h->ready = kind + 1;
        pthread_cond_signal(&h->done);
        pthread_mutex_unlock(&h->lock);
    }
    return NULL;
}

static void csv_header(FILE *f, int kind, const sx_topology *topo)
{
    if (kind == CSV_TRAJECTORY) {
        fputs("t,theta,omega,delta\n", f);
    } else if (kind == CSV_HINGES) {
        fputs("t", f);
        for (int p = 0; p < topo->point_count; p++) {
            for (int q = 0; q < SX_HINGE_FIELDS; q++) {
                fprintf(f, ",%s_%s", topo->points[p].name, hinge_suffix[q]);
            }
        }
        fputc('\n', f);
    } else {
        fputs("t", f);
        for (int j = 0; j < topo->joint_count; j++) {
            fprintf(f, ",%s_fx,%s_fy,%s_mag", topo->joints[j].name, topo->joints[j].name,
                    topo->joints[j].name);
        }
        fputs(",prism_x\n", f);
    }
}

sx_status sx_result_write(const sx_result *r, const sx_topology *topo, const char *dir,
                          char *err, size_t errlen)
{
    sx_status st = sx_mkdir_p(dir, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    static const char *const names[3] = {"trajectory.csv", "hinges.csv", "forces.csv"};
    csv_helper h = {.r = r, .topo = topo, .split = r->rows};
    pthread_t thread;
    int threaded = 0;
    if (r->rows >= 512 && pthread_mutex_init(&h.lock, NULL) == 0) {
        if (pthread_cond_init(&h.done, NULL) == 0) {
            h.split = r->rows / 2;
            threaded = pthread_create(&thread, NULL, csv_helper_run, &h) == 0;
            if (!threaded) {
                pthread_cond_destroy(&h.done);
            }
        }
        if (!threaded) {
            pthread_mutex_destroy(&h.lock);
        }
    }
    for (int i = 0; i < 3 && st == SX_OK; i++) {
        if (sx_interrupted()) {
            snprintf(err, errlen, "%s: interrupted before writing %s", dir, names[i]);
            st = SX_ERR_INTERRUPTED;
            break;
        }
        atomic_file af;
        st = atomic_open(&af, dir, names[i], err, errlen);
        if (st != SX_OK) {
            break;
        }
        csv_header(af.f, i, topo);
        sx_text first = {0};
        int ok = csv_format_rows(r, topo, i, 0, h.split, &first);
        if (threaded) {
            pthread_mutex_lock(&h.lock);
            while (h.ready <= i) {
                pthread_cond_wait(&h.done, &h.lock);
            }
            ok = ok && h.ok[i];
            pthread_mutex_unlock(&h.lock);
        } else if (h.split < r->rows) {
            ok = ok && csv_format_rows(r, topo, i, h.split, r->rows, &h.text[i]);
        }
        if (ok && first.len > 0) {
            fwrite(first.s, 1, first.len, af.f);
        }
        if (ok && h.text[i].len > 0) {
            fwrite(h.text[i].s, 1, h.text[i].len, af.f);
        }
        free(first.s);
        free(h.text[i].s);
        h.text[i].s = NULL;
        if (!ok) {
            fclose(af.f);
            unlink(af.tmp);
            snprintf(err, errlen, "%s: out of memory", af.final);
            st = SX_ERR_NOMEM;
            break;
        }
        st = atomic_commit(&af, err, errlen);
    }
    if (threaded) {
        pthread_mutex_lock(&h.lock);
        h.stop = 1; /* on an early failure: the files not started yet are not formatted */
        pthread_mutex_unlock(&h.lock);
        pthread_join(thread, NULL);
        pthread_cond_destroy(&h.done);
        pthread_mutex_destroy(&h.lock);
    }
    for (int i = 0; i < 3; i++) {
        free(h.text[i].s);
    }
    return st;
}

/* ---------------------------------------------------------------- reading */

typedef struct csv_table {
    char path[4096];
    int cols;
    char **names;   /* header */
    size_t rows;
    double *values; /* rows x cols */
    int *lines;     /* file line of each row */
} csv_table;

static void csv_free(csv_table *t)
{
    if (t->names != NULL) {
        for (int i = 0; i < t->cols; i++) {
            free(t->names[i]);
        }
    }
    free(t->names);
    free(t->values);
    free(t->lines);
    memset(t, 0, sizeof *t);
}

static char *read_all(const char *path, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        snprintf(err, errlen, "%s:0: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 1 << 16, len = 0;
    char *buf = malloc(cap);
    while (buf != NULL) {
        size_t n = fread(buf + len, 1, cap - len - 1, f);
        len += n;
        if (len + 1 < cap) {
            break;
        }
        cap *= 2;
        char *nb = realloc(buf, cap);
        if (nb == NULL) {
            free(buf);
            buf = NULL;
        } else {
            buf = nb;
        }
    }
    int bad = ferror(f);
    fclose(f);
    if (buf == NULL || bad) {
        free(buf);
        snprintf(err, errlen, "%s:0: read failed", path);
        return NULL;
    }
    if (memchr(buf, '\0', len) != NULL) {
        free(buf);
        snprintf(err, errlen, "%s:0: contains a NUL byte; expected a text CSV file", path);
        return NULL;
    }
    buf[len] = '\0';
    return buf;
}

/* Parse a CSV of numbers with one header line. Blank lines are refused, a trailing
 * CR is accepted. */
static sx_status csv_read(const char *path, csv_table *t, char *err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    snprintf(t->path, sizeof t->path, "%s", path);
    char *text = read_all(path, err, errlen);
    if (text == NULL) {
        return SX_ERR_INPUT;
    }
    sx_status st = SX_OK;
    char *save = NULL;
    int line = 0;
    size_t cap = 0;
    for (char *ln = text; ln != NULL && st == SX_OK; ln = save) {
        save = strchr(ln, '\n');
        if (save != NULL) {
            *save++ = '\0';
        }
        line++;
        size_t len = strlen(ln);
        if (len > 0 && ln[len - 1] == '\r') {
            ln[--len] = '\0';
        }
        if (len == 0) {
            if (save == NULL || *save == '\0') {
                break; /* final newline */
            }
            snprintf(err, errlen, "%s:%d: empty line; expected a row of numbers", path, line);
            st = SX_ERR_INPUT;
            break;
        }
        if (line == 1) {
            int cols = 1;
            for (char *p = ln; *p; p++) {
                cols += *p == ',';
            }
            t->names = calloc((size_t)cols, sizeof *t->names);
            if (t->names == NULL) {
                st = SX_ERR_NOMEM;
                break;
            }
            t->cols = cols;
            char *tok = ln;
            for (int c = 0; c < cols; c++) {
                char *comma = strchr(tok, ',');
                if (comma != NULL) {
                    *comma = '\0';
                }
                t->names[c] = strdup(tok);
                if (t->names[c] == NULL) {
                    st = SX_ERR_NOMEM;
                    break;
                }
                tok = comma ? comma + 1 : tok + strlen(tok);
            }
            continue;
        }
        if (t->rows == cap) {
            cap = cap ? 2 * cap : 256;
            double *v = realloc(t->values, cap * (size_t)t->cols * sizeof *v);
            if (v != NULL) {
                t->values = v;
            }
            int *l = realloc(t->lines, cap * sizeof *l);
            if (l != NULL) {
                t->lines = l;
            }
            if (v == NULL || l == NULL) {
                st = SX_ERR_NOMEM;
                break;
            }
        }
        double *row = t->values + t->rows * (size_t)t->cols;
        t->lines[t->rows] = line;
        char *p = ln;
        for (int c = 0; c < t->cols; c++) {
            char *end = NULL;
            errno = 0;
            double v = strtod(p, &end);
            if (end == p || (*end != ',' && *end != '\0') || (c < t->cols - 1 && *end != ',')) {
                snprintf(err, errlen, "%s:%d: %s: expected a number%s", path, line, t->names[c],
                         (*end == '\0' && c < t->cols - 1) ? " (row has too few columns)" : "");
                st = SX_ERR_INPUT;
                break;
            }
            if (!isfinite(v)) {
                snprintf(err, errlen, "%s:%d: %s: expected a finite number, got %.*s", path, line,
                         t->names[c], (int)(end - p), p);
                st = SX_ERR_INPUT;
                break;
            }
            row[c] = v;
            p = end + (*end == ',');
            if (c == t->cols - 1 && *end != '\0') {
                snprintf(err, errlen, "%s:%d: row has more than %d columns", path, line, t->cols);
                st = SX_ERR_INPUT;
            }
        }
        t->rows++;
    }
    if (st == SX_OK && t->cols == 0) {
        snprintf(err, errlen, "%s:1: empty file; expected a header line", path);
        st = SX_ERR_INPUT;
    }
    if (st == SX_OK && t->rows == 0) {
        snprintf(err, errlen, "%s:2: no data rows", path);
        st = SX_ERR_INPUT;
    }
    if (st == SX_ERR_NOMEM) {
        snprintf(err, errlen, "%s: out of memory", path);
    }
    free(text);
    if (st != SX_OK) {
        csv_free(t);
    }
    return st;
}

static sx_status csv_expect(const csv_table *t, int col, const char *name, char *err,
                            size_t errlen)
{
    if (col >= t->cols || strcmp(t->names[col], name) != 0) {
        snprintf(err, errlen, "%s:1: column %d: expected '%s', got '%s'", t->path, col + 1, name,
                 col < t->cols ? t->names[col] : "(end of header)");
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

sx_status sx_result_read(const char *dir, sx_result **out, sx_topology **topo_out, char *err,
                         size_t errlen)
{
    *out = NULL;
    *topo_out = NULL;
    csv_table tab[3];
    memset(tab, 0, sizeof tab);
    static const char *const names[3] = {"trajectory.csv", "hinges.csv", "forces.csv"};
    sx_status st = SX_OK;
    for (int i = 0; i < 3 && st == SX_OK; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        st = csv_read(path, &tab[i], err, errlen);
    }
    sx_topology *topo = NULL;
    sx_result *r = NULL;
    if (st != SX_OK) {
        goto done;
    }
    /* N from the hinges header: 1 + 6 (3N + 2) columns. */
    int hcols = tab[1].cols - 1;
    if (hcols < 6 * 5 || hcols % 6 != 0 || (hcols / 6 - 2) % 3 != 0) {
        snprintf(err, errlen, "%s:1: %d columns; expected 1 + 6*(3N+2) for N units", tab[1].path,
                 tab[1].cols);
        st = SX_ERR_INPUT;
        goto done;
    }
    int units = (hcols / 6 - 2) / 3;
    topo = sx_topology_create(units);
    r = topo ? sx_result_create(topo) : NULL;
    if (r == NULL) {
        st = SX_ERR_NOMEM;
        snprintf(err, errlen, "%s: out of memory", dir);
        goto done;
    }
    static const char *const traj_names[4] = {"t", "theta", "omega", "delta"};
    for (int c = 0; c < 4 && st == SX_OK; c++) {
        st = csv_expect(&tab[0], c, traj_names[c], err, errlen);
    }
    if (st == SX_OK && tab[0].cols != 4) {
        st = csv_expect(&tab[0], 4, "(end of header)", err, errlen);
    }
    st = st == SX_OK ? csv_expect(&tab[1], 0, "t", err, errlen) : st;
    for (int p = 0; p < topo->point_count && st == SX_OK; p++) {
        for (int q = 0; q < SX_HINGE_FIELDS && st == SX_OK; q++) {
            char nm[64];
            snprintf(nm, sizeof nm, "%s_%s", topo->points[p].name, hinge_suffix[q]);
            st = csv_expect(&tab[1], 1 + p * SX_HINGE_FIELDS + q, nm, err, errlen);
        }
    }
    st = st == SX_OK ? csv_expect(&tab[2], 0, "t", err, errlen) : st;
    for (int j = 0; j < topo->joint_count && st == SX_OK; j++) {
        for (int q = 0; q < 3 && st == SX_OK; q++) {
            char nm[64];
            snprintf(nm, sizeof nm, "%s_%s", topo->joints[j].name, q < 2 ? force_suffix[q] : "mag");
            st = csv_expect(&tab[2], 1 + 3 * j + q, nm, err, errlen);
        }
    }
    if (st == SX_OK) {
        st = csv_expect(&tab[2], 1 + 3 * topo->joint_count, "prism_x", err, errlen);
    }
    if (st == SX_OK && tab[2].cols != 2 + 3 * topo->joint_count) {
        snprintf(err, errlen, "%s:1: %d columns; expected %d", tab[2].path, tab[2].cols,
                 2 + 3 * topo->joint_count);
        st = SX_ERR_INPUT;
    }
    for (int i = 1; i < 3 && st == SX_OK; i++) {
        if (tab[i].rows != tab[0].rows) {
            snprintf(err, errlen, "%s: %zu rows; expected %zu as in trajectory.csv", tab[i].path,
                     tab[i].rows, tab[0].rows);
            st = SX_ERR_INPUT;
        }
    }
    for (size_t k = 0; k < tab[0].rows && st == SX_OK; k++) {
        size_t row = 0;
        st = sx_result_append(r, &row);
        if (st != SX_OK) {
            snprintf(err, errlen, "%s: out of memory", dir);
            break;
        }
        const double *tr = tab[0].values + k * 4;
        const double *hr = tab[1].values + k * (size_t)tab[1].cols;
        const double *fr = tab[2].values + k * (size_t)tab[2].cols;
        for (int i = 1; i < 3; i++) {
            double ti = tab[i].values[k * (size_t)tab[i].cols];
            if (ti != tr[0]) {
                snprintf(err, errlen, "%s:%d: t = %.17g; expected %.17g as in trajectory.csv",
                         tab[i].path, tab[i].lines[k], ti, tr[0]);
                st = SX_ERR_INPUT;
            }
        }
        if (k > 0 && !(tr[0] > r->t[k - 1])) {
            snprintf(err, errlen, "%s:%d: t = %.17g; expected times increasing", tab[0].path,
                     tab[0].lines[k], tr[0]);
            st = SX_ERR_INPUT;
        }
        r->t[row] = tr[0];
        r->theta[row] = tr[1];
        r->omega[row] = tr[2];
        r->delta[row] = tr[3];
        memcpy(sx_result_hinge(r, row, 0), hr + 1,
               (size_t)topo->point_count * SX_HINGE_FIELDS * sizeof(double));
        for (int j = 0; j < topo->joint_count; j++) {
            double *fo = sx_result_force(r, row, j);
            fo[0] = fr[1 + 3 * j];
            fo[1] = fr[2 + 3 * j];
        }
        r->prism_x[row] = fr[1 + 3 * topo->joint_count];
    }
done:
    for (int i = 0; i < 3; i++) {
        csv_free(&tab[i]);
    }
    if (st != SX_OK) {
        sx_result_destroy(r);
        sx_topology_destroy(topo);
        return st;
    }
    *out = r;
    *topo_out = topo;
    return SX_OK;
}

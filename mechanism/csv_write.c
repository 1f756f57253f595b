/* csv_write.c -- trajectory.csv, hinges.csv and forces.csv from an sx_result: the
 * bodies formatted in memory by two threads (the number text is most of the cost), each
 * file written atomically. */
#include "mechanism_internal.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The CSV bodies are formatted in memory, the rows split between the calling thread
 * and one helper thread (the number text is most of the cost of writing a result:
 * ~100 ns per value, ~130 values per row at N = 4), then written in order. */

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

/* Rows [k0, k1) of a file, each ",NUMBER" per value and a newline. */
static int csv_format_rows(const sx_result *r, const sx_topology *topo, sx_result_file kind,
                           size_t k0, size_t k1, sx_text *b)
{
    const size_t values = (size_t)sx_result_file_columns(topo, kind);
    for (size_t k = k0; k < k1; k++) {
        if (!text_reserve(b, values)) {
            return 0;
        }
        text_put(b, r->t[k], 1);
        if (kind == SX_FILE_TRAJECTORY) {
            text_put(b, r->theta[k], 0);
            text_put(b, r->omega[k], 0);
            text_put(b, r->delta[k], 0);
            text_put(b, r->drive_force[k], 0);
        } else if (kind == SX_FILE_HINGES) {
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
            for (int q = 0; q < SX_BASE_FIELDS; q++) {
                text_put(b, sx_result_base(r, k)[q], 0);
            }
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
    sx_text text[SX_RESULT_FILES]; /* its part of each file */
    int ok[SX_RESULT_FILES];
    int ready;               /* files whose part is done (under lock) */
    int stop;                /* the writer gave up: finish early (under lock) */
    pthread_mutex_t lock;
    pthread_cond_t done;
} csv_helper;

static void *csv_helper_run(void *arg)
{
    csv_helper *h = arg;
    for (int kind = 0; kind < SX_RESULT_FILES; kind++) {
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

static void csv_header(FILE *f, sx_result_file kind, const sx_topology *topo)
{
    if (kind == SX_FILE_TRAJECTORY) {
        for (int q = 0; q < SX_TRAJECTORY_COLUMNS; q++) {
            fprintf(f, "%s%s", q ? "," : "", sx_trajectory_column_names[q]);
        }
        fputc('\n', f);
    } else if (kind == SX_FILE_HINGES) {
        fputs("t", f);
        for (int p = 0; p < topo->point_count; p++) {
            for (int q = 0; q < SX_HINGE_FIELDS; q++) {
                fprintf(f, ",%s_%s", topo->points[p].name, sx_hinge_field_names[q]);
            }
        }
        fputc('\n', f);
    } else {
        fputs("t", f);
        for (int j = 0; j < topo->joint_count; j++) {
            for (int q = 0; q < SX_FORCE_FIELDS; q++) {
                fprintf(f, ",%s_%s", topo->joints[j].name, sx_force_field_names[q]);
            }
        }
        fputs("," SX_PRISM_COLUMN, f);
        for (int q = 0; q < SX_BASE_FIELDS; q++) {
            fprintf(f, ",%s", sx_base_column_names[q]);
        }
        fputc('\n', f);
    }
}

sx_status sx_result_write(const sx_result *r, const sx_topology *topo, const char *dir,
                          char *err, size_t errlen)
{
    sx_status st = sx_mkdir_p(dir, err, errlen);
    if (st != SX_OK) {
        return st;
    }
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
    for (int i = 0; i < SX_RESULT_FILES && st == SX_OK; i++) {
        if (sx_interrupted()) {
            snprintf(err, errlen, "%s: interrupted before writing %s", dir,
                     sx_result_file_names[i]);
            st = SX_ERR_INTERRUPTED;
            break;
        }
        sx_atomic_file af;
        st = sx_atomic_open(&af, dir, sx_result_file_names[i], err, errlen);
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
            sx_atomic_abandon(&af);
            snprintf(err, errlen, "%s: out of memory", af.final);
            st = SX_ERR_NOMEM;
            break;
        }
        st = sx_atomic_commit(&af, err, errlen);
    }
    if (threaded) {
        pthread_mutex_lock(&h.lock);
        h.stop = 1; /* on an early failure: the files not started yet are not formatted */
        pthread_mutex_unlock(&h.lock);
        pthread_join(thread, NULL);
        pthread_cond_destroy(&h.done);
        pthread_mutex_destroy(&h.lock);
    }
    for (int i = 0; i < SX_RESULT_FILES; i++) {
        free(h.text[i].s);
    }
    return st;
}

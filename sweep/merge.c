/* merge.c -- results.jsonl files of one sweep (any split into jobs and shards) into one
 * table in index order: sweep.csv and sweep.md. */
#include "sweep_internal.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Read a whole file; NULL with *len = 0 when it does not exist. */
static char *read_text(const char *path, size_t *len, int *missing)
{
    *len = 0;
    *missing = 0;
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        *missing = errno == ENOENT;
        return NULL;
    }
    size_t cap = 1 << 16;
    char *buf = malloc(cap);
    size_t got;
    while (buf != NULL && (got = fread(buf + *len, 1, cap - *len - 1, f)) > 0) {
        *len += got;
        if (*len + 1 == cap) {
            char *nb = realloc(buf, cap *= 2);
            if (nb == NULL) {
                free(buf);
            }
            buf = nb;
        }
    }
    fclose(f);
    if (buf != NULL) {
        buf[*len] = '\0';
    }
    return buf;
}

/* Visit the complete lines of a results file. cb returns non-OK to stop. */
typedef sx_status (*line_fn)(void *user, cJSON *line, int lineno, char *err, size_t errlen);

static sx_status for_each_line(const char *path, int cut_torn, line_fn cb, void *user, char *err,
                               size_t errlen)
{
    size_t len = 0;
    int missing = 0;
    char *text = read_text(path, &len, &missing);
    if (text == NULL) {
        if (missing) {
            return SX_OK;
        }
        snprintf(err, errlen, "%s:0: cannot read: %s", path, strerror(errno));
        return SX_ERR_IO;
    }
    size_t complete = len;
    while (complete > 0 && text[complete - 1] != '\n') {
        complete--; /* a torn last line: its case is run again */
    }
    if (complete < len && cut_torn) {
        if (truncate(path, (off_t)complete) != 0) {
            snprintf(err, errlen, "%s: cannot cut the torn last line: %s", path, strerror(errno));
            free(text);
            return SX_ERR_IO;
        }
    }
    text[complete] = '\0';
    sx_status st = SX_OK;
    int lineno = 0;
    for (char *ln = text; *ln && st == SX_OK;) {
        char *eol = strchr(ln, '\n');
        *eol = '\0';
        lineno++;
        cJSON *line = cJSON_Parse(ln);
        if (line == NULL || !cJSON_IsObject(line)) {
            snprintf(err, errlen, "%s:%d: expected a JSON result line", path, lineno);
            st = SX_ERR_INPUT;
        } else {
            st = cb(user, line, lineno, err, errlen);
        }
        cJSON_Delete(line);
        ln = eol + 1;
    }
    free(text);
    return st;
}

typedef struct scan_ctx {
    const char *path;
    char id[17];
    long total;
    unsigned char *seen;
    long present;
} scan_ctx;

static sx_status check_line(scan_ctx *s, const cJSON *line, int lineno, long *index, char *err,
                            size_t errlen)
{
    const cJSON *id = cJSON_GetObjectItem(line, "sweep");
    const cJSON *ix = cJSON_GetObjectItem(line, "index");
    const cJSON *total = cJSON_GetObjectItem(line, "total");
    if (!cJSON_IsString(id) || !cJSON_IsNumber(ix) || !cJSON_IsNumber(total)) {
        snprintf(err, errlen, "%s:%d: expected sweep, index and total in a result line", s->path,
                 lineno);
        return SX_ERR_INPUT;
    }
    if (s->id[0] == '\0') {
        snprintf(s->id, sizeof s->id, "%s", id->valuestring);
        s->total = (long)total->valuedouble;
    }
    if (strcmp(id->valuestring, s->id) != 0 || (long)total->valuedouble != s->total) {
        snprintf(err, errlen, "%s:%d: sweep %s; expected results of sweep %s (another sweep "
                 "file or base case)", s->path, lineno, id->valuestring, s->id);
        return SX_ERR_INPUT;
    }
    double v = ix->valuedouble;
    if (!(v >= 0 && v < (double)s->total) || v != floor(v)) {
        snprintf(err, errlen, "%s:%d: index %.17g; expected 0..%ld", s->path, lineno, v,
                 s->total - 1);
        return SX_ERR_INPUT;
    }
    *index = (long)v;
    return SX_OK;
}

static sx_status scan_cb(void *user, cJSON *line, int lineno, char *err, size_t errlen)
{
    scan_ctx *s = user;
    long index = 0;
    sx_status st = check_line(s, line, lineno, &index, err, errlen);
    if (st == SX_OK && !s->seen[index]) {
        s->seen[index] = 1;
        s->present++;
    }
    return st;
}

sx_status sx_sweep_scan_results(const char *path, const char *id, long total,
                                unsigned char *seen, long *present, char *err, size_t errlen)
{
    scan_ctx s = {path, "", total, seen, 0};
    snprintf(s.id, sizeof s.id, "%s", id);
    sx_status st = for_each_line(path, 1, scan_cb, &s, err, errlen);
    *present = s.present;
    return st;
}

/* ---------------------------------------------------------------- merge */

typedef struct merge_ctx {
    scan_ctx scan;
    char **lines;          /* [total] canonical JSON without wall time */
    char *param_names[SX_SWEEP_MAX_KEYS];
    int param_count;
} merge_ctx;

static sx_status merge_cb(void *user, cJSON *line, int lineno, char *err, size_t errlen)
{
    merge_ctx *m = user;
    long index = 0;
    int first = m->scan.id[0] == '\0';
    sx_status st = check_line(&m->scan, line, lineno, &index, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    if (first) {
        m->lines = calloc((size_t)m->scan.total, sizeof *m->lines);
        if (m->lines == NULL) {
            snprintf(err, errlen, "out of memory for %ld cases", m->scan.total);
            return SX_ERR_NOMEM;
        }
        const cJSON *params = cJSON_GetObjectItem(line, "params");
        for (const cJSON *p = params ? params->child : NULL; p && m->param_count < SX_SWEEP_MAX_KEYS;
             p = p->next) {
            m->param_names[m->param_count++] = strdup(p->string);
        }
    }
    cJSON_DeleteItemFromObject(line, "wall_time_s"); /* the only field that may differ */
    char *text = cJSON_PrintUnformatted(line);
    if (text == NULL) {
        return SX_ERR_NOMEM;
    }
    if (m->lines[index] != NULL) {
        int same = strcmp(m->lines[index], text) == 0;
        free(text);
        if (!same) {
            snprintf(err, errlen, "%s:%d: case %ld appears twice with different results",
                     m->scan.path, lineno, index);
            return SX_ERR_INPUT;
        }
        return SX_OK;
    }
    m->lines[index] = text;
    return SX_OK;
}

/* Columns of the merged table after index and the parameters: name, object, key. */
static const char *const result_columns[][2] = {
    {"analytic", "stop_reason"},     {"analytic", "t_stop"},          {"analytic", "theta_stop"},
    {"analytic", "omega_stop"},      {"analytic", "peak_force"},      {"analytic", "peak_force_joint"},
    {"analytic", "peak_force_t"},    {"analytic", "peak_force_theta"}, {"analytic", "energy_residual"},
    {"analytic", "peak_drive_force"}, {"analytic", "peak_drive_force_t"},
    {"analytic", "drive_force_min"}, {"analytic", "drive_force_max"},
    {"analytic", "peak_base_force"}, {"analytic", "peak_base_force_t"},
    {"analytic", "peak_base_moment"}, {"analytic", "peak_base_moment_t"},
    {"ode", "t_stop"},               {"ode", "stop_time_err"},        {"ode", "theta_err"},
    {"ode", "omega_rel"},            {"ode", "force_rel"},            {"ode", "force_where"},
    {"ode", "theta_order"},          {"ode", "force_order"},          {"ode", "drive_force_rel"},
    {"ode", "base_force_rel"},       {"ode", "base_moment_rel"},
};
#define RESULT_COLUMNS (sizeof result_columns / sizeof result_columns[0])

static void put_value(FILE *f, const cJSON *v, int markdown)
{
    if (cJSON_IsNumber(v)) {
        fprintf(f, markdown ? "%.6g" : "%.17g", v->valuedouble);
    } else if (cJSON_IsString(v)) {
        /* CSV: quote when needed; Markdown: escape pipes */
        const char *s = v->valuestring;
        if (markdown) {
            for (; *s; s++) {
                if (*s == '|') {
                    fputc('\\', f);
                }
                fputc(*s, f);
            }
        } else if (strpbrk(s, ",\"\n") != NULL) {
            fputc('"', f);
            for (; *s; s++) {
                if (*s == '"') {
                    fputc('"', f);
                }
                fputc(*s, f);
            }
            fputc('"', f);
        } else {
            fputs(s, f);
        }
    }
}

static sx_status write_tables(const merge_ctx *m, const char *out_dir, char *err, size_t errlen)
{
    char *csv = NULL, *md = NULL;
    size_t csv_len = 0, md_len = 0;
    FILE *fc = open_memstream(&csv, &csv_len);
    FILE *fm = open_memstream(&md, &md_len);
    if (fc == NULL || fm == NULL) {
        if (fc) fclose(fc);
        if (fm) fclose(fm);
        free(csv);
        free(md);
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    fputs("index", fc);
    fputs("| index", fm);
    for (int p = 0; p < m->param_count; p++) {
        fprintf(fc, ",%s", m->param_names[p]);
        fprintf(fm, " | %s", m->param_names[p]);
    }
    fputs(",status", fc);
    fputs(" | status", fm);
    for (size_t c = 0; c < RESULT_COLUMNS; c++) {
        const char *prefix = strcmp(result_columns[c][0], "analytic") == 0 ? "" : "ode_";
        fprintf(fc, ",%s%s", prefix, result_columns[c][1]);
        fprintf(fm, " | %s%s", prefix, result_columns[c][1]);
    }
    fputs(",verdict,error\n", fc);
    fputs(" | verdict | error |\n|---", fm);
    for (size_t c = 0; c < (size_t)m->param_count + RESULT_COLUMNS + 3; c++) {
        fputs("|---", fm);
    }
    fputs("|\n", fm);
    for (long i = 0; i < m->scan.total; i++) {
        if (m->lines[i] == NULL) {
            continue;
        }
        cJSON *line = cJSON_Parse(m->lines[i]);
        const cJSON *params = cJSON_GetObjectItem(line, "params");
        fprintf(fc, "%ld", i);
        fprintf(fm, "| %ld", i);
        for (int p = 0; p < m->param_count; p++) {
            const cJSON *v = cJSON_GetObjectItem(params, m->param_names[p]);
            fputc(',', fc);
            fputs(" | ", fm);
            put_value(fc, v, 0);
            put_value(fm, v, 1);
        }
        const cJSON *status = cJSON_GetObjectItem(line, "status");
        fputc(',', fc);
        fputs(" | ", fm);
        put_value(fc, status, 0);
        put_value(fm, status, 1);
        for (size_t c = 0; c < RESULT_COLUMNS; c++) {
            const cJSON *obj = cJSON_GetObjectItem(line, result_columns[c][0]);
            const cJSON *v = obj ? cJSON_GetObjectItem(obj, result_columns[c][1]) : NULL;
            fputc(',', fc);
            fputs(" | ", fm);
            put_value(fc, v, 0);
            put_value(fm, v, 1);
        }
        const cJSON *verdict = cJSON_GetObjectItem(line, "verdict");
        fputc(',', fc);
        fputs(" | ", fm);
        put_value(fc, verdict, 0);
        put_value(fm, verdict, 1);
        const cJSON *error = cJSON_GetObjectItem(line, "error");
        fputc(',', fc);
        fputs(" | ", fm);
        put_value(fc, error, 0);
        put_value(fm, error, 1);
        fputc('\n', fc);
        fputs(" |\n", fm);
        cJSON_Delete(line);
    }
    fclose(fc);
    fclose(fm);
    sx_status st = sx_write_file_atomic(out_dir, "sweep.csv", csv, err, errlen);
    if (st == SX_OK) {
        st = sx_write_file_atomic(out_dir, "sweep.md", md, err, errlen);
    }
    free(csv);
    free(md);
    return st;
}

sx_status sx_sweep_merge(const char *const *inputs, int input_count, const char *out_dir,
                         long *rows, long *missing, char *err, size_t errlen)
{
    merge_ctx m;
    memset(&m, 0, sizeof m);
    *rows = 0;
    *missing = 0;
    sx_status st = SX_OK;
    for (int i = 0; i < input_count && st == SX_OK; i++) {
        char path[4096];
        struct stat sb;
        if (stat(inputs[i], &sb) == 0 && S_ISDIR(sb.st_mode)) {
            snprintf(path, sizeof path, "%s/results.jsonl", inputs[i]);
        } else {
            snprintf(path, sizeof path, "%s", inputs[i]);
        }
        if (access(path, R_OK) != 0) {
            snprintf(err, errlen, "%s:0: cannot read: %s", path, strerror(errno));
            st = SX_ERR_INPUT;
            break;
        }
        m.scan.path = path;
        st = for_each_line(path, 0, merge_cb, &m, err, errlen);
    }
    if (st == SX_OK && m.lines == NULL) {
        snprintf(err, errlen, "%s: no result lines", input_count > 0 ? inputs[0] : "(no input)");
        st = SX_ERR_INPUT;
    }
    if (st == SX_OK) {
        for (long i = 0; i < m.scan.total; i++) {
            *rows += m.lines[i] != NULL;
        }
        *missing = m.scan.total - *rows;
        st = write_tables(&m, out_dir, err, errlen);
    }
    if (m.lines != NULL) {
        for (long i = 0; i < m.scan.total; i++) {
            free(m.lines[i]);
        }
        free(m.lines);
    }
    for (int p = 0; p < m.param_count; p++) {
        free(m.param_names[p]);
    }
    return st;
}

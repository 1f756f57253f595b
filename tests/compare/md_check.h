/* md_check.h -- checks of the Markdown the compare layer writes: every table
 * well-formed (a header row, a delimiter row |---|, the same number of cells in every
 * row, cells split on unescaped pipes), and reading a file into memory. */
#ifndef SX_MD_CHECK_H
#define SX_MD_CHECK_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The whole file, malloc'ed and NUL-terminated; NULL if it cannot be read. */
static inline char *md_read(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return NULL;
    }
    size_t cap = 1 << 16, len = 0, n;
    char *s = malloc(cap);
    while (s != NULL && (n = fread(s + len, 1, cap - len - 1, f)) > 0) {
        len += n;
        if (cap - len - 1 == 0) {
            char *t = realloc(s, 2 * cap);
            if (t == NULL) {
                free(s);
                s = NULL;
                break;
            }
            s = t;
            cap *= 2;
        }
    }
    fclose(f);
    if (s != NULL) {
        s[len] = '\0';
    }
    return s;
}

/* Cells of a table row "| a | b |" (pipes escaped as \| do not split); -1 if the
 * line does not start and end with an unescaped pipe. */
static inline int md_cells(const char *line, size_t len)
{
    while (len > 0 && (line[len - 1] == ' ' || line[len - 1] == '\r')) {
        len--;
    }
    if (len < 2 || line[0] != '|' || line[len - 1] != '|' || line[len - 2] == '\\') {
        return -1;
    }
    int pipes = 0;
    for (size_t k = 0; k < len; k++) {
        if (line[k] == '|' && (k == 0 || line[k - 1] != '\\')) {
            pipes++;
        }
    }
    return pipes - 1;
}

/* Number of malformed tables in text (each reported on stderr with `name` and the
 * line); *tables counts the tables seen. */
static inline int md_tables_bad(const char *text, const char *name, int *tables)
{
    int bad = 0, lineno = 0;
    *tables = 0;
    const char *p = text;
    while (*p) {
        const char *end = strchr(p, '\n');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        lineno++;
        if (len > 0 && p[0] == '|') {
            /* a table: this line and the following ones that start with a pipe */
            (*tables)++;
            int head = md_cells(p, len), row = 0, first = lineno;
            while (*p == '|') {
                end = strchr(p, '\n');
                len = end ? (size_t)(end - p) : strlen(p);
                int cells = md_cells(p, len);
                int delim_ok = 1;
                if (row == 1) { /* |---|---| */
                    for (size_t k = 0; k < len; k++) {
                        delim_ok &= strchr("|-: ", p[k]) != NULL;
                    }
                }
                if (cells != head || head < 1 || !delim_ok) {
                    fprintf(stderr, "%s:%d: table from line %d: %d cells (header %d)%s: %.*s\n",
                            name, lineno, first, cells, head,
                            delim_ok ? "" : ", not a delimiter row", (int)len, p);
                    bad++;
                }
                row++;
                p = end ? end + 1 : p + len;
                lineno++;
            }
            lineno--;
            if (row < 2) {
                fprintf(stderr, "%s:%d: a table of one row\n", name, first);
                bad++;
            }
            continue;
        }
        p = end ? end + 1 : p + len;
    }
    return bad;
}

#endif

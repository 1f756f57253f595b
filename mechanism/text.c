/* text.c -- sx_text, a growing text buffer filled printf-style, written atomically. */
#include "mechanism.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

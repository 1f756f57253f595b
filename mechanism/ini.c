/* ini.c -- INI files with line numbers for messages, on top of libinih. Lines are
 * counted by our own reader, leading blanks stripped (so indented keys are never taken
 * for continuation lines), over-long lines refused, and reading stops at the first
 * error so that the message is always about the earliest bad line. */
#include "mechanism.h"

#include <errno.h>
#include <ini.h>
#include <stdio.h>
#include <string.h>

typedef struct ini_state {
    FILE *file;
    const char *name;
    sx_ini_key_fn on_key;
    sx_ini_section_fn on_section;
    void *user;
    int lineno;
    int error_line; /* first error: over-long line or a handler's */
    int stop;
    char *err;
    size_t errlen;
} ini_state;

static char *read_line(char *str, int num, void *stream)
{
    ini_state *s = stream;
    if (s->stop || fgets(str, num, s->file) == NULL) {
        return NULL;
    }
    s->lineno++;
    size_t len = strlen(str);
    if (len > 0 && str[len - 1] != '\n' && !feof(s->file)) {
        snprintf(s->err, s->errlen, "%s:%d: line longer than %d characters", s->name, s->lineno,
                 num - 2);
        s->error_line = s->lineno;
        s->stop = 1;
        return NULL;
    }
    size_t lead = strspn(str, " \t");
    if (lead > 0) {
        memmove(str, str + lead, len - lead + 1);
    }
    if (str[0] == '[' && s->on_section != NULL) {
        char section[64];
        size_t n = strcspn(str + 1, "]\r\n");
        if (str[1 + n] == ']' && n < sizeof section) {
            memcpy(section, str + 1, n);
            section[n] = '\0';
            s->on_section(s->user, section, s->lineno);
        }
    }
    return str;
}

static int on_pair(void *user, const char *section, const char *name, const char *value)
{
    ini_state *s = user;
    if (s->stop) {
        return 1;
    }
    if (s->on_key(s->user, section, name, value, s->lineno) != 0) {
        s->error_line = s->lineno;
        s->stop = 1;
    }
    return 1;
}

sx_status sx_ini_parse(FILE *file, const char *name, sx_ini_key_fn on_key,
                       sx_ini_section_fn on_section, void *user, char *err, size_t errlen)
{
    ini_state s = {file, name, on_key, on_section, user, 0, 0, 0, err, errlen};
    int rc = ini_parse_stream(read_line, &s, on_pair, &s);
    if (ferror(file)) {
        snprintf(err, errlen, "%s:%d: read error: %s", name, s.lineno, strerror(errno));
        return SX_ERR_IO;
    }
    if (rc < 0) {
        snprintf(err, errlen, "%s:0: the INI parser failed (%d)", name, rc);
        return SX_ERR_IO;
    }
    if (rc > 0 && (s.error_line == 0 || rc < s.error_line)) {
        snprintf(err, errlen, "%s:%d: syntax: expected 'key = value', '[section]' or a comment",
                 name, rc);
        return SX_ERR_INPUT;
    }
    return s.error_line != 0 ? SX_ERR_INPUT : SX_OK;
}

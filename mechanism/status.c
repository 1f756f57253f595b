/* status.c -- the messages and exit codes of the status codes (SX_STATUS_LIST). */
#include "mechanism.h"

#include <stddef.h>

static const char *const status_messages[] = {
#define SX_STATUS_TEXT(name, msg) msg,
    SX_STATUS_LIST(SX_STATUS_TEXT)
#undef SX_STATUS_TEXT
};

const char *sx_status_message(sx_status status)
{
    size_t n = sizeof status_messages / sizeof status_messages[0];
    if ((size_t)status >= n) {
        return "unknown status";
    }
    return status_messages[status];
}

int sx_status_exit_code(sx_status status)
{
    if (status == SX_OK) {
        return 0;
    }
    if (status == SX_ERR_INTERRUPTED) {
        return 130;
    }
    return status == SX_ERR_INPUT ? 2 : 1;
}

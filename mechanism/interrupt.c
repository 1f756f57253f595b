/* interrupt.c -- SIGINT/SIGTERM become a flag that long loops poll, so an interrupted
 * run stops cleanly (temporary files removed, nothing complete-looking left behind). */
#include "mechanism.h"

#include <signal.h>
#include <string.h>

static volatile sig_atomic_t interrupt_signal = 0;

static void on_signal(int sig)
{
    interrupt_signal = sig;
}

void sx_interrupt_install(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int sx_interrupted(void)
{
    return (int)interrupt_signal;
}

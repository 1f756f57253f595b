/* interrupt.c -- SIGINT/SIGTERM become a flag that long loops poll, so an interrupted
 * run stops cleanly (temporary files removed, nothing complete-looking left behind);
 * the handler also writes a byte into a self-pipe, so that a process waiting on its
 * children can poll() it without a check-then-block race. Once the run has cleaned up,
 * sx_interrupt_reraise() ends the process by the same signal (default action), so that
 * shells, make and xargs see "killed by signal" (bash's $? = 128 + the signal). */
#include "mechanism.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static volatile sig_atomic_t interrupt_signal = 0;
static int interrupt_pipe[2] = {-1, -1};

static void on_signal(int sig)
{
    interrupt_signal = sig;
    if (interrupt_pipe[1] >= 0) {
        int saved = errno;
        ssize_t n = write(interrupt_pipe[1], "", 1); /* non-blocking: a full pipe is fine */
        (void)n;
        errno = saved;
    }
}

void sx_interrupt_install(void)
{
    if (interrupt_pipe[0] < 0 && pipe(interrupt_pipe) == 0) {
        for (int i = 0; i < 2; i++) {
            fcntl(interrupt_pipe[i], F_SETFD, FD_CLOEXEC);
            fcntl(interrupt_pipe[i], F_SETFL, fcntl(interrupt_pipe[i], F_GETFL) | O_NONBLOCK);
        }
    }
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

int sx_interrupt_fd(void)
{
    return interrupt_pipe[0];
}

void sx_interrupt_drain(void)
{
    char buf[64];
    while (interrupt_pipe[0] >= 0 && read(interrupt_pipe[0], buf, sizeof buf) > 0) {
    }
}

void sx_interrupt_reraise(void)
{
    int sig = (int)interrupt_signal;
    if (sig == 0) {
        return;
    }
    fflush(NULL);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = SIG_DFL;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, NULL);
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, sig);
    sigprocmask(SIG_UNBLOCK, &set, NULL);
    raise(sig);
}

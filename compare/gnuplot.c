/* gnuplot.c -- gnuplot started and waited for, and a figure's two formats in its script
 * (compare_report.h): the bottom layer of
 * compare (sx_compare_diff), so that the study's plots (plots.c), a linkage file's compare
 * (linkage_compare.c), the benchmark and the drive comparison share one child handling. */
#include "compare_report.h"

#include "mechanism.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <sys/wait.h>
#include <unistd.h>

void sx_compare_gnuplot_figure(sx_text *g, const char *name, const char *size, const char *body)
{
    sx_text_printf(g, "if (strstrt(FORMATS, 'png') > 0) {\n"
                      "set terminal pngcairo size %s noenhanced font ',10'\n"
                      "set output 'plots/%s.png'\n%s\nset output\n}\n"
                      "if (strstrt(FORMATS, 'svg') > 0) {\n"
                      "set terminal svg size %s noenhanced dynamic\n"
                      "set output 'plots/%s.svg'\n%s\nset output\n}\n\n",
                   size, name, body, size, name, body);
}

/* Start gnuplot in dir on plots/plots.gp for one format; output to
 * plots/gnuplot-FORMAT.log. Returns the child's pid, or -1. */
pid_t sx_compare_gnuplot_start(const char *dir, const char *variable, const char *format,
                               const char *script, const char *log_dir)
{
    pid_t pid = fork();
    if (pid != 0) {
        return pid;
    }
    if (chdir(dir) != 0) {
        _exit(126);
    }
    char log[256], expr[64];
    snprintf(log, sizeof log, "%s/gnuplot-%s.log", log_dir, format);
    snprintf(expr, sizeof expr, "%s='%s'", variable, format);
    int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
        dup2(fd, 2);
        dup2(fd, 1);
        close(fd);
    }
    execlp("gnuplot", "gnuplot", "-e", expr, script, (char *)NULL);
    _exit(127);
}

/* Exit status of a child, 127 if gnuplot could not be started. A SIGINT/SIGTERM of ours
 * is passed on to it (SIGTERM) and it is still waited for: no gnuplot left running. The
 * wait polls (20 ms, or at once on the interrupt pipe), never blocks past a signal. */
int sx_compare_gnuplot_wait(pid_t pid)
{
    if (pid < 0) {
        return -1;
    }
    int status = 0, told = 0;
    for (;;) {
        pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid) {
            break;
        }
        if (r < 0 && errno != EINTR) {
            return -1;
        }
        if (sx_interrupted() && !told) {
            kill(pid, SIGTERM);
            told = 1;
        }
        struct pollfd pf = {sx_interrupt_fd(), POLLIN, 0};
        if (poll(&pf, 1, 20) > 0) {
            sx_interrupt_drain();
        }
    }
    if (WIFEXITED(status)) {
        return WEXITSTATUS(status);
    }
    return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

/* worker.c -- the finest rung of the ladder in a forked worker process: it runs the
 * model, writes its run directory and sends its status, figures and message back
 * through a pipe; the parent reads the result back from the files. A signalled parent
 * forwards SIGTERM to it and waits: the worker is never left running. */
#include "models.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

/* The finest rung in a child process: it runs the model, writes its directory and
 * sends back its status, figures and message through a pipe. */
typedef struct child_report {
    sx_status status;
    sx_compare_run_info info;
    char msg[SX_ERRLEN];
} child_report;

sx_status sx_compare_worker_start(const sx_case *c, const sx_topology *topo,
                             const sx_compare_study_options *opt, size_t level, sx_compare_worker *job,
                             char *err, size_t errlen)
{
    int fds[2];
    if (pipe(fds) != 0) {
        snprintf(err, errlen, "pipe: %s", strerror(errno));
        return SX_ERR_IO;
    }
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        close(fds[0]);
        close(fds[1]);
        snprintf(err, errlen, "fork: %s", strerror(errno));
        return SX_ERR_IO;
    }
    if (pid == 0) {
        close(fds[0]);
        child_report rep;
        memset(&rep, 0, sizeof rep);
        sx_result *r = sx_result_create(topo);
        cJSON *summary = NULL;
        rep.status = r ? sx_compare_model_ladder(opt->ladder, c, topo, opt->dt[level], r,
                                                 &rep.info, &summary, rep.msg, sizeof rep.msg)
                       : SX_ERR_NOMEM;
        if (rep.status == SX_OK) {
            rep.status = sx_compare_run_write(c, topo, r, &rep.info, summary, opt, rep.msg, sizeof rep.msg);
        }
        const char *p = (const char *)&rep;
        size_t left = sizeof rep;
        while (left > 0) {
            ssize_t n = write(fds[1], p, left);
            if (n <= 0) {
                if (n < 0 && errno == EINTR) {
                    continue;
                }
                break;
            }
            p += n;
            left -= (size_t)n;
        }
        _exit(0);
    }
    close(fds[1]);
    job->pid = pid;
    job->fd = fds[0];
    return SX_OK;
}

/* Wait for the child, read its report and its result back from its directory. */
sx_status sx_compare_worker_finish(sx_compare_worker *job, const sx_compare_study_options *opt,
                              sx_compare_level *lv, sx_result **result, char *err, size_t errlen)
{
    child_report rep;
    char *p = (char *)&rep;
    size_t got = 0;
    int forwarded = 0;
    while (got < sizeof rep) {
        ssize_t n = read(job->fd, p + got, sizeof rep - got);
        if (n <= 0) {
            if (n < 0 && errno == EINTR) {
                if (sx_interrupted() && !forwarded) { /* the worker stops and reports */
                    kill(job->pid, SIGTERM);
                    forwarded = 1;
                }
                continue;
            }
            break;
        }
        got += (size_t)n;
    }
    close(job->fd);
    job->fd = -1;
    int status = 0;
    while (waitpid(job->pid, &status, 0) < 0 && errno == EINTR) {
    }
    job->pid = -1;
    if (got != sizeof rep) {
        snprintf(err, errlen, "the child process of the finest rung died (status %d)", status);
        return SX_ERR_IO;
    }
    lv->run = rep.info;
    if (rep.status != SX_OK) {
        snprintf(err, errlen, "%s at dt = %g s: %s", rep.info.label, rep.info.dt, rep.msg);
        return rep.status;
    }
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/%s", opt->output_dir, rep.info.label);
    sx_result *r = NULL;
    sx_topology *t = NULL;
    sx_status st = sx_result_read(dir, &r, &t, err, errlen);
    sx_topology_destroy(t);
    if (st != SX_OK) {
        return st;
    }
    sx_result_destroy(*result);
    *result = r;
    return SX_OK;
}


void sx_compare_worker_stop(sx_compare_worker *job)
{
    if (job->pid <= 0) {
        return;
    }
    kill(job->pid, SIGTERM); /* ours: stop it and wait, never leave it behind */
    close(job->fd);
    int status = 0;
    while (waitpid(job->pid, &status, 0) < 0 && errno == EINTR) {
    }
    job->pid = -1;
}

/* atomic.c -- output files that never look complete before they are: each written to
 * a temporary name in the target directory and renamed into place; directories
 * created with their parents. */
#include "mechanism_internal.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

sx_status sx_mkdir_p(const char *dir, char *err, size_t errlen)
{
    char buf[4096];
    if (snprintf(buf, sizeof buf, "%s", dir) >= (int)sizeof buf) {
        snprintf(err, errlen, "%s: directory name too long", dir);
        return SX_ERR_IO;
    }
    for (char *p = buf + 1; *p; p++) {
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                snprintf(err, errlen, "%s: cannot create directory: %s", buf, strerror(errno));
                return SX_ERR_IO;
            }
            *p = '/';
        }
    }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
        snprintf(err, errlen, "%s: cannot create directory: %s", buf, strerror(errno));
        return SX_ERR_IO;
    }
    struct stat st;
    if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s: not a directory", buf);
        return SX_ERR_IO;
    }
    return SX_OK;
}

sx_status sx_atomic_open(sx_atomic_file *af, const char *dir, const char *name, char *err,
                         size_t errlen)
{
    if (snprintf(af->final, sizeof af->final, "%s/%s", dir, name) >= (int)sizeof af->final ||
        snprintf(af->tmp, sizeof af->tmp, "%s/.%s.partial.XXXXXX", dir, name) >=
            (int)sizeof af->tmp) {
        snprintf(err, errlen, "%s/%s: path too long", dir, name);
        return SX_ERR_IO;
    }
    /* A symbolic link is kept: a link to a regular file has that file replaced, a link
     * to anything else (/dev/stdout -> a pipe or terminal) and a device or FIFO
     * (/dev/full) are written in place, never renamed over. */
    struct stat sb;
    af->direct = 0;
    af->write_errno = 0;
    if (lstat(af->final, &sb) == 0 && S_ISLNK(sb.st_mode)) {
        /* stat follows the kernel's magic links (/proc/self/fd/1 -> pipe:[..]) too; a
         * link into /proc (/dev/stdout) names an open file: written in place */
        char target[16] = "";
        const ssize_t tn = readlink(af->final, target, sizeof target - 1);
        const int proc = tn >= 6 && strncmp(target, "/proc/", 6) == 0;
        char *real = !proc && stat(af->final, &sb) == 0 && S_ISREG(sb.st_mode)
                         ? realpath(af->final, NULL)
                         : NULL;
        if (real != NULL) {
            const char *slash = strrchr(real, '/');
            const int cut = slash ? (int)(slash - real) : 0;
            if (snprintf(af->final, sizeof af->final, "%s", real) >= (int)sizeof af->final ||
                snprintf(af->tmp, sizeof af->tmp, "%.*s/.%s.partial.XXXXXX", cut, real,
                         slash ? slash + 1 : real) >= (int)sizeof af->tmp) {
                free(real);
                snprintf(err, errlen, "%s/%s: path too long", dir, name);
                return SX_ERR_IO;
            }
        } else if (stat(af->final, &sb) == 0) {
            af->direct = 1; /* not a regular file, or one realpath cannot name */
        }
        free(real);
    } else if (stat(af->final, &sb) == 0 && !S_ISREG(sb.st_mode) && !S_ISDIR(sb.st_mode)) {
        af->direct = 1;
    }
    if (af->direct) {
        /* after what this process has printed so far (/dev/stdout into a file) */
        fflush(stdout);
        af->f = fopen(af->final, "a");
        if (af->f == NULL) {
            snprintf(err, errlen, "%s: cannot open for writing: %s", af->final, strerror(errno));
            return SX_ERR_IO;
        }
        return SX_OK;
    }
    int fd = mkstemp(af->tmp);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot create file: %s", af->final, strerror(errno));
        return SX_ERR_IO;
    }
    /* mkstemp creates 0600; a result file gets what open(2) would give: 0666 less the
     * umask (umask(2) reads it only by setting it: set and restored at once) */
    const mode_t mask = umask(022);
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0) {
        const int saved = errno;
        close(fd);
        unlink(af->tmp);
        snprintf(err, errlen, "%s: cannot set the file mode: %s", af->final, strerror(saved));
        return SX_ERR_IO;
    }
    af->f = fdopen(fd, "w");
    if (af->f == NULL) {
        close(fd);
        unlink(af->tmp);
        snprintf(err, errlen, "%s: cannot open file: %s", af->final, strerror(errno));
        return SX_ERR_IO;
    }
    return SX_OK;
}

void sx_atomic_write(sx_atomic_file *af, const char *buf, size_t len)
{
    if (af->write_errno != 0 || fflush(af->f) != 0) {
        af->write_errno = af->write_errno ? af->write_errno : errno ? errno : EIO;
        return;
    }
    while (len > 0) {
        const ssize_t n = write(fileno(af->f), buf, len);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            af->write_errno = n < 0 ? errno : EIO;
            return;
        }
        buf += n;
        len -= (size_t)n;
    }
}

sx_status sx_atomic_close(sx_atomic_file *af, char *err, size_t errlen)
{
    /* No fsync: rename(2) already guarantees that a crash of the process never leaves
     * a partial file under the final name; fsync (tens of ms here) would only add
     * durability across a power loss. */
    int bad = af->write_errno != 0 || ferror(af->f) || fflush(af->f) != 0;
    int saved = af->write_errno ? af->write_errno : errno;
    if (fclose(af->f) != 0 && !bad) {
        bad = 1;
        saved = errno;
    }
    af->f = NULL;
    if (bad) {
        sx_atomic_discard(af);
        snprintf(err, errlen, "%s: write failed: %s", af->final, strerror(saved ? saved : EIO));
        return SX_ERR_IO;
    }
    return SX_OK;
}

sx_status sx_atomic_rename(sx_atomic_file *af, char *err, size_t errlen)
{
    if (af->direct) {
        return SX_OK;
    }
    /* A previous result is first renamed aside (to a fresh name beside it), then the new
     * file is renamed onto the free name and only then is the old one unlinked; a failed
     * rename puts the old one back, so a previous result is never lost. Not renaming over
     * it keeps ext4 from starting the new file's writeback (auto_da_alloc, which made the
     * unlink of the replaced file wait ~35 ms for the paper case's CSVs on this VM); an
     * unlinked file's dirty pages are only dropped. For an instant the name is missing;
     * it never names a partial file. */
    char aside[sizeof af->tmp];
    int have_aside = 0;
    struct stat sb;
    if (lstat(af->final, &sb) == 0 && S_ISREG(sb.st_mode)) {
        /* the temporary name with its random part, and ".old": unique in the directory */
        if (snprintf(aside, sizeof aside, "%s.old", af->tmp) >= (int)sizeof aside) {
            unlink(af->tmp);
            snprintf(err, errlen, "%s: path too long", af->final);
            return SX_ERR_IO;
        }
        if (rename(af->final, aside) != 0) {
            const int saved = errno;
            unlink(af->tmp);
            snprintf(err, errlen, "%s: cannot move the previous file aside: %s", af->final,
                     strerror(saved));
            return SX_ERR_IO;
        }
        have_aside = 1;
    }
    if (rename(af->tmp, af->final) != 0) {
        const int saved = errno;
        unlink(af->tmp);
        if (have_aside && rename(aside, af->final) != 0) {
            snprintf(err, errlen,
                     "%s: cannot rename into place: %s; the previous file is kept as %s",
                     af->final, strerror(saved), aside);
            return SX_ERR_IO;
        }
        snprintf(err, errlen, "%s: cannot rename into place: %s (the previous file is kept)",
                 af->final, strerror(saved));
        return SX_ERR_IO;
    }
    if (have_aside) {
        unlink(aside);
    }
    return SX_OK;
}

sx_status sx_atomic_commit(sx_atomic_file *af, char *err, size_t errlen)
{
    sx_status st = sx_atomic_close(af, err, errlen);
    return st == SX_OK ? sx_atomic_rename(af, err, errlen) : st;
}

void sx_atomic_discard(sx_atomic_file *af)
{
    if (!af->direct) {
        unlink(af->tmp);
    }
}

void sx_atomic_abandon(sx_atomic_file *af)
{
    fclose(af->f);
    af->f = NULL;
    sx_atomic_discard(af);
}

sx_status sx_write_file_atomic(const char *dir, const char *name, const char *text, char *err,
                               size_t errlen)
{
    sx_atomic_file af;
    sx_status st = sx_mkdir_p(dir, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    st = sx_atomic_open(&af, dir, name, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    fputs(text, af.f);
    return sx_atomic_commit(&af, err, errlen);
}


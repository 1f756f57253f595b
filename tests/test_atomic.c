/* test_atomic.c -- the atomic writer keeps a previous result when the new one cannot be
 * renamed into place, leaves no temporary file behind, and gives new files the mode
 * open(2) would (0666 less the umask). rename(2) is wrapped (-Wl,--wrap=rename) so that
 * a test can make the rename into place fail. */
#include "mechanism.h"
#include "sx_test.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int __real_rename(const char *from, const char *to);
int __wrap_rename(const char *from, const char *to);

static int fail_rename_into_place; /* fail renames of a temporary file onto its name */

int __wrap_rename(const char *from, const char *to)
{
    const size_t n = strlen(from);
    const int into_place = strstr(from, ".partial.") != NULL &&
                           !(n > 4 && strcmp(from + n - 4, ".old") == 0);
    if (fail_rename_into_place && into_place) {
        errno = EXDEV;
        return -1;
    }
    return __real_rename(from, to);
}

static void read_file(const char *path, char *buf, size_t len)
{
    buf[0] = '\0';
    FILE *f = fopen(path, "r");
    if (f != NULL) {
        const size_t k = fread(buf, 1, len - 1, f);
        buf[k] = '\0';
        fclose(f);
    }
}

static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    for (struct dirent *e; d != NULL && (e = readdir(d)) != NULL;) {
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    }
    if (d != NULL) {
        closedir(d);
    }
    return n;
}

int main(void)
{
    char dir[] = "/tmp/sx_test_atomic.XXXXXX";
    if (mkdtemp(dir) == NULL) {
        perror("mkdtemp");
        return 1;
    }
    char path[512], buf[64], err[512];
    snprintf(path, sizeof path, "%s/result.csv", dir);

    /* a new file: mode 0666 less the umask */
    umask(027);
    sx_test_true(sx_write_file_atomic(dir, "result.csv", "first\n", err, sizeof err) == SX_OK,
                 "first write: %s", err);
    struct stat sb = {0};
    sx_test_true(stat(path, &sb) == 0, "%s exists", path);
    sx_test_true((sb.st_mode & 0777) == 0640,
                 "mode under umask 027: %o, expected 640", (unsigned)(sb.st_mode & 0777));
    umask(022);

    /* the rename into place fails: an error, the previous result kept, nothing left over */
    fail_rename_into_place = 1;
    const sx_status st = sx_write_file_atomic(dir, "result.csv", "second\n", err, sizeof err);
    fail_rename_into_place = 0;
    sx_test_true(st != SX_OK, "a failed rename is reported");
    sx_test_true(strstr(err, "result.csv") != NULL && strstr(err, "kept") != NULL,
                 "the message names the file and says the previous one is kept: %s", err);
    read_file(path, buf, sizeof buf);
    sx_test_true(strcmp(buf, "first\n") == 0, "previous result kept: '%s'", buf);
    int entries = count_entries(dir);
    sx_test_true(entries == 1, "no temporary file left: %d entries", entries);

    /* a replacement that succeeds: the new content, nothing left over */
    sx_test_true(sx_write_file_atomic(dir, "result.csv", "third\n", err, sizeof err) == SX_OK,
                 "replacing write: %s", err);
    read_file(path, buf, sizeof buf);
    sx_test_true(strcmp(buf, "third\n") == 0, "replaced: '%s'", buf);
    entries = count_entries(dir);
    sx_test_true(entries == 1, "no aside file left: %d entries", entries);

    unlink(path);
    rmdir(dir);
    return sx_test_summary("test_atomic");
}

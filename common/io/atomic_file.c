/* Atomic file writing (see atomic_file.h). */
#include "io/atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Keeps the first failure; removes the temporary file. */
static int record(atomic_file_t *af, int err, const char *what, const char *path)
{
    if (af->err == 0) {
        af->err = err;
        /* A very long path is cut short in the message (its return value
         * is looked at only to say so to the compiler). */
        if (snprintf(af->msg, sizeof af->msg, "%s %s: %s", what, path, strerror(err)) < 0) af->msg[0] = '\0';
    }
    if (af->fd >= 0) {
        (void)close(af->fd);
        af->fd = -1;
    }
    if (af->tmp[0] != '\0') {
        (void)unlink(af->tmp);
        af->tmp[0] = '\0';
    }
    errno = af->err;
    return -1;
}

int atomic_file_begin(atomic_file_t *af, const char *path, unsigned flags)
{
    af->fd = -1;
    af->flags = flags;
    af->err = 0;
    af->path = path;
    af->tmp[0] = '\0';
    af->msg[0] = '\0';
    int n = snprintf(af->tmp, sizeof af->tmp, "%s.tmp.XXXXXX", path);
    if (n < 0 || (size_t)n >= sizeof af->tmp) {
        af->tmp[0] = '\0';
        return record(af, ENAMETOOLONG, "temporary file name for", path);
    }
    af->fd = mkostemp(af->tmp, O_CLOEXEC);
    if (af->fd < 0) {
        const int e = errno;
        char shown[ATOMIC_FILE_PATH_MAX];   /* the template: a failed mkstemp leaves its last try */
        if (snprintf(shown, sizeof shown, "%s.tmp.XXXXXX", path) < 0) shown[0] = '\0';
        af->tmp[0] = '\0';   /* nothing was created */
        return record(af, e, "cannot create temporary file", shown);
    }
    return 0;
}

int atomic_file_write(atomic_file_t *af, const void *buf, size_t len)
{
    const char *p = (const char *)buf;
    if (af->err != 0) {
        errno = af->err;
        return -1;
    }
    while (len > 0) {
        ssize_t w = write(af->fd, p, len);
        if (w < 0) {
            if (errno == EINTR) continue;
            return record(af, errno, "write", af->tmp);
        }
        p += w;
        len -= (size_t)w;
    }
    return 0;
}

int atomic_file_fd(const atomic_file_t *af) { return af->fd; }

int atomic_file_fail(atomic_file_t *af, int err, const char *what)
{
    return record(af, err, what, af->tmp[0] ? af->tmp : af->path);
}

int atomic_file_commit(atomic_file_t *af)
{
    if (af->err != 0) {
        errno = af->err;
        return -1;
    }
    if (fsync(af->fd) != 0) return record(af, errno, "fsync", af->tmp);
    /* mkstemp creates 0600; the files are meant to be read by others (as
     * open(..., 0644) under the usual umask 022 made them before). */
    if (fchmod(af->fd, 0644) != 0) return record(af, errno, "fchmod", af->tmp);
    const int fd = af->fd;
    af->fd = -1;
    if (close(fd) != 0) return record(af, errno, "close", af->tmp);
    if (rename(af->tmp, af->path) != 0) return record(af, errno, "rename to", af->path);
    af->tmp[0] = '\0';
    if (af->flags & ATOMIC_FILE_SYNC_DIR) {
        char dir[ATOMIC_FILE_PATH_MAX];
        if (snprintf(dir, sizeof dir, "%s", af->path) < 0) dir[0] = '\0';
        const char *dname = dirname(dir);
        /* A directory that cannot be opened for reading (mode -wx) still
         * took the rename; only its fsync is skipped then. */
        const int dfd = open(dname, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (dfd >= 0) {
            if (fsync(dfd) != 0) {
                const int e = errno;
                (void)close(dfd);
                return record(af, e, "fsync of directory", dname);
            }
            if (close(dfd) != 0) return record(af, errno, "close of directory", dname);
        }
    }
    return 0;
}

void atomic_file_abort(atomic_file_t *af)
{
    const int saved = errno;
    if (af->fd >= 0) (void)close(af->fd);
    af->fd = -1;
    if (af->tmp[0] != '\0') (void)unlink(af->tmp);
    af->tmp[0] = '\0';
    errno = saved;
}

int atomic_file_write_all(const char *path, const void *buf, size_t len, unsigned flags, char *msg,
                          size_t msg_cap)
{
    atomic_file_t af;
    int rc = atomic_file_begin(&af, path, flags);
    if (rc == 0) rc = atomic_file_write(&af, buf, len);
    if (rc == 0) rc = atomic_file_commit(&af);
    if (rc != 0) {
        const int e = af.err;
        if (msg != NULL && msg_cap > 0 && snprintf(msg, msg_cap, "%s", af.msg) < 0) msg[0] = '\0';
        atomic_file_abort(&af);
        errno = e;
    }
    return rc;
}

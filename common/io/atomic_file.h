/* Atomic file writing: the bytes go to a temporary file beside the target
 * (PATH.tmp.XXXXXX from mkstemp, so rename() stays within one file system),
 * which is fsync'ed, given mode 0644 and renamed over PATH; with
 * ATOMIC_FILE_SYNC_DIR the directory is fsync'ed too, so the rename itself
 * is durable. Readers see the old file or the whole new one, never a part.
 * On any failure the temporary file is removed and the message names the
 * path and the call that failed.
 *
 * No heap and no stdio (the executive's flight recorder and bench's
 * LD_PRELOAD allocation counter use it); C and C++. */
#ifndef COMMON_IO_ATOMIC_FILE_H
#define COMMON_IO_ATOMIC_FILE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define ATOMIC_FILE_PATH_MAX 4096   /* bytes of PATH.tmp.XXXXXX, NUL included */
#define ATOMIC_FILE_MSG_LEN  512

/* Flags of atomic_file_begin / atomic_file_write_all. */
#define ATOMIC_FILE_SYNC_DIR 1u     /* fsync the target's directory after the rename */

typedef struct {
    int fd;                            /* the temporary file; -1 when none is open */
    unsigned flags;
    int err;                           /* errno of the first failure, 0 while none */
    const char *path;                  /* the target (the caller's string, kept until commit/abort) */
    char tmp[ATOMIC_FILE_PATH_MAX];    /* the temporary file's path */
    char msg[ATOMIC_FILE_MSG_LEN];     /* "CALL PATH: strerror" of the first failure, "" while none */
} atomic_file_t;

/* Creates the temporary file. 0, or -1 with errno, af->err and af->msg set
 * (nothing is left behind). */
int atomic_file_begin(atomic_file_t *af, const char *path, unsigned flags);

/* Appends len bytes (short writes and EINTR retried). 0, or -1 with errno,
 * af->err and af->msg set; the first failure sticks, and commit then
 * removes the temporary file. */
int atomic_file_write(atomic_file_t *af, const void *buf, size_t len);

/* The temporary file's descriptor, for a caller with its own buffered
 * writes; such a caller passes a write error on by atomic_file_fail. */
int atomic_file_fd(const atomic_file_t *af);

/* Records a failure the caller met (err = errno, what = the call), which
 * makes commit fail. Returns -1. */
int atomic_file_fail(atomic_file_t *af, int err, const char *what);

/* fsync, fchmod 0644, close, rename over the target (and fsync of the
 * directory with ATOMIC_FILE_SYNC_DIR). 0, or -1 with errno, af->err and
 * af->msg set and the temporary file removed. */
int atomic_file_commit(atomic_file_t *af);

/* Closes and removes the temporary file (no-op after commit). */
void atomic_file_abort(atomic_file_t *af);

/* begin + write + commit of one buffer. 0, or -1 with errno set and the
 * message copied to msg (when msg is not NULL). */
int atomic_file_write_all(const char *path, const void *buf, size_t len, unsigned flags, char *msg,
                          size_t msg_cap);

#ifdef __cplusplus
}
#endif
#endif

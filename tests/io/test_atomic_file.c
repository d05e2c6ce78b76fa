/* Tests of common/io/atomic_file: content and mode of a written file, a
 * replaced file, and that every failure (missing directory, a write error
 * the caller reports, abort, a name too long) leaves the old file as it was
 * and no temporary file behind, with errno and a message naming the path. */
#include "io/atomic_file.h"
#include "tap.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char g_dir[64];

/* Number of directory entries other than . and .. */
static int entries(const char *dir)
{
    int n = 0;
    DIR *d = opendir(dir);
    struct dirent *e;
    if (!d) return -1;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) n++;
    closedir(d);
    return n;
}

static int has_content(const char *path, const char *want)
{
    char buf[256];
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return strcmp(buf, want) == 0;
}

int main(void)
{
    char path[128], msg[ATOMIC_FILE_MSG_LEN];
    struct stat st;
    snprintf(g_dir, sizeof g_dir, "/tmp/atomic_file_test_XXXXXX");
    if (!mkdtemp(g_dir)) {
        printf("not ok - mkdtemp: %s\n", strerror(errno));
        return 1;
    }
    snprintf(path, sizeof path, "%s/out.txt", g_dir);

    tap_begin("write_all creates the file, mode 0644, nothing else left");
    CHECK(atomic_file_write_all(path, "one\n", 4, 0, msg, sizeof msg) == 0, "write_all: %s", msg);
    CHECK(has_content(path, "one\n"), "content");
    CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0644, "mode %o", (unsigned)(st.st_mode & 0777));
    CHECK(entries(g_dir) == 1, "%d entries in %s", entries(g_dir), g_dir);
    tap_end();

    tap_begin("write_all replaces an existing file, with the directory fsync'ed");
    CHECK(atomic_file_write_all(path, "two\n", 4, ATOMIC_FILE_SYNC_DIR, msg, sizeof msg) == 0, "write_all: %s", msg);
    CHECK(has_content(path, "two\n"), "content");
    CHECK(entries(g_dir) == 1, "%d entries", entries(g_dir));
    tap_end();

    tap_begin("a missing directory fails with ENOENT, the path in the message");
    {
        char bad[160];
        snprintf(bad, sizeof bad, "%s/no-such-dir/out.txt", g_dir);
        errno = 0;
        CHECK(atomic_file_write_all(bad, "x", 1, 0, msg, sizeof msg) == -1, "succeeded");
        CHECK(errno == ENOENT, "errno %d", errno);
        CHECK(strstr(msg, bad) != NULL && strstr(msg, "cannot create temporary file") != NULL, "message '%s'", msg);
        CHECK(entries(g_dir) == 1, "%d entries", entries(g_dir));
    }
    tap_end();

    tap_begin("a failure reported by the caller: commit fails, old file kept, no temporary");
    {
        atomic_file_t af;
        CHECK(atomic_file_begin(&af, path, 0) == 0, "begin: %s", af.msg);
        CHECK(atomic_file_write(&af, "partial", 7) == 0, "write: %s", af.msg);
        CHECK(entries(g_dir) == 2, "temporary file not beside the target (%d entries)", entries(g_dir));
        CHECK(atomic_file_fail(&af, EIO, "write") == -1, "fail returned");
        CHECK(atomic_file_write(&af, "more", 4) == -1 && errno == EIO, "write after a failure succeeded");
        errno = 0;
        CHECK(atomic_file_commit(&af) == -1 && errno == EIO, "commit: errno %d", errno);
        CHECK(strstr(af.msg, "write ") == af.msg && strstr(af.msg, g_dir) != NULL, "message '%s'", af.msg);
        atomic_file_abort(&af);
        CHECK(has_content(path, "two\n"), "old content lost");
        CHECK(entries(g_dir) == 1, "%d entries", entries(g_dir));
    }
    tap_end();

    tap_begin("abort removes the temporary file and keeps the old one");
    {
        atomic_file_t af;
        CHECK(atomic_file_begin(&af, path, 0) == 0, "begin: %s", af.msg);
        CHECK(atomic_file_write(&af, "three\n", 6) == 0, "write: %s", af.msg);
        CHECK(atomic_file_fd(&af) >= 0, "fd");
        atomic_file_abort(&af);
        atomic_file_abort(&af);   /* twice is harmless */
        CHECK(has_content(path, "two\n"), "old content lost");
        CHECK(entries(g_dir) == 1, "%d entries", entries(g_dir));
    }
    tap_end();

    tap_begin("a name too long fails with ENAMETOOLONG before touching anything");
    {
        static char longp[ATOMIC_FILE_PATH_MAX + 16];
        memset(longp, 'a', sizeof longp - 1);
        longp[sizeof longp - 1] = '\0';
        memcpy(longp, g_dir, strlen(g_dir));
        longp[strlen(g_dir)] = '/';
        errno = 0;
        CHECK(atomic_file_write_all(longp, "x", 1, 0, msg, sizeof msg) == -1 && errno == ENAMETOOLONG, "errno %d",
              errno);
        CHECK(entries(g_dir) == 1, "%d entries", entries(g_dir));
    }
    tap_end();

    unlink(path);
    rmdir(g_dir);
    return tap_done();
}

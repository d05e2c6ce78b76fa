/* common/sig: SIGINT and SIGTERM set sig_stop_received to their number and
 * end a blocking wait with EINTR (no SA_RESTART); SIGPIPE is ignored only
 * when asked (a write to a closed pipe then fails with EPIPE). */
#include "sig/sig_stop.h"
#include "tap.h"

#include <errno.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* In a child: install with flags, write to a pipe whose reader is closed;
 * exit 0 when the write failed with EPIPE, 1 otherwise (or die of SIGPIPE). */
static int child_pipe_write(int flags)
{
    pid_t pid = fork();
    if (pid == 0) {
        int fds[2];
        if (pipe(fds) != 0 || sig_stop_install(flags) != 0) _exit(2);
        close(fds[0]);
        _exit(write(fds[1], "x", 1) < 0 && errno == EPIPE ? 0 : 1);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    return st;
}

int main(void)
{
    tap_begin("sig_stop: SIGTERM and SIGINT set the flag to their number, a sleep ends with EINTR");
    CHECK(sig_stop_received == 0, "flag set before any signal: %d", (int)sig_stop_received);
    CHECK(sig_stop_install(0) == 0, "install failed");
    raise(SIGTERM);
    CHECK(sig_stop_received == SIGTERM, "after SIGTERM: %d", (int)sig_stop_received);
    raise(SIGINT);
    CHECK(sig_stop_received == SIGINT, "after SIGINT: %d", (int)sig_stop_received);
    {
        pid_t parent = getpid(), pid = fork();
        if (pid == 0) {
            struct timespec d = {0, 100000000L};
            nanosleep(&d, NULL);
            kill(parent, SIGTERM);
            _exit(0);
        }
        struct timespec t = {5, 0};
        int r = nanosleep(&t, NULL);
        CHECK(r == -1 && errno == EINTR, "a 5 s sleep was not interrupted (rc %d)", r);
        CHECK(sig_stop_received == SIGTERM, "after the child's SIGTERM: %d", (int)sig_stop_received);
        waitpid(pid, NULL, 0);
    }
    tap_end();

    tap_begin("sig_stop: SIGPIPE ignored with SIG_STOP_IGNORE_SIGPIPE (EPIPE), default otherwise");
    {
        int st = child_pipe_write(SIG_STOP_IGNORE_SIGPIPE);
        CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0, "ignored: status 0x%x", st);
        st = child_pipe_write(0);
        CHECK(WIFSIGNALED(st) && WTERMSIG(st) == SIGPIPE, "not ignored: status 0x%x", st);
    }
    tap_end();
    return tap_done();
}

/* alloc_count.so: counts heap calls inside a real-time loop, by LD_PRELOAD on
 * the real program (make bench, issue 5 item 2: "heap allocations inside the
 * loop, counted by a malloc hook: must be 0").
 *
 *   ALLOC_COUNT_OUT=FILE LD_PRELOAD=build/bench/alloc_count.so PROGRAM ...
 *
 * Interposes malloc, calloc, realloc, free, posix_memalign, aligned_alloc,
 * memalign, valloc and pvalloc (forwarded to glibc's __libc_* functions, so
 * nothing here allocates or recurses), and clock_nanosleep (forwarded to the
 * next definition, glibc's). A loop that is paced by clock_nanosleep is cut
 * into ticks by its sleeps: a call made by a thread between the return of one
 * of its sleeps and the start of its next sleep belongs to a tick of that
 * thread's loop ("in_ticks"). Calls before a thread's first sleep are
 * set-up ("before_first_sleep"); calls after its last sleep are the exit path
 * ("after_last_sleep": the last tick's work and everything up to exit, not
 * counted as in the loop). Threads that never sleep are counted apart
 * ("other_threads_after_first_sleep": after some thread's first sleep; otherwise
 * in before_first_sleep).
 *
 * At exit (destructor) the counts go to $ALLOC_COUNT_OUT as JSON (written
 * atomically by common/io/atomic_file.c, which allocates nothing); with ALLOC_COUNT_OUT unset, to stderr. Allocation calls:
 * malloc, calloc, realloc, posix_memalign, aligned_alloc, memalign, valloc,
 * pvalloc; frees: free of a non-NULL pointer (realloc(p, 0) is an allocation
 * call). Thread-local state is initial-exec TLS (static TLS of a preloaded
 * object: no allocation on first use); the shared counters are atomics.
 * Not for a program built with ASan (it owns malloc). */
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "io/atomic_file.h"

extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t n, size_t m);
extern void *__libc_realloc(void *p, size_t n);
extern void *__libc_memalign(size_t align, size_t n);
extern void *__libc_valloc(size_t n);
extern void *__libc_pvalloc(size_t n);
extern void __libc_free(void *p);

#define TLS __thread __attribute__((tls_model("initial-exec")))

/* Per thread: where its calls are counted. */
static TLS int t_sleeps;             /* clock_nanosleep calls this thread has returned from [count] */
static TLS long t_pending_allocs;    /* allocation calls since its last sleep returned [count] */
static TLS long t_pending_frees;     /* frees since its last sleep returned [count] */

/* Shared. */
static atomic_long g_before_allocs, g_before_frees;      /* before the calling thread's first sleep */
static atomic_long g_tick_allocs, g_tick_frees;          /* between a sleep's return and the next sleep */
static atomic_long g_exit_allocs, g_exit_frees;          /* after the loop thread's last sleep (at exit) */
static atomic_long g_other_allocs, g_other_frees;        /* threads that never slept, while another loops */
static atomic_long g_sleeps;                             /* clock_nanosleep calls, every thread [count] */
static atomic_int g_sleeping_threads;                    /* threads that have slept at least once [count] */

typedef int (*clock_nanosleep_fn)(clockid_t, int, const struct timespec *, struct timespec *);
static clock_nanosleep_fn g_real_clock_nanosleep;

static void count(int is_free)
{
    if (t_sleeps > 0) {
        if (is_free) t_pending_frees++;
        else t_pending_allocs++;
    } else if (atomic_load_explicit(&g_sleeping_threads, memory_order_relaxed) > 0) {
        atomic_fetch_add_explicit(is_free ? &g_other_frees : &g_other_allocs, 1, memory_order_relaxed);
    } else {
        atomic_fetch_add_explicit(is_free ? &g_before_frees : &g_before_allocs, 1, memory_order_relaxed);
    }
}

void *malloc(size_t n)
{
    count(0);
    return __libc_malloc(n);
}

void *calloc(size_t n, size_t m)
{
    count(0);
    return __libc_calloc(n, m);
}

void *realloc(void *p, size_t n)
{
    count(0);
    return __libc_realloc(p, n);
}

void free(void *p)
{
    if (p) count(1);
    __libc_free(p);
}

void *memalign(size_t align, size_t n)
{
    count(0);
    return __libc_memalign(align, n);
}

void *aligned_alloc(size_t align, size_t n)
{
    count(0);
    return __libc_memalign(align, n);
}

int posix_memalign(void **out, size_t align, size_t n)
{
    count(0);
    /* POSIX: a power of two and a multiple of sizeof(void *), else EINVAL. */
    if (align == 0 || (align & (align - 1)) != 0 || align % sizeof(void *) != 0) return EINVAL;
    void *p = __libc_memalign(align, n);
    if (!p) return ENOMEM;
    *out = p;
    return 0;
}

void *valloc(size_t n)
{
    count(0);
    return __libc_valloc(n);
}

void *pvalloc(size_t n)
{
    count(0);
    return __libc_pvalloc(n);
}

__attribute__((constructor)) static void alloc_count_init(void)
{
    g_real_clock_nanosleep = (clock_nanosleep_fn)dlsym(RTLD_NEXT, "clock_nanosleep");
}

int clock_nanosleep(clockid_t clk, int flags, const struct timespec *req, struct timespec *rem)
{
    /* The calls since this thread's last sleep were one tick's. */
    if (t_sleeps > 0) {
        atomic_fetch_add_explicit(&g_tick_allocs, t_pending_allocs, memory_order_relaxed);
        atomic_fetch_add_explicit(&g_tick_frees, t_pending_frees, memory_order_relaxed);
        t_pending_allocs = t_pending_frees = 0;
    }
    if (!g_real_clock_nanosleep) alloc_count_init();
    if (!g_real_clock_nanosleep) return ENOSYS;
    int rc = g_real_clock_nanosleep(clk, flags, req, rem);
    if (t_sleeps++ == 0) atomic_fetch_add_explicit(&g_sleeping_threads, 1, memory_order_relaxed);
    atomic_fetch_add_explicit(&g_sleeps, 1, memory_order_relaxed);
    return rc;
}

/* Writes without stdio or the heap (the counts must not move while written). */
static int put(int fd, const char *s)
{
    size_t n = strlen(s);
    while (n > 0) {
        ssize_t w = write(fd, s, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        s += w;
        n -= (size_t)w;
    }
    return 0;
}

__attribute__((destructor)) static void alloc_count_report(void)
{
    /* The thread running the destructors (exit) hands in what it has pending:
     * after its last sleep, the exit path. */
    long exit_allocs = t_pending_allocs, exit_frees = t_pending_frees;
    t_pending_allocs = t_pending_frees = 0;
    if (t_sleeps > 0) {
        atomic_fetch_add(&g_exit_allocs, exit_allocs);
        atomic_fetch_add(&g_exit_frees, exit_frees);
    }
    char buf[1024];
    snprintf(buf, sizeof buf,
             "{\"counter\": \"alloc_count.so\", \"pid\": %ld, \"sleeps\": %ld, \"sleeping_threads\": %d,\n"
             " \"in_ticks\": {\"allocs\": %ld, \"frees\": %ld},\n"
             " \"before_first_sleep\": {\"allocs\": %ld, \"frees\": %ld},\n"
             " \"after_last_sleep\": {\"allocs\": %ld, \"frees\": %ld},\n"
             " \"other_threads_after_first_sleep\": {\"allocs\": %ld, \"frees\": %ld}}\n",
             (long)getpid(), atomic_load(&g_sleeps), atomic_load(&g_sleeping_threads), atomic_load(&g_tick_allocs),
             atomic_load(&g_tick_frees), atomic_load(&g_before_allocs), atomic_load(&g_before_frees),
             atomic_load(&g_exit_allocs), atomic_load(&g_exit_frees), atomic_load(&g_other_allocs),
             atomic_load(&g_other_frees));
    const char *path = getenv("ALLOC_COUNT_OUT");
    if (!path || !*path) {
        (void)put(2, buf);
        return;
    }
    static char msg[ATOMIC_FILE_MSG_LEN];   /* atomic_file: no heap, no stdio */
    if (atomic_file_write_all(path, buf, strlen(buf), 0, msg, sizeof msg) != 0) {
        (void)put(2, "alloc_count.so: writing ALLOC_COUNT_OUT failed: ");
        (void)put(2, msg);
        (void)put(2, "\n");
    }
}

/* alloc_probe: the positive control of alloc_count.so (tests/bench).
 *
 *   ALLOC_COUNT_OUT=FILE LD_PRELOAD=build/bench/alloc_count.so alloc_probe TICKS ROUNDS THREAD_ALLOCS
 *
 * A loop of TICKS relative 1 ms clock_nanosleep calls; after each sleep ROUNDS
 * rounds of heap calls, each round 5 allocation calls (malloc, calloc,
 * realloc, posix_memalign, aligned_alloc) and 4 frees. After the first sleep a
 * second thread, which never sleeps, makes THREAD_ALLOCS malloc + free pairs
 * while the loop thread waits for it. Before the loop: 1 malloc + 1 free
 * (besides whatever pthread_create needs); after the loop: 2 mallocs + 2 frees.
 *
 * What the counter must then report (the rounds after the last sleep are the
 * exit path): in_ticks = (TICKS - 1) * ROUNDS * (5 allocs, 4 frees);
 * other_threads_after_first_sleep = THREAD_ALLOCS allocs and frees;
 * after_last_sleep >= ROUNDS * 5 + 2 allocs. Heap calls go through volatile
 * function pointers so that the compiler cannot drop a malloc/free pair. */
#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static void *(*volatile g_malloc)(size_t) = malloc;
static void *(*volatile g_calloc)(size_t, size_t) = calloc;
static void *(*volatile g_realloc)(void *, size_t) = realloc;
static int (*volatile g_posix_memalign)(void **, size_t, size_t) = posix_memalign;
static void *(*volatile g_aligned_alloc)(size_t, size_t) = aligned_alloc;
static void (*volatile g_free)(void *) = free;

static int g_go[2], g_done[2];   /* pipes: loop -> thread "go", thread -> loop "done" */
static long g_thread_allocs;     /* THREAD_ALLOCS */

static void die(const char *what)
{
    fprintf(stderr, "alloc_probe: %s: %s\n", what, strerror(errno));
    exit(1);
}

static void *helper(void *arg)
{
    (void)arg;
    char c;
    if (read(g_go[0], &c, 1) != 1) die("read go");
    for (long i = 0; i < g_thread_allocs; i++) {
        void *p = g_malloc(48);
        if (!p) die("malloc");
        g_free(p);
    }
    if (write(g_done[1], "d", 1) != 1) die("write done");
    return NULL;
}

static void heap_round(void)
{
    void *a = g_malloc(32), *b = g_calloc(4, 8), *c = NULL;
    if (!a || !b) die("malloc/calloc");
    a = g_realloc(a, 4096);
    if (!a) die("realloc");
    if (g_posix_memalign(&c, 64, 64) != 0) die("posix_memalign");
    void *d = g_aligned_alloc(64, 128);
    if (!d) die("aligned_alloc");
    g_free(a);
    g_free(b);
    g_free(c);
    g_free(d);
}

static long parse(const char *s, const char *what)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < 0 || v > 100000) {
        fprintf(stderr, "alloc_probe: %s: expected an integer in [0, 100000], got '%s'\n", what, s);
        exit(2);
    }
    return v;
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: alloc_probe TICKS ROUNDS THREAD_ALLOCS\n");
        return 2;
    }
    const long ticks = parse(argv[1], "TICKS"), rounds = parse(argv[2], "ROUNDS");
    g_thread_allocs = parse(argv[3], "THREAD_ALLOCS");
    if (ticks < 1) {
        fprintf(stderr, "alloc_probe: TICKS must be at least 1\n");
        return 2;
    }
    void *p = g_malloc(16);   /* set-up */
    if (!p) die("malloc");
    g_free(p);
    if (pipe(g_go) != 0 || pipe(g_done) != 0) die("pipe");
    pthread_t th;
    int e = pthread_create(&th, NULL, helper, NULL);
    if (e != 0) {
        errno = e;
        die("pthread_create");
    }
    const struct timespec ms = {.tv_sec = 0, .tv_nsec = 1000000};
    for (long t = 0; t < ticks; t++) {
        int s;
        while ((s = clock_nanosleep(CLOCK_MONOTONIC, 0, &ms, NULL)) == EINTR) {
        }
        if (s != 0) {
            errno = s;
            die("clock_nanosleep");
        }
        if (t == 0) {
            char c;
            if (write(g_go[1], "g", 1) != 1) die("write go");
            if (read(g_done[0], &c, 1) != 1) die("read done");
        }
        for (long r = 0; r < rounds; r++) heap_round();
    }
    e = pthread_join(th, NULL);
    if (e != 0) {
        errno = e;
        die("pthread_join");
    }
    for (int i = 0; i < 2; i++) {   /* exit path */
        p = g_malloc(24);
        if (!p) die("malloc");
        g_free(p);
    }
    printf("alloc_probe: %ld ticks x %ld rounds (5 allocs, 4 frees each), %ld allocs on a second thread\n", ticks,
           rounds, g_thread_allocs);
    return 0;
}

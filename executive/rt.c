/* Real-time set-up (see rt.h). */
#include "rt.h"

#include <errno.h>
#include <fcntl.h>
#include <sched.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

int rt_parse_mode(const char *s, rt_mode_t *mode)
{
    if (strcmp(s, "off") == 0) *mode = RT_OFF;
    else if (strcmp(s, "try") == 0) *mode = RT_TRY;
    else if (strcmp(s, "enforce") == 0) *mode = RT_ENFORCE;
    else return -1;
    return 0;
}

/* Touch the stack so its pages are resident before the loop starts. */
static void prefault_stack(void)
{
    volatile unsigned char buf[RT_STACK_PREFAULT_BYTES];
    for (size_t i = 0; i < sizeof buf; i += 4096) buf[i] = 0;
}

int rt_setup(rt_mode_t mode, int priority, int *active)
{
    *active = 0;
    if (mode == RT_OFF) return 0;
    int ok = 1;
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
        fprintf(stderr, "executive: %s: mlockall(MCL_CURRENT | MCL_FUTURE): %s\n",
                mode == RT_ENFORCE ? "error" : "warning", strerror(errno));
        ok = 0;
    } else {
        prefault_stack();
    }
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
        fprintf(stderr, "executive: %s: sched_setscheduler(SCHED_FIFO, %d): %s\n",
                mode == RT_ENFORCE ? "error" : "warning", priority, strerror(errno));
        ok = 0;
    }
    *active = ok;
    if (!ok && mode == RT_ENFORCE) return -1;
    return 0;
}

int rt_set_priority(rt_mode_t mode, int priority)
{
    if (mode == RT_OFF) return 0;
    int policy = sched_getscheduler(0);
    if (policy < 0) {
        fprintf(stderr, "executive: %s: sched_getscheduler: %s\n", mode == RT_ENFORCE ? "error" : "warning",
                strerror(errno));
        return mode == RT_ENFORCE ? -1 : 0;
    }
    if (policy != SCHED_FIFO) return 0;   /* rt_setup could not get SCHED_FIFO: reported there */
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = priority;
    if (sched_setparam(0, &sp) != 0) {
        fprintf(stderr, "executive: %s: sched_setparam(SCHED_FIFO %d): %s\n", mode == RT_ENFORCE ? "error" : "warning",
                priority, strerror(errno));
        return mode == RT_ENFORCE ? -1 : 0;
    }
    return 0;
}

int rt_hold_cpu_latency(rt_mode_t mode, int *fd)
{
    *fd = -1;
    if (mode == RT_OFF) return 0;
    const char *level = mode == RT_ENFORCE ? "error" : "warning";
    int f = open(RT_CPU_DMA_LATENCY_PATH, O_WRONLY | O_CLOEXEC);
    if (f < 0) {
        fprintf(stderr, "executive: %s: open %s: %s (idle CPUs may sleep deeply: later wake-ups)\n", level,
                RT_CPU_DMA_LATENCY_PATH, strerror(errno));
        return mode == RT_ENFORCE ? -1 : 0;
    }
    /* The kernel takes a binary 32-bit value (microseconds). */
    const int32_t latency_us = RT_CPU_DMA_LATENCY_US;
    ssize_t n = write(f, &latency_us, sizeof latency_us);
    if (n != (ssize_t)sizeof latency_us) {
        if (n < 0)
            fprintf(stderr, "executive: %s: write %s: %s\n", level, RT_CPU_DMA_LATENCY_PATH, strerror(errno));
        else
            fprintf(stderr, "executive: %s: write %s: %zd of %zu bytes\n", level, RT_CPU_DMA_LATENCY_PATH, n,
                    sizeof latency_us);
        if (close(f) != 0)
            fprintf(stderr, "executive: warning: close %s: %s\n", RT_CPU_DMA_LATENCY_PATH, strerror(errno));
        return mode == RT_ENFORCE ? -1 : 0;
    }
    *fd = f;
    return 0;
}

void rt_release_cpu_latency(int *fd)
{
    if (*fd < 0) return;
    if (close(*fd) != 0)
        fprintf(stderr, "executive: warning: close %s: %s\n", RT_CPU_DMA_LATENCY_PATH, strerror(errno));
    *fd = -1;
}

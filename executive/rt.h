/* Real-time set-up: SCHED_FIFO and mlockall, enforced, tried or off. */
#ifndef EXEC_RT_H
#define EXEC_RT_H

typedef enum { RT_OFF = 0, RT_TRY = 1, RT_ENFORCE = 2 } rt_mode_t;

#define RT_FIFO_PRIORITY 80          /* SCHED_FIFO priority of the loop */
/* SCHED_FIFO priority of the threads libraries start (liblcm's receive
 * thread): still above best-effort load, so a command is not queued behind
 * it, but below the loop, so that it never delays a tick. The liblcm thread
 * wakes for every datagram on the LCM group, the executive's own telemetry
 * included (over 1000 a second at 1 kHz); at the loop's priority a wake-up
 * of the loop that found it running had to wait for it to finish. */
#define RT_HELPER_FIFO_PRIORITY (RT_FIFO_PRIORITY - 1)
#define RT_STACK_PREFAULT_BYTES (256 * 1024)  /* stack touched after mlockall */

/* PM QoS request held while the loop runs (the kernel's /dev/cpu_dma_latency,
 * as cyclictest holds it by default): no CPU may enter an idle state whose
 * exit takes longer than this, so a timer that fires on an idle CPU is not
 * delayed by a deep sleep. In this VM (cpuidle haltpoll) it keeps idle vCPUs
 * polling instead of halting, which without it put the host's wake-up of a
 * halted vCPU into the loop's wake-up latency: cyclictest's p99 without its
 * request (--laptop) 113-219 us, with it 67-71 us, alternating. */
#define RT_CPU_DMA_LATENCY_PATH "/dev/cpu_dma_latency"
#define RT_CPU_DMA_LATENCY_US 0      /* [us] */

/* Parse "enforce" | "try" | "off". Returns 0 or -1. */
int rt_parse_mode(const char *s, rt_mode_t *mode);
/* Apply the mode to the calling thread: mlockall, then SCHED_FIFO at
 * `priority` (threads it creates afterwards inherit that policy and
 * priority). RT_TRY reports failures on stderr and returns 0; RT_ENFORCE
 * returns -1 on any failure. *active is set to 1 when SCHED_FIFO and
 * mlockall both took effect. */
int rt_setup(rt_mode_t mode, int priority, int *active);
/* Move the calling thread (already SCHED_FIFO by rt_setup) to `priority`;
 * nothing when the mode is off or rt_setup did not get SCHED_FIFO (reported
 * there already). Returns 0, or -1 on a failure under RT_ENFORCE (reported;
 * RT_TRY reports and returns 0). */
int rt_set_priority(rt_mode_t mode, int priority);
/* Take the PM QoS request (RT_CPU_DMA_LATENCY_US written to
 * RT_CPU_DMA_LATENCY_PATH, held while the file stays open); *fd gets the open
 * file (-1: not held: mode off, or it failed). RT_TRY reports a failure and
 * returns 0; RT_ENFORCE returns -1 on failure (reported). */
int rt_hold_cpu_latency(rt_mode_t mode, int *fd);
/* Drop the request (close *fd, then *fd = -1); nothing when not held. */
void rt_release_cpu_latency(int *fd);

#endif

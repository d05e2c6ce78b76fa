/* The stop signals of the long-running programs (executive, sim, servo_peer,
 * canfault, can_stream): one set-up. C, usable from C++. */
#ifndef SIG_STOP_H
#define SIG_STOP_H

#include <signal.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 0, or the number of the last SIGINT / SIGTERM. A volatile sig_atomic_t at
 * file scope because that is the only object C lets a handler write. */
extern volatile sig_atomic_t sig_stop_received;

#define SIG_STOP_IGNORE_SIGPIPE 1   /* also ignore SIGPIPE: a write to a peer that left fails with EPIPE */

/* SIGINT and SIGTERM set sig_stop_received (and nothing else); no
 * SA_RESTART, so a signal ends a blocking wait with EINTR. flags: 0 or
 * SIG_STOP_IGNORE_SIGPIPE. Returns 0, or -1 with errno set. */
int sig_stop_install(int flags);

#ifdef __cplusplus
}
#endif

#endif

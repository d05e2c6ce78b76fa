/* Stop-signal set-up (sig_stop.h). */
#include "sig/sig_stop.h"

#include <string.h>

volatile sig_atomic_t sig_stop_received = 0;

static void on_stop_signal(int signo) { sig_stop_received = signo; }

int sig_stop_install(int flags)
{
    struct sigaction sa, ign;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sa.sa_flags = 0;   /* no SA_RESTART */
    if (sigemptyset(&sa.sa_mask) != 0) return -1;
    if (sigaction(SIGINT, &sa, NULL) != 0 || sigaction(SIGTERM, &sa, NULL) != 0) return -1;
    if (flags & SIG_STOP_IGNORE_SIGPIPE) {
        memset(&ign, 0, sizeof ign);
        ign.sa_handler = SIG_IGN;
        if (sigemptyset(&ign.sa_mask) != 0 || sigaction(SIGPIPE, &ign, NULL) != 0) return -1;
    }
    return 0;
}

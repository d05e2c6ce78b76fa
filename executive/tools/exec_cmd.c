/* exec-cmd: send one command to the executive on LCM (EXEC_COMMAND).
 *   exec-cmd pause|resume|abort|estop [--seq N] [--sender NAME] [--lcm URL]
 * seq defaults to the current time in microseconds (the executive ignores a
 * repeated seq). Exit status 0 when published, 1 on LCM failure, 2 on usage. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/time.h>

#include <lcm/lcm.h>

#include "lcm_channels.h"
#include "lcmtypes/ur5e_msgs_executive_command_t.h"

int main(int argc, char **argv)
{
    static const char *const names[] = {"pause", "resume", "abort", "estop"};
    static const int8_t codes[] = {UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_PAUSE, UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_RESUME,
                                   UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_ABORT, UR5E_MSGS_EXECUTIVE_COMMAND_T_CMD_ESTOP};
    struct timeval tv;
    gettimeofday(&tv, NULL);
    int64_t now_us = (int64_t)tv.tv_sec * 1000000 + tv.tv_usec;
    ur5e_msgs_executive_command_t m = {.utime = now_us, .command = 0, .seq = now_us, .sender = "exec-cmd"};
    const char *url = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--seq") == 0 && i + 1 < argc) {
            m.seq = strtoll(argv[++i], NULL, 10);
        } else if (strcmp(argv[i], "--sender") == 0 && i + 1 < argc) {
            m.sender = argv[++i];
        } else if (strcmp(argv[i], "--lcm") == 0 && i + 1 < argc) {
            url = argv[++i];
        } else {
            for (int k = 0; k < 4; k++)
                if (strcmp(argv[i], names[k]) == 0) m.command = codes[k];
            if (m.command == 0) {
                fprintf(stderr, "usage: exec-cmd pause|resume|abort|estop [--seq N] [--sender NAME] [--lcm URL]\n");
                return 2;
            }
        }
    }
    if (m.command == 0) {
        fprintf(stderr, "usage: exec-cmd pause|resume|abort|estop [--seq N] [--sender NAME] [--lcm URL]\n");
        return 2;
    }
    lcm_t *lcm = lcm_create(url);
    if (lcm == NULL) {
        fprintf(stderr, "exec-cmd: lcm_create(%s) failed\n", url ? url : "default URL");
        return 1;
    }
    int rc = ur5e_msgs_executive_command_t_publish(lcm, LCM_CHANNEL_EXEC_COMMAND, &m);
    lcm_destroy(lcm);
    if (rc != 0) {
        fprintf(stderr, "exec-cmd: publish failed\n");
        return 1;
    }
    return 0;
}

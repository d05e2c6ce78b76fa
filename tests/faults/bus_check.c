/* bus_check: reads a `candump -l` log of the executive's interface, decodes
 * every frame with the protocol codec (msgs/can) and checks the arm
 * setpoints against the joint limits of common/kin/ur5e_kin.h:
 *   - position inside [UR5E_JOINT_MIN_RAD, UR5E_JOINT_MAX_RAD],
 *   - velocity (q_n - q_{n-1}) / dt within UR5E_JOINT_VEL_LIMIT_RAD_S,
 *   - acceleration (q_n - 2 q_{n-1} + q_{n-2}) / dt^2 within
 *     UR5E_JOINT_ACC_LIMIT_RAD_S2,
 * each plus the quantization of the bus (positions in steps of
 * UR5E_CAN_POS_SCALE_RAD: half a step per value, so 2 half-steps / dt on a
 * velocity and 4 half-steps / dt^2 on an acceleration).
 * It also finds the executive's first emergency (EMCY_EXECUTIVE: the SYNC
 * counter of the tick that raised the fault) and, from the setpoints, the
 * first tick from which the commanded motion only decelerates (never speeds
 * up again) and the NMT HOLD has gone out: safe_delay_ticks = that tick - the
 * emergency's tick. final_qd_rad_s: the speed of the last setpoint.
 * final_meas_qd_rad_s: the largest joint speed in the arm's last velocity
 * frames (ARM_FB_VEL_A/B, the sim's measurement), -1 when there were none.
 * Prints key=value lines; exits 0 when it could read the log, 2 otherwise
 * (the verdicts are the caller's).
 * usage: bus_check LOG RATE_HZ */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "can/ur5e_can.h"
#include "kin/ur5e_kin.h"

#define BUS_CHECK_MAX_SETS 200000   /* setpoint sets kept (400 s at 500 Hz) */
#define BUS_CHECK_LINE_MAX 256

typedef struct {
    uint16_t counter;            /* SYNC counter of the set */
    uint8_t mask;                /* ARM_SP_A/B/C seen (bits 0..2) */
    double q_rad[UR5E_DOF];      /* commanded joint positions [rad] */
} sp_set_t;

static sp_set_t g_sets[BUS_CHECK_MAX_SETS];

static int parse_line(const char *line, struct can_frame *f, double *t_s)
{
    char ifname[32], frame[64];
    if (sscanf(line, " (%lf) %31s %63s", t_s, ifname, frame) != 3) return -1;
    char *hash = strchr(frame, '#');
    if (hash == NULL) return -1;
    *hash = '\0';
    char *end = NULL;
    unsigned long id = strtoul(frame, &end, 16);
    if (end == frame || *end != '\0') return -1;
    memset(f, 0, sizeof *f);
    f->can_id = (canid_t)id;
    if (strlen(frame) > 3) f->can_id |= CAN_EFF_FLAG;
    const char *d = hash + 1;
    if (*d == 'R') {
        f->can_id |= CAN_RTR_FLAG;
        return 0;
    }
    size_t n = strlen(d);
    if (n % 2 != 0 || n / 2 > 8) return -1;
    for (size_t i = 0; i < n / 2; i++) {
        unsigned v;
        if (sscanf(d + 2 * i, "%2x", &v) != 1) return -1;
        f->data[i] = (uint8_t)v;
    }
    f->can_dlc = (uint8_t)(n / 2);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: bus_check LOG RATE_HZ\n");
        return 2;
    }
    const double rate_hz = atof(argv[2]);
    if (!(rate_hz > 0)) {
        fprintf(stderr, "bus_check: bad rate '%s'\n", argv[2]);
        return 2;
    }
    const double dt = 1.0 / rate_hz;
    FILE *fp = fopen(argv[1], "r");
    if (fp == NULL) {
        fprintf(stderr, "bus_check: %s: %s\n", argv[1], strerror(errno));
        return 2;
    }
    long frames = 0, bad_lines = 0, rejected = 0, exec_frames = 0, sp_frames = 0, grip_sp = 0;
    /* rejected frames between the executive's first and last frame: those it could see */
    long rej_at_first_exec = -1, rej_at_last_exec = 0;
    int nsets = 0, have_emcy = 0, have_hold_nmt = 0, have_hb_fault = 0;
    int hold_index = -1;   /* index of the first setpoint set logged after the NMT HOLD */
    ur5e_can_emcy_t emcy;
    memset(&emcy, 0, sizeof emcy);
    double t_first = -1, t_emcy = 0, t_hold = 0, t_hb_fault = 0;
    int hb_fault_state = 0;
    double meas_qd[UR5E_DOF];   /* latest ARM_FB_VEL values [rad/s] */
    int meas_qd_mask = 0;       /* triples seen (bits 0..1) */
    char line[BUS_CHECK_LINE_MAX];
    while (fgets(line, sizeof line, fp) != NULL) {
        struct can_frame f;
        double t;
        if (parse_line(line, &f, &t) != 0) {
            bad_lines++;
            continue;
        }
        frames++;
        if (t_first < 0) t_first = t;
        ur5e_can_msg_t m;
        if (ur5e_can_decode(&f, &m) != UR5E_CAN_OK) {
            rejected++;
            continue;
        }
        const long exec_before = exec_frames;
        switch (m.kind) {
        case UR5E_CAN_MSG_ARM_SP: {
            exec_frames++;
            sp_frames++;
            const uint16_t c = m.u.joint_pos.counter;
            sp_set_t *s = nsets > 0 ? &g_sets[nsets - 1] : NULL;
            if (s == NULL || s->counter != c) {
                if (nsets >= BUS_CHECK_MAX_SETS) break;
                if (have_hold_nmt && hold_index < 0) hold_index = nsets;
                s = &g_sets[nsets++];
                memset(s, 0, sizeof *s);
                s->counter = c;
            }
            s->q_rad[2 * m.u.joint_pos.pair] = m.u.joint_pos.pos_rad[0];
            s->q_rad[2 * m.u.joint_pos.pair + 1] = m.u.joint_pos.pos_rad[1];
            s->mask |= (uint8_t)(1u << m.u.joint_pos.pair);
            break;
        }
        case UR5E_CAN_MSG_GRIP_SP: exec_frames++; grip_sp++; break;
        case UR5E_CAN_MSG_ARM_FB_VEL:
            for (int i = 0; i < 3; i++) meas_qd[3 * m.u.joint_vel.triple + i] = m.u.joint_vel.vel_rad_s[i];
            meas_qd_mask |= 1 << m.u.joint_vel.triple;
            break;
        case UR5E_CAN_MSG_SYNC: exec_frames++; break;
        case UR5E_CAN_MSG_NMT:
            exec_frames++;
            if (m.u.nmt.command == UR5E_CAN_NMT_HOLD && !have_hold_nmt) {
                have_hold_nmt = 1;
                t_hold = t;
            }
            break;
        case UR5E_CAN_MSG_EMCY:
            if (m.u.emcy.node_id == UR5E_CAN_NODE_EXECUTIVE) {
                exec_frames++;
                if (!have_emcy && m.u.emcy.error_code != UR5E_CAN_EMCY_NO_ERROR) {
                    have_emcy = 1;
                    emcy = m.u.emcy;
                    t_emcy = t;
                }
            }
            break;
        case UR5E_CAN_MSG_HEARTBEAT:
            if (m.u.heartbeat.node_id == UR5E_CAN_NODE_EXECUTIVE) {
                exec_frames++;
                if (!have_hb_fault &&
                    (m.u.heartbeat.state == UR5E_CAN_STATE_FAULT || m.u.heartbeat.state == UR5E_CAN_STATE_ESTOP)) {
                    have_hb_fault = 1;
                    hb_fault_state = m.u.heartbeat.state;
                    t_hb_fault = t;
                }
            }
            break;
        default: break;
        }
        if (exec_frames != exec_before) {
            if (rej_at_first_exec < 0) rej_at_first_exec = rejected;
            rej_at_last_exec = rejected;
        }
    }
    if (ferror(fp)) {
        fprintf(stderr, "bus_check: read %s: %s\n", argv[1], strerror(errno));
        fclose(fp);
        return 2;
    }
    fclose(fp);

    /* Limits with the bus quantization (see the top). */
    const double half_step = 0.5 * UR5E_CAN_POS_SCALE_RAD;
    const double vel_tol = 2 * half_step / dt, acc_tol = 4 * half_step / (dt * dt);
    long violations = 0, incomplete = 0, gaps = 0;
    char first_violation[256] = "";
    double max_qd = 0, max_qdd = 0;
    double qd_prev[UR5E_DOF] = {0};
    int have_prev = 0, have_qd_prev = 0;
    const sp_set_t *prev = NULL;
    /* per set: the largest |qd| (for the safe-state analysis) */
    static double qd_abs[BUS_CHECK_MAX_SETS][UR5E_DOF];
    static int qd_valid[BUS_CHECK_MAX_SETS];
    for (int i = 0; i < nsets; i++) {
        const sp_set_t *s = &g_sets[i];
        qd_valid[i] = 0;
        if (s->mask != 0x7) {
            incomplete++;
            have_prev = have_qd_prev = 0;
            continue;
        }
        for (int j = 0; j < UR5E_DOF; j++) {
            if (!(s->q_rad[j] >= UR5E_JOINT_MIN_RAD[j] - half_step && s->q_rad[j] <= UR5E_JOINT_MAX_RAD[j] + half_step)) {
                if (violations++ == 0)
                    snprintf(first_violation, sizeof first_violation, "counter %u joint %d position %.6f outside [%.6f, %.6f]",
                             (unsigned)s->counter, j + 1, s->q_rad[j], UR5E_JOINT_MIN_RAD[j], UR5E_JOINT_MAX_RAD[j]);
            }
        }
        if (have_prev && (uint16_t)(s->counter - prev->counter) != 1) {
            gaps++;
            have_prev = have_qd_prev = 0;
        }
        if (have_prev) {
            double qd[UR5E_DOF];
            for (int j = 0; j < UR5E_DOF; j++) {
                qd[j] = (s->q_rad[j] - prev->q_rad[j]) / dt;
                qd_abs[i][j] = fabs(qd[j]);
                if (fabs(qd[j]) > max_qd) max_qd = fabs(qd[j]);
                if (fabs(qd[j]) > UR5E_JOINT_VEL_LIMIT_RAD_S + vel_tol && violations++ == 0)
                    snprintf(first_violation, sizeof first_violation, "counter %u joint %d velocity %.4f rad/s over %.4f",
                             (unsigned)s->counter, j + 1, qd[j], UR5E_JOINT_VEL_LIMIT_RAD_S);
                if (have_qd_prev) {
                    double qdd = (qd[j] - qd_prev[j]) / dt;
                    if (fabs(qdd) > max_qdd) max_qdd = fabs(qdd);
                    if (fabs(qdd) > UR5E_JOINT_ACC_LIMIT_RAD_S2 + acc_tol && violations++ == 0)
                        snprintf(first_violation, sizeof first_violation,
                                 "counter %u joint %d acceleration %.3f rad/s^2 over %.3f (+%.3f quantization)",
                                 (unsigned)s->counter, j + 1, qdd, UR5E_JOINT_ACC_LIMIT_RAD_S2, acc_tol);
                }
            }
            memcpy(qd_prev, qd, sizeof qd);
            have_qd_prev = 1;
            qd_valid[i] = 1;
        }
        prev = s;
        have_prev = 1;
    }

    /* Safe state: the first set at or after the emergency's tick from which
     * no joint speeds up again (beyond the quantization) to the end of the log,
     * and at or after the NMT HOLD (which hands the hold to the nodes). */
    long safe_delay = -1;
    double final_qd = -1;
    int emcy_index = -1;
    if (have_emcy) {
        for (int i = 0; i < nsets; i++)
            if (g_sets[i].counter == emcy.counter || ur5e_can_counter_after(g_sets[i].counter, emcy.counter)) {
                emcy_index = i;
                break;
            }
    }
    if (nsets > 0 && qd_valid[nsets - 1]) {
        final_qd = 0;
        for (int j = 0; j < UR5E_DOF; j++)
            if (qd_abs[nsets - 1][j] > final_qd) final_qd = qd_abs[nsets - 1][j];
    }
    if (emcy_index >= 0 && have_hold_nmt) {
        int k = nsets - 1;
        while (k > emcy_index && qd_valid[k] && qd_valid[k - 1]) {
            int speeding = 0;
            for (int j = 0; j < UR5E_DOF; j++)
                if (qd_abs[k][j] > qd_abs[k - 1][j] + 2 * vel_tol) speeding = 1;   /* both carry the quantization */
            if (speeding) break;
            k--;
        }
        int s = k > hold_index ? k : hold_index;
        if (s >= 0 && s < nsets) safe_delay = (long)(uint16_t)(g_sets[s].counter - emcy.counter);
    }
    printf("frames=%ld\nbad_lines=%ld\nrejected=%ld\nexec_frames=%ld\nsetpoint_frames=%ld\ngrip_setpoints=%ld\n"
           "setpoint_sets=%d\nincomplete_sets=%ld\ncounter_gaps=%ld\nlimit_violations=%ld\nfirst_violation=%s\n"
           "max_qd_rad_s=%.6f\nmax_qdd_rad_s2=%.6f\nvel_tol_rad_s=%.6f\nacc_tol_rad_s2=%.6f\nfinal_qd_rad_s=%.6f\n",
           frames, bad_lines, rejected, exec_frames, sp_frames, grip_sp, nsets, incomplete, gaps, violations,
           first_violation, max_qd, max_qdd, vel_tol, acc_tol, final_qd);
    printf("rejected_while_executive=%ld\n", rej_at_first_exec < 0 ? 0 : rej_at_last_exec - rej_at_first_exec);
    double final_meas_qd = -1;
    if (meas_qd_mask == 0x3) {
        final_meas_qd = 0;
        for (int j = 0; j < UR5E_DOF; j++)
            if (fabs(meas_qd[j]) > final_meas_qd) final_meas_qd = fabs(meas_qd[j]);
    }
    printf("final_meas_qd_rad_s=%.6f\n", final_meas_qd);
    printf("emcy=%d\n", have_emcy);
    if (have_emcy)
        printf("emcy_code=0x%04x\nemcy_detail=%u\nemcy_counter=%u\nemcy_t_s=%.6f\n", (unsigned)emcy.error_code,
               (unsigned)emcy.detail, (unsigned)emcy.counter, t_emcy);
    if (have_hold_nmt) printf("hold_nmt_t_s=%.6f\n", t_hold);
    if (have_hb_fault) printf("hb_fault_state=%d\nhb_fault_t_s=%.6f\n", hb_fault_state, t_hb_fault);
    printf("safe_delay_ticks=%ld\n", safe_delay);
    return 0;
}

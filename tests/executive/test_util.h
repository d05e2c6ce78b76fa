/* Helpers shared by the executive's unit tests: a seeded RNG, an in-memory
 * plan builder and a simulated arm/gripper (no bus). */
#ifndef TESTS_EXECUTIVE_TEST_UTIL_H
#define TESTS_EXECUTIVE_TEST_UTIL_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "can/ur5e_can.h"
#include "exec_core.h"
#include "kin/ur5e_kin.h"
#include "wpf/wpf.h"

/* splitmix64: every random choice of the tests goes through a seeded one. */
typedef struct { uint64_t s; } rng_t;
static inline uint64_t rng_next(rng_t *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}
static inline double rng_uni(rng_t *r, double a, double b)
{
    return a + (b - a) * ((double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0));
}

/* ---- plan builder ---------------------------------------------------------- */
static inline void plan_begin(wpf_plan_t *p, const double home[UR5E_DOF], double tcp_z_m)
{
    memset(p, 0, offsetof(wpf_plan_t, parts));
    p->num_parts = p->num_segments = p->num_waypoints = 0;
    memcpy(p->robot, "ur5e", 5);
    p->tcp_p_m[2] = tcp_z_m;
    p->tcp_q_wxyz[0] = 1.0;
    memcpy(p->home_rad, home, sizeof p->home_rad);
}
static inline wpf_segment_t *plan_seg(wpf_plan_t *p, wpf_seg_kind_t kind)
{
    wpf_segment_t *s = &p->segments[p->num_segments++];
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->line = p->num_segments;   /* a stand-in "line number" for messages */
    return s;
}
static inline void plan_add_joint(wpf_plan_t *p, int n, const double (*wps)[UR5E_DOF])
{
    wpf_segment_t *s = plan_seg(p, WPF_SEG_JOINT);
    s->first_waypoint = p->num_waypoints;
    s->num_waypoints = n;
    for (int i = 0; i < n; i++) memcpy(p->waypoints_rad[p->num_waypoints++], wps[i], sizeof wps[i]);
}
static inline void plan_add_line(wpf_plan_t *p, double speed, const double q[UR5E_DOF])
{
    wpf_segment_t *s = plan_seg(p, WPF_SEG_LINE);
    double T_bf[16], T_ft[16], T[16];
    s->speed_m_s = speed;
    memcpy(s->q_target_rad, q, sizeof s->q_target_rad);
    ur5e_fk(q, T_bf);
    kin_pose_from_quat(p->tcp_p_m, p->tcp_q_wxyz, T_ft);
    kin_mat_mul(T_bf, T_ft, T);
    s->to_p_m[0] = T[3];
    s->to_p_m[1] = T[7];
    s->to_p_m[2] = T[11];
    kin_quat_from_pose(T, s->to_q_wxyz);
}
static inline void plan_add_grip(wpf_plan_t *p, double w, double r)
{
    wpf_segment_t *s = plan_seg(p, WPF_SEG_GRIP);
    s->width_m = w;
    s->rotation_rad = r;
}
static inline void plan_add_event(wpf_plan_t *p, wpf_seg_kind_t kind, char piece, int k)
{
    wpf_segment_t *s = plan_seg(p, kind);
    s->piece = piece;
    s->k = k;
}

/* ---- simulated arm and gripper ------------------------------------------- */
/* The arm follows the commanded position through a first-order lag of time
 * constant tau (0: a perfect integrator, measured = commanded). The gripper
 * moves at grip_speed towards its command and stalls on a piece of width
 * piece_w_m (0: no piece) when closing below it. */
typedef struct {
    double q[UR5E_DOF];        /* measured joints [rad] */
    double tau_s;              /* servo lag [s] */
    double width_m;            /* gripper opening [m] */
    double rot_rad;            /* pad rotation [rad] */
    double piece_w_m;          /* piece between the fingers [m], 0 = none */
    double grip_speed_m_s;     /* finger speed [m/s] */
    double rot_speed_rad_s;    /* pad speed [rad/s], 0 = the pads turn at once */
    uint16_t counter;          /* counter of the last setpoint applied */
    uint8_t status;            /* gripper status bits */
} sim_arm_t;

static inline void sim_arm_init(sim_arm_t *a, const double q[UR5E_DOF], double tau_s)
{
    memset(a, 0, sizeof *a);
    memcpy(a->q, q, sizeof a->q);
    a->tau_s = tau_s;
    a->width_m = 0.08;
    a->grip_speed_m_s = 0.1;
    a->status = UR5E_CAN_GRIP_STATUS_REACHED;
}

/* Apply setpoint sp (sent with counter) for one tick of dt and report. */
static inline void sim_arm_step(sim_arm_t *a, const exec_setpoint_t *sp, uint16_t counter, double dt,
                                exec_feedback_t *fb)
{
    double k = a->tau_s > 0 ? 1.0 - exp(-dt / a->tau_s) : 1.0;
    for (int j = 0; j < UR5E_DOF; j++) a->q[j] += k * (sp->q_rad[j] - a->q[j]);
    double target = sp->grip_width_m, step = a->grip_speed_m_s * dt;
    int stalled = 0;
    if (a->piece_w_m > 0 && target < a->piece_w_m && a->width_m <= a->piece_w_m + 1e-12) {
        a->width_m = a->piece_w_m;
        stalled = 1;
    } else if (fabs(target - a->width_m) <= step) {
        a->width_m = target;
    } else {
        a->width_m += target > a->width_m ? step : -step;
        if (a->piece_w_m > 0 && target < a->piece_w_m && a->width_m < a->piece_w_m) a->width_m = a->piece_w_m;
    }
    double rot_step = a->rot_speed_rad_s * dt;   /* like the sim: STALLED while the pads still turn */
    if (a->rot_speed_rad_s <= 0 || fabs(sp->grip_rotation_rad - a->rot_rad) <= rot_step)
        a->rot_rad = sp->grip_rotation_rad;
    else
        a->rot_rad += sp->grip_rotation_rad > a->rot_rad ? rot_step : -rot_step;
    int reached = fabs(a->width_m - target) < 1e-9 && a->rot_rad == sp->grip_rotation_rad;
    a->status = (uint8_t)((stalled ? UR5E_CAN_GRIP_STATUS_STALLED : 0) | (reached ? UR5E_CAN_GRIP_STATUS_REACHED : 0) |
                          (!stalled && !reached ? UR5E_CAN_GRIP_STATUS_MOVING : 0));
    a->counter = counter;
    memset(fb, 0, sizeof *fb);
    fb->valid = 1;
    fb->fresh = 1;
    fb->counter = counter;
    memcpy(fb->q_rad, a->q, sizeof fb->q_rad);
    fb->grip_width_m = a->width_m;
    fb->grip_rotation_rad = a->rot_rad;
    fb->grip_status = a->status;
}

static inline void sim_arm_feedback(const sim_arm_t *a, exec_feedback_t *fb)
{
    memset(fb, 0, sizeof *fb);
    fb->valid = 1;
    fb->fresh = 1;
    fb->counter = a->counter;
    memcpy(fb->q_rad, a->q, sizeof fb->q_rad);
    fb->grip_width_m = a->width_m;
    fb->grip_rotation_rad = a->rot_rad;
    fb->grip_status = a->status;
}

#endif

/* End-of-run verification (executive/verify.c): goals taken from a plan's
 * part poses, observations within and beyond the bounds, a missing piece,
 * a NaN observation, the quaternion sign, and the text that names them. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../tap.h"
#include "lcmtypes/ur5e_msgs_piece_observations_t.h"
#include "obs_decode.h"
#include "verify.h"

#define DEG (3.14159265358979323846 / 180.0)

static wpf_plan_t plan;   /* large: static storage */

static void add_part(char piece, int k, double x, double y, double z, double yaw_rad)
{
    wpf_part_pose_t *p = &plan.parts[plan.num_parts++];
    p->piece = piece;
    p->k = k;
    p->p_m[0] = x, p->p_m[1] = y, p->p_m[2] = z;
    p->q_wxyz[0] = cos(yaw_rad / 2), p->q_wxyz[1] = 0, p->q_wxyz[2] = 0, p->q_wxyz[3] = sin(yaw_rad / 2);
}

/* The observation: every goal as it is, then moved by (dx, dyaw) for piece `which`. */
static void observe(const verify_goals_t *g, verify_observation_t *o, char which, double dx_m, double dyaw_rad)
{
    memset(o, 0, sizeof *o);
    o->n = g->n;
    for (int i = 0; i < g->n; i++) {
        o->pose[i] = g->goal[g->n - 1 - i];   /* in another order than the plan's */
        if (o->pose[i].piece != which) continue;
        o->pose[i].p_m[0] += dx_m;
        double w = o->pose[i].q_wxyz[0], z = o->pose[i].q_wxyz[3];
        double c = cos(dyaw_rad / 2), s = sin(dyaw_rad / 2);
        o->pose[i].q_wxyz[0] = w * c - z * s;   /* a turn about z composed with a turn about z */
        o->pose[i].q_wxyz[3] = w * s + z * c;
    }
}

int main(void)
{
    verify_goals_t g = {0};
    verify_observation_t o;
    verify_result_t r;
    char text[VERIFY_TEXT_BYTES];
    const double tp = 2e-3, tr = 2.0 * DEG;

    tap_begin("goals: the highest pose index of each piece, in the plan's order of first mention");
    add_part('L', 1, 0.5, 0.1, 0.015, 0.3);
    add_part('B', 0, 0.3, -0.3, 0.015, 0.0);
    add_part('L', 0, 0.35, -0.3, 0.015, 0.0);
    add_part('B', 2, 0.5, 0.16, 0.015, 1.0);
    add_part('B', 1, 0.4, 0.0, 0.015, 2.0);
    CHECK(verify_goals_from_plan(&plan, &g) == 0 && g.n == 2, "n %d", g.n);
    CHECK(g.goal[0].piece == 'L' && g.goal[0].p_m[0] == 0.5, "%c %g", g.goal[0].piece, g.goal[0].p_m[0]);
    CHECK(g.goal[1].piece == 'B' && g.goal[1].p_m[1] == 0.16, "%c %g", g.goal[1].piece, g.goal[1].p_m[1]);
    tap_end();

    tap_begin("an observation at the goals passes and says so");
    observe(&g, &o, 0, 0, 0);
    verify_check(&g, &o, tp, tr, &r);
    verify_describe(&g, &r, text, sizeof text);
    CHECK(r.ok && r.n_off == 0 && r.n_missing == 0, "ok %d off %d missing %d", r.ok, r.n_off, r.n_missing);
    CHECK(strstr(text, "all 2 pieces within 2 mm / 2 deg") != NULL, "%s", text);
    tap_end();

    tap_begin("within the bounds: 1.9 mm and 1.9 deg pass");
    observe(&g, &o, 'B', 1.9e-3, 1.9 * DEG);
    verify_check(&g, &o, tp, tr, &r);
    CHECK(r.ok && fabs(r.pos_err_m[1] - 1.9e-3) < 1e-12 && fabs(r.rot_err_rad[1] - 1.9 * DEG) < 1e-9,
          "ok %d %g m %g rad", r.ok, r.pos_err_m[1], r.rot_err_rad[1]);
    tap_end();

    tap_begin("a piece 3 mm off fails and is named with its error");
    observe(&g, &o, 'B', 3e-3, 0);
    verify_check(&g, &o, tp, tr, &r);
    verify_describe(&g, &r, text, sizeof text);
    CHECK(!r.ok && r.n_off == 1, "ok %d off %d", r.ok, r.n_off);
    CHECK(strstr(text, "piece B 3.0 mm / 0.0 deg off its goal (bound 2 mm / 2 deg)") != NULL, "%s", text);
    CHECK(strstr(text, "piece L") == NULL, "%s", text);
    tap_end();

    tap_begin("a piece turned 3 deg fails; q and -q are the same orientation");
    observe(&g, &o, 'L', 0, 3.0 * DEG);
    verify_check(&g, &o, tp, tr, &r);
    CHECK(!r.ok && r.n_off == 1 && fabs(r.rot_err_rad[0] - 3.0 * DEG) < 1e-9, "ok %d %g", r.ok, r.rot_err_rad[0]);
    double q[4] = {0.5, 0.5, -0.5, 0.5}, mq[4] = {-0.5, -0.5, 0.5, -0.5};
    CHECK(verify_quat_angle_rad(q, mq) < 1e-7, "%g", verify_quat_angle_rad(q, mq));
    tap_end();

    tap_begin("a piece the observation does not name fails as not observed");
    observe(&g, &o, 0, 0, 0);
    for (int i = 0; i < o.n; i++)
        if (o.pose[i].piece == 'L') o.pose[i] = o.pose[--o.n];
    verify_check(&g, &o, tp, tr, &r);
    verify_describe(&g, &r, text, sizeof text);
    CHECK(!r.ok && r.n_missing == 1 && strstr(text, "piece L not observed") != NULL, "%d %s", r.n_missing, text);
    tap_end();

    tap_begin("a NaN in the observation counts as off, never as within");
    observe(&g, &o, 0, 0, 0);
    o.pose[0].p_m[2] = NAN;
    verify_check(&g, &o, tp, tr, &r);
    CHECK(!r.ok && r.n_off == 1, "ok %d off %d", r.ok, r.n_off);
    tap_end();

    tap_begin("PIECE_OBSERVATIONS: lcm-gen's encoding decoded without allocation, field by field");
    {
        static char names[16][8];
        ur5e_msgs_piece_observations_t m;
        memset(&m, 0, sizeof m);
        char *name_ptrs[16];
        m.utime = 1234567890123LL;
        m.source = "test";
        m.count = 3;
        for (int i = 0; i < 16; i++) {
            snprintf(names[i], sizeof names[i], i == 1 ? "Lx" : "%c", "BLT"[i % 3]);
            name_ptrs[i] = i < 3 ? names[i] : "";
            for (int a = 0; a < 3; a++) m.position[i][a] = 0.1 * i + 0.01 * a;
            for (int a = 0; a < 4; a++) m.orientation[i][a] = a == 0 ? 1.0 : 0.001 * i * a;
        }
        memcpy(m.name, name_ptrs, sizeof name_ptrs);
        static uint8_t buf[8192];
        int len = ur5e_msgs_piece_observations_t_encode(buf, 0, (int)sizeof buf, &m);
        verify_observation_t d;
        CHECK(len > 0 && obs_decode(buf, len, &d) == 0, "encode %d", len);
        CHECK(d.utime == m.utime && d.n == 3, "utime %lld n %d", (long long)d.utime, d.n);
        CHECK(d.pose[0].piece == 'B' && d.pose[1].piece == 0 && d.pose[2].piece == 'T',
              "names %d %d %d (a two-letter name matches no piece)", d.pose[0].piece, d.pose[1].piece, d.pose[2].piece);
        CHECK(d.pose[2].p_m[1] == m.position[2][1] && d.pose[2].q_wxyz[3] == m.orientation[2][3], "values");
        CHECK(obs_decode(buf, len - 1, &d) == -1, "a truncated message is refused");
        buf[3] ^= 1;
        CHECK(obs_decode(buf, len, &d) == -1, "a wrong fingerprint is refused");
    }
    tap_end();

    tap_begin("more pieces than VERIFY_MAX_PIECES are refused, not cut");
    memset(&plan, 0, sizeof plan);
    for (int i = 0; i <= VERIFY_MAX_PIECES; i++) add_part((char)('a' + i), 0, 0, 0, 0, 0);
    CHECK(verify_goals_from_plan(&plan, &g) == -1, "accepted %d pieces", g.n);
    tap_end();
    return tap_done();
}

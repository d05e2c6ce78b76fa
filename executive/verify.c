#include "verify.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define RAD_TO_DEG (180.0 / 3.14159265358979323846)

int verify_goals_from_plan(const wpf_plan_t *plan, verify_goals_t *g)
{
    int best_k[VERIFY_MAX_PIECES];
    g->n = 0;
    for (int i = 0; i < plan->num_parts; i++) {
        const wpf_part_pose_t *pp = &plan->parts[i];
        int j = 0;
        while (j < g->n && g->goal[j].piece != pp->piece) j++;
        if (j == g->n) {
            if (g->n == VERIFY_MAX_PIECES) return -1;
            g->n++;
            best_k[j] = -1;
            g->goal[j].piece = pp->piece;
        }
        if (pp->k > best_k[j]) {
            best_k[j] = pp->k;
            memcpy(g->goal[j].p_m, pp->p_m, sizeof pp->p_m);
            memcpy(g->goal[j].q_wxyz, pp->q_wxyz, sizeof pp->q_wxyz);
        }
    }
    return 0;
}

double verify_quat_angle_rad(const double a[4], const double b[4])
{
    double na = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]);
    double nb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
    double d = fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]) / (na * nb);
    if (d > 1.0) d = 1.0;
    return 2.0 * acos(d);   /* q and -q are one rotation */
}

void verify_check(const verify_goals_t *g, const verify_observation_t *obs, double pos_tol_m, double rot_tol_rad,
                  verify_result_t *r)
{
    memset(r, 0, sizeof *r);
    r->pos_tol_m = pos_tol_m;
    r->rot_tol_rad = rot_tol_rad;
    for (int i = 0; i < g->n; i++) {
        const verify_pose_t *o = NULL;
        for (int j = 0; j < obs->n && !o; j++)
            if (obs->pose[j].piece == g->goal[i].piece) o = &obs->pose[j];
        if (!o) {
            r->pos_err_m[i] = r->rot_err_rad[i] = NAN;
            r->n_missing++;
            continue;
        }
        double d2 = 0.0;
        for (int a = 0; a < 3; a++) d2 += (o->p_m[a] - g->goal[i].p_m[a]) * (o->p_m[a] - g->goal[i].p_m[a]);
        r->pos_err_m[i] = sqrt(d2);
        r->rot_err_rad[i] = verify_quat_angle_rad(o->q_wxyz, g->goal[i].q_wxyz);
        /* written so that a NaN in the observation counts as off */
        if (!(r->pos_err_m[i] <= pos_tol_m && r->rot_err_rad[i] <= rot_tol_rad)) r->n_off++;
    }
    r->ok = r->n_off == 0 && r->n_missing == 0 && g->n > 0;
}

/* Appends to buf at *len, never past n. */
static void put(char *buf, size_t n, size_t *len, const char *fmt, double a, double b)
{
    if (*len >= n) return;
    int k = snprintf(buf + *len, n - *len, fmt, a, b);
    if (k > 0) *len += (size_t)k < n - *len ? (size_t)k : n - *len - 1;
}

const char *verify_describe(const verify_goals_t *g, const verify_result_t *r, char *buf, size_t n)
{
    size_t len = 0;
    char fmt[96];
    buf[0] = '\0';
    if (g->n == 0) {
        snprintf(buf, n, "the plan moves no piece: nothing to verify");
        return buf;
    }
    if (r->ok) {
        int w = 0;
        for (int i = 1; i < g->n; i++)
            if (r->pos_err_m[i] / r->pos_tol_m + r->rot_err_rad[i] / r->rot_tol_rad >
                r->pos_err_m[w] / r->pos_tol_m + r->rot_err_rad[w] / r->rot_tol_rad)
                w = i;
        snprintf(fmt, sizeof fmt, "all %d pieces within %%.3g mm / %%.3g deg of their goals", g->n);
        put(buf, n, &len, fmt, r->pos_tol_m * 1e3, r->rot_tol_rad * RAD_TO_DEG);
        snprintf(fmt, sizeof fmt, " (worst %c %%.3f mm / %%.3f deg)", g->goal[w].piece);
        put(buf, n, &len, fmt, r->pos_err_m[w] * 1e3, r->rot_err_rad[w] * RAD_TO_DEG);
        return buf;
    }
    int first = 1;
    for (int i = 0; i < g->n; i++) {
        int missing = isnan(r->pos_err_m[i]) && isnan(r->rot_err_rad[i]);
        if (!missing && r->pos_err_m[i] <= r->pos_tol_m && r->rot_err_rad[i] <= r->rot_tol_rad) continue;
        if (missing) snprintf(fmt, sizeof fmt, "%spiece %c not observed", first ? "" : "; ", g->goal[i].piece);
        else
            snprintf(fmt, sizeof fmt, "%spiece %c %%.1f mm / %%.1f deg off its goal", first ? "" : "; ",
                     g->goal[i].piece);
        put(buf, n, &len, fmt, r->pos_err_m[i] * 1e3, r->rot_err_rad[i] * RAD_TO_DEG);
        first = 0;
    }
    put(buf, n, &len, " (bound %.3g mm / %.3g deg)", r->pos_tol_m * 1e3, r->rot_tol_rad * RAD_TO_DEG);
    return buf;
}

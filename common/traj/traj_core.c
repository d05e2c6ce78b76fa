/* The trajectory core: transitions, evaluation, joint polylines (see traj_core.h). */
#include "traj_core.h"

#include <math.h>
#include <string.h>

/* Largest polyline a single fit handles; longer ones are split into chunks
 * that start and end at rest [segments]. */
#define TC_CHUNK_SEGS 128
/* Chunks up to this many segments also try a stop at each waypoint [segments]. */
#define TC_GREEDY_MAX_SEGS 32

static double shape_g(double rho, double u)
{
    const double h = 1.0 / (1.0 - rho);
    if (u <= rho) return h * u * u / (2.0 * rho);
    if (u >= 1.0 - rho) return 1.0 - h * (1.0 - u) * (1.0 - u) / (2.0 * rho);
    return h * rho / 2.0 + h * (u - rho);
}

static double shape_dg(double rho, double u)
{
    const double h = 1.0 / (1.0 - rho);
    if (u <= rho) return h * u / rho;
    if (u >= 1.0 - rho) return h * (1.0 - u) / rho;
    return h;
}

static double shape_ddg(double rho, double u)
{
    const double h = 1.0 / (1.0 - rho);
    if (u < rho) return h / rho;
    if (u > 1.0 - rho) return -h / rho;
    return 0.0;
}

/* Integral of g from 0 to u (position of a transition). */
static double shape_G(double rho, double u)
{
    const double h = 1.0 / (1.0 - rho);
    if (u <= rho) return h * u * u * u / (6.0 * rho);
    if (u >= 1.0 - rho) {
        double w = 1.0 - u;   /* symmetry: g(u) = 1 - g(1 - u) */
        return u - 0.5 + h * w * w * w / (6.0 * rho);
    }
    double d = u - rho;
    return h * rho * rho / 6.0 + h * rho / 2.0 * d + h * d * d / 2.0;
}

double tc_transition_time(const tc_limits_t *lim, const double *va, const double *vb, double *rho_out)
{
    double best = INFINITY, best_rho = 0.5;
    for (int i = 1; i <= TC_RHO_STEPS; i++) {
        const double rho = 0.5 * i / TC_RHO_STEPS;
        double T = 0.0;
        for (int j = 0; j < lim->dim; j++) {
            const double dv = fabs(vb[j] - va[j]);
            const double ta = dv / (lim->acc[j] * (1.0 - rho));
            const double tj = sqrt(dv / (lim->jerk[j] * rho * (1.0 - rho)));
            if (ta > T) T = ta;
            if (tj > T) T = tj;
        }
        if (T < best) {
            best = T;
            best_rho = rho;
        }
    }
    *rho_out = best_rho;
    return best;
}

double tc_shape(double rho, double u) { return shape_g(rho, u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u)); }

double tc_duration(const tc_piece_t *pc, int n) { return n > 0 ? pc[n - 1].t0_s + pc[n - 1].dur_s : 0.0; }

void tc_eval(const tc_piece_t *pc, int n, int dim, double t, int *hint, double *q, double *qd, double *qdd,
             double *qddd)
{
    int i = *hint;
    if (i < 0 || i >= n) i = 0;
    while (i > 0 && t < pc[i].t0_s) i--;
    while (i + 1 < n && t >= pc[i].t0_s + pc[i].dur_s) i++;
    *hint = i;
    const tc_piece_t *p = &pc[i];
    double u = t - p->t0_s;
    if (u < 0.0) u = 0.0;
    int past = u >= p->dur_s;
    if (past) u = p->dur_s;
    const double T = p->dur_s;
    if (p->rho <= 0.0) {   /* cruise */
        for (int j = 0; j < dim; j++) {
            q[j] = p->p0[j] + p->va[j] * u;
            if (qd) qd[j] = past && p->stop_end ? 0.0 : p->va[j];
            if (qdd) qdd[j] = 0.0;
            if (qddd) qddd[j] = 0.0;
        }
        return;
    }
    const double tau = u / T;
    const double G = shape_G(p->rho, tau), g = shape_g(p->rho, tau);
    const double dg = shape_dg(p->rho, tau), ddg = past ? 0.0 : shape_ddg(p->rho, tau);
    for (int j = 0; j < dim; j++) {
        const double dv = p->vb[j] - p->va[j];
        q[j] = p->p0[j] + p->va[j] * u + dv * T * G;
        if (qd) qd[j] = p->va[j] + dv * g;
        if (qdd) qdd[j] = dv * dg / T;
        if (qddd) qddd[j] = dv * ddg / (T * T);
    }
}

/* ---- joint polylines --------------------------------------------------------- */

typedef struct {
    int m;                                    /* segments */
    double L[TC_CHUNK_SEGS][TC_MAX_DOF];      /* segment vectors [rad] */
    double D[TC_CHUNK_SEGS];                  /* segment durations [s] */
    unsigned char stop[TC_CHUNK_SEGS + 1];    /* junction k (start of segment k) is a stop; 0 and m always */
    double Tb[TC_CHUNK_SEGS + 1], rb[TC_CHUNK_SEGS + 1];   /* blend at junction k */
    double Ts[TC_CHUNK_SEGS], rs[TC_CHUNK_SEGS];           /* start of segment k from rest */
    double Te[TC_CHUNK_SEGS], re[TC_CHUNK_SEGS];           /* end of segment k to rest */
} chunk_t;

static void seg_vel(const chunk_t *c, int k, int dim, double *v)
{
    for (int j = 0; j < dim; j++) v[j] = c->L[k][j] / c->D[k];
}

/* One pass: transition times from the current durations; grows durations
 * that violate a constraint. Returns the number of durations grown. */
static int fit_pass(chunk_t *c, const tc_limits_t *lim)
{
    const int dim = lim->dim;
    double zero[TC_MAX_DOF] = {0}, va[TC_MAX_DOF], vb[TC_MAX_DOF];
    unsigned char grow[TC_CHUNK_SEGS];
    memset(grow, 0, sizeof grow);
    for (int k = 0; k < c->m; k++) {
        seg_vel(c, k, dim, vb);
        c->Ts[k] = c->stop[k] ? tc_transition_time(lim, zero, vb, &c->rs[k]) : 0.0;
        c->Te[k] = c->stop[k + 1] ? tc_transition_time(lim, vb, zero, &c->re[k]) : 0.0;
        c->Tb[k] = 0.0;
        if (k > 0 && !c->stop[k]) {
            seg_vel(c, k - 1, dim, va);
            c->Tb[k] = tc_transition_time(lim, va, vb, &c->rb[k]);
            for (int j = 0; j < dim; j++)
                if (c->Tb[k] * fabs(vb[j] - va[j]) / 8.0 > lim->dev[j]) grow[k - 1] = grow[k] = 1;
        }
    }
    for (int k = 0; k < c->m; k++) {
        double left = c->stop[k] ? c->Ts[k] : c->Tb[k];
        double right = c->stop[k + 1] ? c->Te[k] : (k + 1 < c->m ? c->Tb[k + 1] : 0.0);
        if (left / 2.0 + right / 2.0 > c->D[k]) grow[k] = 1;
    }
    int n = 0;
    for (int k = 0; k < c->m; k++)
        if (grow[k]) {
            c->D[k] *= TC_SLOW_FACTOR;
            n++;
        }
    return n;
}

static double chunk_time(const chunk_t *c)
{
    double t = 0.0;
    for (int k = 0; k < c->m; k++) t += c->D[k];
    for (int k = 0; k <= c->m; k++)
        if (c->stop[k]) t += (k > 0 ? c->Te[k - 1] : 0.0) / 2.0 + (k < c->m ? c->Ts[k] : 0.0) / 2.0;
    return t;
}

/* Fit the durations from the velocity-limited ones, to convergence. */
static int fit_from(chunk_t *c, const tc_limits_t *lim, const double *D0)
{
    memcpy(c->D, D0, sizeof(double) * (size_t)c->m);
    for (int it = 0; fit_pass(c, lim) > 0;)
        if (++it >= TC_MAX_ITER) return TC_ENOCONV;
    return TC_OK;
}

/* Blend where it pays: from all blends (except the forced stops), each
 * interior waypoint in turn becomes a stop when that makes the chunk faster
 * (a sharp corner is faster through rest than through a slow blend). */
static int fit_chunk(chunk_t *c, const tc_limits_t *lim)
{
    double D0[TC_CHUNK_SEGS];
    memcpy(D0, c->D, sizeof(double) * (size_t)c->m);
    if (fit_from(c, lim, D0) != TC_OK) return TC_ENOCONV;
    double best = chunk_time(c);
    for (int k = 1; k < c->m && c->m <= TC_GREEDY_MAX_SEGS; k++) {
        if (c->stop[k]) continue;
        c->stop[k] = 1;
        if (fit_from(c, lim, D0) == TC_OK && chunk_time(c) < best) {
            best = chunk_time(c);
        } else {
            c->stop[k] = 0;
        }
    }
    return fit_from(c, lim, D0);
}

static int put_piece(tc_piece_t *out, int cap, int *np, double *t, double T, double rho, int stop_end,
                     const double *p0, const double *va, const double *vb, int dim)
{
    if (!(T > 0.0)) return TC_OK;
    if (*np >= cap) return TC_ECAP;
    tc_piece_t *p = &out[(*np)++];
    memset(p, 0, sizeof *p);
    p->t0_s = *t;
    p->dur_s = T;
    p->rho = rho;
    p->stop_end = stop_end;
    for (int j = 0; j < dim; j++) {
        p->p0[j] = p0[j];
        p->va[j] = va[j];
        p->vb[j] = vb[j];
    }
    *t += T;
    return TC_OK;
}

/* Pieces of a fitted chunk whose first waypoint is w0; anchors every piece
 * on the waypoints (no accumulated drift). */
static int emit_chunk(const chunk_t *c, const double *w0, int dim, tc_piece_t *out, int cap, int *np, double *t)
{
    double w[TC_MAX_DOF], zero[TC_MAX_DOF] = {0}, v[TC_MAX_DOF], vn[TC_MAX_DOF], p[TC_MAX_DOF];
    memcpy(w, w0, sizeof(double) * (size_t)dim);
    int rc = TC_OK;
    for (int k = 0; k < c->m && rc == TC_OK; k++) {
        seg_vel(c, k, dim, v);
        double left = c->stop[k] ? c->Ts[k] : c->Tb[k];
        double right = c->stop[k + 1] ? c->Te[k] : (k + 1 < c->m ? c->Tb[k + 1] : 0.0);
        if (c->stop[k]) rc = put_piece(out, cap, np, t, c->Ts[k], c->rs[k], 0, w, zero, v, dim);
        for (int j = 0; j < dim; j++) p[j] = w[j] + v[j] * left / 2.0;
        double cruise = c->D[k] - left / 2.0 - right / 2.0;
        if (rc == TC_OK && cruise > 1e-12) rc = put_piece(out, cap, np, t, cruise, 0.0, 0, p, v, v, dim);
        double wn[TC_MAX_DOF];
        for (int j = 0; j < dim; j++) {
            wn[j] = w[j] + c->L[k][j];
            p[j] = wn[j] - v[j] * right / 2.0;
        }
        if (rc != TC_OK) break;
        if (c->stop[k + 1]) {
            rc = put_piece(out, cap, np, t, c->Te[k], c->re[k], 1, p, v, zero, dim);
        } else {
            seg_vel(c, k + 1, dim, vn);
            rc = put_piece(out, cap, np, t, c->Tb[k + 1], c->rb[k + 1], 0, p, v, vn, dim);
        }
        memcpy(w, wn, sizeof(double) * (size_t)dim);
    }
    return rc;
}

static int limits_valid(const tc_limits_t *lim)
{
    if (lim->dim < 1 || lim->dim > TC_MAX_DOF) return 0;
    for (int j = 0; j < lim->dim; j++)
        if (!(lim->vel[j] > 0.0 && lim->acc[j] > 0.0 && lim->jerk[j] > 0.0 && lim->dev[j] >= 0.0) ||
            !isfinite(lim->vel[j]) || !isfinite(lim->acc[j]) || !isfinite(lim->jerk[j]))
            return 0;
    return 1;
}

int tc_joint_build(const double (*wp)[TC_MAX_DOF], int n, const unsigned char *stop, const tc_limits_t *lim,
                   tc_piece_t *out, int cap, int *n_out, double *duration_s)
{
    static chunk_t c;   /* 60 kB: static, not on a real-time thread's stack; not re-entrant */
    *n_out = 0;
    *duration_s = 0.0;
    if (!limits_valid(lim) || n < 1) return TC_EINVAL;
    const int dim = lim->dim;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < dim; j++)
            if (!isfinite(wp[i][j])) return TC_EINVAL;
    double t = 0.0;
    int i = 0;   /* waypoint the next chunk starts from */
    while (i < n - 1) {
        memset(&c, 0, sizeof c);
        const int i0 = i;
        c.stop[0] = 1;
        /* Gather up to TC_CHUNK_SEGS non-zero segments. */
        while (i < n - 1 && c.m < TC_CHUNK_SEGS) {
            double len = 0.0;
            for (int j = 0; j < dim; j++) {
                c.L[c.m][j] = wp[i + 1][j] - wp[i][j];
                if (fabs(c.L[c.m][j]) > len) len = fabs(c.L[c.m][j]);
            }
            if (stop && i > 0 && stop[i]) c.stop[c.m] = c.m > 0 ? 1 : c.stop[c.m];
            i++;
            if (len <= 1e-12) continue;   /* a repeated waypoint */
            double D = 0.0;
            for (int j = 0; j < dim; j++)
                if (fabs(c.L[c.m][j]) / lim->vel[j] > D) D = fabs(c.L[c.m][j]) / lim->vel[j];
            c.D[c.m] = D;
            c.m++;
        }
        if (c.m == 0) break;
        c.stop[c.m] = 1;
        if (fit_chunk(&c, lim) != TC_OK) return TC_ENOCONV;
        int rc = emit_chunk(&c, wp[i0], dim, out, cap, n_out, &t);
        if (rc != TC_OK) return rc;
    }
    *duration_s = t;
    return TC_OK;
}

/* ---- lines ------------------------------------------------------------------- */

/* Distance of a transition va -> vb (1-D) within lim. */
static double trans_dist(const tc_limits_t *lim, double va, double vb, double *T, double *rho)
{
    *T = tc_transition_time(lim, &va, &vb, rho);
    return (va + vb) * *T / 2.0;
}

int tc_line_build(double zone_start_s, double zone_end_s, double v_zone_s, const tc_limits_t *lim, tc_piece_t *out,
                  int cap, int *n_out, double *duration_s)
{
    *n_out = 0;
    *duration_s = 0.0;
    if (!limits_valid(lim) || lim->dim != 1 || cap < TC_LINE_PIECES_MAX || !(zone_start_s >= 0.0) ||
        !(zone_end_s >= 0.0) || !(v_zone_s > 0.0) || !isfinite(v_zone_s))
        return TC_EINVAL;
    if (v_zone_s > lim->vel[0]) v_zone_s = lim->vel[0];
    /* Plateaus: lengths and speed limits. */
    double len[3], vmax[3];
    int P = 0, ti = 0;   /* plateaus, index of the transit */
    if (zone_start_s + zone_end_s >= 1.0) {
        len[P] = 1.0;
        vmax[P++] = zone_start_s > 0.0 || zone_end_s > 0.0 ? v_zone_s : lim->vel[0];
    } else {
        if (zone_start_s > 0.0) { len[P] = zone_start_s; vmax[P++] = v_zone_s; }
        len[P] = 1.0 - zone_start_s - zone_end_s;
        ti = P;
        vmax[P++] = lim->vel[0];
        if (zone_end_s > 0.0) { len[P] = zone_end_s; vmax[P++] = v_zone_s; }
    }
    double v[3];
    for (int i = 0; i < P; i++) v[i] = vmax[i];
    /* Slow a plateau until the transitions placed in it (in the faster of two
     * neighbours) fit; the zones first (they only hold their ends' 0 transitions
     * and do not depend on the transit speed). Bisection, bounded. */
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < P; i++) {
            if ((pass == 0) != (i != ti)) continue;
            double lo = 0.0, hi = vmax[i];
            for (int b = 0; b < 80; b++) {
                double vi = b == 0 ? hi : 0.5 * (lo + hi), T, r, need = 0.0;
                double vl = i > 0 ? v[i - 1] : 0.0, vr = i + 1 < P ? v[i + 1] : 0.0;
                if (vi > vl) need += trans_dist(lim, vl, vi, &T, &r);
                if (vi > vr) need += trans_dist(lim, vi, vr, &T, &r);
                if (need <= len[i]) {
                    lo = vi;
                    if (b == 0) break;
                } else {
                    hi = vi;
                }
            }
            v[i] = lo;
            if (!(v[i] > 0.0)) return TC_EINVAL;
        }
    }
    /* Emit: per plateau, [transition in from the slower left] cruise [transition out to the slower right]. */
    double t = 0.0, s = 0.0;
    for (int i = 0; i < P; i++) {
        double vl = i > 0 ? v[i - 1] : 0.0, vr = i + 1 < P ? v[i + 1] : 0.0, T, r;
        double used = 0.0;
        if (v[i] > vl) {
            double d = trans_dist(lim, vl, v[i], &T, &r);
            if (put_piece(out, cap, n_out, &t, T, r, 0, &s, &vl, &v[i], 1) != TC_OK) return TC_ECAP;
            s += d;
            used += d;
        }
        double Tr = 0.0, rr = 0.0, dr = 0.0;
        if (v[i] > vr) dr = trans_dist(lim, v[i], vr, &Tr, &rr);
        double cruise = len[i] - used - dr;
        if (cruise > 1e-12) {
            if (put_piece(out, cap, n_out, &t, cruise / v[i], 0.0, 0, &s, &v[i], &v[i], 1) != TC_OK) return TC_ECAP;
            s += cruise;
        }
        if (v[i] > vr) {
            if (put_piece(out, cap, n_out, &t, Tr, rr, i + 1 == P, &s, &v[i], &vr, 1) != TC_OK) return TC_ECAP;
            s += dr;
        }
    }
    *duration_s = t;
    return TC_OK;
}

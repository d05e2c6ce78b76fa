/* Token and value parsers of the plan format v1 parser (see
 * wpf_parse_internal.h, FORMAT.md): numbers, indices, piece letters, token
 * counts, joint vectors and poses, each failing with line, column and what
 * was expected. */
#include "wpf/wpf_parse_internal.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int error_vset(wpf_error_t *err, int line, int col, const char *fmt, va_list ap)
{
    err->line = line;
    err->col = col;
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    return WPF_ESYNTAX;
}

int wpf_error_set(wpf_error_t *err, int line, int col, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int rc = error_vset(err, line, col, fmt, ap);
    va_end(ap);
    return rc;
}

int wpfp_fail(parser_t *ps, int line, int col, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int rc = error_vset(ps->err, line, col, fmt, ap);
    va_end(ap);
    return rc;
}

int wpfp_tok_is(const token_t *t, const char *word)
{
    size_t n = strlen(word);
    return (size_t)t->len == n && memcmp(t->s, word, n) == 0;
}

/* Copy a token for messages, truncated with "..." so messages stay short. */
const char *wpfp_tok_str(const token_t *t, char *buf, size_t cap)
{
    size_t n = (size_t)t->len;
    if (n + 1 > cap) {
        n = cap - 4;
        memcpy(buf, t->s, n);
        memcpy(buf + n, "...", 4);
    } else {
        memcpy(buf, t->s, n);
        buf[n] = '\0';
    }
    return buf;
}

/* Decimal floating point only: [+-]? (d+ [. d*]? | . d+) ([eE] [+-]? d+)?
 * Anything else (hex, nan, inf, trailing characters) is rejected; so is a
 * value that overflows to infinity. */
int wpfp_parse_number(parser_t *ps, const token_t *t, const char *what, double *out)
{
    char buf[64], shown[40];
    int i = 0, digits = 0;
    const char *s = t->s;
    int n = t->len;
    if (i < n && (s[i] == '+' || s[i] == '-')) i++;
    while (i < n && s[i] >= '0' && s[i] <= '9') { i++; digits++; }
    if (i < n && s[i] == '.') {
        i++;
        while (i < n && s[i] >= '0' && s[i] <= '9') { i++; digits++; }
    }
    if (digits > 0 && i < n && (s[i] == 'e' || s[i] == 'E')) {
        int exp_digits = 0;
        i++;
        if (i < n && (s[i] == '+' || s[i] == '-')) i++;
        while (i < n && s[i] >= '0' && s[i] <= '9') { i++; exp_digits++; }
        if (exp_digits == 0) digits = 0;
    }
    if (digits == 0 || i != n) {
        int k = (n > 0 && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
        const char *rest = s + k;
        int rn = n - k;
        if ((rn == 3 && (strncmp(rest, "nan", 3) == 0 || strncmp(rest, "NaN", 3) == 0 ||
                         strncmp(rest, "NAN", 3) == 0)) ||
            (rn == 3 && (strncmp(rest, "inf", 3) == 0 || strncmp(rest, "Inf", 3) == 0 ||
                         strncmp(rest, "INF", 3) == 0)) ||
            (rn == 8 && (strncmp(rest, "infinity", 8) == 0 || strncmp(rest, "Infinity", 8) == 0)))
            return wpfp_fail(ps, ps->lineno, t->col, "NaN/Inf not allowed: expected a finite decimal number for %s, got '%s'",
                        what, wpfp_tok_str(t, shown, sizeof shown));
        return wpfp_fail(ps, ps->lineno, t->col, "expected a decimal number for %s, got '%s'",
                    what, wpfp_tok_str(t, shown, sizeof shown));
    }
    if ((size_t)n >= sizeof buf)
        return wpfp_fail(ps, ps->lineno, t->col, "number too long for %s (max %d chars)", what,
                    (int)sizeof buf - 1);
    memcpy(buf, s, (size_t)n);
    buf[n] = '\0';
    errno = 0;
    char *end = NULL;
    double v = strtod(buf, &end);
    if (end != buf + n)
        return wpfp_fail(ps, ps->lineno, t->col, "expected a decimal number for %s, got '%s'",
                    what, wpfp_tok_str(t, shown, sizeof shown));
    if (!isfinite(v) || (errno == ERANGE && fabs(v) > 1.0))
        return wpfp_fail(ps, ps->lineno, t->col, "number out of range for %s: '%s' (NaN/Inf not allowed)",
                    what, wpfp_tok_str(t, shown, sizeof shown));
    /* Underflow to a subnormal or zero is harmless: the value is ~0. */
    *out = v;
    return WPF_OK;
}

int wpfp_parse_index(parser_t *ps, const token_t *t, int *out)
{
    char shown[40];
    int v = 0;
    if (t->len == 0 || t->len > 3) goto bad;
    for (int i = 0; i < t->len; i++) {
        if (t->s[i] < '0' || t->s[i] > '9') goto bad;
        v = v * 10 + (t->s[i] - '0');
    }
    *out = v;
    return WPF_OK;
bad:
    return wpfp_fail(ps, ps->lineno, t->col, "expected a pose index 0..%d, got '%s'",
                WPF_MAX_POSE_INDEX, wpfp_tok_str(t, shown, sizeof shown));
}

int wpfp_parse_piece(parser_t *ps, const token_t *t, char *out)
{
    char shown[40];
    if (t->len == 1 && wpf_piece_name_ok(t->s[0])) {
        *out = t->s[0];
        return WPF_OK;
    }
    return wpfp_fail(ps, ps->lineno, t->col,
                     "expected a piece letter (one upper-case letter: V L T Z A B P or a scene's own part), got '%s'",
                wpfp_tok_str(t, shown, sizeof shown));
}

/* Exactly `want` values after the keyword: complain at the first extra token
 * or at the end of the line. */
int wpfp_expect_count(parser_t *ps, const token_t *tok, int ntok, int line_len, int want,
                        const char *usage)
{
    int got = ntok - 1;
    if (got == want) return WPF_OK;
    if (got > want) {
        char shown[40];
        int idx = want + 1;
        if (idx >= WPF_MAX_TOKENS) idx = WPF_MAX_TOKENS - 1;
        return wpfp_fail(ps, ps->lineno, tok[idx].col,
                    "wrong token count: expected '%s' (%d value%s), got %d (trailing garbage '%s')",
                    usage, want, want == 1 ? "" : "s", got, wpfp_tok_str(&tok[idx], shown, sizeof shown));
    }
    return wpfp_fail(ps, ps->lineno, line_len + 1,
                "wrong token count: expected '%s' (%d value%s), got %d", usage, want,
                want == 1 ? "" : "s", got);
}

static int wpfp_parse_numbers(parser_t *ps, const token_t *tok, int first, int count, const char *what,
                         double *out)
{
    for (int i = 0; i < count; i++) {
        int rc = wpfp_parse_number(ps, &tok[first + i], what, &out[i]);
        if (rc != WPF_OK) return rc;
    }
    return WPF_OK;
}

int wpfp_parse_joints(parser_t *ps, const token_t *tok, int first, double q[UR5E_DOF])
{
    int rc = wpfp_parse_numbers(ps, tok, first, UR5E_DOF, "a joint value [rad]", q);
    if (rc != WPF_OK) return rc;
    const ur_model_t *m = wpf_plan_model(ps->plan);
    for (int j = 0; j < UR5E_DOF; j++) {
        if (q[j] < m->q_min_rad[j] || q[j] > m->q_max_rad[j])
            return wpfp_fail(ps, ps->lineno, tok[first + j].col,
                        "joint value outside limits: joint %d = %.9g rad, expected within [%.9g, %.9g]",
                        j + 1, q[j], m->q_min_rad[j], m->q_max_rad[j]);
    }
    return WPF_OK;
}

int wpfp_parse_pose(parser_t *ps, const token_t *tok, int first, double p[3], double qwxyz[4])
{
    int rc = wpfp_parse_numbers(ps, tok, first, 3, "a position [m]", p);
    if (rc != WPF_OK) return rc;
    rc = wpfp_parse_numbers(ps, tok, first + 3, 4, "a quaternion component", qwxyz);
    if (rc != WPF_OK) return rc;
    double n = sqrt(qwxyz[0] * qwxyz[0] + qwxyz[1] * qwxyz[1] + qwxyz[2] * qwxyz[2] +
                    qwxyz[3] * qwxyz[3]);
    if (fabs(n - 1.0) > WPF_QUAT_UNIT_TOL)
        return wpfp_fail(ps, ps->lineno, tok[first + 3].col,
                    "quaternion not unit: norm %.9g, expected 1 within %g (order qw qx qy qz)", n,
                    WPF_QUAT_UNIT_TOL);
    return WPF_OK;
}

int wpf_grip_overlaps(const wpf_plan_t *plan, int i, int holding)
{
    const wpf_segment_t *sg = plan->segments;
    return i >= 0 && i + 1 < plan->num_segments && sg[i].kind == WPF_SEG_GRIP && sg[i + 1].kind == WPF_SEG_JOINT &&
           !holding && (i == 0 || sg[i - 1].kind == WPF_SEG_LINE || sg[i - 1].kind == WPF_SEG_JOINT);
}

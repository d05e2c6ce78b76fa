/* Strict parser of the plan (waypoint) file format v1 (see FORMAT.md).
 * One line at a time into a caller-given wpf_plan_t; no heap allocation.
 * Every error records line, column and what was expected. A line is
 * dispatched on its keyword through a table (keyword, token count, checks,
 * handler); the token and value parsers are in wpf_values.c. */
#include "wpf/wpf.h"
#include "wpf/wpf_parse_internal.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int require_header(parser_t *ps, const token_t *kw)
{
    if (!ps->header_line[HDR_ROBOT])
        return wpfp_fail(ps, ps->lineno, kw->col, "expected 'robot MODEL' (ur3e ur5e ur10e ur16e) before the first segment");
    if (!ps->header_line[HDR_TCP])
        return wpfp_fail(ps, ps->lineno, kw->col, "expected 'tcp x y z qw qx qy qz' before the first segment");
    if (!ps->header_line[HDR_HOME])
        return wpfp_fail(ps, ps->lineno, kw->col, "expected 'home j1 .. j6' before the first segment");
    return WPF_OK;
}

static int new_segment(parser_t *ps, const token_t *kw, wpf_seg_kind_t kind, wpf_segment_t **out)
{
    wpf_plan_t *pl = ps->plan;
    int rc = require_header(ps, kw);
    if (rc != WPF_OK) return rc;
    if (pl->num_segments >= WPF_MAX_SEGMENTS)
        return wpfp_fail(ps, ps->lineno, kw->col, "too many segments: WPF_MAX_SEGMENTS = %d exceeded",
                    WPF_MAX_SEGMENTS);
    wpf_segment_t *s = &pl->segments[pl->num_segments++];
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->line = ps->lineno;
    *out = s;
    return WPF_OK;
}

static const wpf_part_pose_t *find_part(const wpf_plan_t *pl, char piece, int k)
{
    for (int i = 0; i < pl->num_parts; i++)
        if (pl->parts[i].piece == piece && pl->parts[i].k == k) return &pl->parts[i];
    return NULL;
}

/* ---- keyword table ------------------------------------------------------------
 * A line is handled by the table entry of its first token: `check` (state
 * preconditions, optional), then the token count (`values` after the keyword,
 * or KW_HANDLER_COUNTS when the handler reads a sub-keyword first), then
 * `handle`. The order of these steps is what the error messages promise
 * (e.g. a duplicate 'robot' is reported before its token count). */
typedef struct keyword keyword_t;
typedef int (*kw_fn_t)(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len);

#define KW_HANDLER_COUNTS (-1)

struct keyword {
    const char *word;
    unsigned blocks;     /* block table only: the blocks (1 << BLOCK_*) the line belongs to */
    int values;          /* tokens after the keyword, or KW_HANDLER_COUNTS */
    const char *usage;   /* for the wrong-token-count message */
    int header;          /* HDR_* of a once-only header line (its line is recorded), else -1 */
    kw_fn_t check;       /* optional, before the token count */
    kw_fn_t handle;
};

/* Once, and before the first segment. */
static int check_header_once(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    (void)ntok; (void)line_len;
    if (ps->header_line[k->header])
        return wpfp_fail(ps, ps->lineno, tok[0].col, "duplicate '%s' (first at line %d)", k->word,
                    ps->header_line[k->header]);
    if (ps->plan->num_segments > 0)
        return wpfp_fail(ps, ps->lineno, tok[0].col, "'%s' must come before the first segment", k->word);
    return WPF_OK;
}

static int check_before_segments(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    (void)ntok; (void)line_len;
    if (ps->plan->num_segments > 0)
        return wpfp_fail(ps, ps->lineno, tok[0].col, "%s lines must come before the first segment (line %d)", k->word,
                    ps->plan->segments[0].line);
    return WPF_OK;
}

static int kw_robot(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    char shown[40];
    (void)k; (void)ntok; (void)line_len;
    const ur_model_t *m;
    wpfp_tok_str(&tok[1], shown, sizeof shown);
    m = ((size_t)tok[1].len < sizeof ps->plan->robot) ? ur_model_by_name(shown) : NULL;
    if (!m)
        return wpfp_fail(ps, ps->lineno, tok[1].col, "unsupported robot '%s', expected one of %s", shown,
                         ur_model_names());
    memcpy(ps->plan->robot, m->name, strlen(m->name) + 1);
    return WPF_OK;
}

static int kw_scene(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    (void)k; (void)ntok; (void)line_len;
    if (tok[1].len > WPF_MAX_NAME_LEN)
        return wpfp_fail(ps, ps->lineno, tok[1].col, "scene name too long: WPF_MAX_NAME_LEN = %d exceeded",
                    WPF_MAX_NAME_LEN);
    memcpy(ps->plan->scene, tok[1].s, (size_t)tok[1].len);
    ps->plan->scene[tok[1].len] = '\0';
    return WPF_OK;
}

static int kw_tcp(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    (void)k; (void)ntok; (void)line_len;
    return wpfp_parse_pose(ps, tok, 1, ps->plan->tcp_p_m, ps->plan->tcp_q_wxyz);
}

/* tolerance POS_M ROT_RAD: the start-pose error the planner kept clear of (its
 * --pose-tolerance); the executive bounds its observation corrections by it. */
static int kw_tolerance(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    double v[2];
    int rc;
    (void)k; (void)ntok; (void)line_len;
    if ((rc = wpfp_parse_number(ps, &tok[1], "a position tolerance [m]", &v[0])) != WPF_OK) return rc;
    if ((rc = wpfp_parse_number(ps, &tok[2], "a rotation tolerance [rad]", &v[1])) != WPF_OK) return rc;
    if (v[0] < 0.0 || v[0] > WPF_TOLERANCE_MAX_M)
        return wpfp_fail(ps, ps->lineno, tok[1].col, "position tolerance %.9g m out of range, expected 0 <= t <= %g",
                         v[0], WPF_TOLERANCE_MAX_M);
    if (v[1] < 0.0 || v[1] > WPF_TOLERANCE_MAX_RAD)
        return wpfp_fail(ps, ps->lineno, tok[2].col, "rotation tolerance %.9g rad out of range, expected 0 <= t <= %g",
                         v[1], WPF_TOLERANCE_MAX_RAD);
    ps->plan->tolerance_m = v[0];
    ps->plan->tolerance_rad = v[1];
    ps->plan->tolerance_line = ps->lineno;
    return WPF_OK;
}

/* release H_M: every place opens the hand H above the piece's pose and the
 * piece drops onto its support (the checker carries it to there). */
static int kw_release(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    double h;
    int rc;
    (void)k; (void)ntok; (void)line_len;
    if ((rc = wpfp_parse_number(ps, &tok[1], "a release height [m]", &h)) != WPF_OK) return rc;
    if (h < 0.0 || h > WPF_RELEASE_MAX_M)
        return wpfp_fail(ps, ps->lineno, tok[1].col, "release height %.9g m out of range, expected 0 <= h <= %g", h,
                         WPF_RELEASE_MAX_M);
    ps->plan->release_m = h;
    return WPF_OK;
}

static int kw_home(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    (void)k; (void)ntok; (void)line_len;
    return wpfp_parse_joints(ps, tok, 1, ps->plan->home_rad);
}

static int kw_part(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    wpf_plan_t *pl = ps->plan;
    wpf_part_pose_t pp;
    int rc;
    (void)k; (void)ntok; (void)line_len;
    memset(&pp, 0, sizeof pp);
    if ((rc = wpfp_parse_piece(ps, &tok[1], &pp.piece)) != WPF_OK) return rc;
    if ((rc = wpfp_parse_index(ps, &tok[2], &pp.k)) != WPF_OK) return rc;
    if ((rc = wpfp_parse_pose(ps, tok, 3, pp.p_m, pp.q_wxyz)) != WPF_OK) return rc;
    const wpf_part_pose_t *dup = find_part(pl, pp.piece, pp.k);
    if (dup != NULL)
        return wpfp_fail(ps, ps->lineno, tok[2].col, "duplicate pose %c %d (first at line %d)", pp.piece, pp.k,
                    dup->line);
    if (pl->num_parts >= WPF_MAX_PART_POSES)
        return wpfp_fail(ps, ps->lineno, tok[0].col, "too many part poses: WPF_MAX_PART_POSES = %d exceeded",
                    WPF_MAX_PART_POSES);
    pp.line = ps->lineno;
    pl->parts[pl->num_parts++] = pp;
    return WPF_OK;
}

static int kw_joint(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    wpf_segment_t *s = NULL;
    int rc;
    (void)k; (void)ntok; (void)line_len;
    if ((rc = new_segment(ps, &tok[0], WPF_SEG_JOINT, &s)) != WPF_OK) return rc;
    s->first_waypoint = ps->plan->num_waypoints;
    ps->block = BLOCK_JOINT;
    ps->block_line = ps->lineno;
    return WPF_OK;
}

static int kw_line(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    wpf_segment_t *s = NULL;
    double v;
    int rc;
    (void)k; (void)ntok; (void)line_len;
    if ((rc = wpfp_parse_number(ps, &tok[1], "a speed [m/s]", &v)) != WPF_OK) return rc;
    if (!(v > 0.0) || v > WPF_LINE_SPEED_MAX_M_S)
        return wpfp_fail(ps, ps->lineno, tok[1].col, "line speed %.9g m/s out of range, expected 0 < v <= %g", v,
                    WPF_LINE_SPEED_MAX_M_S);
    if ((rc = new_segment(ps, &tok[0], WPF_SEG_LINE, &s)) != WPF_OK) return rc;
    s->speed_m_s = v;
    s->contact = WPF_CONTACT_UNSET;
    ps->block = BLOCK_LINE;
    ps->block_line = ps->lineno;
    ps->line_has_to = 0;
    ps->line_has_q = 0;
    ps->line_has_contact = 0;
    return WPF_OK;
}

static int kw_grip(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    wpf_segment_t *s = NULL;
    double v[2];
    int rc;
    (void)k; (void)ntok; (void)line_len;
    if ((rc = wpfp_parse_number(ps, &tok[1], "a width [m]", &v[0])) != WPF_OK) return rc;
    if ((rc = wpfp_parse_number(ps, &tok[2], "a rotation [rad]", &v[1])) != WPF_OK) return rc;
    if (v[0] < 0.0 || v[0] > WPF_GRIP_WIDTH_MAX_M)
        return wpfp_fail(ps, ps->lineno, tok[1].col, "grip width %.9g m out of range, expected 0 <= w <= %g", v[0],
                    WPF_GRIP_WIDTH_MAX_M);
    if (fabs(v[1]) > WPF_GRIP_ROT_MAX_RAD)
        return wpfp_fail(ps, ps->lineno, tok[2].col, "grip rotation %.9g rad out of range, expected -pi/2 <= r <= pi/2",
                    v[1]);
    if ((rc = new_segment(ps, &tok[0], WPF_SEG_GRIP, &s)) != WPF_OK) return rc;
    s->width_m = v[0];
    s->rotation_rad = v[1];
    return WPF_OK;
}

/* event pick|place P k: the sub-keyword decides the usage, so the count is checked here. */
static int kw_event(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    wpf_segment_t *s = NULL;
    char shown[40], piece;
    int kidx, rc;
    (void)k;
    if (ntok < 2)
        return wpfp_fail(ps, ps->lineno, line_len + 1, "wrong token count: expected 'event pick P k' or 'event place P k'");
    int is_pick = wpfp_tok_is(&tok[1], "pick");
    if (!is_pick && !wpfp_tok_is(&tok[1], "place"))
        return wpfp_fail(ps, ps->lineno, tok[1].col, "unknown event '%s', expected pick or place",
                    wpfp_tok_str(&tok[1], shown, sizeof shown));
    if ((rc = wpfp_expect_count(ps, tok, ntok, line_len, 3, is_pick ? "event pick P k" : "event place P k")) != WPF_OK)
        return rc;
    if ((rc = wpfp_parse_piece(ps, &tok[2], &piece)) != WPF_OK) return rc;
    if ((rc = wpfp_parse_index(ps, &tok[3], &kidx)) != WPF_OK) return rc;
    if (find_part(ps->plan, piece, kidx) == NULL)
        return wpfp_fail(ps, ps->lineno, tok[2].col,
                    "event refers to undeclared pose %c %d (expected a 'part %c %d ...' line)", piece, kidx, piece,
                    kidx);
    if (is_pick && ps->held_piece != 0)
        return wpfp_fail(ps, ps->lineno, tok[1].col, "pick of %c while %c is still held (picked at line %d)", piece,
                    ps->held_piece, ps->held_line);
    if (!is_pick && ps->held_piece != piece) {
        if (ps->held_piece == 0)
            return wpfp_fail(ps, ps->lineno, tok[1].col, "place of %c, but no piece is held", piece);
        return wpfp_fail(ps, ps->lineno, tok[2].col, "place of %c, but %c is held (picked at line %d)", piece,
                    ps->held_piece, ps->held_line);
    }
    if ((rc = new_segment(ps, &tok[0], is_pick ? WPF_SEG_PICK : WPF_SEG_PLACE, &s)) != WPF_OK) return rc;
    s->piece = piece;
    s->k = kidx;
    if (is_pick) {
        ps->held_piece = piece;
        ps->held_line = ps->lineno;
    } else {
        ps->held_piece = 0;
    }
    return WPF_OK;
}

/* Keywords that are known but out of place outside a block. */
static int kw_wpf_again(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    (void)k; (void)ntok; (void)line_len;
    return wpfp_fail(ps, ps->lineno, tok[0].col, "duplicate 'wpf': the version line appears once, first");
}

static int kw_end_outside(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    (void)k; (void)ntok; (void)line_len;
    return wpfp_fail(ps, ps->lineno, tok[0].col, "'end' without an open joint or line segment");
}

static int kw_block_line_outside(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    (void)ntok; (void)line_len;
    return wpfp_fail(ps, ps->lineno, tok[0].col, "'%s' outside a segment: expected 'joint' or 'line' before it", k->word);
}

/* Lines inside a joint or line block. */
static int blk_end(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    const wpf_segment_t *s = &ps->plan->segments[ps->plan->num_segments - 1];
    (void)k; (void)ntok; (void)line_len;
    if (ps->block == BLOCK_JOINT && s->num_waypoints == 0)
        return wpfp_fail(ps, ps->lineno, tok[0].col, "expected at least one 'q' line in the joint segment opened at line %d",
                    ps->block_line);
    if (ps->block == BLOCK_LINE && !ps->line_has_to)
        return wpfp_fail(ps, ps->lineno, tok[0].col, "expected 'to x y z qw qx qy qz' in the line segment opened at line %d",
                    ps->block_line);
    if (ps->block == BLOCK_LINE && !ps->line_has_q)
        return wpfp_fail(ps, ps->lineno, tok[0].col, "expected 'q j1 .. j6' in the line segment opened at line %d",
                    ps->block_line);
    ps->block = BLOCK_NONE;
    return WPF_OK;
}

static int blk_q(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    wpf_plan_t *pl = ps->plan;
    wpf_segment_t *s = &pl->segments[pl->num_segments - 1];
    int rc;
    (void)k; (void)ntok; (void)line_len;
    if (ps->block == BLOCK_JOINT) {
        if (pl->num_waypoints >= WPF_MAX_WAYPOINTS)
            return wpfp_fail(ps, ps->lineno, tok[0].col, "too many joint waypoints: WPF_MAX_WAYPOINTS = %d exceeded",
                        WPF_MAX_WAYPOINTS);
        if ((rc = wpfp_parse_joints(ps, tok, 1, pl->waypoints_rad[pl->num_waypoints])) != WPF_OK) return rc;
        pl->num_waypoints++;
        s->num_waypoints++;
        return WPF_OK;
    }
    if (!ps->line_has_to)
        return wpfp_fail(ps, ps->lineno, tok[0].col, "expected 'to' before 'q' in the line segment opened at line %d",
                    ps->block_line);
    if (ps->line_has_q)
        return wpfp_fail(ps, ps->lineno, tok[0].col,
                    "expected 'end': a line segment takes exactly one 'q' (segment opened at line %d)", ps->block_line);
    if ((rc = wpfp_parse_joints(ps, tok, 1, s->q_target_rad)) != WPF_OK) return rc;
    ps->line_has_q = 1;
    s->q_line = ps->lineno;
    return WPF_OK;
}

static int blk_to_once(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    (void)k; (void)ntok; (void)line_len;
    if (ps->line_has_to)
        return wpfp_fail(ps, ps->lineno, tok[0].col,
                    "expected 'q' or 'end': a line segment takes exactly one 'to' (segment opened at line %d)",
                    ps->block_line);
    return WPF_OK;
}

static int blk_to(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    wpf_segment_t *s = &ps->plan->segments[ps->plan->num_segments - 1];
    int rc;
    (void)k; (void)ntok; (void)line_len;
    if ((rc = wpfp_parse_pose(ps, tok, 1, s->to_p_m, s->to_q_wxyz)) != WPF_OK) return rc;
    ps->line_has_to = 1;
    s->to_line = ps->lineno;
    return WPF_OK;
}

static int blk_contact(parser_t *ps, const keyword_t *k, const token_t *tok, int ntok, int line_len)
{
    wpf_segment_t *s = &ps->plan->segments[ps->plan->num_segments - 1];
    char shown[40];
    (void)k; (void)ntok; (void)line_len;
    if (ps->line_has_contact)
        return wpfp_fail(ps, ps->lineno, tok[0].col,
                    "a line segment takes at most one 'contact' (segment opened at line %d)", ps->block_line);
    if (ps->line_has_q)
        return wpfp_fail(ps, ps->lineno, tok[0].col,
                    "expected 'end': 'contact' comes before 'q' (segment opened at line %d)", ps->block_line);
    if (wpfp_tok_is(&tok[1], "start")) s->contact = WPF_CONTACT_START;
    else if (wpfp_tok_is(&tok[1], "end")) s->contact = WPF_CONTACT_END;
    else if (wpfp_tok_is(&tok[1], "both")) s->contact = WPF_CONTACT_START | WPF_CONTACT_END;
    else if (wpfp_tok_is(&tok[1], "none")) s->contact = WPF_CONTACT_NONE;
    else
        return wpfp_fail(ps, ps->lineno, tok[1].col, "expected start, end, both or none after 'contact', got '%s'",
                    wpfp_tok_str(&tok[1], shown, sizeof shown));
    ps->line_has_contact = 1;
    s->contact_line = ps->lineno;
    return WPF_OK;
}

#define IN_JOINT (1u << BLOCK_JOINT)
#define IN_LINE  (1u << BLOCK_LINE)

static const keyword_t block_keywords[] = {
    {"end", IN_JOINT | IN_LINE, 0, "end", -1, NULL, blk_end},
    {"q", IN_JOINT | IN_LINE, UR5E_DOF, "q j1 j2 j3 j4 j5 j6", -1, NULL, blk_q},
    {"to", IN_LINE, 7, "to x y z qw qx qy qz", -1, blk_to_once, blk_to},
    {"contact", IN_LINE, 1, "contact start|end|both|none", -1, NULL, blk_contact},
};

static const keyword_t top_keywords[] = {
    {"wpf", 0, KW_HANDLER_COUNTS, NULL, -1, NULL, kw_wpf_again},
    {"robot", 0, 1, "robot MODEL", HDR_ROBOT, check_header_once, kw_robot},
    {"scene", 0, 1, "scene NAME", HDR_SCENE, check_header_once, kw_scene},
    {"tcp", 0, 7, "tcp x y z qw qx qy qz", HDR_TCP, check_header_once, kw_tcp},
    {"home", 0, UR5E_DOF, "home j1 j2 j3 j4 j5 j6", HDR_HOME, check_header_once, kw_home},
    {"tolerance", 0, 2, "tolerance POS_M ROT_RAD", HDR_TOLERANCE, check_header_once, kw_tolerance},
    {"release", 0, 1, "release H_M", HDR_RELEASE, check_header_once, kw_release},
    {"part", 0, 9, "part P k x y z qw qx qy qz", -1, check_before_segments, kw_part},
    {"joint", 0, 0, "joint", -1, NULL, kw_joint},
    {"line", 0, 1, "line v", -1, NULL, kw_line},
    {"grip", 0, 2, "grip w r", -1, NULL, kw_grip},
    {"event", 0, KW_HANDLER_COUNTS, NULL, -1, NULL, kw_event},
    {"end", 0, KW_HANDLER_COUNTS, NULL, -1, NULL, kw_end_outside},
    {"q", 0, KW_HANDLER_COUNTS, NULL, -1, NULL, kw_block_line_outside},
    {"to", 0, KW_HANDLER_COUNTS, NULL, -1, NULL, kw_block_line_outside},
    {"contact", 0, KW_HANDLER_COUNTS, NULL, -1, NULL, kw_block_line_outside},
};

#define KW_NOT_FOUND 1   /* dispatch(): no entry for this keyword (here) */

static int dispatch(parser_t *ps, const keyword_t *table, size_t n, unsigned block_bit, const token_t *tok,
                    int ntok, int line_len)
{
    for (size_t i = 0; i < n; i++) {
        const keyword_t *k = &table[i];
        if (!wpfp_tok_is(&tok[0], k->word) || (block_bit && !(k->blocks & block_bit))) continue;
        int rc;
        if (k->check && (rc = k->check(ps, k, tok, ntok, line_len)) != WPF_OK) return rc;
        if (k->values != KW_HANDLER_COUNTS &&
            (rc = wpfp_expect_count(ps, tok, ntok, line_len, k->values, k->usage)) != WPF_OK)
            return rc;
        if ((rc = k->handle(ps, k, tok, ntok, line_len)) != WPF_OK) return rc;
        if (k->header >= 0) ps->header_line[k->header] = ps->lineno;
        return WPF_OK;
    }
    return KW_NOT_FOUND;
}

static int handle_line_tokens(parser_t *ps, const token_t *tok, int ntok, int line_len)
{
    const token_t *kw = &tok[0];
    char shown[40];
    int rc;

    if (!ps->seen_magic) {
        if (!wpfp_tok_is(kw, "wpf"))
            return wpfp_fail(ps, ps->lineno, kw->col,
                        "expected 'wpf 1' as the first line that is not blank or a comment, got '%s'",
                        wpfp_tok_str(kw, shown, sizeof shown));
        if ((rc = wpfp_expect_count(ps, tok, ntok, line_len, 1, "wpf 1")) != WPF_OK) return rc;
        if (!wpfp_tok_is(&tok[1], "1"))
            return wpfp_fail(ps, ps->lineno, tok[1].col, "unsupported format version '%s', expected 1",
                        wpfp_tok_str(&tok[1], shown, sizeof shown));
        ps->seen_magic = 1;
        return WPF_OK;
    }

    /* Inside a segment block only its own lines and `end` are allowed. */
    if (ps->block != BLOCK_NONE) {
        rc = dispatch(ps, block_keywords, sizeof block_keywords / sizeof block_keywords[0], 1u << ps->block, tok,
                      ntok, line_len);
        if (rc != KW_NOT_FOUND) return rc;
        return wpfp_fail(ps, ps->lineno, kw->col, "expected %s inside the %s segment opened at line %d, got '%s'",
                    ps->block == BLOCK_JOINT ? "'q' or 'end'" : "'to', 'q', 'contact' or 'end'",
                    ps->block == BLOCK_JOINT ? "joint" : "line", ps->block_line,
                    wpfp_tok_str(kw, shown, sizeof shown));
    }

    rc = dispatch(ps, top_keywords, sizeof top_keywords / sizeof top_keywords[0], 0, tok, ntok, line_len);
    if (rc != KW_NOT_FOUND) return rc;
    return wpfp_fail(ps, ps->lineno, kw->col,
                "unknown keyword '%s', expected one of robot scene tcp home tolerance release part joint line grip event",
                wpfp_tok_str(kw, shown, sizeof shown));
}

/* Split one line (without its newline) into tokens and handle it. */
static int parse_line(parser_t *ps, const char *line, int len)
{
    token_t tok[WPF_MAX_TOKENS];
    int ntok = 0;
    int content_len = len;   /* up to the comment */
    for (int i = 0; i < len; i++) {
        unsigned char c = (unsigned char)line[i];
        if (c == '#') {
            content_len = i;
            break;
        }
        if ((c < 0x20 && c != '\t') || c == 0x7f)
            return wpfp_fail(ps, ps->lineno, i + 1, "invalid character 0x%02x, expected text (tokens separated by spaces or tabs)", c);
    }
    int i = 0;
    while (i < content_len) {
        while (i < content_len && (line[i] == ' ' || line[i] == '\t')) i++;
        if (i >= content_len) break;
        int start = i;
        while (i < content_len && line[i] != ' ' && line[i] != '\t') i++;
        if (ntok < WPF_MAX_TOKENS) {
            tok[ntok].s = line + start;
            tok[ntok].len = i - start;
            tok[ntok].col = start + 1;
        }
        ntok++;
    }
    if (ntok == 0) return WPF_OK;   /* blank or comment */
    /* Trim trailing blanks so "missing value" columns point just past the last token. */
    while (content_len > 0 && (line[content_len - 1] == ' ' || line[content_len - 1] == '\t'))
        content_len--;
    return handle_line_tokens(ps, tok, ntok, content_len);
}

static void parser_init(parser_t *ps, wpf_plan_t *plan, wpf_error_t *err)
{
    memset(ps, 0, sizeof *ps);
    memset(err, 0, sizeof *err);
    /* Only the header needs clearing: the arrays are filled up to their counts. */
    memset(plan, 0, offsetof(wpf_plan_t, parts));
    plan->num_parts = 0;
    plan->num_segments = 0;
    plan->num_waypoints = 0;
    plan->num_lines = 0;
    ps->plan = plan;
    ps->err = err;
}

/* End of input: eof_line is the line after the last one. */
static int parser_finish(parser_t *ps, int eof_line)
{
    wpf_plan_t *pl = ps->plan;
    pl->num_lines = eof_line - 1;
    if (!ps->seen_magic) return wpfp_fail(ps, eof_line, 1, "expected 'wpf 1', got end of file");
    if (ps->block != BLOCK_NONE)
        return wpfp_fail(ps, eof_line, 1, "missing 'end' for the %s segment opened at line %d (end of file)",
                    ps->block == BLOCK_JOINT ? "joint" : "line", ps->block_line);
    if (!ps->header_line[HDR_ROBOT]) return wpfp_fail(ps, eof_line, 1, "missing 'robot MODEL' (end of file)");
    if (!ps->header_line[HDR_TCP]) return wpfp_fail(ps, eof_line, 1, "missing 'tcp x y z qw qx qy qz' (end of file)");
    if (!ps->header_line[HDR_HOME]) return wpfp_fail(ps, eof_line, 1, "missing 'home j1 .. j6' (end of file)");
    /* Each piece's poses are numbered 0..max without gaps: 0 is the start, max the goal. */
    for (int i = 0; i < pl->num_parts; i++) {
        const wpf_part_pose_t *pp = &pl->parts[i];
        for (int k = 0; k < pp->k; k++) {
            if (find_part(pl, pp->piece, k) == NULL)
                return wpfp_fail(ps, pp->line, 1, "pose %c %d declared but pose %c %d missing (expected indices 0..%d)",
                            pp->piece, pp->k, pp->piece, k, pp->k);
        }
    }
    return WPF_OK;
}

int wpf_parse_buffer(const char *text, size_t len, wpf_plan_t *plan, wpf_error_t *err)
{
    parser_t ps;
    parser_init(&ps, plan, err);
    size_t pos = 0;
    int lineno = 0;
    while (pos < len) {
        size_t start = pos;
        while (pos < len && text[pos] != '\n') pos++;
        size_t n = pos - start;
        lineno++;
        ps.lineno = lineno;
        if (n > WPF_MAX_LINE_LEN)
            return wpfp_fail(&ps, lineno, WPF_MAX_LINE_LEN + 1, "line too long: WPF_MAX_LINE_LEN = %d exceeded",
                        WPF_MAX_LINE_LEN);
        int rc = parse_line(&ps, text + start, (int)n);
        if (rc != WPF_OK) return rc;
        if (pos < len) pos++;   /* the newline */
    }
    return parser_finish(&ps, lineno + 1);
}

int wpf_parse_file(const char *path, wpf_plan_t *plan, wpf_error_t *err)
{
    char line[WPF_MAX_LINE_LEN + 1];
    parser_t ps;
    parser_init(&ps, plan, err);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        err->line = 0;
        err->col = 0;
        snprintf(err->msg, sizeof err->msg, "cannot open: %s", strerror(errno));
        return WPF_EIO;
    }
    int lineno = 0;
    int rc = WPF_OK;
    for (;;) {
        int n = 0, c = 0;
        int too_long = 0;
        while ((c = getc(f)) != EOF && c != '\n') {
            if (n < WPF_MAX_LINE_LEN) line[n++] = (char)c;
            else too_long = 1;
        }
        if (c == EOF && n == 0 && !too_long) break;
        lineno++;
        ps.lineno = lineno;
        if (too_long) {
            rc = wpfp_fail(&ps, lineno, WPF_MAX_LINE_LEN + 1, "line too long: WPF_MAX_LINE_LEN = %d exceeded",
                      WPF_MAX_LINE_LEN);
            break;
        }
        rc = parse_line(&ps, line, n);
        if (rc != WPF_OK || c == EOF) break;
    }
    if (rc == WPF_OK && ferror(f)) {
        snprintf(err->msg, sizeof err->msg, "read error: %s", strerror(errno));
        rc = WPF_EIO;
    }
    if (fclose(f) != 0 && rc == WPF_OK) {
        snprintf(err->msg, sizeof err->msg, "close: %s", strerror(errno));
        rc = WPF_EIO;
    }
    if (rc != WPF_OK) return rc;
    return parser_finish(&ps, lineno + 1);
}

/* Private to libwpf: the parser state and the token and value parsers
 * (wpf_values.c) shared with the line and keyword handling (wpf_parse.c).
 * Every function that fails records line, column and what was expected in
 * ps->err and returns WPF_ESYNTAX. */
#ifndef WPF_PARSE_INTERNAL_H
#define WPF_PARSE_INTERNAL_H

#include "wpf/wpf.h"

#include <stddef.h>

#define WPF_MAX_TOKENS 16   /* tokens remembered per line; the longest valid line has 10 */

typedef struct {
    const char *s;   /* start of the token (not NUL-terminated) */
    int len;         /* length [bytes] */
    int col;         /* 1-based column of its first byte */
} token_t;

typedef enum { BLOCK_NONE = 0, BLOCK_JOINT, BLOCK_LINE } block_t;

/* The once-only header lines, by slot in parser_t.header_line. */
enum { HDR_ROBOT = 0, HDR_SCENE, HDR_TCP, HDR_HOME, HDR_TOLERANCE, HDR_RELEASE, HDR_COUNT };

typedef struct {
    wpf_plan_t *plan;
    wpf_error_t *err;
    int lineno;            /* current line, 1-based */
    int seen_magic;        /* `wpf 1` read */
    int header_line[HDR_COUNT];   /* line of each header line, 0 = not seen yet */
    block_t block;         /* segment block currently open */
    int block_line;        /* line of the open block's keyword */
    int line_has_to, line_has_q, line_has_contact;
    char held_piece;       /* piece held according to the events so far, 0 = none */
    int held_line;         /* line of the pick event that took it */
} parser_t;

int wpfp_fail(parser_t *ps, int line, int col, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
int wpfp_tok_is(const token_t *t, const char *word);
/* Copy a token for messages, truncated with "..." so messages stay short. */
const char *wpfp_tok_str(const token_t *t, char *buf, size_t cap);
/* A finite decimal number (FORMAT.md's grammar) for `what`. */
int wpfp_parse_number(parser_t *ps, const token_t *t, const char *what, double *out);
/* A pose index 0..WPF_MAX_POSE_INDEX. */
int wpfp_parse_index(parser_t *ps, const token_t *t, int *out);
/* A piece letter: one upper-case letter (wpf_piece_name_ok). */
int wpfp_parse_piece(parser_t *ps, const token_t *t, char *out);
/* Exactly `want` values after the keyword: complain at the first extra token
 * or at the end of the line. */
int wpfp_expect_count(parser_t *ps, const token_t *tok, int ntok, int line_len, int want, const char *usage);
/* Six joint values from tok[first], each within the UR5e limits. */
int wpfp_parse_joints(parser_t *ps, const token_t *tok, int first, double q[UR5E_DOF]);
/* x y z qw qx qy qz from tok[first], the quaternion unit within WPF_QUAT_UNIT_TOL. */
int wpfp_parse_pose(parser_t *ps, const token_t *tok, int first, double p[3], double qwxyz[4]);

#endif

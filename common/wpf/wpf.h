/* Plan (waypoint) file format v1: strict C11 parser for the executive.
 * The format is specified in common/wpf/FORMAT.md.
 *
 * The parser fills a caller-given wpf_plan_t (fixed capacity, no heap
 * allocation). Every error fills wpf_error_t with the 1-based line and column
 * it refers to and what was expected there; the caller prints it as
 * "PLAN:LINE:COL: msg".
 */
#ifndef WPF_H
#define WPF_H

#include <stddef.h>

#include "kin/ur5e_kin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Capacities of wpf_plan_t. Exceeding one is a parse error naming it. */
#define WPF_MAX_SEGMENTS    1024   /* segments (joint, line, grip, event) per plan */
#define WPF_MAX_WAYPOINTS   8192   /* joint waypoints (q lines of joint segments), whole plan */
#define WPF_MAX_PART_POSES  128    /* part lines, whole plan */
#define WPF_MAX_LINE_LEN    1024   /* bytes per line, without the newline */
#define WPF_MAX_NAME_LEN    63     /* scene name length [chars] */
#define WPF_MAX_POSE_INDEX  999    /* largest k in `part P k` */

/* Value checks done by the parser. */
#define WPF_QUAT_UNIT_TOL       1e-6   /* | |q| - 1 | allowed for every quaternion */
#define WPF_LINE_SPEED_MAX_M_S  1.0    /* largest `line v` [m/s] */
#define WPF_GRIP_WIDTH_MAX_M    0.25   /* largest `grip w` [m] (sanity bound; the gripper's own
                                          w_max is checked by the executive) */
#define WPF_GRIP_ROT_MAX_RAD    1.5707963267948966  /* |grip r| <= pi/2 [rad] */
#define WPF_TOLERANCE_MAX_M     0.05   /* largest `tolerance` position [m] */
#define WPF_TOLERANCE_MAX_RAD   0.5    /* largest `tolerance` rotation [rad] */
#define WPF_RELEASE_MAX_M       0.01   /* largest `release` height [m] (a drop, not a throw) */

/* Consistency of a line segment's `to` with FK(q) and the plan's tcp
 * (wpf_check_kinematics). */
#define WPF_FK_TOL_M    1e-6   /* position [m] */
#define WPF_FK_TOL_RAD  1e-6   /* orientation [rad] */

/* Which end of a line segment touches (or just left) a piece: `contact start|end|both|none`. */
#define WPF_CONTACT_NONE   0
#define WPF_CONTACT_START  1   /* the first mm after a pick or release: slow */
#define WPF_CONTACT_END    2   /* the last mm before contact: slow */
#define WPF_CONTACT_UNSET  -1  /* no `contact` line: the executive infers it from the neighbours */

typedef enum {
    WPF_SEG_JOINT = 0,   /* joint-space path through waypoints */
    WPF_SEG_LINE,        /* straight TCP line tracked by the Jacobian controller */
    WPF_SEG_GRIP,        /* gripper to width / rotation */
    WPF_SEG_PICK,        /* event: piece held from here on, leaves pose k */
    WPF_SEG_PLACE        /* event: piece released here, at pose k */
} wpf_seg_kind_t;

typedef struct {
    char piece;          /* an upper-case letter (wpf_piece_name_ok) */
    int k;               /* pose index: 0 = start, highest = goal */
    double p_m[3];       /* position in the robot base frame [m] */
    double q_wxyz[4];    /* orientation, unit quaternion w x y z */
    int line;            /* source line of the declaration */
} wpf_part_pose_t;

typedef struct {
    wpf_seg_kind_t kind;
    int line;                 /* source line of the segment's keyword */
    /* WPF_SEG_JOINT */
    int first_waypoint;       /* index into wpf_plan_t.waypoints_rad */
    int num_waypoints;        /* >= 1 */
    /* WPF_SEG_LINE */
    double speed_m_s;         /* TCP speed along the line [m/s], > 0 */
    double to_p_m[3];         /* target TCP position, base frame [m] */
    double to_q_wxyz[4];      /* target TCP orientation, unit quaternion w x y z */
    double q_target_rad[UR5E_DOF];  /* configuration the planner expects at the target [rad] */
    int to_line;              /* source line of `to` */
    int contact;              /* WPF_CONTACT_* bits of the optional `contact` line; WPF_CONTACT_UNSET when absent */
    int contact_line;         /* its source line, 0 when absent */
    int q_line;               /* source line of the segment's `q` */
    /* WPF_SEG_GRIP */
    double width_m;           /* finger opening [m] */
    double rotation_rad;      /* pad rotation [rad] */
    /* WPF_SEG_PICK / WPF_SEG_PLACE */
    char piece;               /* piece letter */
    int k;                    /* pose index */
} wpf_segment_t;

typedef struct {
    char robot[UR_MODEL_NAME_MAX];       /* "ur3e", "ur5e", "ur10e" or "ur16e" (ur_model.h) */
    char scene[WPF_MAX_NAME_LEN + 1];    /* "" when absent */
    double tcp_p_m[3];                   /* TCP origin in the flange frame [m] */
    double tcp_q_wxyz[4];                /* TCP orientation in the flange frame, w x y z */
    double home_rad[UR5E_DOF];           /* configuration the plan starts from [rad] */
    double tolerance_m;                  /* optional `tolerance`: start-pose error the planner kept clear of [m] */
    double tolerance_rad;                /* [rad] (both 0 when absent) */
    int tolerance_line;                  /* its source line, 0 when absent (a plan from before the keyword) */
    double release_m;                    /* optional `release`: each place releases this far above its pose [m] (0 when absent) */
    int num_parts;
    wpf_part_pose_t parts[WPF_MAX_PART_POSES];
    int num_segments;
    wpf_segment_t segments[WPF_MAX_SEGMENTS];
    int num_waypoints;
    double waypoints_rad[WPF_MAX_WAYPOINTS][UR5E_DOF];   /* joint waypoints of all joint segments */
    int num_lines;                       /* lines in the source (for messages) */
} wpf_plan_t;

#define WPF_ERR_MSG_LEN 256
typedef struct {
    int line;                    /* 1-based; 0 when not tied to a line (I/O) */
    int col;                     /* 1-based byte column; 0 when not tied to a column */
    char msg[WPF_ERR_MSG_LEN];   /* what was wrong and what was expected */
} wpf_error_t;

/* Return codes. */
#define WPF_OK        0
#define WPF_ESYNTAX  -1   /* the text is not a valid plan (err says where and why) */
#define WPF_EIO      -2   /* the file could not be read (err.msg has the errno text) */

/* Fills err (line, column, printf-style message) and returns WPF_ESYNTAX:
 * the parser's and every later check of a plan (kinematics, the executive's
 * load-time checks) report through it. */
int wpf_error_set(wpf_error_t *err, int line, int col, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* Parse len bytes of text (need not be NUL-terminated). Returns WPF_OK or
 * WPF_ESYNTAX with err filled. plan is fully overwritten. */
int wpf_parse_buffer(const char *text, size_t len, wpf_plan_t *plan, wpf_error_t *err);

/* Parse a file. Returns WPF_OK, WPF_ESYNTAX or WPF_EIO. */
int wpf_parse_file(const char *path, wpf_plan_t *plan, wpf_error_t *err);

/* Kinematic validation of a parsed plan: each line segment's `to` must equal
 * FK(q_target) composed with the plan's tcp within WPF_FK_TOL_M /
 * WPF_FK_TOL_RAD. Returns WPF_OK or WPF_ESYNTAX with err at the `to` line. */
int wpf_check_kinematics(const wpf_plan_t *plan, wpf_error_t *err);

/* 1 for a piece name a plan may use: one upper-case letter, a Soma piece
 * (V L T Z A B P) or a scene's own part (common/soma/part.h). */
static inline int wpf_piece_name_ok(char c) { return c >= 'A' && c <= 'Z'; }

/* Helpers shared by the executive. */
/* The arm table of the plan's robot line (ur_model.h); the UR5e's while
 * the robot line has not been read (every model has the same position
 * limits). */
const ur_model_t *wpf_plan_model(const wpf_plan_t *plan);
/* 4x4 row-major TCP-in-flange transform of the plan. */
void wpf_tcp_transform(const wpf_plan_t *plan, double T_flange_tcp[16]);
/* 4x4 row-major target TCP pose of a line segment. */
void wpf_line_target(const wpf_segment_t *seg, double T_base_tcp[16]);
/* Name of a segment kind ("joint", "line", "grip", "pick", "place"). */
const char *wpf_seg_kind_name(wpf_seg_kind_t kind);
/* Grip segment i runs during the next joint segment instead of before it:
 * that is a joint segment, the hand is clear (i is first, or follows a line
 * or a joint segment) and holds nothing (holding: a pick without its place
 * so far). The executive runs it so; the planner and plan_check check that
 * joint segment at every width the fingers pass (FORMAT.md, `grip`). */
int wpf_grip_overlaps(const wpf_plan_t *plan, int i, int holding);

#ifdef __cplusplus
}
#endif
#endif

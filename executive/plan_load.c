/* Loading and validating a whole plan before anything moves. */
#include "plan_load.h"

#include <stdio.h>

#include "kin/gripper.h"

int plan_load(const char *path, wpf_plan_t *plan, wpf_error_t *err)
{
    int rc = wpf_parse_file(path, plan, err);
    if (rc != WPF_OK) return rc;
    rc = wpf_check_kinematics(plan, err);
    if (rc != WPF_OK) return rc;

    gripper_params_t gp;
    gripper_params_default(&gp);
    for (int i = 0; i < plan->num_segments; i++) {
        const wpf_segment_t *s = &plan->segments[i];
        if (s->kind != WPF_SEG_GRIP) continue;
        if (s->width_m > gp.width_max_m) {
            return wpf_error_set(err, s->line, 1, "grip width %.9g m exceeds the gripper's w_max %.9g m",
                                 s->width_m, gp.width_max_m);
        }
        if (s->rotation_rad > gp.rot_limit_rad || s->rotation_rad < -gp.rot_limit_rad) {
            return wpf_error_set(err, s->line, 1, "grip rotation %.9g rad exceeds the pad limit +-%.9g rad",
                                 s->rotation_rad, gp.rot_limit_rad);
        }
    }
    return WPF_OK;
}

void plan_summary(const wpf_plan_t *plan, char *buf, size_t cap)
{
    int counts[5] = {0, 0, 0, 0, 0};
    for (int i = 0; i < plan->num_segments; i++) {
        int k = (int)plan->segments[i].kind;
        if (k >= 0 && k < 5) counts[k]++;
    }
    snprintf(buf, cap,
             "robot %s, scene %s, %d segments (%d joint, %d line, %d grip, %d pick, %d place), "
             "%d joint waypoints, %d part poses",
             plan->robot, plan->scene[0] ? plan->scene : "-", plan->num_segments, counts[WPF_SEG_JOINT],
             counts[WPF_SEG_LINE], counts[WPF_SEG_GRIP], counts[WPF_SEG_PICK], counts[WPF_SEG_PLACE],
             plan->num_waypoints, plan->num_parts);
}

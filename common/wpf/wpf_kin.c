/* Plan checks and helpers that need the kinematics (ur_fk, pose helpers). */
#include "wpf/wpf.h"

#include <stdio.h>

const ur_model_t *wpf_plan_model(const wpf_plan_t *plan)
{
    const ur_model_t *m = ur_model_by_name(plan->robot);
    return m ? m : &UR_MODEL_UR5E;
}

void wpf_tcp_transform(const wpf_plan_t *plan, double T_flange_tcp[16])
{
    kin_pose_from_quat(plan->tcp_p_m, plan->tcp_q_wxyz, T_flange_tcp);
}

void wpf_line_target(const wpf_segment_t *seg, double T_base_tcp[16])
{
    kin_pose_from_quat(seg->to_p_m, seg->to_q_wxyz, T_base_tcp);
}

int wpf_check_kinematics(const wpf_plan_t *plan, wpf_error_t *err)
{
    double T_ft[16], T_bf[16], T_fk[16], T_to[16];
    wpf_tcp_transform(plan, T_ft);
    for (int i = 0; i < plan->num_segments; i++) {
        const wpf_segment_t *s = &plan->segments[i];
        if (s->kind != WPF_SEG_LINE) continue;
        double pos_err_m = 0.0, rot_err_rad = 0.0;
        ur_fk(wpf_plan_model(plan), s->q_target_rad, T_bf);
        kin_mat_mul(T_bf, T_ft, T_fk);
        wpf_line_target(s, T_to);
        kin_pose_error(T_fk, T_to, &pos_err_m, &rot_err_rad);
        if (!(pos_err_m <= WPF_FK_TOL_M) || !(rot_err_rad <= WPF_FK_TOL_RAD)) {
            return wpf_error_set(err, s->to_line, 1,
                                 "line target inconsistent with its q (line %d) through FK and tcp: position error %.3g m, "
                                 "orientation error %.3g rad, expected within %g m / %g rad",
                                 s->q_line, pos_err_m, rot_err_rad, WPF_FK_TOL_M, WPF_FK_TOL_RAD);
        }
    }
    return WPF_OK;
}

const char *wpf_seg_kind_name(wpf_seg_kind_t kind)
{
    switch (kind) {
    case WPF_SEG_JOINT: return "joint";
    case WPF_SEG_LINE: return "line";
    case WPF_SEG_GRIP: return "grip";
    case WPF_SEG_PICK: return "pick";
    case WPF_SEG_PLACE: return "place";
    }
    return "?";
}

/* Tests of common/kin's gripper model: the documented defaults, the TCP in
 * the flange, the palm and finger boxes at every opening, the clamps and
 * d_safe, against values derived by hand from gripper.h. */
#include "kin/gripper.h"
#include "kin/ur5e_kin.h"
#include "kin_test_util.h"
#include "tap.h"

#include <math.h>
#include <stdio.h>

static void test_gripper(void)
{
    gripper_params_t p;
    gripper_box_t b[GRIPPER_NUM_BOXES];
    double T[16];
    int wi;
    tap_begin("gripper_geometry");
    gripper_params_default(&p);
    /* the defaults documented in gripper.h */
    CHECK(p.finger_length_m == 0.070 && p.finger_width_m == 0.020 && p.finger_thickness_m == 0.010, "finger defaults");
    CHECK(p.tip_beyond_tcp_m == 0.012 && p.palm_size_m[0] == 0.050 && p.palm_size_m[1] == 0.140, "tip/palm defaults");
    CHECK(p.width_max_m == 0.100 && fabs(p.rot_limit_rad - PI / 2) < 1e-15, "width/rotation defaults");
    gripper_tcp_in_flange(&p, T);
    CHECK(T[3] == 0 && T[7] == 0 && T[11] == 0.160 && T[0] == 1 && T[5] == 1 && T[10] == 1, "TCP 0.16 along flange z");
    for (wi = 0; wi <= 10; wi++) {
        const double w = 0.01 * wi;
        int i, r;
        gripper_boxes(&p, w, b);
        for (i = 0; i < 3; i++)
            for (r = 0; r < 3; r++)
                CHECK(fabs(b[i].T[4 * r + r] - 1) < 1e-15, "box %d not axis aligned", i);
        CHECK(fabs(b[1].T[7] + 0.5 * b[1].size_m[1] - (-w / 2)) < 1e-15, "w=%g: -y finger inner face at %g", w,
              b[1].T[7] + 0.5 * b[1].size_m[1]);
        CHECK(fabs(b[2].T[7] - 0.5 * b[2].size_m[1] - (w / 2)) < 1e-15, "w=%g: +y finger inner face", w);
        for (i = 1; i <= 2; i++) {
            CHECK(fabs(b[i].T[11] + 0.5 * b[i].size_m[2] - p.tip_beyond_tcp_m) < 1e-15, "finger %d tip", i);
            CHECK(fabs(b[i].size_m[2] - p.finger_length_m) < 1e-15 && fabs(b[i].size_m[0] - p.finger_width_m) < 1e-15 &&
                  fabs(b[i].size_m[1] - p.finger_thickness_m) < 1e-15, "finger %d size", i);
            CHECK(fabs(b[i].T[3]) < 1e-15, "finger %d x", i);
        }
        CHECK(fabs(b[0].T[11] - 0.5 * b[0].size_m[2] - (-0.160)) < 1e-15, "palm top not at the flange");
        CHECK(fabs(b[0].T[11] + 0.5 * b[0].size_m[2] - (p.tip_beyond_tcp_m - p.finger_length_m)) < 1e-15,
              "palm bottom not at the finger roots");
        CHECK(b[0].size_m[0] == 0.050 && b[0].size_m[1] == 0.140, "palm cross-section");
    }
    gripper_boxes(&p, 0.5, b);
    CHECK(fabs(b[2].T[7] - 0.5 * b[2].size_m[1] - p.width_max_m / 2) < 1e-15, "width clamped to width_max");
    gripper_boxes(&p, -1.0, b);
    CHECK(fabs(b[2].T[7] - 0.5 * b[2].size_m[1]) < 1e-15, "negative width clamped to 0");
    {
        /* d_safe: the farthest fingertip-face corner from the TCP at full opening,
         * taken from the boxes themselves */
        double best = 0;
        int i, sx, sy;
        gripper_boxes(&p, p.width_max_m, b);
        for (i = 1; i <= 2; i++)
            for (sx = -1; sx <= 1; sx += 2)
                for (sy = -1; sy <= 1; sy += 2) {
                    double x = b[i].T[3] + sx * 0.5 * b[i].size_m[0];
                    double y = b[i].T[7] + sy * 0.5 * b[i].size_m[1];
                    double z = b[i].T[11] + 0.5 * b[i].size_m[2];
                    best = fmax(best, sqrt(x * x + y * y + z * z));
                }
        CHECK(fabs(gripper_d_safe(&p) - best) < 1e-15, "d_safe %g, from the boxes %g", gripper_d_safe(&p), best);
        printf("# gripper: d_safe = %.6f m with the defaults\n", gripper_d_safe(&p));
    }
    {
        /* a rotated TCP: the palm still starts at the flange origin's TCP z */
        double Tft[16], Ttf[16];
        p.tcp_in_flange_rpy[2] = 0.4;
        p.tcp_in_flange_xyz[0] = 0.01;
        gripper_tcp_in_flange(&p, Tft);
        kin_mat_inv(Tft, Ttf);
        gripper_boxes(&p, 0.05, b);
        CHECK(fabs(Tft[0] - cos(0.4)) < 1e-15 && fabs(Tft[4] - sin(0.4)) < 1e-15 && Tft[3] == 0.01, "rotated TCP");
        CHECK(fabs(b[0].T[11] - 0.5 * b[0].size_m[2] - Ttf[11]) < 1e-15, "palm top with a rotated TCP");
    }
    tap_end();
}

int main(void)
{
    test_gripper();
    return tap_done();
}

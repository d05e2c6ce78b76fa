#!/usr/bin/env python3
"""Where a held piece sits in the hand during a replay, against the plan.

    build/venv/bin/python tools/dev/inhand.py PLAN CSVDIR [--scene SCENE]

CSVDIR is tools/viz/lcmlog2csv.py's output of a replay's LCM log (the sim's
SIM_PIECE_POSES and SIM_JOINT_STATE). For every held interval of a piece it
prints the piece's pose in the TCP frame (FK of the measured joints, the
plan's tcp line) against the plan's grasp (the pick event's part pose seen
from the grasp configuration): the offset right after the grip closed, the
largest offset and tilt during the carry, and the offset at release, with the
sim time of each. Offsets are in the TCP frame: x (finger pad plane), y
(closing axis), z (approach); the measured pad rotation since the grip
closed is part of the expected pose.
"""
import argparse
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "viz"))
import vizlib as V  # noqa: E402
from storyboard import plan_events  # noqa: E402


def rot_angle(R):
    return float(np.degrees(np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))))


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("plan")
    ap.add_argument("csvdir")
    ap.add_argument("--scene", default=None, help="scene file (default: the plan's scene line)")
    ap.add_argument("--trace", default=None, help="PIECE: print every sample of that piece's held intervals")
    a = ap.parse_args()
    plan = V.load_plan(a.plan)
    scene = V.load_scene(a.scene or plan.scene)
    base = scene.base
    # Planned grasp: the piece in the TCP frame at each pick event (the
    # plan's configuration there, as the storyboard draws it).
    grasp = {}
    for seg, q, _, _, _, _ in plan_events(plan):
        if seg["what"] == "pick":
            T_tcp = V.fk(q) @ plan.tcp
            grasp.setdefault(seg["piece"], []).append(np.linalg.inv(T_tcp) @ plan.parts[(seg["piece"], seg["k"])])
    js = read_csv(os.path.join(a.csvdir, "joint_state.csv"))
    js = [r for r in js if r["channel"] == V.CHANNELS.SIM_JOINT_STATE]
    js_t = np.array([int(r["utime"]) for r in js])
    js_q = np.array([[float(r["position_J%d" % j]) for j in range(1, 7)] for r in js])
    js_rot = np.array([float(r["gripper_rotation"]) for r in js])
    pp = read_csv(os.path.join(a.csvdir, "piece_poses.csv"))
    names = [n for n in V.PIECE_NAMES if pp and (n + "_x") in pp[0] and pp[0][n + "_x"] != ""]
    for n in names:
        rows = [r for r in pp if r[n + "_held"] == "1"]
        if not rows or n not in grasp:
            continue
        # held intervals split where sim time jumps
        intervals, cur = [], [rows[0]]
        for r in rows[1:]:
            if float(r["sim_time"]) - float(cur[-1]["sim_time"]) > 0.1:
                intervals.append(cur)
                cur = []
            cur.append(r)
        intervals.append(cur)
        for i_iv, iv in enumerate(intervals):
            # the i-th held interval is the i-th pick of this piece (re-grasps)
            X_plan = grasp[n][min(i_iv, len(grasp[n]) - 1)]
            out = []
            for r in iv:
                k = int(np.searchsorted(js_t, int(r["utime"])))
                k = min(max(k, 0), len(js_t) - 1)
                T_tcp = base @ V.fk(js_q[k]) @ plan.tcp
                T_p = V.pose_from_quat([float(r[n + c]) for c in ("_x", "_y", "_z")],
                                       [float(r[n + c]) for c in ("_qw", "_qx", "_qy", "_qz")])
                X = np.linalg.inv(T_tcp) @ T_p
                if r is iv[0]:
                    rot0 = js_rot[k]
                # the pads turn the piece about TCP y (gripper.h): expected pose now
                X_exp = V.rot_y(js_rot[k] - rot0) @ X_plan
                D = np.linalg.inv(X_exp) @ X   # offset from the planned grasp, piece frame
                d_tcp = X[:3, 3] - X_exp[:3, 3]
                out.append((float(r["sim_time"]), d_tcp, rot_angle(D[:3, :3])))
            if a.trace == n:
                for t, d, ang in out:
                    print("  %s t=%.3f offset (%+.3f %+.3f %+.3f) mm tilt %.3f deg" % (n, t, *(1e3 * d), ang))
            t0, d0, a0 = out[min(len(out) - 1, 10)]   # ~0.2 s after the grip closed
            k_max = max(range(len(out)), key=lambda i: np.linalg.norm(out[i][1] - d0))
            tm, dm, am = out[k_max]
            k_amax = max(range(len(out)), key=lambda i: out[i][2])
            te, de, ae = out[-1]
            f = lambda d: "(%+.2f %+.2f %+.2f) mm" % tuple(1e3 * d)
            print("%s held %.2f-%.2f s:" % (n, out[0][0], te))
            print("   after closing t=%.2f: %s, %.2f deg from the planned grasp" % (t0, f(d0), a0))
            print("   largest change  t=%.2f: %s (%.2f mm from the closing offset)" % (tm, f(dm), 1e3 * np.linalg.norm(dm - d0)))
            print("   largest tilt    t=%.2f: %.2f deg" % (out[k_amax][0], out[k_amax][2]))
            print("   at release      t=%.2f: %s, %.2f deg" % (te, f(de), ae))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Builds the fault suite's scenes and plans from the HIL slice's one-piece plan
(tests/hil/make_one_piece_plan on tests/hil/one_piece.yaml), so that every
joint value and line target comes from that generator's kinematics:

  base.yaml      the one-piece scene with home = the plan's grasp configuration
                 (the open fingers around the piece, so that no case pays for
                 the approach in emulated physics); the goal = the start
  obstacle.yaml  base.yaml plus a box above wrist 2 (placed from
                 tests/faults/shape_extent at home: 2 cm above it) that blocks
                 the lift: the plan is made without it
  short.wpf      from home: squeeze, pick, line up 5 cm (the piece is held
                 during the lift and at the end)
  joint_lift.wpf the same lift as a joint segment to the pre-grasp q
                 (case obstacle_joint)

usage: make_fault_plans.py ONE_PIECE.wpf SCENE.yaml SHAPE_EXTENT OUTDIR"""
import re
import subprocess
import sys


def segments(lines):
    """Split the plan body into header lines and segments (lists of lines)."""
    header, segs, cur = [], [], None
    for ln in lines:
        w = ln.split()
        if not w or w[0].startswith("#"):
            continue
        if cur is not None:
            cur.append(ln)
            if w[0] == "end":
                segs.append(cur)
                cur = None
            continue
        if w[0] in ("joint", "line"):
            cur = [ln]
        elif w[0] in ("grip", "event"):
            segs.append([ln])
        else:
            header.append(ln)
    return header, segs


def main():
    plan_path, scene_path, shape_extent, out = sys.argv[1:5]
    header, segs = segments(open(plan_path).read().splitlines())
    kinds = [s[0].split()[0] for s in segs]
    # the generator's order: grip, joint(via1, pre1), line grasp, grip squeeze, event pick, line lift, ...
    assert kinds[:6] == ["grip", "joint", "line", "grip", "event", "line"], kinds
    grasp_q = [ln for ln in segs[2] if ln.split()[0] == "q"][-1].split()[1:]
    grasp_line, squeeze, pick, lift = segs[2], segs[3], segs[4], segs[5]
    hdr = []
    part0 = None
    for ln in header:
        w = ln.split()
        if w[0] == "home":
            ln = "home " + " ".join(grasp_q)
        if w[0] == "part" and w[2] == "0":
            part0 = w
        if w[0] == "part" and w[2] == "1":
            continue   # the goal is the start
        hdr.append(ln)
    assert part0 is not None
    hdr.append(" ".join(part0[:2] + ["1"] + part0[3:]))
    body = squeeze + pick + lift
    with open(out + "/short.wpf", "w") as f:
        f.write("# fault suite: short pick-lift-set-down plan (tests/faults/make_fault_plans.py)\n")
        f.write("\n".join(hdr + body) + "\n")

    # The same lift as a joint segment (case obstacle_joint: a blocked joint
    # segment faults by the executive's joint following bound).
    pre1 = [ln for ln in segs[1] if ln.split()[0] == "q"][-1]
    with open(out + "/joint_lift.wpf", "w") as f:
        f.write("# fault suite: squeeze, pick, joint lift (tests/faults/make_fault_plans.py)\n")
        f.write("\n".join(hdr + squeeze + pick + ["joint", pre1, "end"]) + "\n")

    scene = open(scene_path).read()
    home = "[" + ", ".join(grasp_q) + "]"
    scene = re.sub(r"home: \[[^\]]*\]", "home: " + home, scene)
    start = re.search(r"start: (\{[^}]*\})", scene).group(1)
    scene = re.sub(r"goal: +\{[^}]*\}", "goal:  " + start, scene)
    scene = re.sub(r"name: .*", "name: fault-base", scene, count=1)
    open(out + "/base.yaml", "w").write(scene)

    ext = {}
    for ln in subprocess.check_output([shape_extent] + grasp_q, text=True).splitlines():
        w = ln.split()
        ext[w[0]] = [float(v) for v in w[2:]]
    x0, x1, y0, y1, _, z1 = ext["wrist2"]
    bottom = z1 + 0.02         # 2 cm above wrist 2 at home: hit during the 5 cm lift
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    sx, sy, sz = 0.8 * (x1 - x0), 0.8 * (y1 - y0), 0.05
    obst = ("obstacles:\n  - {name: blocker, xyz: [%.4f, %.4f, %.4f], rpy: [0, 0, 0], size: [%.4f, %.4f, %.4f]}\n"
            % (cx, cy, bottom + 0.5 * sz, sx, sy, sz))
    sc2 = scene.replace("name: fault-base", "name: fault-obstacle").replace("pieces:", obst + "pieces:")
    open(out + "/obstacle.yaml", "w").write(sc2)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""TAP: planner --dump-task FILE (the task layer's result as JSON, schema in
planner/README.md), checked against things computed here, not by the planner:
the scene file's start and goal poses (rpy -> quaternion as scenes/README.md
says), the down direction of every pose from its quaternion, the stage chain
over the poses, every feasible grasp's TCP at the pick and at the place from
its piece pose, its grasp in the piece frame and its pad rotation (task.hpp's
convention T_world_tcp_place = T_world_piece(k_to) * T_piece_tcp * Ry(-r)),
the place direction mask against the stage's directions. Also: the plan and
the summary line are the same with and without --dump-task; the dump is
deterministic; written through a temporary file and a rename (nothing else
left beside it); bad input exits 2 and writes nothing.
Env: BIN (default $BUILD/bin, BUILD default build)."""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import yaml

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "tests"))
import taplib  # noqa: E402
from taplib import check  # noqa: E402

BIN = os.environ.get("BIN") or os.path.join(REPO, os.environ.get("BUILD", "build"), "bin")
PLANNER = os.path.join(BIN, "planner")
SCENE = os.path.join(REPO, "scenes", "formation1.yaml")   # L needs a re-grasp, T a pad rotation


# ---- quaternions (w, x, y, z) and poses (p, q), written out here
def qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


def qrot(q, v):
    w, x, y, z = qmul(qmul(q, (0.0,) + tuple(v)), (q[0], -q[1], -q[2], -q[3]))
    return (x, y, z)


def axis_q(axis, a):
    s = math.sin(a / 2)
    return (math.cos(a / 2),) + tuple(s * c for c in axis)


def rpy_q(r, p, y):   # R = Rz(yaw) Ry(pitch) Rx(roll)
    return qmul(qmul(axis_q((0, 0, 1), y), axis_q((0, 1, 0), p)), axis_q((1, 0, 0), r))


def compose(A, B):
    return (tuple(a + b for a, b in zip(A[0], qrot(A[1], B[0]))), qmul(A[1], B[1]))


def pose_of(j):
    return (tuple(j["xyz"]), tuple(j["quat_wxyz"]))


def same_pose(A, B, tol=1e-6):
    dp = max(abs(a - b) for a, b in zip(A[0], B[0]))
    dot = abs(sum(a * b for a, b in zip(A[1], B[1])))   # q and -q are the same rotation
    return dp < tol and dot > 1 - tol


def down_of(q):
    v = qrot((q[0], -q[1], -q[2], -q[3]), (0.0, 0.0, -1.0))   # world -z in the piece frame
    for d in range(6):
        if v[d // 2] * (1 if d % 2 == 0 else -1) > 1 - 1e-6:
            return d
    return -1


def run(*args):
    return subprocess.run([PLANNER] + list(args), capture_output=True, text=True)


def summary_counts(err):
    """The summary line without its times (those differ from run to run)."""
    m = [l for l in err.splitlines() if l.startswith("planner: planned ")]
    return re.sub(r"[0-9.]+ s", "T s", m[0]) if m else None


def check_pieces(g, sc):
    spec = {p["piece"]: p for p in sc["pieces"]}
    check(sorted(g["sequence"]) == sorted(spec) and [p["piece"] for p in g["pieces"]] == list(g["sequence"]),
          "the sequence names every scene piece once, in the order of the pieces",
          "%s vs %s" % (g["sequence"], sorted(spec)))
    poses_ok = downs_ok = chain_ok = tcp_ok = mask_ok = graph_ok = True
    n_feasible = n_rot = 0
    for p in g["pieces"]:
        s = spec[p["piece"]]
        P = [pose_of(x) for x in p["poses"]]
        start = (tuple(s["start"]["xyz"]), rpy_q(*s["start"]["rpy"]))
        goal = (tuple(s["goal"]["xyz"]), rpy_q(*s["goal"]["rpy"]))
        poses_ok &= same_pose(P[0], start) and same_pose(P[-1], goal)
        downs_ok &= all(x["down"] == down_of(pose_of(x)[1]) for x in p["poses"])
        st = p["stages"]
        chain_ok &= (len(st) == len(P) - 1 == p["regrasps"] + 1 and
                     all(t["k_from"] == k and t["k_to"] == k + 1 and t["to_intermediate"] == (k + 1 < len(P) - 1)
                         for k, t in enumerate(st)))
        fams = set(p["families"])
        graph_ok &= all(a in fams and b in fams and k in (0, 1) for a, b, k in p["edges"])
        grasps = {x["id"]: x for x in p["grasps"]}
        for t in st:
            dirs = t["place_directions"]
            for f in t["feasible"]:
                n_feasible += 1
                n_rot += f["pad_rotation_rad"] != 0
                G = pose_of(grasps[f["grasp"]]["tcp_in_piece"])
                pick = compose(P[t["k_from"]], G)
                place = compose(compose(P[t["k_to"]], G), ((0, 0, 0), axis_q((0, 1, 0), -f["pad_rotation_rad"])))
                tcp_ok &= same_pose(pose_of(f["tcp_pick"]), pick) and same_pose(pose_of(f["tcp_place"]), place)
                mask_ok &= f["place_dir_mask"] != 0 and f["place_dir_mask"] < (1 << len(dirs))
    check(poses_ok, "first and last pose of every piece are its scene start and goal")
    check(downs_ok, "every pose's down direction matches its quaternion")
    check(chain_ok, "stages chain the poses (k -> k+1), intermediates flagged, regrasps = stages - 1")
    check(graph_ok, "orientation graph edges join stable families, kind 0 or 1")
    check(n_feasible > 0 and tcp_ok, "feasible grasps: TCP at pick and place from the piece poses, grasp and pad "
          "rotation", "%d feasible" % n_feasible)
    check(mask_ok, "feasible grasps: place direction masks within the stage's directions")
    check(n_rot > 0 and any(p["regrasps"] > 0 for p in g["pieces"]),
          "formation1: some stage uses a pad rotation and some piece a re-grasp",
          "%d with pad rotation" % n_rot)


def main():
    if not os.access(PLANNER, os.X_OK):
        check(False, "planner built", PLANNER)
        return 1
    sc = yaml.safe_load(open(SCENE))
    with tempfile.TemporaryDirectory() as td:
        dump, plan_a, plan_b = (os.path.join(td, n) for n in ("task.json", "a.wpf", "b.wpf"))
        r = run(SCENE, "--dump-task", dump, "--seed", "3")
        check(r.returncode == 0 and os.path.exists(dump), "--dump-task alone: exit 0, file written",
              "exit %d: %s" % (r.returncode, r.stderr.strip()[-300:]))
        check(sorted(os.listdir(td)) == ["task.json"], "--dump-task alone: no plan, no temporary file left",
              str(os.listdir(td)))
        try:
            g = json.load(open(dump))
        except (OSError, ValueError) as e:
            check(False, "the dump is JSON", str(e))
            return 1
        check(g["scene"] == sc["name"] and g["seed"] == 3 and g["cube"] == 0.03 and
              g["direction_names"] == ["+x", "-x", "+y", "-y", "+z", "-z"],
              "header: scene name, seed, cube, direction names", str({k: g[k] for k in ("scene", "seed", "cube")}))
        check_pieces(g, sc)

        ra = run(SCENE, "-o", plan_a, "--seed", "3")
        rb = run(SCENE, "-o", plan_b, "--seed", "3", "--dump-task", dump + "2")
        check(ra.returncode == 0 and rb.returncode == 0 and open(plan_a).read() == open(plan_b).read(),
              "the plan is byte-identical with and without --dump-task", "exit %d / %d" % (ra.returncode, rb.returncode))
        check(summary_counts(ra.stderr) is not None and summary_counts(ra.stderr) == summary_counts(rb.stderr),
              "the summary's counters are the same with and without --dump-task")
        check(os.path.exists(dump + "2") and open(dump).read() == open(dump + "2").read(),
              "the dump is deterministic and the same with -o")

        missing = os.path.join(td, "no-such-dir", "t.json")
        r = run(SCENE, "--dump-task", missing)
        check(r.returncode == 2 and "--dump-task" in r.stderr and not os.path.exists(os.path.dirname(missing)),
              "an unwritable --dump-task path: exit 2, named", "exit %d: %s" % (r.returncode, r.stderr.strip()))
        bad = os.path.join(td, "bad.yaml")
        open(bad, "w").write("version: 1\nname: x\npieces: [\n")
        r = run(bad, "--dump-task", os.path.join(td, "bad.json"))
        check(r.returncode == 2 and not os.path.exists(os.path.join(td, "bad.json")),
              "a bad scene: exit 2, no dump", "exit %d: %s" % (r.returncode, r.stderr.strip()[:200]))
        r = run(SCENE, "--dump-task", "")
        check(r.returncode == 2 and "empty file name" in r.stderr, "--dump-task '': exit 2",
              "exit %d: %s" % (r.returncode, r.stderr.strip()))
    return taplib.exit_status()


if __name__ == "__main__":
    sys.exit(main())

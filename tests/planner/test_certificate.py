#!/usr/bin/env python3
"""TAP: the task layer's order search and its certificate of impossibility
(planner/README.md, exit codes).

- A piece boxed in by obstacles touching all its side faces (and the empty
  corner of its L) can be held by no parallel grasp at its goal: exit 4, one
  line `impossible:` naming the piece and that no grasp fits at the goal, no
  plan written. The same scene with the two walls along x and the corner
  filler removed plans (exit 0): the walls are what the proof is about.
- scenes/soma_cube_4.yaml (no `sequence`): the first choice of order fails;
  the planner says so and plans in another order. That order, written into
  the scene as its `sequence`, passes the scene loader's support rule and
  plans; the first choice, written in, does not plan (exit 3 or 4).
- Determinism: the same seed twice gives byte-identical plans of
  soma_cube_4 (the order search included).
- One reachability predicate (ArmCheck): cubes the task layer used to
  hand to a motion layer that refused them (exit 3) plan now, each plan
  through the independent checker: scenegen cube seed 5 solution 1
  orientation 3 (B's stage: the prefilter refused every grasp the task
  layer had accepted), and the survey's cs_161_0 (the retreat ended where
  the next stage's opening hand hit a neighbour: a 20 s timeout).
Env: BIN (default $BUILD/bin, BUILD default build)."""
import os
import re
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "tests"))
import taplib  # noqa: E402
from taplib import check  # noqa: E402

BIN = os.environ.get("BIN") or os.path.join(REPO, os.environ.get("BUILD", "build"), "bin")
PLANNER = os.path.join(BIN, "planner")
CHECKER = os.path.join(BIN, "plan_check")
GEN = os.path.join(REPO, "tools", "scenegen", "scenegen.py")
# (seed, solution, orientation) of scenegen cubes that were unknown (exit 3).
WERE_UNKNOWN = ((5, 1, 3), (101610, 161, 0))
CUBE4 = os.path.join(REPO, "scenes", "soma_cube_4.yaml")

# V's cells at the goal (0.45, 0, 0.015), yaw 0: (0.45, 0), (0.48, 0), (0.45, 0.03); its
# footprint is x 0.435..0.495, y -0.015..0.045 with the corner (0.48, 0.03) empty.
WALLED = """scene: 1
name: walled_v
cube: 0.03
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
obstacles:
  - {name: south, xyz: [0.465, -0.025, 0.03], rpy: [0, 0, 0], size: [0.06, 0.02, 0.06]}
  - {name: north, xyz: [0.465, 0.055, 0.03], rpy: [0, 0, 0], size: [0.06, 0.02, 0.06]}
%s
pieces:
  - piece: V
    start: {xyz: [0.35, -0.3, 0.015], rpy: [0, 0, 0]}
    goal:  {xyz: [0.45, 0.0, 0.015], rpy: [0, 0, 0]}
"""
X_WALLS = """  - {name: west, xyz: [0.425, 0.015, 0.03], rpy: [0, 0, 0], size: [0.02, 0.1, 0.06]}
  - {name: east, xyz: [0.505, 0.015, 0.03], rpy: [0, 0, 0], size: [0.02, 0.1, 0.06]}
  - {name: filler, xyz: [0.48, 0.03, 0.03], rpy: [0, 0, 0], size: [0.03, 0.03, 0.06]}"""


def plan(scene, out, seed=1, extra=()):
    p = subprocess.run([PLANNER, scene, "-o", out, "--seed", str(seed)] + list(extra), stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, universal_newlines=True, timeout=600)
    return p.returncode, p.stderr


def with_sequence(text, seq):
    return text.rstrip("\n") + "\nsequence: [%s]\n" % ", ".join(seq)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        walled = os.path.join(tmp, "walled.yaml")
        with open(walled, "w") as f:
            f.write(WALLED % X_WALLS)
        out = os.path.join(tmp, "walled.wpf")
        rc, err = plan(walled, out)
        lines = [ln for ln in err.splitlines() if ln.startswith("impossible:")]
        check(rc == 4, "boxed-in piece: exit 4", "exit %d: %s" % (rc, err[-400:]))
        check(len(lines) == 1 and "piece V" in lines[0] and "fits the hand at the goal" in lines[0],
              "boxed-in piece: one impossible: line naming V and no grasp at the goal", repr(lines))
        check(not os.path.exists(out) and os.listdir(tmp) == ["walled.yaml"], "boxed-in piece: nothing written",
              repr(os.listdir(tmp)))
        opened = os.path.join(tmp, "open.yaml")
        with open(opened, "w") as f:
            f.write(WALLED % "")
        rc, err = plan(opened, os.path.join(tmp, "open.wpf"))
        check(rc == 0, "the same piece with the x walls removed: planned", "exit %d: %s" % (rc, err[-300:]))

        # The cube whose first choice of order fails.
        p1, p2 = os.path.join(tmp, "c4a.wpf"), os.path.join(tmp, "c4b.wpf")
        rc1, err = plan(CUBE4, p1)
        m = re.search(r"^planner: sequence: the first choice ([A-Z]+) failed at piece ([A-Z]) .* order ([A-Z]+)$",
                      err, re.M)
        check(rc1 == 0 and m is not None, "soma_cube_4: planned after the first choice of order failed",
              "exit %d: %s" % (rc1, err[-400:]))
        if m:
            first, found = m.group(1), m.group(3)
            check(sorted(first) == sorted(found) == sorted("ABLPTVZ") and first != found,
                  "soma_cube_4: another order of the seven pieces", "%s -> %s" % (first, found))
            text = open(CUBE4).read()
            for label, seq, want in (("the order found", found, (0,)), ("the first choice", first, (3, 4))):
                sc = os.path.join(tmp, "seq.yaml")
                with open(sc, "w") as f:
                    f.write(with_sequence(text, seq))
                rc, err = plan(sc, os.path.join(tmp, "seq.wpf"), extra=["--dump-task", os.path.join(tmp, "seq.json")])
                check(rc in want, "soma_cube_4 with %s as its sequence: exit %s" % (label, "/".join(map(str, want))),
                      "exit %d: %s" % (rc, err[-300:]))
        for seed, sol, face in WERE_UNKNOWN:
            name = "cube seed %d solution %d orientation %d" % (seed, sol, face)
            sc, out = os.path.join(tmp, "u.yaml"), os.path.join(tmp, "u.wpf")
            subprocess.run([sys.executable, GEN, "cube", "--seed", str(seed), "--solution", str(sol),
                            "--orientation", str(face), "-o", sc], check=True)
            rc, err = plan(sc, out)
            ok = rc == 0 and subprocess.run([CHECKER, sc, out, "--quiet"], stdout=subprocess.DEVNULL,
                                            stderr=subprocess.DEVNULL).returncode == 0
            check(ok, "%s: planned, the plan passes plan_check" % name, "exit %d: %s" % (rc, err[-300:]))
        rc2, _ = plan(CUBE4, p2)
        same = rc1 == 0 and rc2 == 0 and open(p1, "rb").read() == open(p2, "rb").read()
        check(same, "soma_cube_4: the same seed twice, byte-identical plans")
    return taplib.exit_status()


if __name__ == "__main__":
    sys.exit(main())

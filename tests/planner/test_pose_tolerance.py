#!/usr/bin/env python3
"""TAP: planner --pose-tolerance MM DEG (issue 15). The open hand's clearance
the planner reports is the one computed here from the scene's pieces (cell
lists read from common/soma/soma.c): 0.5 mm + MM + DEG x the farthest cell
corner from a piece's origin. At the default (1 mm / 1 deg) every bundled
formation plans (seed 1), the plan is deterministic and accepted by the
independent checker (plan_check) and by executive --check; a tolerance the
hand cannot keep exits 3 naming the piece and the stage (or 4, proved impossible), never a plan; a
malformed option exits 2. Env: BIN (default $BUILD/bin, BUILD default build)."""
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
HAND_BASE_M = 0.0005   # planner/task/task.hpp kHandClearanceBase_m, the motion layer's hand margin


def soma_cells():
    text = open(os.path.join(REPO, "common", "soma", "soma.c")).read()
    cells = {}
    for name, n, body in re.findall(r"\{'(\w)', (\d), \{(.*?)\}\},", text):
        trip = [tuple(int(v) for v in t.split(",")) for t in re.findall(r"\{([-\d, ]+)\}", body)]
        cells[name] = trip[:int(n)]
    return cells


def expected_clearance_m(scene_path, tol_m, tol_rad):
    sc = yaml.safe_load(open(scene_path))
    cells, cube = soma_cells(), float(sc["cube"])
    lever = 0.0
    for p in sc["pieces"]:
        for (x, y, z) in cells[p["piece"]]:
            for dx in (-0.5, 0.5):
                for dy in (-0.5, 0.5):
                    for dz in (-0.5, 0.5):
                        lever = max(lever, cube * math.sqrt((x + dx) ** 2 + (y + dy) ** 2 + (z + dz) ** 2))
    return HAND_BASE_M + tol_m + tol_rad * lever


def run(args):
    return subprocess.run([PLANNER] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def main():
    tmp = tempfile.mkdtemp(prefix="pose_tol.")
    scenes = [os.path.join(REPO, "scenes", "formation%d.yaml" % i) for i in range(1, 6)]
    case = "the reported open-hand clearance is 0.5 mm + tolerance + turn x lever, computed here"
    for tol in [(None, None), (0.0, 0.0), (0.5, 0.5)]:
        for sc in scenes[:2]:
            args = [sc, "-o", os.path.join(tmp, "t.wpf")]
            if tol[0] is not None:
                args += ["--pose-tolerance", str(tol[0]), str(tol[1])]
            r = run(args)
            mm, deg = (1.0, 1.0) if tol[0] is None else tol
            m = re.search(r"open hand clear by ([\d.]+) mm", r.stderr)
            want = expected_clearance_m(sc, mm * 1e-3, math.radians(deg)) * 1e3
            check(r.returncode == 0 and m and abs(float(m.group(1)) - want) < 0.006, case + ": " + os.path.basename(sc),
                  "%s tolerance %s: exit %d, reported %s mm, expected %.3f" % (
                      os.path.basename(sc), tol, r.returncode, m.group(1) if m else None, want))

    case = "default tolerance: the five formations plan, deterministic, checked by plan_check and executive"
    for sc in scenes:
        a, b = os.path.join(tmp, "a.wpf"), os.path.join(tmp, "b.wpf")
        ra, rb = run([sc, "-o", a, "--seed", "1"]), run([sc, "-o", b, "--seed", "1"])
        same = ra.returncode == 0 and rb.returncode == 0 and open(a).read() == open(b).read()
        check(same, case + ": " + os.path.basename(sc), "%s: exits %d / %d or plans differ" % (os.path.basename(sc), ra.returncode, rb.returncode))
        if ra.returncode != 0:
            continue
        pc = subprocess.run([os.path.join(BIN, "plan_check"), sc, a], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
        ex = subprocess.run([os.path.join(BIN, "executive"), "--check", a], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
        check(pc.returncode == 0 and ex.returncode == 0, case + ": checks of " + os.path.basename(sc), "%s: plan_check %d (%s), executive --check %d (%s)" % (
            os.path.basename(sc), pc.returncode, pc.stdout[-200:], ex.returncode, ex.stdout[-200:]))

    # Exit 3 when the search gives up (piece and stage named), or exit 4 when
    # the task layer's certificate proves no grasp keeps it ("impossible:
    # piece X ...", planner/README.md): never a plan.
    case = "a tolerance the hand cannot keep: exit 3 or 4 naming the piece, no plan written"
    out = os.path.join(tmp, "none.wpf")
    r = run([scenes[0], "-o", out, "--pose-tolerance", "3", "3"])
    check(r.returncode in (3, 4), case + ": exit 3 or 4", "exit %d: %s" % (r.returncode, r.stderr[-300:]))
    named = (re.search(r"piece [A-Z], stage \d+", r.stderr) if r.returncode == 3 else
             re.search(r"^impossible: piece [A-Z] .*can pick it at its start", r.stderr, re.M))
    check(named, case + ": the piece named (and the stage, or why it is impossible)",
          "not named: %s" % r.stderr[-300:])
    check(not os.path.exists(out), case + ": no plan file", "a plan was written")

    case = "malformed --pose-tolerance: exit 2"
    for bad in (["-1", "1"], ["1", "x"], ["1"]):
        r = run([scenes[0], "-o", out, "--pose-tolerance"] + bad)
        check(r.returncode == 2 and "pose-tolerance" in r.stderr, case + " " + " ".join(bad), "%s: exit %d, %s" % (bad, r.returncode, r.stderr[-200:]))
    return taplib.exit_status()


if __name__ == "__main__":
    sys.exit(main())

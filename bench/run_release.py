#!/usr/bin/env python3
"""Release height (issue 15 item 3): per planner --release-height-mm, the
set-down press and the landing error of native lockstep replays.

For each height, scene and seed: plan with that height, replay natively
(tools/dev/replay_local.py, no start error), and read from the sim's report
the largest set-down press (set_downs[].press_n: the support's upward force
on the held piece from lift-off to release), the largest final position and
orientation error of any piece (the landing after the last drop), the
smallest drop (set_downs[].drop_m: how far the piece fell after the grip
opened, the release height less tracking error and sag),
the unplanned contacts, and the verdict of run_robust.classify (2 mm / 2 deg).

    build/venv/bin/python bench/run_release.py [--heights 0 0.2 0.5 1] [--scenes S.yaml ...]
        [--seeds 1 2] [--jobs N] [--out DIR] [--json FILE] [--sim-arg=--perturb-cells --sim-arg=0.1]

Prints one row per run and a summary per height; exits 1 when a run fails
to plan or to replay (a failed assembly is a row, not an error).
"""
import argparse
import json
import os
import sys
from concurrent.futures import ThreadPoolExecutor

from run_robust import REPO, FORMATIONS, plan, replay, snapshot


def one(build, scene, seed, h_mm, out, sim_args):
    d = os.path.join(out, "h%g" % h_mm)
    os.makedirs(d, exist_ok=True)
    name = os.path.splitext(os.path.basename(scene))[0]
    row = {"height_mm": h_mm, "scene": name, "seed": seed}
    p, _, rc, why = plan(build, scene, seed, d, ["--release-height-mm", "%g" % h_mm])
    if p is None:
        row.update(error="planner exit %d: %s" % (rc, why))
        return row
    ok, cls, detail, rd = replay(build, scene, p, 0.0, seed, d, sim_args)
    try:
        rep = json.load(open(os.path.join(rd, "report.json")))
    except (OSError, ValueError):
        row.update(error="no report: %s %s" % (cls, detail))
        return row
    sd = rep.get("set_downs", [])
    row.update(ok=ok, cls=cls, detail=detail, set_downs=len(sd),
               press_max_n=max([s["press_n"] for s in sd] or [0.0]),
               drop_min_mm=min([s["drop_m"] * 1e3 for s in sd if s.get("drop_m") is not None] or [float("nan")]),
               pos_err_max_mm=rep["max_position_error_m"] * 1e3,
               rot_err_max_deg=rep["max_orientation_error_deg"],
               unplanned=rep["unplanned_contacts"])
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--heights", nargs="*", type=float, default=[0.0, 0.2, 0.5, 1.0])
    ap.add_argument("--scenes", nargs="*", default=[os.path.join(REPO, "scenes", f + ".yaml") for f in FORMATIONS])
    ap.add_argument("--seeds", nargs="*", type=int, default=[1])
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", default=os.path.join(REPO, "build", "bench", "release"))
    ap.add_argument("--build", default=os.path.join(REPO, "build"))
    ap.add_argument("--json", help="write every row here")
    ap.add_argument("--sim-arg", action="append", default=[], help="extra sim argument (repeatable)")
    a = ap.parse_args()
    build = snapshot(a.build, a.out)
    jobs = [(sc, s, h) for h in a.heights for sc in a.scenes for s in a.seeds]
    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        rows = list(ex.map(lambda j: one(build, j[0], j[1], j[2], a.out, a.sim_arg), jobs))
    bad = 0
    print("height_mm scene seed ok set_downs press_max_n drop_min_mm pos_err_max_mm rot_err_max_deg unplanned")
    for r in rows:
        if "error" in r:
            bad += 1
            print("%g %s %d ERROR %s" % (r["height_mm"], r["scene"], r["seed"], r["error"]))
            continue
        print("%g %s %d %s %d %.2f %.3f %.3f %.3f %d %s" % (r["height_mm"], r["scene"], r["seed"], "yes" if r["ok"] else "no",
                                                      r["set_downs"], r["press_max_n"], r["drop_min_mm"], r["pos_err_max_mm"],
                                                      r["rot_err_max_deg"], r["unplanned"], r["cls"]))
    for h in a.heights:
        rs = [r for r in rows if r["height_mm"] == h and "error" not in r]
        if not rs:
            continue
        print("summary h=%g mm: %d/%d assembled, press max %.2f N, drop min %.3f mm, landing max %.3f mm / %.3f deg, "
              "unplanned %d" % (
            h, sum(r["ok"] for r in rs), len(rs), max(r["press_max_n"] for r in rs), min(r["drop_min_mm"] for r in rs),
            max(r["pos_err_max_mm"] for r in rs), max(r["rot_err_max_deg"] for r in rs),
            sum(r["unplanned"] for r in rs)))
    if a.json:
        sys.path.insert(0, os.path.join(REPO, "tools", "pylib"))
        from atomic_write import write_atomic
        write_atomic(a.json, json.dumps(rows, indent=1) + "\n")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

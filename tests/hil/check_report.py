#!/usr/bin/env python3
"""Check a sim report (JSON, sim/README.md) of a replay against the issue's
bounds and print TAP lines: every piece within POS_MM and DEG of its goal,
no blow-up, zero unplanned contacts, no CAN frame lost or rejected at the sim.
usage: check_report.py REPORT LABEL [--pos-mm 2] [--deg 2]"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                "tools", "pylib"))
import assembly_verdict as verdict  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("report")
ap.add_argument("label")
ap.add_argument("--pos-mm", type=float, default=verdict.POS_BOUND_M * 1e3)
ap.add_argument("--deg", type=float, default=verdict.ROT_BOUND_DEG)
a = ap.parse_args()
try:
    r = json.load(open(a.report))
except (OSError, ValueError) as e:
    print("not ok - %s: sim report %s readable: %s" % (a.label, a.report, e))
    sys.exit(1)
good = True


def res(ok, name, why=""):
    global good
    good &= ok
    print(("ok - " if ok else "not ok - ") + a.label + ": " + name + ("" if ok else ": " + why))


worst = max(r["pieces"], key=lambda p: p["position_error_m"]) if r["pieces"] else None
bad = verdict.pieces_off(r, a.pos_mm * 1e-3, a.deg)
res(not bad and bool(r["pieces"]), "every piece within %g mm and %g deg of its goal" % (a.pos_mm, a.deg),
    ", ".join(verdict.describe_piece(p) for p in bad))
for p in r["pieces"]:
    print("# %s: piece %s error %.3f mm %.3f deg" % (a.label, p["piece"], p["position_error_m"] * 1e3,
                                                      p["orientation_error_deg"]))
res(r.get("blowup") is None, "no simulation blow-up", str(r.get("blowup")))
eps = ", ".join("%s %s" % (e["kind"], "/".join(e["bodies"])) for e in r.get("episodes", [])[:5])
res(r["unplanned_contacts"] == 0, "zero unplanned contacts", "%d: %s" % (r["unplanned_contacts"], eps))
c = r.get("counters", {})
res(c.get("can_rx_dropped_kernel", 1) == 0 and c.get("can_rx_rejected", 1) == 0,
    "no CAN frame lost or rejected at the sim",
    "dropped %s rejected %s" % (c.get("can_rx_dropped_kernel"), c.get("can_rx_rejected")))
print("# %s: %.1f s of sim time in %.1f s wall" % (a.label, r.get("sim_time_s", 0), r.get("wall_time_s", 0)))
sys.exit(0 if good else 1)

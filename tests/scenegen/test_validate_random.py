#!/usr/bin/env python3
"""TAP: how tools/scenegen/validate_random.py classifies a replay from the
sim's report (sim/README.md) and the exit statuses, on hand-made reports:
each class can come out, and the first contact episode is the earliest."""
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "tests"))
sys.path.insert(0, os.path.join(REPO, "tools", "scenegen"))
import taplib  # noqa: E402
import validate_random as vr  # noqa: E402


def report(errors, episodes=(), unplanned=0):
    return {"pieces": [{"piece": L, "position_error_m": e, "orientation_error_deg": d} for L, e, d in errors],
            "max_position_error_m": max(e for _, e, _ in errors), "unplanned_contacts": unplanned,
            "episodes": list(episodes), "end_reason": "end_of_plan"}


good = [("L", 0.0001, 0.05), ("T", 0.0004, 0.1)]
cls, _ = vr.judge_report(report(good), 0, 0)
taplib.check(cls == "assembled", "within 2 mm / 2 deg, no contact, DONE: assembled", cls)
cls, f = vr.judge_report(report([("L", 0.0001, 0.05), ("T", 0.0041, 0.1)]), 0, 0)
taplib.check(cls == "wrecked" and f["pieces_off"] == ["piece T 4.10 mm / 0.10 deg off its goal"], "a piece 4.1 mm off: wrecked, named",
             "%s %s" % (cls, f["pieces_off"]))
cls, f = vr.judge_report(report([("L", 0.0001, 2.5)]), 0, 0)
taplib.check(cls == "wrecked", "a piece 2.5 deg off: wrecked", cls)
eps = [{"kind": "piece_moved", "t_s": 9.0, "bodies": ["piece:V"], "moved_m": 0.003},
       {"kind": "robot_contact", "t_start_s": 4.25, "t_end_s": 4.5, "bodies": ["pad_pos", "piece:L"],
        "max_depth_m": 0.0012}]
cls, f = vr.judge_report(report(good, eps, unplanned=2), 0, 0)
e = f["first_episode"]
taplib.check(cls == "wrecked" and e["t_s"] == 4.25 and e["bodies"] == ["pad_pos", "piece:L"]
             and e["max_depth_m"] == 0.0012, "unplanned contacts in bounds: wrecked, first episode the earliest",
             "%s %s" % (cls, e))
taplib.check(vr.fmt_episode(e) == "robot_contact at 4.25 s: pad_pos/piece:L, depth 1.2 mm",
             "episode text", vr.fmt_episode(e))
cls, _ = vr.judge_report(report(good), 1, 0)
taplib.check(cls == "exec-fault", "executive exit 1: exec-fault", cls)
cls, _ = vr.judge_report(report([("L", float("nan"), 0.0)]), 0, 0)
taplib.check(cls == "blow-up", "a non-finite error: blow-up", cls)
cls, _ = vr.judge_report(report([("L", 3.2, 90.0)]), 1, 0)
taplib.check(cls == "blow-up", "a piece 3.2 m off: blow-up (before exec-fault)", cls)
cls, _ = vr.judge_report(None, 0, 1)
taplib.check(cls == "blow-up", "no report, sim exit 1: blow-up", cls)

recs = [{"kind": "cube", "cls": "assembled", "planner_rc": 0}, {"kind": "cube", "cls": "plan-failed", "planner_rc": 3},
        {"kind": "moved", "cls": "wrecked", "planner_rc": 0}]
per = vr.summarise(recs, ["cube", "moved"])
taplib.check(per["cube"]["success_rate"] == 0.5 and per["moved"]["classes"]["wrecked"] == 1
             and per["all"]["n"] == 3 and per["all"]["planned"] == 2 and per["all"]["assembled_of_planned"] == 0.5,
             "rates per kind and overall", str(per))
sys.exit(taplib.exit_status())

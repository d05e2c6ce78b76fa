#!/usr/bin/env python3
"""The short table make demo ends with: per piece its grasps (picks in the
plan), re-grasps and final errors in the sim; then the planning time, the
replay's end and unplanned contacts, and where the pictures and logs are.

    demo_summary.py --plan PLAN --planner-log LOG [--report REPORT.json]
                    [--executive-log LOG] [--outputs DIR]

Everything is read from the files the demo wrote (the plan's `event pick`
lines, the planner's summary line on stderr, the sim's JSON report, the
executive's last line); a missing file is reported as missing, never
filled in. Exit 0 when printed, 2 when the plan cannot be read."""
import argparse
import json
import os
import re
import sys


def picks_per_piece(plan_path):
    order, picks = [], {}
    with open(plan_path) as f:
        for line in f:
            t = line.split()
            if len(t) >= 3 and t[0] == "event" and t[1] == "pick":
                if t[2] not in picks:
                    order.append(t[2])
                picks[t[2]] = picks.get(t[2], 0) + 1
    return order, picks


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--plan", required=True)
    ap.add_argument("--planner-log", required=True)
    ap.add_argument("--report")
    ap.add_argument("--executive-log")
    ap.add_argument("--outputs")
    a = ap.parse_args()
    try:
        order, picks = picks_per_piece(a.plan)
    except OSError as e:
        print("demo_summary: %s: %s" % (a.plan, e.strerror), file=sys.stderr)
        return 2
    report = None
    if a.report and os.path.exists(a.report):
        with open(a.report) as f:
            report = json.load(f)
    errs = {p["piece"]: p for p in report["pieces"]} if report else {}

    print("%-6s %7s %10s %14s %14s" % ("piece", "grasps", "re-grasps", "error [mm]", "error [deg]"))
    for name in order:
        e = errs.get(name)
        pos = "%.2f" % (e["position_error_m"] * 1e3) if e else "-"
        deg = "%.2f" % e["orientation_error_deg"] if e else "-"
        print("%-6s %7d %10d %14s %14s" % (name, picks[name], picks[name] - 1, pos, deg))

    summary = ""
    if os.path.exists(a.planner_log):
        for line in open(a.planner_log):
            if line.startswith("planner: planned "):
                summary = line.strip()
    m = re.search(r"with (\w+) in ([0-9.]+) s .*?: (\d+) stages, (\d+) re-grasps", summary)
    if m:
        print("planning: %s s (%s algorithm), %s stages, %s re-grasps" % (m.group(2), m.group(1), m.group(3),
                                                                        m.group(4)))
    else:
        print("planning: no summary line in %s" % a.planner_log)
    if a.executive_log and os.path.exists(a.executive_log):
        final = [l for l in open(a.executive_log) if "final state" in l]
        if final:
            state = re.search(r"final state (\w+)", final[-1])
            print("replay: executive %s" % (state.group(1) if state else final[-1].strip()))
    if report:
        print("replay: %.1f s of sim time in %.1f s wall; worst piece %.2f mm / %.2f deg; unplanned contacts %d"
              % (report["sim_time_s"], report["wall_time_s"], report["max_position_error_m"] * 1e3,
                 report["max_orientation_error_deg"], report["unplanned_contacts"]))
    else:
        print("replay: no sim report (%s)" % (a.report or "not given"))
    if a.outputs and os.path.isdir(a.outputs):
        files = []
        for root, _, names in os.walk(a.outputs):
            for n in names:
                if n.endswith((".png", ".gif", ".mp4", ".html", ".log", ".csv", ".json", ".wpf")):
                    files.append(os.path.relpath(os.path.join(root, n), a.outputs))
        pics = sorted(f for f in files if f.endswith((".png", ".gif", ".mp4", ".html")))
        logs = sorted(f for f in files if not f.endswith((".png", ".gif", ".mp4", ".html")))
        print("pictures in %s/: %s" % (a.outputs, ", ".join(pics) if pics else "none"))
        print("logs and data in %s/: %s" % (a.outputs, ", ".join(logs) if logs else "none"))
    return 0


if __name__ == "__main__":
    sys.exit(main())

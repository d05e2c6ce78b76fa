#!/usr/bin/env python3
"""Cycle time (issue 16): per bundled formation and seed, the robot time the
executive predicts (`executive --check --timing-json`), the robot time in
physics (a native lockstep replay, tools/dev/replay_local.py: the sim time at
the end of the plan), the TOPP-RA lower bound on the same geometric path
(tools/dev/cycle_bound.py) and their ratio, and whether the assembly was
built (DONE, every piece within 2 mm / 2 deg, no unplanned contact:
run_robust.classify).

    build/venv/bin/python bench/run_cycle.py [--scenes S.yaml ...] [--seeds 1 2 3] [--jobs N] [--out DIR]

Also the `cycle` section of make bench (bench_cycle). --jobs runs that many
plan+replay pipelines at once (make bench: 1). The `before` column is the
issue's own measurement (seed 1, old plans and executive), quoted, not
recomputed: the programs that made it are gone from main.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

from run_robust import REPO, FORMATIONS, plan, read_text, replay, snapshot

# Issue 16's table: seed-1 sim time of each formation before the work on it [s].
ISSUE16_BEFORE_S = {"formation1": 65.0, "formation2": 62.0, "formation3": 49.0, "formation4": 81.0,
                    "formation5": 99.0}
TARGET_FACTOR = 2.5      # robot time at least this much shorter than before (issue 16)
TARGET_BOUND_RATIO = 1.3  # ... and within this factor of the bound
TARGET_PARAM_MS = 20.0    # the parameterisation at plan load, per plan [ms]
LOAD_RUNS = 20            # exec_bench load repetitions per plan


def one(build, py, scene, seed, out, exec_bench=None):
    name = os.path.splitext(os.path.basename(scene))[0]
    row = {"scene": name, "seed": seed}
    p, t_plan, rc, why = plan(build, scene, seed, out, [])
    row["plan_s"] = t_plan
    if p is None:
        row.update(ok=False, cls="plan_failed", detail="planner exit %d: %s" % (rc, why))
        return row
    tj = p[:-4] + ".timing.json"
    t0 = time.monotonic()
    r = subprocess.run([os.path.join(build, "bin", "executive"), "--check", p, "--timing-json", tj],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    row["check_s"] = time.monotonic() - t0   # parse, IK line checks and the parameterisation
    if r.returncode != 0:
        row.update(ok=False, cls="exec_fault", detail="--check exit %d: %s" % (r.returncode, r.stderr[-300:]))
        return row
    tim = json.load(open(tj))
    row["predicted_s"] = tim["predicted_robot_time_s"]
    if exec_bench and os.path.exists(exec_bench):
        # The load-time cost: the parameterisation alone, and all of exec_core_init (it plus the lines' IK walk).
        r = subprocess.run([exec_bench, "load", p, "--count", str(LOAD_RUNS)], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
        if r.returncode == 0:
            ld = json.loads(r.stdout)
            row["param_median_ms"], row["param_max_ms"] = ld["param_median_ms"], ld["param_max_ms"]
            row["init_median_ms"] = ld["init_median_ms"]
        else:
            row["load_error"] = r.stderr.strip()[-300:]
    bj = p[:-4] + ".bound.json"
    r = subprocess.run([py, os.path.join(REPO, "tools", "dev", "cycle_bound.py"), p, "--timing-json", tj,
                        "--json", bj], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode == 0:
        b = json.load(open(bj))
        row["bound_s"] = b["bound_s"]
        row["bound_by_kind_s"] = b["bound_by_kind_s"]
        row["executive_by_kind_s"] = b.get("executive_by_kind_s")
    else:
        row["bound_error"] = r.stderr.strip()[-300:]
    # The robustness section's replay at zero start error: the same judge.
    ok, cls, detail, d = replay(build, scene, p, 0, seed, out, [])
    row.update(ok=ok, cls=cls, detail=detail)
    exec_log = read_text(os.path.join(d, "executive.log"))
    try:
        report = json.load(open(os.path.join(d, "report.json")))
    except (OSError, ValueError):
        report = None
    if report is not None:
        row["sim_s"] = report.get("sim_time_s")
        row["max_pos_mm"] = 1e3 * report.get("max_position_error_m", float("nan"))
        row["max_rot_deg"] = report.get("max_orientation_error_deg")
        row["unplanned_contacts"] = report.get("unplanned_contacts")
    for ln in exec_log.splitlines():
        if "line tracking max" in ln:
            row["line_tracking_max_m"] = float(ln.split("line tracking max")[1].split()[0])
    if row.get("sim_s") and row.get("bound_s"):
        row["ratio"] = row["sim_s"] / row["bound_s"]
    return row


def sweep(build, scenes, seeds, out, jobs=1, log=print):
    os.makedirs(out, exist_ok=True)
    exec_bench = os.path.join(build, "bench", "exec_bench")
    build = snapshot(build, out)
    py = os.path.join(REPO, "build", "venv", "bin", "python")
    if not os.path.exists(py):
        py = sys.executable
    todo = [(s, k) for s in scenes for k in seeds]
    rows = []
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as ex:
        for row in ex.map(lambda a: one(build, py, a[0], a[1], out, exec_bench), todo):
            rows.append(row)
            log("cycle: %s seed %d: %s predicted %.1f s, sim %s s, bound %s s%s" % (
                row["scene"], row["seed"], "ok" if row["ok"] else row["cls"], row.get("predicted_s", float("nan")),
                "%.1f" % row["sim_s"] if row.get("sim_s") else "-",
                "%.1f" % row["bound_s"] if row.get("bound_s") else "-",
                "" if row["ok"] else " (%s)" % row["detail"]))
    return summarise(rows, seeds)


def summarise(rows, seeds):
    per = {}
    for r in rows:
        per.setdefault(r["scene"], []).append(r)
    table = []
    for name, rs in sorted(per.items()):
        s1 = [r for r in rs if r["seed"] == 1]
        sims = [r["sim_s"] for r in rs if r.get("sim_s")]
        ratios = [r["ratio"] for r in rs if r.get("ratio")]
        ent = {"scene": name, "runs": len(rs), "ok": sum(r["ok"] for r in rs),
               "before_s": ISSUE16_BEFORE_S.get(name),
               "sim_seed1_s": s1[0].get("sim_s") if s1 else None,
               "predicted_seed1_s": s1[0].get("predicted_s") if s1 else None,
               "bound_seed1_s": s1[0].get("bound_s") if s1 else None,
               "sim_median_s": statistics.median(sims) if sims else None,
               "ratio_median": statistics.median(ratios) if ratios else None,
               "ratio_max": max(ratios) if ratios else None,
               "check_max_s": max((r.get("check_s", 0.0) for r in rs), default=None),
               "param_max_ms": max((r["param_max_ms"] for r in rs if "param_max_ms" in r), default=None),
               "param_median_ms": statistics.median([r["param_median_ms"] for r in rs if "param_median_ms" in r])
               if any("param_median_ms" in r for r in rs) else None,
               "init_median_ms": statistics.median([r["init_median_ms"] for r in rs if "init_median_ms" in r])
               if any("init_median_ms" in r for r in rs) else None,
               "worst_pos_mm": max((r.get("max_pos_mm", 0.0) for r in rs), default=None),
               "worst_rot_deg": max((r.get("max_rot_deg", 0.0) or 0.0 for r in rs), default=None),
               "unplanned_contacts": sum(r.get("unplanned_contacts") or 0 for r in rs)}
        if ent["before_s"] and ent["sim_seed1_s"]:
            ent["speedup_seed1"] = ent["before_s"] / ent["sim_seed1_s"]
        table.append(ent)
    return {"rows": rows, "table": table, "seeds": list(seeds), "target_factor": TARGET_FACTOR,
            "target_bound_ratio": TARGET_BOUND_RATIO}


def bench_cycle(cfg):
    """make bench's section: BENCH_QUICK runs formation 1 and 3, seed 1 only."""
    scenes = [os.path.join(REPO, "scenes", f + ".yaml") for f in cfg.formations]
    seeds = [1] if cfg.quick else cfg.seeds
    d = sweep(cfg.build, scenes, seeds, os.path.join(cfg.work, "cycle"), jobs=1,
              log=lambda m: print(m, file=sys.stderr))
    d["cmd"] = "make bench BENCH_ONLY=cycle%s" % (" BENCH_QUICK=1" if cfg.quick else "")
    return d


def markdown(d):
    """The RESULTS.md table of the section."""
    out = ["| formation | before (issue, seed 1) | sim, seed 1 | x shorter | predicted | bound | sim / bound "
           "(median, max) | assembled | worst error | --check time (max) | parameterisation (median, max) | "
           "load, all (median) |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    f = lambda v, fmt: (fmt % v) if isinstance(v, (int, float)) else "-"  # noqa: E731
    for e in d["table"]:
        out.append("| %s | %s | %s | %s | %s | %s | %s, %s | %d/%d | %s mm / %s deg, %d contacts | %s | %s, %s | %s |" % (
            e["scene"], f(e["before_s"], "%.0f s"), f(e["sim_seed1_s"], "%.1f s"), f(e.get("speedup_seed1"), "%.2f"),
            f(e["predicted_seed1_s"], "%.1f s"), f(e["bound_seed1_s"], "%.1f s"), f(e["ratio_median"], "%.2f"),
            f(e["ratio_max"], "%.2f"), e["ok"], e["runs"], f(e["worst_pos_mm"], "%.3f"), f(e["worst_rot_deg"], "%.3f"),
            e["unplanned_contacts"], f(e["check_max_s"], "%.3f s"), f(e.get("param_median_ms"), "%.1f ms"),
            f(e.get("param_max_ms"), "%.1f ms"), f(e.get("init_median_ms"), "%.0f ms")))
    return "\n".join(out)


def cycle_md(C):
    """RESULTS.md section 7 and its rows of the targets table."""
    md = ["## 7. Cycle time (issue 16)", ""]
    if not C:
        return md + ["Not run in this invocation.", ""], []
    md += ["Per formation and seed: the plan (`build/bin/planner --seed N`), the executive's predicted robot time "
           "(`executive --check --timing-json`), the robot time in physics (native lockstep replay, "
           "`tools/dev/replay_local.py`: the sim time at the end of the plan, which includes about 1 s before the "
           "first segment), the TOPP-RA lower bound of the same path at rest at each segment end under the full arm "
           "limits with the lines' zones at the zone speed (`tools/dev/cycle_bound.py`), and the assembly verdict "
           "(DONE, 2 mm / 2 deg, no unplanned contact). *Before*: issue 16's seed-1 measurement (old plans, old "
           "executive), quoted. *--check time*: the whole `executive --check` (parse, IK checks of every line, the "
           "parameterisation, the JSON), an upper bound on the load-time cost of the parameterisation. "
           "*Parameterisation*: `traj_plan_time` alone under the executive's limits, and *load, all*: the whole "
           "`exec_core_init` (it plus the IK walk of every line), thread CPU time, %d runs each per plan (`exec_bench load`)." % LOAD_RUNS, "",
           "Seeds %s." % C["seeds"], "", markdown(C), "", "Command: `%s`" % C.get("cmd", "bench/run_cycle.py"), ""]
    rows = []
    for e in C["table"]:
        if e.get("speedup_seed1"):
            rows.append(("cycle: %s robot time, seed 1" % e["scene"], "%.1f s (x%.2f)" % (e["sim_seed1_s"],
                         e["speedup_seed1"]), "<= %.0f s (x%.1f)" % (e["before_s"] / TARGET_FACTOR, TARGET_FACTOR),
                         e["speedup_seed1"] >= TARGET_FACTOR))
        if e.get("ratio_max"):
            rows.append(("cycle: %s sim / bound, worst seed" % e["scene"], "%.2f" % e["ratio_max"],
                         "<= %.1f" % TARGET_BOUND_RATIO, e["ratio_max"] <= TARGET_BOUND_RATIO))
    pm = [e["param_max_ms"] for e in C["table"] if e.get("param_max_ms") is not None]
    if pm:
        rows.append(("cycle: parameterisation at load, worst plan", "%.1f ms" % max(pm), "<= %.0f ms" % TARGET_PARAM_MS,
                     max(pm) <= TARGET_PARAM_MS))
    n, ok = sum(e["runs"] for e in C["table"]), sum(e["ok"] for e in C["table"])
    rows.append(("cycle: assembled in physics", "%d/%d" % (ok, n), "100 %", ok == n))
    return md, rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenes", nargs="*", default=[os.path.join(REPO, "scenes", f + ".yaml") for f in FORMATIONS])
    ap.add_argument("--seeds", nargs="*", type=int, default=[1])
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", default=os.path.join(REPO, "build", "bench", "cycle"))
    ap.add_argument("--build", default=os.path.join(REPO, "build"))
    o = ap.parse_args()
    d = sweep(o.build, o.scenes, o.seeds, o.out, jobs=o.jobs)
    d["cmd"] = " ".join(["bench/run_cycle.py"] + sys.argv[1:])
    with open(os.path.join(o.out, "cycle.json.tmp"), "w") as f:
        json.dump(d, f, indent=1)
    os.replace(os.path.join(o.out, "cycle.json.tmp"), os.path.join(o.out, "cycle.json"))
    print(markdown(d))
    return 0 if all(r["ok"] for r in d["rows"]) else 1


if __name__ == "__main__":
    sys.exit(main())

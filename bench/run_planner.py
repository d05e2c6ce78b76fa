"""bench section 1: the planner on the formations (both algorithms), its
--stats-json, the OMPL benchmark logs read back by OMPL, the box plot."""
import json
import os
import re
import shlex
import shutil
import sqlite3
import statistics
import subprocess
import time

from benchlib import PAPER_MEANS, PAPER_TABLE2, REPO, TARGETS, log, machine_info, pct, run, write_atomic, write_with


# ------------------------------------------------------------------ planner
# The planner's --stats-json (planner/main.cpp) carries every counter of its
# summary line and the wall time per category (planner/motion/profile.hpp); stderr is
# read only for what a run that wrote no JSON (crash, kill) leaves there.
STAGE_RE = re.compile(r"planner: stage (\d+)/(\d+) piece (\S) pose .*: tree (\d+), forest roots (\d+), checks (\d+), "
                      r"([\d.]+) s")
HEADER_RE = re.compile(r"planner: \S+: (\d+) pieces, (\d+) stages \((\d+) re-grasps\)")
STATS_COUNTERS = ("task_s", "stages", "stages_done", "regrasps", "segments", "tree_created", "tree_main",
                  "roots_created", "roots_reconnected", "roots_left", "dropped", "node_checks", "edge_checks",
                  "edges", "shortcut_edge_checks", "shortcut_removed", "prefilter_checks", "broad", "narrow", "nn",
                  "grasp_attempts", "place_attempts", "len_before", "len_after")
SHARE_KEYS = ("collision", "ik", "nn", "shortcut", "task", "rest")


def parse_planner(res, stats=None):
    """res: run()'s result; stats: the run's --stats-json object (None when the
    planner wrote none)."""
    r = {"rc": res["rc"], "wall_s": res["wall_s"], "cpu_s": res["cpu_s"], "maxrss_mb": res["maxrss_mb"],
         "load_before": res["load_before"], "load_after": res["load_after"]}
    err = res["err"]
    h = HEADER_RE.search(err)
    if h:
        r["stages_total"] = int(h.group(2))
        r["regrasps"] = int(h.group(3))
    r["stages_done"] = len(STAGE_RE.findall(err))
    if stats:
        r["stages_total"] = stats["stages"]
        r["time_s"] = stats["time_s"]
        for k in STATS_COUNTERS:
            if k in stats:
                r[k] = stats[k]
        if stats.get("time_share"):
            r["time_share"] = dict(stats["time_share"])
            acc = stats.get("accounted_s") or 0.0
            # Collision checking as a whole: its own category plus the checks
            # inside shortcutting (timed a second time by the planner).
            r["time_share"]["collision_all"] = ((stats["time_by_category_s"]["collision"] +
                                                 stats.get("collision_in_shortcut_s", 0.0)) / acc if acc else 0.0)
            r["time_by_category_s"] = stats["time_by_category_s"]
            for k, v in r["time_share"].items():
                r["share_" + k] = v
            r["accounted_s"] = acc
    r["solved"] = res["rc"] == 0 and bool(stats) and stats.get("status") == "planned"
    if res["rc"] == 0:
        r["status"] = "Exact solution"
    elif res["rc"] == 3:
        # "no plan within T s: ...: time limit reached ..." is a timeout; any other reason an abort.
        why = (stats or {}).get("failure") or err
        r["status"] = "Timeout" if "time limit reached" in why else "Abort"
    elif res["rc"] == 124:
        r["status"] = "Timeout"
    elif res["rc"] < 0 or res["rc"] >= 128:
        r["status"] = "Crash"
    else:
        r["status"] = "Unknown status"
    if "time_s" not in r:
        r["time_s"] = res["wall_s"]
    fail = [l for l in err.splitlines() if "no plan" in l or "error" in l.lower()]
    r["failure"] = fail[-1][:300] if fail else ("" if r["solved"] else err.strip().splitlines()[-1][:300]
                                                 if err.strip() else "")
    if res["rc"] != 0 and not any(s in err for s in ("no plan",)) and (res["rc"] < 0 or res["rc"] >= 128):
        r["failure"] = "killed by signal %d; last stderr: %s" % (-res["rc"] if res["rc"] < 0 else res["rc"] - 128,
                                                                  r["failure"])
    return r


def load_stats(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def bench_planner(cfg):
    planner = cfg.bin["planner"]
    if not os.access(planner, os.X_OK):
        return {"skipped": "%s not built" % planner}
    runs = []
    plans_dir = os.path.join(cfg.work, "plans")
    os.makedirs(plans_dir, exist_ok=True)
    t_all = time.monotonic()
    for form in cfg.formations:
        scene = os.path.join(REPO, "scenes", form + ".yaml")
        for seed in cfg.seeds:
            for algo in ("paper", "baseline"):
                out = os.path.join(plans_dir, "%s-%s-%d.wpf" % (form, algo, seed))
                sj = os.path.join(plans_dir, "%s-%s-%d.json" % (form, algo, seed))
                for f in (out, sj):
                    if os.path.exists(f):
                        os.unlink(f)
                cmd = [planner, scene, "-o", out, "--seed", str(seed), "--time-limit", str(cfg.time_limit),
                       "--algorithm", algo, "--stats-json", sj]
                res = run(cmd, timeout=cfg.time_limit * 2 + 30)
                r = parse_planner(res, load_stats(sj))
                r.update({"formation": form, "seed": seed, "algorithm": algo, "plan": out if r["solved"] else None,
                          "cmd": " ".join(shlex.quote(os.path.relpath(c, REPO) if c.startswith(REPO) else c)
                                          for c in cmd)})
                runs.append(r)
                log("planner %s %s seed %d: %s in %.2f s (cpu %.2f s, load %s)%s" % (
                    form, algo, seed, "solved" if r["solved"] else r["status"], r["time_s"], r["cpu_s"] or 0,
                    r["load_before"][0], "" if r["solved"] else ": " + r["failure"][:120]))
    total = time.monotonic() - t_all
    data = {"runs": runs, "time_limit_s": cfg.time_limit, "seeds": cfg.seeds, "formations": cfg.formations,
            "total_s": total, "machine": machine_info()}
    write_ompl_logs(cfg, data)
    data["ompl_check"] = check_ompl_logs(cfg, data)
    return data


def planner_summary(data):
    """Per (formation, algorithm): aggregates over the runs."""
    rows = []
    for form in data["formations"]:
        for algo in ("paper", "baseline"):
            rs = [r for r in data["runs"] if r["formation"] == form and r["algorithm"] == algo]
            if not rs:
                continue
            ok = [r for r in rs if r["solved"]]
            times = [r["time_s"] for r in ok]

            def med(key, src=ok):
                v = [r[key] for r in src if r.get(key) is not None]
                return statistics.median(v) if v else None
            rows.append({
                "formation": form, "algorithm": algo, "runs": len(rs), "solved": len(ok),
                "fail_kinds": "%d/%d/%d" % tuple(sum(1 for r in rs if r["status"] == k)
                                                 for k in ("Timeout", "Abort", "Crash")),
                "success": len(ok) / len(rs),
                "t_median": statistics.median(times) if times else None, "t_p90": pct(times, 0.9),
                "t_max": max(times) if times else None,
                "cpu_median": med("cpu_s"),
                "node_checks": med("node_checks"), "edge_checks": med("edge_checks"), "nn": med("nn"),
                "tree": med("tree_created"), "roots_created": med("roots_created"),
                "roots_reconnected": med("roots_reconnected"), "regrasps": med("regrasps", rs),
                "len_before": med("len_before"), "len_after": med("len_after"),
                # Median share per category over the solved runs (each run's
                # shares add up to 1; the medians need not).
                "time_share": ({k: statistics.median(r["time_share"][k] for r in ok if r.get("time_share"))
                                for k in SHARE_KEYS + ("collision_all",)}
                               if any(r.get("time_share") for r in ok) else None),
                "failures": sorted({r["failure"] for r in rs if not r["solved"] and r["failure"]})[:3],
                "load": statistics.mean(r["load_before"][0] for r in rs),
            })
    return rows


OMPL_PROPS = [  # (log property "name TYPE", run key, converter)
    ("time REAL", "time_s", float),
    ("cpu time REAL", "cpu_s", float),
    ("memory REAL", "maxrss_mb", float),
    ("solved BOOLEAN", "solved", lambda v: int(bool(v))),
    ("status ENUM", "status_index", int),
    ("seed INTEGER", "seed", int),
    ("collision checks node INTEGER", "node_checks", int),
    ("collision checks edge INTEGER", "edge_checks", int),
    ("edges checked INTEGER", "edges", int),
    ("nearest neighbour queries INTEGER", "nn", int),
    ("graph states INTEGER", "tree_created", int),
    ("main tree states INTEGER", "tree_main", int),
    ("forest roots created INTEGER", "roots_created", int),
    ("forest roots reconnected INTEGER", "roots_reconnected", int),
    ("regrasps INTEGER", "regrasps", int),
    ("stages done INTEGER", "stages_done", int),
    ("solution length REAL", "len_before", float),
    ("simplified solution length REAL", "len_after", float),
    ("time share collision REAL", "share_collision", float),
    ("time share ik REAL", "share_ik", float),
    ("time share nn REAL", "share_nn", float),
    ("time share shortcut REAL", "share_shortcut", float),
    ("time share task REAL", "share_task", float),
    ("time share rest REAL", "share_rest", float),
]


def ompl_status_enum(cfg):
    exe = os.path.join(cfg.build, "bench", "ompl_status_names")
    res = subprocess.run([exe], capture_output=True, text=True, check=True)
    lines = res.stdout.splitlines()
    return lines[0].split()[1], lines[1]


def write_ompl_logs(cfg, data):
    """One OMPL benchmark log per formation (the text format ompl::tools::Benchmark
    writes and ompl_benchmark_statistics / Planner Arena read), both algorithms
    as two planners."""
    version, enum_line = ompl_status_enum(cfg)
    names = enum_line.split("|")[1:]
    m = data["machine"]
    logs = {}
    for form in data["formations"]:
        rs_all = [r for r in data["runs"] if r["formation"] == form]
        if not rs_all:
            continue
        start = m["date"].replace(" UTC", "").replace(" ", "T")
        lines = ["OMPL version %s" % version,
                 "Experiment %s" % form,
                 "2 experiment properties",
                 "formation VARCHAR(64) = %s" % form,
                 "cpu_load_1min REAL = %s" % m["load"][0],
                 "Running on %s" % m["hostname"],
                 "Starting at %s" % start,
                 "<<<|",
                 "Soma assembly planning (bench/bench.py): build/bin/planner scenes/%s.yaml -o PLAN --seed N "
                 "--time-limit %g --algorithm paper|baseline, one process per run" % (form, data["time_limit_s"]),
                 "|>>>",
                 "<<<|"] + m["lscpu"] + ["kernel %s" % m["kernel"], "|>>>",
                 "%d is the random seed" % (data["seeds"][0] if data["seeds"] else 0),
                 "%g seconds per run" % data["time_limit_s"],
                 "0 MB per run",
                 "%d runs per planner" % len(data["seeds"]),
                 "%.6f seconds spent to collect the data" % sum(r["wall_s"] for r in rs_all),
                 "1 enum type",
                 enum_line]
        planners = [("geometric_AssemblyPlanner", "paper"), ("geometric_BaselinePlanner", "baseline")]
        planners = [p for p in planners if any(r["algorithm"] == p[1] for r in rs_all)]
        lines.append("%d planners" % len(planners))
        for pname, algo in planners:
            rs = [r for r in rs_all if r["algorithm"] == algo]
            lines += [pname, "2 common properties", "algorithm = %s" % algo,
                      "time_limit = %g" % data["time_limit_s"],
                      "%d properties for each run" % len(OMPL_PROPS)]
            lines += [p[0] for p in OMPL_PROPS]
            lines.append("%d runs" % len(rs))
            for r in rs:
                r = dict(r)
                # ABORT is the last StatusType (OMPL 1.5 prints it as "Unknown status").
                r["status_index"] = (len(names) - 1 if r["status"] == "Abort" else
                                     names.index(r["status"]) if r["status"] in names else 0)
                vals = []
                for _, key, conv in OMPL_PROPS:
                    v = r.get(key)
                    vals.append("" if v is None or (key in ("len_before", "len_after") and not r["solved"])
                                else str(conv(v)))
                lines.append("".join(v + "; " for v in vals))
            lines.append(".")
        path = os.path.join(cfg.out, "data", "ompl", form + ".log")
        write_atomic(path, "\n".join(lines) + "\n")
        logs[form] = path
    data["ompl_logs"] = {k: os.path.relpath(v, REPO) for k, v in logs.items()}


def check_ompl_logs(cfg, data):
    """Reads the logs back with OMPL's own ompl_benchmark_statistics into a
    database and counts the runs it found, per planner."""
    exe = shutil.which("ompl_benchmark_statistics")
    if not exe:
        return {"ok": False, "why": "ompl_benchmark_statistics not installed (ompl-demos; make deps)"}
    db = os.path.join(cfg.work, "planner.db")
    if os.path.exists(db):
        os.unlink(db)
    logs = [os.path.join(REPO, p) for p in data.get("ompl_logs", {}).values()]
    if not logs:
        return {"ok": False, "why": "no logs written"}
    res = run(["/usr/bin/python3", exe, "-d", db] + logs, timeout=300)
    if res["rc"] != 0:
        return {"ok": False, "why": "ompl_benchmark_statistics exit %d: %s" % (res["rc"], res["err"][-500:])}
    con = sqlite3.connect(db)
    try:
        counts = dict(con.execute("SELECT plannerConfigs.name, count(*) FROM runs JOIN plannerConfigs "
                                  "ON runs.plannerid = plannerConfigs.id GROUP BY plannerConfigs.name").fetchall())
        nexp = con.execute("SELECT count(*) FROM experiments").fetchone()[0]
    finally:
        con.close()
    expect = {}
    for r in data["runs"]:
        n = "geometric_AssemblyPlanner" if r["algorithm"] == "paper" else "geometric_BaselinePlanner"
        expect[n] = expect.get(n, 0) + 1
    ok = counts == expect and nexp == len(logs)
    return {"ok": ok, "db": os.path.relpath(db, REPO), "runs_read": counts, "runs_written": expect,
            "experiments": nexp, "why": "" if ok else "counts differ"}


def plot_planner(cfg, data):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    forms = data["formations"]
    fig, (ax, axp) = plt.subplots(1, 2, figsize=(max(6, 1.8 * len(forms)) + 3.5, 4.5),
                                  gridspec_kw={"width_ratios": [max(2, len(forms)), 2]})
    # The paper's Table 2 beside ours, on its own axis (another CPU, its own formations).
    for i, (k, v) in enumerate(PAPER_TABLE2.items()):
        axp.plot([i + 1] * len(v), v, "k.", ms=6)
        axp.plot([i + 0.7, i + 1.3], [PAPER_MEANS[k]] * 2, "k-", lw=1.5)
    axp.set_xticks(range(1, len(PAPER_TABLE2) + 1))
    axp.set_xticklabels([k.replace("Formation ", "F") for k in PAPER_TABLE2])
    axp.set_yscale("log")
    axp.set_ylim(50, 200)
    axp.set_title("paper Table 2: 3 trials, mean\n(1.8 GHz Core i7: another CPU)", fontsize=8)
    axp.set_ylabel("[s] (log)")
    pos, vals, colors, labels = [], [], [], []
    for i, form in enumerate(forms):
        for j, algo in enumerate(("paper", "baseline")):
            rs = [r for r in data["runs"] if r["formation"] == form and r["algorithm"] == algo]
            v = [r["time_s"] for r in rs if r["solved"]]
            pos.append(3 * i + j + 1)
            vals.append(v if v else [float("nan")])
            colors.append("tab:blue" if algo == "paper" else "tab:orange")
            n_ok = len(v)
            ax.text(3 * i + j + 1, 0.98, "%d/%d" % (n_ok, len(rs)), ha="center", va="top", fontsize=7,
                    transform=ax.get_xaxis_transform())
    bp = ax.boxplot(vals, positions=pos, widths=0.8, patch_artist=True, showfliers=True)
    for patch, c in zip(bp["boxes"], colors):
        patch.set_facecolor(c)
        patch.set_alpha(0.6)
    from matplotlib.patches import Patch
    ax.axhline(TARGETS["planner_median_s"], color="green", ls="--", lw=1, label="target median 1 s")
    ax.axhline(data["time_limit_s"], color="red", ls=":", lw=1, label="time limit %g s" % data["time_limit_s"])
    handles = [Patch(facecolor="tab:blue", alpha=0.6, label="paper"),
               Patch(facecolor="tab:orange", alpha=0.6, label="baseline")] + ax.get_legend_handles_labels()[0]
    ax.set_xticks([3 * i + 1.5 for i in range(len(forms))])
    ax.set_xticklabels(forms)
    ax.set_yscale("log")
    ax.set_ylabel("planning time of solved runs [s] (log)")
    ax.set_title("Planner, %d seeds per formation (solved/runs at the top of each box)" % len(data["seeds"]),
                 fontsize=9)
    ax.set_ylim(top=data["time_limit_s"] * 3)
    fig.legend(handles=handles, fontsize=8, loc="lower center", ncol=4)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    path = os.path.join(cfg.out, "planner_time_boxplot.png")
    write_with(path, lambda tmp: fig.savefig(tmp, dpi=110))
    plt.close(fig)
    return os.path.relpath(path, REPO)

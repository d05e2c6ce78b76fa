#!/usr/bin/env python3
"""make bench: every benchmark of issue 5, a table on stdout, bench/RESULTS.md,
PNG plots and raw data under bench/ (see bench/README.md).

    build/venv/bin/python bench/bench.py [--quick] [--only planner,exec,sim,e2e]
                                          [--out DIR] [--build DIR]

Each section runs its real programs (build/bin/planner, build/bin/executive with
--latency-out under build/bench/alloc_count.so, build/bench/exec_bench,
cyclictest, valgrind, build/bin/sim, build/bench/sim_bench, tools/vm/hil.sh,
tools/dev/replay_local.py) as subprocesses, one at a time, and records the load
average before and after each. Nothing here asserts a time: targets are compared and reported.
Results of each section are kept as JSON in OUT/data/, so that RESULTS.md can
be regenerated from the last run of every section (--report-only).
"""
import argparse
import datetime
import json
import math
import os
import re
import shlex
import shutil
import signal
import socket
import statistics
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The paper's Table 2 (Applied Sciences 10(3):749, 2020): planning time [s] of
# three trials per formation on a 1.8 GHz Core i7 with 16 GB RAM.
PAPER_TABLE2 = {
    "Formation 1": [129.3, 116.4, 136.5],
    "Formation 2": [121.6, 133.1, 121.7],
    "Formation 3": [81.8, 104.3, 86.1],
    "Formation 4": [99.7, 118.0, 110.2],
    "Formation 5": [99.2, 84.8, 94.1],
}
PAPER_MEANS = {"Formation 1": 127.4, "Formation 2": 125.5, "Formation 3": 90.7, "Formation 4": 109.3,
               "Formation 5": 92.7}

TARGETS = {
    "planner_median_s": 1.0,
    "exec_p99_ratio": 1.5,
    "tick_compute_us": 20.0,
    "tick_instructions": 50000,
    "allocations": 0,
    "sim_rtf": 10.0,
    "e2e_s": 30.0,
}


# ---------------------------------------------------------------- utilities
def log(msg):
    print("bench: " + msg, file=sys.stderr, flush=True)


def loadavg():
    return [round(x, 2) for x in os.getloadavg()]


def run(cmd, timeout=None, env=None, cwd=REPO):
    """Runs cmd; returns dict(rc, out, err, wall_s, cpu_s, maxrss_mb, load_before, load_after).
    rc is -signal when killed by a signal, 124 on timeout."""
    return run_with_beside(cmd, None, None, 0.0, timeout=timeout, env=env, cwd=cwd)[0]


def run_with_beside(cmd, beside, stop_when, delay_s, timeout=None, env=None, cwd=REPO):
    """Runs cmd as run() does and, delay_s after its start, beside (a program
    that runs until SIGINT, e.g. cyclictest without -l; None: nothing beside);
    beside is sent SIGINT as soon as stop_when() is true or cmd has ended.
    Returns (res of cmd as run() gives it, dict(rc, out, err, wall_s,
    load_before) of beside, or None when it never started)."""
    lb = loadavg()
    t0 = time.monotonic()
    bres = None
    with tempfile.TemporaryFile() as fo, tempfile.TemporaryFile() as fe, \
            tempfile.TemporaryFile() as bo, tempfile.TemporaryFile() as be:
        try:
            p = subprocess.Popen(cmd, stdout=fo, stderr=fe, env=env, cwd=cwd, start_new_session=True)
        except OSError as e:
            return ({"rc": 126, "out": "", "err": "bench: cannot run %s: %s" % (cmd[0], e), "wall_s": 0.0,
                     "cpu_s": None, "maxrss_mb": None, "load_before": lb, "load_after": loadavg()}, None)
        q, tq, qlb = None, None, None
        rc, ru = None, None
        deadline = None if timeout is None else t0 + timeout

        def stop_beside():
            if q is None or q.poll() is not None:
                return
            q.send_signal(signal.SIGINT)
            try:
                q.wait(timeout=10)
            except subprocess.TimeoutExpired:
                q.kill()
                q.wait()
        while True:
            pid, status, ru = os.wait4(p.pid, os.WNOHANG)
            if pid == p.pid:
                rc = os.waitstatus_to_exitcode(status)
                p.returncode = rc
                break
            now = time.monotonic()
            if q is None and beside is not None and now - t0 >= delay_s:
                qlb = loadavg()
                tq = now
                try:
                    q = subprocess.Popen(beside, stdout=bo, stderr=be, cwd=cwd, start_new_session=True)
                except OSError as e:
                    bres = {"rc": 126, "out": "", "err": "bench: cannot run %s: %s" % (beside[0], e), "wall_s": 0.0,
                            "load_before": qlb}
                    q = False
            elif q and stop_when():
                stop_beside()
            if deadline is not None and now > deadline:
                os.killpg(p.pid, 9)
                _, status, ru = os.wait4(p.pid, 0)
                p.returncode = rc = 124
                break
            time.sleep(0.01)
        if q:
            stop_beside()
            bo.seek(0)
            be.seek(0)
            bres = {"rc": q.returncode, "out": bo.read().decode(errors="replace"),
                    "err": be.read().decode(errors="replace"), "wall_s": time.monotonic() - tq, "load_before": qlb}
        wall = time.monotonic() - t0
        fo.seek(0)
        fe.seek(0)
        out = fo.read().decode(errors="replace")
        err = fe.read().decode(errors="replace")
    return ({"rc": rc, "out": out, "err": err, "wall_s": wall,
             "cpu_s": (ru.ru_utime + ru.ru_stime) if ru else None,
             "maxrss_mb": (ru.ru_maxrss / 1024.0) if ru else None,
             "load_before": lb, "load_after": loadavg()}, bres)


def pct(values, q):
    """Percentile by linear interpolation between closest ranks (numpy's default)."""
    v = sorted(values)
    if not v:
        return None
    if len(v) == 1:
        return v[0]
    k = (len(v) - 1) * q
    f = math.floor(k)
    c = min(f + 1, len(v) - 1)
    return v[f] + (v[c] - v[f]) * (k - f)


def hist_pct(hist, q):
    """hist: dict bin_us -> count. Smallest bin with at least q of the samples at or below it."""
    total = sum(hist.values())
    if total == 0:
        return None
    need = math.ceil(q * total)
    acc = 0
    for b in sorted(hist):
        acc += hist[b]
        if acc >= need:
            return b
    return max(hist)


def write_atomic(path, text, mode="w"):
    d = os.path.dirname(path) or "."
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix="." + os.path.basename(path) + ".")
    try:
        with os.fdopen(fd, mode) as f:
            f.write(text)
        os.chmod(tmp, 0o644)   # mkstemp makes it 0600
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def save_json(out, name, obj):
    write_atomic(os.path.join(out, "data", name), json.dumps(obj, indent=1, sort_keys=True) + "\n")


def load_json(out, name):
    p = os.path.join(out, "data", name)
    if not os.path.exists(p):
        return None
    with open(p) as f:
        return json.load(f)


def fmt(x, nd=3):
    """Numbers for tables: integers as integers, else 3-4 significant digits."""
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        if math.isnan(x) or math.isinf(x):
            return "-"
        if x.is_integer() and abs(x) < 1e15:
            return "%d" % x
        a = abs(x)
        s = "%.0f" % x if a >= 1000 else "%.1f" % x if a >= 100 else "%.2f" % x if a >= 10 else \
            "%.3f" % x if a >= 0.01 else "%.3g" % x
        return s.rstrip("0").rstrip(".") if "." in s and "e" not in s else s
    return str(x)


def machine_info():
    info = {}
    try:
        lscpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
    except OSError:
        lscpu = ""
    keep = ("Architecture", "Model name", "CPU(s)", "Thread(s) per core", "Core(s) per socket", "CPU MHz",
            "CPU max MHz", "BogoMIPS", "Hypervisor vendor", "Virtualization type", "L1d cache", "L2 cache",
            "L3 cache")
    info["lscpu"] = [l.strip() for l in lscpu.splitlines() if l.split(":")[0].strip() in keep]
    info["kernel"] = " ".join(os.uname()[2:4])
    info["hostname"] = socket.gethostname()
    info["nproc"] = os.cpu_count()
    try:
        with open("/proc/meminfo") as f:
            info["memtotal"] = f.readline().split(":")[1].strip()
    except OSError:
        info["memtotal"] = "?"
    info["date"] = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")
    info["load"] = loadavg()
    try:
        info["git"] = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True,
                                     text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", REPO, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        if dirty:
            info["git"] += " (+ uncommitted changes)"
    except OSError:
        info["git"] = "?"
    return info


# ------------------------------------------------------------------ planner
# The planner's --stats-json (planner/main.cpp) carries every counter of its
# summary line and the wall time per category (planner/profile.hpp); stderr is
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


def snapshot_programs(cfg):
    """Copies build/bin/{planner,executive,sim} into the work directory and runs
    the copies: colleagues rebuild build/ while a long benchmark runs. Waits up
    to 120 s for a program that is being relinked."""
    import hashlib
    cfg.bin, cfg.bin_info = {}, {}
    dst_dir = os.path.join(cfg.work, "bin")
    os.makedirs(dst_dir, exist_ok=True)
    for name in ("planner", "executive", "sim"):
        src = os.path.join(cfg.build, "bin", name)
        dst = os.path.join(dst_dir, name)
        for _ in range(120):
            if os.access(src, os.X_OK):
                break
            time.sleep(1)
        if not os.access(src, os.X_OK):
            cfg.bin[name] = src   # reported as "not built" by its section
            continue
        shutil.copy2(src, dst + ".tmp")
        os.replace(dst + ".tmp", dst)
        with open(dst, "rb") as f:
            digest = hashlib.sha256(f.read()).hexdigest()[:12]
        cfg.bin[name] = dst
        cfg.bin_info[name] = "%s (sha256 %s, built %s)" % (
            os.path.relpath(src, REPO), digest,
            datetime.datetime.fromtimestamp(os.path.getmtime(src), datetime.timezone.utc).strftime("%H:%M:%S UTC"))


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
    fig.savefig(path + ".tmp.png", dpi=110)
    os.replace(path + ".tmp.png", path)
    plt.close(fig)
    return os.path.relpath(path, REPO)


# ---------------------------------------------------------------- executive
def parse_cyclictest(out):
    hist = {}
    mx = mn = total = overflows = None
    for line in out.splitlines():
        m = re.match(r"^(\d{6}) (\d+)$", line)
        if m:
            c = int(m.group(2))
            if c:
                hist[int(m.group(1))] = c
            continue
        if line.startswith("# Total:"):
            total = int(line.split()[2])
        elif line.startswith("# Min Latencies:"):
            mn = int(line.split()[3])
        elif line.startswith("# Max Latencies:"):
            mx = int(line.split()[3])
        elif line.startswith("# Histogram Overflows:"):
            overflows = int(line.split()[3])
    # "# Total:" sums the histogram's bins only: the loops run are that plus
    # the overflows (latencies past the last bin).
    cycles = None if total is None else total + (overflows or 0)
    return {"hist": hist, "min": mn, "max": mx, "total": total, "overflows": overflows, "cycles": cycles}


def hist_pct_clamped(hist, q, overflow, bound, mn, mx):
    """Percentile q of a histogram {lower edge: count} whose samples at or
    beyond bound are only counted (overflow): the lower edge of the bin that
    holds it, clamped into [min, max] (where the exact value lies too); bound
    when it falls among the overflow (then shown as >= bound)."""
    total = sum(hist.values()) + (overflow or 0)
    if total == 0:
        return None
    need = max(1, math.ceil(q * total))
    acc, v = 0, bound
    for b in sorted(hist):
        acc += hist[b]
        if acc >= need:
            v = b
            break
    if mn is not None:
        v = max(v, mn)
    if mx is not None:
        v = min(v, mx)
    return v


def lat_stats(hist, mn, mx, n, period_us, missed, overflow=0, bound=None):
    bound = bound if bound is not None else (max(hist) + 1 if hist else 0)
    pc = {k: hist_pct_clamped(hist, q, overflow, bound, mn, mx) for k, q in (("p50", 0.5), ("p99", 0.99),
                                                                          ("p999", 0.999))}
    return {"min": mn, "p50": pc["p50"], "p99": pc["p99"], "p999": pc["p999"], "max": mx, "samples": n,
            "missed": missed, "overflow": overflow, "bound_us": bound,
            "later_than_period": sum(c for b, c in hist.items() if b >= period_us) + (overflow or 0)}


EXEC_KINDS = ("joint", "line", "grip", "idle")
EXEC_PHASES = ("can_rx", "lcm_rx", "core", "can_tx", "telemetry")   # executive/run.c phase_us
EXEC_LAT_BOUND_US = 20000   # executive/run.c LAT_HIST_BINS x 1 us; cyclictest -h the same
ALLOC_SECTIONS = ("in_ticks", "before_first_sleep", "after_last_sleep", "other_threads_after_first_sleep")


def tenths_stats(accs, bound_tenths):
    """{name: n, mean, min, p50, p99, max [us], overflow} of histograms merged in
    0.1 us bins (keys in tenths of us, samples >= bound_tenths only counted)."""
    out = {}
    for name, acc in accs.items():
        if not acc["n"]:
            continue
        h = acc["hist"]

        def pq(q):
            v = hist_pct_clamped(h, q, acc["overflow"], bound_tenths, None, None)
            if v is not None and v >= bound_tenths:
                return ">= %g" % (bound_tenths / 10.0)   # among the samples beyond the histogram's bound
            return None if v is None else min(max(v / 10.0, acc["min"]), acc["max"])
        out[name] = {"n": acc["n"], "mean_us": acc["sum_us"] / acc["n"], "min_us": acc["min"], "p50_us": pq(0.5),
                     "p99_us": pq(0.99), "max_us": acc["max"], "overflow": acc["overflow"]}
    return out


def merge_tenths_hist(acc, c):
    """Adds one --latency-out histogram c (0.1 us bins, values in us; None or
    empty: nothing) into the accumulator acc (hist keyed by tenths of a us,
    n, sum_us, overflow, min, max)."""
    if not c or not c["n"]:
        return
    for b, cnt in c["hist"]:
        key = int(round(b * 10))   # 0.1 us bins, in tenths
        acc["hist"][key] = acc["hist"].get(key, 0) + cnt
    acc["n"] += c["n"]
    acc["sum_us"] += c["mean"] * c["n"]
    acc["overflow"] += c["overflow"]
    acc["min"] = c["min"] if acc["min"] is None else min(acc["min"], c["min"])
    acc["max"] = c["max"] if acc["max"] is None else max(acc["max"], c["max"])


def built_with_asan(exe):
    try:
        res = subprocess.run(["ldd", exe], capture_output=True, text=True, timeout=30)
    except OSError:
        return False
    return "libasan" in res.stdout


def exec_loop_plan(cfg):
    """The plan the loop replays: BENCH_EXEC_LOOP_PLAN, else planned here from
    BENCH_EXEC_SCENE (default formation3) with --seed 1. Returns (plan, error)."""
    if cfg.exec_loop_plan:
        return cfg.exec_loop_plan, None
    name = os.path.splitext(os.path.basename(cfg.exec_scene))[0]
    plan = os.path.join(cfg.work, "exec_loop_%s_seed1.wpf" % name)
    res = run([cfg.bin["planner"], cfg.exec_scene, "-o", plan, "--seed", "1", "--time-limit", "%g" % max(
        cfg.time_limit, 10)], timeout=600)
    if res["rc"] != 0 or not os.path.exists(plan):
        return None, "planner exit %s: %s" % (res["rc"], res["err"][-300:])
    return plan, None


def exec_replay(cfg, plan, rate, tag, shim, beside=None, peer=None):
    """One real-time replay of plan by the real executive against the real sim
    (tools/dev/replay_local.py --realtime --lcm-netns, socketpair link), with
    --latency-out and, unless shim is None, alloc_count.so preloaded in the
    executive; beside (a command, e.g. cyclictest without -l) runs during the
    replay, from BESIDE_DELAY_S after its start until the executive has
    written its latency file (SIGINT); peer (a path, build/bench/servo_peer)
    runs in the sim's place. Returns (latency JSON or None, alloc JSON or
    None, info, beside's result or None)."""
    rl = os.path.join(REPO, "tools", "dev", "replay_local.py")
    rout = os.path.join(cfg.work, "exec_loop", tag)
    os.makedirs(rout, exist_ok=True)
    lat = os.path.join(rout, "latency.json")
    alloc = os.path.join(rout, "alloc.json")
    for f in (lat, alloc):
        if os.path.exists(f):
            os.unlink(f)
    cmd = [sys.executable, rl, cfg.exec_scene, plan, "--realtime", "--rate", str(rate), "--lcm-netns",
           "--out", rout, "--exec-arg=--realtime-priority", "--exec-arg=try", "--exec-arg=--latency-out",
           "--exec-arg=" + lat]
    if cfg.exec_cpu is not None:
        cmd += ["--exec-cpu", str(cfg.exec_cpu), "--sim-cpu", str(cfg.sim_cpu)]
    if cfg.sim_fifo:
        cmd += ["--sim-fifo", str(cfg.sim_fifo)]
    if shim:
        cmd += ["--exec-env", "LD_PRELOAD=" + shim, "--exec-env", "ALLOC_COUNT_OUT=" + alloc]
    if cfg.exec_stop_after:
        cmd += ["--stop-after", "%g" % cfg.exec_stop_after]
    if peer:
        cmd += ["--peer", peer]
    env = dict(os.environ)
    env["BUILD"] = cfg.work   # replay_local.py runs $BUILD/bin/{sim,executive}: the snapshot
    if beside:
        res, bres = run_with_beside(cmd, beside, lambda: os.path.exists(lat), BESIDE_DELAY_S, env=env,
                                    timeout=cfg.exec_replay_cap_s)
    else:
        res, bres = run(cmd, env=env, timeout=cfg.exec_replay_cap_s), None
    info = {"rc": res["rc"], "wall_s": res["wall_s"], "load": res["load_before"][0], "out_dir": os.path.relpath(
        rout, REPO), "cmd": " ".join(os.path.relpath(c, REPO) if c.startswith(REPO) else c for c in cmd[1:])}
    elog = os.path.join(rout, "executive.log")
    text = open(elog, errors="replace").read() if os.path.exists(elog) else ""
    m = re.search(r"final state (\S+); ticks (\d+)", text)
    if m:
        info["final_state"] = m.group(1).rstrip(";")
    fault = next((l.split("executive: ", 1)[-1].strip() for l in text.splitlines() if "FAULT:" in l), "")
    info["fault"] = fault.split("; flight recorder:")[0]
    info["rt_active"] = "real-time priority active" in text
    lj = aj = None
    if os.path.exists(lat):
        with open(lat) as f:
            lj = json.load(f)
    else:
        info["error"] = "no latency JSON (replay_local exit %s): %s" % (res["rc"], " / ".join(
            (res["err"] + res["out"] + text).strip().splitlines()[-3:])[:300])
    if shim and os.path.exists(alloc):
        with open(alloc) as f:
            aj = json.load(f)
    return lj, aj, info, bres


# cyclictest beside each replay: on the executive's CPU above its priority (so
# that it measures the machine while the replay runs, not the executive's
# tick), its interval a little off the period so that its wake-ups drift
# across the executive's tick instead of keeping one phase to it.
BESIDE_FIFO_PRIORITY = 90
BESIDE_INTERVAL_OFFSET_US = 3
BESIDE_DELAY_S = 1.0   # after the replay's start (the executive's loop is running by then)


def cyclictest_beside_cmd(cyc, period_us, cpu):
    cmd = [cyc, "-t", "1", "-p", str(BESIDE_FIFO_PRIORITY), "--policy=fifo", "-m", "-q", "-i",
           str(period_us - BESIDE_INTERVAL_OFFSET_US), "-h", str(EXEC_LAT_BOUND_US)]
    if cpu is not None:
        cmd += ["-a", str(cpu)]
    return cmd


def run_cyclictest(cyc, period_us, loops, cpu):
    cmd = [cyc, "-t", "1", "-p", "80", "--policy=fifo", "-m", "-q", "-i", str(period_us), "-l", str(loops),
           "-h", str(EXEC_LAT_BOUND_US)]
    if cpu is not None:
        cmd += ["-a", str(cpu)]
    res = run(cmd, timeout=loops * period_us / 1e6 * 3 + 30)
    return res, parse_cyclictest(res["out"]), " ".join(cmd[1:])


def bench_exec(cfg):
    """Section 2: the real executive's loop in real time against the real sim,
    alternating with cyclictest; per-tick instructions of exec_core_tick under
    callgrind (exec_bench ticks)."""
    exe, sim = cfg.bin.get("executive"), cfg.bin.get("sim")
    exb = os.path.join(cfg.build, "bench", "exec_bench")
    shim = os.path.join(cfg.build, "bench", "alloc_count.so")
    for p in (exe, sim, exb):
        if not p or not os.access(p, os.X_OK):
            return {"skipped": "%s not built" % p}
    out = {"measured": "executive", "scene": os.path.relpath(cfg.exec_scene, REPO), "rates": {},
           "seconds": cfg.exec_seconds, "stop_after_s": cfg.exec_stop_after, "exec_cpu": cfg.exec_cpu,
           "sim_cpu": cfg.sim_cpu, "sim_fifo": cfg.sim_fifo, "tick_plan": os.path.relpath(cfg.exec_plan, REPO)}
    plan, why = exec_loop_plan(cfg)
    if plan is None:
        return {"skipped": "loop plan: %s" % why}
    out["plan"] = os.path.relpath(plan, REPO)
    out["plan_source"] = ("BENCH_EXEC_LOOP_PLAN" if cfg.exec_loop_plan else
                          "build/bin/planner %s -o %s --seed 1" % (out["scene"], out["plan"]))
    out["plan_check"] = run([exe, "--check", plan], timeout=60)["out"].strip()
    if built_with_asan(exe):
        shim_use, out["alloc_note"] = None, "executive built with ASan (SAN=1): it owns malloc, alloc_count.so not used"
    elif not os.path.exists(shim):
        shim_use, out["alloc_note"] = None, "%s not built" % os.path.relpath(shim, REPO)
    else:
        shim_use = shim
    cyc = shutil.which("cyclictest")
    if not cyc:
        out["cyclictest_missing"] = "cyclictest not installed (rt-tests; make deps)"
    # The same measurement twice per rate: against the real sim (out["rates"])
    # and against build/bench/servo_peer, the arm and gripper nodes as ideal
    # servos that cost nearly nothing (out["rates_servo"]): on this 2-CPU
    # machine the sim's physics beside the executive raises the latency of
    # the executive's CPU (bench/EXEC_LATENCY.md, finding 2); on hardware the
    # servos are other computers.
    servo = os.path.join(cfg.build, "bench", "servo_peer")
    peers = [("sim", None, "rates")]
    if os.access(servo, os.X_OK):
        peers.insert(0, ("servo_peer", servo, "rates_servo"))
    else:
        out["servo_peer_missing"] = "%s not built" % os.path.relpath(servo, REPO)
    for rate in (500, 1000):
        for pname, peer, key in peers:
            out.setdefault(key, {})[str(rate)] = exec_rate(cfg, plan, rate, shim_use, cyc, pname, peer)
    exec_tick_figures(cfg, out, exb)
    out["machine"] = machine_info()
    return out


def merge_cyclictest(acc, hist, c):
    """Adds one parsed cyclictest run c (parse_cyclictest) to acc (min, max, n,
    overflows) and to hist (bin us -> count)."""
    for b, n in c["hist"].items():
        hist[b] = hist.get(b, 0) + n
    if c["min"] is not None:
        acc["min"] = c["min"] if acc["min"] is None else min(acc["min"], c["min"])
        acc["max"] = c["max"] if acc["max"] is None else max(acc["max"], c["max"])
    acc["n"] += c["cycles"] or 0
    acc["overflows"] += c["overflows"] or 0


def exec_rate(cfg, plan, rate, shim_use, cyc, pname, peer):
    """One rate of section 2 against one peer (the sim, or PEER): replays
    until cfg.exec_seconds of ticks, cyclictest beside each and after each."""
    period_us = int(round(1e6 / rate))
    target = int(round(cfg.exec_seconds * rate))
    ex_hist, cy_hist, cyb_hist = {}, {}, {}
    comp = {k: {"hist": {}, "n": 0, "sum_us": 0.0, "min": None, "max": None, "overflow": 0} for k in EXEC_KINDS}
    phases = {k: {"hist": {}, "n": 0, "sum_us": 0.0, "min": None, "max": None, "overflow": 0}
              for k in EXEC_PHASES}
    ex = {"min": None, "max": None, "n": 0, "missed": 0, "overflow": 0, "loads": [], "replays": [],
          "alloc": {k: {"allocs": 0, "frees": 0} for k in ALLOC_SECTIONS}, "alloc_files": 0, "work_max": None,
          "work_sum": 0.0, "work_n": 0}
    cy = {"min": None, "max": None, "n": 0, "expected": 0, "overflows": 0, "loads": [], "cmds": []}
    cyb = {"min": None, "max": None, "n": 0, "overflows": 0, "loads": [], "cmds": [], "wall_s": []}
    k = 0
    while ex["n"] < target and k < cfg.exec_max_replays:
        k += 1
        bcmd = cyclictest_beside_cmd(cyc, period_us, cfg.exec_cpu) if cyc else None
        lj, aj, info, bres = exec_replay(cfg, plan, rate, "%s-%d-%d" % (pname, rate, k), shim_use, bcmd, peer)
        if bres is not None:
            c = parse_cyclictest(bres["out"])
            cyb["loads"].append(bres["load_before"][0])
            cyb["cmds"].append(" ".join(bcmd[1:]))
            cyb["wall_s"].append(bres["wall_s"])
            # SIGINT ends it: exit 0 after its summary; anything else (or no summary) is an error.
            if c["total"] is None:
                cyb.setdefault("errors", []).append("exit %s, no summary: %s" % (bres["rc"], bres["err"][-300:]))
            merge_cyclictest(cyb, cyb_hist, c)
            info["cyclictest_beside_samples"] = c["cycles"]
            info["cyclictest_beside_max_us"] = c["max"]
        ex["loads"].append(info["load"])
        ticks = 0
        if lj:
            w = lj["wake_latency_us"]
            info.update({"wakeups": w["n"], "sleeps_interrupted": lj["sleeps_interrupted"],
                         "wake_latency_max_us": w["max"],
                         "missed": lj["missed_deadlines"], "ticks": lj["ticks"],
                         "final_state_json": lj["final_state"], "rt_active_json": lj["rt_active"]})
            ticks = w["n"]
            rep_hist = {}
            for b, c in w["hist"]:
                ex_hist[int(round(b))] = ex_hist.get(int(round(b)), 0) + c
                rep_hist[int(round(b))] = rep_hist.get(int(round(b)), 0) + c
            info["p99_us"] = hist_pct_clamped(rep_hist, 0.99, w["overflow"], EXEC_LAT_BOUND_US, w["min"], w["max"])
            if w["n"]:
                ex["min"] = w["min"] if ex["min"] is None else min(ex["min"], w["min"])
                ex["max"] = w["max"] if ex["max"] is None else max(ex["max"], w["max"])
            ex["n"] += w["n"]
            ex["overflow"] += w["overflow"]
            ex["missed"] += lj["missed_deadlines"]
            for kind in EXEC_KINDS:
                merge_tenths_hist(comp[kind], lj["compute_us"][kind])
            for ph in EXEC_PHASES:
                merge_tenths_hist(phases[ph], (lj.get("phase_us") or {}).get(ph))
            info["cpu_dma_latency_held_us"] = lj.get("cpu_dma_latency_held_us")
            tw = lj["tick_work_us"]
            if tw["n"]:
                ex["work_sum"] += tw["mean"] * tw["n"]
                ex["work_n"] += tw["n"]
                ex["work_max"] = tw["max"] if ex["work_max"] is None else max(ex["work_max"], tw["max"])
        if aj:
            ex["alloc_files"] += 1
            for sec in ALLOC_SECTIONS:
                for what in ("allocs", "frees"):
                    ex["alloc"][sec][what] += aj[sec][what]
            info["alloc_sleeps"] = aj["sleeps"]
            info["alloc_in_ticks"] = aj["in_ticks"]["allocs"]
        ex["replays"].append(info)
        log("exec %d Hz replay %d against the %s: %s, %d wake-ups, %s (load %s)" % (
            rate, k, pname, info.get("final_state"), ticks, info.get("fault") or info.get("error") or "ok",
            info["load"]))
        if cyc and ticks > 0:
            res, c, ccmd = run_cyclictest(cyc, period_us, ticks, cfg.exec_cpu)
            cy["loads"].append(res["load_before"][0])
            cy["cmds"].append(ccmd)
            if res["rc"] != 0:
                cy.setdefault("errors", []).append("exit %s: %s" % (res["rc"], res["err"][-300:]))
            merge_cyclictest(cy, cy_hist, c)
            cy["expected"] += ticks
            # Its pair: this replay and the cyclictest run right after it.
            info["cyclictest_after_p99_us"] = hist_pct_clamped(c["hist"], 0.99, c["overflows"] or 0, EXEC_LAT_BOUND_US,
                                                               c["min"], c["max"])
            log("cyclictest %d Hz, %d loops: max %s us (load %s)" % (rate, ticks, c["max"], cy["loads"][-1]))
        elif ticks == 0:
            break   # a replay that ran no loop: a set-up failure, do not repeat it
    r = {"executive": lat_stats(ex_hist, ex["min"], ex["max"], ex["n"], period_us, ex["missed"], ex["overflow"],
                                EXEC_LAT_BOUND_US),
         "load_exec": ex["loads"], "replays": ex["replays"], "hist_exec": sorted(ex_hist.items()),
         "rt_active": bool(ex["replays"]) and all(i.get("rt_active_json") == 1 for i in ex["replays"]),
         "all_done": bool(ex["replays"]) and all(i.get("final_state") == "DONE" for i in ex["replays"]),
         "tick_work": {"n": ex["work_n"], "mean_us": ex["work_sum"] / ex["work_n"] if ex["work_n"] else None,
                       "max_us": ex["work_max"]}}
    if shim_use:
        complete = ex["alloc_files"] == len(ex["replays"]) and ex["alloc_files"] > 0
        r["alloc"] = ex["alloc"]
        r["allocations"] = ex["alloc"]["in_ticks"]["allocs"] if complete else None
        r["frees"] = ex["alloc"]["in_ticks"]["frees"] if complete else None
        if not complete:
            r["alloc_error"] = "alloc_count.so wrote %d of %d files" % (ex["alloc_files"], len(ex["replays"]))
    else:
        r["allocations"] = None
    r["compute_in_loop"] = tenths_stats(comp, 20000)   # bound 2 ms
    r["phases_in_loop"] = tenths_stats(phases, 5000)   # bound 500 us
    r["cpu_dma_latency_held"] = bool(ex["replays"]) and all(
        i.get("cpu_dma_latency_held_us") is not None for i in ex["replays"])
    if cyc:
        # -l LOOPS: cyclictest skips the cycles that a late wake-up overran: loops asked - counted.
        r["cyclictest"] = lat_stats(cy_hist, cy["min"], cy["max"], cy["n"], period_us,
                                    max(0, cy["expected"] - cy["n"]), cy["overflows"], EXEC_LAT_BOUND_US)
        r["load_cyclictest"] = cy["loads"]
        r["errors_cyclictest"] = cy.get("errors", [])
        r["cmds_cyclictest"] = cy["cmds"]
        r["hist_cyclictest"] = sorted(cy_hist.items())
        e, c = r["executive"], r["cyclictest"]
        r["ratio_p99"] = e["p99"] / c["p99"] if e["p99"] is not None and c["p99"] else None
        r["ratio_max"] = e["max"] / c["max"] if e["max"] is not None and c["max"] else None
        r["cyclictest_beside"] = lat_stats(cyb_hist, cyb["min"], cyb["max"], cyb["n"], period_us, None,
                                           cyb["overflows"], EXEC_LAT_BOUND_US)
        r["load_cyclictest_beside"] = cyb["loads"]
        r["errors_cyclictest_beside"] = cyb.get("errors", [])
        r["cmds_cyclictest_beside"] = cyb["cmds"]
        r["wall_s_cyclictest_beside"] = cyb["wall_s"]
        r["hist_cyclictest_beside"] = sorted(cyb_hist.items())
        cb = r["cyclictest_beside"]
        r["ratio_p99_beside"] = e["p99"] / cb["p99"] if e["p99"] is not None and cb["p99"] else None
        r["ratio_max_beside"] = e["max"] / cb["max"] if e["max"] is not None and cb["max"] else None
        # Each replay and the cyclictest run right after it: one ratio per pair (less drift than pooled).
        pairs = [i["p99_us"] / i["cyclictest_after_p99_us"] for i in ex["replays"]
                 if i.get("p99_us") and i.get("cyclictest_after_p99_us")]
        r["ratio_p99_pairs"] = pairs
        r["ratio_p99_pair_median"] = statistics.median(pairs) if pairs else None
    r["peer"] = pname
    return r


def exec_tick_figures(cfg, out, exb):
    """Section 2's figures outside the real-time replays: link_cost, exec_bench
    ticks natively and under callgrind."""
    # The kernel's cost of the link (bench/link_cost.c): per frame, waking the peer, batched syscalls.
    lc = os.path.join(cfg.build, "bench", "link_cost")
    if os.access(lc, os.X_OK):
        cmd = [lc, "--ticks", str(cfg.link_ticks), "--rate", "1000"]
        if cfg.exec_cpu is not None:
            cmd += ["--loop-cpu", str(cfg.exec_cpu), "--peer-cpu", str(cfg.sim_cpu)]
        res = run(cmd, timeout=600)
        if res["rc"] == 0:
            out["link_cost"] = json.loads(res["out"])
            out["link_cost"]["load"] = res["load_before"][0]
            out["link_cost"]["cmd"] = " ".join([os.path.relpath(lc, REPO)] + cmd[1:])
        else:
            out["link_cost"] = {"error": "exit %s: %s" % (res["rc"], res["err"][-300:])}
        log("link_cost: %s" % ("ok" if res["rc"] == 0 else out["link_cost"]["error"]))
    else:
        out["link_cost"] = {"error": "%s not built" % os.path.relpath(lc, REPO)}

    # Per-tick compute outside the loop (no sleeping) and instruction counts under callgrind.
    out["ticks"] = {}
    vg = shutil.which("valgrind")
    tplan = cfg.exec_plan
    for kind in ("joint", "line"):
        t = {}
        res = run([exb, "ticks", tplan, "--kind", kind, "--count", str(cfg.tick_count), "--rate", "1000"],
                  timeout=600)
        if res["rc"] == 0:
            j = json.loads(res["out"].strip().splitlines()[-1])
            t["native_mean_us"] = j["mean_compute_us"]
            t["native_p50_us"] = j.get("p50_compute_us")
            t["native_p99_us"] = j.get("p99_compute_us")
            t["native_ticks"] = j["ticks"]
            t["load"] = res["load_before"][0]
        else:
            t["error"] = "exit %s: %s" % (res["rc"], res["err"][-300:])
        if vg:
            cgout = os.path.join(cfg.work, "callgrind.%s.out" % kind)
            n = cfg.callgrind_ticks
            res = run([vg, "--tool=callgrind", "--collect-atstart=no", "--callgrind-out-file=" + cgout, exb,
                       "ticks", tplan, "--kind", kind, "--count", str(n), "--rate", "1000"], timeout=1200)
            ir = None
            if os.path.exists(cgout):
                with open(cgout) as f:
                    for line in f:
                        if line.startswith("totals:") or line.startswith("summary:"):
                            ir = int(line.split()[1])
            if res["rc"] == 0 and ir is not None:
                t["callgrind_ticks"] = n
                t["instructions_total"] = ir
                t["instructions_per_tick"] = ir / n
                t["callgrind_cmd"] = ("valgrind --tool=callgrind --collect-atstart=no %s ticks %s --kind %s "
                                      "--count %d --rate 1000" % (os.path.relpath(exb, REPO),
                                                                  os.path.relpath(tplan, REPO), kind, n))
            else:
                t["callgrind_error"] = "exit %s: %s" % (res["rc"], res["err"][-300:])
        else:
            t["callgrind_error"] = "valgrind not installed (make deps)"
        out["ticks"][kind] = t
        log("exec ticks %s: %s" % (kind, {k: v for k, v in t.items() if not k.endswith("cmd")}))


def plot_exec(cfg, data):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rates = sorted(data["rates"], key=int)
    real = data.get("measured") == "executive"
    fig, axes = plt.subplots(1, len(rates), figsize=(6.5 * len(rates), 4.5), squeeze=False)
    for ax, rate in zip(axes[0], rates):
        r = data["rates"][rate]
        rs = (data.get("rates_servo") or {}).get(rate) or {}
        for key, label, color, ov, style, src in (
                ("hist_exec", "executive against the sim (CAN over socketpair, LCM)" if real else
                 "exec_bench (executive tick code)", "tab:blue", r.get("executive", {}).get("overflow") or 0, "-", r),
                ("hist_cyclictest", "cyclictest after each sim replay (FIFO 80)" if real else "cyclictest",
                 "tab:gray", (r.get("cyclictest") or {}).get("overflow") or 0, "-", r),
                ("hist_cyclictest_beside", "cyclictest beside each sim replay (FIFO %d)" % BESIDE_FIFO_PRIORITY,
                 "tab:orange", (r.get("cyclictest_beside") or {}).get("overflow") or 0, "-", r),
                ("hist_exec", "executive against servo_peer", "tab:green",
                 (rs.get("executive") or {}).get("overflow") or 0, "--", rs),
                ("hist_cyclictest", "cyclictest after each servo_peer replay", "black",
                 (rs.get("cyclictest") or {}).get("overflow") or 0, "--", rs)):
            h = src.get(key)
            if not h:
                continue
            xs = [b for b, _ in h]
            total = sum(c for _, c in h) + ov
            # survival function: share of wake-ups at least this late (overflows beyond the last bin)
            acc, ys = total, []
            for _, c in h:
                ys.append(acc / total)
                acc -= c
            ax.step(xs, ys, where="post", label=label, color=color, linestyle=style)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wake-up latency [us] (log)")
        ax.set_ylabel("share of wake-ups at least this late")
        if real:
            n = (r.get("executive") or {}).get("samples") or 0
            k = len(r.get("replays", []))
            ns = (rs.get("executive") or {}).get("samples") or 0
            title = "%s Hz: executive wake-ups: %d against the sim (%d replay%s), %d against servo_peer" % (
                rate, n, k, "" if k == 1 else "s", ns)
        else:
            title = "%s Hz, %g s each, SCHED_FIFO 80, alternating in %d chunks" % (rate, data["seconds"],
                                                                                 data.get("chunks", 0))
        ax.set_title(title, fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(cfg.out, "exec_latency.png")
    fig.savefig(path + ".tmp.png", dpi=110)
    os.replace(path + ".tmp.png", path)
    plt.close(fig)
    return os.path.relpath(path, REPO)


# ---------------------------------------------------------------------- sim
def bench_sim(cfg):
    out = {"seconds": cfg.sim_seconds}
    sim = cfg.bin["sim"]
    simb = os.path.join(cfg.build, "bench", "sim_bench")
    full = os.path.join(REPO, "scenes", "formation5.yaml")
    out["scene"] = os.path.relpath(full, REPO)
    if os.access(sim, os.X_OK):
        rep = os.path.join(cfg.work, "sim_idle_report.json")
        cmd = [sim, full, "--no-can", "--duration", "%g" % cfg.sim_seconds, "--report", rep, "--quiet"]
        res = run(cmd, timeout=cfg.sim_seconds * 20 + 60)
        if res["rc"] == 0 and os.path.exists(rep):
            with open(rep) as f:
                j = json.load(f)
            out["sim_program_idle"] = {k: j.get(k) for k in ("sim_time_s", "wall_time_s", "real_time_factor",
                                                             "physics_real_time_factor",
                                                             "physics_cpu_real_time_factor", "steps")}
            out["sim_program_idle"]["load"] = res["load_before"][0]
            out["sim_program_idle"]["cmd"] = " ".join(os.path.relpath(c, REPO) if c.startswith(REPO) else c
                                                      for c in cmd)
        else:
            out["sim_program_idle"] = {"error": "exit %s: %s" % (res["rc"], res["err"][-300:])}
    if os.access(simb, os.X_OK):
        js = os.path.join(cfg.work, "sim_bench.json")
        cmd = [simb, full, "--seconds", "%g" % cfg.sim_seconds, "--json", js]
        res = run(cmd, timeout=cfg.sim_seconds * 40 + 60)
        if os.path.exists(js) and res["rc"] in (0, 3):
            with open(js) as f:
                out["world"] = json.load(f)
            out["world"]["rc"] = res["rc"]
            out["world"]["load"] = res["load_before"][0]
            out["world"]["cmd"] = " ".join(os.path.relpath(c, REPO) if c.startswith(REPO) else c for c in cmd)
        else:
            out["world"] = {"error": "exit %s: %s" % (res["rc"], res["err"][-300:])}
    log("sim: %s" % json.dumps({k: v for k, v in out.items() if k in ("sim_program_idle",)}))
    # Lockstep throughput over vcan (in the VM here): executive ticks per wall second.
    if cfg.vm:
        # A planned formation3 plan when the planner section made one, else the hand-written one-piece plan.
        cands = sorted(f for f in os.listdir(os.path.join(cfg.work, "plans"))
                       if f.startswith("formation3-") and f.endswith(".wpf")) \
            if os.path.isdir(os.path.join(cfg.work, "plans")) else []
        if cands:
            lplan, lscene = os.path.join(cfg.work, "plans", cands[0]), "formation3"
        else:
            lplan, lscene = cfg.exec_plan, "formation1"
        out["lockstep_vm"] = hil_run(cfg, os.path.join(REPO, "scenes", lscene + ".yaml"), lplan,
                                     "lockstep-throughput", cap_s=cfg.lockstep_cap_s)
        log("sim lockstep over vcan: %s" % {k: v for k, v in out["lockstep_vm"].items() if k != "log_tail"})
    out["machine"] = machine_info()
    return out


def hil_run(cfg, scene, plan, tag, cap_s=None):
    """tools/vm/hil.sh in lockstep mode; returns executive ticks, wall time and the sim's report.
    cap_s: stop the executive with SIGINT after that many seconds (throughput runs)."""
    hil = os.path.join(REPO, "tools", "vm", "hil.sh")
    exe = cfg.bin["executive"]
    if not (os.path.exists(hil) and os.access(exe, os.X_OK)):
        return {"error": "tools/vm/hil.sh or build/bin/executive missing"}
    hout = os.path.join(cfg.work, "hil", tag)
    os.makedirs(hout, exist_ok=True)
    env = dict(os.environ)
    env.update({"SCENE": scene, "PLAN": plan, "HIL_MODE": "lockstep", "HIL_OUT": hout, "HIL_LCM_LOG": "0",
                # the snapshot of the sim taken at the start (the same arguments hil.sh gives build/bin/sim)
                "HIL_SIM_CMD": "%s --can vcan0 --scene %s --report %s --lockstep" % (
                    cfg.bin["sim"], scene, os.path.join(hout, "report.json")),
                "HIL_EXEC_CMD": "/usr/bin/time -f bench-exec-wall-s=%%e %s%s --can vcan0 %s --lockstep "
                                "--realtime-priority off" % ("timeout -s INT %d " % cap_s if cap_s else "", exe,
                                                             plan)})
    res = run(["bash", hil], env=env, timeout=1200)
    r = {"rc": res["rc"], "wall_total_s": res["wall_s"], "load": res["load_before"][0], "cap_s": cap_s,
         "cmd": "SCENE=%s PLAN=%s HIL_MODE=lockstep HIL_LCM_LOG=0 bash tools/vm/hil.sh" % (
             os.path.relpath(scene, REPO), os.path.relpath(plan, REPO))}
    elog = os.path.join(hout, "executive.log")
    text = open(elog).read() if os.path.exists(elog) else ""
    m = re.search(r"final state (\S+); ticks (\d+)", text)
    w = re.search(r"bench-exec-wall-s=([\d.]+)", text)
    if m:
        r["final_state"] = m.group(1).rstrip(";")
        r["ticks"] = int(m.group(2))
    if w:
        r["exec_wall_s"] = float(w.group(1))
    if m and w and float(w.group(1)) > 0:
        r["ticks_per_s"] = int(m.group(2)) / float(w.group(1))
    rep = os.path.join(hout, "report.json")
    if os.path.exists(rep):
        try:
            with open(rep) as f:
                j = json.load(f)
            r["sim_report"] = {k: j.get(k) for k in ("sim_time_s", "wall_time_s", "real_time_factor",
                                                     "physics_real_time_factor", "end_reason", "mode")}
        except ValueError:
            pass
    r["log_tail"] = text.strip().splitlines()[-3:]
    if res["rc"] != 0:
        r["hil_err"] = (res["err"] + res["out"]).strip().splitlines()[-5:]
    return r


# ---------------------------------------------------------------- end to end
# What the native rows are (RESULTS.md and the targets table say it the same way).
NATIVE_LINK = "native, socketpair link between the two programs (no vcan on this host; not a CAN bus)"


def normalize_e2e(d):
    """e2e.json as {"vm": ..., "native": ...}. Runs before the native replay
    existed stored the VM run's fields at the top level."""
    if not d or d.get("skipped") or "native" in d or "vm" in d:
        return d
    return {"vm": d, "native": None, "machine": d.get("machine"), "programs": d.get("programs")}


def sha256_file(path):
    import hashlib
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:12]


def native_replay(cfg, scene, plan, tag):
    """tools/dev/replay_local.py: the snapshot of sim and executive (cfg.work/bin)
    in lockstep over a SOCK_SEQPACKET socketpair; its report checked by
    tests/hil/check_report.py (the HIL tests' own bounds)."""
    rl = os.path.join(REPO, "tools", "dev", "replay_local.py")
    bindir = os.path.join(cfg.work, "bin")
    for name in ("sim", "executive"):
        if cfg.bin.get(name) != os.path.join(bindir, name):
            return {"error": "%s not built (no snapshot in %s)" % (name, os.path.relpath(bindir, REPO))}
    rout = os.path.join(cfg.work, "native", tag)
    env = dict(os.environ)
    env["BUILD"] = cfg.work   # replay_local.py runs $BUILD/bin/{sim,executive}: the snapshot
    res = run([sys.executable, rl, scene, plan, "--out", rout], env=env, timeout=cfg.e2e_native_cap_s)
    r = {"rc": res["rc"], "replay_s": res["wall_s"], "cpu_s": res["cpu_s"], "load": res["load_before"][0],
         "out_dir": os.path.relpath(rout, REPO), "capped": res["rc"] == 124, "cap_s": cfg.e2e_native_cap_s,
         "cmd": "python3 tools/dev/replay_local.py %s %s --out %s" % (
             os.path.relpath(scene, REPO), os.path.relpath(plan, REPO), os.path.relpath(rout, REPO))}
    st = os.path.join(rout, "status")
    if os.path.exists(st):
        with open(st) as f:
            for line in f:
                k, _, v = line.strip().partition("=")
                if k in ("executive", "sim"):
                    r[k + "_rc"] = int(v)
                elif k == "wall_s":
                    r["status_wall_s"] = float(v)
    elog = os.path.join(rout, "executive.log")
    text = open(elog, errors="replace").read() if os.path.exists(elog) else ""
    m = re.search(r"final state (\S+); ticks (\d+)", text)
    if m:
        r["final_state"] = m.group(1).rstrip(";")
        r["ticks"] = int(m.group(2))
    # The longest wait for a tick: a stall past the heartbeat timeout (350 ms of
    # wall time, msgs/CAN_PROTOCOL.md) is a fault by design, even in lockstep.
    w = re.search(r"wake latency min/mean/max [\d.]+/[\d.]+/([\d.]+) us", text)
    if w:
        r["wake_latency_max_ms"] = float(w.group(1)) / 1e3
    fault = next((l.split("executive: ", 1)[-1].strip() for l in text.splitlines() if "FAULT" in l), "")
    r["fault"] = fault.split("; flight recorder:")[0]
    rep = os.path.join(rout, "report.json")
    if os.path.exists(rep):
        try:
            with open(rep) as f:
                j = json.load(f)
        except ValueError as e:
            j = None
            r["error"] = "report.json unreadable: %s" % e
        if j is not None:
            for k in ("sim_time_s", "wall_time_s", "real_time_factor", "end_reason", "unplanned_contacts"):
                r[k] = j.get(k)
            pieces = j.get("pieces") or []
            r["pieces"] = len(pieces)
            if pieces:
                worst = max(pieces, key=lambda p: p["position_error_m"])
                r["max_position_error_mm"] = worst["position_error_m"] * 1e3
                r["max_position_piece"] = worst["piece"]
                r["max_orientation_error_deg"] = max(p["orientation_error_deg"] for p in pieces)
            c = j.get("counters") or {}
            r["can_rx_dropped"] = c.get("can_rx_dropped_kernel")
            r["can_rx_rejected"] = c.get("can_rx_rejected")
        chk = run([sys.executable, os.path.join(REPO, "tests", "hil", "check_report.py"), rep, tag], timeout=60)
        r["check_rc"] = chk["rc"]
        r["check_failures"] = [l[len("not ok - "):] for l in chk["out"].splitlines() if l.startswith("not ok")]
    elif not r.get("error"):
        r["error"] = "no report.json (replay_local exit %d): %s" % (
            res["rc"], " / ".join((res["err"] + res["out"]).strip().splitlines()[-3:])[:300])
    r["ok"] = (res["rc"] == 0 and r.get("executive_rc") == 0 and r.get("sim_rc") == 0 and
               r.get("final_state") == "DONE" and r.get("check_rc") == 0)
    return r


def bench_e2e(cfg):
    """Per formation: one plan (paper algorithm, first seed), then its lockstep
    replay natively over a socketpair and, unless BENCH_E2E_VM=0 (or BENCH_VM=0),
    over vcan0 in the VM. Without the VM the previous run's VM figures are kept
    (with their own date)."""
    planner = cfg.bin["planner"]
    native = {"formations": {}}
    if cfg.e2e_vm:
        vm = {"formations": {}, "kept_from_previous_run": False}
        vm_boot = run([os.path.join(REPO, "tools", "vm", "run.sh"), "--", "true"], timeout=300)
        vm["vm_boot_s"] = vm_boot["wall_s"] if vm_boot["rc"] == 0 else None
    else:
        prev = normalize_e2e(load_json(cfg.out, "e2e.json")) or {}
        vm = prev.get("vm")
        if vm and not vm.get("skipped"):
            vm = dict(vm, kept_from_previous_run=True)
        else:
            vm = {"skipped": "BENCH_E2E_VM=0 and no earlier VM run in %s" % os.path.relpath(
                os.path.join(cfg.out, "data", "e2e.json"), REPO)}
    for form in cfg.formations:
        scene = os.path.join(REPO, "scenes", form + ".yaml")
        plan = os.path.join(cfg.work, "plans", "%s-e2e.wpf" % form)
        os.makedirs(os.path.dirname(plan), exist_ok=True)
        if os.path.exists(plan):
            os.unlink(plan)
        cmd = [planner, scene, "-o", plan, "--seed", str(cfg.seeds[0]), "--time-limit", str(cfg.time_limit),
               "--algorithm", "paper"]
        res = run(cmd, timeout=cfg.time_limit * 2 + 30)
        p = {"plan_rc": res["rc"], "plan_s": res["wall_s"], "load": res["load_before"][0],
             "plan_cmd": " ".join(os.path.relpath(c, REPO) if c.startswith(REPO) else c for c in cmd)}
        if res["rc"] != 0:
            last = res["err"].strip().splitlines()[-1] if res["err"].strip() else ""
            p["ok"] = False
            p["why"] = "no plan (exit %d): %s" % (res["rc"], last[:200])
        else:
            p["plan_sha256"] = sha256_file(plan)
        if cfg.e2e_vm:
            r = dict(p)
            if res["rc"] == 0:
                h = hil_run(cfg, scene, plan, "e2e-" + form, cap_s=cfg.e2e_cap_s)
                h["capped"] = any("stopped by signal" in l for l in h.get("hil_err", []))
                r["replay"] = h
                r["replay_s"] = h.get("wall_total_s")
                r["total_s"] = r["plan_s"] + (h.get("wall_total_s") or 0)
                r["ok"] = h.get("rc") == 0 and h.get("final_state") == "DONE"
            vm["formations"][form] = r
            log("e2e VM %s: %s" % (form, {k: v for k, v in r.items() if k != "replay"}))
        r = dict(p)
        if res["rc"] == 0:
            n = native_replay(cfg, scene, plan, "e2e-" + form)
            r["replay"] = n
            r["replay_s"] = n["replay_s"]
            r["total_s"] = r["plan_s"] + n["replay_s"]
            r["ok"] = n["ok"]
            r["load_replay"] = n["load"]
        native["formations"][form] = r
        log("e2e native %s: plan %.2f s, replay %s s, %s" % (
            form, r["plan_s"], fmt(r.get("replay_s")), "ok" if r.get("ok") else
            "NOT ok: %s" % (r.get("why") or (r.get("replay") or {}).get("error") or
                            (r.get("replay") or {}).get("check_failures") or (r.get("replay") or {}).get("fault"))))
    native["machine"] = machine_info()
    if cfg.e2e_vm:
        vm["machine"] = native["machine"]
        vm["programs"] = cfg.bin_info
    return {"native": native, "vm": vm, "machine": native["machine"]}


# ------------------------------------------------------------------ report
def md_table(header, rows):
    s = "| " + " | ".join(header) + " |\n|" + "|".join("---" for _ in header) + "|\n"
    for r in rows:
        s += "| " + " | ".join(fmt(x) if not isinstance(x, str) else x for x in r) + " |\n"
    return s


def report(cfg, sections, before_sections):
    """Writes OUT/RESULTS.md and prints the targets table. before_sections: the
    first full run of each section (OUT/data/before/), for the before/after columns."""
    before_map, before_dates = {}, {}
    if before_sections:
        _, tb = report_md(cfg, before_sections, {}, {})
        before_map = {a: b for a, b, _, _ in tb}
        before_dates = {k: v["machine"]["date"] for k, v in before_sections.items() if v.get("machine")}
    md, table = report_md(cfg, sections, before_map, before_dates)
    write_atomic(os.path.join(cfg.out, "RESULTS.md"), "\n".join(md))
    w1 = max([len(a) for a, _, _, _ in table] + [10])
    w2 = max([len(b) for _, b, _, _ in table] + [10])
    w3 = max([len(c) for _, _, c, _ in table] + [6])
    print("%-*s  %-*s  %-*s  %s" % (w1, "figure", w2, "measured", w3, "target", "met"))
    for a, b, c, d in table:
        print("%-*s  %-*s  %-*s  %s" % (w1, a, w2, b, w3, c, d if isinstance(d, str) else "yes" if d else "NO"))
    print("load average now: %s; written %s" % (loadavg(), os.path.relpath(os.path.join(cfg.out, "RESULTS.md"),
                                                                           REPO)))


def fmt_lat(s, key):
    """A latency figure of lat_stats(); >= bound when it lies among the overflow."""
    v = s.get(key)
    if v is None:
        return "-"
    if key != "max" and s.get("bound_us") and v >= s["bound_us"] and (s.get("overflow") or 0) > 0:
        return ">= %d" % s["bound_us"]
    return fmt(v)


def exec_before_after(E, B):
    """Section 2's before/after table: B = the first full run that measured the
    real executive (OUT/data/before/exec_real.json), E = this run."""
    def row(label, f):
        out = [label]
        for D in (B, E):
            try:
                v = f(D)
            except (KeyError, TypeError, ZeroDivisionError):
                v = None
            out.append(v if isinstance(v, str) else fmt(v))
        return out
    rows = []
    for rate in sorted(E["rates"], key=int):
        if rate not in B.get("rates", {}):
            continue
        R = lambda D: D["rates"][rate]
        rows += [
            row(rate + " Hz executive wake-up median / p99 / p99.9 / max us", lambda D: "%s / %s / %s / %s" % (
                fmt_lat(R(D)["executive"], "p50"), fmt_lat(R(D)["executive"], "p99"),
                fmt_lat(R(D)["executive"], "p999"), fmt(R(D)["executive"]["max"]))),
            row(rate + " Hz cyclictest after each replay, p99 us", lambda D: fmt_lat(R(D)["cyclictest"], "p99")),
            row(rate + " Hz p99 ratio executive / cyclictest after", lambda D: R(D)["ratio_p99"]),
            row(rate + " Hz cyclictest beside each replay, p99 us", lambda D: fmt_lat(R(D)["cyclictest_beside"], "p99")
                if R(D).get("cyclictest_beside") else "not measured"),
            row(rate + " Hz p99 ratio executive / cyclictest beside", lambda D: R(D)["ratio_p99_beside"]
                if R(D).get("ratio_p99_beside") is not None else "not measured"),
            row(rate + " Hz missed deadlines per 1000 wake-ups", lambda D: 1000.0 * R(D)["executive"]["missed"] /
                R(D)["executive"]["samples"]),
            row(rate + " Hz compute joint median / p99 us", lambda D: "%s / %s" % (
                fmt(R(D)["compute_in_loop"]["joint"]["p50_us"]), fmt(R(D)["compute_in_loop"]["joint"]["p99_us"]))),
            row(rate + " Hz compute line median / p99 us", lambda D: "%s / %s" % (
                fmt(R(D)["compute_in_loop"]["line"]["p50_us"]), fmt(R(D)["compute_in_loop"]["line"]["p99_us"]))),
            row(rate + " Hz whole tick mean us", lambda D: R(D)["tick_work"]["mean_us"]),
            row(rate + " Hz replays", lambda D: ", ".join("%d %s" % (n, st) for st, n in sorted(
                collections_count(i.get("final_state") or "?" for i in R(D)["replays"]).items()))),
            row(rate + " Hz load (replays)", lambda D: "%.1f-%.1f" % (min(R(D)["load_exec"]), max(R(D)["load_exec"]))),
        ]
    md = [md_table(["figure", "before: %s" % B["machine"]["date"], "after: %s (this run)" % E["machine"]["date"]],
                   rows),
          "Before = the first full run of this section on the real executive (bench/data/before/exec_real.json); "
          "after = this run. Changes in between (executive/): liblcm's receive thread at SCHED_FIFO 79 below the "
          "loop's 80, the PM QoS request cpu_dma_latency = 0 held while the loop runs, the per-phase timing "
          "(phase_us); bench: the cyclictest beside each replay. The machine's load differs between the two "
          "runs (last row); see the text below for what each figure depends on.", ""]
    return md


def collections_count(items):
    out = {}
    for x in items:
        out[x] = out.get(x, 0) + 1
    return out


def exec_report(E, B=None):
    """Section 2 of RESULTS.md and its rows of the targets table. Data of
    before this section measured the real executive (bench/exec_bench's own
    loop, no "measured" key) give only their tick rows and their old labels.
    B: the first full run on the real executive, for a before/after table."""
    md, table = [], []
    if E.get("measured") != "executive":
        md += ["Data from bench/exec_bench's bus-less loop (before the real executive was measured).", ""]
        r1 = E["rates"].get("1000", {})
        if r1.get("ratio_p99") is not None:
            table.append(("exec p99 / cyclictest p99 at 1 kHz", "%.2f (%s / %s us)" % (
                r1["ratio_p99"], r1["executive"]["p99"], r1["cyclictest"]["p99"]), "<= 1.5",
                r1["ratio_p99"] <= TARGETS["exec_p99_ratio"]))
        allocs = sum(r["allocations"] for r in E["rates"].values())
        table.append(("heap allocations in the loop", str(allocs), "0", allocs == 0))
    else:
        em = E["machine"]
        pin = ("the executive and cyclictest pinned to CPU %s, the sim to CPU %s" % (E["exec_cpu"], E["sim_cpu"])
               if E.get("exec_cpu") is not None else "no CPU pinning")
        simprio = ("SCHED_FIFO %d (below the executive's 80, so that the stand-in for the hardware is not "
                   "descheduled for tens of ms on this shared machine: at SCHED_OTHER, 1 kHz replays under load "
                   "faulted after 50 ticks without feedback)" % E["sim_fifo"] if E.get("sim_fifo") else "SCHED_OTHER")
        stop = ("each replay stopped after %g s by SIGINT to the executive (its FAULT path), until at least %g s "
                "of ticks per rate and peer: chunks, so that the executive and the cyclictest run after each "
                "chunk sample the same minutes of this machine, whose cyclictest p99 drifts by x3 within minutes" % (
                    E["stop_after_s"], E["seconds"]) if E.get("stop_after_s") else
                "whole replays of the plan until at least %g s of ticks per rate (so more than that: the wake-ups "
                "column)" % E["seconds"])
        md += ["Run %s. **What is measured**: the real executive, `build/bin/executive --realtime-priority try "
               "--latency-out FILE` (SCHED_FIFO 80 + mlockall + the PM QoS request cpu_dma_latency = 0; liblcm's "
               "receive thread at FIFO 79; clock_nanosleep TIMER_ABSTIME), replaying `%s` "
               "(scene `%s`; %s; %s) in real time, not lockstep, against the real sim "
               "(`build/bin/sim`, real time, physics at 1 kHz) via `tools/dev/replay_local.py --realtime "
               "--lcm-netns`. Its CAN I/O goes over a SOCK_SEQPACKET socketpair carrying whole CAN frames "
               "(`--can fd:N`), **not a CAN bus** (this host's kernel has no CAN; the vcan runs are in the VM, "
               "issue 3); its LCM I/O is real (EXEC_STATUS, UR5E_JOINT_STATE every tick, EXEC_COMMAND "
               "subscribed; the sim publishes too) inside a private network namespace (`unshare -n`, lo "
               "multicast + route, `udpm://239.255.76.67:7667?ttl=0`). The sim runs at %s; %s; %s. Wake-up "
               "latency = actual minus planned wake-up time of every tick (executive/run.c, 1 us bins to 20 ms, "
               "exact min/max). Two baselines, both cyclictest (rt-tests, which holds the PM QoS request "
               "`/dev/cpu_dma_latency` = 0 while it runs, as the executive now does too%s): **after** each replay "
               "on the same CPU with the same interval, priority (FIFO 80), mlockall and as many loops as the "
               "replay had wake-ups (`cyclictest -t 1 -p 80 --policy=fifo -m -q -i PERIOD -l N -h 20000 -a CPU`; "
               "issue 5's alternating baseline: the sim is not running then), and **beside** each replay, during "
               "it, on the executive's CPU at FIFO %d, above the executive (`cyclictest -t 1 -p %d --policy=fifo "
               "-m -q -i PERIOD-%d -h 20000 -a CPU`, from %g s after the replay's start until the executive wrote "
               "its latency file, then SIGINT; its interval %d us off the period so that its wake-ups drift "
               "across the executive's tick instead of keeping one phase to it): the machine's limit under the "
               "replay's own load (the sim on the other CPU, the link, LCM). The beside run costs the executive "
               "a few us when their wake-ups meet, and it waits for the executive's syscalls (this kernel "
               "does not preempt a thread in the kernel: PREEMPT_NONE), which biases it a little against "
               "cyclictest." % (
                   em["date"], E["plan"], E["scene"], "made by `%s`" % E["plan_source"] if E.get(
                       "plan_source", "").startswith("build/") else "given by " + E.get("plan_source", "?"),
                   E.get("plan_check", "").split(": valid: ")[-1],
                   simprio, pin, stop,
                   "" if all(r.get("cpu_dma_latency_held") for r in E["rates"].values()) else
                   "; NOT held by the executive in every replay of this run",
                   BESIDE_FIFO_PRIORITY, BESIDE_FIFO_PRIORITY, BESIDE_INTERVAL_OFFSET_US, BESIDE_DELAY_S,
                   BESIDE_INTERVAL_OFFSET_US), ""]
        if B and B.get("measured") == "executive" and B.get("machine", {}).get("date") != em["date"]:
            md += exec_before_after(E, B)
        md += ["**Two peers.** Each rate runs twice: against the real sim (above), and against "
               "`build/bench/servo_peer` (bench/servo_peer.c) in the sim's place: the ARM and GRIPPER nodes of "
               "the same protocol and codec as ideal servos (the feedback of SYNC n is the setpoint of tick n, the "
               "gripper moves at the sim's motor rates and a closing move ends STALLED), which sleeps in ppoll "
               "and answers each SYNC at once, so it costs nearly nothing. Why: on this 2-CPU machine the sim's "
               "physics beside the executive raises the latency of the executive's CPU by itself (cyclictest "
               "alone on CPU 1 with the whole replay on CPU 0: p99 178-191 us; bench/EXEC_LATENCY.md, finding 2), "
               "and cyclictest after each replay runs without it; on hardware the servos are other computers. "
               "With servo_peer the executive's loop, its CAN link and its LCM I/O are the same; only the load "
               "of the physics is gone, so the alternating baseline compares like with like. The servo peer is "
               "a bench fixture: the tests and demonstrations of the system use the real sim.", ""]
        peer_runs = [(pl, rate, E[rk][rate]) for pl, rk in (("sim", "rates"), ("servo_peer", "rates_servo"))
                     for rate in sorted(E.get(rk) or {}, key=int)]
        rows = []
        for peer_label, rate, r in peer_runs:
            for who, key, lk in (("executive", "executive", "load_exec"),
                                 ("cyclictest after each replay", "cyclictest", "load_cyclictest"),
                                 ("cyclictest beside each replay (FIFO %d)" % BESIDE_FIFO_PRIORITY,
                                  "cyclictest_beside", "load_cyclictest_beside")):
                st = r.get(key)
                if not st or not st.get("samples"):
                    continue
                rows.append([rate + " Hz", peer_label, who, st["min"], fmt_lat(st, "p50"), fmt_lat(st, "p99"),
                             fmt_lat(st, "p999"), st["max"], st["samples"], st["missed"], st["later_than_period"],
                             "%.1f-%.1f" % (min(r[lk]), max(r[lk])) if r.get(lk) else "-"])
        md.append(md_table(["rate", "peer", "program", "min us", "median us", "p99 us", "p99.9 us", "max us",
                            "wake-ups", "missed deadlines", "later than 1 period", "load"], rows))
        md += ["Missed deadlines: the executive counts ticks whose work ended after the next deadline (run.c's "
               "rule, the schedule then restarts from now); for cyclictest after the replays it is the loops it "
               "skipped after overruns (loops asked - loops measured; beside the replays it runs until stopped: "
               "-). Load: 1-minute load average before each replay / each cyclictest run (2 cores).", ""]
        rr = []
        for peer_label, rate, r in peer_runs:
            al = r.get("alloc") or {}
            states = {}
            for i in r.get("replays", []):
                states[i.get("final_state") or "?"] = states.get(i.get("final_state") or "?", 0) + 1
            pr_ = r.get("ratio_p99_pairs") or []
            rr.append([rate + " Hz", peer_label, r.get("ratio_p99"),
                       "%s (%d pairs, %s-%s)" % (fmt(r["ratio_p99_pair_median"]), len(pr_), fmt(min(pr_)), fmt(max(pr_)))
                       if pr_ else "-", r.get("ratio_max"), r.get("ratio_p99_beside"),
                       r.get("ratio_max_beside"),
                       "-" if r.get("allocations") is None else "%d (frees %d)" % (r["allocations"], r["frees"]),
                       "%s / %s / %s" % tuple((al.get(k) or {}).get("allocs", "-") for k in (
                           "before_first_sleep", "after_last_sleep", "other_threads_after_first_sleep")),
                       ", ".join("%d %s" % (n, st) for st, n in sorted(states.items())),
                       "yes" if r["rt_active"] else "NO"])
        md.append(md_table(["rate", "peer", "p99 ratio exec/cyclictest after", "median of the pairs' p99 ratios "
                            "(range)", "max ratio after", "p99 ratio beside",
                            "max ratio beside", "heap allocations in the loop",
                            "set-up / exit / other threads", "replays", "SCHED_FIFO + mlockall"], rr))
        bad = ["%s Hz replay %d against the %s: %s (largest wake-up latency of that replay %s us)" % (
            rate, i + 1, pl, info.get("fault") or ("%s%s" % (info.get("final_state") or "no final state",
                                                       ": " + info["error"] if info.get("error") else "")),
            fmt(info.get("wake_latency_max_us")))
            for pl, rate, r in peer_runs for i, info in enumerate(r.get("replays", []))
            if info.get("final_state") != "DONE" and not E.get("stop_after_s")]
        if bad:
            md += ["Replays that did not end DONE (their ticks are in the figures above): " + "; ".join(bad) + ".",
                   ""]
        md += ["Heap allocations: `build/bench/alloc_count.so` (bench/alloc_count.c) preloaded into the executive "
               "only (`LD_PRELOAD`) interposes malloc, calloc, realloc, free, posix_memalign, aligned_alloc, "
               "memalign, valloc, pvalloc and clock_nanosleep; a call by the thread that sleeps, between the "
               "return of one of its sleeps and its next sleep, is in the loop. Calls before the first sleep "
               "(set-up), after the last sleep (the last tick and the exit path) and on threads that never "
               "sleep are counted apart (the column beside it; the other thread is liblcm's receive thread, which "
               "exists only with LCM and runs at SCHED_FIFO 79, below the loop, on the loop's CPU too). Positive "
               "control: tests/bench runs "
               "build/bench/alloc_probe, which allocates inside its own clock_nanosleep loop, and checks the "
               "counts against its parameters.%s" % (" " + E["alloc_note"] if E.get("alloc_note") else ""), ""]
        tr = []
        for peer_label, rate, r in peer_runs:
            for kind in EXEC_KINDS:
                c = r.get("compute_in_loop", {}).get(kind)
                if c:
                    tr.append([rate + " Hz", peer_label, kind, c["n"], c["mean_us"], c["p50_us"], c["p99_us"],
                               c["max_us"]])
            tw = r.get("tick_work") or {}
            if tw.get("n"):
                tr.append([rate + " Hz", peer_label, "whole tick (any kind)", tw["n"], tw["mean_us"], "-", "-",
                           tw["max_us"]])
        md.append(md_table(["rate", "peer", "segment kind", "ticks", "mean us", "median us", "p99 us", "max us"], tr))
        md += ["Per-tick compute time in the real loop: from the wake-up to the end of the send (CAN feedback "
               "drained, LCM polled, node checks, exec_core_tick, setpoints + SYNC written), by the kind of "
               "segment the tick started in (idle: not RUNNING, e.g. waiting for the nodes at start-up or the "
               "hold after the end, or a pick/place event); 0.1 us bins. The whole tick adds heartbeat, flight "
               "recorder, EXEC_STATUS and UR5E_JOINT_STATE publishing. Without I/O (exec_core_tick alone) and "
               "instruction counts:", ""]
        tk = []
        for kind in ("joint", "line"):
            t = E["ticks"].get(kind, {})
            tk.append([kind, t.get("native_p50_us"), t.get("native_mean_us"), t.get("native_p99_us"),
                       t.get("instructions_per_tick"), t.get("callgrind_ticks"), t.get("load")])
        md.append(md_table(["segment", "compute us median (no sleep, no I/O)", "mean", "p99",
                            "instructions / tick (callgrind)", "ticks collected", "load"], tk))
        md += ["`build/bench/exec_bench ticks %s` (bench/exec_bench.c): exec_core_tick() alone on a simulated arm "
               "(tests/executive/test_util.h), no sleeping; instructions: `valgrind --tool=callgrind "
               "--collect-atstart=no` with CALLGRIND_TOGGLE_COLLECT around exec_core_tick() of ticks in that "
               "segment kind only; total Ir / ticks. Earlier versions of this section measured "
               "exec_bench's bus-less copy of the loop; its figures stay in bench/data/before/exec.json and are "
               "not comparable with the real executive's." % E.get("tick_plan", ""), ""]
        # Where the compute goes, and what the kernel charges for the link.
        pr = []
        for peer_label, rate, r in peer_runs:
            for ph in EXEC_PHASES:
                c = (r.get("phases_in_loop") or {}).get(ph)
                if c:
                    pr.append([rate + " Hz", peer_label, ph, c["n"], c["mean_us"], c["p50_us"], c["p99_us"],
                               c["max_us"]])
        if pr:
            md.append(md_table(["rate", "peer", "phase", "ticks", "mean us", "median us", "p99 us", "max us"], pr))
            md += ["Where each tick's work goes (`--latency-out` phase_us, every tick, 0.1 us bins): *can_rx* the CAN "
                   "link drained (every queued frame read and decoded, the last read finds it empty), *lcm_rx* the "
                   "LCM notify pipe polled, *core* exec_core_tick (the setpoint and the limit layer, no I/O), "
                   "*can_tx* ARM_SP_A/B/C + GRIP_SP + SYNC written, *telemetry* EXEC_STATUS (every 10 ms) and "
                   "UR5E_JOINT_STATE (every tick) published. The compute time above is can_rx + lcm_rx + the node "
                   "checks + core + can_tx.", ""]
        lc = E.get("link_cost") or {}
        if lc.get("peer_waits_in_ppoll"):
            lr = []
            for peer, pname in (("peer_waits_in_ppoll", "waits in ppoll (as the sim)"),
                                ("peer_waits_in_ppoll_pm_qos", "waits in ppoll, the loop holds cpu_dma_latency = 0 "
                                                               "(as the executive)"),
                                ("peer_never_waits", "never waits on the socket")):
                if peer not in lc:
                    continue
                for way, wname in (("per_frame_syscalls", "one syscall per frame (as the executive)"),
                                   ("batched_mmsg", "recvmmsg + sendmmsg")):
                    w = lc[peer][way]
                    lr.append([pname, lc[peer].get("pm_qos_target_us"), wname, w["ticks"],
                               w["frames_received_per_tick"], w["receive_us"]["p50"], w["receive_us"]["p99"],
                               w["send_5_frames_us"]["p50"], w["send_5_frames_us"]["p99"]])
            md.append(md_table(["peer", "PM QoS target us", "syscalls", "ticks", "frames in / tick",
                                "receive median us", "receive p99 us", "send 5 frames median us", "send p99 us"], lr))
            md += ["The link's cost in the kernel, `%s` (bench/link_cost.c, load %s, SCHED_FIFO %s): a 1 kHz loop "
                   "like the executive's over the same kind of socketpair drains the feedback and writes 5 frames "
                   "per tick; the peer on the other CPU answers every SYNC with 4 frames, either waiting for them "
                   "in ppoll (as the sim does: the first frame of each send wakes it on the other CPU; once with "
                   "no PM QoS request of the loop, once with the loop holding cpu_dma_latency = 0 as the executive "
                   "does: the idle CPU then polls and is cheaper to wake) or never waiting on the socket (it drains "
                   "every 200 us: the sends wake nobody); the two ways of moving frames alternate every 100 "
                   "ticks. *PM QoS target*: the kernel's aggregate cpu_dma_latency as each run started (2000000000: "
                   "no request anywhere). A bare syscall (getppid) costs %s us and a clock read %s us here, so "
                   "batching the ~12 syscalls of a tick could save about 1 us; what the send costs is the "
                   "wake-up of the peer on the other CPU.%s" % (
                       lc.get("cmd"), lc.get("load"), "yes" if lc.get("sched_fifo") else "no",
                       fmt(lc.get("syscall_getppid_us")), fmt(lc.get("clock_gettime_us")),
                       " (%s.)" % lc["rerun_note"] if lc.get("rerun_note") else ""), ""]
        elif lc.get("error"):
            md += ["bench/link_cost: %s." % lc["error"], ""]
        md += ["![executive latency](exec_latency.png)", "",
               "What causes what (measured with perf sched/timer traces, per-tick phase timestamps and paired "
               "replays while the executive was changed; dated, with the load): bench/EXEC_LATENCY.md.", ""]
        r1s = (E.get("rates_servo") or {}).get("1000", {})
        if r1s.get("ratio_p99") is not None:
            table.append(("real executive p99 / cyclictest p99 at 1 kHz, against servo_peer (no physics on the "
                          "machine)", "%.2f (%s / %s us)%s" % (
                              r1s["ratio_p99"], fmt_lat(r1s["executive"], "p99"), fmt_lat(r1s["cyclictest"], "p99"),
                              "; pairs' median %.2f" % r1s["ratio_p99_pair_median"]
                              if r1s.get("ratio_p99_pair_median") is not None else ""),
                          "<= 1.5", r1s["ratio_p99"] <= TARGETS["exec_p99_ratio"]))
        r1 = E["rates"].get("1000", {})
        if r1.get("ratio_p99") is not None:
            table.append(("real executive p99 / cyclictest p99 at 1 kHz, against the sim", "%.2f (%s / %s us)%s" % (
                r1["ratio_p99"], fmt_lat(r1["executive"], "p99"), fmt_lat(r1["cyclictest"], "p99"),
                "; pairs' median %.2f" % r1["ratio_p99_pair_median"] if r1.get("ratio_p99_pair_median") is not None
                else ""), "<= 1.5", r1["ratio_p99"] <= TARGETS["exec_p99_ratio"]))
        if r1.get("ratio_p99_beside") is not None:
            table.append(("real executive p99 / cyclictest p99 beside the sim replays at 1 kHz", "%.2f (%s / %s us)" % (
                r1["ratio_p99_beside"], fmt_lat(r1["executive"], "p99"), fmt_lat(r1["cyclictest_beside"], "p99")),
                "<= 1.5", r1["ratio_p99_beside"] <= TARGETS["exec_p99_ratio"]))
        al = [r.get("allocations") for _, _, r in peer_runs]
        if al and all(a is not None for a in al):
            table.append(("heap allocations in the real executive's loop (alloc_count.so)", str(sum(al)), "0",
                          sum(al) == 0))
        else:
            table.append(("heap allocations in the real executive's loop (alloc_count.so)", "not measured", "0",
                          "not measured"))
    for kind in ("joint", "line"):
        t = E["ticks"].get(kind, {})
        if t.get("native_p50_us") is not None:
            table.append(("tick compute, %s segment (median / p99)" % kind, "%.1f / %.1f us" % (
                t["native_p50_us"], t["native_p99_us"]), "<= 20 us",
                t["native_p99_us"] <= TARGETS["tick_compute_us"]))
        if t.get("instructions_per_tick") is not None:
            table.append(("tick instructions, %s segment" % kind, "%.0f" % t["instructions_per_tick"],
                          "<= 50000", t["instructions_per_tick"] <= TARGETS["tick_instructions"]))
    if E.get("measured") == "executive":
        core = (E["rates"].get("1000", {}).get("phases_in_loop") or {}).get("core")
        if core:
            ok = isinstance(core["p99_us"], (int, float)) and core["p99_us"] <= TARGETS["tick_compute_us"]
            table.append(("exec_core_tick in the real 1 kHz loop, every kind (median / p99)", "%s / %s us" % (
                fmt(core["p50_us"]), fmt(core["p99_us"])), "<= 20 us", ok))
        # The whole tick's work up to the send, for reference: not the compute target, which is what
        # callgrind counts (user-space computation); this adds the kernel's socket work per frame.
        for peer_label, rkey in (("the sim", "rates"), ("servo_peer", "rates_servo")):
            r1 = (E.get(rkey) or {}).get("1000", {}).get("compute_in_loop", {})
            for kind in ("joint", "line"):
                c = r1.get(kind)
                if c:
                    table.append(("(reference) wake-up to end of send in the real 1 kHz loop, with the kernel's "
                                  "CAN/LCM I/O, %s, against %s (median / p99)" % (kind, peer_label),
                                  "%s / %s us" % (fmt(c["p50_us"]), fmt(c["p99_us"])),
                                  "- (I/O, not compute)", "-"))
    return md, table


def report_md(cfg, sections, before_map, before_dates):
    m = machine_info()
    P = sections.get("planner")
    E = sections.get("exec")
    S = sections.get("sim")
    X = sections.get("e2e")
    md = ["# Benchmarks (issue 5)", "",
          "Written by `make bench%s` (bench/bench.py); every number below comes from the run whose "
          "machine and date are given in its section. Nothing here is asserted by `make test`." %
          (" BENCH_QUICK=1" if cfg.quick else ""), ""]
    md += ["## Machine", "",
           "Report written %s (git %s). **Load average** (1, 5, 15 min) at the end: %s. The machine is a "
           "shared 2-core VM; every figure below carries the 1-minute load average measured just before it." %
           (m["date"], m["git"], m["load"]), "", "```"] + m["lscpu"] + ["kernel: " + m["kernel"],
                                                                        "memory: " + m["memtotal"], "```", ""]
    progs = {}
    for k in ("planner", "exec", "sim", "e2e"):
        for n, v in ((sections.get(k) or {}).get("programs") or {}).items():
            progs.setdefault(v, []).append(k)
    if progs:
        md += ["Programs measured (copied to build/bench/work/bin at the start of each run, so that a rebuild "
               "during the run cannot swap them): " + "; ".join("%s [%s]" % (v, ", ".join(ks))
                                                                for v, ks in sorted(progs.items())) + ".", ""]
    if cfg.quick:
        md += ["**QUICK MODE** (`BENCH_QUICK=1`): fewer seeds and shorter durations than issue 5 asks; these "
               "figures are for developing the harness, not for judging the targets.", ""]
    table = []   # (what, value, target, met)
    # ---------------- planner
    md += ["## 1. Planner", ""]
    if not P:
        md += ["Not run in this invocation (no data in bench/data/planner.json).", ""]
    elif P.get("skipped"):
        md += ["Skipped: %s" % P["skipped"], ""]
    else:
        rows = planner_summary(P)
        pm = P["machine"]
        md += ["Run %s, %d formation(s) x %d seed(s) (%s) x {paper, baseline}, time limit %g s per run, one "
               "process per run, algorithms alternating per seed; %.0f s in all; load %s at the end. Times are "
               "the planner's own (wall clock, single-threaded) for solved runs; CPU = user + sys of the "
               "process." % (pm["date"], len(P["formations"]), len(P["seeds"]),
                             ",".join(map(str, P["seeds"])) if len(P["seeds"]) < 8 else
                             "%d..%d" % (P["seeds"][0], P["seeds"][-1]), P["time_limit_s"], P["total_s"],
                             pm["load"]), ""]
        hdr = ["formation", "algorithm", "solved", "timeout/abort/crash", "median s", "p90 s", "max s", "CPU med s", "node checks",
               "edge checks", "NN queries", "tree nodes", "roots created", "reconnected", "re-grasps",
               "path rad before", "after", "load"]
        md.append(md_table(hdr, [[r["formation"], r["algorithm"], "%d/%d" % (r["solved"], r["runs"]), r["fail_kinds"],
                                  r["t_median"], r["t_p90"], r["t_max"], r["cpu_median"], r["node_checks"],
                                  r["edge_checks"], r["nn"], r["tree"], r["roots_created"],
                                  r["roots_reconnected"], r["regrasps"], r["len_before"], r["len_after"],
                                  r["load"]] for r in rows]))
        md += ["Timeout = the planner gave up at the time limit; abort = it stopped earlier with a reason (e.g. "
               "no grasp could be reached); crash = killed by a signal. "
               "Counter columns are medians over the solved runs (read from the planner's `--stats-json`); "
               "re-grasps come from the task layer and are counted for every run. *path rad before*: the joint "
               "paths the algorithm returned before the final shortcutting; for the paper algorithm (since commit "
               "23620b9) Find_Path already returns a shortened, checked path, not the raw tree path.", ""]
        fails = [(r["formation"], r["algorithm"], f) for r in rows for f in r["failures"]]
        if fails:
            md += ["Failures (up to three distinct messages per row):", ""]
            md += ["- %s %s: `%s`" % f for f in fails]
            md.append("")
        shares = [r for r in rows if r["time_share"]]
        if shares:
            md += ["**Where the time goes** (the planner's `--stats-json`: steady_clock accumulators around the "
                   "calls, planner/profile.hpp; median share of the run's wall time over the solved runs). "
                   "The categories partition the run: *collision* = configuration and edge checks (link poses, "
                   "broad and narrow phase) outside shortcutting; *IK* = analytic IK, DLS line stepping, Jacobian "
                   "conditioning; *NN* = nearest-neighbour queries and NN structure updates; *shortcut* = path "
                   "shortcutting including its own collision checks; *task* = the task layer before planning "
                   "(grasp sets, orientation graph, sequence); *rest* = tree bookkeeping, sampling, steering, "
                   "output. *collision, all* adds the checks inside shortcutting (timed separately).", ""]
            md.append(md_table(["formation", "algorithm", "collision", "IK", "NN", "shortcut", "task", "rest",
                                "collision, all"],
                               [[r["formation"], r["algorithm"]] +
                                ["%.1f %%" % (100.0 * r["time_share"][k]) for k in SHARE_KEYS + ("collision_all",)]
                                for r in shares]))
            md.append("")
        else:
            md += ["**Time shares: no run reported them** (the planner binary predates `--stats-json`?).", ""]
        ab = os.path.join(cfg.out, "data", "planner_ab.md")
        if os.path.exists(ab):
            md += ["### Before / after the paper algorithm's optimisation (interleaved A/B)", "",
                   "From `bench/planner_ab.py` (not rerun by `make bench`; its own date and load below). "
                   "*before* = the paper algorithm as it was (commit 8f56846), *after* = commit 32c3b3a: Find_Path "
                   "checks the path that will be used, the association's rotation limit, the line precheck "
                   "before the path check, goal-bias targets without planned lines (planner/README.md), "
                   "*after_nostats* = the same binary without `--stats-json` (the overhead of the time "
                   "accounting), *baseline* = RRTConnect per stage (its plans are byte-identical before and "
                   "after).", ""]
            with open(ab) as f:
                md += [f.read().rstrip("\n"), ""]
        md += ["![planner box plot](planner_time_boxplot.png)", ""]
        oc = P.get("ompl_check", {})
        md += ["OMPL benchmark logs (one per formation, both algorithms as two planners; the text format of "
               "`ompl::tools::Benchmark::saveResultsToFile`, status enum taken from the installed OMPL %s): %s. "
               "Read back with OMPL's own `ompl_benchmark_statistics -d %s`: %s." % (
                   "1.5", ", ".join("`%s`" % v for v in sorted(P.get("ompl_logs", {}).values())),
                   oc.get("db", "?"), "OK, runs read per planner %s" % oc.get("runs_read") if oc.get("ok")
                   else "NOT OK: %s" % oc.get("why")), "",
               "To browse: `ompl_benchmark_statistics -d planner.db bench/data/ompl/*.log` and load "
               "planner.db into Planner Arena (plannerarena.org or `plannerarena` locally).", ""]
        md += ["### Paper, Table 2 (for scale only)", "",
               "Planning time [s] of three trials per formation in the paper, on a **1.8 GHz Core i7, 16 GB "
               "RAM: a different CPU** from the one above, and the paper's formations are its own (Figures 9-11), "
               "not necessarily our scenes/formationN.yaml.", ""]
        md.append(md_table(["paper formation", "trial 1", "trial 2", "trial 3", "mean"],
                           [[k] + v + [PAPER_MEANS[k]] for k, v in PAPER_TABLE2.items()]))
        for r in rows:
            if r["algorithm"] == "paper":
                table.append(("planner median, %s (paper alg.)" % r["formation"],
                              "%s s (%d/%d solved)" % (fmt(r["t_median"]), r["solved"], r["runs"])
                              if r["t_median"] is not None else "no solved run",
                              "<= 1 s", r["t_median"] is not None and r["t_median"] <= 1.0))
        for form in P["formations"]:
            a = [r for r in rows if r["formation"] == form]
            pa = next((r for r in a if r["algorithm"] == "paper"), None)
            ba = next((r for r in a if r["algorithm"] == "baseline"), None)
            if pa and ba:
                ok = (pa["t_median"] is not None and (ba["t_median"] is None or pa["t_median"] <= ba["t_median"])
                      and pa["success"] >= ba["success"])
                table.append(("paper vs baseline, %s" % form, "%s / %s s, solved %d/%d vs %d/%d" % (
                    fmt(pa["t_median"]), fmt(ba["t_median"]), pa["solved"], pa["runs"], ba["solved"], ba["runs"]),
                    "paper <= baseline", ok))
    # ---------------- executive
    md += ["## 2. Executive loop", ""]
    if not E:
        md += ["Not run in this invocation.", ""]
    elif E.get("skipped"):
        md += ["Skipped: %s" % E["skipped"], ""]
    else:
        md_e, rows_e = exec_report(E, getattr(cfg, "exec_before", None))
        md += md_e
        table += rows_e
    # ---------------- sim
    md += ["## 3. Simulation", ""]
    if not S:
        md += ["Not run in this invocation.", ""]
    else:
        sm = S["machine"]
        md += ["Run %s, full scene `%s` (arm, gripper, table, seven pieces), physics at 1 kHz, %g simulated s per "
               "phase. Real-time factor = simulated s / wall s (CPU-time factor beside it: the machine is shared)."
               % (sm["date"], S["scene"], S["seconds"]), ""]
        rows = []
        sp = S.get("sim_program_idle", {})
        if "real_time_factor" in sp:
            rows.append(["sim program, --no-can, idle", sp["real_time_factor"], sp["physics_real_time_factor"],
                         sp["physics_cpu_real_time_factor"], "-", sp["load"]])
        elif sp:
            rows.append(["sim program, --no-can, idle", "error: " + sp.get("error", "?")[:80], "-", "-", "-", "-"])
        w = S.get("world", {})
        if "phases" in w:
            for ph, label in (("idle", "World, idle (arm at home)"),
                              ("grasp", "World, holding %s by friction, arm swinging%s" % (
                                  w["held_piece"], "" if w["held_after"] else " (PIECE DROPPED)"))):
                p = w["phases"][ph]
                rows.append([label, p["real_time_factor"], "-", p["cpu_real_time_factor"],
                             p["contacts_per_step"], w["load"]])
        elif w:
            rows.append(["World bench", "error: " + w.get("error", "?")[:80], "-", "-", "-", "-"])
        md.append(md_table(["what", "real-time factor", "physics only", "CPU-time factor", "contacts / step",
                            "load"], rows))
        lv = S.get("lockstep_vm")
        if lv:
            md += ["Lockstep over vcan **in the VM** (qemu TCG software emulation: sim and executive run emulated; "
                   "this kernel has no CAN): `%s`, executive stopped after at most %s s -> %s after %s ticks in %s s: "
                   "**%s ticks/s** (executive process wall time, including its start-up; VM boot excluded); the "
                   "sim's own physics real-time factor inside the VM: %s. Native vcan: not available on this "
                   "kernel. Load %s." % (
                       lv.get("cmd"), lv.get("cap_s"), lv.get("final_state", "?"), lv.get("ticks", "?"),
                       fmt(lv.get("exec_wall_s")), fmt(lv.get("ticks_per_s")),
                       fmt((lv.get("sim_report") or {}).get("physics_real_time_factor")), lv.get("load")), ""]
            if lv.get("final_state") != "DONE" and "stopped by signal" not in " ".join(lv.get("hil_err", [])):
                md += ["The lockstep run ended early: `%s`" % " / ".join(lv.get("hil_err") or lv.get("log_tail", [])),
                       ""]
        for key, label in (("sim_program_idle", "sim idle"),):
            v = S.get(key, {}).get("real_time_factor")
            if v is not None:
                table.append(("sim real-time factor, full scene, idle", "x%.1f" % v, ">= x10", v >= 10))
        if "phases" in w:
            v = w["phases"]["grasp"]["real_time_factor"]
            table.append(("sim real-time factor, full scene, grasp contact", "x%.1f" % v, ">= x10",
                          v >= 10 and w["held_after"]))
    # ---------------- e2e
    md += ["## 4. End to end", ""]
    X = normalize_e2e(X)
    if not X:
        md += ["Not run in this invocation.", ""]
    else:
        N = X.get("native")
        V = X.get("vm")
        md += ["### Native: socketpair link between the two programs (no vcan on this host; not a CAN bus)", ""]
        if not N:
            md += ["Not measured in this run (the native replay did not exist yet).", ""]
        else:
            md += ["Run %s: `build/bin/planner` (paper algorithm, seed %s, time limit %g s), then "
                   "`tools/dev/replay_local.py SCENE PLAN`: the real `build/bin/sim` and `build/bin/executive` "
                   "(the snapshots of this run) natively, in lockstep at 500 Hz, joined by a SOCK_SEQPACKET "
                   "socketpair (`--can fd:N`) **in place of a CAN bus**: no vcan exists on this kernel, so nothing "
                   "else hears the link and there is no bus timing; this is not the HIL test. *replay s* is the "
                   "wall time of replay_local.py (both programs' start-up, the lockstep run and the sim's settle "
                   "at the end); *total* = plan + replay. Result: the executive's final state, then the sim's "
                   "report.json checked by `tests/hil/check_report.py` (every piece within 2 mm / 2 deg of its "
                   "goal, zero unplanned contacts, no frame lost or rejected). *Longest wait for a tick*: the "
                   "executive's maximum wake latency; heartbeats are paced by wall time in lockstep too "
                   "(msgs/CAN_PROTOCOL.md), so a stall of either program past 350 ms on this shared machine faults "
                   "the replay (a stalled executive: the arm node holds and sends EMCY 0x8130, heartbeat loss)." % (
                       N["machine"]["date"], cfg.seeds[0], cfg.time_limit), ""]
            rows = []
            for form, r in N["formations"].items():
                n = r.get("replay") or {}
                if r.get("plan_rc") != 0:
                    res = r.get("why", "")[:120]
                elif n.get("error"):
                    res = "error: " + n["error"][:120]
                else:
                    res = "%s (exit %s / sim %s)%s" % (
                        "capped after %s s" % n.get("cap_s") if n.get("capped") else n.get("final_state", "-"),
                        n.get("executive_rc", "-"), n.get("sim_rc", "-"),
                        ": " + n["fault"].replace("FAULT: ", "", 1)[:120] if n.get("fault") else "")
                err = ("%s mm (%s) / %s deg" % (fmt(n["max_position_error_mm"]), n.get("max_position_piece"),
                                                fmt(n.get("max_orientation_error_deg")))
                       if n.get("max_position_error_mm") is not None else "-")
                chk = ("-" if n.get("check_rc") is None else "pass" if n["check_rc"] == 0 else
                       "**fail**: " + "; ".join(n.get("check_failures") or ["exit %d" % n["check_rc"]])[:160])
                rows.append([form, r.get("plan_s"), r.get("replay_s"), r.get("total_s"), res, n.get("ticks"),
                             n.get("wake_latency_max_ms"), err, n.get("unplanned_contacts"), chk,
                             "%s s, x%s" % (fmt(n.get("sim_time_s")), fmt(n.get("real_time_factor")))
                             if n.get("sim_time_s") is not None else "-", r.get("load")])
            md.append(md_table(["formation", "plan s", "replay s", "total s", "executive result", "ticks",
                                "longest wait for a tick ms", "max piece error (worst piece) / max angle", "unplanned contacts",
                                "check_report (2 mm / 2 deg)", "sim time, real-time factor", "load"], rows))
        md += ["### In the VM: vcan0 under qemu TCG (software emulation)", ""]
        if not V or V.get("skipped"):
            md += ["Not measured: %s." % ((V or {}).get("skipped") or "no VM run recorded"), ""]
        else:
            xm = V["machine"]
            if V.get("kept_from_previous_run"):
                md += ["**Not rerun in this invocation** (`BENCH_E2E_VM=0`): the table below is the VM run of "
                       "**%s** (git %s), kept from bench/data/e2e.json. Its plans came from that day's planner "
                       "with the same command; they may differ from the plans replayed natively above." % (
                           xm["date"], xm.get("git", "?")), ""]
            md += ["Run %s: `build/bin/planner` (paper algorithm, seed %s) then the lockstep replay through "
                   "`tools/vm/hil.sh` (sim + executive on vcan0 in the VM; VM boot alone: %s s)%s." % (
                       xm["date"], cfg.seeds[0], fmt(V.get("vm_boot_s")),
                       "; the same plan files as the native replay" if V.get("kept_from_previous_run") is False
                       else ""), ""]
            rows = []
            for form, r in V["formations"].items():
                rp = r.get("replay", {})
                why = ""
                if rp.get("capped"):
                    why = "stopped after %s s of replay (cap) at tick %s" % (rp.get("cap_s"), rp.get("ticks"))
                elif r.get("plan_rc") == 0 and rp.get("final_state") != "DONE":
                    why = next((l.split("executive: ", 2)[-1] for l in rp.get("hil_err", []) if "FAULT" in l), "")
                boot = V.get("vm_boot_s")
                if rp.get("capped") and rp.get("ticks") and rp.get("exec_wall_s"):
                    why += " (%.0f ticks/s)" % (rp["ticks"] / rp["exec_wall_s"])
                rows.append([form, r.get("plan_s"), r.get("replay_s"),
                             r.get("total_s"), (r["total_s"] - boot) if r.get("total_s") is not None and boot
                             else None,
                             ("capped: " + why if rp.get("capped") else
                              rp.get("final_state", "-") + (": " + why.replace("FAULT: ", "", 1)[:140] if why else ""))
                             if r.get("plan_rc") == 0
                             else r.get("why", "")[:120], r.get("load")])
            md.append(md_table(["formation", "plan s", "replay s (incl. VM boot)", "total s", "total - VM boot s",
                                "replay result", "load"], rows))
        md += ["Over vcan natively (the target's setting): **unmeasured here**, this kernel has no CAN. The native "
               "figures above use the same programs and the same lockstep protocol, with a socketpair for the "
               "bus.", ""]
        for form, r in ((N or {}).get("formations") or {}).items():
            n = r.get("replay") or {}
            if r.get("ok"):
                val = "%s s (plan %s + replay %s s; DONE, max error %s mm)" % (
                    fmt(r["total_s"]), fmt(r["plan_s"]), fmt(r["replay_s"]), fmt(n.get("max_position_error_mm")))
            else:
                val = "not done: " + (r.get("why") or n.get("error") or n.get("fault") or
                                      "; ".join(n.get("check_failures") or []) or
                                      n.get("final_state", "replay failed"))[:70]
            met = bool(r.get("ok")) and r.get("total_s", 1e9) <= TARGETS["e2e_s"]
            table.append(("end to end, %s (%s; vcan-native unmeasured here)" % (form, NATIVE_LINK), val,
                          "<= 30 s natively", "yes, over the socketpair" if met else False))
        if not N:
            for form in (V or {}).get("formations") or {}:
                table.append(("end to end, %s (%s; vcan-native unmeasured here)" % (form, NATIVE_LINK),
                              "not measured natively (VM replay only in that run)", "<= 30 s natively",
                              "not measured"))
    # ---------------- targets
    md += ["## 5. Targets", "", "Targets of issue 5 against the figures above (the load average is beside each "
           "figure in its section). *Before* = the first full run of each section recorded in bench/data/before/ "
           "(%s); *after* = this run. Until the owners profile, optimise and re-run `make bench`, both columns "
           "come from the harness's first runs and are the same where the section has been run once." % (
               ", ".join("%s %s" % (k, v) for k, v in sorted(before_dates.items())) or "none recorded yet"), ""]
    md.append(md_table(["figure", "before", "after (this run)", "target", "met (after)"],
                       [[a, before_map.get(a, "-"), b, c, d if isinstance(d, str) else "yes" if d else "**no**"]
                        for a, b, c, d in table]))
    md += ["## Reproduce", "", "```",
           "make bench                      # full: 5 formations x 20 seeds x 2, 60 s at 500 Hz and 1 kHz, ...",
           "make bench BENCH_QUICK=1        # quick",
           "make bench BENCH_ONLY=exec      # one section (planner, exec, sim, e2e); RESULTS.md keeps the others",
           "make bench BENCH_ONLY=exec BENCH_EXEC_CHUNK_S=0   # section 2 with whole replays instead of 10 s chunks",
           "# single pieces:",
           "build/bin/planner scenes/formation1.yaml -o /tmp/p.wpf --seed 1 --time-limit %g --algorithm paper"
           % cfg.time_limit,
           "build/bin/planner scenes/formation3.yaml -o /tmp/f3.wpf --seed 1",
           "python3 tools/dev/replay_local.py scenes/formation3.yaml /tmp/f3.wpf --realtime --rate 1000 --lcm-netns "
           "--exec-cpu 1 --sim-cpu 0 --sim-fifo 70 --out /tmp/rt --exec-arg=--latency-out "
           "--exec-arg=/tmp/rt/latency.json --exec-env LD_PRELOAD=$PWD/build/bench/alloc_count.so "
           "--exec-env ALLOC_COUNT_OUT=/tmp/rt/alloc.json",
           "python3 tools/dev/replay_local.py scenes/formation3.yaml /tmp/f3.wpf --realtime --rate 1000 --lcm-netns "
           "--exec-cpu 1 --sim-cpu 0 --sim-fifo 70 --stop-after 10 --peer build/bench/servo_peer --out /tmp/sp "
           "--exec-arg=--latency-out --exec-arg=/tmp/sp/latency.json   # against servo_peer, one 10 s chunk",
           "cyclictest -t 1 -p 80 --policy=fifo -m -q -i 1000 -l 50000 -h 20000 -a 1",
           "cyclictest -t 1 -p 90 --policy=fifo -m -q -i 997 -h 20000 -a 1   # beside a replay, stopped by SIGINT",
           "build/bench/link_cost --ticks 4000 --loop-cpu 1 --peer-cpu 0",
           "valgrind --tool=callgrind --collect-atstart=no build/bench/exec_bench ticks %s --kind line --count 2000"
           % os.path.relpath(cfg.exec_plan, REPO),
           "build/bin/sim scenes/formation5.yaml --no-can --duration 10 --report /tmp/r.json",
           "build/bench/sim_bench scenes/formation5.yaml --seconds 10",
           "SCENE=scenes/formation1.yaml PLAN=tests/wpf/good/one_piece.wpf HIL_LCM_LOG=0 bash tools/vm/hil.sh",
           "make bench BENCH_ONLY=e2e BENCH_E2E_VM=0   # end to end natively only; the VM table is kept",
           "python3 tools/dev/replay_local.py scenes/formation1.yaml /tmp/p.wpf --out /tmp/replay   # native, socketpair",
           "python3 tests/hil/check_report.py /tmp/replay/report.json formation1",
           "```", "", "Raw data: bench/data/*.json (per run), bench/data/ompl/*.log.", ""]
    return md, table


# -------------------------------------------------------------------- main
def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", default=os.environ.get("BENCH_QUICK", "") not in ("", "0"))
    ap.add_argument("--only", default=os.environ.get("BENCH_ONLY", "") or "planner,exec,sim,e2e")
    ap.add_argument("--out", default=os.environ.get("BENCH_OUT"))
    ap.add_argument("--build", default=os.path.join(REPO, os.environ.get("BUILD", "build")))
    ap.add_argument("--report-only", action="store_true", help="rewrite RESULTS.md and plots from OUT/data")
    cfg = ap.parse_args()
    q = cfg.quick
    env = os.environ.get
    cfg.formations = (env("BENCH_FORMATIONS") or ("formation1 formation3" if q else
                                                  "formation1 formation2 formation3 formation4 formation5")).split()
    ns = int(env("BENCH_SEEDS") or (2 if q else 20))
    cfg.seeds = list(range(1, ns + 1))
    cfg.time_limit = float(env("BENCH_TIME_LIMIT") or (5 if q else 10))
    cfg.exec_seconds = float(env("BENCH_EXEC_SECONDS") or (4 if q else 60))
    # The loop: real-time replays of a formation plan (planned here, --seed 1) by
    # the real executive against the real sim (and against servo_peer) until
    # BENCH_EXEC_SECONDS of ticks, each followed by cyclictest for as many
    # loops. Each replay is stopped (SIGINT to the executive) after
    # BENCH_EXEC_STOP_AFTER s: quick runs just after BENCH_EXEC_SECONDS, full
    # runs after a chunk (below).
    cfg.exec_scene = os.path.abspath(env("BENCH_EXEC_SCENE") or os.path.join(REPO, "scenes", "formation3.yaml"))
    cfg.exec_loop_plan = os.path.abspath(env("BENCH_EXEC_LOOP_PLAN")) if env("BENCH_EXEC_LOOP_PLAN") else None
    # Full runs alternate in chunks of BENCH_EXEC_CHUNK_S (default 10 s; 0: whole
    # replays of the plan): on this shared machine a cyclictest window's p99
    # drifts by x3 within minutes, and with whole replays (~48 s at 1 kHz)
    # the executive and its baseline sample different minutes.
    chunk = float(env("BENCH_EXEC_CHUNK_S") or 10) if not q else 0
    cfg.exec_stop_after = float(env("BENCH_EXEC_STOP_AFTER") or (cfg.exec_seconds + 1.5 if q else chunk))
    cfg.exec_max_replays = int(env("BENCH_EXEC_MAX_REPLAYS") or (
        math.ceil(cfg.exec_seconds / max(cfg.exec_stop_after - 1.0, 1.0)) + 2 if cfg.exec_stop_after else 6))
    cfg.exec_replay_cap_s = int(env("BENCH_EXEC_REPLAY_CAP_S") or 600)
    # The executive and cyclictest on one CPU, the sim on another, the sim at
    # SCHED_FIFO below the executive (BENCH_EXEC_CPU=none: no pinning; BENCH_SIM_FIFO=0: the sim at SCHED_OTHER).
    ncpu = os.cpu_count() or 1
    ec = env("BENCH_EXEC_CPU") or ("1" if ncpu >= 2 else "none")
    cfg.exec_cpu = None if ec == "none" else int(ec)
    cfg.sim_cpu = None if cfg.exec_cpu is None else (0 if cfg.exec_cpu != 0 else 1)
    cfg.sim_fifo = int(env("BENCH_SIM_FIFO") or 70)
    cfg.sim_seconds = float(env("BENCH_SIM_SECONDS") or (1 if q else 10))
    cfg.tick_count = int(env("BENCH_TICKS") or (2000 if q else 20000))
    cfg.callgrind_ticks = int(env("BENCH_CALLGRIND_TICKS") or (200 if q else 2000))
    cfg.link_ticks = int(env("BENCH_LINK_TICKS") or (400 if q else 4000))
    cfg.exec_plan = os.path.abspath(env("BENCH_EXEC_PLAN") or os.path.join(REPO, "tests", "wpf", "good",
                                                                              "one_piece.wpf"))
    cfg.vm = (env("BENCH_VM") or "1") != "0"
    cfg.lockstep_cap_s = int(env("BENCH_LOCKSTEP_CAP_S") or (20 if q else 60))
    # An end-to-end replay longer than this is stopped (the target is 30 s in all).
    cfg.e2e_cap_s = int(env("BENCH_E2E_CAP_S") or (60 if q else 300))
    # BENCH_E2E_VM=0: the end-to-end section replays natively only and keeps the
    # VM table of the previous run (its replays cost up to 5 x 300 s of CPU).
    cfg.e2e_vm = cfg.vm and (env("BENCH_E2E_VM") or "1") != "0"
    # A native replay (seconds) longer than this is stopped.
    cfg.e2e_native_cap_s = int(env("BENCH_E2E_NATIVE_CAP_S") or 300)
    # Quick runs never overwrite bench/RESULTS.md: they go to build/bench/quick unless told otherwise.
    cfg.out = os.path.abspath(cfg.out or (os.path.join(cfg.build, "bench", "quick") if q else
                                          os.path.join(REPO, "bench")))
    cfg.build = os.path.abspath(cfg.build)
    cfg.work = os.path.abspath(env("BENCH_WORK") or os.path.join(cfg.build, "bench", "work"))
    os.makedirs(cfg.work, exist_ok=True)
    snapshot_programs(cfg)
    # Section 2's before on the real executive: the first full run that measured it (the
    # section's generic before, data/before/exec.json, is from exec_bench's bus-less loop).
    only = [s.strip() for s in cfg.only.replace(" ", ",").split(",") if s.strip()]
    cfg.exec_before = load_json(cfg.out, os.path.join("before", "exec_real.json"))
    if cfg.exec_before is None and not q and not cfg.report_only and "exec" in only:
        prev = load_json(cfg.out, "exec.json")
        if prev and prev.get("measured") == "executive" and not prev.get("stop_after_s"):
            save_json(cfg.out, os.path.join("before", "exec_real.json"), prev)
            cfg.exec_before = prev
    bad = [s for s in only if s not in ("planner", "exec", "sim", "e2e")]
    if bad:
        print("bench: error: BENCH_ONLY/--only: unknown section(s) %s (planner, exec, sim, e2e)" % bad,
              file=sys.stderr)
        return 2
    log("quick=%s sections=%s formations=%s seeds=%d time limit %g s; load %s" % (
        q, only, cfg.formations, ns, cfg.time_limit, loadavg()))
    names = {"planner": "planner.json", "exec": "exec.json", "sim": "sim.json", "e2e": "e2e.json"}
    sections = {}
    def stamp(d):
        if isinstance(d, dict) and not d.get("skipped"):
            d["programs"] = cfg.bin_info
        return d
    if not cfg.report_only:
        if "planner" in only:
            sections["planner"] = stamp(bench_planner(cfg))
            save_json(cfg.out, names["planner"], sections["planner"])
        if "exec" in only:
            sections["exec"] = stamp(bench_exec(cfg))
            save_json(cfg.out, names["exec"], sections["exec"])
        if "sim" in only:
            sections["sim"] = stamp(bench_sim(cfg))
            save_json(cfg.out, names["sim"], sections["sim"])
        if "e2e" in only:
            sections["e2e"] = stamp(bench_e2e(cfg))
            save_json(cfg.out, names["e2e"], sections["e2e"])
    # The first full (not quick) run of a section is kept as its "before".
    before = {}
    for k, n in names.items():
        b = load_json(cfg.out, os.path.join("before", n))
        if k == "exec" and cfg.exec_before is not None:
            b = cfg.exec_before   # the real executive's first run, not exec_bench's loop
        if b is None and k in sections and not q and not sections[k].get("skipped"):
            save_json(cfg.out, os.path.join("before", n), sections[k])
            b = sections[k]
        if b is not None:
            before[k] = b
    for k, n in names.items():
        if k not in sections:
            d = load_json(cfg.out, n)
            if d is not None:
                sections[k] = d
    if sections.get("planner") and not sections["planner"].get("skipped"):
        plot_planner(cfg, sections["planner"])
    if sections.get("exec") and not sections["exec"].get("skipped"):
        plot_exec(cfg, sections["exec"])
    report(cfg, sections, before)
    return 0


if __name__ == "__main__":
    sys.exit(main())

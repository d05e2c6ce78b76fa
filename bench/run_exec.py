"""bench section 2: the real executive's loop replaying a plan in real time
against the sim and servo_peer, cyclictest after and beside each replay,
heap calls in the loop, tick compute and instructions (exec_bench), the
link's kernel cost, the latency plot."""
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys

from benchlib import REPO, log, machine_info, run, run_with_beside, write_with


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
           "--out", rout, "--no-verify", "--exec-arg=--realtime-priority", "--exec-arg=try", "--exec-arg=--latency-out",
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


def merge_latency_file(lj, info, ex, ex_hist, comp, phases):
    """One replay's --latency-out file into its info and the rate's running
    figures (ex, the wake-up histogram, compute and phase histograms).
    Returns its wake-ups."""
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
    return ticks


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
        ticks = merge_latency_file(lj, info, ex, ex_hist, comp, phases) if lj else 0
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
    write_with(path, lambda tmp: fig.savefig(tmp, dpi=110))
    plt.close(fig)
    return os.path.relpath(path, REPO)

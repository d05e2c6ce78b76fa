#!/usr/bin/env python3
"""Smoke test of bench/bench.py (make bench): one formation, one seed, tiny
durations, no VM (end to end: one native replay over a socketpair, seconds),
into a scratch directory. Prints TAP lines; asserts no
timing, only that every stage produced well-formed, self-consistent output."""
import argparse
import json
import math
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(REPO, "bench"))
import bench  # noqa: E402
import run_exec  # noqa: E402

sys.path.insert(0, os.path.join(REPO, "tests"))
import taplib  # noqa: E402
from taplib import check  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(REPO, "build"))
    a = ap.parse_args()
    build = os.path.abspath(a.build)
    scratch = tempfile.mkdtemp(prefix="bench-smoke-", dir=os.path.join(build))
    out = os.path.join(scratch, "out")
    try:
        run_all(build, scratch, out)
    finally:
        if taplib.failures == 0:
            shutil.rmtree(scratch, ignore_errors=True)
        else:
            print("# scratch kept: %s" % scratch)
    return 1 if taplib.failures else 0


def parser_unit():
    # A --stats-json object as planner/main.cpp writes it, with distinct numbers.
    stats = {"scene": "formation9", "algorithm": "paper", "seed": 1, "status": "planned", "failure": "",
             "time_s": 0.512, "task_s": 0.021, "stages": 3, "stages_done": 3, "regrasps": 1, "segments": 17,
             "tree_created": 411, "tree_main": 300, "roots_created": 5, "roots_reconnected": 4, "roots_left": 1,
             "dropped": 2, "node_checks": 3081, "edge_checks": 12345, "edges": 99, "shortcut_edge_checks": 55,
             "shortcut_removed": 7, "prefilter_checks": 66, "broad": 8888, "narrow": 777, "nn": 650,
             "grasp_attempts": 8, "place_attempts": 6, "len_before": 12.34, "len_after": 5.67,
             "time_by_category_s": {"rest": 0.05, "collision": 0.2, "ik": 0.1, "nn": 0.01, "shortcut": 0.09,
                                    "task": 0.05},
             "time_share": {"rest": 0.1, "collision": 0.4, "ik": 0.2, "nn": 0.02, "shortcut": 0.18, "task": 0.1},
             "accounted_s": 0.5, "collision_in_shortcut_s": 0.08}
    r = bench.parse_planner({"rc": 0, "err": "planner: formation9: 4 pieces, 3 stages (1 re-grasps), x\n",
                             "wall_s": 0.6, "cpu_s": 0.5, "maxrss_mb": 10, "load_before": [1, 1, 1],
                             "load_after": [1, 1, 1]}, stats)
    want = {"time_s": 0.512, "node_checks": 3081, "edge_checks": 12345, "nn": 650, "tree_created": 411,
            "roots_created": 5, "roots_reconnected": 4, "regrasps": 1, "len_before": 12.34, "len_after": 5.67,
            "shortcut_edge_checks": 55, "narrow": 777, "solved": True, "share_ik": 0.2}
    bad = {k: (r.get(k), v) for k, v in want.items() if r.get(k) != v}
    check(not bad, "planner stats parser: every counter taken from its key", str(bad))
    # (0.2 + 0.08) / 0.5, computed here independently of the parser.
    check(abs(r["time_share"]["collision_all"] - 0.56) < 1e-12,
          "planner stats parser: whole collision share adds the checks inside shortcutting",
          str(r["time_share"]))
    r = bench.parse_planner({"rc": 0, "err": "", "wall_s": 0.6, "cpu_s": 0.5, "maxrss_mb": 10,
                             "load_before": [1, 1, 1], "load_after": [1, 1, 1]}, None)
    check(not r["solved"], "planner parser: exit 0 without its stats JSON is not counted as solved", str(r))
    r = bench.parse_planner({"rc": -11, "err": "planner: stage 1/3 piece L pose 0->1: tree 9, forest roots 1, "
                                               "checks 30, 0.1 s\n", "wall_s": 0.2, "cpu_s": 0.1, "maxrss_mb": 1,
                             "load_before": [1, 1, 1], "load_after": [1, 1, 1]}, None)
    check(r["status"] == "Crash" and not r["solved"] and r["stages_done"] == 1,
          "planner parser: a run killed by a signal is a crash, not a solution", str(r))
    # cyclictest -h 3 output in its print_hist() layout: "# Total:" sums the
    # bins only, so 7 loops with 2 past the last bin print Total 5, Overflows 2.
    out = ("# Histogram\n000000 000000\n000001 000004\n000002 000001\n# Total: 000000005\n"
           "# Min Latencies: 00001\n# Avg Latencies: 00002\n# Max Latencies: 00009\n"
           "# Histogram Overflows: 00002\n")
    c = run_exec.parse_cyclictest(out)
    check(c["hist"] == {1: 4, 2: 1} and c["overflows"] == 2 and c["cycles"] == sum(c["hist"].values()) + 2,
          "cyclictest parser: the loops run are the bins' total plus the overflows", str(c))


def check_latency_json(j, name, rate):
    """A real-time --latency-out file: counts add up, percentiles in order."""
    w = j.get("wake_latency_us")
    if not check(j.get("mode") == "realtime" and isinstance(w, dict) and isinstance(j.get("feedback_wait_us"), str),
                 "%s: real-time file with the wake-up latency (feedback wait: not measured)" % name, str(j)[:300]):
        return
    check(abs(j["rate_hz"] - rate) < 1e-9 and abs(j["period_us"] - 1e6 / rate) < 1e-6,
          "%s: rate and period as run" % name, "%s %s" % (j["rate_hz"], j["period_us"]))
    hn = sum(c for _, c in w["hist"])
    check(w["n"] > 0 and hn + w["overflow"] == w["n"], "%s: latency bins + overflow = samples" % name,
          "%d + %d vs %d" % (hn, w["overflow"], w["n"]))
    check(w["n"] + j["sleeps_interrupted"] == j["wakeups"], "%s: samples + interrupted sleeps = wake-ups" % name,
          "%d + %d vs %d" % (w["n"], j["sleeps_interrupted"], j["wakeups"]))
    check(w["min"] <= w["p50"] <= w["p99"] <= w["p999"] <= w["max"] and w["min"] <= w["mean"] <= w["max"],
          "%s: latency min <= p50 <= p99 <= p99.9 <= max, mean within" % name, str({k: w[k] for k in (
              "min", "p50", "p99", "p999", "max", "mean")}))
    # The same percentile from the bins, computed here: the lower edge of the bin holding sample ceil(q n).
    for q, key in ((0.5, "p50"), (0.99, "p99")):
        need, acc, edge = max(1, math.ceil(q * w["n"])), 0, None
        for b, c in sorted(w["hist"]):
            acc += c
            if acc >= need:
                edge = b
                break
        want = min(max(edge, w["min"]), w["max"]) if edge is not None else None
        check(want is not None and abs(want - w[key]) < 1e-3, "%s: %s equals the one computed from the bins" % (
            name, key), "%s vs %s" % (w[key], want))
    comp = j["compute_us"]
    cn = sum(comp[k]["n"] for k in ("joint", "line", "grip", "idle"))
    check(cn == j["wakeups"] and j["tick_work_us"]["n"] == j["wakeups"],
          "%s: one compute sample per tick, by segment kind (joint/line/grip/idle)" % name,
          "%d, %d vs %d" % (cn, j["tick_work_us"]["n"], j["wakeups"]))
    bad = []
    for k in ("joint", "line", "grip", "idle"):
        c = comp[k]
        if c["n"] == 0:
            continue
        if sum(x for _, x in c["hist"]) + c["overflow"] != c["n"] or not (
                c["min"] <= c["p50"] <= c["p99"] <= c["max"]):
            bad.append(k)
    check(not bad, "%s: compute histograms add up and are ordered" % name, str(bad))
    # Where the work goes: every phase timed on every tick, and (each phase a sub-interval of its tick's
    # compute or, for telemetry, of the rest of its work) the means add up within the totals.
    ph = j.get("phase_us") or {}
    names = ("can_rx", "lcm_rx", "core", "can_tx", "telemetry")
    if check(set(ph) == set(names) and set(j.get("phase_what") or {}) == set(names),
             "%s: phase_us has can_rx, lcm_rx, core, can_tx, telemetry, each described" % name, str(list(ph))):
        bad = [k for k in names if ph[k]["n"] != j["tick_work_us"]["n"] or
               sum(x for _, x in ph[k]["hist"]) + ph[k]["overflow"] != ph[k]["n"] or
               not (ph[k]["min"] <= ph[k]["p50"] <= ph[k]["p99"] <= ph[k]["max"])]
        check(not bad, "%s: one sample per tick in every phase, bins add up, ordered" % name, str(bad))
        comp_mean = sum(comp[k]["mean"] * comp[k]["n"] for k in ("joint", "line", "grip", "idle") if comp[k]["n"]) / cn
        in_compute = sum(ph[k]["mean"] for k in ("can_rx", "lcm_rx", "core", "can_tx"))
        check(in_compute <= comp_mean + 1e-3 and in_compute + ph["telemetry"]["mean"] <= j["tick_work_us"]["mean"] + 1e-3,
              "%s: phase means within the compute mean (can_rx..can_tx) and the tick's work (+ telemetry)" % name,
              "%.3f vs %.3f; %.3f vs %.3f" % (in_compute, comp_mean, in_compute + ph["telemetry"]["mean"],
                                              j["tick_work_us"]["mean"]))
    # The one-piece plan starts with a joint segment (a short replay may stop before its first line).
    check(comp["joint"]["n"] > 0 and comp["idle"]["n"] > 0,
          "%s: joint-segment and idle ticks (start-up, hold) measured apart" % name,
          "%d joint, %d idle" % (comp["joint"]["n"], comp["idle"]["n"]))


def alloc_probe_control(build, scratch):
    """alloc_count.so's positive control: heap calls inside alloc_probe's own
    clock_nanosleep loop, expected counts from its parameters (alloc_probe.c)."""
    shim = os.path.join(build, "bench", "alloc_count.so")
    probe = os.path.join(build, "bench", "alloc_probe")
    outp = os.path.join(scratch, "probe_alloc.json")
    ticks, rounds, thread_allocs = 6, 3, 4
    env = dict(os.environ, LD_PRELOAD=shim, ALLOC_COUNT_OUT=outp)
    res = subprocess.run([probe, str(ticks), str(rounds), str(thread_allocs)], env=env, capture_output=True,
                         text=True, timeout=60)
    if not check(res.returncode == 0 and os.path.exists(outp), "alloc_count.so: alloc_probe ran and the counts "
                 "were written", "exit %d: %s" % (res.returncode, res.stderr[-300:])):
        return
    j = json.load(open(outp))
    # Rounds after the last sleep are the exit path: (ticks - 1) rounds of 5 allocation calls and 4 frees.
    want = {"allocs": (ticks - 1) * rounds * 5, "frees": (ticks - 1) * rounds * 4}
    check(j["in_ticks"] == want, "alloc_count.so counts every heap call between two sleeps (malloc, calloc, "
          "realloc, posix_memalign, aligned_alloc, free)", "%s vs %s" % (j["in_ticks"], want))
    check(j["sleeps"] == ticks and j["sleeping_threads"] == 1, "alloc_count.so counts the sleeps",
          "%s sleeps, %s threads" % (j["sleeps"], j["sleeping_threads"]))
    check(j["other_threads_after_first_sleep"] == {"allocs": thread_allocs, "frees": thread_allocs},
          "alloc_count.so counts a thread that never sleeps apart", str(j["other_threads_after_first_sleep"]))
    check(j["after_last_sleep"]["allocs"] >= rounds * 5 + 2 and j["before_first_sleep"]["allocs"] >= 1,
          "alloc_count.so: the last tick and the exit path, and the set-up, are not in the loop's count", str(j))
    # No sleep at all: nothing is in the loop.
    res = subprocess.run([probe, "1", "0", "0"], env=env, capture_output=True, text=True, timeout=60)
    j = json.load(open(outp)) if os.path.exists(outp) else {}
    check(res.returncode == 0 and j.get("in_ticks") == {"allocs": 0, "frees": 0},
          "alloc_count.so: a loop without heap calls counts 0", str(j))


def latency_out_lockstep(build, scratch):
    """--latency-out in lockstep: the feedback wait instead of the wake-up latency, labelled."""
    rout = os.path.join(scratch, "lockstep")
    lat = os.path.join(rout, "latency.json")
    env = dict(os.environ, BUILD=build)
    res = subprocess.run([sys.executable, os.path.join(REPO, "tools", "dev", "replay_local.py"),
                          os.path.join(REPO, "scenes", "formation1.yaml"),
                          os.path.join(REPO, "tests", "wpf", "good", "one_piece.wpf"), "--out", rout, "--no-verify",
                          "--exec-arg=--latency-out", "--exec-arg=" + lat], env=env, capture_output=True, text=True,
                         timeout=300)
    if not check(res.returncode == 0 and os.path.exists(lat), "lockstep replay with --latency-out: DONE, file written",
                 "exit %d: %s" % (res.returncode, (res.stdout + res.stderr)[-300:])):
        return
    j = json.load(open(lat))
    fw = j.get("feedback_wait_us")
    check(j["mode"] == "lockstep" and isinstance(j.get("wake_latency_us"), str) and
          j["wake_latency_us"].startswith("not measured") and isinstance(fw, dict) and
          "feedback" in j.get("feedback_wait_what", ""),
          "lockstep file: feedback wait labelled, wake-up latency 'not measured'", str(j)[:300])
    if isinstance(fw, dict):
        check(fw["n"] > 0 and sum(c for _, c in fw["hist"]) + fw["overflow"] == fw["n"] and
              fw["min"] <= fw["p50"] <= fw["p99"] <= fw["max"] and j["final_state"] == "DONE" and
              j["wakeups"] == 0 and j["missed_deadlines"] == 0,
              "lockstep file: feedback-wait histogram adds up, DONE, no clock wake-ups", str(fw)[:300])


def latency_out_bad_path(build, scratch):
    """A --latency-out path that cannot be created fails at start-up (exit 1), naming it."""
    bad = os.path.join(scratch, "no-such-dir", "lat.json")
    res = subprocess.run([os.path.join(build, "bin", "executive"), "--can", "fd:1000",
                          os.path.join(REPO, "tests", "wpf", "good", "one_piece.wpf"), "--no-lcm",
                          "--realtime-priority", "off", "--latency-out", bad], capture_output=True, text=True,
                         timeout=60)
    check(res.returncode == 1 and "--latency-out" in res.stderr and bad in res.stderr and
          "fd:1000" not in res.stderr and not os.path.exists(bad),
          "executive --latency-out into a missing directory: exit 1 at start-up, the path named",
          "exit %d: %s" % (res.returncode, res.stderr[-300:]))


def exec_bench_load(exe):
    """exec_bench load: the load-time preparation timed, and its bound on --count refused."""
    plan = os.path.join(REPO, "tests", "wpf", "good", "one_piece.wpf")
    r = subprocess.run([exe, "load", plan, "--count", "3"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        j = json.loads(r.stdout)
    except ValueError:
        j = {}
    check(r.returncode == 0 and j.get("runs") == 3 and j.get("segments", 0) > 0 and
          0 < j["param_min_ms"] <= j["param_median_ms"] <= j["param_max_ms"] and
          0 < j["init_min_ms"] <= j["init_median_ms"] <= j["init_max_ms"],
          "exec_bench load timed exec_core_init and traj_plan_time 3 times each", r.stdout + r.stderr[-200:])
    r = subprocess.run([exe, "load", plan, "--count", "1001"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(r.returncode == 2 and "at most" in r.stderr, "exec_bench load refuses more runs than it keeps", r.stderr)


def run_all(build, scratch, out):
    parser_unit()
    env = dict(os.environ)
    env.update({"BENCH_OUT": out, "BENCH_QUICK": "1", "BENCH_FORMATIONS": "formation3", "BENCH_SEEDS": "1",
                "BENCH_TIME_LIMIT": "2", "BENCH_EXEC_SECONDS": "0.5",
                "BENCH_EXEC_SCENE": "scenes/formation1.yaml", "BENCH_EXEC_LOOP_PLAN": "tests/wpf/good/one_piece.wpf",
                "BENCH_SIM_SECONDS": "0.2", "BENCH_TICKS": "200", "BENCH_CALLGRIND_TICKS": "20", "BENCH_VM": "0",
                "BENCH_ONLY": "planner,exec,sim,e2e", "BENCH_WORK": os.path.join(scratch, "work"), "BUILD": os.path.relpath(build, REPO)})
    res = subprocess.run([sys.executable, os.path.join(REPO, "bench", "bench.py")], env=env, cwd=REPO,
                         capture_output=True, text=True, timeout=600)
    if not check(res.returncode == 0, "bench.py runs (exit 0)", "exit %d: %s" % (res.returncode, res.stderr[-800:])):
        return
    md_path = os.path.join(out, "RESULTS.md")
    md = open(md_path).read() if os.path.exists(md_path) else ""
    heads = ["## Machine", "## 1. Planner", "## 2. Executive loop", "## 3. Simulation", "## 4. End to end",
             "## 5. Robustness", "## 6. Targets", "## Reproduce", "Table 2", "load"]
    missing = [h for h in heads if h not in md]
    check(md and not missing, "RESULTS.md written with every section", "missing %s" % missing)
    check("| figure | before | after (this run) | target | met (after) |" in md and "figure" in res.stdout,
          "targets table in RESULTS.md and on stdout")

    # --- planner
    P = json.load(open(os.path.join(out, "data", "planner.json")))
    runs = P["runs"]
    check(len(runs) == 2 and {r["algorithm"] for r in runs} == {"paper", "baseline"},
          "planner: one run per algorithm", "%d runs" % len(runs))
    unparsed = [r["cmd"] for r in runs if r["rc"] == 0 and "node_checks" not in r]
    check(not unparsed, "planner: the --stats-json of every successful run was read", str(unparsed))
    for r in runs:
        if not r["solved"]:
            continue
        ts = r.get("time_share") or {}
        tot = sum(ts.get(k, 0.0) for k in bench.SHARE_KEYS)
        check(abs(tot - 1.0) < 0.01, "planner %s: time shares of the categories add up to 1" % r["algorithm"],
              str(ts))
        acc = r.get("accounted_s", 0.0)
        check(acc >= r["time_s"] - 1e-3, "planner %s: accounted time covers the planning time" % r["algorithm"],
              "%s vs %s" % (acc, r["time_s"]))
    oc = P.get("ompl_check", {})
    if shutil.which("ompl_benchmark_statistics"):
        check(oc.get("ok") and oc.get("runs_read") == {"geometric_AssemblyPlanner": 1, "geometric_BaselinePlanner": 1},
              "OMPL benchmark log read back by ompl_benchmark_statistics: 1 run per planner", str(oc))
        db = os.path.join(REPO, oc.get("db", "")) if oc.get("db") else None
        if db and os.path.exists(db):
            con = sqlite3.connect(db)
            cols = [c[1] for c in con.execute("PRAGMA table_info(runs)")]
            times = [t for (t,) in con.execute("SELECT time FROM runs")]
            con.close()
            want = {"time", "solved", "status", "collision_checks_node", "collision_checks_edge",
                    "nearest_neighbour_queries", "graph_states", "forest_roots_created", "forest_roots_reconnected",
                    "regrasps", "solution_length", "simplified_solution_length"}
            check(want <= set(cols), "OMPL database has the planner's properties as columns",
                  "missing %s" % (want - set(cols)))
            mine = sorted(round(r["time_s"], 6) for r in runs)
            check(sorted(round(t, 6) for t in times) == mine, "OMPL database times equal the runs' times",
                  "%s vs %s" % (times, mine))
    else:
        print("ok - OMPL log check # SKIP ompl_benchmark_statistics not installed (make deps: ompl-demos)")
    check(os.path.exists(os.path.join(out, "planner_time_boxplot.png")) and
          open(os.path.join(out, "planner_time_boxplot.png"), "rb").read(8) == b"\x89PNG\r\n\x1a\n",
          "planner box plot is a PNG")

    # --- executive: the real executive's loop (quick: each replay stopped by SIGINT after 2 s)
    E = json.load(open(os.path.join(out, "data", "exec.json")))
    check(E.get("measured") == "executive", "exec: the real executive was measured", str(E.get("skipped", ""))[:300])
    exe = os.path.join(build, "bin", "executive")
    asan_exec = bench.built_with_asan(exe)
    # Each rate against both peers: the real sim ("rates") and build/bench/servo_peer ("rates_servo").
    for rate, key, who in [(rt, k, w) for rt in ("500", "1000") for k, w in (("rates", "sim"),
                                                                              ("rates_servo", "servo_peer"))]:
        r = E.get(key, {}).get(rate)
        if not check(r is not None and r.get("replays") and r.get("peer") == who,
                     "exec %s Hz against the %s: at least one real-time replay" % (rate, who)):
            continue
        n_sum = 0
        for i, info in enumerate(r["replays"]):
            lat = os.path.join(REPO, info["out_dir"], "latency.json")
            if not check(os.path.exists(lat),
                         "exec %s Hz %s replay %d: --latency-out file written" % (rate, who, i + 1),
                         info.get("error", "")):
                continue
            j = json.load(open(lat))
            check_latency_json(j, "exec %s Hz %s replay %d" % (rate, who, i + 1), int(rate))
            log = open(os.path.join(REPO, info["out_dir"], "executive.log")).read()
            check(j["final_state"] == "FAULT" and "stopped by signal 2" in log and
                  "final state FAULT" in log,
                  "exec %s Hz %s replay %d: written after the FAULT of the SIGINT that stopped it" % (rate, who, i + 1),
                  "%s; %s" % (j["final_state"], log[-300:]))
            n_sum += j["wake_latency_us"]["n"]
        hist_n = sum(c for _, c in r["hist_exec"]) + r["executive"]["overflow"]
        check(r["executive"]["samples"] == n_sum and hist_n == n_sum,
              "exec %s Hz (%s): merged histogram adds up to the replays' wake-ups" % (rate, who),
              "%d / %d vs %d" % (r["executive"]["samples"], hist_n, n_sum))
        st = r["executive"]
        check(st["min"] is not None and st["min"] <= st["p50"] <= st["p99"] <= st["p999"] <= st["max"],
              "exec %s Hz (%s): merged min <= median <= p99 <= p99.9 <= max" % (rate, who), str(st))
        if asan_exec:
            print("ok - exec %s Hz (%s): heap calls in the loop # SKIP executive built with ASan (SAN=1)" % (rate, who))
        else:
            al = r.get("alloc") or {}
            check(r.get("allocations") == 0 and r.get("frees") == 0,
                  "exec %s Hz (%s): no heap call in the real executive's loop (alloc_count.so)" % (rate, who), str(al))
            check((al.get("before_first_sleep") or {}).get("allocs", 0) > 0,
                  "exec %s Hz (%s): alloc_count.so saw the executive's set-up allocations" % (rate, who), str(al))
        if shutil.which("cyclictest"):
            c = r.get("cyclictest", {})
            cn = sum(n for _, n in r.get("hist_cyclictest", []))
            check(c.get("samples", 0) > 0 and cn + (c.get("overflow") or 0) == c["samples"],
                  "cyclictest %s Hz (%s): histogram parsed and adds up to its cycle count" % (rate, who),
                  "%s + %s vs %s" % (cn, c.get("overflow"), c.get("samples")))
            check(c.get("samples") == n_sum,
                  "cyclictest %s Hz (%s): as many loops as the executive's wake-ups" % (rate, who),
                  "%s vs %s" % (c.get("samples"), n_sum))
            # One p99 ratio per replay and the cyclictest run after it; their median within their range.
            pairs = r.get("ratio_p99_pairs") or []
            check(len(pairs) == len(r["replays"]) and all(
                abs(q - i["p99_us"] / i["cyclictest_after_p99_us"]) < 1e-12 for q, i in zip(pairs, r["replays"])) and
                min(pairs) <= r["ratio_p99_pair_median"] <= max(pairs),
                "exec %s Hz (%s): one p99 ratio per replay and its cyclictest, median among them" % (rate, who),
                "%s / %s" % (pairs, r.get("ratio_p99_pair_median")))
            # Beside each replay: started after it, stopped (SIGINT) when the executive wrote its latency file.
            b = r.get("cyclictest_beside") or {}
            bn = sum(n for _, n in r.get("hist_cyclictest_beside", []))
            check(b.get("samples", 0) > 0 and bn + (b.get("overflow") or 0) == b["samples"] and
                  not r.get("errors_cyclictest_beside") and len(r.get("cmds_cyclictest_beside", [])) ==
                  len(r["replays"]) and all(" -p %d " % bench.BESIDE_FIFO_PRIORITY in c
                                            for c in r["cmds_cyclictest_beside"]),
                  "cyclictest %s Hz (%s) beside each replay: its summary read after SIGINT, histogram adds up" % (
                      rate, who),
                  "%s + %s vs %s; %s" % (bn, b.get("overflow"), b.get("samples"), r.get("errors_cyclictest_beside")))
            # It ran during the replay only: fewer cycles than the replay's wake-ups (it starts later and its
            # interval is the period minus a few us, so at most a few more per second).
            per_us = 1e6 / int(rate)
            check(0 < b.get("samples", 0) <= n_sum * per_us / (per_us - bench.BESIDE_INTERVAL_OFFSET_US) + 1,
                  "cyclictest %s Hz (%s) beside: no more cycles than fit in the replays" % (rate, who),
                  "%s vs %s wake-ups" % (b.get("samples"), n_sum))
    # The link's kernel cost (bench/link_cost): both peers, both ways, every tick answered with 4 frames.
    lc = E.get("link_cost") or {}
    ok = "error" not in lc and all(
        lc.get(peer, {}).get(way, {}).get("ticks", 0) > 0 and
        abs(lc[peer][way]["frames_received_per_tick"] - 4.0) < 0.1 and
        lc[peer][way]["receive_us"]["p50"] <= lc[peer][way]["receive_us"]["p99"] and
        lc[peer][way]["send_5_frames_us"]["p50"] <= lc[peer][way]["send_5_frames_us"]["p99"]
        for peer in ("peer_waits_in_ppoll", "peer_waits_in_ppoll_pm_qos", "peer_never_waits")
        for way in ("per_frame_syscalls", "batched_mmsg"))
    check(ok, "link_cost: the three runs and both ways measured, 4 feedback frames per tick received", str(lc)[:400])
    check(lc.get("peer_waits_in_ppoll_pm_qos", {}).get("pm_qos_target_us") == 0 and
          lc["peer_waits_in_ppoll_pm_qos"].get("loop_holds_pm_qos") == 1,
          "link_cost: the kernel's PM QoS target is 0 while the loop holds its request", str(lc)[:300])
    alloc_probe_control(build, scratch)
    latency_out_lockstep(build, scratch)
    latency_out_bad_path(build, scratch)
    exe = os.path.join(build, "bench", "exec_bench")
    exec_bench_load(exe)
    # callgrind cannot run an ASan binary (SAN=1): its instruction counts are
    # skipped then, everything else is still checked.
    asan = bench.built_with_asan(exe)
    for kind in ("joint", "line"):
        t = E["ticks"][kind]
        if asan:
            print("ok - callgrind counted instructions of %s-segment ticks # SKIP %s is built with ASan (SAN=1); "
                  "callgrind cannot run it" % (kind, os.path.relpath(exe, REPO)))
        elif shutil.which("valgrind"):
            check(t.get("instructions_per_tick", 0) > 0 and t.get("callgrind_ticks") == 20,
                  "callgrind counted instructions of %s-segment ticks" % kind, str(t))
        check(t.get("native_ticks") == 200, "exec_bench ticks ran 200 %s-segment ticks" % kind, str(t))
    if asan:
        print("ok - a line tick (Jacobian controller) costs more instructions than a joint tick # SKIP no callgrind "
              "counts under ASan (SAN=1)")
    else:
        check(E["ticks"]["line"].get("instructions_per_tick", 1) >
              E["ticks"]["joint"].get("instructions_per_tick", 0),
              "a line tick (Jacobian controller) costs more instructions than a joint tick",
              "%s vs %s" % (E["ticks"]["line"].get("instructions_per_tick"),
                            E["ticks"]["joint"].get("instructions_per_tick")))

    # --- sim
    S = json.load(open(os.path.join(out, "data", "sim.json")))
    w = S.get("world", {})
    check("phases" in w and w["phases"]["idle"]["steps"] == 200 and w["phases"]["grasp"]["steps"] == 200,
          "sim_bench: 200 physics steps per phase for 0.2 s at 1 kHz", str(w)[:300])
    check(w.get("held_before") and w.get("held_after") and w["phases"]["grasp"]["contacts_per_step"] > 0,
          "sim_bench: the piece is held by contacts through the grasp phase", str(w)[:300])
    sp = S.get("sim_program_idle", {})
    check(sp.get("steps") == 200 and abs((sp.get("sim_time_s") or 0) - 0.2) < 1e-9,
          "sim --no-can idle run reported 0.2 s of sim time", str(sp))

    # --- end to end: native replay over a socketpair (BENCH_VM=0: no VM replay)
    X = json.load(open(os.path.join(out, "data", "e2e.json")))
    nf = (X.get("native") or {}).get("formations", {})
    check(list(nf) == ["formation3"], "e2e: one native row, formation3", str(list(nf)))
    check((X.get("vm") or {}).get("skipped", "").startswith("BENCH_E2E_VM=0"),
          "e2e: VM replay skipped without earlier VM data, and says so", str(X.get("vm"))[:200])
    r = nf.get("formation3", {})
    n = r.get("replay") or {}
    if check(r.get("plan_rc") == 0, "e2e: formation3 planned", r.get("why", "")):
        rep = os.path.join(REPO, n.get("out_dir", "-"), "report.json")
        if check(os.path.exists(rep), "e2e: the native replay wrote the sim's report.json", n.get("error", "")):
            j = json.load(open(rep))
            # Worst piece and contact count straight from the sim's report, beside the harness's figures.
            worst_mm = max(p["position_error_m"] for p in j["pieces"]) * 1e3 if j["pieces"] else None
            check(worst_mm is not None and abs(n.get("max_position_error_mm", -1) - worst_mm) < 1e-9 and
                  n.get("unplanned_contacts") == j["unplanned_contacts"] and n.get("pieces") == len(j["pieces"]),
                  "e2e: max piece error and unplanned contacts are the sim report's",
                  "%s / %s vs %s / %s" % (n.get("max_position_error_mm"), n.get("unplanned_contacts"), worst_mm,
                                          j["unplanned_contacts"]))
        st = os.path.join(REPO, n.get("out_dir", "-"), "status")
        stat = dict(l.strip().split("=", 1) for l in open(st)) if os.path.exists(st) else {}
        check(stat.get("executive") is not None and int(stat["executive"]) == n.get("executive_rc") and
              int(stat.get("sim", -999)) == n.get("sim_rc"), "e2e: exit codes read from replay_local's status",
              "%s vs %s/%s" % (stat, n.get("executive_rc"), n.get("sim_rc")))
        check(abs(r.get("total_s", -1) - r["plan_s"] - n.get("replay_s", 0)) < 1e-9 and n.get("replay_s", 0) > 0,
              "e2e: total = plan + replay", str({k: r.get(k) for k in ("plan_s", "replay_s", "total_s")}))
        if os.path.exists(rep) and r.get("ok"):
            # A replay counted as done must be one the report shows within the HIL bounds (2 mm / 2 deg).
            check(n.get("final_state") == "DONE" and worst_mm is not None and worst_mm <= 2.0 and j["unplanned_contacts"] == 0 and
                  all(p["orientation_error_deg"] <= 2.0 for p in j["pieces"]),
                  "e2e: a replay counted as done ended DONE with every piece within 2 mm / 2 deg, no unplanned contact",
                  "%s, %s mm, %s contacts" % (n.get("final_state"), worst_mm, j["unplanned_contacts"]))
        print("# e2e formation3 native: %s, replay %.1f s, max error %s mm, %s unplanned contacts, check_report %s" % (
            n.get("final_state"), n.get("replay_s", 0), n.get("max_position_error_mm"), n.get("unplanned_contacts"),
            n.get("check_rc")))
    check("socketpair link between the two programs (no vcan on this host; not a CAN bus)" in md and
          "vcan-native unmeasured here" in md, "e2e: RESULTS.md labels the native rows and the unmeasured vcan figure")


if __name__ == "__main__":
    sys.exit(main())

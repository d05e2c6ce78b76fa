#!/usr/bin/env python3
"""Smoke test of bench/bench.py (make bench): one formation, one seed, tiny
durations, no VM (end to end: one native replay over a socketpair, seconds),
into a scratch directory. Prints TAP lines; asserts no
timing, only that every stage produced well-formed, self-consistent output."""
import argparse
import json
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

failures = 0


def check(cond, name, why=""):
    global failures
    if cond:
        print("ok - " + name)
    else:
        failures += 1
        print("not ok - %s%s" % (name, ": " + why if why else ""))
    sys.stdout.flush()
    return cond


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
        if failures == 0:
            shutil.rmtree(scratch, ignore_errors=True)
        else:
            print("# scratch kept: %s" % scratch)
    return 1 if failures else 0


def built_with_asan(exe):
    """True when exe links the ASan runtime (a SAN=1 build)."""
    try:
        res = subprocess.run(["ldd", exe], capture_output=True, text=True, timeout=30)
    except OSError:
        return False
    return "libasan" in res.stdout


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


def run_all(build, scratch, out):
    parser_unit()
    env = dict(os.environ)
    env.update({"BENCH_OUT": out, "BENCH_QUICK": "1", "BENCH_FORMATIONS": "formation3", "BENCH_SEEDS": "1",
                "BENCH_TIME_LIMIT": "2", "BENCH_EXEC_SECONDS": "0.5", "BENCH_EXEC_CHUNKS": "1",
                "BENCH_SIM_SECONDS": "0.2", "BENCH_TICKS": "200", "BENCH_CALLGRIND_TICKS": "20", "BENCH_VM": "0",
                "BENCH_ONLY": "planner,exec,sim,e2e", "BENCH_WORK": os.path.join(scratch, "work"), "BUILD": os.path.relpath(build, REPO)})
    res = subprocess.run([sys.executable, os.path.join(REPO, "bench", "bench.py")], env=env, cwd=REPO,
                         capture_output=True, text=True, timeout=600)
    if not check(res.returncode == 0, "bench.py runs (exit 0)", "exit %d: %s" % (res.returncode, res.stderr[-800:])):
        return
    md_path = os.path.join(out, "RESULTS.md")
    md = open(md_path).read() if os.path.exists(md_path) else ""
    heads = ["## Machine", "## 1. Planner", "## 2. Executive loop", "## 3. Simulation", "## 4. End to end",
             "## 5. Targets", "## Reproduce", "Table 2", "load"]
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

    # --- executive
    E = json.load(open(os.path.join(out, "data", "exec.json")))
    for rate in ("500", "1000"):
        r = E["rates"][rate]
        hist_n = sum(c for _, c in r["hist_exec"])
        check(r["executive"]["samples"] > 0 and hist_n == r["executive"]["samples"],
              "exec %s Hz: latency histogram adds up to the wake-ups" % rate,
              "%d vs %d" % (hist_n, r["executive"]["samples"]))
        s = r["executive"]
        check(s["min"] is not None and s["min"] <= s["p50"] + 1 and s["p50"] <= s["p99"] <= s["p999"] and
              s["p999"] <= s["max"] + 1, "exec %s Hz: min <= median <= p99 <= p99.9 <= max" % rate, str(s))
        if r["allocations"] >= 0:
            check(r["allocations"] == 0, "exec %s Hz: no heap allocation in the loop" % rate,
                  "%d allocations" % r["allocations"])
        if shutil.which("cyclictest"):
            c = r.get("cyclictest", {})
            cn = sum(n for _, n in r.get("hist_cyclictest", []))
            check(c.get("samples", 0) > 0 and cn + (c.get("overflows") or 0) == c["samples"],
                  "cyclictest %s Hz: histogram parsed and adds up to its cycle count" % rate,
                  "%s + %s vs %s" % (cn, c.get("overflows"), c.get("samples")))
    exe = os.path.join(build, "bench", "exec_bench")
    jp = os.path.join(scratch, "inject.json")
    res = subprocess.run([exe, "loop", os.path.join(REPO, "tests", "wpf", "good", "one_piece.wpf"), "--rate", "1000",
                          "--duration", "0.05", "--json", jp, "--rt", "off", "--inject-alloc"], capture_output=True,
                         text=True, timeout=60)
    if os.path.exists(jp):
        j = json.load(open(jp))
        if j["allocations_in_loop"] < 0:
            print("ok - allocation counter positive control # SKIP built with a sanitizer that owns malloc")
        else:
            check(j["allocations_in_loop"] >= 1, "allocation counter sees a malloc injected into the loop",
                  "counted %d" % j["allocations_in_loop"])
    else:
        check(False, "exec_bench --inject-alloc wrote its JSON", res.stderr[-300:])
    # callgrind cannot run an ASan binary (SAN=1): its instruction counts are
    # skipped then, everything else is still checked.
    asan = built_with_asan(exe)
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

#!/usr/bin/env python3
"""Interleaved A/B timing of planner binaries (issue 5: before/after figures
on a shared, noisy machine): every (formation, seed) runs each variant once,
one right after the other, so that load changes hit all variants alike.

  bench/planner_ab.py NAME=BINARY:ALGORITHM [NAME=BINARY:ALGORITHM ...]
        [--formations formation1,...] [--seeds 1-20] [--time-limit 20] [--json OUT] [--md OUT]
  bench/planner_ab.py --render RUNS.json --md OUT     (table from an earlier --json)

--md writes the table as a Markdown fragment with the date, the load and the
command; bench/bench.py puts bench/data/planner_ab.md into RESULTS.md.

Prints per formation and variant: solved, median / p90 of the planner's own
time (from --stats-json), median counters and time shares. Asserts nothing.
ALGORITHM+nostats runs without --stats-json (its time then comes from the
summary line on stderr): the overhead of the time accounting, same binary.
"""
import argparse
import datetime
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "tools", "pylib"))
from atomic_write import write_atomic  # noqa: E402
SHARES = ("collision", "ik", "nn", "shortcut", "task", "rest")


def seeds_of(text):
    out = []
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-")
            out += list(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    return out


def run_one(binary, algo, scene, seed, limit, tmp):
    plan = os.path.join(tmp, "p.wpf")
    sj = os.path.join(tmp, "s.json")
    for f in (plan, sj):
        if os.path.exists(f):
            os.unlink(f)
    nostats = algo.endswith("+nostats")
    algo = algo.replace("+nostats", "")
    cmd = [binary, scene, "-o", plan, "--seed", str(seed), "--time-limit", str(limit), "--algorithm", algo]
    if not nostats:
        cmd += ["--stats-json", sj]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=limit * 2 + 30)
    st = None
    if os.path.exists(sj):
        with open(sj) as f:
            st = json.load(f)
    elif nostats and p.returncode == 0:
        m = re.search(r"planner: planned \S+ with \S+ in ([\d.]+) s", p.stderr)
        if m:
            st = {"status": "planned", "time_s": float(m.group(1))}
    return {"rc": p.returncode, "stats": st, "load": os.getloadavg()[0]}


def pct(v, q):
    if not v:
        return None
    v = sorted(v)
    return v[min(len(v) - 1, int(round(q * (len(v) - 1))))]


def emit(meta, runs, md_path):
    lines = ["| formation | variant | solved | median s | p90 s | node checks | edge checks | shortcut edge checks | "
             "path rad after | " + " | ".join(SHARES) + " | load |",
             "|---" * (10 + len(SHARES)) + "|"]
    for form in meta["formations"]:
        for name in meta["variants"]:
            rs = [r for r in runs if r["formation"] == form and r["variant"] == name]
            ok = [r["stats"] for r in rs if r["rc"] == 0 and r["stats"] and r["stats"]["status"] == "planned"]
            t = [s["time_s"] for s in ok]

            def med(k):
                v = [s[k] for s in ok if k in s]
                return "%.0f" % statistics.median(v) if v else "-"

            def med1(k):
                v = [s[k] for s in ok if k in s]
                return "%.1f" % statistics.median(v) if v else "-"
            sh = ["%.1f %%" % (100 * statistics.median(s["time_share"][k] for s in ok))
                  if ok and "time_share" in ok[0] else "-" for k in SHARES]
            lines.append("| %s | %s | %d/%d | %s | %s | %s | %s | %s | %s | %s | %.2f |" % (
                form, name, len(ok), len(rs), "%.3f" % statistics.median(t) if t else "-",
                "%.3f" % pct(t, 0.9) if t else "-", med("node_checks"), med("edge_checks"),
                med("shortcut_edge_checks"), med1("len_after"), " | ".join(sh),
                statistics.mean(r["load"] for r in rs)))
    print("\n".join(lines))
    if md_path:
        took = ("%.0f s in all, " % (meta["t1"] - meta["t0"])) if meta["t1"] > meta["t0"] else ""
        head = ["Run %s (%sload at the end %s), `%s`: every (formation, seed) ran each variant "
                "once, one right after the other. Times are the planner's own wall time (median, p90) over the "
                "solved runs; counters and time shares are medians; load = mean 1-minute load average before "
                "each run." % (meta["date"], took, [round(x, 2) for x in meta["load_end"]],
                               meta["cmd"]), ""]
        write_atomic(md_path, "\n".join(head + lines) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("variants", nargs="*", help="NAME=BINARY:ALGORITHM")
    ap.add_argument("--render", help="only render the table of an earlier --json")
    ap.add_argument("--md", help="also write the table as a Markdown fragment here")
    ap.add_argument("--formations", default="formation1,formation2,formation3,formation4,formation5")
    ap.add_argument("--seeds", default="1-20")
    ap.add_argument("--time-limit", type=float, default=20.0)
    ap.add_argument("--json", help="write every run here")
    a = ap.parse_args()
    if a.render:
        with open(a.render) as f:
            d = json.load(f)
        if isinstance(d, list):  # a bare run list: what the runs themselves say
            names = []
            for r in d:
                if r["variant"] not in names:
                    names.append(r["variant"])
            mt = os.path.getmtime(a.render)
            d = {"runs": d, "meta": {"date": datetime.datetime.fromtimestamp(mt, datetime.timezone.utc).strftime(
                "%Y-%m-%d %H:%M:%S UTC"), "cmd": "bench/planner_ab.py %s --seeds %s" % (" ".join(a.variants), a.seeds), "t0": mt, "t1": mt, "load_end": [d[-1]["load"]] if d else [],
                "formations": [f for f in a.formations.split(",") if any(r["formation"] == f for r in d)],
                "variants": names}}
        emit(d["meta"], d["runs"], a.md)
        return 0
    variants = []
    for v in a.variants:
        name, rest = v.split("=", 1)
        binary, algo = rest.rsplit(":", 1)
        variants.append((name, binary, algo))
    runs = []
    t0 = time.time()
    with tempfile.TemporaryDirectory(prefix="planner_ab.") as tmp:
        for form in a.formations.split(","):
            scene = os.path.join(REPO, "scenes", form + ".yaml")
            for seed in seeds_of(a.seeds):
                for name, binary, algo in variants:
                    r = run_one(binary, algo, scene, seed, a.time_limit, tmp)
                    r.update({"formation": form, "seed": seed, "variant": name})
                    runs.append(r)
                    st = r["stats"] or {}
                    print("%s seed %d %s: rc %d %.3f s (load %.2f)" % (form, seed, name, r["rc"],
                                                                       st.get("time_s", float("nan")), r["load"]),
                          file=sys.stderr, flush=True)
    meta = {"date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"),
            "cmd": "bench/planner_ab.py " + " ".join(sys.argv[1:]), "t0": t0, "t1": time.time(),
            "load_end": list(os.getloadavg()), "formations": a.formations.split(","),
            "variants": [v[0] for v in variants]}
    if a.json:
        write_atomic(a.json, json.dumps({"meta": meta, "runs": runs}, indent=1))
    emit(meta, runs, a.md)
    return 0


if __name__ == "__main__":
    sys.exit(main())

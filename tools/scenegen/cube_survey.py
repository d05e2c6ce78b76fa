#!/usr/bin/env python3
"""The Soma cube survey: every distinct solution standing on each of its six
faces, planned (a plan, a certificate of impossibility, or neither), and a
sample of the plans replayed in physics.

    tools/scenegen/cube_survey.py [--sample N] [--seed S] [--time-limit T]
                                  [--replay K] [--out DIR] [--results FILE]

Pair (solution s, face k) is the scene `scenegen.py cube --solution s
--orientation k --seed S*100000+10*s+k` (random yaw, place and starts).
The planner runs with --seed 1: exit 0 planned, 4 certified impossible
(its `impossible:` line kept), anything else unknown. --sample N takes N of
the 1440 pairs drawn with the seeded RNG (default: all). --replay K replays
the first K planned scenes over the native lockstep link
(tools/dev/replay_local.py) and judges them as validate_random.py does
(every piece within 2 mm / 2 deg, no unplanned contact). Output:
DIR/results.json, DIR/summary.md, DIR/runs/NAME/; --results FILE replaces
the section between the cube-survey markers of FILE (bench/RESULTS.md) with
the summary, and the summary is also kept in bench/data/cube_survey.md for
bench/report.py. Exit 0 when every pair ran, 1 on a generator error."""
import argparse
import json
import os
import re
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import geom  # noqa: E402
import scenegen  # noqa: E402
import validate_random as vr  # noqa: E402

REPO = vr.REPO
N_SOLUTIONS = 240
BEGIN, END = "<!-- cube-survey begin -->", "<!-- cube-survey end -->"


def pairs(sample, seed):
    allp = [(s, k) for s in range(1, N_SOLUTIONS + 1) for k in range(len(scenegen.CUBE_DOWN_FACES))]
    if not sample or sample >= len(allp):
        return allp
    rng = geom.Rng(seed * 0x9E3779B1 + 17)
    return sorted(rng.shuffled(allp)[:sample])


def reason_kind(line):
    """A short class of an `impossible:` line."""
    if "no straight way into the goal" in line:
        return "no straight way in"
    if "fits the hand at the goal" in line:
        return "no grasp fits at the goal"
    if "no chain of re-grasps" in line:
        return "no re-grasp chain"
    if "can pick it at its start" in line:
        return "no grasp at the start"
    if "the arm places it at the goal with none" in line:
        return "the arm places no grasp at the goal"
    if "the arm picks it at its start with none" in line:
        return "the arm picks with no grasp at the start"
    return "other"


def one(s, k, a, out):
    name = "cs_%d_%d" % (s, k)
    d = os.path.join(out, "runs", name)
    os.makedirs(d, exist_ok=True)
    rec = {"name": name, "solution": s, "face": scenegen.CUBE_DOWN_NAMES[k], "scene_seed": a.seed * 100000 + 10 * s + k}
    scene, plan, log = os.path.join(d, "scene.yaml"), os.path.join(d, "plan.wpf"), os.path.join(d, "planner.log")
    struct, lowering = scenegen.cube_standing(s, k)
    rec["lowering_order"] = lowering
    scenegen.write_atomic(scene, scenegen.generate("cube", rec["scene_seed"], name=name, solution=s, orientation=k))
    rc, wall = vr.run([a.bin + "/planner", scene, "-o", plan, "--seed", "1", "--time-limit", str(a.time_limit)], log,
                      a.time_limit * 3 + 60)
    text = open(log, errors="replace").read()
    rec["planner_rc"], rec["wall_s"] = rc, round(wall, 3)
    m = re.search(r"^planner: planned .* in ([0-9.]+) s \(task ([0-9.]+) s\)", text, re.M)
    if rc == 0 and m:
        rec.update(cls="planned", plan_s=float(m.group(1)), task_s=float(m.group(2)))
        rec["regrasps"] = int((re.search(r"\((\d+) re-grasps\)", text) or [0, 0])[1])
    elif rc == 4:
        line = next((ln for ln in text.splitlines() if ln.startswith("impossible:")), "")
        rec.update(cls="impossible", why=line, kind=reason_kind(line), plan_s=round(wall, 3))
    else:
        rec.update(cls="unknown", why=vr.last_line(log, r"^planner: ") or "timeout", plan_s=round(wall, 3))
    return rec


def replay(rec, a, out):
    d = os.path.join(out, "runs", rec["name"])
    scene, plan = os.path.join(d, "scene.yaml"), os.path.join(d, "plan.wpf")
    _, rt, _, _, cls, facts = vr.replay_native(scene, plan, d, a.replay_timeout)
    rec["replay"] = {"cls": cls, "wall_s": round(rt, 1), "max_position_error_m": facts.get("max_position_error_m"),
                     "pieces_off": facts.get("pieces_off"), "unplanned_contacts": facts.get("unplanned_contacts"),
                     "first_episode": facts.get("first_episode")}


def fmt_t(v):
    return "%.3f" % v if v is not None else "-"


def summary(records, args_line, wall, replay_note="the first planned pairs in survey order"):
    md = ["### The Soma cube: every solution on every face (`tools/scenegen/cube_survey.py`)", "",
          "`%s`, %s, %.0f s wall, load average %s; planner `--seed 1`; a solution's six faces are "
          "the distinct ways the whole 3x3x3 cube stands (the 24 rotations in classes of four that "
          "differ by a turn about the vertical, which the random yaw of the placement covers); the "
          "mirror image of a solution is another member of its class, not counted. *certified* = "
          "exit 4, the task layer's proof (planner/README.md: what it covers); *unknown* = neither a "
          "plan nor a proof. Times: the planner's own for plans, wall time of the run for the others."
          % (args_line, time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), wall, vr_load()), ""]
    rows = []
    for face in scenegen.CUBE_DOWN_NAMES + ("all",):
        rs = [r for r in records if face == "all" or r["face"] == face]
        if not rs:
            continue
        pl = [r for r in rs if r["cls"] == "planned"]
        im = [r for r in rs if r["cls"] == "impossible"]
        un = [r for r in rs if r["cls"] == "unknown"]
        pt = [r["plan_s"] for r in pl]
        it = [r["plan_s"] for r in im]
        rows.append("| %s | %d | %d | %d | %d | %s / %s | %s / %s |" % (
            "**all**" if face == "all" else face + " down", len(rs), len(pl), len(im), len(un),
            fmt_t(statistics.median(pt) if pt else None), fmt_t(max(pt) if pt else None),
            fmt_t(statistics.median(it) if it else None), fmt_t(max(it) if it else None)))
    md += ["| face down | pairs | planned | certified impossible | unknown | plan time median / max [s] "
           "| certificate time median / max [s] |", "|---|---|---|---|---|---|---|"] + rows + [""]
    kinds = {}
    for r in records:
        if r["cls"] == "impossible":
            kinds[r["kind"]] = kinds.get(r["kind"], 0) + 1
    order_prob = sum(1 for r in records if r["cls"] == "impossible" and "impossible: the order" in r["why"])
    lo = [r for r in records if r["lowering_order"]]
    md += ["Certificates by the reason at the piece that stops the furthest order: %s; %d of them say the order "
           "is the problem (every piece can be placed after some of the others, no order places all). Pairs "
           "with a lowering order (every piece lowered from above; scenegen's random cubes are only these): "
           "%d, of which planned %d, certified %d, unknown %d." % (
               ", ".join("%s %d" % kv for kv in sorted(kinds.items())) or "none", order_prob, len(lo),
               sum(1 for r in lo if r["cls"] == "planned"), sum(1 for r in lo if r["cls"] == "impossible"),
               sum(1 for r in lo if r["cls"] == "unknown")), ""]
    un = [r for r in records if r["cls"] == "unknown"]
    if un:
        md += ["Unknown (%d): %s." % (len(un), "; ".join("%s: %s" % (r["name"], r["why"][:160]) for r in un[:8]) +
                                      (" ..." if len(un) > 8 else "")), ""]
    rp = [r for r in records if "replay" in r]
    if rp:
        ok = [r for r in rp if r["replay"]["cls"] == "assembled"]
        md += ["Physics (native lockstep link, `tools/dev/replay_local.py`, every piece within 2 mm / 2 deg and "
               "no unplanned contact): %d of %d sampled plans assembled (%s)." % (len(ok), len(rp), replay_note), "",
               "| pair | result | max position error [mm] | replay wall [s] | first unplanned episode |",
               "|---|---|---|---|---|"]
        for r in rp:
            e = r["replay"]
            err = e.get("max_position_error_m")
            md.append("| %s | %s | %s | %s | %s |" % (r["name"], e["cls"], "%.2f" % (1000 * err) if err is not None
                                                      else "-", e["wall_s"], vr.fmt_episode(e.get("first_episode"))
                                                      if e.get("first_episode") else "-"))
        md.append("")
    return "\n".join(md) + "\n"


def vr_load():
    try:
        return open("/proc/loadavg").read().split()[0]
    except OSError:
        return "?"


def put_section(path, text):
    body = open(path).read() if os.path.exists(path) else ""
    block = BEGIN + "\n" + text + END
    if BEGIN in body and END in body:
        body = body[:body.index(BEGIN)] + block + body[body.index(END) + len(END):]
    elif "\n## 2. " in body:
        i = body.index("\n## 2. ") + 1
        body = body[:i] + block + "\n\n" + body[i:]
    else:
        body += "\n" + block + "\n"
    scenegen.write_atomic(path, body)


def publish(results, md):
    """The summary into results (RESULTS.md) and its data folder's cube_survey.md."""
    if not results:
        return
    put_section(results, md)
    data = os.path.join(os.path.dirname(os.path.abspath(results)), "data")
    if os.path.isdir(data):
        scenegen.write_atomic(os.path.join(data, "cube_survey.md"), md)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sample", type=int, default=0, help="pairs drawn (default: all 1440)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--time-limit", type=float, default=20.0)
    ap.add_argument("--replay", type=int, default=0, metavar="K", help="replay the first K planned scenes")
    ap.add_argument("--replay-timeout", type=float, default=900.0)
    ap.add_argument("--out", default=os.path.join(REPO, "build", "cube-survey"))
    ap.add_argument("--label", help="with --from-json: the command lines of the runs, for the summary")
    ap.add_argument("--wall", type=float, default=0.0, help="with --from-json: the earlier run's wall time [s]")
    ap.add_argument("--replay-note", default="the first planned pairs in survey order",
                    help="with --from-json: how the replayed sample was drawn, for the summary")
    ap.add_argument("--results", metavar="FILE", help="put the summary into FILE (bench/RESULTS.md)")
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "bin"))
    ap.add_argument("--exclude", metavar="FILE", action="append", default=[],
                    help="skip the pairs of an earlier run's results.json (repeatable)")
    ap.add_argument("--from-json", metavar="FILE", action="append", help="summarise the records of an earlier run's results.json "
                    "(the lowering-order flags recomputed) instead of running")
    a = ap.parse_args(argv)
    if a.from_json:
        records = []
        for path in a.from_json:
            with open(path) as f:
                records += json.load(f)
        for r in records:
            r["lowering_order"] = scenegen.cube_standing(r["solution"], scenegen.CUBE_DOWN_NAMES.index(r["face"]))[1]
            if r["cls"] == "impossible":
                r["kind"] = reason_kind(r["why"])
        md = summary(records, "%s (summarised from %s)" % (a.label or "cube_survey.py", ", ".join(
            os.path.relpath(p, REPO) for p in a.from_json)), a.wall, a.replay_note)
        publish(a.results, md)
        sys.stdout.write(md)
        return 0
    if a.sample < 0 or a.replay < 0 or a.seed < 0:
        ap.error("--sample, --replay and --seed are non-negative")
    os.makedirs(a.out, exist_ok=True)
    t0 = time.monotonic()
    records = []
    done = set()
    for path in a.exclude:
        with open(path) as f:
            done |= {(r["solution"], scenegen.CUBE_DOWN_NAMES.index(r["face"])) for r in json.load(f)}
    todo = [p for p in pairs(0, a.seed) if p not in done]
    if a.sample:
        rng = geom.Rng(a.seed * 0x9E3779B1 + 17)
        todo = sorted(rng.shuffled(todo)[:a.sample])
    for n, (s, k) in enumerate(todo):
        try:
            rec = one(s, k, a, a.out)
        except (scenegen.GenError, scenegen.st.StructureError) as e:
            print("cube_survey: solution %d face %d: generator: %s" % (s, k, e), file=sys.stderr)
            return 1
        records.append(rec)
        print("%4d/%d %-10s %-10s %6.3f s %s" % (n + 1, len(todo), rec["name"], rec["cls"], rec["plan_s"],
                                                rec.get("why", "")[:120]), flush=True)
    planned = [r for r in records if r["cls"] == "planned"]
    for r in planned[:a.replay]:
        replay(r, a, a.out)
        print("replay %s: %s" % (r["name"], r["replay"]["cls"]), flush=True)
    args_line = "cube_survey.py" + (" --sample %d" % a.sample if a.sample else "") + " --seed %d --replay %d" % (
        a.seed, a.replay)
    md = summary(records, args_line, time.monotonic() - t0)
    scenegen.write_atomic(os.path.join(a.out, "results.json"), json.dumps(records, indent=1) + "\n")
    scenegen.write_atomic(os.path.join(a.out, "summary.md"), md)
    publish(a.results, md)
    sys.stdout.write(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())

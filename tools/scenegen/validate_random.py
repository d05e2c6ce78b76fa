#!/usr/bin/env python3
"""Validation at scale (issue 14): plan, check and replay N generated scenes.

    tools/scenegen/validate_random.py --n N --seed SEED [--time-limit S] [--out DIR]
                                      [--kinds K,K,...] [--plan-seed P] [--vcan M]

Scene i (0-based) is scenegen.py KIND --seed SEED*1000+i, KIND the
(i mod len(kinds))-th kind, so a run is a pure function of its arguments.
Each is planned (build/bin/planner --seed P --time-limit S), checked
(build/bin/plan_check) and replayed in physics over the native development
link (tools/dev/replay_local.py, lockstep), one at a time. The sim's report
classifies it:

  assembled      executive DONE, every piece within 2 mm and 2 deg of its goal,
                 no unplanned contact (robot or piece motion)
  plan-failed    the planner's exit 3 (no plan within the limit) or any other
                 non-zero exit (2 = the generator wrote an invalid scene)
  check-failed   plan_check rejected the plan (it is still replayed)
  blow-up        the sim's physics diverged: a piece more than 0.5 m off or a
                 non-finite error, or the sim died without a report
  exec-fault     the executive ended in FAULT or ESTOP (exit 1 or 3)
  wrecked        executive DONE, but a piece out of bounds or an unplanned
                 contact; the first contact episode (time, bodies, depth) is kept

OUT (default build/validate-random) gets results.json (every scene's record
and the rates per kind), summary.md, and per scene OUT/runs/NAME/ (scene,
plan, logs, report); every scene that is not `assembled` is copied to
OUT/failures/NAME/. --vcan M also replays the first M assembled scenes over
a real vcan bus (tools/vm/hil.sh, the VM on hosts without CAN; minutes per
scene) and records whether the result agrees."""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import scenegen  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(HERE), "pylib"))
import assembly_verdict as verdict  # noqa: E402

REPO = os.path.dirname(os.path.dirname(HERE))
BLOWUP_M = 0.5
CLASSES = ("assembled", "plan-failed", "check-failed", "wrecked", "blow-up", "exec-fault")


def run(cmd, log, timeout):
    """(exit status or None on timeout, wall seconds); output to log."""
    t0 = time.monotonic()
    with open(log, "w") as f:
        try:
            rc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, timeout=timeout, cwd=REPO).returncode
        except subprocess.TimeoutExpired:
            rc = None
    return rc, time.monotonic() - t0


def last_line(path, pattern=None):
    try:
        lines = open(path, errors="replace").read().splitlines()
    except OSError:
        return ""
    if pattern:
        lines = [ln for ln in lines if re.search(pattern, ln)]
    return lines[-1].strip() if lines else ""


def first_episode(report):
    eps = report.get("episodes") or []
    if not eps:
        return None
    e = min(eps, key=lambda e: e.get("t_start_s", e.get("t_s", math.inf)))
    out = {"kind": e.get("kind"), "t_s": e.get("t_start_s", e.get("t_s")), "bodies": e.get("bodies")}
    for k in ("max_depth_m", "moved_m", "moved_deg", "touching", "t_end_s"):
        if k in e:
            out[k] = e[k]
    return out


def finite(v):
    return isinstance(v, (int, float)) and math.isfinite(v)


def judge_report(report, exec_rc, sim_rc):
    """(class, facts) of a replay from the sim's report and the exit statuses."""
    if report is None:
        return ("blow-up" if sim_rc not in (0, None) else "exec-fault"), {"why": "no report"}
    pieces = report.get("pieces", [])
    errs = [(p["piece"], p.get("position_error_m"), p.get("orientation_error_deg")) for p in pieces]
    off = verdict.pieces_off(report)
    facts = {
        "max_position_error_m": report.get("max_position_error_m"),
        "max_orientation_error_deg": report.get("max_orientation_error_deg"),
        "pieces_off": [verdict.describe_piece(p) for p in off],
        "unplanned_contacts": report.get("unplanned_contacts"),
        "unplanned_robot_contacts": report.get("unplanned_robot_contacts"),
        "unplanned_piece_motions": report.get("unplanned_piece_motions"),
        "first_episode": first_episode(report),
        "end_reason": report.get("end_reason"),
        "ode_messages": report.get("physics", {}).get("ode_messages"),
    }
    if any(not (finite(e) and finite(d)) or e > BLOWUP_M for L, e, d in errs):
        return "blow-up", facts
    if exec_rc != 0:
        return "exec-fault", facts
    if off or (report.get("unplanned_contacts") or 0) > 0:
        return "wrecked", facts
    return "assembled", facts


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def replay_native(scene, plan, d, timeout):
    """Replay over the native lockstep link into d/replay; (replay exit, wall s,
    executive exit, sim exit, class, facts) as judge_report says."""
    rrc, rt = run([sys.executable, os.path.join(REPO, "tools", "dev", "replay_local.py"), scene, plan, "--out",
                   os.path.join(d, "replay")], os.path.join(d, "replay.log"), timeout)
    status = {}
    try:
        for ln in open(os.path.join(d, "replay", "status")):
            k, _, v = ln.strip().partition("=")
            status[k] = v
    except OSError:
        pass
    exec_rc = int(status["executive"]) if "executive" in status else None
    sim_rc = int(status["sim"]) if "sim" in status else None
    cls, facts = judge_report(load_json(os.path.join(d, "replay", "report.json")), exec_rc, sim_rc)
    return rrc, rt, exec_rc, sim_rc, cls, facts


def one_scene(i, a, kinds, out):
    kind = kinds[i % len(kinds)]
    seed = a.seed * 1000 + i
    name = "vr_%s_%d" % (kind.replace("-", "_"), seed)
    d = os.path.join(out, "runs", name)
    os.makedirs(d, exist_ok=True)
    rec = {"name": name, "kind": kind, "scene_seed": seed, "plan_seed": a.plan_seed, "dir": os.path.relpath(d, REPO)}
    scene, plan = os.path.join(d, "scene.yaml"), os.path.join(d, "plan.wpf")
    try:
        scenegen.write_atomic(scene, scenegen.generate(kind, seed, name=name))
    except (scenegen.GenError, scenegen.st.StructureError) as e:
        rec.update(cls="plan-failed", why="generator: %s" % e)
        return rec
    text = open(scene).read()
    rec["pieces"] = text.count("  - piece: ")
    prc, pt = run([a.bin + "/planner", scene, "-o", plan, "--seed", str(a.plan_seed), "--time-limit",
                   str(a.time_limit)], os.path.join(d, "planner.log"), a.time_limit * 3 + 60)
    rec["planner_rc"], rec["plan_wall_s"] = prc, round(pt, 2)
    if prc != 0:
        log = os.path.join(d, "planner.log")  # exit 4: its proof's "impossible:" line
        rec.update(cls="plan-failed", why=last_line(log, r"^impossible: ") or last_line(log, r"^planner: ") or "timeout")
        return rec
    rec["regrasps"] = int((re.search(r"\((\d+) re-grasps\)", open(os.path.join(d, "planner.log")).read()) or
                           [0, 0])[1])
    check = None
    if os.access(a.bin + "/plan_check", os.X_OK):
        crc, _ = run([a.bin + "/plan_check", scene, plan, "--quiet"], os.path.join(d, "plan_check.log"), 600)
        check = crc == 0
        rec["check"] = last_line(os.path.join(d, "plan_check.log"))
    rec["check_ok"] = check
    rrc, rt, exec_rc, sim_rc, cls, facts = replay_native(scene, plan, d, a.replay_timeout)
    rec.update(replay_rc=rrc, exec_rc=exec_rc, sim_rc=sim_rc, replay_wall_s=round(rt, 1))
    rec.update(facts)
    if exec_rc not in (0, None):
        rec["exec_fault"] = last_line(os.path.join(d, "replay", "executive.log"), r"^executive: (FAULT|ESTOP)")
    if cls == "assembled" and check is False:
        cls = "check-failed"
    rec["cls"] = cls
    return rec


def vcan_replay(rec, a, out):
    """Replays an assembled scene over vcan (tools/vm/hil.sh) and records the class there."""
    d = os.path.join(REPO, rec["dir"])
    hd = os.path.join(d, "vcan")
    env = dict(os.environ, SCENE=os.path.join(d, "scene.yaml"), PLAN=os.path.join(d, "plan.wpf"), HIL_OUT=hd,
               HIL_LCM_LOG="0", VM_TIMEOUT=str(int(a.vcan_timeout)))
    t0 = time.monotonic()
    with open(os.path.join(d, "vcan.log"), "w") as f:
        rc = subprocess.run(["bash", os.path.join(REPO, "tools", "vm", "hil.sh")], stdout=f, stderr=subprocess.STDOUT,
                            cwd=REPO, env=env).returncode
    status = {}
    try:
        for ln in open(os.path.join(hd, "status")):
            k, _, v = ln.strip().partition("=")
            status[k] = v
    except OSError:
        pass
    exec_rc = int(status["executive"]) if status.get("executive", "").lstrip("-").isdigit() else rc
    sim_rc = int(status["sim"]) if status.get("sim", "").lstrip("-").isdigit() else None
    report = load_json(os.path.join(hd, "report.json"))
    if report is None:
        return {"hil_rc": rc, "cls": "harness-error", "why": last_line(os.path.join(d, "vcan.log")),
                "wall_s": round(time.monotonic() - t0, 1), "max_position_error_m": None, "dir": os.path.relpath(hd, REPO)}
    cls, facts = judge_report(report, exec_rc, sim_rc)
    return {"hil_rc": rc, "cls": cls, "wall_s": round(time.monotonic() - t0, 1),
            "max_position_error_m": facts.get("max_position_error_m"),
            "unplanned_contacts": facts.get("unplanned_contacts"), "dir": os.path.relpath(hd, REPO)}


def summarise(records, kinds):
    per = {}
    for k in list(kinds) + ["all"]:
        rs = [r for r in records if k == "all" or r["kind"] == k]
        c = {cls: sum(r["cls"] == cls for r in rs) for cls in CLASSES}
        planned = sum(r.get("planner_rc") == 0 for r in rs)
        per[k] = {"n": len(rs), "planned": planned, "classes": c,
                  "success_rate": round(c["assembled"] / len(rs), 3) if rs else None,
                  "assembled_of_planned": round(c["assembled"] / planned, 3) if planned else None}
    return per


def fmt_episode(e):
    if not e:
        return "-"
    s = "%s at %.2f s: %s" % (e["kind"], e["t_s"], "/".join(e.get("bodies") or []))
    if "max_depth_m" in e:
        s += ", depth %.1f mm" % (1000 * e["max_depth_m"])
    if "moved_m" in e:
        s += ", moved %.1f mm" % (1000 * e["moved_m"])
    return s


def markdown(args_line, records, per, kinds, wall):
    L = ["# validate-random", "", "`%s`: %d scenes, %.0f s wall." % (args_line, len(records), wall), "",
         "| kind | scenes | planned | assembled | plan failed | check failed | wrecked | blow-up | exec fault |"
         " success | assembled of planned |", "|---|" + "---|" * 10]
    for k in list(kinds) + ["all"]:
        p = per[k]
        c = p["classes"]
        L.append("| %s | %d | %d | %d | %d | %d | %d | %d | %d | %s | %s |" % (
            k, p["n"], p["planned"], c["assembled"], c["plan-failed"], c["check-failed"], c["wrecked"],
            c["blow-up"], c["exec-fault"],
            "-" if p["success_rate"] is None else "%.0f %%" % (100 * p["success_rate"]),
            "-" if p["assembled_of_planned"] is None else "%.0f %%" % (100 * p["assembled_of_planned"])))
    L += ["", "Assembled: executive DONE, every piece within 2 mm / 2 deg, no unplanned contact.", "",
          "## Failures", "", "| scene | pieces | class | exit (exec/sim) | what | first contact episode |",
          "|---|---|---|---|---|---|"]
    for r in records:
        if r["cls"] == "assembled":
            continue
        if r["cls"] == "plan-failed":
            what = r.get("why", "")
        else:
            what = "; ".join(filter(None, [
                r.get("exec_fault", ""),
                "off: " + ", ".join(r["pieces_off"]) if r.get("pieces_off") else "",
                "unplanned %s (robot %s, piece motions %s)" % (r.get("unplanned_contacts"),
                                                               r.get("unplanned_robot_contacts"),
                                                               r.get("unplanned_piece_motions"))
                if r.get("unplanned_contacts") else "",
                "plan_check: " + r.get("check", "") if r.get("check_ok") is False else ""]))
        L.append("| %s | %s | %s | %s | %s | %s |" % (
            r["name"], r.get("pieces", "?"), r["cls"],
            "%s/%s" % (r.get("exec_rc"), r.get("sim_rc")) if "exec_rc" in r else "-",
            what.replace("|", "/"), fmt_episode(r.get("first_episode"))))
    vc = [r for r in records if "vcan" in r]
    if vc:
        L += ["", "## Over vcan", "", "| scene | native | vcan | vcan max error | wall |", "|---|---|---|---|---|"]
        for r in vc:
            v = r["vcan"]
            L.append("| %s | %s | %s | %s | %.0f s |" % (
                r["name"], r["cls"], v["cls"],
                "-" if v["max_position_error_m"] is None else "%.3f mm" % (1000 * v["max_position_error_m"]),
                v["wall_s"]))
    return "\n".join(L) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="validate_random.py", description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, required=True)
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--time-limit", type=float, default=20.0, help="planner time limit [s] (default 20)")
    ap.add_argument("--plan-seed", type=int, default=1)
    ap.add_argument("--kinds", default=",".join(scenegen.KINDS))
    ap.add_argument("--out", default=os.path.join(REPO, "build", "validate-random"))
    ap.add_argument("--replay-timeout", type=float, default=900.0)
    ap.add_argument("--vcan", type=int, default=0, metavar="M", help="also replay the first M assembled scenes over vcan")
    ap.add_argument("--vcan-timeout", type=int, default=2400, help="VM limit per scene [s]")
    ap.add_argument("--bin", default=os.path.join(REPO, os.environ.get("BUILD", "build"), "bin"))
    a = ap.parse_args(argv)
    kinds = [k for k in a.kinds.split(",") if k]
    bad = [k for k in kinds if k not in scenegen.KINDS]
    if a.n < 1 or a.seed < 0 or not kinds or bad or a.time_limit <= 0 or a.vcan < 0:
        ap.error("need --n >= 1, --seed >= 0, --time-limit > 0, --vcan >= 0 and kinds among %s%s"
                 % (", ".join(scenegen.KINDS), " (not: %s)" % ", ".join(bad) if bad else ""))
    for prog in ("planner", "sim", "executive"):
        if not os.access(os.path.join(a.bin, prog), os.X_OK):
            ap.error("%s/%s is not built (make)" % (a.bin, prog))
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    shutil.rmtree(os.path.join(out, "failures"), ignore_errors=True)
    args_line = "validate_random.py --n %d --seed %d --time-limit %g --plan-seed %d --kinds %s" % (
        a.n, a.seed, a.time_limit, a.plan_seed, ",".join(kinds))
    t0 = time.monotonic()
    records = []

    def save():
        per = summarise(records, kinds)
        doc = {"args": args_line, "wall_s": round(time.monotonic() - t0, 1), "per_kind": per, "scenes": records}
        scenegen.write_atomic(os.path.join(out, "results.json"), json.dumps(doc, indent=1, sort_keys=True) + "\n")
        scenegen.write_atomic(os.path.join(out, "summary.md"),
                              markdown(args_line, records, per, kinds, time.monotonic() - t0))

    for i in range(a.n):
        rec = one_scene(i, a, kinds, out)
        records.append(rec)
        print("validate-random: %3d/%d %-28s %-12s %s" % (
            i + 1, a.n, rec["name"], rec["cls"],
            rec.get("why") or rec.get("exec_fault") or fmt_episode(rec.get("first_episode"))
            if rec["cls"] != "assembled" else "%.3f mm" % (1000 * (rec.get("max_position_error_m") or 0))),
            flush=True)
        if rec["cls"] != "assembled":
            dst = os.path.join(out, "failures", rec["name"])
            shutil.copytree(os.path.join(REPO, rec["dir"]), dst, dirs_exist_ok=True)
        save()
    for rec in [r for r in records if r["cls"] == "assembled"][:a.vcan]:
        print("validate-random: over vcan: %s ..." % rec["name"], flush=True)
        rec["vcan"] = vcan_replay(rec, a, out)
        print("validate-random: over vcan: %s %s" % (rec["name"], rec["vcan"]["cls"]), flush=True)
        save()
    save()
    per = summarise(records, kinds)
    for k in kinds + ["all"]:
        p = per[k]
        print("validate-random: %-16s %d of %d assembled (%d planned)" % (k, p["classes"]["assembled"], p["n"],
                                                                         p["planned"]))
    print("validate-random: %s" % os.path.join(out, "summary.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""bench section 4: end to end, plan + replay natively over a socketpair
(tools/dev/replay_local.py) and over vcan in the VM (tools/vm/hil.sh)."""
import json
import os
import re
import sys

from benchlib import REPO, fmt, load_json, log, machine_info, run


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

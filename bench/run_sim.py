"""bench section 3: the simulation's real-time factor (sim program, sim_bench)
and a lockstep run over vcan in the VM."""
import json
import os

from benchlib import REPO, log, machine_info, run
from run_e2e import hil_run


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

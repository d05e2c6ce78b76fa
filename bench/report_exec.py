"""RESULTS.md section 2 (the executive loop) and its rows of the targets table."""

from benchlib import TARGETS, fmt, md_table
from run_exec import BESIDE_DELAY_S, BESIDE_FIFO_PRIORITY, BESIDE_INTERVAL_OFFSET_US, EXEC_KINDS, EXEC_PHASES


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
        md += exec_intro_md(E)
        if B and B.get("measured") == "executive" and B.get("machine", {}).get("date") != em["date"]:
            md += exec_before_after(E, B)
        peer_runs = [(pl, rate, E[rk][rate]) for pl, rk in (("sim", "rates"), ("servo_peer", "rates_servo"))
                     for rate in sorted(E.get(rk) or {}, key=int)]
        md += exec_peers_md(E, peer_runs)
        md += exec_compute_md(E, peer_runs)
        table += exec_real_targets(E, peer_runs)
    table += exec_tick_targets(E)
    return md, table


def exec_intro_md(E):
    """What section 2 measures and how (the run's settings)."""
    md = []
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
    return md


def exec_peers_md(E, peer_runs):
    """The two peers, the wake-up latency and ratio tables, replays that did not
    end DONE, the heap-call counting."""
    md = []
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
    return md


def exec_compute_md(E, peer_runs):
    """Compute per tick (in the loop, without I/O, by phase), the link's kernel
    cost, the plot."""
    md = []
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
    return md


def exec_real_targets(E, peer_runs):
    """Target rows of the real executive's loop."""
    table = []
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
    return table


def exec_tick_targets(E):
    """Target rows of the tick compute (exec_bench) and exec_core_tick in the loop."""
    table = []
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
    return table

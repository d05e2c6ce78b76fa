#!/usr/bin/env python3
"""Test input for the viz tests: an LCM log with every type of msgs/ on its
documented channel (msgs/LCM_CHANNELS.md), whose joint states and piece
poses follow a plan kinematically (no physics: this is NOT a sim run; it
stands in for one until build/bin/sim records real logs).

    make_test_log.py SCENE PLAN -o LOG [--rate HZ] [--max-seconds S] [--summary JSON]

Timing: a joint leg takes max|dq| / 1 rad/s (at least 0.05 s), a line
segment its length / its speed (TCP interpolated, position linear,
orientation slerp, configuration from ur5e_ik_nearest), a grip 0.3 s.
At each sample (--rate, default 50 Hz) it writes UR5E_JOINT_STATE,
SIM_JOINT_STATE, SIM_PIECE_POSES and EXEC_STATUS; SIM_STATUS every 0.1 s;
EXEC_COMMAND twice (a PAUSE and a RESUME, sender "viz-test").
--summary writes the number of messages per channel and the first and last
message's key values, computed here, for the tests to compare with.
"""
import argparse
import json
import math
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "tools", "viz"))
import vizlib as V  # noqa: E402

import numpy as np  # noqa: E402
import lcm  # noqa: E402
from ur5e_msgs import (executive_command_t, executive_status_t, joint_state_t,  # noqa: E402
                       piece_poses_t, sim_status_t)

T0_US = 1_765_000_000_000_000   # a fixed epoch, so the log is the same every run


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("scene")
    ap.add_argument("plan")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--rate", type=float, default=50.0)
    ap.add_argument("--max-seconds", type=float, default=1e9)
    ap.add_argument("--summary")
    a = ap.parse_args(argv)
    scene = V.load_scene(a.scene)
    plan = V.load_plan(a.plan)
    tl = V.plan_timeline(plan)
    nseg = len(plan.segments)
    total = sum(d for d, *_ in tl)
    dt = 1.0 / a.rate

    # piece bookkeeping in the base frame
    poses = {p: T for (p, k), T in plan.parts.items() if k == 0}
    names = [p for p in scene.order if p in poses] + [p for p in poses if p not in scene.order]
    held = None
    counts = {}
    first, last = {}, {}

    if os.path.exists(a.output):
        os.remove(a.output)
    tmp = a.output + ".tmp"
    log = lcm.EventLog(tmp, "w", overwrite=True)

    def put(t, channel, msg, key):
        data = msg.encode()
        log.write_event(T0_US + int(round(t * 1e6)), channel, data)
        counts[channel] = counts.get(channel, 0) + 1
        first.setdefault(channel, key)
        last[channel] = key

    leg = 0
    leg_t0 = 0.0
    tick = 0
    next_status = 0.0
    commands = [(min(0.5, total / 3), executive_command_t.CMD_PAUSE), (min(1.0, total / 2), executive_command_t.CMD_RESUME)]
    end = min(total, a.max_seconds)
    times = [i * dt for i in range(int(end / dt + 1e-9) + 1)]
    if end - times[-1] > 1e-9:
        times.append(end)   # the last sample at the end: the plan's last state (DONE)
    for t in times:
        # advance to the leg containing t, applying events on the way
        while leg < len(tl) and t >= leg_t0 + tl[leg][0] and not (leg == len(tl) - 1):
            d, f, si, kind, ev = tl[leg]
            if ev is not None:
                qe, we, re_ = f(1.0)
                T_tcp = V.fk(qe) @ plan.tcp
                if ev["what"] == "pick":
                    held = (ev["piece"], np.linalg.inv(T_tcp) @ plan.parts[(ev["piece"], ev["k"])], re_)
                    poses.pop(ev["piece"], None)
                else:
                    poses[ev["piece"]] = plan.parts[(ev["piece"], ev["k"])]
                    held = None
            leg_t0 += d
            leg += 1
        d, f, si, kind, _ = tl[min(leg, len(tl) - 1)]
        s = 1.0 if d <= 0 else min(1.0, max(0.0, (t - leg_t0) / d))
        q, w, r = f(s)
        utime = T0_US + int(round(t * 1e6))

        for channel, src in ((V.CHANNELS.UR5E_JOINT_STATE, joint_state_t.SOURCE_EXECUTIVE),
                             (V.CHANNELS.SIM_JOINT_STATE, joint_state_t.SOURCE_SIM)):
            m = joint_state_t()
            m.utime, m.source, m.tick = utime, src, tick
            m.position_cmd = [float(x) for x in q]
            m.position = [float(x) for x in q]
            m.gripper_width_cmd = m.gripper_width = float(w)
            m.gripper_rotation_cmd = m.gripper_rotation = float(r)
            m.gripper_force_max = 40.0
            put(t, channel, m, {"utime": utime, "tick": tick, "position": m.position})

        m = piece_poses_t()
        m.utime, m.sim_time = utime, t
        cur = dict(poses)
        if held is not None:
            T_tcp = V.fk(q) @ plan.tcp
            cur[held[0]] = T_tcp @ V.rot_y(r - held[2]) @ held[1]
        present = [p for p in names if p in cur or (held and held[0] == p)]
        m.count = len(present)
        for j, p in enumerate(present):
            Tw = scene.base @ cur[p]
            m.name[j] = p
            m.position[j] = [float(x) for x in Tw[:3, 3]]
            m.orientation[j] = [float(x) for x in V.quat_from_pose(Tw)]
            m.held[j] = 1 if held and held[0] == p else 0
            m.at_rest[j] = 0 if m.held[j] else 1
        put(t, V.CHANNELS.SIM_PIECE_POSES, m, {"utime": utime, "count": m.count,
                                                 "positions": {p: m.position[j] for j, p in enumerate(present)}})

        e = executive_status_t()
        e.utime = utime
        e.state = executive_status_t.STATE_DONE if t >= total - 1e-9 else executive_status_t.STATE_RUNNING
        e.timing_mode = executive_status_t.MODE_LOCKSTEP
        e.plan_name = os.path.basename(a.plan)
        e.segment_index, e.segment_count, e.segment_kind = si, nseg, kind
        e.segment_progress, e.plan_progress = s, (t / total if total > 0 else 1.0)
        e.period_us, e.tick_count = 2000, tick
        put(t, V.CHANNELS.EXEC_STATUS, e, {"utime": utime, "segment_index": si, "state": e.state})

        if t >= next_status - 1e-9:
            ss = sim_status_t()
            ss.utime, ss.sim_time, ss.step_count = utime, t, tick * 2
            ss.timing_mode = sim_status_t.MODE_LOCKSTEP
            ss.sync_count, ss.last_sync_counter = tick, tick % 65536
            ss.real_time_factor = 1.0
            ss.arm_state = ss.gripper_state = 2
            put(t, V.CHANNELS.SIM_STATUS, ss, {"utime": utime, "step_count": ss.step_count})
            next_status += 0.1
        while commands and t >= commands[0][0]:
            c = executive_command_t()
            c.utime, c.command, c.seq, c.sender = utime, commands[0][1], 3 - len(commands), "viz-test"
            put(t, V.CHANNELS.EXEC_COMMAND, c, {"utime": utime, "command": c.command, "seq": c.seq})
            commands.pop(0)
        tick += 1
    log.close()
    os.replace(tmp, a.output)
    if a.summary:
        with open(a.summary, "w") as fh:
            json.dump({"counts": counts, "first": first, "last": last, "duration_s": min(total, a.max_seconds),
                       "plan_duration_s": total, "pieces": names}, fh, indent=1)
    print(f"make_test_log: {sum(counts.values())} messages, {len(counts)} channels, "
          f"{min(total, a.max_seconds):.2f} s of {total:.2f} s -> {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

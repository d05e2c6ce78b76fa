#!/usr/bin/env python3
"""TAP: build/bench/servo_peer, the ideal-servo stand-in for the arm and
gripper nodes that bench section 2 times the executive against.

1. Protocol, over a socketpair, frames built and read with cantools from
   msgs/ur5e_hil.dbc (not the C codec the peer links): heartbeats READY ->
   OPERATIONAL -> HOLD, each SYNC answered with its counter, positions = the
   setpoints of that counter (stale ones ignored, nothing followed outside
   OPERATIONAL), the gripper's motion at its rate ending STALLED when closing
   and REACHED when opening, VEL at 25 Hz with the velocity of the move (no
   EFF: an ideal servo has no efforts),
   exit 0 with its summary when the link closes.
2. Bad input: a plan with a syntax error (PATH:LINE:COL), a bad --rate, no
   --can: exit 2 and a message that names it.
3. The real executive against it, lockstep, on a one-piece plan: DONE, no
   stall warning at the pick, every SYNC answered."""
import os
import re
import select
import socket
import struct
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "tests"))
import taplib  # noqa: E402
from taplib import check  # noqa: E402

import cantools  # noqa: E402  (build/venv)

CAN_FRAME = struct.Struct("=IB3x8s")   # struct can_frame: id, dlc, pad, data (CAN_MTU 16 bytes)
RATE_HZ = 500
WIDTH_RATE_M_S = 0.10                  # bench/servo_peer.c PEER_WIDTH_RATE_M_S
GRIP_WIDTH_MAX_M = 0.100               # common/kin/gripper.h default width_max
STATE = {"READY": 1, "OPERATIONAL": 2, "HOLD": 3}


class Link:
    def __init__(self, db, sock):
        self.db, self.sock, self.pending = db, sock, []
        self.exec_hb_at = None   # when our (the executive's) last heartbeat went out; None: not sending them

    def exec_heartbeat(self):
        self.send("HB_EXECUTIVE", state=STATE["OPERATIONAL"], seq=0, rx_rejected=0)
        self.exec_hb_at = time.monotonic()

    def send(self, name, **sig):
        m = self.db.get_message_by_name(name)
        data = m.encode(sig, strict=True)
        self.sock.send(CAN_FRAME.pack(m.frame_id, m.length, data.ljust(8, b"\0")))

    def recv_all(self, timeout_s):
        """Every frame that arrives within timeout_s, decoded: [(name, signals)]."""
        out, end = [], time.monotonic() + timeout_s
        while True:
            left = end - time.monotonic()
            if left <= 0 or not select.select([self.sock], [], [], left)[0]:
                return out
            raw = self.sock.recv(64)
            if not raw:
                return out
            fid, dlc, data = CAN_FRAME.unpack(raw)
            m = self.db.get_message_by_frame_id(fid)
            out.append((m.name, m.decode(data[:dlc], decode_choices=False)))

    def sync(self, n, timeout_s=0.5):
        """SYNC n; the per-tick answer {name: signals} (POS A/B/C, GRIP_FB, and VEL when due)."""
        if self.exec_hb_at is not None and time.monotonic() - self.exec_hb_at > 0.1:
            self.exec_heartbeat()   # 10 Hz, as the executive: the nodes hold when it is lost
        self.send("SYNC", counter=n)
        got, end = {}, time.monotonic() + timeout_s
        while time.monotonic() < end and not all(k in got for k in (
                "ARM_FB_POS_A", "ARM_FB_POS_B", "ARM_FB_POS_C", "GRIP_FB")):
            self.sort_in(self.recv_all(0.02), got)
        self.sort_in(self.recv_all(0.005), got)   # VEL follows the per-tick frames in the same answer
        return got

    def sort_in(self, frames, got):
        """Heartbeats and emergencies to self.pending (read by the checks of node state), the rest into got."""
        for name, sig in frames:
            if name.startswith("HB_") or name.startswith("EMCY_"):
                self.pending.append((name, sig))
            else:
                got[name] = sig

    def setpoint(self, q, n, width=None):
        self.send("ARM_SP_A", J1_pos_cmd=q[0], J2_pos_cmd=q[1], counter=n)
        self.send("ARM_SP_B", J3_pos_cmd=q[2], J4_pos_cmd=q[3], counter=n)
        self.send("ARM_SP_C", J5_pos_cmd=q[4], J6_pos_cmd=q[5], counter=n)
        if width is not None:
            self.send("GRIP_SP", width_cmd=width, rotation_cmd=0.0, force_max=40, counter=n)


def positions(ans):
    return [ans["ARM_FB_POS_A"]["J1_pos"], ans["ARM_FB_POS_A"]["J2_pos"], ans["ARM_FB_POS_B"]["J3_pos"],
            ans["ARM_FB_POS_B"]["J4_pos"], ans["ARM_FB_POS_C"]["J5_pos"], ans["ARM_FB_POS_C"]["J6_pos"]]


def counters(ans):
    return sorted({s["counter"] for s in ans.values()})


def heartbeat_states(link, wait_s):
    frames = link.pending + link.recv_all(wait_s)
    link.pending = []
    return {name: sig["state"] for name, sig in frames if name in ("HB_ARM", "HB_GRIPPER")}


def home_of(plan):
    for line in open(plan):
        if line.startswith("home "):
            return [float(x) for x in line.split()[1:7]]
    raise SystemExit("no home line in %s" % plan)


def protocol(peer, plan, db):
    home = home_of(plan)
    a, b = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
    p = subprocess.Popen([peer, "--can", "fd:%d" % b.fileno(), plan, "--rate", str(RATE_HZ)], pass_fds=(b.fileno(),),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    b.close()
    link = Link(db, a)
    try:
        hb = heartbeat_states(link, 0.35)
        check(hb == {"HB_ARM": STATE["READY"], "HB_GRIPPER": STATE["READY"]},
              "servo_peer: arm and gripper heartbeats, READY at boot", str(hb))
        # Before START: answered, at home, setpoints not followed.
        link.setpoint([h + 0.1 for h in home], 0)
        ans = link.sync(0)
        q = positions(ans) if "ARM_FB_POS_C" in ans else None
        check(q is not None and counters(ans) == [0] and max(abs(x - h) for x, h in zip(q, home)) < 1e-6,
              "servo_peer: SYNC 0 in READY answered with counter 0 at the plan's home, setpoints ignored",
              "%s vs %s" % (ans, home))
        g = ans.get("GRIP_FB", {})
        check(abs(g.get("width", -1) - GRIP_WIDTH_MAX_M) < 1e-5 and g.get("status_reached") == 1,
              "servo_peer: gripper open at width_max, REACHED", str(g))
        link.exec_heartbeat()
        link.send("NMT", command=1, node_id=0)
        q1 = [h + 0.01 * (j + 1) for j, h in enumerate(home)]
        link.setpoint(q1, 1, width=0.05)
        ans = link.sync(1)
        q = positions(ans) if "ARM_FB_POS_C" in ans else [9] * 6
        check(counters(ans) == [1] and max(abs(x - y) for x, y in zip(q, q1)) < 1.5e-6,
              "servo_peer: after NMT START the feedback of SYNC 1 is the setpoint of counter 1", "%s vs %s" % (q, q1))
        g = ans.get("GRIP_FB", {})
        step = WIDTH_RATE_M_S / RATE_HZ
        check(g.get("status_moving") == 1 and abs(g.get("width", 0) - (GRIP_WIDTH_MAX_M - step)) < 1.5e-5,
              "servo_peer: gripper closing, MOVING, one tick's travel", str(g))
        hb = heartbeat_states(link, 0.12)
        check(hb.get("HB_ARM") == STATE["OPERATIONAL"] and hb.get("HB_GRIPPER") == STATE["OPERATIONAL"],
              "servo_peer: heartbeats OPERATIONAL after START", str(hb))
        # A stale setpoint (another counter) is not taken.
        link.setpoint([h - 0.2 for h in home], 7)
        ans = link.sync(2)
        q = positions(ans) if "ARM_FB_POS_C" in ans else [9] * 6
        check(max(abs(x - y) for x, y in zip(q, q1)) < 1.5e-6, "servo_peer: a setpoint with another counter is stale",
              "%s vs %s" % (q, q1))
        # Close to 0.05 m: STALLED on arrival, after (0.1 - 0.05) / step ticks of travel in all.
        n, need, stalled_at, vel_seen, eff_seen = 2, int(round((GRIP_WIDTH_MAX_M - 0.05) / step)), None, [], 0
        q_move = list(q1)
        while n < need + 20 and stalled_at is None:
            n += 1
            q_move = [x + 0.001 for x in q_move]   # 0.5 rad/s on every joint
            link.setpoint(q_move, n, width=0.05)
            ans = link.sync(n)
            g = ans.get("GRIP_FB", {})
            if "ARM_FB_VEL_A" in ans:
                vel_seen.append((n, ans["ARM_FB_VEL_A"]["J1_vel"]))
            eff_seen += sum(1 for name in ans if name.startswith("ARM_FB_EFF"))
            if g.get("status_stalled") == 1:
                stalled_at = n
        check(stalled_at == need and abs(ans["GRIP_FB"]["width"] - 0.05) < 1e-5 and ans["GRIP_FB"]["force"] > 0,
              "servo_peer: closing ends STALLED at the command with a grip force, after %d ticks of travel" % need,
              "stalled at SYNC %s, %s" % (stalled_at, ans.get("GRIP_FB")))
        every = RATE_HZ // 25
        check(len(vel_seen) >= 2 and all((k + 1) % every == 0 for k, _ in vel_seen) and
              all(abs(v - 0.5) < 2e-4 for _, v in vel_seen),
              "servo_peer: VEL frames every %d SYNCs at 25 Hz, with the move's 0.5 rad/s" % every, str(vel_seen))
        check(eff_seen == 0 and len(vel_seen) >= 2, "servo_peer: no EFF frames (it has no efforts) while VEL come",
              "%d EFF frames" % eff_seen)
        # Opening ends REACHED.
        for k in range(200):
            n += 1
            link.setpoint(q_move, n, width=0.06)
            ans = link.sync(n)
            if ans.get("GRIP_FB", {}).get("status_reached") == 1:
                break
        g = ans.get("GRIP_FB", {})
        check(g.get("status_reached") == 1 and g.get("status_stalled") == 0 and abs(g["width"] - 0.06) < 1e-5,
              "servo_peer: opening ends REACHED at the command", str(g))
        # The executive's heartbeat lost (350 ms): HOLD and EMCY HEARTBEAT_LOSS naming node 1, from both nodes.
        link.exec_hb_at = None
        frames = link.pending + link.recv_all(0.5)
        link.pending = []
        em = sorted((name, sig["error_code"], sig["detail"], sig["node_state"]) for name, sig in frames
                    if name.startswith("EMCY_"))
        hb = {name: sig["state"] for name, sig in frames if name in ("HB_ARM", "HB_GRIPPER")}
        check(em == [("EMCY_ARM", 0x8130, 1, STATE["HOLD"]), ("EMCY_GRIPPER", 0x8130, 1, STATE["HOLD"])] and
              hb == {"HB_ARM": STATE["HOLD"], "HB_GRIPPER": STATE["HOLD"]},
              "servo_peer: the executive's heartbeat lost -> HOLD and EMCY HEARTBEAT_LOSS (detail 1) once per node",
              "%s %s" % (em, hb))
        link.exec_heartbeat()
        link.send("NMT", command=1, node_id=0)
        n += 1
        q_move = [x + 0.001 for x in q_move]
        link.setpoint(q_move, n)
        ans = link.sync(n)
        q = positions(ans) if "ARM_FB_POS_C" in ans else [9] * 6
        check(max(abs(x - y) for x, y in zip(q, q_move)) < 1.5e-6,
              "servo_peer: NMT START after the hold: following again", "%s vs %s" % (q, q_move))
        # NMT HOLD: setpoints no longer followed, heartbeat HOLD.
        link.send("NMT", command=2, node_id=0)
        n += 1
        link.setpoint([x + 0.05 for x in q_move], n)
        ans = link.sync(n)
        q = positions(ans) if "ARM_FB_POS_C" in ans else [9] * 6
        hb = heartbeat_states(link, 0.12)
        check(max(abs(x - y) for x, y in zip(q, q_move)) < 1.5e-6 and hb.get("HB_ARM") == STATE["HOLD"],
              "servo_peer: after NMT HOLD setpoints are not followed and the heartbeat says HOLD", "%s %s" % (q, hb))
    finally:
        a.close()
    try:
        out, err = p.communicate(timeout=5)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
    m = re.search(r"link closed by the executive; (\d+) SYNCs answered, (\d+) after the link closed, \d+ frames in "
                  r"\((\d+) rejected\)", out)
    check(p.returncode == 0 and m and int(m.group(1)) == n + 1 and m.group(2) == "0" and m.group(3) == "0",
          "servo_peer: exit 0 when the link closes, every SYNC counted, nothing rejected",
          "exit %s: %s %s (sent %d SYNCs)" % (p.returncode, out.strip(), err.strip(), n + 1))


def bad_input(peer, plan, scratch):
    bad = os.path.join(scratch, "bad.wpf")
    lines = open(plan).read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("home "))
    lines[k] = "home 0 0 zero 0 0 0"
    open(bad, "w").write("\n".join(lines) + "\n")
    r = subprocess.run([peer, "--can", "fd:99", bad], capture_output=True, text=True, timeout=10)
    check(r.returncode == 2 and re.search(re.escape(bad) + r":%d:\d+: " % (k + 1), r.stderr),
          "servo_peer: a plan with a bad value: exit 2, PATH:LINE:COL named", "exit %d: %s" % (r.returncode, r.stderr))
    r = subprocess.run([peer, "--can", "fd:99", plan, "--rate", "0"], capture_output=True, text=True, timeout=10)
    check(r.returncode == 2 and "--rate 0" in r.stderr, "servo_peer: --rate 0 refused with exit 2",
          "exit %d: %s" % (r.returncode, r.stderr))
    r = subprocess.run([peer, plan], capture_output=True, text=True, timeout=10)
    check(r.returncode == 2 and "usage" in r.stderr, "servo_peer: no --can: usage, exit 2",
          "exit %d: %s" % (r.returncode, r.stderr))
    r = subprocess.run([peer, "--can", "fd:99", plan], capture_output=True, text=True, timeout=10)
    check(r.returncode == 1 and "fd:99" in r.stderr, "servo_peer: --can fd:99 not open: exit 1, the link named",
          "exit %d: %s" % (r.returncode, r.stderr))


def executive_lockstep(build, plan, scratch):
    out = os.path.join(scratch, "lockstep")
    r = subprocess.run([sys.executable, os.path.join(REPO, "tools", "dev", "replay_local.py"),
                        os.path.join(REPO, "tests", "hil", "one_piece.yaml"), plan, "--rate", str(RATE_HZ),
                        "--peer", os.path.join(build, "bench", "servo_peer"), "--out", out],
                       capture_output=True, text=True, timeout=300, env=dict(os.environ, BUILD=build))
    elog = open(os.path.join(out, "executive.log")).read() if os.path.exists(os.path.join(out, "executive.log")) else ""
    plog = open(os.path.join(out, "sim.log")).read() if os.path.exists(os.path.join(out, "sim.log")) else ""
    m = re.search(r"final state (\S+); ticks (\d+)", elog)
    check(r.returncode == 0 and m and m.group(1) == "DONE",
          "executive lockstep against servo_peer: DONE", "exit %d: %s" % (r.returncode, (elog + r.stderr)[-400:]))
    check("does not report a stall" not in elog and "pick" in open(plan).read(),
          "executive: the pick sees the gripper's stall", elog[-300:])
    # The executive closes the link right after its last SYNC, so the answer
    # to that one may find the link closed: every SYNC is read, and all but
    # at most that last one answered.
    pm = re.search(r"(\d+) SYNCs answered, (\d+) after the link closed, (\d+) frames in \((\d+) rejected\)", plog)
    tx = re.search(r"CAN rx (\d+) \(rejected (\d+)\D.* tx (\d+)", elog)
    check(m and pm and tx and int(pm.group(1)) + int(pm.group(2)) == int(m.group(2)) and int(pm.group(2)) <= 1 and
          int(pm.group(3)) == int(tx.group(3)) and pm.group(4) == "0" and tx.group(2) == "0",
          "servo_peer read every frame and SYNC of the executive and answered all but at most the last, "
          "no frame rejected on either side",
          "%s | %s" % (plog.strip(), elog[-200:]))


def main():
    build = os.path.join(REPO, os.environ.get("BUILD", "build"))   # an absolute BUILD stays as it is
    peer = os.path.join(build, "bench", "servo_peer")
    plan = os.path.join(REPO, "tests", "wpf", "good", "one_piece.wpf")
    db = cantools.database.load_file(os.path.join(REPO, "msgs", "ur5e_hil.dbc"), strict=True)
    if not check(os.access(peer, os.X_OK), "servo_peer built", peer):
        return 1
    scratch = tempfile.mkdtemp(prefix="servo-peer-", dir=build)
    protocol(peer, plan, db)
    bad_input(peer, plan, scratch)
    executive_lockstep(build, plan, scratch)
    if taplib.failures == 0:
        subprocess.run(["rm", "-rf", scratch])
    else:
        print("# scratch kept: %s" % scratch)
    return taplib.exit_status()


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Development replay: the real sim and the real executive (lockstep, or real time with --realtime), joined
by a socketpair instead of a CAN bus.

    python3 tools/dev/replay_local.py SCENE PLAN [--out DIR] [--lcm-log] [--lcm-url URL] [--lcm-netns]
                                      [--no-html] [--rate HZ] [--realtime] [--sim-arg ARG] [--exec-arg ARG]
                                      [--exec-env NAME=VALUE] [--exec-cpu N] [--sim-cpu N]
                                      [--sim-fifo PRIO] [--stop-after S] [--sim-prefix CMD] [--peer PROG]

Why: on a host without vcan the only bus is the TCG VM, where a formation
takes minutes; natively the same lockstep replay takes seconds, which is what
diagnosing a placement needs. Both programs run their normal code, with
`--can fd:N` (an inherited SOCK_SEQPACKET socket that carries whole CAN_MTU
frames) in place of an interface. This is NOT the hardware-in-the-loop test:
nothing else hears the link (no candump, no third node, no bus timing). The
tests and `make hil` use a real vcan interface.

--lcm-log records every LCM channel with Debian's lcm-logger into OUT/lcm.log;
everything then runs in a private network namespace (unshare -n, loopback
multicast, ttl=0) so no LCM traffic leaves the machine.

With --lcm-log it also writes OUT/replay.html, the interactive 3D replay
of the run (tools/viz/replay_page.sh; --no-html: not).

--lcm-url URL makes both programs publish on URL without creating a namespace:
for a caller that is already inside a private one and listens there itself
(tests/viz/test_spy.sh runs lcm-spy and lcm-logger beside the replay). It is
refused unless the current network namespace has no interface but lo and a
udpm URL has ttl=0. With --lcm-log as well, the logger records URL (in the
namespace --lcm-log makes).

--lcm-netns makes both programs publish on udpm://239.255.76.67:7667?ttl=0 in
a private network namespace made for the replay (as --lcm-log, without the
logger): the executive's real LCM I/O, nobody else listening (make bench).

--exec-env NAME=VALUE (repeatable) is set in the executive's environment only
(e.g. LD_PRELOAD of bench's heap-call counter). --exec-cpu N / --sim-cpu N pin
the executive / the sim to CPU N (sched_setaffinity before exec); --sim-fifo
PRIO runs the sim at SCHED_FIFO PRIO, so that on a loaded machine the sim (the
stand-in for hardware) is not descheduled for tens of ms (the executive's
real-time mode faults after 50 ticks without feedback).

--stop-after S sends SIGINT to the executive after S s of wall time: a
shortened replay that ends by the executive's signal path (FAULT "stopped by
signal", the hold, exit 1).

--sim-prefix CMD runs the sim under CMD (split like a shell), e.g. 'valgrind
--tool=callgrind --callgrind-out-file=/tmp/cg.out': instruction counts of the
sim's physics on a real plan (lockstep waits for it).

--peer PROG runs PROG in the sim's place (PROG --can fd:N PLAN --rate HZ):
build/bench/servo_peer, the arm and gripper nodes as ideal servos, so that
bench section 2 can time the executive's loop without the sim's physics on
the machine. No report.json then; --sim-arg goes to PROG.

--canfault ARGS puts build/bin/canfault between the two (a second
socketpair; its fault options, e.g. '--dup 10 --reorder 10 --seed 13', the
executive's side is -a): a bus fault of the faults test without the VM.

Writes OUT/report.json, OUT/sim.log, OUT/executive.log, OUT/status. Exit
status: the executive's if nonzero, else the sim's, else 4 when the sim's
report has a piece more than 2 mm / 2 deg off its goal or a blow-up (the
executive's own end-of-run check needs LCM: --lcm-log, --lcm-netns; this is
the same judgement for a replay without it), saying which; else 0.
--no-verify leaves both checks out, for timing runs of a plan on a scene it
was not made for (make bench).
"""
import argparse
import json
import os
import shlex
import signal
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "pylib"))
import assembly_verdict  # noqa: E402  (the 2 mm / 2 deg judge, one copy)

LCM_URL = "udpm://239.255.76.67:7667?ttl=0"
NETDEV = "/proc/self/net/dev"   # the interfaces of this process's network namespace
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def netns_setup():
    for cmd in (["ip", "link", "set", "lo", "up"], ["ip", "link", "set", "lo", "multicast", "on"],
                ["ip", "route", "add", "224.0.0.0/4", "dev", "lo"]):
        subprocess.run(cmd, check=True)


def netns_interfaces():
    """Names of the interfaces of the current network namespace."""
    with open(NETDEV) as f:
        return [line.split(":", 1)[0].strip() for line in f.readlines()[2:] if ":" in line]


def check_lcm_url(url):
    """Why URL may not be used here, or None: LCM must not leave the machine."""
    others = [i for i in netns_interfaces() if i != "lo"]
    if others:
        return ("this network namespace has interfaces besides lo (%s): run inside a private one "
                "(unshare -n, lo up, multicast on, route 224.0.0.0/4 dev lo)" % ", ".join(others))
    if url.startswith("udpm://") and "ttl=0" not in url.split("?", 1)[-1].split("&"):
        return "a udpm URL needs ttl=0 (e.g. %s)" % LCM_URL
    return None


def report_verdict(path):
    """None when the sim's report shows the plan's structure built, else why not."""
    try:
        r = json.load(open(path))
    except (OSError, ValueError) as e:
        return "no readable sim report %s (%s)" % (path, e)
    return assembly_verdict.report_verdict(r)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scene")
    ap.add_argument("plan")
    ap.add_argument("--out", default=None, help="output directory (default build/dev/<plan>)")
    ap.add_argument("--lcm-log", action="store_true", help="record LCM into OUT/lcm.log (private netns)")
    ap.add_argument("--lcm-url", default=None, metavar="URL",
                    help="both programs publish on URL, in the current (private) network namespace")
    ap.add_argument("--rate", type=int, default=500, help="executive rate [Hz] (default 500)")
    ap.add_argument("--realtime", action="store_true",
                    help="real-time mode: the executive paced by the clock, the sim by the wall clock (no --lockstep)")
    ap.add_argument("--sim-arg", action="append", default=[], help="extra sim argument (repeatable)")
    ap.add_argument("--exec-arg", action="append", default=[], help="extra executive argument (repeatable)")
    ap.add_argument("--lcm-netns", action="store_true",
                    help="both programs publish LCM in a private network namespace (no logger)")
    ap.add_argument("--exec-env", action="append", default=[], metavar="NAME=VALUE",
                    help="set in the executive's environment only (repeatable)")
    ap.add_argument("--exec-cpu", type=int, default=None, metavar="N", help="pin the executive to CPU N")
    ap.add_argument("--sim-cpu", type=int, default=None, metavar="N", help="pin the sim to CPU N")
    ap.add_argument("--sim-fifo", type=int, default=None, metavar="PRIO",
                    help="run the sim at SCHED_FIFO priority PRIO (real time: a sim that is never descheduled)")
    ap.add_argument("--stop-after", type=float, default=None, metavar="S",
                    help="send SIGINT to the executive after S s of wall time (its signal path: FAULT, hold, exit)")
    ap.add_argument("--sim-prefix", default="", metavar="CMD",
                    help="run the sim under CMD, e.g. 'valgrind --tool=callgrind' (split like a shell)")
    ap.add_argument("--peer", default=None, metavar="PROG",
                    help="run PROG (e.g. build/bench/servo_peer) in the sim's place: PROG --can fd:N PLAN --rate HZ")
    ap.add_argument("--canfault", default=None, metavar="ARGS",
                    help="put build/bin/canfault between them (its fault options, split like a shell, e.g. "
                         "'--dup 10 --reorder 10 --seed 13'; a = the executive's side); its counters in OUT/canfault.txt")
    ap.add_argument("--no-html", action="store_true", help="with --lcm-log: no OUT/replay.html")
    ap.add_argument("--no-verify", action="store_true",
                    help="timing runs whose plan is not the scene's: no end-of-run check (executive --verify off, "
                         "no report verdict)")
    ap.add_argument("--in-netns", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    exec_env = dict(os.environ)
    for kv in a.exec_env:
        name, eq, value = kv.partition("=")
        if not eq or not name:
            print("replay_local: error: --exec-env %r: expected NAME=VALUE" % kv, file=sys.stderr)
            return 2
        exec_env[name] = value
    ncpu = os.cpu_count() or 1
    for opt, cpu in (("--exec-cpu", a.exec_cpu), ("--sim-cpu", a.sim_cpu)):
        if cpu is not None and not 0 <= cpu < ncpu:
            print("replay_local: error: %s %d: this machine has CPUs 0..%d" % (opt, cpu, ncpu - 1), file=sys.stderr)
            return 2
    if a.sim_fifo is not None and not 1 <= a.sim_fifo <= 99:
        print("replay_local: error: --sim-fifo %d: SCHED_FIFO priorities are 1..99" % a.sim_fifo, file=sys.stderr)
        return 2
    if a.lcm_netns and a.lcm_url is not None:
        print("replay_local: error: --lcm-netns and --lcm-url exclude each other", file=sys.stderr)
        return 2

    if (a.lcm_log or a.lcm_netns) and not a.in_netns:
        # Re-run ourselves in a private network namespace.
        argv = [sys.executable, os.path.abspath(__file__), "--in-netns"] + sys.argv[1:]
        rc = subprocess.call(["unshare", "-n", "--"] + argv)
        if a.lcm_log and not a.no_html:
            # the interactive replay page of the run (tools/viz/README.md), outside the namespace
            build = os.environ.get("BUILD", "build")
            out = a.out or os.path.join(REPO, build, "dev", os.path.splitext(os.path.basename(a.plan))[0])
            subprocess.call(["bash", os.path.join(REPO, "tools", "viz", "replay_page.sh"), a.scene, a.plan, out])
        return rc
    if a.in_netns:
        netns_setup()
    lcm_url = a.lcm_url or LCM_URL
    if a.lcm_url is not None:
        why = check_lcm_url(a.lcm_url)
        if why:
            print("replay_local: error: --lcm-url %s: %s" % (a.lcm_url, why), file=sys.stderr)
            return 2
    publish = a.lcm_log or a.lcm_netns or a.lcm_url is not None

    build = os.environ.get("BUILD", "build")
    bindir = os.path.join(REPO, build, "bin") if not os.path.isabs(build) else os.path.join(build, "bin")
    out = a.out or os.path.join(REPO, build, "dev", os.path.splitext(os.path.basename(a.plan))[0])
    os.makedirs(out, exist_ok=True)
    for f in ("report.json", "status", "lcm.log"):
        try:
            os.unlink(os.path.join(out, f))
        except FileNotFoundError:
            pass

    # SEQPACKET keeps frame boundaries and, unlike a bus, applies flow control.
    s_sim, s_exec = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
    gw_socks = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET) if a.canfault is not None else ()
    for s in (s_sim, s_exec) + tuple(gw_socks):
        s.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 1 << 20)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)

    rec = None
    if a.lcm_log:
        rec = subprocess.Popen(["/usr/bin/lcm-logger", "-q", "-f", "--lcm-url=" + lcm_url,
                                os.path.join(out, "lcm.log")],
                               stdout=subprocess.DEVNULL, stderr=open(os.path.join(out, "lcm-logger.log"), "w"))
        time.sleep(0.3)
    lock = [] if a.realtime else ["--lockstep"]
    sim_cmd = shlex.split(a.sim_prefix) + [os.path.join(bindir, "sim"), a.scene, "--can", "fd:%d" % s_sim.fileno()] + lock + [
               "--rate", str(a.rate), "--report", os.path.join(out, "report.json")]
    if publish:
        sim_cmd += ["--lcm", lcm_url]
    if a.peer:
        if not os.access(a.peer, os.X_OK):
            print("replay_local: error: --peer %s: not an executable file" % a.peer, file=sys.stderr)
            return 2
        sim_cmd = shlex.split(a.sim_prefix) + [a.peer, "--can", "fd:%d" % s_sim.fileno(), a.plan, "--rate",
                                               str(a.rate)]
    sim_cmd += a.sim_arg
    exec_cmd = [os.path.join(bindir, "executive"), "--can", "fd:%d" % s_exec.fileno(), a.plan] + lock + [
                "--rate", str(a.rate), "--realtime-priority", "try" if a.realtime else "off",
                "--recorder", os.path.join(out, "flight-recorder.txt")]
    exec_cmd += ["--lcm", lcm_url] if publish else ["--no-lcm"]
    exec_cmd += (["--verify", "off"] if a.no_verify else []) + a.exec_arg
    gw = None
    if a.canfault is not None:   # executive <-> s_exec | canfault | gw_socks <-> sim
        gw_exec, gw_sim = s_sim, gw_socks[0]
        s_sim = gw_socks[1]
        sim_cmd = ["fd:%d" % s_sim.fileno() if c == "fd:%d" % gw_exec.fileno() else c for c in sim_cmd]
        gw_cmd = [os.path.join(bindir, "canfault"), "-a", "fd:%d" % gw_exec.fileno(), "-b", "fd:%d" % gw_sim.fileno(),
                  "--stats", os.path.join(out, "canfault.txt")] + shlex.split(a.canfault)
        gw = subprocess.Popen(gw_cmd, stdout=subprocess.DEVNULL, stderr=open(os.path.join(out, "canfault.log"), "w"),
                              pass_fds=(gw_exec.fileno(), gw_sim.fileno()))
        gw_exec.close()
        gw_sim.close()
    t0 = time.monotonic()
    def pin(cpu, fifo=None):
        """What the child does before exec: CPU affinity and SCHED_FIFO (None: nothing)."""
        if cpu is None and fifo is None:
            return None

        def setup():
            if cpu is not None:
                os.sched_setaffinity(0, {cpu})
            if fifo is not None:
                os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(fifo))
        return setup
    with open(os.path.join(out, "sim.log"), "w") as sim_log:
        sim = subprocess.Popen(sim_cmd, stdout=sim_log, stderr=subprocess.STDOUT, pass_fds=(s_sim.fileno(),),
                               preexec_fn=pin(a.sim_cpu, a.sim_fifo))
    s_sim.close()
    # The executive waits for the nodes' heartbeats itself.
    with open(os.path.join(out, "executive.log"), "w") as exec_log:
        ex = subprocess.Popen(exec_cmd, stdout=exec_log, stderr=subprocess.STDOUT, pass_fds=(s_exec.fileno(),),
                              env=exec_env, preexec_fn=pin(a.exec_cpu))
    s_exec.close()
    if a.stop_after is not None:
        try:
            ex.wait(timeout=max(0.0, a.stop_after - (time.monotonic() - t0)))
        except subprocess.TimeoutExpired:
            ex.send_signal(signal.SIGINT)
    exec_rc = ex.wait()
    try:
        sim_rc = sim.wait(timeout=5)  # the sim ends by itself at the end of the plan
    except subprocess.TimeoutExpired:
        sim.send_signal(2)
        sim_rc = sim.wait(timeout=10)
    if gw:
        gw.send_signal(signal.SIGINT)
        gw.wait(timeout=10)
    if rec:
        rec.send_signal(2)
        rec.wait(timeout=10)
    wall = time.monotonic() - t0
    with open(os.path.join(out, "status"), "w") as f:
        f.write("executive=%d\nsim=%d\nwall_s=%.1f\n" % (exec_rc, sim_rc, wall))
    print("replay_local: executive %d, sim %d, %.1f s wall; %s" % (exec_rc, sim_rc, wall, out))
    if exec_rc != 0 or sim_rc != 0:
        return exec_rc if exec_rc != 0 else sim_rc
    if not a.peer and not a.no_verify:   # servo_peer writes no report
        why = report_verdict(os.path.join(out, "report.json"))
        if why:
            print("replay_local: FAILED: the executive ended DONE, but the sim's report says: " + why, file=sys.stderr)
            return 4
    return 0


if __name__ == "__main__":
    sys.exit(main())

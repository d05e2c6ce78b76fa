#!/usr/bin/env python3
"""TAP: the scheduling of the real executive's threads and its PM QoS request (executive/rt.h).

With --realtime-priority enforce the loop's thread runs at SCHED_FIFO
RT_FIFO_PRIORITY and liblcm's receive thread (started by lcm_subscribe, woken
by every datagram on the LCM group, the executive's own telemetry included)
at SCHED_FIFO below it, so that it can never hold up a tick; with
--realtime-priority off every thread stays SCHED_OTHER. With enforce it also
holds /dev/cpu_dma_latency open with 0 us while it runs; with off it does
not. Read from
/proc/PID/task/TID/stat of a running executive (the kernel's view, not the
program's), during its start-up wait: a socketpair stands for the bus (drained
here, no sim), LCM runs in a private network namespace (loopback multicast,
ttl=0). Skipped where SCHED_FIFO is not permitted."""
import os
import re
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LCM_URL = "udpm://239.255.76.67:7667?ttl=0"
PLAN = os.path.join(REPO, "tests", "wpf", "good", "one_piece.wpf")
SCHED_OTHER, SCHED_FIFO = 0, 1   # the kernel's policy numbers (sched.h)
QOS = "/dev/cpu_dma_latency"     # the PM QoS request the loop holds (executive/rt.h)

sys.path.insert(0, os.path.join(REPO, "tests"))
import taplib  # noqa: E402
from taplib import check  # noqa: E402


def rt_fifo_priority():
    """RT_FIFO_PRIORITY as executive/rt.h defines it."""
    with open(os.path.join(REPO, "executive", "rt.h")) as f:
        m = re.search(r"^#define RT_FIFO_PRIORITY (\d+)", f.read(), re.M)
    return int(m.group(1))


def thread_sched(pid):
    """{tid: (policy, rt_priority)} from /proc/PID/task/*/stat (fields 41 and 40, counted from 1)."""
    out = {}
    for tid in os.listdir("/proc/%d/task" % pid):
        try:
            with open("/proc/%d/task/%s/stat" % (pid, tid)) as f:
                s = f.read()
        except FileNotFoundError:
            continue
        fields = s[s.rindex(")") + 2:].split()   # fields from 3 on (state) after "pid (comm)"
        out[int(tid)] = (int(fields[41 - 3]), int(fields[40 - 3]))
    return out


def held_files(pid):
    """The paths the process has open (/proc/PID/fd links)."""
    out = []
    for fd in os.listdir("/proc/%d/fd" % pid):
        try:
            out.append(os.readlink("/proc/%d/fd/%s" % (pid, fd)))
        except OSError:
            continue
    return out


def pm_qos_now():
    """The kernel's current cpu_dma_latency target [us] (a read of the device gives the aggregate)."""
    with open(QOS, "rb") as f:
        return struct.unpack("i", f.read(4))[0]


def drain(sock, stop):
    """Read the executive's frames so that its writes never block (nobody else is on this link)."""
    sock.settimeout(0.05)
    while not stop.is_set():
        try:
            if not sock.recv(64):
                return
        except socket.timeout:
            continue
        except OSError:
            return


def start(rt_mode, out_dir):
    s_exec, s_here = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
    stop = threading.Event()
    th = threading.Thread(target=drain, args=(s_here, stop), daemon=True)
    th.start()
    log = open(os.path.join(out_dir, "executive-%s.log" % rt_mode), "w+")
    build = os.environ.get("BUILD", "build")
    cmd = [os.path.join(REPO, build, "bin", "executive"), "--can",
           "fd:%d" % s_exec.fileno(), PLAN, "--rate", "1000", "--realtime-priority", rt_mode, "--lcm", LCM_URL,
           "--recorder", os.path.join(out_dir, "recorder-%s.txt" % rt_mode)]
    p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, pass_fds=(s_exec.fileno(),))
    s_exec.close()
    return p, log, s_here, stop, th


def wait_loop_started(p, log, timeout_s=10.0):
    """True once the executive printed its start line (set-up done, LCM open, priorities set)."""
    t_end = time.monotonic() + timeout_s
    while time.monotonic() < t_end and p.poll() is None:
        log.seek(0)
        if "real-time priority" in log.read():
            return True
        time.sleep(0.02)
    return False


def stop_it(p, log, s_here, stop, th):
    if p.poll() is None:
        p.send_signal(signal.SIGINT)
    try:
        rc = p.wait(timeout=10)   # it leaves at once: nothing was started, nothing to hold
    except subprocess.TimeoutExpired:
        p.kill()
        rc = p.wait()
    stop.set()
    th.join(timeout=5)
    s_here.close()
    log.seek(0)
    text = log.read()
    log.close()
    return rc, text


def main():
    if os.environ.get("RT_THREADS_IN_NETNS") != "1":
        env = dict(os.environ, RT_THREADS_IN_NETNS="1")
        return subprocess.call(["unshare", "-n", "--", sys.executable, os.path.abspath(__file__)], env=env)
    for cmd in (["ip", "link", "set", "lo", "up"], ["ip", "link", "set", "lo", "multicast", "on"],
                ["ip", "route", "add", "224.0.0.0/4", "dev", "lo"]):
        if subprocess.run(cmd).returncode != 0:
            print("not ok - rt threads: cannot set up the namespace loopback for multicast (%s)" % " ".join(cmd))
            return 1
    loop_prio = rt_fifo_priority()
    with tempfile.TemporaryDirectory(prefix="rt-threads-") as d:
        # enforce: the loop at RT_FIFO_PRIORITY, every other thread FIFO below it.
        p, log, s_here, stop, th = start("enforce", d)
        started = wait_loop_started(p, log)
        sched = thread_sched(p.pid) if p.poll() is None else {}
        files = held_files(p.pid) if p.poll() is None else []
        qos_running = pm_qos_now() if os.path.exists(QOS) and p.poll() is None else None
        rc, text = stop_it(p, log, s_here, stop, th)
        if not started and "sched_setscheduler" in text and "Operation not permitted" in text:
            print("ok - rt threads: loop FIFO %d, receive thread below it # SKIP SCHED_FIFO not permitted here"
                  % loop_prio)
            return 0
        if not check(started and sched, "enforce: the executive started its loop (with LCM)", text[-400:]):
            return 1
        main_s = sched.get(p.pid)
        check(main_s == (SCHED_FIFO, loop_prio), "enforce: the loop's thread is SCHED_FIFO %d" % loop_prio,
              "policy, priority %s" % (main_s,))
        others = {t: s for t, s in sched.items() if t != p.pid}
        check(len(others) >= 1, "enforce: liblcm started its receive thread", str(sched))
        bad = {t: s for t, s in others.items() if s[0] != SCHED_FIFO or not 1 <= s[1] < loop_prio}
        check(others and not bad, "enforce: every other thread (liblcm's receive thread) is SCHED_FIFO below the "
              "loop, at 1..%d" % (loop_prio - 1), "%s (loop %d)" % (others, loop_prio))
        check(QOS in files and qos_running == 0 and "%s 0 us held" % QOS in text,
              "enforce: it holds the PM QoS request %s = 0 us while it runs (the kernel's target reads 0)" % QOS,
              "open: %s; target %s; %s" % (QOS in files, qos_running, text[-200:]))
        check(rc == 1 and "stopped by signal 2" in text and "before start-up: nothing to hold" in text,
              "enforce: SIGINT while waiting for the nodes ends it at once (FAULT, nothing to hold, exit 1)",
              "exit %s: %s" % (rc, text[-300:]))
        # off: nothing changes the scheduling.
        p, log, s_here, stop, th = start("off", d)
        started = wait_loop_started(p, log)
        sched = thread_sched(p.pid) if p.poll() is None else {}
        files = held_files(p.pid) if p.poll() is None else None
        rc, text = stop_it(p, log, s_here, stop, th)
        check(files is not None and QOS not in files and "%s 0 us not held" % QOS in text,
              "off: no PM QoS request", "%s; %s" % (files, text[-200:]))
        check(started and len(sched) >= 2 and all(s == (SCHED_OTHER, 0) for s in sched.values()),
              "off: every thread stays SCHED_OTHER", "%s: %s" % (sched, text[-300:]))
        check(rc == 1 and "before start-up: nothing to hold" in text, "off: SIGINT while waiting ends it at once",
              "exit %s: %s" % (rc, text[-300:]))
    return 1 if taplib.failures else 0


if __name__ == "__main__":
    sys.exit(main())

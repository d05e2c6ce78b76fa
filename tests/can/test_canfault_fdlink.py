#!/usr/bin/env python3
"""tools/canfault on the host, without a bus: both sides are fd:N links (the
shared msgs/can/can_link), each one end of a SOCK_SEQPACKET socketpair whose
other end this test holds.

Checks: frames pass both ways in order; --drop in one direction drops about
the asked share there and none in the other, and the counts add up
(rx = forwarded + dropped; what arrives = forwarded); a CAN FD sized datagram
is counted as rejected_size, not forwarded; the same seed drops the same
frames, another seed others; a bad spec is refused with a message naming the
option and the spec. The expected counts come from what this test sent and
read, not from canfault's own output."""
import os
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time

BUILD = os.environ.get("BUILD", "build")
CANFAULT = os.path.join(BUILD, "bin", "canfault")
CAN_MTU = 16
CANFD_MTU = 72
N_A2B = 600
N_B2A = 60
N_CLOSE = 200
DROP_PCT = 20.0

failures = 0


def res(ok, name, why=""):
    global failures
    if ok:
        print("ok - %s" % name)
    else:
        failures += 1
        print("not ok - %s: %s" % (name, why))
    sys.stdout.flush()


def frame(can_id, seq):
    # struct can_frame: id u32, dlc u8, 3 pad bytes, 8 data bytes
    return struct.pack("<IB3x8s", can_id, 4, struct.pack("<I", seq) + b"\0" * 4)


def unpack(data):
    can_id, dlc, payload = struct.unpack("<IB3x8s", data)
    return can_id, dlc, struct.unpack("<I", payload[:4])[0]


def reader(sock, out, stop):
    """Collect frames until stop is set and the link has been quiet 0.3 s."""
    sock.settimeout(0.05)
    quiet_since = time.monotonic()
    while True:
        try:
            data = sock.recv(256)
        except socket.timeout:
            if stop.is_set() and time.monotonic() - quiet_since > 0.3:
                return
            continue
        if not data:
            return
        quiet_since = time.monotonic()
        out.append(data)


def start_gateway(tmp, tag, fault_args):
    """canfault between two socketpairs, once it says it is ready: (process, a's end, b's end, its log)."""
    a_ext, a_gw = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
    b_ext, b_gw = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
    ready = os.path.join(tmp, "%s.ready" % tag)
    cmd = [CANFAULT, "-a", "fd:%d" % a_gw.fileno(), "-b", "fd:%d" % b_gw.fileno(), "--ready", ready] + fault_args
    err = open(os.path.join(tmp, "%s.log" % tag), "w+")
    p = subprocess.Popen(cmd, pass_fds=[a_gw.fileno(), b_gw.fileno()], stderr=err)
    a_gw.close()
    b_gw.close()
    t0 = time.monotonic()
    while not os.path.exists(ready) and p.poll() is None and time.monotonic() - t0 < 10:
        time.sleep(0.01)
    return p, a_ext, b_ext, err


def run_gateway(seed, tmp, tag):
    stats = os.path.join(tmp, "%s.stats" % tag)
    p, a_ext, b_ext, err = start_gateway(tmp, tag, ["--seed", str(seed), "--dir", "a2b", "--drop", str(DROP_PCT),
                                                    "--stats", stats])
    got_b, got_a = [], []
    stop = threading.Event()
    threads = [threading.Thread(target=reader, args=(b_ext, got_b, stop)),
               threading.Thread(target=reader, args=(a_ext, got_a, stop))]
    for t in threads:
        t.start()
    a_ext.send(b"\x55" * CANFD_MTU)          # not a classic frame: rejected, not forwarded
    for i in range(N_A2B):
        a_ext.send(frame(0x181, i))
        if i % 10 == 0:
            b_ext.send(frame(0x201, i // 10))
    stop.set()
    for t in threads:
        t.join(20)
    p.send_signal(signal.SIGTERM)
    try:
        rc = p.wait(10)
    except subprocess.TimeoutExpired:
        p.kill()
        rc = p.wait()
    err.seek(0)
    log = err.read()
    kv = {}
    if os.path.exists(stats):
        for line in open(stats):
            k, _, v = line.strip().partition("=")
            kv[k] = int(v)
    a_ext.close()
    b_ext.close()
    return rc, kv, [unpack(d) for d in got_b], [unpack(d) for d in got_a], log


def closing_side(tmp):
    """Side a sends N_CLOSE frames at once and closes, as the executive does at
    its end; with every frame reordered (held until the next one) the last is
    still held when a hangs up. Returns (rc, frames read at b until its EOF)."""
    p, a_ext, b_ext, _ = start_gateway(tmp, "close", ["--seed", "3", "--dir", "a2b", "--reorder", "100",
                                                      "--hold-ms", "10000"])
    for i in range(N_CLOSE):   # more than one wake-up's drain, queued before canfault reads
        a_ext.send(frame(0x701, i))
    a_ext.close()
    got = []
    b_ext.settimeout(10)
    try:
        while True:
            d = b_ext.recv(256)
            if not d:
                break
            got.append(unpack(d))
    except socket.timeout:
        pass
    try:
        rc = p.wait(10)
    except subprocess.TimeoutExpired:
        p.kill()
        rc = p.wait()
    b_ext.close()
    return rc, got


def main():
    with tempfile.TemporaryDirectory(prefix="canfault_fdlink.") as tmp:
        rc, st, got_b, got_a, log = run_gateway(7, tmp, "s7")
        res(rc == 0 and st, "canfault over two fd: links starts, runs and ends on SIGTERM with its stats",
            "rc %d, stats %s, log: %s" % (rc, st, log.strip()[-300:]))
        seq_b = [s for (i, d, s) in got_b if i == 0x181]
        res(len(got_b) == len(seq_b) and all(d == 4 for (_, d, _) in got_b) and seq_b == sorted(seq_b)
            and len(set(seq_b)) == len(seq_b) and all(0 <= s < N_A2B for s in seq_b),
            "a2b: only the sent frames arrive, whole, in order, none twice (%d of %d)" % (len(seq_b), N_A2B),
            "ids %s" % sorted(set(i for (i, _, _) in got_b)))
        dropped = N_A2B - len(seq_b)
        mean = N_A2B * DROP_PCT / 100
        sigma = (N_A2B * DROP_PCT / 100 * (1 - DROP_PCT / 100)) ** 0.5
        res(abs(dropped - mean) <= 5 * sigma,
            "a2b: %d of %d dropped, within 5 sigma of %.0f %%" % (dropped, N_A2B, DROP_PCT), "dropped %d" % dropped)
        res(st.get("a2b_rx") == N_A2B and st.get("a2b_forwarded") == len(seq_b) and st.get("a2b_dropped") == dropped
            and st.get("a2b_rejected_size") == 1,
            "a2b stats match what was sent and read (rx %d, forwarded %d, dropped %d, 1 CAN FD datagram rejected)"
            % (N_A2B, len(seq_b), dropped), "stats %s" % st)
        seq_a = [s for (i, _, s) in got_a if i == 0x201]
        res(seq_a == list(range(N_B2A)) and len(got_a) == N_B2A and st.get("b2a_dropped") == 0
            and st.get("b2a_forwarded") == N_B2A,
            "b2a (no faults selected): all %d frames, in order" % N_B2A,
            "got %d (%s), stats %s" % (len(got_a), seq_a[:10], st))

        rc2, st2, got_b2, _, _ = run_gateway(7, tmp, "s7b")
        rc3, st3, got_b3, _, _ = run_gateway(8, tmp, "s8")
        res(rc2 == 0 and got_b2 == got_b, "the same seed drops the same frames (%d kept)" % len(got_b2),
            "rc %d, %d vs %d frames" % (rc2, len(got_b2), len(got_b)))
        res(rc3 == 0 and got_b3 != got_b and len(got_b3) > 0, "another seed drops other frames",
            "rc %d, identical output" % rc3)

        rc, got = closing_side(tmp)
        seqs = sorted(s for (_, _, s) in got)
        res(rc == 0 and seqs == list(range(N_CLOSE)),
            "a peer that closes: its last %d frames (the last one held by --reorder) all reach the other side, "
            "then canfault ends" % N_CLOSE, "rc %d, %d of %d arrived" % (rc, len(got), N_CLOSE))

    for spec, want in (("fd:x", "canfault: -a fd:x: expected fd:N with N a file descriptor number"),
                       ("fd:99999", "canfault: -a fd:99999: not an open socket: getsockopt(SO_TYPE): ")):
        p = subprocess.run([CANFAULT, "-a", spec, "-b", "fd:99998"], capture_output=True, text=True, timeout=10)
        res(p.returncode == 1 and want in p.stderr, "bad spec %s refused: exit 1, message names -a and the spec" % spec,
            "rc %d, stderr %r" % (p.returncode, p.stderr))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

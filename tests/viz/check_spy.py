#!/usr/bin/env python3
"""Checks of tests/viz/test_spy.sh: what lcm-spy showed (its channel table and
the object in each channel's viewer, dumped by the SpyProbe agent) against
the log recorded beside it (lcm-logger) or replayed into it, decoded here
independently with the lcm Python module and the lcm-gen --python types; the
rates lcm-spy showed while the screenshot was taken; and the screenshot.

    check_spy.py ARTDIR LCM_CHANNELS.md LOG     the checks
    check_spy.py --published LCM_CHANNELS.md    channels the sim or the executive publish
    check_spy.py --steady LOG LCM_CHANNELS.md   documented channels of LOG that come
                                                at >= STEADY_HZ over the whole log
    check_spy.py --udp-stats OUT SPY_PID [LOGGER_PID]
                                                the namespace's UDP counters and those
                                                of lcm-spy's (lcm-logger's) socket

Environment: VIZ_SPY_MODE=live (a live replay of the programs: every channel
they publish by LCM_CHANNELS.md must be in the log) or log (a given log: the
documented channels it has are checked; every channel it has must be
documented).
"""
import os
import re
import struct
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "tools", "viz"))
import vizlib as V  # noqa: E402

import lcm  # noqa: E402
import ur5e_msgs  # noqa: E402

sys.path.insert(0, os.path.join(here, ".."))
import taplib  # noqa: E402
from taplib import check  # noqa: E402


# The programs whose channels the live replay must show (the Publisher
# column of LCM_CHANNELS.md).
PROGRAMS = ("sim", "executive")
# lcm's own transport self-test (lcm_create of a udpm URL publishes it, no
# LCM type): lcm-spy lists it as undecodable; it is no channel of ours.
LCM_SELF_TEST = "LCM_SELF_TEST"
STEADY_HZ = 2.0   # --steady: a channel this frequent shows a nonzero rate each second


def documented_channels(md):
    """(channel, type, publisher) from the table of msgs/LCM_CHANNELS.md."""
    out = []
    for line in open(md):
        m = re.match(r"^\|\s*`([A-Z0-9_]+)`\s*\|\s*`([a-z0-9_]+)`\s*\|([^|]*)\|", line)
        if m:
            out.append((m.group(1), m.group(2), m.group(3).strip()))
    return out


def published_by_programs(md):
    return [c for c, _, pub in documented_channels(md) if pub in PROGRAMS]


def steady_channels(log_path, md):
    documented = {c for c, _, _ in documented_channels(md)}
    times = {}
    for ev in lcm.EventLog(log_path, "r"):
        times.setdefault(ev.channel, []).append(ev.timestamp)
    t_all = [t for ts in times.values() for t in ts]
    span_s = (max(t_all) - min(t_all)) / 1e6 if t_all else 0.0
    return sorted(c for c, ts in times.items()
                  if c in documented and span_s > 0 and len(ts) / span_s >= STEADY_HZ)


def read_tsv(path):
    rows = [l.rstrip("\n").split("\t") for l in open(path, encoding="utf-8")]
    return rows[0], rows[1:]


def same_value(java_text, py_value):
    """Compare the agent's text of a field with the Python-decoded value."""
    if isinstance(py_value, (list, tuple)):
        flat = []

        def walk(v):
            if isinstance(v, (list, tuple)):
                for x in v:
                    walk(x)
            else:
                flat.append(v)
        walk(py_value)
        parts = java_text.split(" ") if java_text else []
        # string arrays: empty strings vanish in the space-joined text
        if flat and all(isinstance(x, str) for x in flat):
            return " ".join(flat).split() == java_text.split()
        return len(parts) == len(flat) and all(same_value(p, x) for p, x in zip(parts, flat))
    if isinstance(py_value, str):
        return java_text == py_value
    if isinstance(py_value, bool):
        return java_text == str(py_value).lower()
    try:
        return float(java_text) == float(py_value)   # Java's toString round-trips a double
    except ValueError:
        return False


def udp_stats(out, spy_pid, logger_pid=None):
    """The namespace's UDP counters (/proc/net/snmp) and, for the sockets of
    lcm-spy's and lcm-logger's processes (their /proc/PID/fd), the kernel's
    per-socket drops and unread bytes (/proc/net/udp): written to OUT."""
    lines = [l.split() for l in open("/proc/net/snmp") if l.startswith("Udp:")]
    snmp = dict(zip(lines[0][1:], lines[1][1:]))
    sockets = {}
    for l in open("/proc/net/udp").readlines()[1:]:
        f = l.split()
        sockets[f[9]] = (int(f[4].split(":")[1], 16), int(f[-1]))   # inode: (rx_queue bytes, drops)

    def of(pid):
        rxq = drops = n = 0
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                link = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            m = re.match(r"socket:\[(\d+)\]", link)
            if m and m.group(1) in sockets:
                q, d = sockets[m.group(1)]
                rxq, drops, n = rxq + q, drops + d, n + 1
        return n, rxq, drops
    rows = [("out_datagrams", snmp["OutDatagrams"]), ("in_datagrams", snmp["InDatagrams"]),
            ("rcvbuf_errors", snmp["RcvbufErrors"]),
            ("spy_rcvbuf", open("/proc/sys/net/core/rmem_default").read().strip())]
    n, rxq, drops = of(spy_pid)
    if n == 0:
        raise SystemExit(f"udp-stats: process {spy_pid} has no UDP socket")
    rows += [("spy_sockets", n), ("spy_rx_queue", rxq), ("spy_drops", drops)]
    if logger_pid:
        n, rxq, drops = of(logger_pid)
        rows += [("logger_sockets", n), ("logger_rx_queue", rxq), ("logger_drops", drops)]
    V.write_atomic(out, "key\tvalue\n" + "".join(f"{k}\t{v}\n" for k, v in rows))


def main():
    if sys.argv[1:2] == ["--udp-stats"]:
        udp_stats(*sys.argv[2:5])
        return 0
    if sys.argv[1:2] == ["--published"]:
        print("\n".join(published_by_programs(sys.argv[2])))
        return 0
    if sys.argv[1:2] == ["--steady"]:
        print("\n".join(steady_channels(sys.argv[2], sys.argv[3])))
        return 0
    art, md, log_path = sys.argv[1:4]
    mode = os.environ.get("VIZ_SPY_MODE", "live")
    doc = documented_channels(md)
    check(len(doc) >= 6, "LCM_CHANNELS.md lists the channels", f"found {len(doc)}")
    chans = [(c, t) for c, t, _ in doc]
    types = {t: getattr(ur5e_msgs, t) for _, t in chans if hasattr(ur5e_msgs, t)}
    by_fp = {cls._get_packed_fingerprint(): cls for cls in types.values()}

    # Per channel: its count, its raw messages by utime (every type has
    # int64 utime first, right after the 8-byte fingerprint), its last one.
    counts, by_utime, last_raw = {}, {}, {}
    for ev in lcm.EventLog(log_path, "r"):
        counts[ev.channel] = counts.get(ev.channel, 0) + 1
        if ev.data[:8] in by_fp and len(ev.data) >= 16:
            by_utime.setdefault(ev.channel, {})[struct.unpack(">q", ev.data[8:16])[0]] = ev.data
            last_raw[ev.channel] = ev.data
    # Every channel of the log must be documented (lcm's self-test aside).
    extra = sorted(set(counts) - {c for c, _ in chans} - {LCM_SELF_TEST})
    check(not extra, "every channel of the log is documented in LCM_CHANNELS.md", ", ".join(extra))
    if mode == "live":
        published = published_by_programs(md)
        check(len(published) >= 5, "LCM_CHANNELS.md names the channels the sim and the executive publish",
              f"found {published}")
        for ch in published:
            check(counts.get(ch, 0) > 0, f"the programs published {ch} (recorded by lcm-logger)", "none in the log")
    missing = [c for c, _ in chans if c not in counts]
    if missing:
        print(f"# documented, not in this log: {', '.join(missing)}")
    chans = [(c, t) for c, t in chans if c in counts]

    # While the screenshot was taken: every awaited channel at a nonzero rate.
    # (The probe waits for that, opens the viewers, then writes live.tsv; the
    # test takes the screenshot right after it and notes whether the traffic
    # still ran then.)
    _, live = read_tsv(os.path.join(art, "live.tsv"))
    live_hz = {r[0]: r[3] for r in live}
    awaited = [l.strip() for l in open(os.path.join(art, "open")) if l.strip()]
    check(len(awaited) > 0, "channels awaited live", "none")
    for ch in awaited:
        hz = live_hz.get(ch)
        try:
            ok = hz is not None and float(hz) > 0
        except ValueError:
            ok = False
        check(ok, f"lcm-spy showed {ch} live at {hz} Hz at the screenshot", f"Hz column '{hz}'")
    shot_f = os.path.join(art, "shot")
    shot = open(shot_f).read().strip() if os.path.exists(shot_f) else "?"
    check(shot == "during", "the screenshot was taken while the traffic still flowed", f"'{shot}'")

    _, table = read_tsv(os.path.join(art, "table.tsv"))
    shown = {r[0]: r for r in table}

    # Every datagram sent in the namespace (the kernel's UDP OutDatagrams:
    # the programs, lcm's self-tests, the test's EXEC_COMMAND, or
    # lcm-logplayer) reached lcm-spy: counted in its table, or dropped by the
    # kernel at lcm-spy's socket because its receive buffer was full (UDP
    # multicast has no flow control; lcm-spy's buffer is the kernel default).
    udp = dict(read_tsv(os.path.join(art, "udp.tsv"))[1])
    out_dgrams, spy_drops, spy_rxq = int(udp["out_datagrams"]), int(udp["spy_drops"]), int(udp["spy_rx_queue"])
    spy_total = sum(int(r[2]) for r in table)
    print(f"# UDP in the namespace: {out_dgrams} datagrams sent; lcm-spy counted {spy_total}, its socket dropped "
          f"{spy_drops} (buffer {udp['spy_rcvbuf']} B); lcm-logger's socket dropped {udp.get('logger_drops', '-')}")
    if mode == "live":
        # lcm-logger's own self-test never reaches its log
        print(f"# lcm-logger recorded {sum(counts.values())} of the {out_dgrams - 1} datagrams it could have")
    check(spy_rxq == 0, "lcm-spy's socket had nothing left unread at the end", f"rx_queue {spy_rxq}")
    check(spy_total + spy_drops == out_dgrams, "every datagram sent reached lcm-spy (listed, or dropped by the kernel at its socket)",
          f"table {spy_total} + dropped {spy_drops} != sent {out_dgrams}")

    # Errors: lcm-spy counts an exception of its receive thread as
    # "Undecodable". One exception is not a decoding error: a message handed
    # to a viewer that lcm-spy has created but not yet put into its frame
    # (ObjectPanel.setObject asks for the frame: NullPointerException). The
    # probe notes the table right before and after its clicks; errors that
    # arose there are those; any other error is a decoding error.
    def errors_of(name):
        _, rows = read_tsv(os.path.join(art, name))
        return {r[0]: int(r[4]) for r in rows}
    window = {}
    for phase in ("open-live", "open-end"):
        before, after = errors_of(phase + "-before.tsv"), errors_of(phase + "-after.tsv")
        for ch in after:
            window[ch] = window.get(ch, 0) + after[ch] - before.get(ch, 0)
    if LCM_SELF_TEST in counts or LCM_SELF_TEST in shown:
        r = shown.get(LCM_SELF_TEST, ["", "-", "0"])
        print(f"# {LCM_SELF_TEST} (lcm's transport self-test, no LCM type): lcm-spy lists {r[2]} as "
              f"'{r[1]}', the log has {counts.get(LCM_SELF_TEST, 0)}")
    for ch, t in chans:
        r = shown.get(ch)
        if r is None:
            check(False, f"lcm-spy lists {ch}", f"not in its table ({', '.join(sorted(shown))})")
            continue
        check(r[1] == t, f"lcm-spy decodes {ch} as {t}", f"type column '{r[1]}'")
        n_spy, n_log = int(r[2]), counts.get(ch, 0)
        if mode == "live":
            # lcm-spy can only lack what its socket dropped; Debian's
            # lcm-logger may lack some too (liblcm queues at most 30 messages
            # per subscription and drops beyond that), so it bounds from below.
            check(n_log <= n_spy + spy_drops, f"lcm-spy received every {ch} message lcm-logger recorded"
                  + (f" (but for its socket's {spy_drops} drops)" if spy_drops else ""),
                  f"Num Msgs {n_spy}, the log has {n_log}, lcm-spy's socket dropped {spy_drops}")
        else:
            # the log is what lcm-logplayer sent
            check(n_spy <= n_log <= n_spy + spy_drops, f"lcm-spy received every {ch} message of the log"
                  + (f" (but for its socket's {spy_drops} drops)" if spy_drops else ""),
                  f"Num Msgs {n_spy}, the log has {n_log}, lcm-spy's socket dropped {spy_drops}")
        print(f"# {ch}: lcm-spy {n_spy}, log {n_log}")
        errs, raced = int(r[4]), window.get(ch, 0)
        check(errs == raced, f"lcm-spy decoded {ch} without errors"
              + (f" ({raced} while its viewer was being built)" if raced else ""),
              f"{errs} errors, {raced} of them while the viewer was being built")

    # What the viewers showed, live (while the traffic flowed) and at the
    # end, against the same message of the log (found by its utime): every
    # field equal. lcm-logger may lack a message (see above), so each channel
    # needs one of the two found, and none found may differ.
    def viewer_objects(name):
        _, rows = read_tsv(os.path.join(art, name))
        out = {}
        for r in rows:
            out.setdefault(r[0], {})[r[1]] = r[2] if len(r) > 2 else ""
        return out

    def differing(f, m):
        return [s for s in m.__slots__ if s not in f or not same_value(f[s], getattr(m, s))]

    views = {"live": viewer_objects("objects-live.tsv"), "end": viewer_objects("objects.tsv")}
    for ch, t in chans:
        cls = types[t]
        found, missing_from_log = [], []
        for when, objs in views.items():
            f = objs.get(ch)
            if f is None:
                if when == "end" or ch in awaited:
                    check(False, f"lcm-spy viewer of {ch} ({when})", "no viewer opened")
                continue
            if "#error" in f:
                check(False, f"lcm-spy viewer of {ch} ({when})", f["#error"])
                continue
            check(f.get("#class") == f"ur5e_msgs.{t}", f"lcm-spy viewer of {ch} shows a ur5e_msgs.{t} ({when})",
                  f.get("#class"))
            try:
                utime = int(f.get("utime", ""))
            except ValueError:
                utime = None
            raw = by_utime.get(ch, {}).get(utime)
            if raw is None:
                missing_from_log.append(f"{when}: utime {f.get('utime')}")
                continue
            m = cls.decode(raw)
            bad = differing(f, m)
            found.append(when)
            check(not bad and len(m.__slots__) > 0,
                  f"lcm-spy viewer of {ch} ({when}) shows all {len(m.__slots__)} fields of that message in the log",
                  "differ: " + ", ".join(f"{s} (spy '{f.get(s, '?')[:40]}', log {str(getattr(m, s))[:40]})"
                                         for s in bad[:4]))
            if when == "end":
                is_last = raw == last_raw.get(ch)
                if not is_last:
                    print(f"# lcm-spy's last {ch} is not the log's last (lcm-spy's socket dropped {spy_drops})")
                check(is_last or spy_drops > 0, f"lcm-spy viewer of {ch} (end) shows the log's last message",
                      "an earlier one, and lcm-spy's socket dropped nothing")
        if missing_from_log:
            print(f"# {ch}: not in the log (lcm-logger dropped it): {'; '.join(missing_from_log)}")
        check(found, f"a message lcm-spy's viewer of {ch} showed is in the log", "; ".join(missing_from_log))

    png = os.path.join(art, "spy.png")
    if not os.path.exists(png):
        check(False, "screenshot", f"{png} missing")
    else:
        w, h, colours, std = V.image_stats(png)
        check((w, h) == (1920, 1200), "screenshot is the whole 1920x1200 screen", f"{w}x{h}")
        check(colours >= 20 and std > 10.0, "screenshot is not blank", f"{colours} colours, grey std {std:.1f}")
    print(f"# {len(chans)} channels; screenshot {png}")
    return 1 if taplib.failures else 0


if __name__ == "__main__":
    sys.exit(main())

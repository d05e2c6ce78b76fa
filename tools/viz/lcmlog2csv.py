#!/usr/bin/env python3
"""An LCM log (lcm-logger's format) to CSV files, one per message type.

    lcmlog2csv.py LOG -o OUTDIR [--channels REGEX]

Reads the log with the lcm Python module and decodes every event with the
generated Python types of msgs/*.lcm (build/gen/python, `make viz`), chosen
by the message's fingerprint, not by the channel name. Writes, for each
type that occurs:

  joint_state.csv        one row per joint_state_t message (UR5E_JOINT_STATE
                         and SIM_JOINT_STATE; the channel is a column):
                         position_cmd/velocity_cmd/position/velocity/effort
                         J1..J6 and the gripper fields
  executive_status.csv   one row per executive_status_t (state as a name too)
  piece_poses.csv        one row per piece_poses_t; for each of V L T Z A B P,
                         then each of a scene's own parts seen in the log (in
                         letter order), x y z qw qx qy qz held at_rest (empty
                         when absent)
  sim_status.csv, executive_command.csv

Every row starts with log_utime (the logger's receive time, us), channel and
the message's own utime. Numbers are written with repr() (round-trip exact).
Events of unknown types are counted and reported, never silently dropped
(exit 0; the summary line on stderr names them). Exit 2 on a missing or
corrupt log. Each file is written to a temporary name and renamed.
"""
import argparse
import csv
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vizlib as V  # noqa: E402

JOINTS = ["J1", "J2", "J3", "J4", "J5", "J6"]


def _enum_names(cls, prefix):
    return {getattr(cls, a): a[len(prefix):] for a in dir(cls) if a.startswith(prefix)}


def _fmt(v):
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    return str(v)


def load_types():
    try:
        from ur5e_msgs import (executive_command_t, executive_status_t, joint_state_t, piece_poses_t,
                               sim_status_t)
    except ImportError as e:
        raise V.VizError(f"generated Python types missing in {V.GEN_PYTHON} ({e}): run `make viz`") from None
    return [joint_state_t, executive_status_t, piece_poses_t, sim_status_t, executive_command_t]


class Table:
    """A CSV's rows. `expand` (optional) turns the collected rows into the
    final header and rows once the whole log is read, for columns that
    depend on what the log holds (the own parts' names)."""
    def __init__(self, name, header, row_fn, expand=None):
        self.name, self.header, self.row_fn, self.expand = name, header, row_fn, expand
        self.rows = []

    def final(self):
        return self.expand(self.header, self.rows) if self.expand else (self.header, self.rows)


def tables(types):
    joint_state_t, executive_status_t, piece_poses_t, sim_status_t, executive_command_t = types
    state_names = _enum_names(executive_status_t, "STATE_")
    seg_names = _enum_names(executive_status_t, "SEGMENT_")
    cmd_names = _enum_names(executive_command_t, "CMD_")
    head = ["log_utime", "channel", "utime"]

    js_fields = ["position_cmd", "velocity_cmd", "position", "velocity", "effort"]
    js_grip = ["gripper_width_cmd", "gripper_rotation_cmd", "gripper_force_max", "gripper_width",
               "gripper_rotation", "gripper_force", "gripper_status"]

    def js_row(m):
        r = [m.source, m.tick]
        for f in js_fields:
            r += list(getattr(m, f))
        return r + [getattr(m, f) for f in js_grip]
    js_head = head + ["source", "tick"] + [f"{f}_{j}" for f in js_fields for j in JOINTS] + js_grip

    es_fields = [f for f in executive_status_t.__slots__ if f != "utime"]

    def es_row(m):
        r = [getattr(m, f) for f in es_fields]
        return r + [state_names.get(m.state, "?"), seg_names.get(m.segment_kind, "?")]
    es_head = head + es_fields + ["state_name", "segment_kind_name"]

    pp_cols = ["x", "y", "z", "qw", "qx", "qy", "qz", "held", "at_rest"]

    def pp_row(m):
        per = {}
        for j in range(max(0, min(int(m.count), 7))):
            per[m.name[j]] = list(m.position[j]) + list(m.orientation[j]) + [m.held[j], m.at_rest[j]]
        return [m.sim_time, m.count, per]

    def pp_expand(header, rows):
        # The Soma letters always, then the own parts the log names.
        own = sorted({n for r in rows for n in r[-1]} - set(V.PIECE_NAMES))
        names = list(V.PIECE_NAMES) + own
        out = []
        for r in rows:
            per = r[-1]
            row = r[:-1]
            for p in names:
                row += per.get(p, [""] * len(pp_cols))
            out.append(row)
        return header + [f"{p}_{c}" for p in names for c in pp_cols], out
    pp_head = head + ["sim_time", "count"]

    ss_fields = [f for f in sim_status_t.__slots__ if f != "utime"]
    ec_fields = [f for f in executive_command_t.__slots__ if f != "utime"]
    return {
        joint_state_t: Table("joint_state", js_head, js_row),
        executive_status_t: Table("executive_status", es_head, es_row),
        piece_poses_t: Table("piece_poses", pp_head, pp_row, pp_expand),
        sim_status_t: Table("sim_status", head + ss_fields, lambda m: [getattr(m, f) for f in ss_fields]),
        executive_command_t: Table("executive_command", head + ec_fields + ["command_name"],
                                   lambda m: [getattr(m, f) for f in ec_fields] + [cmd_names.get(m.command, "?")]),
    }


def convert(log_path, outdir, channel_re=None):
    """Returns ({table name: rows}, {channel: count}, {channel: unknown count})."""
    import lcm
    types = load_types()
    by_fp = {t._get_packed_fingerprint(): t for t in types}
    tabs = tables(types)
    if not os.path.isfile(log_path):
        raise V.VizError(f"{log_path}: no such file")
    # Every event of an LCM log starts with the sync word 0xEDA1DA01; the
    # lcm module reads a file without one as an empty log.
    with open(log_path, "rb") as fh:
        head = fh.read(4)
    if head and head != b"\xed\xa1\xda\x01":
        raise V.VizError(f"{log_path}: not an LCM log (no sync word 0xEDA1DA01 at its start)")
    try:
        log = lcm.EventLog(log_path, "r")
    except (IOError, OSError, ValueError) as e:
        raise V.VizError(f"{log_path}: cannot open as an LCM log: {e}") from None
    counts, unknown = {}, {}
    rx = re.compile(channel_re) if channel_re else None
    n = 0
    try:
        for ev in log:
            n += 1
            if rx and not rx.fullmatch(ev.channel):
                continue
            t = by_fp.get(ev.data[:8])
            if t is None:
                unknown[ev.channel] = unknown.get(ev.channel, 0) + 1
                continue
            try:
                m = t.decode(ev.data)
            except ValueError as e:
                raise V.VizError(f"{log_path}: event {n} (channel {ev.channel}): cannot decode as {t.__name__}: {e}") from None
            counts[ev.channel] = counts.get(ev.channel, 0) + 1
            tab = tabs[t]
            tab.rows.append([ev.timestamp, ev.channel, m.utime] + tab.row_fn(m))
    except (IOError, OSError) as e:
        raise V.VizError(f"{log_path}: corrupt LCM log after {n} events: {e}") from None
    finally:
        log.close()
    written = {}
    os.makedirs(outdir, exist_ok=True)
    for tab in tabs.values():
        if not tab.rows:
            continue
        path = os.path.join(outdir, tab.name + ".csv")

        header, rows = tab.final()

        def w(tmp, header=header, rows=rows):
            with open(tmp, "w", newline="") as fh:
                cw = csv.writer(fh)
                cw.writerow(header)
                for r in rows:
                    cw.writerow([_fmt(v) for v in r])
        V.write_atomically(path, w)
        written[tab.name] = len(tab.rows)
    return written, counts, unknown


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("log")
    ap.add_argument("-o", "--outdir", required=True)
    ap.add_argument("--channels", help="only channels matching this regular expression (whole name)")
    a = ap.parse_args(argv)
    try:
        written, counts, unknown = convert(a.log, a.outdir, a.channels)
    except V.VizError as e:
        print(f"lcmlog2csv: error: {e}", file=sys.stderr)
        return 2
    for name, n in sorted(written.items()):
        print(f"lcmlog2csv: {os.path.join(a.outdir, name + '.csv')}: {n} rows")
    if unknown:
        print("lcmlog2csv: events of types it makes no table for (LCM self-test, PIECE_OBSERVATIONS): " +
              ", ".join(f"{c} x{n}" for c, n in sorted(unknown.items())), file=sys.stderr)
    if not written:
        print(f"lcmlog2csv: {a.log}: no message of a known type", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

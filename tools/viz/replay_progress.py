#!/usr/bin/env python3
"""Where a running replay is, from the tail of its LCM log (lcm-logger's
file, still being written): the last EXEC_STATUS message.

    replay_progress.py LOG      prints e.g. "RUNNING segment 31/75 (LINE), plan 41 %"

Reads only the last 256 KiB: finds the log's event sync word (0xEDA1DA01,
big-endian, then event number, timestamp, channel length, data length,
channel, data) and decodes EXEC_STATUS events with the generated Python
type. Prints "no status yet" when none is there. Exit 2 when the log cannot
be read."""
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vizlib  # noqa: E402,F401  (puts the generated types on sys.path)
from ur5e_msgs import executive_status_t  # noqa: E402
from lcm_channels import EXEC_STATUS  # noqa: E402

SYNC = b"\xed\xa1\xda\x01"
TAIL_BYTES = 256 * 1024
HEADER = struct.Struct(">IqqII")  # sync, event number, utime, channel length, data length


def last_status(path):
    with open(path, "rb") as f:
        f.seek(0, os.SEEK_END)
        size = f.tell()
        f.seek(max(0, size - TAIL_BYTES))
        buf = f.read()
    last = None
    i = buf.find(SYNC)
    while i >= 0 and i + HEADER.size <= len(buf):
        _, _, _, clen, dlen = HEADER.unpack_from(buf, i)
        end = i + HEADER.size + clen + dlen
        if clen > 256 or end > len(buf):
            i = buf.find(SYNC, i + 1)  # a sync word inside data, or the event still being written
            continue
        chan = buf[i + HEADER.size:i + HEADER.size + clen]
        if chan == EXEC_STATUS.encode():
            try:
                last = executive_status_t.decode(buf[i + HEADER.size + clen:end])
            except ValueError:
                pass
        i = buf.find(SYNC, end) if buf[end:end + 4] != SYNC else end
    return last


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    try:
        st = last_status(sys.argv[1])
    except OSError as e:
        print("replay_progress: %s: %s" % (sys.argv[1], e.strerror), file=sys.stderr)
        return 2
    if st is None:
        print("no status yet")
        return 0
    states = {v: k[len("STATE_"):] for k, v in vars(executive_status_t).items() if k.startswith("STATE_")}
    kinds = {v: k[len("SEGMENT_"):] for k, v in vars(executive_status_t).items() if k.startswith("SEGMENT_")}
    print("%s segment %d/%d (%s), plan %.0f %%" % (states.get(st.state, st.state), st.segment_index + 1,
                                                  st.segment_count, kinds.get(st.segment_kind, st.segment_kind),
                                                  100.0 * st.plan_progress))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""A plan for plan_check with each overlapped opening moved after its joint
path: every grip that widens the open hand right before a joint path (the
executive runs such a grip during the path, wpf_grip_overlaps) goes after
that path, so the checker tests the path with the hand still at the width
it starts at. The planner and plan_check test it only at the final width.

    tools/dev/overlap_open_check.py PLAN OUT && build/bin/plan_check SCENE OUT
"""
import os
import sys


def main():
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    lines = open(sys.argv[1]).read().split("\n")
    out, held, in_joint, pending, w_prev = [], False, False, None, None
    for i, line in enumerate(lines):
        t = line.split("#", 1)[0].split()
        if t[:2] == ["event", "pick"]:
            held = True
        elif t[:2] == ["event", "place"]:
            held = False
        if t and t[0] == "grip":
            w = float(t[1])
            nxt = next((x.split("#", 1)[0].strip() for x in lines[i + 1:] if x.split("#", 1)[0].strip()), "")
            widens = w_prev is not None and w > w_prev
            w_prev = w
            if not held and widens and nxt == "joint":
                pending = line
                continue
        out.append(line)
        if t and t[0] == "joint":
            in_joint = True
        elif t and t[0] == "end" and in_joint:
            in_joint = False
            if pending:
                out.append(pending)
                pending = None
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "pylib"))
    from atomic_write import write_atomic
    write_atomic(sys.argv[2], "\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())

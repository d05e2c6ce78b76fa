#!/usr/bin/env python3
"""Bad variants of a valid plan for the fault suite: each one changes one
place and records the line (1-based) and column (1-based, the first character
of the changed token) it changed, which is what the executive's message must
name (PLAN:LINE:COL:).
usage: make_bad_plans.py GOOD.wpf OUTDIR   -> OUTDIR/NAME.wpf + OUTDIR/NAME.where ("LINE COL")"""
import sys


def token_col(line, index):
    """1-based column of the index-th whitespace-separated token."""
    col, n, i = 0, -1, 0
    while i < len(line):
        if not line[i].isspace() and (i == 0 or line[i - 1].isspace()):
            n += 1
            if n == index:
                return i + 1
        i += 1
    raise ValueError("no token %d in %r" % (index, line))


def main():
    good, out = sys.argv[1:3]
    lines = open(good).read().splitlines()
    first = lambda word: next(i for i, l in enumerate(lines) if l.split() and l.split()[0] == word)
    cases = {}

    L = list(lines); i = first("home")            # joint 1 at 7 rad: outside +-2 pi
    w = L[i].split(); w[1] = "7.0"; L[i] = " ".join(w)
    cases["out_of_limit"] = (L, i + 1, token_col(L[i], 1))

    L = list(lines); i = first("q")               # a NaN in a line segment's q
    w = L[i].split(); w[2] = "nan"; L[i] = " ".join(w)
    cases["nan"] = (L, i + 1, token_col(L[i], 2))

    L = list(lines); i = first("to")              # the file ends inside a line segment
    cases["truncated"] = (L[:i + 1], i + 2, 1)    # the parser meets the end after line i + 1

    L = list(lines); i = first("robot")           # another robot
    L[i] = "robot ur10"
    cases["wrong_robot"] = (L, i + 1, token_col(L[i], 1))

    L = list(lines); i = first("robot")           # a model name in the wrong case
    L[i] = "robot UR16e"
    cases["robot_case"] = (L, i + 1, token_col(L[i], 1))

    L = list(lines); i = first("robot")           # a model name with a suffix
    L[i] = "robot ur3e-x"
    cases["robot_suffix"] = (L, i + 1, token_col(L[i], 1))

    L = list(lines); i = first("grip")            # an unknown keyword
    L[i] = L[i].replace("grip", "gripp", 1)
    cases["unknown_keyword"] = (L, i + 1, 1)

    L = list(lines); i = first("line")            # a line's contact end that is no word of the format
    L.insert(i + 1, "contact sideways")
    cases["contact"] = (L, i + 2, token_col(L[i + 1], 1))

    for name, (L, line, col) in cases.items():
        open("%s/%s.wpf" % (out, name), "w").write("\n".join(L) + "\n")
        open("%s/%s.where" % (out, name), "w").write("%d %d\n" % (line, col))


if __name__ == "__main__":
    main()

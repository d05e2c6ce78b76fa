#!/usr/bin/env python3
"""The 3x3x3 Soma cube: every way to fill it with the seven pieces, and the
distinct solutions up to the cube's 48 rotations and reflections.

    tools/scenegen/soma_cube.py            # prints the raw and distinct counts
    tools/scenegen/soma_cube.py --json F   # also writes the distinct solutions

A solution is a placement (rotation among the 24 proper ones, translation)
of each piece such that the 27 cells are covered exactly once. A reflection
of the cube maps a solution to one with A and B exchanged (they are each
other's mirror images), so the 48 symmetries act on the solutions as: the
rotation itself, or the reflection followed by swapping the labels A and B.
Exact cover by bitmasks, always filling the lowest empty cell."""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "pylib"))
from atomic_write import write_atomic  # noqa: E402,F401  (validate_random uses it from here)
import soma  # noqa: E402

N = 3
FULL = (1 << N ** 3) - 1


def bit(c):
    return 1 << (c[0] + N * c[1] + N * N * c[2])


def cell_of(b):
    return (b % N, b // N % N, b // (N * N))


def placements(letter):
    """[(mask, rotation, translation)] for every distinct set of cells the
    piece can cover in the cube; of the rotations giving the same cells the
    first in soma.ROTATIONS order is kept."""
    seen = {}
    for R in soma.ROTATIONS:
        rc = soma.rotate(R, soma.PIECES[letter])
        lo = [min(c[k] for c in rc) for k in range(3)]
        hi = [max(c[k] for c in rc) for k in range(3)]
        for tx in range(-lo[0], N - hi[0]):
            for ty in range(-lo[1], N - hi[1]):
                for tz in range(-lo[2], N - hi[2]):
                    t = (tx, ty, tz)
                    mask = 0
                    for c in rc:
                        mask |= bit((c[0] + tx, c[1] + ty, c[2] + tz))
                    if mask not in seen:
                        seen[mask] = (mask, R, t)
    return list(seen.values())


def solve():
    """Every solution as {letter: (mask, rotation, translation)}, in search order."""
    letters = soma.LETTERS
    by_low = {L: [[] for _ in range(N ** 3)] for L in letters}
    for L in letters:
        for p in placements(L):
            low = (p[0] & -p[0]).bit_length() - 1
            by_low[L][low].append(p)
    out = []
    chosen = {}

    def rec(filled, unused):
        if filled == FULL:
            out.append(dict(chosen))
            return
        free = ~filled & FULL
        e = (free & -free).bit_length() - 1
        for L in [x for x in letters if x in unused]:  # fixed order, not the set's
            for p in by_low[L][e]:
                if p[0] & filled:
                    continue
                chosen[L] = p
                unused.remove(L)
                rec(filled | p[0], unused)
                unused.add(L)
                del chosen[L]
    rec(0, set(letters))
    return out


def grid(sol):
    """The 27 cells' letters, index x + 3y + 9z, as a string."""
    g = ["?"] * (N ** 3)
    for L, (mask, _, _) in sol.items():
        for b in range(N ** 3):
            if mask >> b & 1:
                g[b] = L
    return "".join(g)


SWAP = str.maketrans("AB", "BA")


def _index_map(m):
    """src[i]: the cell whose letter lands on cell i under the symmetry m
    about the cube's centre cell."""
    src = [0] * (N ** 3)
    for b in range(N ** 3):
        c = cell_of(b)
        d = soma.apply(m, (c[0] - 1, c[1] - 1, c[2] - 1))
        src[bit((d[0] + 1, d[1] + 1, d[2] + 1)).bit_length() - 1] = b
    return src


_MAPS = [(_index_map(m), soma.det(m) < 0) for m in soma.SYMMETRIES]


def transform_grid(g, k):
    """The grid g mapped by the k-th of soma.SYMMETRIES; a reflection also
    exchanges the labels A and B."""
    src, mirror = _MAPS[k]
    out = "".join(g[i] for i in src)
    return out.translate(SWAP) if mirror else out


def canonical(g):
    return min(transform_grid(g, k) for k in range(len(_MAPS)))


def distinct(solutions):
    """The distinct solutions as sorted canonical grids, and the orbit size of each."""
    orbits = {}
    for s in solutions:
        c = canonical(grid(s))
        orbits[c] = orbits.get(c, 0) + 1
    keys = sorted(orbits)
    return keys, [orbits[k] for k in keys]


def pieces_of_grid(g):
    """{letter: sorted cells} of a grid string."""
    out = {}
    for b, L in enumerate(g):
        out.setdefault(L, []).append(cell_of(b))
    return {L: sorted(c) for L, c in out.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", metavar="FILE", help="write the distinct solutions (canonical grids) as JSON")
    a = ap.parse_args(argv)
    sols = solve()
    keys, sizes = distinct(sols)
    print("raw solutions (fixed cube, pieces turned by proper rotations): %d" % len(sols))
    print("distinct up to the 48 rotations and reflections: %d" % len(keys))
    print("orbit sizes: %s" % sorted(set(sizes)))
    if a.json:
        write_atomic(a.json, json.dumps({"raw": len(sols), "distinct": keys}, indent=0) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

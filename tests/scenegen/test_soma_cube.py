#!/usr/bin/env python3
"""TAP: the Soma cube solver (tools/scenegen/soma_cube.py).

The pieces it reads from common/soma/soma.c are the ones libkin compiles
(build/bin/tests/soma_export); the search finds 11520 fillings of the fixed
cube and 240 classes under the 48 rotations and reflections, every class of
48 members (no solution is symmetric), and every class representative is a
true filling by the seven pieces (a reflected one with A and B exchanged)."""
import os
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "tests"))
sys.path.insert(0, os.path.join(REPO, "tools", "scenegen"))
import taplib  # noqa: E402
import soma  # noqa: E402
import soma_cube  # noqa: E402

# Known facts about the Soma cube (Conway and Guy; Berlekamp, Conway, Guy,
# "Winning Ways", ch. 24): 240 distinct solutions, each in 48 symmetric copies.
KNOWN_DISTINCT = 240
KNOWN_RAW = KNOWN_DISTINCT * 48

BUILD = os.environ.get("BUILD", os.path.join(REPO, "build"))
exporter = os.path.join(BUILD, "bin", "tests", "soma_export")
out = subprocess.run([exporter], capture_output=True, text=True, check=False)
exported = {}
for line in out.stdout.splitlines():
    f = line.split()
    v = [int(x) for x in f[1:]]
    exported[f[0]] = tuple(tuple(v[i:i + 3]) for i in range(0, len(v), 3))
taplib.check(out.returncode == 0 and exported == soma.PIECES,
             "the cells read from soma.c equal libkin's (soma_export)",
             "exporter rc %d: %r vs %r" % (out.returncode, exported, soma.PIECES))
taplib.check(sum(len(c) for c in soma.PIECES.values()) == 27, "the seven pieces have 27 cells")

sols = soma_cube.solve()
taplib.check(len(sols) == KNOWN_RAW, "raw solutions: %d (known %d)" % (len(sols), KNOWN_RAW))
grids = [soma_cube.grid(s) for s in sols]
taplib.check(len(set(grids)) == len(grids), "the raw solutions are pairwise different")
keys, sizes = soma_cube.distinct(sols)
taplib.check(len(keys) == KNOWN_DISTINCT, "distinct solutions: %d (known %d)" % (len(keys), KNOWN_DISTINCT))
taplib.check(set(sizes) == {48}, "every class has 48 members", "sizes %s" % sorted(set(sizes)))

raw = set(grids)
closed = all(soma_cube.transform_grid(g, k) in raw for g in grids[:200] for k in range(48))
taplib.check(closed, "the 48 symmetries map solutions to solutions (first 200 checked)")

shapes = {L: {soma.normalised(soma.rotate(R, c)) for R in soma.ROTATIONS} for L, c in soma.PIECES.items()}
bad = []
for g in keys:
    cells = soma_cube.pieces_of_grid(g)
    if sorted(cells) != sorted(soma.LETTERS) or any(soma.normalised(c) not in shapes[L] for L, c in cells.items()):
        bad.append(g)
taplib.check(not bad, "every distinct solution is a filling by the seven pieces", "bad: %s" % bad[:3])
sys.exit(taplib.exit_status())

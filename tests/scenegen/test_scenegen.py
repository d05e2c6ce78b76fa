#!/usr/bin/env python3
"""TAP: the scene generator (tools/scenegen/scenegen.py).

For seeds of every kind: the same arguments give a byte-identical file, other
seeds give other files, and the planner accepts the scene (its loader is the
scene validator; exit 2 is bad input, 0 or 3 mean the scene was valid and
planning ran, here with a 1 ms limit). Independently of the generator's code:
the goal cells form one face-connected structure of at most 3 layers on a
common grid, every cell is within the generator's reach bounds, and the
number of pieces is right. Bad arguments exit 2 with a message and write
nothing."""
import glob
import math
import os
import subprocess
import sys
import tempfile

import yaml

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "tests"))
import taplib  # noqa: E402

BUILD = os.environ.get("BUILD", os.path.join(REPO, "build"))
GEN = os.path.join(REPO, "tools", "scenegen", "scenegen.py")
PLANNER = os.path.join(BUILD, "bin", "planner")
SEEDS = {"random-structure": (1, 2, 3, 4, 5, 6), "new-starts": (1, 2, 3), "moved": (1, 2, 3), "cube": (1, 2)}
CUBE = 0.03


def gen(*args, hashseed="0"):
    # Different string-hash seeds: no choice may depend on set or dict hashing.
    env = dict(os.environ, PYTHONHASHSEED=hashseed)
    return subprocess.run([sys.executable, GEN] + list(args), capture_output=True, text=True, cwd=REPO, env=env)


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


CELLS = {"V": [(0, 0, 0), (1, 0, 0), (0, 1, 0)]}
for L, extra in (("L", (2, 0, 0)), ("T", (0, -1, 0)), ("Z", (1, -1, 0)), ("A", (1, 0, 1)),
                 ("B", (1, 0, -1)), ("P", (0, 0, 1))):
    CELLS[L] = CELLS["V"] + [extra]   # scenes/README.md, "Conventions"


def centres(pose, letter):
    M = rpy_matrix(*pose["rpy"])
    return [tuple(pose["xyz"][r] + CUBE * sum(M[r][k] * c[k] for k in range(3)) for r in range(3))
            for c in CELLS[letter]]


def structure_facts(doc):
    """(face-connected, layers, max in-plane off-grid error [m])."""
    goal = [c for p in doc["pieces"] for c in centres(p["goal"], p["piece"])]
    adj = {i: [j for j in range(len(goal)) if j != i and abs(math.dist(goal[i], goal[j]) - CUBE) < 1e-6]
           for i in range(len(goal))}
    seen, todo = {0}, [0]
    while todo:
        for j in adj[todo.pop()]:
            if j not in seen:
                seen.add(j)
                todo.append(j)
    layers = {round((c[2] - CUBE / 2) / CUBE) for c in goal}
    off = max(abs((c[2] - CUBE / 2) / CUBE - round((c[2] - CUBE / 2) / CUBE)) for c in goal)
    return len(seen) == len(goal), layers, off


tmp = tempfile.mkdtemp(prefix="scenegen_test_")
for kind, seeds in SEEDS.items():
    texts = {}
    for seed in seeds:
        a, b = os.path.join(tmp, "%s_%d_a.yaml" % (kind, seed)), os.path.join(tmp, "%s_%d_b.yaml" % (kind, seed))
        ra, rb = gen(kind, "--seed", str(seed), "-o", a), gen(kind, "--seed", str(seed), "-o", b, hashseed="12345")
        if not taplib.check(ra.returncode == 0 and rb.returncode == 0, "%s seed %d: generated" % (kind, seed),
                            (ra.stderr + rb.stderr).strip()):
            continue
        ta, tb = open(a).read(), open(b).read()
        texts[seed] = ta
        taplib.check(ta == tb, "%s seed %d: same seed, byte-identical file (other hash seed)" % (kind, seed))
        pr = subprocess.run([PLANNER, a, "-o", os.path.join(tmp, "p.wpf"), "--time-limit", "0.001"],
                            capture_output=True, text=True)
        # 3 nothing found in the limit, 4 proved impossible: both past the validator.
        taplib.check(pr.returncode in (0, 3, 4), "%s seed %d: the scene validator accepts it" % (kind, seed),
                     "planner exit %d: %s" % (pr.returncode, pr.stderr.strip()[-300:]))
        doc = yaml.safe_load(ta)
        connected, layers, off = structure_facts(doc)
        taplib.check(connected and layers <= {0, 1, 2} and off < 1e-6,
                     "%s seed %d: goal face-connected, %d layer(s) from the table" % (kind, seed, len(layers)),
                     "connected %s, layers %s, off-grid %g" % (connected, sorted(layers), off))
        cells = [c for p in doc["pieces"] for w in ("start", "goal") for c in centres(p[w], p["piece"])]
        rmax = max(math.hypot(c[0], c[1]) for c in cells)
        rmin = min(math.hypot(c[0], c[1]) for c in cells)
        taplib.check(0.25 < rmin and rmax < 0.67, "%s seed %d: every cell 0.25-0.67 m from the base axis" % (kind, seed),
                     "%.3f-%.3f m" % (rmin, rmax))
        if kind == "cube":
            taplib.check(len(doc["pieces"]) == 7 and len(cells) == 2 * 27, "cube seed %d: seven pieces, 27 cells"
                         % seed)
    taplib.check(len(set(texts.values())) == len(texts), "%s: %d seeds, %d different scenes"
                 % (kind, len(texts), len(set(texts.values()))))

out = os.path.join(tmp, "bad.yaml")
for args, what in (((), "no arguments"), (("tower", "--seed", "1", "-o", out), "unknown kind"),
                   (("cube", "--seed", "-3", "-o", out), "negative seed"),
                   (("cube", "--seed", "x", "-o", out), "seed not a number"),
                   (("cube", "--seed", "1"), "no -o"),
                   (("moved", "--seed", "1", "--formation", "9", "-o", out), "formation 9"),
                   (("cube", "--seed", "1", "--pieces", "3", "-o", out), "--pieces with cube"),
                   (("random-structure", "--seed", "1", "--name", "a b", "-o", out), "name with a space"),
                   (("random-structure", "--seed", "1", "-o", os.path.join(tmp, "no", "such", "dir.yaml")),
                    "output directory missing")):
    r = gen(*args)
    taplib.check(r.returncode == 2 and r.stderr.strip() and not os.path.exists(out),
                 "bad arguments (%s): exit 2, a message, no file" % what,
                 "exit %d, stderr %r" % (r.returncode, r.stderr[-200:]))
# The bundled cube scenes are the generator's output for the arguments their
# "Made by" line names.
sys.path.insert(0, os.path.join(REPO, "tools", "scenegen"))
import scenegen  # noqa: E402
for path in sorted(glob.glob(os.path.join(REPO, "scenes", "soma_cube_*.yaml"))):
    text = open(path).read()
    made = [ln for ln in text.splitlines() if ln.startswith("# Made by: ")]
    args = made[0].split("scenegen.py ", 1)[1].split(" -o ")[0].split() if made else []
    ok = len(args) == 5 and args[1] == "--seed" and args[3] == "--name"
    again = scenegen.generate(args[0], int(args[2]), name=args[4]) if ok else None
    taplib.check(again == text, "%s is scenegen.py %s" % (os.path.relpath(path, REPO), " ".join(args)),
                 "no Made-by line" if not ok else "the file differs from the generator's output")

# cube --solution S --orientation K: the cells fill the 3x3x3 block, the
# filling is in solution S's class, and the six faces give six different
# fillings whose bottom layers are the six faces of the canonical grid.
import soma_cube  # noqa: E402
_, keys = scenegen.cube_solutions()
for sol in (1, 97, 240):
    bottoms = set()
    for k in range(6):
        struct, _ = scenegen.cube_standing(sol, k)
        cells = {c: L for L, cs in scenegen.st.structure_cells(struct).items() for c in cs}
        full = sorted(cells) == [(x, y, z) for x in range(3) for y in range(3) for z in range(3)]
        g = "".join(cells.get((b % 3, b // 3 % 3, b // 9), "?") for b in range(27)) if full else ""
        bottoms.add(g[:9])
        taplib.check(full and soma_cube.canonical(g) == keys[sol - 1],
                     "cube solution %d face %d: fills the cube, in its class" % (sol, k))
    taplib.check(len(bottoms) == 6, "cube solution %d: six faces, six different bottom layers" % sol,
                 "%d distinct" % len(bottoms))

left = [f for f in glob.glob(os.path.join(tmp, "**", "*tmp*"), recursive=True)]
taplib.check(not left, "no temporary files left behind", str(left))
sys.exit(taplib.exit_status())

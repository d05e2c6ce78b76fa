#!/usr/bin/env python3
"""Seeded scene generator (issue 14): scene files in format v1 (scenes/README.md).

    tools/scenegen/scenegen.py KIND --seed N -o FILE [--formation K] [--pieces N] [--name NAME]

KIND:
  random-structure  a random face-connected goal structure of 1-7 pieces, up
                    to 3 layers, turned and placed on the table, new starts
  new-starts        a bundled formation's goal structure as it is, new starts
  moved             a bundled formation's goal structure turned about z by a
                    random angle and placed elsewhere in reach, new starts
  cube              the 3x3x3 Soma cube: a random filling (one of the 11520,
                    i.e. a random one of the 240 solutions in a random one of
                    its 48 symmetric copies), turned and placed, new starts

Every goal structure has an order in which each piece is supported (the
validator's rule) and can be lowered straight down into place; the file
carries no `sequence` (the planner chooses one) except for formations that
have one. Starts: each piece on a stable face (centre of mass at least a
fifth of a cell inside its support), at a random yaw, 0.30-0.62 m from the
base axis, every cell at least CLEARANCE_M from other pieces' cells and from
the goal structure. The same arguments give a byte-identical file; it is
written to a temporary file and renamed. Exit 0 written, 2 bad arguments,
1 nothing found within the retry budget."""
import argparse
import functools
import math
import os
import sys
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "pylib"))
from atomic_write import write_atomic  # noqa: E402,F401  (validate_random uses it from here)
import geom  # noqa: E402
import soma  # noqa: E402
import structure as st  # noqa: E402

KINDS = ("random-structure", "new-starts", "moved", "cube")
CUBE_M = 0.030
HOME = "[0, -1.5708, 1.5708, -1.5708, -1.5708, 0]"
TABLE = {"xyz": [0.45, 0.0, -0.01], "size": [0.9, 1.2, 0.02]}
# Two cube edges plus a finger thickness, as between the bundled starts [m].
CLEARANCE_M = 0.07
# Where the arm reaches a piece from above comfortably (the bundled scenes:
# goals 0.37-0.55 m, starts 0.30-0.65 m from the base axis) [m].
GOAL_CENTRE_R = (0.38, 0.52)
GOAL_CELL_R = (0.28, 0.62)
START_R = (0.30, 0.62)
START_CELL_R = (0.26, 0.66)
MIN_X = 0.10          # keep clear of the robot's base [m]
MAX_ABS_Y = 0.54      # the table is 1.2 m wide; keep the fingers on it [m]
MAX_X = 0.84          # the table ends at x = 0.9 [m]
START_COM_MARGIN = 0.2  # cells: a start must not be close to tipping


class GenError(Exception):
    pass


# ---- placing a grid structure in the world --------------------------------

class Placement:
    """Grid point g goes to origin + cube * Rz(yaw) g (z = 0: the table layer)."""

    def __init__(self, yaw, origin):
        self.yaw = yaw
        self.origin = origin
        self.Rz = geom.rz(yaw)

    def point(self, g):
        v = geom.mul(self.Rz, tuple(CUBE_M * x for x in g))
        return tuple(self.origin[k] + v[k] for k in range(3))

    def pose(self, R, t):
        """xyz, rpy of a piece whose cells are R c + t on the grid."""
        return self.point(t), geom.to_rpy(geom.mat(self.Rz, R))


def table_top():
    return TABLE["xyz"][2] + TABLE["size"][2] / 2


def cell_squares(centres, yaw):
    return [geom.square(c[0], c[1], CUBE_M / 2, yaw) for c in centres]


def in_reach(centres, r_range):
    for c in centres:
        r = math.hypot(c[0], c[1])
        if not (r_range[0] <= r <= r_range[1] and MIN_X <= c[0] <= MAX_X and abs(c[1]) <= MAX_ABS_Y):
            return False
    return True


def place_structure(rng, struct, tries=500):
    """A random yaw and position for the structure with every cell in reach."""
    allc = [c for L, (R, t) in struct.items() for c in st.cells_of(L, R, t)]
    mid = tuple((min(c[k] for c in allc) + max(c[k] for c in allc)) / 2 for k in range(2))
    for _ in range(tries):
        yaw = round(rng.uniform(-math.pi, math.pi), 6)
        r = rng.uniform(*GOAL_CENTRE_R)
        phi = rng.uniform(-0.9, 0.9)
        m = geom.mul(geom.rz(yaw), (CUBE_M * mid[0], CUBE_M * mid[1], 0.0))
        origin = (r * math.cos(phi) - m[0], r * math.sin(phi) - m[1], table_top() + CUBE_M / 2)
        pl = Placement(yaw, origin)
        if in_reach([pl.point(c) for c in allc], GOAL_CELL_R):
            return pl
    raise GenError("no placement of the structure in reach after %d tries" % tries)


# ---- starts ---------------------------------------------------------------

def start_rotations(letter):
    out = []
    for R in st.stable_rotations(letter):
        rc = soma.rotate(R, soma.PIECES[letter])
        z0 = min(c[2] for c in rc)
        bottom = [c for c in rc if c[2] == z0]
        corners = [(c[0] + dx, c[1] + dy) for c in bottom for dx in (-0.5, 0.5) for dy in (-0.5, 0.5)]
        com = (sum(c[0] for c in rc) / len(rc), sum(c[1] for c in rc) / len(rc))
        if st._inside_by(st._hull(corners), com) >= START_COM_MARGIN:
            out.append(R)
    return out


def clear_of(squares, others):
    for a in squares:
        for b in others:
            if abs(a[0][0] - b[0][0]) + abs(a[0][1] - b[0][1]) > 0.25:
                continue  # far apart: skip the exact distance
            if geom.poly_dist(a, b) < CLEARANCE_M:
                return False
    return True


def random_start(rng, letter, taken, tries=400):
    """(xyz, rpy, squares) of a stable start clear of the squares in `taken`."""
    rots = start_rotations(letter)
    for _ in range(tries):
        R = rng.choice(rots)
        yaw = round(rng.uniform(-math.pi, math.pi), 6)
        r = rng.uniform(*START_R)
        phi = rng.uniform(-1.35, 1.35)
        rc = soma.rotate(R, soma.PIECES[letter])
        lo = [min(c[k] for c in rc) for k in range(3)]
        hi = [max(c[k] for c in rc) for k in range(3)]
        t = (-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, -lo[2])
        pl = Placement(yaw, (r * math.cos(phi), r * math.sin(phi), table_top() + CUBE_M / 2))
        centres = [pl.point(tuple(c[k] + t[k] for k in range(3))) for c in rc]
        if not in_reach(centres, START_CELL_R):
            continue
        sq = cell_squares(centres, yaw)
        if clear_of(sq, taken):
            xyz, rpy = pl.pose(R, t)
            return xyz, rpy, sq
    return None


def random_starts(rng, letters, goal_squares, tries=40):
    for _ in range(tries):
        taken = list(goal_squares)
        out = {}
        for L in rng.shuffled(letters):
            got = random_start(rng, L, taken)
            if got is None:
                break
            out[L] = got[:2]
            taken += got[2]
        else:
            return out
    raise GenError("no start layout for %s clear of the structure after %d tries" % ("".join(letters), tries))


# ---- goal structures of each kind -----------------------------------------

def formation_structure(path):
    """The goal structure of a bundled formation on the grid, its placement
    (exactly as in the file), its data and any sequence."""
    import yaml
    with open(path) as f:
        data = yaml.safe_load(f)
    if abs(data["cube"] - CUBE_M) > 1e-12:
        raise GenError("%s: cube %g, the generator knows %g" % (path, data["cube"], CUBE_M))
    ref = data["pieces"][0]["goal"]["xyz"]
    origin = None
    cells = {}
    for p in data["pieces"]:
        R = geom.from_rpy(*p["goal"]["rpy"])
        Ri = tuple(tuple(int(round(v)) for v in row) for row in R)
        g = [(p["goal"]["xyz"][k] - ref[k]) / CUBE_M for k in range(3)]
        gi = tuple(int(round(v)) for v in g)
        if max(abs(R[i][j] - Ri[i][j]) for i in range(3) for j in range(3)) > 1e-6 or \
                max(abs(g[k] - gi[k]) for k in range(3)) > 1e-6:
            raise GenError("%s: piece %s: goal is not on the grid of the first piece" % (path, p["piece"]))
        cells[p["piece"]] = st.cells_of(p["piece"], Ri, gi)
    allc = [c for cs in cells.values() for c in cs]
    lo = [min(c[k] for c in allc) for k in range(3)]
    struct = st.from_cells({L: [tuple(c[k] - lo[k] for k in range(3)) for c in cs] for L, cs in cells.items()})
    origin = tuple(ref[k] + CUBE_M * lo[k] for k in range(3))
    if abs(origin[2] - (table_top() + CUBE_M / 2)) > 1e-9:
        raise GenError("%s: lowest goal layer is not on the table" % path)
    return struct, Placement(0.0, origin), data


@functools.lru_cache(maxsize=1)
def cube_solutions():
    """Every filling and the sorted distinct classes (computed once, ~3 s)."""
    import soma_cube
    sols = soma_cube.solve()
    return sols, soma_cube.distinct(sols)[0]


def cube_structure(rng, tries=200):
    import soma_cube
    sols, keys = cube_solutions()
    for _ in range(tries):
        g = soma_cube.grid(sols[rng.below(len(sols))])
        pieces = soma_cube.pieces_of_grid(g)
        order = st.assembly_order(pieces)
        if order:
            struct = st.from_cells({L: pieces[L] for L in order})
            return struct, keys.index(soma_cube.canonical(g)) + 1, len(keys)
    raise GenError("no cube filling with a lowering order in %d tries" % tries)


# The six ways the cube can stand: the cube face (outward normal, grid
# frame) that rests on the table. The 24 rotations fall into these six
# classes of four, which differ only by a turn about the vertical, and the
# placement draws the structure's yaw anyway.
CUBE_DOWN_FACES = ((0, 0, -1), (0, 0, 1), (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0))
CUBE_DOWN_NAMES = ("-z", "+z", "+x", "-x", "+y", "-y")


def cube_standing(solution, orientation):
    """{letter: (R, t)} of distinct solution `solution` (1-based, canonical
    order) standing on face CUBE_DOWN_FACES[orientation]: its canonical grid
    turned by the first proper rotation taking that face's normal to -z.
    Pieces listed in a lowering order when there is one, else lowest first."""
    import soma_cube
    _, keys = cube_solutions()
    if not 1 <= solution <= len(keys):
        raise GenError("--solution %d: not in 1..%d" % (solution, len(keys)))
    if not 0 <= orientation < len(CUBE_DOWN_FACES):
        raise GenError("--orientation %d: not in 0..%d" % (orientation, len(CUBE_DOWN_FACES) - 1))
    n = CUBE_DOWN_FACES[orientation]
    k = next(i for i, m in enumerate(soma.SYMMETRIES)
             if soma.det(m) == 1 and tuple(soma.apply(m, n)) == (0, 0, -1))
    pieces = soma_cube.pieces_of_grid(soma_cube.transform_grid(keys[solution - 1], k))
    lowering = st.assembly_order(pieces)
    order = lowering or sorted(pieces, key=lambda L: (min(c[2] for c in pieces[L]), L))
    return st.from_cells({L: pieces[L] for L in order}), lowering is not None


# ---- writing ---------------------------------------------------------------

def num(v):
    v = round(v, 9)
    return "0" if v == 0 else repr(v)


def pose_text(xyz, rpy):
    return "{xyz: [%s], rpy: [%s]}" % (", ".join(num(v) for v in xyz), ", ".join(repr(v) for v in rpy))


def flow(v):
    if isinstance(v, dict):
        return "{" + ", ".join("%s: %s" % (k, flow(x)) for k, x in v.items()) + "}"
    if isinstance(v, list):
        return "[" + ", ".join(flow(x) for x in v) + "]"
    if isinstance(v, float):
        return num(v)
    return str(v)


def scene_text(name, header, struct, pl, starts, data=None, sequence=None):
    lines = ["# " + h if h else "#" for h in header]
    lines.append("#")
    lines.append("# Goal structure, layer by layer (one letter per cell; grid x to the right, y up,")
    x0, y0, _ = pl.origin
    lines.append("# turned by %s rad about z; cell (0, 0) at x = %s, y = %s; pitch %s m):"
                 % (num(pl.yaw), num(x0), num(y0), num(CUBE_M)))
    for ln in st.layers_text(struct):
        if ln.rstrip().endswith(":"):
            z = int(ln.split("layer")[1].strip(" :"))
            ln = ln[:-1] + " (cell centres at z = %s):" % num(table_top() + CUBE_M * (z + 0.5))
        lines.append(ln)
    lines += ["scene: 1", "name: " + name, "cube: %s" % num(CUBE_M), "robot:", "  model: ur5e"]
    robot = (data or {}).get("robot", {})
    if "base" in robot:
        lines.append("  base: " + flow(robot["base"]))
    lines.append("  home: " + (flow(robot["home"]) if "home" in robot else HOME))
    if data and "gripper" in data:
        lines.append("gripper: " + flow(data["gripper"]))
    lines.append("table: " + flow(data["table"] if data else TABLE))
    if data and data.get("obstacles"):
        lines.append("obstacles:")
        lines += ["  - " + flow(o) for o in data["obstacles"]]
    lines.append("pieces:")
    for L, (R, t) in struct.items():
        xyz, rpy = pl.pose(R, t)
        lines.append("  - piece: " + L)
        lines.append("    start: " + pose_text(*starts[L]))
        lines.append("    goal:  " + pose_text(xyz, rpy))
    if sequence:
        lines.append("sequence: [" + ", ".join(sequence) + "]")
    return "\n".join(lines) + "\n"


def goal_squares(struct, pl):
    cent = [pl.point(c) for L, (R, t) in struct.items() for c in st.cells_of(L, R, t)]
    return cell_squares(cent, pl.yaw)


def generate(kind, seed, formation=None, pieces=None, name=None, repo=soma.REPO, solution=None, orientation=0):
    """The scene text for (kind, seed); pure function of its arguments."""
    rng = geom.Rng(seed * 0x100000001B3 ^ zlib.crc32(kind.encode()))
    data, sequence = None, None
    cmd = "tools/scenegen/scenegen.py %s --seed %d" % (kind, seed)
    if kind == "random-structure":
        max_layers = 1 + rng.below(3)
        pool = "VLTZ" if max_layers == 1 else soma.LETTERS
        n = pieces if pieces else 1 + rng.below(len(pool))
        if n > len(pool):
            raise GenError("--pieces %d: a structure of %d layer(s) takes at most %d pieces" % (n, max_layers, len(pool)))
        letters = rng.shuffled(pool)[:n]
        struct = st.random_structure(rng, letters, max_layers)
        pl = place_structure(rng, struct)
        header = ["Generated scene: a random structure of %d piece(s), at most %d layer(s)." % (n, max_layers)]
        if pieces:
            cmd += " --pieces %d" % pieces
    elif kind in ("new-starts", "moved"):
        k = formation if formation else 1 + rng.below(5)
        struct, pl, data = formation_structure(os.path.join(repo, "scenes", "formation%d.yaml" % k))
        sequence = data.get("sequence")
        if formation:
            cmd += " --formation %d" % k
        if kind == "moved":
            pl = place_structure(rng, struct)
            header = ["Generated scene: formation %d's goal structure turned and moved, new starts." % k]
        else:
            header = ["Generated scene: formation %d's goal structure in place, new starts." % k]
    elif kind == "cube" and solution:
        struct, _ = cube_standing(solution, orientation)
        pl = place_structure(rng, struct)
        cmd += " --solution %d --orientation %d" % (solution, orientation)
        header = ["Generated scene: the 3x3x3 Soma cube, solution %d of the 240 distinct ones" % solution,
                  "(tools/scenegen/soma_cube.py, canonical order), standing on its %s face (grid frame)."
                  % CUBE_DOWN_NAMES[orientation]]
    elif kind == "cube":
        struct, sol, nsol = cube_structure(rng)
        pl = place_structure(rng, struct)
        header = ["Generated scene: the 3x3x3 Soma cube, solution %d of the %d distinct ones" % (sol, nsol),
                  "(tools/scenegen/soma_cube.py, canonical order), in one of its symmetric copies,",
                  "built bottom-up in the order the pieces are listed."]
    else:
        raise GenError("unknown kind '%s' (one of %s)" % (kind, ", ".join(KINDS)))
    starts = random_starts(rng, list(struct), goal_squares(struct, pl))
    if name:
        cmd += " --name %s" % name
    header.append("Made by: %s -o FILE (the same arguments give the same file)." % cmd)
    return scene_text(name or "gen_%s_%d" % (kind.replace("-", "_"), seed), header, struct, pl, starts,
                      data, sequence)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="scenegen.py", description=__doc__.split("\n")[0])
    ap.add_argument("kind", choices=KINDS)
    ap.add_argument("--seed", type=int, required=True, help="non-negative integer")
    ap.add_argument("-o", dest="out", required=True, metavar="FILE")
    ap.add_argument("--formation", type=int, choices=range(1, 6), metavar="K",
                    help="bundled formation 1-5 (new-starts, moved; default: drawn from the seed)")
    ap.add_argument("--pieces", type=int, choices=range(1, 8), metavar="N",
                    help="pieces in a random structure, 1-7 (default: drawn from the seed)")
    ap.add_argument("--name", help="scene name (default gen_KIND_SEED)")
    ap.add_argument("--solution", type=int, metavar="S",
                    help="cube: distinct solution S (1-240, canonical order) instead of a random filling")
    ap.add_argument("--orientation", type=int, default=0, choices=range(6), metavar="K",
                    help="cube with --solution: the face it stands on, 0-5 = -z +z +x -x +y -y (default 0)")
    a = ap.parse_args(argv)
    if a.seed < 0:
        ap.error("--seed: %d is negative" % a.seed)
    if a.formation and a.kind not in ("new-starts", "moved"):
        ap.error("--formation applies to new-starts and moved only")
    if a.pieces and a.kind != "random-structure":
        ap.error("--pieces applies to random-structure only")
    if a.solution is not None and a.kind != "cube":
        ap.error("--solution applies to cube only")
    if a.orientation and a.solution is None:
        ap.error("--orientation applies with --solution only")
    if a.name is not None and (not a.name or any(ch.isspace() or ch in ":#{}[],'\"" for ch in a.name)):
        ap.error("--name: '%s' is not a plain name" % a.name)
    try:
        text = generate(a.kind, a.seed, a.formation, a.pieces, a.name, solution=a.solution,
                        orientation=a.orientation)
    except (GenError, st.StructureError) as e:
        print("scenegen: %s --seed %d: %s" % (a.kind, a.seed, e), file=sys.stderr)
        return 1
    try:
        write_atomic(a.out, text)
    except OSError as e:
        print("scenegen: %s: %s" % (a.out, e), file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

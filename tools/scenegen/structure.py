"""Goal structures on the integer cell grid: every piece as (rotation,
translation) with cells R c + t, z = 0 the layer on the table.

The rules are the scene validator's (scenes/README.md, "What the reader
checks"), on the grid: a piece is supported when the centre of mass of its
cells lies strictly inside the convex hull of its bottom faces that rest on
the table (z = 0) or on a cell placed before it. The generator adds one rule
of its own: a piece can be lowered straight down into place, i.e. no cell
placed before it lies above any of its cells."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import soma  # noqa: E402

# Centre of mass inside the support polygon by at least this [cells]; on the
# grid it is either on an edge (0) or at least 1/12 of a cell inside.
COM_MARGIN = 0.05
FACE_NEIGHBOURS = ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))


class StructureError(Exception):
    pass


def cells_of(letter, R, t):
    return tuple(tuple(c[k] + t[k] for k in range(3)) for c in soma.rotate(R, soma.PIECES[letter]))


def _cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _hull(points):
    pts = sorted(set(points))
    if len(pts) < 3:
        return pts
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and _cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and _cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def _inside_by(hull, p):
    """Smallest distance from p to the edges of the ccw hull, negative outside."""
    if len(hull) < 3:
        return -1.0
    d = float("inf")
    for i in range(len(hull)):
        a, b = hull[i], hull[(i + 1) % len(hull)]
        ex, ey = b[0] - a[0], b[1] - a[1]
        d = min(d, _cross(a, b, p) / (ex * ex + ey * ey) ** 0.5)
    return d


def com_inside(cells, resting):
    """True when the centre of mass of `cells` lies strictly inside the hull
    of the bottom faces of the cells in `resting`."""
    corners = [(c[0] + dx, c[1] + dy) for c in resting for dx in (-0.5, 0.5) for dy in (-0.5, 0.5)]
    com = (sum(c[0] for c in cells) / len(cells), sum(c[1] for c in cells) / len(cells))
    return _inside_by(_hull(corners), com) >= COM_MARGIN


def supported(cells, placed):
    """The validator's support rule on the grid: placed is the set of cells
    already there."""
    resting = [c for c in cells if c[2] == 0 or (c[0], c[1], c[2] - 1) in placed]
    return bool(resting) and com_inside(cells, resting)


def lowerable(cells, placed_columns):
    """No placed cell above any of the piece's cells (placed_columns maps
    (x, y) to the highest placed z in that column)."""
    return all(placed_columns.get((c[0], c[1]), -1) < c[2] for c in cells)


def stable_rotations(letter):
    """The rotations that leave the piece resting stably on its lowest layer."""
    out = []
    for R in soma.ROTATIONS:
        rc = soma.rotate(R, soma.PIECES[letter])
        z0 = min(c[2] for c in rc)
        if com_inside(rc, [c for c in rc if c[2] == z0]):
            out.append(R)
    return out


def _columns(cells):
    col = {}
    for c in cells:
        col[(c[0], c[1])] = max(col.get((c[0], c[1]), -1), c[2])
    return col


def assembly_order(pieces):
    """An order (list of letters) in which every piece is supported and
    lowerable, or None. pieces: {letter: cells}. Depth-first over the placed
    sets (at most 2^7), ties in the order of `pieces`."""
    letters = list(pieces)
    dead = set()

    def rec(done, order, placed):
        if len(order) == len(letters):
            return list(order)
        if done in dead:
            return None
        cols = _columns(placed)
        for i, L in enumerate(letters):
            if done >> i & 1:
                continue
            cells = pieces[L]
            if supported(cells, placed) and lowerable(cells, cols):
                order.append(L)
                got = rec(done | 1 << i, order, placed | set(cells))
                order.pop()
                if got:
                    return got
        dead.add(done)
        return None
    return rec(0, [], frozenset())


def _candidates(letter, placed, max_extent, max_z):
    """Every distinct placement of the piece touching the structure by a face,
    clear of it, within the bounds, supported and lowerable; with the number
    of face contacts as weight. Fixed order (rotations, then translations)."""
    xs = [c[0] for c in placed]
    ys = [c[1] for c in placed]
    cols = _columns(placed)
    seen = {}
    for R in soma.ROTATIONS:
        rc = soma.rotate(R, soma.PIECES[letter])
        for tx in range(max(xs) - max_extent + 1 - min(c[0] for c in rc), min(xs) + max_extent - max(c[0] for c in rc)):
            for ty in range(max(ys) - max_extent + 1 - min(c[1] for c in rc),
                            min(ys) + max_extent - max(c[1] for c in rc)):
                for tz in range(-min(c[2] for c in rc), max_z + 1 - max(c[2] for c in rc)):
                    cells = tuple((c[0] + tx, c[1] + ty, c[2] + tz) for c in rc)
                    key = tuple(sorted(cells))
                    if key in seen or any(c in placed for c in cells):
                        continue
                    contacts = sum((c[0] + d[0], c[1] + d[1], c[2] + d[2]) in placed
                                   for c in cells for d in FACE_NEIGHBOURS)
                    if contacts == 0 or not supported(cells, placed) or not lowerable(cells, cols):
                        continue
                    seen[key] = (R, (tx, ty, tz), contacts)
    return list(seen.values())


def random_structure(rng, letters, max_layers, max_extent=5, tries=50):
    """A face-connected structure of the given pieces (placed in that order,
    each supported and lowerable when placed), at most max_layers high and
    max_extent cells wide in x and y. Returns {letter: (R, t)} in placing
    order. Placements are drawn with weight = face contacts, which keeps
    structures compact like the bundled formations."""
    for _ in range(tries):
        first = letters[0]
        R0 = rng.choice(stable_rotations(first))
        rc = soma.rotate(R0, soma.PIECES[first])
        t0 = tuple(-min(c[k] for c in rc) for k in range(3))
        out = {first: (R0, t0)}
        placed = set(cells_of(first, R0, t0))
        if max(c[2] for c in placed) > max_layers - 1:
            continue
        for L in letters[1:]:
            cand = _candidates(L, placed, max_extent, max_layers - 1)
            if not cand:
                break
            R, t, _ = cand[rng.weighted([c[2] for c in cand])]
            out[L] = (R, t)
            placed |= set(cells_of(L, R, t))
        else:
            return normalise(out)
    raise StructureError("no structure of %s in %d layers after %d tries" % ("".join(letters), max_layers, tries))


def normalise(struct):
    """The same structure shifted so that its cells start at x = y = z = 0."""
    allc = [c for L, (R, t) in struct.items() for c in cells_of(L, R, t)]
    lo = [min(c[k] for c in allc) for k in range(3)]
    return {L: (R, tuple(t[k] - lo[k] for k in range(3))) for L, (R, t) in struct.items()}


def structure_cells(struct):
    return {L: cells_of(L, R, t) for L, (R, t) in struct.items()}


def from_cells(pieces):
    """{letter: (R, t)} from {letter: cells}: the first rotation (soma.ROTATIONS
    order) that gives the same cells."""
    out = {}
    for L, cells in pieces.items():
        target = soma.normalised(cells)
        for R in soma.ROTATIONS:
            rc = soma.rotate(R, soma.PIECES[L])
            if soma.normalised(rc) == target:
                t = tuple(min(c[k] for c in cells) - min(c[k] for c in rc) for k in range(3))
                out[L] = (R, t)
                break
        else:
            raise StructureError("cells of %s are not piece %s: %s" % (L, L, sorted(cells)))
    return out


def layers_text(struct, indent="#   "):
    """The structure layer by layer, one letter per cell, x to the right and
    y up, as the bundled formations draw it."""
    cells = structure_cells(struct)
    at = {c: L for L, cs in cells.items() for c in cs}
    X = max(c[0] for c in at) + 1
    Y = max(c[1] for c in at) + 1
    Z = max(c[2] for c in at) + 1
    lines = []
    for z in range(Z):
        lines.append("%slayer %d:" % (indent, z))
        for y in range(Y - 1, -1, -1):
            lines.append(indent + "  " + " ".join(at.get((x, y, z), ".") for x in range(X)))
    return lines

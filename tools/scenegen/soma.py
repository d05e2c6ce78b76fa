"""The seven Soma pieces as integer cells, read from common/soma/soma.c (the
project's one definition), and the cube's rotation group.

Cells are in units of the cube edge, in the piece frame (origin at the centre
of cell (0,0,0)). Rotations are 3x3 integer matrices as tuples of rows."""
import itertools
import os
import re

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SOMA_C = os.path.join(REPO, "common", "soma", "soma.c")
LETTERS = "VLTZABP"


class SomaError(Exception):
    pass


def read_pieces(path=SOMA_C):
    """{letter: ((x, y, z), ...)} from the SOMA_PIECES initialiser in soma.c."""
    with open(path) as f:
        text = f.read()
    m = re.search(r"SOMA_PIECES\[SOMA_NUM_PIECES\]\s*=\s*\{(.*?)\n\};", text, re.S)
    if not m:
        raise SomaError("%s: no SOMA_PIECES initialiser found" % path)
    pieces = {}
    entry = re.compile(r"\{\s*'([A-Z])'\s*,\s*(\d+)\s*,\s*\{((?:\s*\{[^{}]*\}\s*,?)+)\}\s*\}")
    for e in entry.finditer(m.group(1)):
        letter, n = e.group(1), int(e.group(2))
        cells = [tuple(int(v) for v in c.split(","))
                 for c in re.findall(r"\{([^{}]*)\}", e.group(3))]
        if n > len(cells) or any(len(c) != 3 for c in cells):
            raise SomaError("%s: piece %s: malformed cells" % (path, letter))
        pieces[letter] = tuple(cells[:n])
    if "".join(sorted(pieces)) != "".join(sorted(LETTERS)):
        raise SomaError("%s: expected pieces %s, found %s" % (path, LETTERS, "".join(pieces)))
    return pieces


PIECES = read_pieces()


def _det(m):
    return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))


def _signed_permutations():
    out = []
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1, -1), repeat=3):
            m = tuple(tuple(signs[r] if c == perm[r] else 0 for c in range(3)) for r in range(3))
            out.append(m)
    return out


# The 48 symmetries of the cube (signed permutation matrices), in a fixed
# order; ROTATIONS are the 24 of determinant +1.
SYMMETRIES = _signed_permutations()
ROTATIONS = [m for m in SYMMETRIES if _det(m) == 1]
IDENTITY = ((1, 0, 0), (0, 1, 0), (0, 0, 1))


def det(m):
    return _det(m)


def apply(m, v):
    return tuple(m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2] for r in range(3))


def matmul(a, b):
    return tuple(tuple(sum(a[r][k] * b[k][c] for k in range(3)) for c in range(3)) for r in range(3))


def rotate(m, cells):
    return tuple(apply(m, c) for c in cells)


def normalised(cells):
    """The cells translated so that their minimum corner is (0,0,0), sorted."""
    lo = [min(c[k] for c in cells) for k in range(3)]
    return tuple(sorted(tuple(c[k] - lo[k] for k in range(3)) for c in cells))

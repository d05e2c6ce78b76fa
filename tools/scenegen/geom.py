"""Small deterministic helpers for the scene generator: a seeded RNG that does
not depend on the Python version, rotations as float matrices, roll-pitch-yaw
(URDF order, as scenes/README.md), and distances between convex polygons."""
import math

MASK64 = (1 << 64) - 1


class Rng:
    """splitmix64: every random choice of the generator goes through one of
    these, so the same seed gives the same scene on any Python."""

    def __init__(self, seed):
        self.state = seed & MASK64

    def next64(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK64
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
        return z ^ (z >> 31)

    def uniform(self, lo=0.0, hi=1.0):
        return lo + (hi - lo) * ((self.next64() >> 11) * (1.0 / (1 << 53)))

    def below(self, n):
        """An integer in [0, n), unbiased (rejection)."""
        if n <= 0:
            raise ValueError("below(%d)" % n)
        limit = (1 << 64) - (1 << 64) % n
        while True:
            v = self.next64()
            if v < limit:
                return v % n

    def choice(self, seq):
        return seq[self.below(len(seq))]

    def shuffled(self, seq):
        out = list(seq)
        for i in range(len(out) - 1, 0, -1):
            j = self.below(i + 1)
            out[i], out[j] = out[j], out[i]
        return out

    def weighted(self, weights):
        """An index drawn with probability proportional to the integer weights."""
        total = sum(weights)
        r = self.below(total)
        for i, w in enumerate(weights):
            if r < w:
                return i
            r -= w
        raise AssertionError("unreachable")


def rz(yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0))


def mat(a, b):
    return tuple(tuple(sum(a[r][k] * b[k][c] for k in range(3)) for c in range(3)) for r in range(3))


def mul(m, v):
    return tuple(m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2] for r in range(3))


def from_rpy(r, p, y):
    cr, sr, cp, sp = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
    rx = ((1.0, 0.0, 0.0), (0.0, cr, -sr), (0.0, sr, cr))
    ry = ((cp, 0.0, sp), (0.0, 1.0, 0.0), (-sp, 0.0, cp))
    return mat(rz(y), mat(ry, rx))


def _snap(a):
    """An angle within 1e-12 of a multiple of pi/2 becomes exactly that
    multiple (so axis-aligned parts read 1.5707963267948966, not 1.5707963267948963)."""
    k = round(a / (math.pi / 2))
    if abs(a - k * (math.pi / 2)) < 1e-12:
        return {0: 0.0, 1: math.pi / 2, -1: -math.pi / 2, 2: math.pi, -2: math.pi}[k]
    return a


def to_rpy(m):
    """(roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll); roll 0 at the
    pitch = +-pi/2 singularity. Checked by rebuilding the matrix."""
    if abs(m[2][0]) < 1.0 - 1e-12:
        p = math.atan2(-m[2][0], math.hypot(m[0][0], m[1][0]))
        r = math.atan2(m[2][1], m[2][2])
        y = math.atan2(m[1][0], m[0][0])
    else:
        p = -math.pi / 2 if m[2][0] > 0 else math.pi / 2
        r = 0.0
        y = math.atan2(-m[0][1], m[1][1])
    rpy = tuple(_snap(a) for a in (r, p, y))
    back = from_rpy(*rpy)
    err = max(abs(back[i][j] - m[i][j]) for i in range(3) for j in range(3))
    if err > 1e-9:
        raise AssertionError("rpy round trip off by %g" % err)
    return rpy


def square(cx, cy, half, yaw):
    """Corners (ccw) of a square of half edge `half` centred at (cx, cy), turned by yaw."""
    c, s = math.cos(yaw), math.sin(yaw)
    out = []
    for ux, uy in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        out.append((cx + half * (c * ux - s * uy), cy + half * (s * ux + c * uy)))
    return out


def _seg_dist(p, a, b):
    ax, ay = b[0] - a[0], b[1] - a[1]
    L2 = ax * ax + ay * ay
    t = 0.0 if L2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * ax + (p[1] - a[1]) * ay) / L2))
    return math.hypot(p[0] - a[0] - t * ax, p[1] - a[1] - t * ay)


def _separated(P, Q):
    """Separating-axis test for two convex polygons: True when some edge
    normal separates them (touching counts as not separated)."""
    for poly in (P, Q):
        n = len(poly)
        for i in range(n):
            a, b = poly[i], poly[(i + 1) % n]
            nx, ny = b[1] - a[1], a[0] - b[0]
            pp = [nx * v[0] + ny * v[1] for v in P]
            qq = [nx * v[0] + ny * v[1] for v in Q]
            if max(pp) < min(qq) or max(qq) < min(pp):
                return True
    return False


def poly_dist(P, Q):
    """Distance between two convex polygons (0 when they touch or overlap)."""
    if not _separated(P, Q):
        return 0.0
    d = math.inf
    for A, B in ((P, Q), (Q, P)):
        for v in A:
            for i in range(len(B)):
                d = min(d, _seg_dist(v, B[i], B[(i + 1) % len(B)]))
    return d

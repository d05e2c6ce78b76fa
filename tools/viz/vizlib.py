"""Shared code of the visualisation tools (tools/viz/*.py).

- the kinematics, link geometry, gripper and Soma pieces come from the C
  library itself (build/lib/libkin_viz.so, `make viz`) through ctypes: one
  source of truth, nothing copied into Python;
- a reader for plan files (common/wpf/FORMAT.md) and scene files
  (scenes/README.md) good enough for drawing (the C/C++ readers validate);
- matplotlib drawing of the arm, the gripper, the pieces and the table.
"""
import ctypes
import math
import os
import sys

import numpy as np

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
# The build directory: $BUILD as the Makefile exports it (build-san under
# SAN=1), relative to the repository unless absolute; build/ by default.
BUILD_DIR = os.path.join(REPO, os.environ.get("BUILD") or "build")
GEN_PYTHON = os.path.join(BUILD_DIR, "gen", "python")
LIBKIN_SO = os.path.join(BUILD_DIR, "lib", "libkin_viz.so")
if GEN_PYTHON not in sys.path:
    sys.path.insert(0, GEN_PYTHON)
# msgs/lcm_channels.py, the channel names (twin of msgs/lcm_channels.h)
MSGS_DIR = os.path.join(REPO, "msgs")
if MSGS_DIR not in sys.path:
    sys.path.insert(0, MSGS_DIR)
import lcm_channels as CHANNELS  # noqa: E402
# tools/pylib: the atomic writer the Python tools share
PYLIB_DIR = os.path.join(REPO, "tools", "pylib")
if PYLIB_DIR not in sys.path:
    sys.path.insert(0, PYLIB_DIR)
import atomic_write  # noqa: E402
from atomic_write import write_atomic  # noqa: E402,F401


def write_atomically(path, writer):
    """writer(tmp_path) writes the file, then it replaces path (directories made)."""
    return atomic_write.write_with(path, writer, make_dirs=True)


DOF = 6
MAX_SHAPES = 12
SHAPE_CAPSULE, SHAPE_BOX = 1, 2
GRIPPER_NUM_BOXES = 3
PIECE_NAMES = "VLTZABP"      # the Soma pieces; a scene may add its own parts (any other upper-case letter)
PART_MAX_CELLS = 8           # common/soma/part.h
# one colour per piece, in the order V L T Z A B P
PIECE_COLOURS = {"V": "#e6194b", "L": "#3cb44b", "T": "#4363d8", "Z": "#f58231",
                 "A": "#911eb4", "B": "#42d4f4", "P": "#f0c419"}
# a scene's own parts, by letter
OWN_PART_COLOURS = ("#808000", "#9a6324", "#469990", "#800000", "#000075", "#bfef45", "#fabed4")


def piece_name_ok(s):
    """One upper-case letter: a Soma piece or a scene's own part (wpf_piece_name_ok)."""
    return isinstance(s, str) and len(s) == 1 and "A" <= s <= "Z"


def piece_colour(name):
    return PIECE_COLOURS.get(name) or OWN_PART_COLOURS[(ord(name) - ord("A")) % len(OWN_PART_COLOURS)]


class VizError(Exception):
    """Bad input or missing build product; the message names where and why."""


# ---- ctypes binding of libkin ------------------------------------------------
class GripperParams(ctypes.Structure):
    _fields_ = [("finger_length_m", ctypes.c_double), ("finger_width_m", ctypes.c_double),
                ("finger_thickness_m", ctypes.c_double), ("tip_beyond_tcp_m", ctypes.c_double),
                ("palm_size_m", ctypes.c_double * 2), ("width_max_m", ctypes.c_double),
                ("rot_limit_rad", ctypes.c_double), ("tcp_in_flange_xyz", ctypes.c_double * 3),
                ("tcp_in_flange_rpy", ctypes.c_double * 3)]


class GripperBox(ctypes.Structure):
    _fields_ = [("T", ctypes.c_double * 16), ("size_m", ctypes.c_double * 3)]


class Shape(ctypes.Structure):
    _fields_ = [("link", ctypes.c_int), ("kind", ctypes.c_int), ("T_link_shape", ctypes.c_double * 16),
                ("radius_m", ctypes.c_double), ("length_m", ctypes.c_double), ("size_m", ctypes.c_double * 3),
                ("name", ctypes.c_char_p)]


class ArmModelHead(ctypes.Structure):
    """The leading fields of ur_model_t (common/kin/ur_model.h): name, code, DH."""
    _fields_ = [("name", ctypes.c_char_p), ("code", ctypes.c_int), ("dh_d_m", ctypes.c_double * 6),
                ("dh_a_m", ctypes.c_double * 6), ("dh_alpha_rad", ctypes.c_double * 6)]


class SomaPiece(ctypes.Structure):
    # part_t (common/soma/part.h): cells[PART_MAX_CELLS][3]
    _fields_ = [("name", ctypes.c_char), ("num_cells", ctypes.c_int), ("cells", (ctypes.c_int * 3) * PART_MAX_CELLS)]


_lib = None


def lib():
    global _lib
    if _lib is None:
        if not os.path.exists(LIBKIN_SO):
            raise VizError(f"{LIBKIN_SO} missing: run `make viz`")
        L = ctypes.CDLL(LIBKIN_SO)
        D = ctypes.POINTER(ctypes.c_double)
        M = ctypes.c_void_p
        L.ur_model_by_name.argtypes = [ctypes.c_char_p]
        L.ur_model_by_name.restype = M
        L.ur_fk_frames.argtypes = [M, D, D]
        L.ur_fk.argtypes = [M, D, D]
        L.ur_shape_poses.argtypes = [M, D, D]
        L.ur_shape_poses.restype = ctypes.c_int
        L.ur_shapes.argtypes = [M, ctypes.POINTER(Shape)]
        L.ur_shapes.restype = ctypes.c_int
        L.ur_ik_nearest.argtypes = [M, D, D, D]
        L.ur_ik_nearest.restype = ctypes.c_int
        L.gripper_params_default.argtypes = [ctypes.POINTER(GripperParams)]
        L.gripper_tcp_in_flange.argtypes = [ctypes.POINTER(GripperParams), D]
        L.gripper_boxes.argtypes = [ctypes.POINTER(GripperParams), ctypes.c_double, ctypes.POINTER(GripperBox)]
        L.soma_piece.argtypes = [ctypes.c_char]
        L.soma_piece.restype = ctypes.POINTER(SomaPiece)
        L.kin_pose_from_rpy.argtypes = [D, D, D]
        L.kin_pose_from_quat.argtypes = [D, D, D]
        L.kin_quat_from_pose.argtypes = [D, D]
        _lib = L
    return _lib


_model_name = "ur5e"
_model_ptr = None
MODELS = ("ur3e", "ur5e", "ur10e", "ur16e")   # ur_model.h's names


def set_model(name):
    """The arm the functions below compute for (a plan's robot line); ur5e until set."""
    global _model_name, _model_ptr, _shapes
    if name not in MODELS:
        raise VizError(f"unknown robot model '{name}', expected one of {' '.join(MODELS)}")
    if name != _model_name:
        _model_name, _model_ptr, _shapes = name, None, None


def model():
    """The ur_model_t pointer of the current model."""
    global _model_ptr
    if _model_ptr is None:
        _model_ptr = lib().ur_model_by_name(_model_name.encode())
    return _model_ptr


def model_dh():
    """The current model's DH table: {"d": [...], "a": [...], "alpha": [...]}."""
    h = ctypes.cast(model(), ctypes.POINTER(ArmModelHead)).contents
    return {"d": list(h.dh_d_m), "a": list(h.dh_a_m), "alpha": list(h.dh_alpha_rad)}


def _dptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def _c(a):
    return np.ascontiguousarray(a, dtype=np.float64)


def fk_frames(q):
    """The 7 link frames (base .. flange) in the base frame, shape (7, 4, 4)."""
    q = _c(q)
    out = np.zeros((DOF + 1, 16))
    lib().ur_fk_frames(model(), _dptr(q), _dptr(out))
    return out.reshape(DOF + 1, 4, 4)


def fk(q):
    q = _c(q)
    out = np.zeros(16)
    lib().ur_fk(model(), _dptr(q), _dptr(out))
    return out.reshape(4, 4)


def ik_nearest(T_base_flange, q_ref):
    """IK solution nearest to q_ref, or None."""
    T = _c(T_base_flange).reshape(16)
    qr = _c(q_ref)
    out = np.zeros(DOF)
    if lib().ur_ik_nearest(model(), _dptr(T), _dptr(qr), _dptr(out)) != 0:
        return None
    return out


_shapes = None


def link_shapes():
    """The arm's collision shapes (common/kin/ur5e_geom.h) as dicts."""
    global _shapes
    if _shapes is None:
        arr = (Shape * MAX_SHAPES)()
        n = lib().ur_shapes(model(), arr)
        _shapes = [{"link": s.link, "kind": s.kind, "radius": s.radius_m, "length": s.length_m,
                    "size": np.array(s.size_m[:]), "name": s.name.decode() if s.name else ""} for s in arr[:n]]
    return _shapes


def shape_poses(q):
    q = _c(q)
    out = np.zeros((MAX_SHAPES, 16))
    n = lib().ur_shape_poses(model(), _dptr(q), _dptr(out))
    return out[:n].reshape(n, 4, 4)


def gripper_params(overrides=None):
    """gripper_params_default() with a scene file's `gripper:` overrides."""
    p = GripperParams()
    lib().gripper_params_default(ctypes.byref(p))
    for key, val in (overrides or {}).items():
        if key == "palm_size":
            p.palm_size_m[0], p.palm_size_m[1] = float(val[0]), float(val[1])
        elif key == "tcp":
            if "xyz" in val:
                for i in range(3):
                    p.tcp_in_flange_xyz[i] = float(val["xyz"][i])
            if "rpy" in val:
                for i in range(3):
                    p.tcp_in_flange_rpy[i] = float(val["rpy"][i])
        else:
            field = {"finger_length": "finger_length_m", "finger_width": "finger_width_m",
                     "finger_thickness": "finger_thickness_m", "tip_beyond_tcp": "tip_beyond_tcp_m",
                     "width_max": "width_max_m", "rot_limit": "rot_limit_rad"}.get(key)
            if field is None:
                raise VizError(f"gripper: unknown key '{key}'")
            setattr(p, field, float(val))
    return p


def gripper_boxes(params, width):
    """[(T_tcp_box 4x4, size 3)] for palm, finger -y, finger +y."""
    arr = (GripperBox * GRIPPER_NUM_BOXES)()
    lib().gripper_boxes(ctypes.byref(params), float(width), arr)
    return [(np.array(b.T[:]).reshape(4, 4), np.array(b.size_m[:])) for b in arr]


def piece_cells(name, scene=None):
    """The cells of piece name: the scene's own part when the scene defines
    it (`parts`), else the Soma piece (libkin's table)."""
    if scene is not None and name in scene.parts:
        return scene.parts[name]
    p = lib().soma_piece(name.encode()[0:1])
    if not p:
        raise VizError(f"unknown piece '{name}': not a Soma piece" + ("" if scene is None else
                       f", and {scene.path or 'the scene'} defines no such part"))
    p = p.contents
    return [tuple(p.cells[i][:]) for i in range(p.num_cells)]


def pose_from_rpy(xyz, rpy):
    xyz, rpy = _c(xyz), _c(rpy)
    out = np.zeros(16)
    lib().kin_pose_from_rpy(_dptr(xyz), _dptr(rpy), _dptr(out))
    return out.reshape(4, 4)


def pose_from_quat(xyz, q_wxyz):
    xyz, q = _c(xyz), _c(q_wxyz)
    out = np.zeros(16)
    lib().kin_pose_from_quat(_dptr(xyz), _dptr(q), _dptr(out))
    return out.reshape(4, 4)


def quat_from_pose(T):
    T = _c(T).reshape(16)
    out = np.zeros(4)
    lib().kin_quat_from_pose(_dptr(T), _dptr(out))
    return out


def rot_y(r):
    c, s = math.cos(r), math.sin(r)
    T = np.eye(4)
    T[0, 0], T[0, 2], T[2, 0], T[2, 2] = c, s, -s, c
    return T


def slerp(q0, q1, s):
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    d = float(np.dot(q0, q1))
    if d < 0:
        q1, d = -q1, -d
    if d > 0.9995:
        q = q0 + s * (q1 - q0)
    else:
        th = math.acos(d)
        q = (math.sin((1 - s) * th) * q0 + math.sin(s * th) * q1) / math.sin(th)
    return q / np.linalg.norm(q)


# ---- plan files ----------------------------------------------------------------
class Plan:
    """What the drawing needs from a plan file: header, part poses, segments."""

    def __init__(self):
        self.path = ""
        self.scene = None
        self.robot = "ur5e"           # the robot line (ur_model.h name)
        self.tcp = np.eye(4)          # TCP in the flange frame
        self.home = None
        self.tolerance = None         # (m, rad) of the optional tolerance line
        self.release_m = 0.0          # optional release line: places open this far above the pose [m]
        self.parts = {}               # (piece, k) -> 4x4 in the base frame
        self.segments = []            # dicts with "kind": joint/line/grip/event, "line" (1-based)


def _floats(toks, n, path, ln, what):
    if len(toks) != n:
        raise VizError(f"{path}:{ln}: {what}: expected {n} numbers, got {len(toks)}")
    try:
        v = [float(t) for t in toks]
    except ValueError as e:
        raise VizError(f"{path}:{ln}: {what}: {e}") from None
    if not all(math.isfinite(x) for x in v):
        raise VizError(f"{path}:{ln}: {what}: not finite")
    return v


def load_plan(path):
    p = Plan()
    p.path = path
    try:
        lines = open(path, encoding="utf-8").read().split("\n")
    except OSError as e:
        raise VizError(f"{path}: {e.strerror}") from None
    block = None
    for ln, raw in enumerate(lines, 1):
        toks = raw.split("#", 1)[0].split()
        if not toks:
            continue
        kw, args = toks[0], toks[1:]
        if block is not None:
            if kw == "end":
                if block["kind"] == "joint" and not block["q"]:
                    raise VizError(f"{path}:{ln}: joint block without q lines")
                if block["kind"] == "line" and (block["to"] is None or block["q"] is None):
                    raise VizError(f"{path}:{ln}: line block needs one 'to' and one 'q'")
                p.segments.append(block)
                block = None
            elif kw == "q" and block["kind"] == "joint":
                block["q"].append(np.array(_floats(args, 6, path, ln, "q")))
            elif kw == "q" and block["kind"] == "line":
                block["q"] = np.array(_floats(args, 6, path, ln, "q"))
            elif kw == "to" and block["kind"] == "line":
                v = _floats(args, 7, path, ln, "to")
                block["to"] = pose_from_quat(v[:3], v[3:])
            elif kw == "contact" and block["kind"] == "line":
                # which end of the line touches (common/wpf/FORMAT.md); the executive times it
                if len(args) != 1 or args[0] not in ("start", "end", "both", "none"):
                    raise VizError(f"{path}:{ln}: contact: expected start, end, both or none")
                block["contact"] = args[0]
            else:
                raise VizError(f"{path}:{ln}: unexpected '{kw}' inside a {block['kind']} block")
            continue
        if kw == "wpf":
            if args != ["1"]:
                raise VizError(f"{path}:{ln}: only wpf 1 is known")
        elif kw == "robot":
            if len(args) != 1 or args[0] not in MODELS:
                raise VizError(f"{path}:{ln}: robot: expected one of {' '.join(MODELS)}")
            p.robot = args[0]
            set_model(args[0])   # the plan's arm for fk/ik/shapes below
        elif kw == "scene":
            p.scene = args[0] if args else None
        elif kw == "tcp":
            v = _floats(args, 7, path, ln, "tcp")
            p.tcp = pose_from_quat(v[:3], v[3:])
        elif kw == "home":
            p.home = np.array(_floats(args, 6, path, ln, "home"))
        elif kw == "tolerance":
            p.tolerance = tuple(_floats(args, 2, path, ln, "tolerance"))   # [m], [rad]
        elif kw == "release":
            p.release_m = _floats(args, 1, path, ln, "release")[0]   # the piece drops from there (FORMAT.md)
        elif kw == "part":
            if len(args) != 9 or not piece_name_ok(args[0]) or not args[1].isdigit():
                raise VizError(f"{path}:{ln}: part: expected 'part P k x y z qw qx qy qz'")
            v = _floats(args[2:], 7, path, ln, "part")
            p.parts[(args[0], int(args[1]))] = pose_from_quat(v[:3], v[3:])
        elif kw == "joint":
            block = {"kind": "joint", "q": [], "line": ln}
        elif kw == "line":
            v = _floats(args, 1, path, ln, "line speed")
            block = {"kind": "line", "speed": v[0], "to": None, "q": None, "line": ln}
        elif kw == "grip":
            v = _floats(args, 2, path, ln, "grip")
            p.segments.append({"kind": "grip", "width": v[0], "rotation": v[1], "line": ln})
        elif kw == "event":
            if len(args) != 3 or args[0] not in ("pick", "place") or not piece_name_ok(args[1]) or not args[2].isdigit():
                raise VizError(f"{path}:{ln}: event: expected 'event pick|place P k'")
            if (args[1], int(args[2])) not in p.parts:
                raise VizError(f"{path}:{ln}: event {args[0]} {args[1]} {args[2]}: pose not declared")
            p.segments.append({"kind": "event", "what": args[0], "piece": args[1], "k": int(args[2]), "line": ln})
        else:
            raise VizError(f"{path}:{ln}: unknown keyword '{kw}'")
    if block is not None:
        raise VizError(f"{path}:{len(lines)}: missing 'end' of the {block['kind']} block opened at line {block['line']}")
    if p.home is None:
        raise VizError(f"{path}: no 'home' line")
    return p


def plan_timeline(plan):
    """The plan moved kinematically, the timing of tests/viz/make_test_log.py:
    a joint leg takes max|dq| / 1 rad/s (at least 0.05 s), a line its length /
    its speed (TCP interpolated, configuration from ur5e_ik_nearest), a grip
    0.3 s, an event none. Not the executive's timing: for pictures of a plan
    without a run. [(duration s, f(s) -> (q, width, rotation), segment index,
    kind 1 joint 2 line 3 grip 0 event, event segment or None)]."""
    q = plan.home.copy()
    w, r = 0.0, 0.0
    out = []
    for i, seg in enumerate(plan.segments):
        if seg["kind"] == "joint":
            for qn in seg["q"]:
                qa, qb = q.copy(), qn.copy()
                d = max(0.05, float(np.max(np.abs(qb - qa))) / 1.0)
                out.append((d, (lambda s, qa=qa, qb=qb, w=w, r=r: (qa + s * (qb - qa), w, r)), i, 1, None))
                q = qb
        elif seg["kind"] == "line":
            qa = q.copy()
            Ta = fk(qa) @ plan.tcp
            Tb = seg["to"]
            pa, pb = Ta[:3, 3], Tb[:3, 3]
            qa_q, qb_q = quat_from_pose(Ta), quat_from_pose(Tb)
            T_tf_inv = np.linalg.inv(plan.tcp)
            d = max(0.05, float(np.linalg.norm(pb - pa)) / seg["speed"])
            state = {"q": qa}

            def f(s, pa=pa, pb=pb, qa_q=qa_q, qb_q=qb_q, qend=seg["q"], T_tf_inv=T_tf_inv, state=state, w=w, r=r):
                if s >= 1.0:
                    return qend.copy(), w, r
                T = pose_from_quat(pa + s * (pb - pa), slerp(qa_q, qb_q, s))
                qs = ik_nearest(T @ T_tf_inv, state["q"])
                if qs is None:
                    qs = state["q"]
                state["q"] = qs
                return qs, w, r
            out.append((d, f, i, 2, None))
            q = seg["q"].copy()
        elif seg["kind"] == "grip":
            wa, ra, wb, rb = w, r, seg["width"], seg["rotation"]
            out.append((0.3, (lambda s, q=q.copy(), wa=wa, ra=ra, wb=wb, rb=rb:
                              (q, wa + s * (wb - wa), ra + s * (rb - ra))), i, 3, None))
            w, r = wb, rb
        else:
            out.append((0.0, (lambda s, q=q.copy(), w=w, r=r: (q, w, r)), i, 0, seg))
    return out


# ---- scene files ------------------------------------------------------------------
class Scene:
    def __init__(self):
        self.path = ""
        self.name = ""
        self.cube = 0.03
        self.base = np.eye(4)         # robot base in the world
        self.home = None
        self.gripper = {}             # overrides
        self.table = None             # (centre 3, size 3)
        self.obstacles = []           # (name, T 4x4, size 3)
        self.parts = {}               # the file's own parts: name -> [(i, j, k), ...]
        self.pieces = {}              # piece -> {"start": T, "goal": T}
        self.order = []               # file order


def _pose(node, where):
    try:
        return pose_from_rpy([float(x) for x in node["xyz"]], [float(x) for x in node["rpy"]])
    except (KeyError, TypeError, ValueError) as e:
        raise VizError(f"{where}: expected {{xyz: [x, y, z], rpy: [r, p, y]}} ({e})") from None


def load_scene(path):
    import yaml
    try:
        doc = yaml.safe_load(open(path, encoding="utf-8"))
    except OSError as e:
        raise VizError(f"{path}: {e.strerror}") from None
    except yaml.YAMLError as e:
        raise VizError(f"{path}: {e}") from None
    if not isinstance(doc, dict) or doc.get("scene") != 1:
        raise VizError(f"{path}: not a scene file of format 1 (scenes/README.md)")
    s = Scene()
    s.path = path
    s.name = str(doc.get("name", ""))
    s.cube = float(doc.get("cube", 0.03))
    robot = doc.get("robot") or {}
    if "base" in robot:
        s.base = _pose(robot["base"], f"{path}: robot.base")
    s.home = np.array([float(x) for x in robot.get("home", [0] * 6)])
    s.gripper = doc.get("gripper") or {}
    t = doc.get("table")
    if not t:
        raise VizError(f"{path}: table: missing")
    s.table = (np.array(t["xyz"], float), np.array(t["size"], float))
    for i, o in enumerate(doc.get("obstacles") or []):
        s.obstacles.append((o.get("name", f"obstacle{i}"), _pose(o, f"{path}: obstacles[{i}]"), np.array(o["size"], float)))
    for i, pa in enumerate(doc.get("parts") or []):
        try:
            s.parts[str(pa["name"])] = [tuple(int(v) for v in c) for c in pa["cells"]]
        except (KeyError, TypeError, ValueError) as e:
            raise VizError(f"{path}: parts[{i}]: expected {{name: X, cells: [[i, j, k], ...]}} ({e})") from None
    for i, pc in enumerate(doc.get("pieces") or []):
        name = pc.get("piece")
        if name not in PIECE_NAMES and name not in s.parts:
            raise VizError(f"{path}: pieces[{i}].piece: '{name}' is not one of {PIECE_NAMES} "
                           f"nor a part of the file ({' '.join(s.parts) or 'none'})")
        s.pieces[name] = {"start": _pose(pc["start"], f"{path}: pieces[{i}].start"),
                          "goal": _pose(pc["goal"], f"{path}: pieces[{i}].goal")}
        s.order.append(name)
    return s


# ---- drawing ------------------------------------------------------------------------
def _box_faces(T, size):
    h = np.asarray(size) / 2.0
    corners = np.array([[sx * h[0], sy * h[1], sz * h[2], 1.0]
                        for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    w = (T @ corners.T).T[:, :3]
    idx = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [[w[i] for i in f] for f in idx]


def draw_box(ax, T, size, colour, alpha=1.0, edge="k", lw=0.4):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    pc = Poly3DCollection(_box_faces(T, size), facecolors=colour, edgecolors=edge, linewidths=lw, alpha=alpha)
    ax.add_collection3d(pc)


def draw_piece(ax, name, T_world_piece, cube, alpha=1.0, shrink=0.0, scene=None, cells=None):
    """The piece's cells as boxes: cells given, else the scene's part or the Soma piece."""
    for c in (cells if cells is not None else piece_cells(name, scene)):
        Tc = T_world_piece @ np.array([[1, 0, 0, c[0] * cube], [0, 1, 0, c[1] * cube], [0, 0, 1, c[2] * cube], [0, 0, 0, 1.0]])
        draw_box(ax, Tc, [cube - shrink] * 3, piece_colour(name), alpha=alpha)


def draw_table(ax, scene):
    """The table's top face (a flat polygon: matplotlib's 3D depth sorting
    copes better with one face than with a box) and the obstacles."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    centre, size = scene.table
    z = centre[2] + size[2] / 2
    hx, hy = size[0] / 2, size[1] / 2
    top = [[(centre[0] - hx, centre[1] - hy, z), (centre[0] + hx, centre[1] - hy, z),
            (centre[0] + hx, centre[1] + hy, z), (centre[0] - hx, centre[1] + hy, z)]]
    ax.add_collection3d(Poly3DCollection(top, facecolors="#e8dcc0", edgecolors="#a08860", linewidths=0.5, alpha=0.5))
    for _, To, so in scene.obstacles:
        draw_box(ax, To, so, "#888888", alpha=0.6)


def draw_piece_outline(ax, name, T_world_piece, cube, scene=None):
    """A piece as edges only (where it has to go)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    faces = []
    for c in piece_cells(name, scene):
        Tc = T_world_piece @ np.array([[1, 0, 0, c[0] * cube], [0, 1, 0, c[1] * cube], [0, 0, 1, c[2] * cube], [0, 0, 0, 1.0]])
        faces += _box_faces(Tc, [cube] * 3)
    ax.add_collection3d(Poly3DCollection(faces, facecolors="none", edgecolors=piece_colour(name), linewidths=0.5,
                                         linestyles="dashed", alpha=0.6))


def draw_arm(ax, q, T_world_base, grip_params, T_flange_tcp, width, colour="#7d8899", ppm=None):
    """The arm's capsules as thick lines (width from the radius), its boxes,
    and the gripper's palm and fingers. Returns the TCP pose in the world."""
    shapes = link_shapes()
    poses = shape_poses(q)
    if ppm is None:
        ppm = axes_points_per_metre(ax)
    for s, T in zip(shapes, poses):
        Tw = T_world_base @ T
        if s["kind"] == SHAPE_CAPSULE:
            a = Tw @ np.array([0, 0, -s["length"] / 2, 1.0])
            b = Tw @ np.array([0, 0, s["length"] / 2, 1.0])
            ax.plot([a[0], b[0]], [a[1], b[1]], [a[2], b[2]], color=colour, linewidth=max(1.5, 2 * s["radius"] * ppm),
                    solid_capstyle="round", alpha=0.55)
        else:
            draw_box(ax, Tw, s["size"], colour, alpha=0.55, edge=colour)
    frames = fk_frames(q)
    origins = np.array([(T_world_base @ F)[:3, 3] for F in frames])
    ax.plot(origins[:, 0], origins[:, 1], origins[:, 2], "o-", color="#202020", markersize=2, linewidth=0.6)
    T_tcp = T_world_base @ frames[DOF] @ T_flange_tcp
    for Tb, size in gripper_boxes(grip_params, width):
        draw_box(ax, T_tcp @ Tb, size, "#202020", alpha=0.95, edge="#000000")
    return T_tcp


def axes_points_per_metre(ax):
    """Rough drawing scale of a 3D axis: its width in points over the span
    of its x/y limits (capsules are drawn as lines that thick)."""
    span = max(np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()))
    return 0.75 * ax.get_position().width * ax.figure.get_figwidth() * 72.0 / span


def view_bounds(scene, points=()):
    """Axis box around the robot base, the pieces' starts and goals and any
    extra points (intermediate poses), a little above the table."""
    pts = [scene.base[:3, 3]] + [p[k][:3, 3] for p in scene.pieces.values() for k in ("start", "goal")] + list(points)
    pts = np.array(pts)
    z0 = scene.table[0][2] + scene.table[1][2] / 2
    lo = pts.min(axis=0) - 0.12
    hi = pts.max(axis=0) + 0.12
    lo[2], hi[2] = z0, z0 + 0.75
    return lo, hi


def setup_axes(ax, scene, title=None, elev=30, azim=-145, bounds=None):
    lo, hi = bounds if bounds is not None else view_bounds(scene)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(hi - lo, zoom=1.12)
    ax.view_init(elev=elev, azim=azim)
    ax.set_axis_off()
    if title:
        ax.set_title(title, fontsize=9)


def image_stats(path):
    """(width, height, number of distinct colours, std of the grey levels)."""
    from PIL import Image
    im = Image.open(path).convert("RGB")
    a = np.asarray(im, dtype=np.float64)
    grey = a.mean(axis=2)
    colours = len(np.unique(a.reshape(-1, 3).astype(np.uint32) @ np.array([65536, 256, 1], dtype=np.uint32)))
    return im.width, im.height, colours, float(grey.std())

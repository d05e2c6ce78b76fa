#!/usr/bin/env python3
"""tests/viz: every visualisation tool on small real inputs.

Input plan: build/bin/planner on tests/viz/two_pieces.yaml (V direct, L with
one re-grasp); when the planner is missing or fails, the plan it wrote
earlier (tests/viz/two_pieces.wpf), and the test says so.
Expected values come from independent computations: the plan's own event
lines, the log read back with the lcm module, the golden CAN frames
(msgs/golden_frames.txt, derived by hand), the scene's rpy.
"""
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.abspath(os.path.join(here, "..", ".."))
sys.path.insert(0, os.path.join(repo, "tools", "viz"))
import vizlib as V  # noqa: E402

import numpy as np  # noqa: E402

PY = sys.executable
TOOLS = os.path.join(repo, "tools", "viz")
SCENE = os.path.join(here, "two_pieces.yaml")
KEPT_PLAN = os.path.join(here, "two_pieces.wpf")
sys.path.insert(0, os.path.join(repo, "tests"))
import taplib  # noqa: E402
from taplib import check  # noqa: E402


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, cwd=repo, **kw)


def tool(name, *args):
    return run([PY, os.path.join(TOOLS, name)] + list(args))


def colour_present(png, hex_colour, hue_tol_deg=22.0, min_pixels=30):
    """At least min_pixels saturated pixels of the colour's hue. Hue, not
    RGB: matplotlib's 3D shading lightens and darkens faces."""
    import colorsys
    from PIL import Image
    hsv = np.asarray(Image.open(png).convert("HSV"), dtype=np.float64)
    h, sat = hsv[..., 0] * 360.0 / 255.0, hsv[..., 1] / 255.0
    r, g, b = (int(hex_colour[i:i + 2], 16) / 255.0 for i in (1, 3, 5))
    hue = colorsys.rgb_to_hsv(r, g, b)[0] * 360.0
    d = np.abs((h - hue + 180.0) % 360.0 - 180.0)
    return int(((d < hue_tol_deg) & (sat > 0.25)).sum()) >= min_pixels


def own_parts(build, art, tmp):
    """scenes/own_parts.yaml: the pictures draw the scene's own parts from
    its `parts` cells (read here straight from the YAML, not through vizlib)."""
    import yaml
    scene_path = os.path.join(repo, "scenes", "own_parts.yaml")
    doc = yaml.safe_load(open(scene_path))
    want = {p["name"]: sorted(tuple(c) for c in p["cells"]) for p in doc["parts"]}
    sc = V.load_scene(scene_path)
    got = {n: sorted(V.piece_cells(n, sc)) for n in want}
    check(got == want and len(want) == 3, "vizlib: a scene's own parts have the file's cells", f"{got} vs {want}")
    try:
        V.piece_cells("U")
        check(False, "vizlib: an own part without its scene is an error naming it", "no error")
    except V.VizError as e:
        check("'U'" in str(e), "vizlib: an own part without its scene is an error naming it", str(e))
    planner = os.path.join(build, "bin", "planner")
    plan, dump = os.path.join(tmp, "own_parts.wpf"), os.path.join(tmp, "own_parts_task.json")
    r = run([planner, scene_path, "-o", plan, "--seed", "1"])
    check(r.returncode == 0, "planner plans scenes/own_parts.yaml", r.stderr.strip()[-200:])
    if r.returncode != 0:
        return
    png = os.path.join(art, "own_parts_storyboard.png")
    r = tool("storyboard.py", scene_path, plan, "-o", png, "--cols", "3", "--dpi", "60", "--panel-size", "4")
    check(r.returncode == 0 and colour_present(png, V.piece_colour("O")),
          "storyboard.py draws own_parts with part O in its colour", r.stderr.strip()[-200:])
    r = run([planner, scene_path, "--seed", "1", "--dump-task", dump])
    cells = {}
    if r.returncode == 0:
        cells = {p["piece"]: sorted(tuple(c) for c in p["cells"]) for p in json.load(open(dump))["pieces"]}
    check(all(cells.get(n) == want[n] for n in want), "planner --dump-task carries each own part's cells",
          f"{cells}")
    # The log of a run with own parts: piece_poses.csv has their columns.
    log, summ, csvdir = (os.path.join(tmp, "own_parts" + x) for x in (".lcmlog", "_summary.json", "_csv"))
    r = run([PY, os.path.join(here, "make_test_log.py"), scene_path, plan, "-o", log, "--rate", "20", "--summary", summ])
    r2 = tool("lcmlog2csv.py", log, "-o", csvdir) if r.returncode == 0 else r
    pp = []
    if r2.returncode == 0 and os.path.exists(os.path.join(csvdir, "piece_poses.csv")):
        with open(os.path.join(csvdir, "piece_poses.csv"), newline="") as fh:
            pp = list(csv.DictReader(fh))
    want_pos = json.load(open(summ))["last"][V.CHANNELS.SIM_PIECE_POSES]["positions"] if r.returncode == 0 else {}
    got_pos = {p: [float(pp[-1].get(f"{p}_{c}") or "nan") for c in "xyz"] for p in want_pos} if pp else {}
    check(pp and set(want) <= set(want_pos) and got_pos == want_pos,
          "lcmlog2csv: piece_poses.csv has the own parts' columns, last positions exact",
          f"{got_pos} vs {want_pos}; {r.stderr.strip()[-120:]} {r2.stderr.strip()[-120:]}")
    gpng = os.path.join(art, "own_parts_graph_I.png")
    r = tool("orientation_graph.py", dump, "--piece", "I", "-o", gpng)
    check(r.returncode == 0 and os.path.getsize(gpng) > 0, "orientation_graph.py draws own part I from the dump",
          r.stderr.strip()[-200:])


def main():
    # Programs and artefacts under $BUILD (the Makefile exports it: build-san
    # under SAN=1); the tools themselves read build/'s venv, types and libkin.
    build = os.path.join(repo, os.environ.get("BUILD") or "build")
    art = os.path.join(build, "tests", "viz")
    os.makedirs(art, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="viz-test-", dir=build)

    # ---- the plan ----------------------------------------------------------
    plan = os.path.join(tmp, "two_pieces.wpf")
    planner = os.path.join(build, "bin", "planner")
    source = None
    if os.access(planner, os.X_OK):
        try:
            r = run([planner, SCENE, "-o", plan, "--seed", "1", "--time-limit", "60"])
        except OSError as e:   # e.g. being relinked right now
            r = subprocess.CompletedProcess([planner], 126, "", str(e))
        if r.returncode == 0 and os.path.exists(plan):
            source = os.path.relpath(planner, repo)
        else:
            print(f"# planner exit {r.returncode} ({r.stderr.strip().splitlines()[-1:] if r.stderr else ''}); "
                  f"using the kept plan tests/viz/two_pieces.wpf")
    if source is None:
        plan = KEPT_PLAN
        source = "tests/viz/two_pieces.wpf"
    print(f"# plan from {source}")
    events = [l.split() for l in open(plan) if l.startswith("event ")]
    check(len(events) >= 4, "the plan has pick and place events", f"{len(events)}")

    # ---- storyboard ----------------------------------------------------------
    png = os.path.join(art, "storyboard.png")
    r = tool("storyboard.py", SCENE, plan, "-o", png, "--cols", "3", "--dpi", "60", "--panel-size", "4")
    check(r.returncode == 0, "storyboard.py runs", r.stderr.strip())
    m = re.search(r"(\d+) panels", r.stdout)
    check(m and int(m.group(1)) == len(events), "storyboard: one panel per pick and place event",
          f"{r.stdout.strip()} vs {len(events)} event lines")
    if os.path.exists(png):
        w, h, colours, std = V.image_stats(png)
        rows = math.ceil(len(events) / 3)
        ew, eh = round(3 * 4 * 60), round((rows * 4 * 0.95 + 0.6) * 60)
        check(abs(w - ew) <= 2 and abs(h - eh) <= 2, "storyboard: image size from the panel grid", f"{w}x{h}, expected {ew}x{eh}")
        check(colours > 50 and std > 5, "storyboard: not blank", f"{colours} colours, std {std:.1f}")
        for p in ("V", "L"):
            check(colour_present(png, V.PIECE_COLOURS[p]), f"storyboard: piece {p} is drawn (its colour is in the picture)")
        check(not colour_present(png, V.PIECE_COLOURS["P"]), "storyboard: a piece not in the scene is not drawn",
              "the colour of P appears")
    else:
        check(False, "storyboard: output exists", png)
    r = tool("storyboard.py", SCENE, os.path.join(here, "test_viz_tools.py"), "-o", os.path.join(tmp, "bad.png"))
    check(r.returncode == 2 and "test_viz_tools.py:" in r.stderr and not os.path.exists(os.path.join(tmp, "bad.png")),
          "storyboard: a bad plan is an error naming file:line, nothing written", f"exit {r.returncode}: {r.stderr.strip()[:120]}")

    # ---- LCM log -> CSV ----------------------------------------------------------
    log = os.path.join(tmp, "run.lcmlog")
    summ = os.path.join(tmp, "summary.json")
    r = run([PY, os.path.join(here, "make_test_log.py"), SCENE, plan, "-o", log, "--rate", "20", "--summary", summ])
    check(r.returncode == 0, "stand-in log written", r.stderr.strip())
    import lcm
    counts = {}
    for ev in lcm.EventLog(log, "r"):
        counts[ev.channel] = counts.get(ev.channel, 0) + 1
    summary = json.load(open(summ))
    check(counts == summary["counts"], "the log read back has what was written", f"{counts} vs {summary['counts']}")
    csvdir = os.path.join(tmp, "csv")
    r = tool("lcmlog2csv.py", log, "-o", csvdir)
    check(r.returncode == 0, "lcmlog2csv.py runs", r.stderr.strip())

    def rows(name):
        p = os.path.join(csvdir, name + ".csv")
        if not os.path.exists(p):
            return None
        with open(p, newline="") as fh:
            return list(csv.DictReader(fh))
    js, es, pp = rows("joint_state"), rows("executive_status"), rows("piece_poses")
    expect_js = counts.get(V.CHANNELS.UR5E_JOINT_STATE, 0) + counts.get(V.CHANNELS.SIM_JOINT_STATE, 0)
    check(js is not None and len(js) == expect_js, "joint_state.csv: one row per joint_state_t message",
          f"{None if js is None else len(js)} rows, {expect_js} messages")
    check(es is not None and len(es) == counts.get(V.CHANNELS.EXEC_STATUS, 0), "executive_status.csv: one row per message",
          f"{None if es is None else len(es)} vs {counts.get(V.CHANNELS.EXEC_STATUS)}")
    check(pp is not None and len(pp) == counts.get(V.CHANNELS.SIM_PIECE_POSES, 0), "piece_poses.csv: one row per message",
          f"{None if pp is None else len(pp)} vs {counts.get(V.CHANNELS.SIM_PIECE_POSES)}")
    if js:
        last_sim = [r for r in js if r["channel"] == V.CHANNELS.SIM_JOINT_STATE][-1]
        got = [float(last_sim[f"position_{j}"]) for j in V_J]
        check(got == summary["last"][V.CHANNELS.SIM_JOINT_STATE]["position"],
              "joint_state.csv: last SIM_JOINT_STATE positions exact",
              f"{got} vs {summary['last'][V.CHANNELS.SIM_JOINT_STATE]['position']}")
    if pp:
        last = pp[-1]
        want = summary["last"][V.CHANNELS.SIM_PIECE_POSES]["positions"]
        got = {p: [float(last[f"{p}_{c}"]) for c in "xyz"] for p in want}
        check(got == want, "piece_poses.csv: last piece positions exact", f"{got} vs {want}")
        check(all(last[f"{p}_x"] == "" for p in "TZABP"), "piece_poses.csv: absent pieces are empty")
    if es:
        check(es[0]["state_name"] == "RUNNING" and es[-1]["state_name"] == "DONE",
              "executive_status.csv: state names", f"{es[0]['state_name']} .. {es[-1]['state_name']}")
    r = tool("lcmlog2csv.py", SCENE, "-o", os.path.join(tmp, "csv2"))
    check(r.returncode == 2 and "not an LCM log" in r.stderr, "lcmlog2csv: a file that is not a log is an error",
          f"exit {r.returncode}: {r.stderr.strip()[:120]}")

    # ---- replay GIF -----------------------------------------------------------
    gif = os.path.join(art, "replay.gif")
    fps, speed, maxf = 5.0, 20.0, 12
    r = tool("replay_gif.py", SCENE, log, "-o", gif, "--fps", str(fps), "--speed", str(speed), "--max-frames", str(maxf),
             "--dpi", "50", "--size", "5")
    check(r.returncode == 0, "replay_gif.py runs", r.stderr.strip())
    if os.path.exists(gif):
        from PIL import Image
        im = Image.open(gif)
        # utime span of the joint states (the generator's samples are 1/20 s apart)
        span = (math.floor(summary["duration_s"] * 20 + 1e-9)) / 20
        expect = min(maxf, int(span * 1e6 // (speed * 1e6 / fps)) + 1)
        check(im.n_frames == expect, "replay GIF: frame count", f"{im.n_frames}, expected {expect}")
        check(im.size == (250, 200), "replay GIF: frame size from --size and --dpi", f"{im.size}")
        im.seek(0)
        f0 = np.asarray(im.convert("RGB"), dtype=np.int32)
        im.seek(im.n_frames // 2)
        fm = np.asarray(im.convert("RGB"), dtype=np.int32)
        check(f0.std() > 5 and np.abs(f0 - fm).sum() > 1000, "replay GIF: frames are not blank and the arm moves",
              f"std {f0.std():.1f}, diff {np.abs(f0 - fm).sum()}")
    else:
        check(False, "replay GIF written", gif)

    # ---- orientation graph ----------------------------------------------------------
    gpng = os.path.join(art, "orientation_graph.png")
    r = tool("orientation_graph.py", SCENE, "--plan", plan, "--piece", "L", "-o", gpng)
    check(r.returncode == 0, "orientation_graph.py runs", r.stderr.strip())
    m = re.search(r"path (.*) ->  ?" + re.escape(gpng) + "|path ([-+xyz> ]+) -> /", r.stdout)
    path = re.findall(r"[-+][xyz]", r.stdout.split("path", 1)[1]) if "path" in r.stdout else []
    sc = V.load_scene(SCENE)

    def down(T):
        v = T[:3, :3].T @ np.array([0, 0, -1.0])
        i = int(np.argmax(np.abs(v)))
        return ("+" if v[i] > 0 else "-") + "xyz"[i]
    want_start, want_goal = down(sc.pieces["L"]["start"]), down(sc.pieces["L"]["goal"])
    check(len(path) >= 3 and path[0] == want_start and path[-1] == want_goal,
          "orientation graph: L's path runs from its start family to its goal family via a re-grasp",
          f"path {path}, start {want_start}, goal {want_goal}")
    if os.path.exists(gpng):
        w, h, colours, std = V.image_stats(gpng)
        check((w, h) == (720, 720) and colours > 50, "orientation graph: image sane", f"{w}x{h}, {colours} colours")
        check(colour_present(gpng, "#d62728"), "orientation graph: the chosen path is drawn (red)")
    r = tool("orientation_graph.py", SCENE, "--piece", "Z", "-o", os.path.join(tmp, "z.png"))
    check(r.returncode == 2 and "piece Z" in r.stderr, "orientation graph: a piece not in the scene is an error",
          f"exit {r.returncode}: {r.stderr.strip()[:100]}")

    # ---- CAN log decoding ----------------------------------------------------------
    golden = []
    for line in open(os.path.join(repo, "msgs", "golden_frames.txt")):
        t = line.split("#", 1)[0].split()
        if len(t) >= 2:
            golden.append((int(t[0], 16), t[1], dict(kv.split("=") for kv in t[2:])))
    canlog = os.path.join(tmp, "golden.log")
    with open(canlog, "w") as fh:
        for i, (cid, data, _) in enumerate(golden):
            fh.write(f"(1700000000.{i * 1000:06d}) vcan0 {cid:03X}#{data}\n")
        fh.write("(1700000001.000000) vcan0 7FF#0102\n")      # not in the protocol
        fh.write("(1700000001.000100) vcan0 080#00\n")        # SYNC with DLC 1
    import cantools
    import canlog_decode as C
    db = cantools.database.load_file(os.path.join(repo, "msgs", "ur5e_hil.dbc"))
    dec = list(C.decode(C.read_log(canlog), db))
    check(len(dec) == len(golden) + 2, "canlog_decode: one row per frame", f"{len(dec)} rows, {len(golden) + 2} frames")
    bad = []
    for (cid, data, want), row in zip(golden, dec):
        for k, v in want.items():
            got = row["signals"].get(k)
            gv = getattr(got, "value", got)
            sig = db.get_message_by_frame_id(cid).get_signal_by_name(k)
            if gv is None or abs(float(gv) - float(v)) > sig.scale / 2 + 1e-12:
                bad.append(f"{cid:03X} {k}={v} got {got}")
    check(not bad and golden, f"canlog_decode: the {len(golden)} golden frames decode to their hand-derived values",
          "; ".join(bad[:5]))
    check("unknown ID" in dec[-2]["note"] and "DLC 1" in dec[-1]["note"],
          "canlog_decode: unknown IDs and wrong DLCs are flagged, not dropped", f"{dec[-2]['note']!r} {dec[-1]['note']!r}")
    r = tool("canlog_decode.py", canlog, "--ids", "081", "--summary")
    check(r.returncode == 0 and "EMCY_EXECUTIVE" in r.stdout and "error_code=ESTOP" in r.stdout
          and "ARM_SP_A" not in r.stdout, "canlog_decode CLI: --ids 081 shows the e-stop emergency by name",
          r.stdout[:200] + r.stderr[:200])
    with open(os.path.join(tmp, "junk.log"), "w") as fh:
        fh.write("(1700000000.000000) vcan0 080#0000\nthis is not candump\n")
    r = tool("canlog_decode.py", os.path.join(tmp, "junk.log"))
    check(r.returncode == 2 and "junk.log:2" in r.stderr, "canlog_decode: a bad line is an error naming file:line",
          r.stderr.strip()[:120])

    own_parts(build, art, tmp)

    print(f"# pictures in {art}; scratch {tmp}")
    if not taplib.failures:
        import shutil
        shutil.rmtree(tmp, ignore_errors=True)
    return 1 if taplib.failures else 0


V_J = ["J1", "J2", "J3", "J4", "J5", "J6"]

if __name__ == "__main__":
    sys.exit(main())

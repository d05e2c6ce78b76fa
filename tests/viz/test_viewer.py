#!/usr/bin/env python3
"""The replay page (tools/viz/replay_html.py) in a real browser: Debian's
Chromium, headless, WebGL in SwiftShader, driven over the DevTools protocol
(tools/viz/headless.py), inside a private network namespace.

Inputs, made here: the one-piece scene planned by build/bin/planner and
replayed natively by tools/dev/replay_local.py (the real sim and executive,
LCM recorded); the same report with an unplanned contact added; the plan
alone; formation 1 planned, with a kinematic log from make_test_log.py, for
the size and speed targets. Every page must open with no console error, no
failed request and no request for anything but the file itself (and the
data: modules inside it). Checks read the three.js scene through
window.viewer and the screenshots' pixels where the page projects a point;
expected values come from common/kin through ctypes (vizlib), the scene
file and the sim report. Screenshots: build/tests/viz/viewer/*.png.
"""
import json
import math
import os
import random
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(REPO, "tools", "viz"))
sys.path.insert(0, os.path.join(REPO, "tests"))
import vizlib as V  # noqa: E402
import headless as H  # noqa: E402
import taplib  # noqa: E402

import numpy as np  # noqa: E402

BUILD = V.BUILD_DIR
OUT = os.path.join(BUILD, "tests", "viz", "viewer")
PY = os.path.join(REPO, "build", "venv", "bin", "python")
W, HGT = 1280, 720
OPEN_TARGET_MS, FPS_TARGET = 2000.0, 30.0


def run(cmd, **kw):
    r = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        raise RuntimeError("%s: exit %d\n%s%s" % (" ".join(cmd), r.returncode, r.stdout[-2000:], r.stderr[-2000:]))
    return r.stdout


def make_inputs():
    os.makedirs(OUT, exist_ok=True)
    bins = os.path.join(BUILD, "bin")
    one = os.path.join(OUT, "one_piece.wpf")
    run([os.path.join(bins, "planner"), "tests/hil/one_piece.yaml", "-o", one, "--seed", "1"])
    dev = os.path.join(OUT, "one_piece-run")
    shutil.rmtree(dev, ignore_errors=True)
    run([sys.executable, "tools/dev/replay_local.py", "tests/hil/one_piece.yaml", one, "--out", dev, "--lcm-log", "--no-html"])
    rep = json.load(open(os.path.join(dev, "report.json")))
    # A failed run: one unplanned contact of a finger with the table while
    # the hand goes down to the piece (at 60 % of the time to the pick).
    contact = dict(rep)
    contact["episodes"] = [{"kind": "robot_contact", "t_start_s": 0.0, "t_end_s": 0.0, "bodies": ["finger_pos_y", "table"],
                            "max_depth_m": 0.0012}]
    contact["unplanned_contacts"] = contact["unplanned_robot_contacts"] = 1
    f1 = os.path.join(OUT, "formation1.wpf")
    run([os.path.join(bins, "planner"), "scenes/formation1.yaml", "-o", f1, "--seed", "1"])
    f1log = os.path.join(OUT, "formation1-kinematic.lcm")
    run([PY, "tests/viz/make_test_log.py", "scenes/formation1.yaml", f1, "-o", f1log])
    return one, dev, rep, contact, f1, f1log


def offset_log(src, dst, dq):
    """A copy of an LCM log whose commanded joint 1 (UR5E_JOINT_STATE
    position_cmd) is dq rad off the measured one: a run that did not follow."""
    import lcm
    sys.path.insert(0, os.path.join(BUILD, "gen", "python"))
    from ur5e_msgs import joint_state_t
    fp = joint_state_t._get_packed_fingerprint()
    out = lcm.EventLog(dst, "w", overwrite=True)
    for ev in lcm.EventLog(src, "r"):
        data = ev.data
        if ev.channel == "UR5E_JOINT_STATE" and data[:8] == fp:
            m = joint_state_t.decode(data)
            m.position_cmd = [m.position_cmd[0] + dq] + list(m.position_cmd[1:])
            data = m.encode()
        out.write_event(ev.timestamp, ev.channel, data)
    out.close()
    return dst


def page(out, *args):
    run([PY, "tools/viz/replay_html.py"] + list(args) + ["-o", out])
    return out


def world_tcp(scene, plan, q):
    return scene.base @ V.fk(np.asarray(q, float)) @ plan.tcp


def pixel(path, xy):
    from PIL import Image
    im = Image.open(path).convert("RGB")
    x, y = int(round(xy[0])), int(round(xy[1]))
    # the median of a 5x5 patch: the point, not an edge line through it
    a = np.asarray(im, dtype=int)[max(0, y - 2):y + 3, max(0, x - 2):x + 3].reshape(-1, 3)
    return tuple(int(v) for v in np.median(a, axis=0))


def clear_of_panels(b, xy):
    """True when xy lies on the canvas and under none of the page's panels."""
    return b.eval("(() => { const [x, y] = %s; const c = document.querySelector('#view canvas').getBoundingClientRect();"
                  " if (x < c.left || x > c.right || y < c.top || y > c.bottom) return false;"
                  " return ![...document.querySelectorAll('.panel, #bar')].some(p => { const r = p.getBoundingClientRect();"
                  " return x >= r.left && x <= r.right && y >= r.top && y <= r.bottom; }); })()" % json.dumps(list(xy)))


def open_page(b, path, frag):
    url = "file://" + path
    b.navigate("about:blank")
    b.wait_for("document.readyState === 'complete'")
    t0 = time.monotonic()
    b.navigate(url + "#" + frag)
    b.wait_for("window.viewer && window.viewer.ready")
    wall = time.monotonic() - t0
    b.eval("window.viewer.rendered()")
    return url, wall


def blueish(c):
    return c[2] > c[0] + 25 and c[2] > c[1] + 5


def like(c, hex_colour):
    """The pixel's hue is the piece colour's (lighting changes brightness)."""
    ref = np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)], float)
    got = np.array(c, float)
    if got.max() < 25:
        return False
    return float(np.dot(ref / np.linalg.norm(ref), got / np.linalg.norm(got))) > 0.97


class Tap:
    def check(self, cond, name, why=""):
        return taplib.check(cond, name, why)

    def note(self, text):
        print("# " + text)
        sys.stdout.flush()

    def done(self):
        return taplib.exit_status()


def rotation_angle(R):
    return math.acos(max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0)))


def main():
    t = Tap()
    for f in (PY, V.LIBKIN_SO, H.CHROMIUM, os.path.join(BUILD, "bin", "planner"), os.path.join(BUILD, "bin", "sim")):
        if not os.path.exists(f):
            t.check(False, "prerequisites", f"{f} missing (make viz, make deps)")
            return t.done()
    try:
        one, dev, rep, contact, f1, f1log = make_inputs()
    except RuntimeError as e:
        t.check(False, "inputs: plan and native replay of the one-piece scene", str(e))
        return t.done()
    scene = V.load_scene(os.path.join(REPO, "tests/hil/one_piece.yaml"))
    plan = V.load_plan(one)
    log, report = os.path.join(dev, "lcm.log"), os.path.join(dev, "report.json")
    p_run = page(os.path.join(OUT, "one_piece.html"), one, log, report)
    # the contact 60 % of the way to the pick, from the page's own timeline of this run
    with open(p_run) as fh:
        blob = fh.read().split('<script type="application/json" id="replay-data">', 1)[1].split("</script>", 1)[0]
    data = json.loads(blob)
    t_pick = next(e["t"] for e in data["events"] if e["kind"] == "pick")
    contact["episodes"][0]["t_start_s"] = round(0.6 * t_pick, 3)
    contact["episodes"][0]["t_end_s"] = round(0.6 * t_pick + 0.05, 3)
    c_path = os.path.join(OUT, "report-contact.json")
    json.dump(contact, open(c_path, "w"), indent=1)
    p_contact = page(os.path.join(OUT, "one_piece-contact.html"), one, log, c_path)
    p_plan = page(os.path.join(OUT, "one_piece-plan.html"), one)
    p_offset = page(os.path.join(OUT, "one_piece-offset.html"), one,
                    offset_log(log, os.path.join(OUT, "one_piece-offset.lcm"), 0.3), report)
    p_f1 = page(os.path.join(OUT, "formation1.html"), f1, f1log)
    size_mb = os.path.getsize(p_f1) / 1e6
    t.check(size_mb < 5.0, "formation page under 5 MB", f"{size_mb:.2f} MB")
    t.note(f"page sizes: one-piece {os.path.getsize(p_run) / 1e6:.2f} MB, formation 1 {size_mb:.2f} MB")

    cam = "1.75,-1.25,0.95,0.2,-0.02,0.32"
    with H.Browser(width=W, height=HGT) as b:
        # ---- the real run at t = 0: arm at home, FK as common/kin's
        url, _ = open_page(b, p_run, f"t=0&cam={cam}")
        shot0 = b.screenshot(os.path.join(OUT, "one_piece-t0.png"))
        st = b.eval("viewer.state()")
        dq = float(np.max(np.abs(np.array(st["q"][:6]) - plan.home)))
        t.check(dq < 1e-3, "t=0: the measured arm is at the plan's home", f"max |q - home| {dq:.2e} rad")
        T_home = world_tcp(scene, plan, plan.home)
        e = float(np.max(np.abs(np.array(st["tcp"]).reshape(4, 4)[:3, 3] - T_home[:3, 3])))
        t.check(e < 1e-4, "t=0: the drawn TCP is at FK(home) of common/kin", f"{e:.2e} m")
        rng = random.Random(1)
        worst = 0.0
        for k in range(6):
            q = list(plan.home) if k == 0 else [rng.uniform(-math.pi, math.pi) for _ in range(6)]
            Tp = np.array(b.eval(f"viewer.tcpOf({json.dumps(q)})")).reshape(4, 4)
            worst = max(worst, float(np.max(np.abs(Tp - world_tcp(scene, plan, q)))))
        t.check(worst < 1e-9, "the page's forward kinematics equals ur5e_fk (6 configurations, TCP pose)", f"max {worst:.2e}")
        # pixels: the joint housings at home are drawn where they project
        shapes = V.link_shapes()
        poses = V.shape_poses(plan.home)
        hits = []
        for s, T in zip(shapes, poses):
            if s["name"] in ("shoulder_hub", "elbow_hub", "wrist1", "wrist2"):
                xy = b.eval(f"viewer.project({json.dumps(list((scene.base @ T)[:3, 3]))})")
                if clear_of_panels(b, xy):
                    hits.append((s["name"], pixel(shot0, xy)))
        good = [h for h in hits if blueish(h[1])]
        t.check(len(hits) >= 3 and len(good) == len(hits), "t=0 screenshot: the arm's joint housings are drawn at home",
                f"{hits}")
        # ---- the end: the piece at its goal, as the report says
        b.eval("location.hash = '#t=end&cam=%s'" % cam)
        b.wait_for("Math.abs(viewer.time() - viewer.duration) < 1e-6")
        b.eval("window.viewer.rendered()")
        shot1 = b.screenshot(os.path.join(OUT, "one_piece-end.png"))
        st = b.eval("viewer.state()")
        Tl = np.array(st["pieces"]["L"]).reshape(4, 4)
        goal = scene.pieces["L"]["goal"]
        pos_err, rot_err = float(np.linalg.norm(Tl[:3, 3] - goal[:3, 3])), rotation_angle(goal[:3, :3].T @ Tl[:3, :3])
        t.check(pos_err < 2e-3 and rot_err < math.radians(2), "t=end: the piece is drawn at its goal",
                f"{pos_err * 1e3:.3f} mm {math.degrees(rot_err):.3f} deg")
        fin = rep["pieces"][0]["final"]["xyz"]
        d = float(np.linalg.norm(Tl[:3, 3] - np.array(fin)))
        t.check(d < 5e-4, "t=end: the drawn piece is where the sim report's final pose is", f"{d * 1e3:.3f} mm")
        cells = [c for c in V.piece_cells("L")]
        hits = []
        for c in cells:
            p = (goal @ np.array([c[0] * scene.cube, c[1] * scene.cube, c[2] * scene.cube + scene.cube / 2, 1.0]))[:3]
            xy = b.eval(f"viewer.project({json.dumps(list(p))})")
            if clear_of_panels(b, xy):
                hits.append(pixel(shot1, xy))
        t.check(len(hits) == len(cells) and all(like(h, V.PIECE_COLOURS["L"]) for h in hits),
                "t=end screenshot: the goal cells' tops show the piece's colour", f"{hits}")
        status = b.eval("document.getElementById('status').textContent")
        t.check(status == "OK", "the real run's report shows OK", status)
        rows = b.eval("document.querySelectorAll('#errors tr').length")
        t.check(rows == 1 + len(rep["pieces"]), "the final-error table has a row per piece", f"{rows} rows")
        b.eval("location.hash = '#t=12.5'")
        b.wait_for("Math.abs(viewer.time() - Math.min(12.5, viewer.duration)) < 1e-6", timeout=5)
        t.check(True, "a #t= hash moves the replay to that time")
        problems = b.problems(url)
        t.check(not problems, "the real run's page: no console error, failed or outside request", "; ".join(problems))

        # ---- the contact: its marker at its time, the run FAILED with why
        b.events.clear()
        t0 = contact["episodes"][0]["t_start_s"]
        url, _ = open_page(b, p_contact, f"t={t0}&cam={cam}")
        shot = b.screenshot(os.path.join(OUT, "one_piece-contact.png"))
        st = b.eval("viewer.state()")
        mk = st["markers"][0] if st["markers"] else None
        t.check(mk is not None and mk["visible"] and mk["hot"], "contact: its marker is shown at its time", f"{mk}")
        if mk:
            # where the report's body is at that time, from common/kin: the finger's box centre
            qi = np.array(b.eval("viewer.state().q"))[:6]
            params = V.gripper_params(scene.gripper)
            Tb = V.gripper_boxes(params, float(b.eval("viewer.state().q[6]")))[2][0]
            want = (world_tcp(scene, plan, qi) @ Tb)[:3, 3]
            dd = float(np.linalg.norm(np.array(mk["p"]) - want))
            t.check(dd < 0.005, "contact: the marker is at the finger (finger_pos_y) at that time", f"{dd * 1e3:.1f} mm away")
            xy = b.eval(f"viewer.project({json.dumps(mk['p'])})")
            c = pixel(shot, xy)
            t.check(clear_of_panels(b, xy) and c[0] > 170 and c[1] < 110 and c[2] < 130,
                    "contact screenshot: the marker's red where it projects", f"{c} at {xy}")
        marks = b.eval("document.querySelectorAll('#marks span.contact').length")
        t.check(marks == 1, "contact: one contact mark on the timeline", f"{marks}")
        status = b.eval("[document.getElementById('status').textContent, document.getElementById('why').textContent]")
        t.check(status[0] == "FAILED" and "unplanned contact" in status[1], "contact: the run shows FAILED and why", f"{status}")
        problems = b.problems(url)
        t.check(not problems, "the contact page: no console error, failed or outside request", "; ".join(problems))

        # ---- planned beside measured: a log whose command is 0.3 rad off on joint 1
        b.events.clear()
        url, _ = open_page(b, p_offset, f"t={0.6 * t_pick:.3f}&cam={cam}")
        shot = b.screenshot(os.path.join(OUT, "one_piece-ghost.png"))
        st = b.eval("viewer.state()")
        Tg = np.array(st["tcpGhost"]).reshape(4, 4)
        want = world_tcp(scene, plan, st["qCmd"][:6])
        dg = float(np.max(np.abs(Tg[:3, 3] - want[:3, 3])))
        dm = float(np.linalg.norm(Tg[:3, 3] - np.array(st["tcp"]).reshape(4, 4)[:3, 3]))
        t.check(st["ghostShown"] and dg < 1e-6 and dm > 0.05,
                "ghost: the commanded arm is drawn at FK(position_cmd), apart from the measured one",
                f"shown {st['ghostShown']}, {dg:.1e} m from FK, {dm * 1e3:.0f} mm from the measured TCP")
        xy = b.eval(f"viewer.project({json.dumps(list(Tg[:3, 3] + Tg[:3, 2] * -0.11))})")  # the palm
        c = pixel(shot, xy)
        t.check(clear_of_panels(b, xy) and c[0] > c[2] + 40 and c[0] > 150, "ghost screenshot: orange where its palm projects",
                f"{c} at {xy}")
        problems = b.problems(url)
        t.check(not problems, "the ghost page: no console error, failed or outside request", "; ".join(problems))

        # ---- the plan alone: a storyboard from home to the goal
        b.events.clear()
        url, _ = open_page(b, p_plan, f"t=0&cam={cam}")
        st = b.eval("viewer.state()")
        dq = float(np.max(np.abs(np.array(st["q"][:6]) - plan.home)))
        mode = b.eval("viewer.data.mode")
        t.check(mode == "plan" and dq < 1e-6, "plan only: the arm starts at home", f"{mode}, {dq:.2e} rad")
        b.eval("document.getElementById('next').click()")
        t1 = b.eval("viewer.time()")
        t.check(t1 > 0, "plan only: 'next pose' steps forward", f"t = {t1}")
        b.eval("location.hash = '#t=end'")
        b.wait_for("Math.abs(viewer.time() - viewer.duration) < 1e-6", timeout=5)
        b.eval("window.viewer.rendered()")
        b.screenshot(os.path.join(OUT, "one_piece-plan-end.png"))
        st = b.eval("viewer.state()")
        last = max(k for (p, k) in plan.parts if p == "L")
        want = scene.base @ plan.parts[("L", last)]
        d = float(np.linalg.norm(np.array(st["pieces"]["L"]).reshape(4, 4)[:3, 3] - want[:3, 3]))
        t.check(d < 1e-4, "plan only: at the end the piece is at the plan's goal pose", f"{d * 1e3:.3f} mm")
        n_ev = sum(1 for s in plan.segments if s["kind"] == "event")
        n_marks = b.eval("document.querySelectorAll('#marks span.event:not(.grip)').length")
        t.check(n_marks == n_ev, "plan only: every pick and place is marked on the timeline", f"{n_marks} of {n_ev}")
        problems = b.problems(url)
        t.check(not problems, "the plan page: no console error, failed or outside request", "; ".join(problems))

    # ---- formation 1: opening time and scrubbing speed (fresh browsers, best of 2)
    opens, fpss = [], []
    for k in range(2):
        with H.Browser(width=W, height=HGT) as b:
            url, wall = open_page(b, p_f1, "t=0")
            opens.append((b.eval("viewer.readyMs"), wall * 1e3))
            c0 = b.cpu_seconds()
            fpss.append(b.eval("viewer.scrub(150)", timeout=120))
            fpss[-1]["cpu_ms"] = (b.cpu_seconds() - c0) * 1e3 / 151
            if k == 0:
                b.screenshot(os.path.join(OUT, "formation1-t0.png"))
            problems = b.problems(url)
            t.check(not problems, f"formation page (browser {k + 1}): no console error, failed or outside request",
                    "; ".join(problems))
    best_open = min(o[0] for o in opens)
    best = max(fpss, key=lambda f: f["fps"])
    t.note("formation 1 open (navigation start to first frame): %s ms; wall from navigate: %s ms; load %s" % (
        ", ".join("%.0f" % o[0] for o in opens), ", ".join("%.0f" % o[1] for o in opens), open("/proc/loadavg").read().split()[0]))
    t.note("formation 1 scrub at %dx%d: %s fps (worst frame %s ms; browser CPU %s ms per frame)" % (
        W, HGT, ", ".join("%.1f" % f["fps"] for f in fpss), ", ".join("%.0f" % f["worst_ms"] for f in fpss),
        ", ".join("%.1f" % f["cpu_ms"] for f in fpss)))
    # Speed targets are benchmark figures, never asserted in make test (the
    # notes above print them); VIEWER_PERF=enforce makes them checks, for a
    # run on a quiet machine (tools/viz/README.md).
    if os.environ.get("VIEWER_PERF") == "enforce":
        t.check(best_open <= OPEN_TARGET_MS, f"formation page opens in {OPEN_TARGET_MS / 1e3:g} s or less",
                f"{best_open:.0f} ms")
        t.check(best["fps"] >= FPS_TARGET, f"scrubbing formation 1 renders at {FPS_TARGET:g} fps or better (SwiftShader)",
                f"{best['fps']:.1f} fps")
    return t.done()


if __name__ == "__main__":
    sys.exit(main())

"""bench: what every section uses: the repository root, the targets and the
paper's figures, running programs (with something beside them), percentiles,
atomic writes, the data directory, number formatting, the machine, the
program snapshots, Markdown tables."""
import datetime
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tools", "pylib"))
import atomic_write  # noqa: E402


def write_atomic(path, text, mode="w"):
    return atomic_write.write_atomic(path, text, mode, make_dirs=True)


def write_with(path, writer):
    return atomic_write.write_with(path, writer, make_dirs=True)


REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The paper's Table 2 (Applied Sciences 10(3):749, 2020): planning time [s] of
# three trials per formation on a 1.8 GHz Core i7 with 16 GB RAM.
PAPER_TABLE2 = {
    "Formation 1": [129.3, 116.4, 136.5],
    "Formation 2": [121.6, 133.1, 121.7],
    "Formation 3": [81.8, 104.3, 86.1],
    "Formation 4": [99.7, 118.0, 110.2],
    "Formation 5": [99.2, 84.8, 94.1],
}
PAPER_MEANS = {"Formation 1": 127.4, "Formation 2": 125.5, "Formation 3": 90.7, "Formation 4": 109.3,
               "Formation 5": 92.7}

TARGETS = {
    "planner_median_s": 1.0,
    "exec_p99_ratio": 1.5,
    "tick_compute_us": 20.0,
    "tick_instructions": 50000,
    "allocations": 0,
    "sim_rtf": 10.0,
    "e2e_s": 30.0,
}


# ---------------------------------------------------------------- utilities
def log(msg):
    print("bench: " + msg, file=sys.stderr, flush=True)


def loadavg():
    return [round(x, 2) for x in os.getloadavg()]


def run(cmd, timeout=None, env=None, cwd=REPO):
    """Runs cmd; returns dict(rc, out, err, wall_s, cpu_s, maxrss_mb, load_before, load_after).
    rc is -signal when killed by a signal, 124 on timeout."""
    return run_with_beside(cmd, None, None, 0.0, timeout=timeout, env=env, cwd=cwd)[0]


def run_with_beside(cmd, beside, stop_when, delay_s, timeout=None, env=None, cwd=REPO):
    """Runs cmd as run() does and, delay_s after its start, beside (a program
    that runs until SIGINT, e.g. cyclictest without -l; None: nothing beside);
    beside is sent SIGINT as soon as stop_when() is true or cmd has ended.
    Returns (res of cmd as run() gives it, dict(rc, out, err, wall_s,
    load_before) of beside, or None when it never started)."""
    lb = loadavg()
    t0 = time.monotonic()
    bres = None
    with tempfile.TemporaryFile() as fo, tempfile.TemporaryFile() as fe, \
            tempfile.TemporaryFile() as bo, tempfile.TemporaryFile() as be:
        try:
            p = subprocess.Popen(cmd, stdout=fo, stderr=fe, env=env, cwd=cwd, start_new_session=True)
        except OSError as e:
            return ({"rc": 126, "out": "", "err": "bench: cannot run %s: %s" % (cmd[0], e), "wall_s": 0.0,
                     "cpu_s": None, "maxrss_mb": None, "load_before": lb, "load_after": loadavg()}, None)
        q, tq, qlb = None, None, None
        rc, ru = None, None
        deadline = None if timeout is None else t0 + timeout

        def stop_beside():
            if q is None or q.poll() is not None:
                return
            q.send_signal(signal.SIGINT)
            try:
                q.wait(timeout=10)
            except subprocess.TimeoutExpired:
                q.kill()
                q.wait()
        while True:
            pid, status, ru = os.wait4(p.pid, os.WNOHANG)
            if pid == p.pid:
                rc = os.waitstatus_to_exitcode(status)
                p.returncode = rc
                break
            now = time.monotonic()
            if q is None and beside is not None and now - t0 >= delay_s:
                qlb = loadavg()
                tq = now
                try:
                    q = subprocess.Popen(beside, stdout=bo, stderr=be, cwd=cwd, start_new_session=True)
                except OSError as e:
                    bres = {"rc": 126, "out": "", "err": "bench: cannot run %s: %s" % (beside[0], e), "wall_s": 0.0,
                            "load_before": qlb}
                    q = False
            elif q and stop_when():
                stop_beside()
            if deadline is not None and now > deadline:
                os.killpg(p.pid, 9)
                _, status, ru = os.wait4(p.pid, 0)
                p.returncode = rc = 124
                break
            time.sleep(0.01)
        if q:
            stop_beside()
            bo.seek(0)
            be.seek(0)
            bres = {"rc": q.returncode, "out": bo.read().decode(errors="replace"),
                    "err": be.read().decode(errors="replace"), "wall_s": time.monotonic() - tq, "load_before": qlb}
        wall = time.monotonic() - t0
        fo.seek(0)
        fe.seek(0)
        out = fo.read().decode(errors="replace")
        err = fe.read().decode(errors="replace")
    return ({"rc": rc, "out": out, "err": err, "wall_s": wall,
             "cpu_s": (ru.ru_utime + ru.ru_stime) if ru else None,
             "maxrss_mb": (ru.ru_maxrss / 1024.0) if ru else None,
             "load_before": lb, "load_after": loadavg()}, bres)


def pct(values, q):
    """Percentile by linear interpolation between closest ranks (numpy's default)."""
    v = sorted(values)
    if not v:
        return None
    if len(v) == 1:
        return v[0]
    k = (len(v) - 1) * q
    f = math.floor(k)
    c = min(f + 1, len(v) - 1)
    return v[f] + (v[c] - v[f]) * (k - f)


def hist_pct(hist, q):
    """hist: dict bin_us -> count. Smallest bin with at least q of the samples at or below it."""
    total = sum(hist.values())
    if total == 0:
        return None
    need = math.ceil(q * total)
    acc = 0
    for b in sorted(hist):
        acc += hist[b]
        if acc >= need:
            return b
    return max(hist)


def save_json(out, name, obj):
    write_atomic(os.path.join(out, "data", name), json.dumps(obj, indent=1, sort_keys=True) + "\n")


def load_json(out, name):
    p = os.path.join(out, "data", name)
    if not os.path.exists(p):
        return None
    with open(p) as f:
        return json.load(f)


def fmt(x, nd=3):
    """Numbers for tables: integers as integers, else 3-4 significant digits."""
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        if math.isnan(x) or math.isinf(x):
            return "-"
        if x.is_integer() and abs(x) < 1e15:
            return "%d" % x
        a = abs(x)
        s = "%.0f" % x if a >= 1000 else "%.1f" % x if a >= 100 else "%.2f" % x if a >= 10 else \
            "%.3f" % x if a >= 0.01 else "%.3g" % x
        return s.rstrip("0").rstrip(".") if "." in s and "e" not in s else s
    return str(x)


def machine_info():
    info = {}
    try:
        lscpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
    except OSError:
        lscpu = ""
    keep = ("Architecture", "Model name", "CPU(s)", "Thread(s) per core", "Core(s) per socket", "CPU MHz",
            "CPU max MHz", "BogoMIPS", "Hypervisor vendor", "Virtualization type", "L1d cache", "L2 cache",
            "L3 cache")
    info["lscpu"] = [l.strip() for l in lscpu.splitlines() if l.split(":")[0].strip() in keep]
    info["kernel"] = " ".join(os.uname()[2:4])
    info["hostname"] = socket.gethostname()
    info["nproc"] = os.cpu_count()
    try:
        with open("/proc/meminfo") as f:
            info["memtotal"] = f.readline().split(":")[1].strip()
    except OSError:
        info["memtotal"] = "?"
    info["date"] = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")
    info["load"] = loadavg()
    try:
        info["git"] = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True,
                                     text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", REPO, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        if dirty:
            info["git"] += " (+ uncommitted changes)"
    except OSError:
        info["git"] = "?"
    return info


def snapshot_programs(cfg):
    """Copies build/bin/{planner,executive,sim} into the work directory and runs
    the copies: colleagues rebuild build/ while a long benchmark runs. Waits up
    to 120 s for a program that is being relinked."""
    import hashlib
    cfg.bin, cfg.bin_info = {}, {}
    dst_dir = os.path.join(cfg.work, "bin")
    os.makedirs(dst_dir, exist_ok=True)
    for name in ("planner", "executive", "sim"):
        src = os.path.join(cfg.build, "bin", name)
        dst = os.path.join(dst_dir, name)
        for _ in range(120):
            if os.access(src, os.X_OK):
                break
            time.sleep(1)
        if not os.access(src, os.X_OK):
            cfg.bin[name] = src   # reported as "not built" by its section
            continue
        shutil.copy2(src, dst + ".tmp")
        os.replace(dst + ".tmp", dst)
        with open(dst, "rb") as f:
            digest = hashlib.sha256(f.read()).hexdigest()[:12]
        cfg.bin[name] = dst
        cfg.bin_info[name] = "%s (sha256 %s, built %s)" % (
            os.path.relpath(src, REPO), digest,
            datetime.datetime.fromtimestamp(os.path.getmtime(src), datetime.timezone.utc).strftime("%H:%M:%S UTC"))


# ------------------------------------------------------------------ report
def md_table(header, rows):
    s = "| " + " | ".join(header) + " |\n|" + "|".join("---" for _ in header) + "|\n"
    for r in rows:
        s += "| " + " | ".join(fmt(x) if not isinstance(x, str) else x for x in r) + " |\n"
    return s

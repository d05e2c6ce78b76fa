"""Debian's Chromium, headless, driven over the DevTools protocol through a
pipe (--remote-debugging-pipe: NUL-separated JSON on fds 3 and 4), so no
port is opened and no Python package is needed. For the replay page's test
(tests/viz/test_viewer.py) and its documentation screenshot.

WebGL is SwiftShader's (software GL through ANGLE); the flags keep Chromium
from reaching for the network on its own (component updates, sync,
background requests, first-run), in a fresh profile.
"""
import base64
import fcntl
import json
import os
import re
import select
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "pylib"))
from atomic_write import write_atomic  # noqa: E402

CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
FLAGS = ["--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--ignore-gpu-blocklist", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--no-first-run", "--no-default-browser-check", "--disable-extensions",
         "--disable-default-apps", "--metrics-recording-only", "--disable-domain-reliability",
         "--disable-features=Translate,OptimizationHints,MediaRouter,InterestFeedContentSuggestions",
         "--disable-gpu-compositing", "--mute-audio", "--hide-scrollbars", "--remote-debugging-pipe"]


class BrowserError(Exception):
    pass


class Browser:
    """One Chromium with one page (tab) attached in flat mode."""

    def __init__(self, width=1280, height=800, extra_flags=(), timeout=30.0):
        if not os.access(CHROMIUM, os.X_OK):
            raise BrowserError(f"{CHROMIUM}: not found (Debian's package chromium; make deps)")
        self.timeout = timeout
        self.profile = tempfile.mkdtemp(prefix="viewer-chromium-")
        to_child_r, self._w = os.pipe()
        self._r, from_child_w = os.pipe()

        def fds():
            # via fds above 4, so that neither dup2 overwrites the other's source
            r, w = (fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (to_child_r, from_child_w))
            os.dup2(r, 3)
            os.dup2(w, 4)
        self.stderr = open(os.path.join(self.profile, "stderr.txt"), "w+")
        self.proc = subprocess.Popen([CHROMIUM] + FLAGS + list(extra_flags) +
                                     [f"--user-data-dir={self.profile}", f"--window-size={width},{height}", "about:blank"],
                                     stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=self.stderr,
                                     pass_fds=(3, 4), preexec_fn=fds)
        os.close(to_child_r)
        os.close(from_child_w)
        self._buf = b""
        self._id = 0
        self.events = []
        page = None
        t0 = time.monotonic()
        while page is None:
            targets = self.call("Target.getTargets")["targetInfos"]
            page = next((t for t in targets if t["type"] == "page"), None)
            if page is None:
                if time.monotonic() - t0 > timeout:
                    raise BrowserError("no page target")
                time.sleep(0.05)
        self.session = self.call("Target.attachToTarget", targetId=page["targetId"], flatten=True)["sessionId"]
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.send(domain + ".enable")
        self.send("Emulation.setDeviceMetricsOverride", width=width, height=height, deviceScaleFactor=1, mobile=False)

    # ---- protocol
    def _read_message(self, deadline):
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self._r], [], [], left)[0]:
                raise BrowserError("timed out waiting for Chromium")
            chunk = os.read(self._r, 1 << 20)
            if not chunk:
                raise BrowserError("Chromium closed the pipe: " + self._stderr_tail())
            self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def call(self, method, session=None, timeout=None, **params):
        self._id += 1
        cmd = {"id": self._id, "method": method, "params": params}
        if session:
            cmd["sessionId"] = session
        os.write(self._w, json.dumps(cmd).encode() + b"\0")
        deadline = time.monotonic() + (timeout or self.timeout)
        while True:
            m = self._read_message(deadline)
            if m.get("id") == self._id:
                if "error" in m:
                    raise BrowserError(f"{method}: {m['error'].get('message')}")
                return m.get("result", {})
            if "method" in m:
                self.events.append(m)

    def send(self, method, timeout=None, **params):
        """A command to the page's session."""
        return self.call(method, session=self.session, timeout=timeout, **params)

    def pump(self, seconds):
        """Collect events for a while."""
        deadline = time.monotonic() + seconds
        try:
            while True:
                m = self._read_message(deadline)
                if "method" in m:
                    self.events.append(m)
        except BrowserError as e:
            if "timed out" not in str(e):
                raise

    # ---- page helpers
    def navigate(self, url):
        self.send("Page.navigate", url=url)

    def eval(self, expr, timeout=None):
        r = self.send("Runtime.evaluate", expression=expr, returnByValue=True, awaitPromise=True, timeout=timeout)
        if "exceptionDetails" in r:
            d = r["exceptionDetails"]
            raise BrowserError(f"{expr[:60]}: {d.get('exception', {}).get('description') or d.get('text')}")
        return r["result"].get("value")

    def wait_for(self, expr, timeout=None):
        deadline = time.monotonic() + (timeout or self.timeout)
        while True:
            try:
                if self.eval(expr):
                    return
            except BrowserError:
                pass
            if time.monotonic() > deadline:
                raise BrowserError(f"timed out waiting for {expr}")
            time.sleep(0.02)

    def screenshot(self, path):
        data = base64.b64decode(self.send("Page.captureScreenshot", format="png")["data"])
        return write_atomic(path, data, "wb")

    def problems(self, allowed_url):
        """Console errors, uncaught exceptions, failed requests and any request
        for something other than the page itself or a data: URL inside it."""
        out = []
        for ev in self.events:
            m, p = ev["method"], ev.get("params", {})
            if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console.%s: %s" % (p["type"], " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))))
            elif m == "Runtime.exceptionThrown":
                d = p.get("exceptionDetails", {})
                out.append("exception: %s" % (d.get("exception", {}).get("description") or d.get("text")))
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                out.append("log error: %s (%s)" % (p["entry"].get("text"), p["entry"].get("url", "")))
            elif m == "Network.requestWillBeSent":
                url = p.get("request", {}).get("url", "")
                if not (url.split("#", 1)[0] == allowed_url.split("#", 1)[0] or url.startswith("data:")):
                    out.append("request: %s" % url)
            elif m == "Network.loadingFailed" and not p.get("canceled"):
                out.append("request failed: %s %s" % (p.get("type", ""), p.get("errorText", "")))
        return [re.sub(r"data:[^\s)]{40,}", "data:...", x)[:600] for x in out]

    def cpu_seconds(self):
        """CPU time (user + system) of this browser's processes so far: every
        process whose command line names its profile directory."""
        total, tck = 0.0, os.sysconf("SC_CLK_TCK")
        for pid in filter(str.isdigit, os.listdir("/proc")):
            try:
                if self.profile not in open(f"/proc/{pid}/cmdline").read():
                    continue
                f = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            total += (int(f[11]) + int(f[12])) / tck
        return total

    def requests(self):
        return [ev["params"]["request"]["url"] for ev in self.events if ev["method"] == "Network.requestWillBeSent"]

    def _stderr_tail(self):
        try:
            self.stderr.seek(0)
            return self.stderr.read()[-2000:]
        except (OSError, ValueError):
            return ""

    def close(self):
        try:
            self.call("Browser.close", timeout=5)
        except (BrowserError, OSError):
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        for fd in (self._r, self._w):
            try:
                os.close(fd)
            except OSError:
                pass
        self.stderr.close()
        shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

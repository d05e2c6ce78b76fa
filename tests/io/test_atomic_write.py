#!/usr/bin/env python3
"""tools/pylib/atomic_write.py: a complete file or none, the old file kept on
a failure, no temporary left behind, a missing directory an error unless asked."""
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "pylib"))
import atomic_write as A  # noqa: E402

failed = 0


def check(ok, name, why=""):
    global failed
    failed += not ok
    print(("ok - " if ok else "not ok - ") + name + ("" if ok else ": " + why))


d = tempfile.mkdtemp(prefix="atomic_write.")
p = os.path.join(d, "out.txt")
A.write_atomic(p, "one\n")
check(open(p).read() == "one\n" and oct(os.stat(p).st_mode & 0o777) == "0o644", "text written, mode 0644")
A.write_atomic(p, b"\x00two", "wb")
check(open(p, "rb").read() == b"\x00two", "bytes replace it")


def half_then_fail(tmp):
    with open(tmp, "w") as f:
        f.write("half")
    raise RuntimeError("writer failed")


try:
    A.write_with(p, half_then_fail)
    check(False, "a failing writer raises")
except RuntimeError:
    check(open(p, "rb").read() == b"\x00two", "a failing writer leaves the old file as it was")
check(sorted(os.listdir(d)) == ["out.txt"], "no temporary file left", str(os.listdir(d)))
seen = []
A.write_with(os.path.join(d, "fig.png"), lambda tmp: seen.append(os.path.splitext(tmp)[1]) or open(tmp, "w").close())
check(seen == [".png"], "the temporary keeps the extension (savefig picks the format by it)", str(seen))
missing = os.path.join(d, "no", "such", "dir", "x.txt")
try:
    A.write_atomic(missing, "x")
    check(False, "a missing directory is an error")
except OSError:
    check(not os.path.exists(os.path.dirname(missing)), "a missing directory is an error, and none is made")
A.write_atomic(missing, "x", make_dirs=True)
check(open(missing).read() == "x", "make_dirs makes it")
sys.exit(1 if failed else 0)

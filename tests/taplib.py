"""TAP lines for the Python tests: `ok - NAME`, or `not ok - NAME: why`, and
one failure counter for the exit status (tests/run.sh counts the lines; a
test exits non-zero when any check failed). The C/C++ tests use tests/tap.h.

    sys.path.insert(0, os.path.join(REPO, "tests")); import taplib
    taplib.check(x == 1, "x is one", "x = %r" % x)
    sys.exit(taplib.exit_status())
"""
import sys

failures = 0   # checks that failed so far [count]


def check(cond, name, why=""):
    """Print the TAP line of one check; returns cond."""
    global failures
    if cond:
        print("ok - " + name)
    else:
        failures += 1
        print("not ok - %s%s" % (name, ": " + why if why else ""))
    sys.stdout.flush()
    return cond


def exit_status():
    """1 if any check failed, else 0."""
    return 1 if failures else 0

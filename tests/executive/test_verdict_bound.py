#!/usr/bin/env python3
"""tools/pylib/assembly_verdict.py, the Python judge of a replay, uses the
executive's end-of-run bound (executive/exec_limits.h) and judges reports as
the executive would: within, on and over the bound, non-finite, blow-up."""
import math
import os
import re
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "tools", "pylib"))
import assembly_verdict as V  # noqa: E402

failed = 0


def check(ok, name, why=""):
    global failed
    failed += not ok
    print(("ok - " if ok else "not ok - ") + name + ("" if ok else ": " + why))


def c_value(text, name):
    m = re.search(r"#define\s+%s\s+(.+?)\s*/\*" % name, text)
    if not m or not re.fullmatch(r"[0-9eE.+\-*/() ]+", m.group(1)):
        return None
    return eval(m.group(1), {"__builtins__": {}})  # digits and operators only, checked above


hdr = open(os.path.join(REPO, "executive", "exec_limits.h")).read()
pos_m, rot_rad = c_value(hdr, "EXEC_VERIFY_POS_M"), c_value(hdr, "EXEC_VERIFY_ROT_RAD")
check(pos_m is not None and abs(pos_m - V.POS_BOUND_M) < 1e-15, "position bound agrees with EXEC_VERIFY_POS_M",
      "%r vs %r" % (pos_m, V.POS_BOUND_M))
check(rot_rad is not None and abs(math.degrees(rot_rad) - V.ROT_BOUND_DEG) < 1e-12,
      "rotation bound agrees with EXEC_VERIFY_ROT_RAD", "%r rad vs %r deg" % (rot_rad, V.ROT_BOUND_DEG))


def piece(name, e_m, d):
    return {"piece": name, "position_error_m": e_m, "orientation_error_deg": d}


good = {"pieces": [piece("V", 3e-5, 0.05), piece("L", V.POS_BOUND_M, V.ROT_BOUND_DEG)]}
check(V.report_verdict(good) is None, "pieces within and on the bound: built", str(V.report_verdict(good)))
over = {"pieces": [piece("V", 3e-5, 0.05), piece("T", 6.2e-3, 0.5)]}
why = V.report_verdict(over) or ""
check("piece T 6.20 mm" in why and "V" not in why.split("(")[0], "a piece over the bound is named, alone", why)
turned = {"pieces": [piece("Z", 1e-4, V.ROT_BOUND_DEG + 0.01)]}
check(V.report_verdict(turned) is not None, "a piece turned over the bound is off")
nonfin = {"pieces": [piece("A", float("nan"), 0.0), {"piece": "B"}]}
check(len(V.pieces_off(nonfin)) == 2, "non-finite and missing errors are off", str(V.pieces_off(nonfin)))
blow = {"pieces": [piece("V", 0, 0)], "blowup": {"t_s": 3.0, "what": "piece B faster than 10 m/s"}}
check("blew up" in (V.report_verdict(blow) or ""), "a blow-up is never a result")
check(V.report_verdict({"pieces": []}) is not None, "a report with no pieces is not a built structure")
sys.exit(1 if failed else 0)

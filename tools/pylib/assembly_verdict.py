"""Whether a replay built the plan's structure, judged from the sim's report
(sim/README.md): the one Python copy of the executive's end-of-run bound
(EXEC_VERIFY_POS_M / EXEC_VERIFY_ROT_RAD in executive/exec_limits.h;
tests/executive/test_verdict_bound.py checks that they agree)."""
import math

POS_BOUND_M = 2e-3     # a piece farther than this from its goal is off [m]
ROT_BOUND_DEG = 2.0    # ... or turned more than this [deg]


def _finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def piece_ok(p, pos_bound_m=POS_BOUND_M, rot_bound_deg=ROT_BOUND_DEG):
    """A report's piece entry is within the bound (a missing or non-finite error is not)."""
    e, d = p.get("position_error_m"), p.get("orientation_error_deg")
    return _finite(e) and _finite(d) and e <= pos_bound_m and d <= rot_bound_deg


def describe_piece(p):
    e, d = p.get("position_error_m"), p.get("orientation_error_deg")
    if not (_finite(e) and _finite(d)):
        return "piece %s: non-finite error" % p.get("piece", "?")
    return "piece %s %.2f mm / %.2f deg off its goal" % (p.get("piece", "?"), e * 1e3, d)


def pieces_off(report, pos_bound_m=POS_BOUND_M, rot_bound_deg=ROT_BOUND_DEG):
    """The report's piece entries outside the bound, in report order."""
    return [p for p in report.get("pieces", []) if not piece_ok(p, pos_bound_m, rot_bound_deg)]


def bound_text(pos_bound_m=POS_BOUND_M, rot_bound_deg=ROT_BOUND_DEG):
    return "bound %g mm / %g deg" % (pos_bound_m * 1e3, rot_bound_deg)


def report_verdict(report):
    """None when the report shows the structure built (no blow-up, every piece
    within the bound, at least one piece), else why not, in one line."""
    if report.get("blowup"):
        return "the simulation blew up: %s" % report["blowup"].get("what")
    if not report.get("pieces"):
        return "the report lists no pieces"
    off = pieces_off(report)
    return "; ".join(describe_piece(p) for p in off) + " (" + bound_text() + ")" if off else None

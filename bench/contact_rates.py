#!/usr/bin/env python3
"""Contact detection rates (executive/README.md "Contact detection"), natively:

    nice python3 bench/contact_rates.py [--seeds 1-20] [--formations 1-5] [--out DIR] [--perturb-seeds 1-10]

Clean: every formation x seed planned with build/bin/planner and replayed with
tools/dev/replay_local.py (lockstep); a replay without an unplanned contact in
the sim's report that ends in FAULT CONTACT is a false positive. Per run it
keeps the executive's summary line (the largest TCP-wrench residuals, in one
sample and sustained over two, in contact zones, near the parts and in free
motion), so the margins to the bounds are read off the same runs.
Injected: formation 1 seed 1 with the sim's starts perturbed 6 mm / 5 deg
(--perturb-starts, seeds given), a detection when the executive ends in FAULT
CONTACT, also counted when the sim's report has a piece off its goal (the push
did harm). Writes DIR/contact_rates.md and .json; prints the table.
"""
import argparse, json, os, re, subprocess, sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PART = r"([\d.]+) ([\d.]+) ([\d.]+) / ([\d.]+) ([\d.]+) ([\d.]+)"
SUMMARY = re.compile(r"zone %s, near %s, free %s" % (PART, PART, PART))
LEVELS = ("in a contact zone", "near the parts", "in free motion")


def span(text):
    a, _, b = text.partition("-")
    return list(range(int(a), int(b or a) + 1))


def replay(scene, plan, out, sim_args=()):
    cmd = [sys.executable, os.path.join(REPO, "tools/dev/replay_local.py"), scene, plan, "--out", out, "--no-html"]
    cmd += ["--sim-arg=%s" % a for a in sim_args]
    rc = subprocess.run(cmd, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    log = open(os.path.join(out, "executive.log")).read() if os.path.exists(os.path.join(out, "executive.log")) else ""
    m = re.search(r"executive: FAULT: (.*)", log)
    s = SUMMARY.search(log)
    rep = {}
    if os.path.exists(os.path.join(out, "report.json")):
        rep = json.load(open(os.path.join(out, "report.json")))
    return {"rc": rc, "fault": m.group(1)[:160] if m else None, "contact": bool(m and m.group(1).startswith("contact:")),
            "done": "executive: DONE" in log, "parts": [float(x) for x in s.groups()] if s else None,
            "max_pos_err_m": rep.get("max_position_error_m"), "unplanned": rep.get("unplanned_contacts")}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", default="1-20")
    ap.add_argument("--formations", default="1-5")
    ap.add_argument("--perturb-seeds", default="1-10")
    ap.add_argument("--out", default=os.path.join(REPO, "build", "contact_rates"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    planner = os.path.join(REPO, os.environ.get("BUILD", "build"), "bin", "planner")
    res = {"clean": {}, "perturbed": {}}
    for f in span(a.formations):
        for s in span(a.seeds):
            name = "f%d_s%d" % (f, s)
            plan = os.path.join(a.out, name + ".wpf")
            scene = os.path.join(REPO, "scenes", "formation%d.yaml" % f)
            if subprocess.run([planner, scene, "-o", plan, "--seed", str(s)], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL).returncode != 0:
                res["clean"][name] = {"planned": False}
                continue
            res["clean"][name] = replay(scene, plan, os.path.join(a.out, name))
            print(name, res["clean"][name]["fault"] or "DONE", flush=True)
    plan1 = os.path.join(a.out, "f1_s1.wpf")
    for s in span(a.perturb_seeds):
        name = "perturb6_s%d" % s
        res["perturbed"][name] = replay(os.path.join(REPO, "scenes/formation1.yaml"), plan1, os.path.join(a.out, name),
                                        ("--perturb-starts", "6", "5", "--seed", str(s)))
        print(name, res["perturbed"][name]["fault"] or "DONE", flush=True)
    clean = [r for r in res["clean"].values() if r.get("planned", True)]
    # clean in physics: no unplanned contact in the sim (up to where the run ended)
    fp = [k for k, r in res["clean"].items() if r.get("contact") and not r.get("unplanned")]
    real = [k for k, r in res["clean"].items() if r.get("planned", True) and r.get("unplanned")]
    parts = [r["parts"] for r in clean if r.get("parts")]
    mx = [max(p[i] for p in parts) for i in range(18)] if parts else [0] * 18
    pert = list(res["perturbed"].values())
    harmed = [r for r in pert if (r["max_pos_err_m"] or 0) > 2e-3 or not r["done"]]
    lines = ["| measure | value |", "|---|---|",
             "| clean replays | %d (%d DONE) |" % (len(clean), sum(r["done"] for r in clean)),
             "| ... with no unplanned contact in the sim, ending FAULT CONTACT (false positives) | %d %s |"
             % (len(fp), " ".join(fp)),
             "| ... with an unplanned contact in the sim (a real push): runs, of them ending FAULT CONTACT | %d %s; %d |"
             % (len(real), " ".join(real), sum(res["clean"][k]["contact"] for k in real)),
            ] + ["| largest %s, one sample / sustained (2 samples): sideways / vertical / moment | "
                 "%.2f N / %.2f N / %.3f N m; %.2f N / %.2f N / %.3f N m |" % ((name,) + tuple(mx[6 * k:6 * k + 6]))
                 for k, name in enumerate(LEVELS)] + [
             "| clean replays ending in another fault | %d %s |" % (
                 sum(bool(r["fault"]) and not r["contact"] for r in clean),
                 " ".join(k for k, r in res["clean"].items() if r.get("fault") and not r.get("contact"))),
             "| perturbed starts 6 mm / 5 deg: runs, CONTACT, other faults, harmed (a piece > 2 mm off or no DONE) | %d, %d, %d, %d |"
             % (len(pert), sum(r["contact"] for r in pert), sum(bool(r["fault"]) and not r["contact"] for r in pert),
                len(harmed))]
    open(os.path.join(a.out, "contact_rates.md"), "w").write("\n".join(lines) + "\n")
    json.dump(res, open(os.path.join(a.out, "contact_rates.json"), "w"), indent=1)
    print("\n".join(lines))


if __name__ == "__main__":
    main()

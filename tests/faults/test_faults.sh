#!/usr/bin/env bash
# Issue 6 item 2: fault injection over a real SocketCAN bus (the qemu VM of
# tools/vm where the host kernel has no CAN). build/bin/executive on vcan0,
# build/bin/sim on vcan1, tools/canfault between them, candump -l of vcan0;
# every case in one VM boot (tests/faults/faults_inside.sh, two lanes).
# For each case it asserts from what the programs themselves wrote:
#   - the executive's final state (exit status, and the fault code the
#     EMCY_EXECUTIVE frame carries on the bus);
#   - fault to safe state within 2 ticks: from the emergency's tick to the tick
#     from which the setpoints only decelerate, with the NMT HOLD sent
#     (tests/faults/bus_check on the candump log);
#   - no setpoint outside the joint position / velocity / acceleration limits
#     of common/kin/ur5e_kin.h (bus_check decodes every frame with the codec);
#   - the hold reaches rest: the executive's last setpoint at zero velocity,
#     its "hold at rest" line (or, where the sim stopped answering, "the sim
#     stopped answering"), and the sim's last velocity frames on the bus below
#     the executive's rest speed;
#   - the held piece still held in the sim's report (where the sim survives);
#   - case-specific counts (frames the gateway dropped, duplicated, corrupted
#     or injected; frames the executive rejected).
# Plans: the HIL generator's one-piece plan cut to squeeze + pick + lift
# (tests/faults/make_fault_plans.py); bad plans: make_bad_plans.py.
# FAULTS_CASES="..." runs a subset; the work files stay in $BUILD/tests/faults
# (BUILD defaults to build; the binaries are taken from the same directory).
set -u
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
B=${BUILD:-build}
work=$B/tests/faults
out=$work/out
fail=0
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1: $2"; fail=1; }

mkdir -p "$work/bad"
rm -rf "$out"
if ! "$B/tests/hil/make_one_piece_plan" tests/hil/one_piece.yaml "$work/one_piece.wpf" 2>"$work/plangen.log" ||
   ! python3 tests/faults/make_fault_plans.py "$work/one_piece.wpf" tests/hil/one_piece.yaml \
       "$B/tests/faults/shape_extent" "$work" 2>>"$work/plangen.log" ||
   ! python3 tests/faults/make_bad_plans.py "$work/short.wpf" "$work/bad" 2>>"$work/plangen.log"; then
  nok "fault plans generated" "$(tail -n 3 "$work/plangen.log")"; exit 1
fi
if "$B/bin/executive" --check "$work/short.wpf" >"$work/check.log" 2>&1; then ok "fault plan passes executive --check"
else nok "fault plan passes executive --check" "$(tail -n 2 "$work/check.log")"; exit 1; fi

# (the case "baseline", the plan without a fault, is left out by default: the
# tolerated cases end in DONE as well)
cases=${FAULTS_CASES:-"kill_sim stall drop30 badframes dupreorder flood obstacle obstacle_joint estop term_exec
  gw_seed bad_out_of_limit bad_nan bad_truncated bad_wrong_robot bad_unknown_keyword bad_contact"}
t0=$(date +%s)
# shellcheck disable=SC2086
VM_SMP=${VM_SMP:-2} VM_MEM=${VM_MEM:-1024} tools/vm/run.sh --timeout "${FAULTS_TIMEOUT:-900}" --env BUILD="$B" -- \
  bash tests/faults/faults_inside.sh "$work" "$out" $cases >"$work/vm.log" 2>&1
vm_rc=$?
echo "# VM run: $(( $(date +%s) - t0 )) s wall for: $(echo $cases)"
[ "$vm_rc" -eq 0 ] || { nok "vcan harness ran" "exit $vm_rc; $(tail -n 5 "$work/vm.log")"; exit 1; }

for c in $cases; do
  [ -f "$out/$c/bus.log" ] && "$B/tests/faults/bus_check" "$out/$c/bus.log" "${FAULTS_RATE:-250}" >"$out/$c/bus.txt"
done

python3 - "$out" "${FAULTS_RATE:-250}" $cases <<'PY' || fail=1
import json, os, re, sys

out, rate = sys.argv[1], float(sys.argv[2])
cases = sys.argv[3:]
good = True

def res(ok, name, why=""):
    global good
    print(("ok - " if ok else "not ok - ") + name + ("" if ok else ": " + why))
    good &= bool(ok)
    return ok

def kv(path):
    d = {}
    if os.path.exists(path):
        for ln in open(path):
            if "=" in ln:
                k, v = ln.rstrip("\n").split("=", 1)
                d[k] = v
    return d

def read(path, default=""):
    return open(path).read() if os.path.exists(path) else default

# Fault codes (executive/exec_core.h, the LCM executive_status_t FAULT_*).
TRACKING, FEEDBACK, HEARTBEAT, ESTOP, SIGNAL, CONTACT = 1, 2, 3, 5, 6, 13
# Exit statuses (executive/README.md): 0 DONE, 1 fault, 2 bad plan, 3 e-stop.
expect = {
    "baseline":   dict(rc=0),
    "stall":      dict(rc=0, gw=("stalled", 1)),
    "badframes":  dict(rc=0, gw=("bad_dlc", 1), rejected=True),
    "dupreorder": dict(rc=0, gw=("duplicated", 1), stale=True),
    "flood":      dict(rc=0, rejected=True),
    # lockstep: a lost feedback frame leaves the SYNC unanswered -> FEEDBACK_TIMEOUT
    "drop30":     dict(rc=1, codes=(FEEDBACK,), gw=("dropped", 1)),
    "kill_sim":   dict(rc=1, codes=(FEEDBACK, HEARTBEAT), sim_dead=True),
    # the blocked arm: the tracking bound or the contact detector's, whichever it reaches first
    "obstacle":   dict(rc=1, codes=(TRACKING, CONTACT)),
    # the joint following bound of the limit layer (joint segments have no TCP tracking check)
    "obstacle_joint": dict(rc=1, codes=(TRACKING, CONTACT)),
    "estop":      dict(rc=3, codes=(ESTOP,)),
    "term_exec":  dict(rc=1, codes=(SIGNAL,)),
}
names = {1: "TRACKING_ERROR", 2: "FEEDBACK_TIMEOUT", 3: "HEARTBEAT_LOSS", 5: "ESTOP_COMMAND", 6: "SIGNAL", 13: "CONTACT"}

for c in cases:
    d = os.path.join(out, c)
    if not os.path.exists(os.path.join(d, "finished")):
        res(False, c + ": case ran", "no %s/finished (see vm.log)" % d)
        continue
    rc = int(read(os.path.join(d, "exec.rc"), "-1").strip() or -1)
    elog = read(os.path.join(d, "exec.log"))
    bus = kv(os.path.join(d, "bus.txt"))
    if c == "gw_seed":
        logs = [[l.split(None, 1)[1] for l in read(os.path.join(d, "b%d.log" % k)).splitlines()] for k in (1, 2, 3)]
        st = [kv(os.path.join(d, "gw%d.stats" % k)) for k in (1, 2, 3)]
        res(len(logs[0]) > 0 and logs[0] == logs[1], "gw_seed: canfault with the same seed twice: the same frames out (%d)" % len(logs[0]),
            "%d vs %d frames" % (len(logs[0]), len(logs[1])))
        res(logs[0] != logs[2], "gw_seed: another seed, other faults", "identical output")
        for k in range(3):
            g = {x: int(st[k].get("a2b_" + x, -1)) for x in ("rx", "forwarded", "dropped", "duplicated", "bad_dlc")}
            n7 = sum(1 for l in logs[k] if len(l.split("#")[1]) == 14)
            res(g["rx"] == 500 and g["forwarded"] + g["dropped"] == g["rx"] and len(logs[k]) == g["forwarded"] + g["duplicated"]
                and 100 - 45 <= g["dropped"] <= 100 + 45 and n7 >= g["bad_dlc"] > 0,
                "gw_seed run %d: counts add up (rx %d = forwarded %d + dropped %d; out %d = forwarded + duplicated %d; "
                "20 %% drop within 5 sigma; %d 7-byte frames)" % (k + 1, g["rx"], g["forwarded"], g["dropped"], len(logs[k]),
                                                                  g["duplicated"], n7), "stats %s, %d frames out" % (g, len(logs[k])))
        continue
    if c.startswith("bad_"):
        plan = "%s/../bad/%s.wpf" % (out, c[4:])
        line, col = open("%s/../bad/%s.where" % (out, c[4:])).read().split()
        res(rc == 2, c + ": executive exits 2 (bad plan)", "exit %d: %s" % (rc, elog.strip()[:200]))
        m = re.search(r"^(\S+\.wpf):(\d+):(\d+): (.*)$", elog, re.M)
        res(m is not None and m.group(2) == line and m.group(3) == col,
            c + ": message names line %s column %s" % (line, col), elog.strip()[:200])
        if m: print("# %s: %s" % (c, m.group(0)))
        res(bus.get("bad_lines") == "0" and bus.get("exec_frames") == "0" and bus.get("setpoint_frames") == "0",
            c + ": not a single frame from the executive on the bus (candump)",
            "exec frames %s, setpoint frames %s, unreadable lines %s" % (bus.get("exec_frames"), bus.get("setpoint_frames"),
                                                                         bus.get("bad_lines")))
        continue

    e = expect[c]
    gw = kv(os.path.join(d, "gw.stats"))
    exp_rc = e["rc"]
    state = {0: "DONE", 1: "FAULT", 3: "ESTOP"}[exp_rc]
    fault_line = next((l for l in elog.splitlines() if re.match(r"executive: (FAULT|ESTOP):", l)), "")
    res(rc == exp_rc, "%s: executive ends in %s (exit %d)" % (c, state, exp_rc),
        "exit %d; %s" % (rc, (fault_line or elog.strip().splitlines()[-1] if elog.strip() else "no log")[:240]))
    # The bus log must be complete (candump -d reports drops as unreadable lines).
    res(bus.get("bad_lines") == "0" and bus.get("incomplete_sets") == "0" and bus.get("counter_gaps") == "0"
        and int(bus.get("setpoint_sets", "0")) > 0,
        c + ": bus log complete (every setpoint set, no candump drops)",
        "sets %s incomplete %s gaps %s unreadable %s" % (bus.get("setpoint_sets"), bus.get("incomplete_sets"),
                                                       bus.get("counter_gaps"), bus.get("bad_lines")))
    res(bus.get("limit_violations") == "0",
        "%s: all %s setpoints within the joint position/velocity/acceleration limits" % (c, bus.get("setpoint_sets")),
        "%s violations, first: %s" % (bus.get("limit_violations"), bus.get("first_violation")))
    print("# %s: max |qd| %s rad/s, max |qdd| %s rad/s^2 on the bus" % (c, bus.get("max_qd_rad_s"), bus.get("max_qdd_rad_s2")))
    if "codes" in e:
        code = int(bus.get("emcy_detail", "-1"))
        res(bus.get("emcy") == "1" and code in e["codes"],
            "%s: EMCY_EXECUTIVE on the bus with fault %s" % (c, "/".join(names[x] for x in e["codes"])),
            "emcy %s detail %s; %s" % (bus.get("emcy"), bus.get("emcy_detail"), fault_line[:200]))
        sd = int(bus.get("safe_delay_ticks", "-1"))
        act = read(os.path.join(d, "act.t")).strip()
        lat = ""
        if act and "emcy_t_s" in bus:
            lat_ms = 1e3 * (float(bus["emcy_t_s"]) - float(act))
            lat = ", action to emergency %.0f ms wall" % lat_ms
            res(lat_ms >= 0, c + ": the emergency follows the test's action", "%.0f ms before it" % -lat_ms)
        res(0 <= sd <= 2, "%s: safe state %d tick(s) after detection (<= 2)%s" % (c, sd, lat),
            "safe_delay_ticks %d (decelerating setpoints and NMT HOLD from the emergency's tick)" % sd)
        print("# %s: fault-to-safe %d ticks = %.1f ms at %g Hz; last setpoint speed %s rad/s%s" %
              (c, sd, 1e3 * sd / rate, rate, bus.get("final_qd_rad_s"), lat))
        # Hold to rest: the commanded hold ends at zero velocity (bus), the executive
        # says where its hold ended, and the sim's own last velocity frames agree.
        fq = float(bus.get("final_qd_rad_s", "-1"))
        res(0 <= fq <= 2 * float(bus.get("vel_tol_rad_s", "0")),
            c + ": the executive's hold setpoints reach rest", "last setpoint speed %.4f rad/s" % fq)
        hm = re.search(r"^executive: hold (at rest|commanded at rest, the sim stopped answering|NOT at rest\S*[^\n]*?) "
                       r"after (\d+) hold ticks \(measured speed ([0-9.]+) rad/s, rest below ([0-9.eE+-]+) rad/s\)", elog, re.M)
        want = ("commanded at rest, the sim stopped answering",) if e.get("sim_dead") else \
               ("at rest", "commanded at rest, the sim stopped answering") if c == "drop30" else ("at rest",)
        res(hm is not None and hm.group(1) in want, "%s: executive's hold ended: %s" % (c, " or ".join(want)),
            hm.group(0) if hm else "no 'executive: hold ...' line")
        if hm:
            mq = float(bus.get("final_meas_qd_rad_s", "-1"))
            print("# %s: hold to rest %s ticks = %.0f ms of sim time (%s); sim's last velocity frame %.4f rad/s" %
                  (c, hm.group(2), 1e3 * int(hm.group(2)) / rate, hm.group(1), mq))
            if not e.get("sim_dead"):
                res(0 <= mq < float(hm.group(4)),
                    "%s: the sim's last velocity frames show the arm at rest (%.4f < %s rad/s)" % (c, mq, hm.group(4)),
                    "final_meas_qd_rad_s %.4f" % mq)
        rec = re.search(r"flight recorder: (\S+)", fault_line)
        res(rec is not None and os.path.exists(rec.group(1)) and "reason:" in read(rec.group(1)),
            c + ": fault on stderr names a flight recorder dump that exists", fault_line[:200])
        want_hb = 5 if exp_rc == 3 else 4
        res(bus.get("hb_fault_state") == str(want_hb), "%s: executive heartbeat in %s" % (c, state),
            "heartbeat state %s" % bus.get("hb_fault_state"))
    else:
        res(bus.get("emcy") == "0", c + ": no emergency from the executive", "emcy code %s" % bus.get("emcy_code"))
    if "gw" in e:
        key, least = e["gw"]
        n = sum(int(gw.get("%s_%s" % (dr, key), "0")) for dr in ("a2b", "b2a"))
        res(n >= least, "%s: gateway %s %d frames" % (c, key, n), "gw stats: %s" % gw)
    m = re.search(r"CAN rx (\d+) \(rejected (\d+), stale (\d+), overflow (\d+)\)", elog)
    if m:
        rx, rej, stale, ovf = map(int, m.groups())
        print("# %s: executive CAN rx %d, rejected %d, stale %d, overflow %d" % (c, rx, rej, stale, ovf))
        if e.get("rejected"):
            if c == "badframes":
                # Frames the gateway put on the executive's side that the codec must refuse:
                # wrong-length copies of sim frames + one unknown-ID frame per injection.
                sent = int(gw.get("b2a_bad_dlc", 0)) + int(gw.get("a2b_injected", 0)) + int(gw.get("b2a_injected", 0))
                # the copies that follow the executive's last SYNC arrive after it left
                res(sent > 0 and sent - 8 <= rej <= sent,
                    "%s: executive rejected %d of the %d bad frames sent to it, not fatal" % (c, rej, sent),
                    "rejected %d, gateway sent %d" % (rej, sent))
            else:
                # Only the flood frames on the bus while the executive ran (between
                # its first and last frame in the complete, marker-bracketed log)
                # count: the flood runs on after it left. It must have seen and
                # ignored most of those.
                nb = int(bus.get("rejected_while_executive", "0"))
                res(nb > 0 and rej >= 0.5 * nb,
                    "%s: executive rejected %d flood frames (bus log while it ran: %d), not fatal" % (c, rej, nb),
                    "rejected %d, bus log %d" % (rej, nb))
        if e.get("stale"):
            res(stale > 0, "%s: duplicated/late feedback dropped as stale (%d)" % (c, stale), "stale 0")
    elif e.get("rejected") or e.get("stale"):
        res(False, c + ": executive's frame counters", "no 'CAN rx' line in exec.log")
    rep = os.path.join(d, "report.json")
    if e.get("sim_dead"):
        print("# %s: the sim was killed: no report, the held piece is not observable" % c)
        res(not os.path.exists(rep), c + ": sim killed (no report)", "a report exists")
    elif res(os.path.exists(rep), c + ": sim wrote its report", read(os.path.join(d, "sim.log"))[-200:]):
        r = json.load(open(rep))
        p = r["pieces"][0]
        res(p["held_at_end"], "%s: piece %s still held in the sim (at z %.4f m)" % (c, p["piece"], p["final"]["xyz"][2]),
            "held_at_end false, final %s" % p["final"])
        print("# %s: sim %.3f s in %.1f s wall" % (c, r["sim_time_s"], r["wall_time_s"]))
        if c == "badframes":
            sim_sent = int(gw.get("a2b_bad_dlc", 0)) + int(gw.get("a2b_injected", 0)) + int(gw.get("b2a_injected", 0))
            rj = r["counters"].get("can_rx_rejected", -1)
            # as for the executive: a bad copy of the executive's last frames can reach
            # the bus after the sim stopped reading (seen once in CI: 44 of 45)
            res(sim_sent > 0 and sim_sent - 4 <= rj <= sim_sent,
                "%s: sim rejected %d of the %d bad frames sent to it, not fatal" % (c, rj, sim_sent), "sim rejected %s" % rj)
sys.exit(0 if good else 1)
PY
exit $fail

#!/usr/bin/env bash
# Inside the vcan harness (tools/vm/run.sh): runs the sim and the executive on
# $VCAN_IFACE for one plan in one timing mode and leaves the logs and the
# sim's report in OUT.
# usage: hil_run_pair.sh SCENE PLAN OUT lockstep|realtime [RATE]
set -u
scene=$1 plan=$2 out=$3 mode=$4 rate=${5:-500}
iface=${VCAN_IFACE:?run through tools/vm/run.sh}
build=${BUILD:-build}
mkdir -p "$out"
rm -f "$out/report.json" "$out/status"
lock=(); prio=try
if [ "$mode" = lockstep ]; then lock=(--lockstep); prio=off; fi
# The sim's LCM telemetry only on request (HIL_SIM_LCM=1): under emulation it
# costs time and the assertions read the report.
lcm=()
[ "${HIL_SIM_LCM:-0}" = 1 ] && [ -n "${LCM_DEFAULT_URL:-}" ] && lcm=(--lcm "$LCM_DEFAULT_URL")
"$build/bin/sim" "$scene" --can "$iface" "${lock[@]}" --rate "$rate" --report "$out/report.json" "${lcm[@]}" \
  >"$out/sim.log" 2>&1 &
sim_pid=$!
# The executive waits for the nodes' heartbeats itself; give the sim time to load.
for _ in $(seq 50); do grep -q "^sim: .* pieces" "$out/sim.log" 2>/dev/null && break; sleep 0.1; done
"$build/bin/executive" --can "$iface" "$plan" "${lock[@]}" --rate "$rate" --realtime-priority "$prio" \
  --recorder "$out/flight-recorder.txt" >"$out/executive.log" 2>&1
exec_rc=$?
# The sim ends by itself at the end of the plan (the executive's READY heartbeat
# after RUNNING); if not within 5 s, ask it with SIGINT.
for _ in $(seq 50); do kill -0 "$sim_pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$sim_pid" 2>/dev/null; then
  echo "hil: sim still running 5 s after the executive; SIGINT" >>"$out/sim.log"
  kill -INT "$sim_pid"
fi
wait "$sim_pid"
sim_rc=$?
printf 'executive=%d\nsim=%d\n' "$exec_rc" "$sim_rc" >"$out/status"
exit 0

#!/usr/bin/env bash
# Inside the vcan harness (tools/vm/run.sh): the fault-injection cases of
# tests/faults/test_faults.sh, one after the other in one boot. Each case gets
# a fresh sim, executive, canfault gateway (executive on $VCAN_IFACE, sim on
# vcan1) and a candump -l of the executive's interface, and leaves its files in
# OUT/CASE/ (exec.log, exec.rc, sim.log, sim.rc, report.json, bus.log,
# gw.stats, act.t (wall time of the test's action), recorder.txt).
# FAULTS_LANES=N (default 2) runs the cases in N lanes at once, each lane on
# its own pair of interfaces (vcan0/vcan1, vcan2/vcan3) and its own LCM port,
# so that the waits of one lane overlap the physics of the other.
# usage: faults_inside.sh WORK OUT [CASE...]   (WORK: scenes and plans)
set -u
work=$1 out=$2; shift 2
: "${VCAN_IFACE:?run through tools/vm/run.sh}"
lanes=${FAULTS_LANES:-2}
B=${BUILD:-build}   # build directory of the binaries (test_faults.sh passes its own)
for ((l = 0; l < lanes; l++)); do
  for i in $((2 * l)) $((2 * l + 1)); do
    ip link show "vcan$i" >/dev/null 2>&1 || { ip link add dev "vcan$i" type vcan && ip link set up "vcan$i"; } \
      || { echo "faults: cannot create vcan$i"; exit 125; }
  done
done
rate=${FAULTS_RATE:-250}
# Lockstep timeouts of the cases: short enough for the suite's time budget,
# long enough for the emulated VM's pauses.
fb_to=${FAULTS_FEEDBACK_TIMEOUT_MS:-3000} hb_to=${FAULTS_HEARTBEAT_TIMEOUT_MS:-2000}

wait_file() {   # FILE TENTHS: wait up to TENTHS/10 s for FILE
  local i
  for ((i = 0; i < $2; i++)); do [ -e "$1" ] && return 0; sleep 0.1; done
  return 1
}
# candump records each case's bus. Under load it lags behind the bus by
# seconds (TCG), and on SIGINT it leaves at once, dropping what is still in
# its socket's queue; started in the background it may also miss the first
# frames. So each log is bracketed by marker frames: candump's output is
# line-buffered, and a socket's queue is FIFO, so the marker's line in the
# log means every frame before it has been read. The markers are then cut
# from the log (ID 0x7FD is no frame of the protocol).
DUMP_MARK_ID=7FD
dump_mark() {   # IFACE LOG N: send marker N (again each second: candump may not listen yet) until it is logged
  local tag i; tag=$(printf '4D41524B%08X' "$3")
  for ((i = 0; i < 300; i++)); do
    if ((i % 5 == 0)); then cansend "$1" "$DUMP_MARK_ID#$tag" || { echo "faults: cansend $1 marker failed" >&2; return 1; }; fi
    sleep 0.2
    grep -q " $DUMP_MARK_ID#$tag" "$2" 2>/dev/null && return 0
  done
  echo "faults: candump on $1 did not log marker $3 within 60 s ($2)" >&2
  return 1
}
dump_start() {  # IFACE LOG: candump started, and listening when this returns (pid in dump_pid)
  stdbuf -oL candump -d -r 16777216 -L "$1" >"$2" 2>"${2%.log}.candump.err" &
  dump_pid=$!
  dump_mark "$1" "$2" 1
}
dump_stop() {   # IFACE LOG: everything sent so far logged, candump stopped, markers cut
  dump_mark "$1" "$2" 2
  stop_pid "$dump_pid" INT
  sed -i "/ $DUMP_MARK_ID#4D41524B/d" "$2"
}
stop_pid() {    # PID SIGNAL: signal a process we started and reap it
  kill -"$2" "$1" 2>/dev/null
  wait "$1" 2>/dev/null
}

# run_case NAME SCENE PLAN ACTION [GATEWAY ARGS...]
# ACTION: none | kill-sim | estop | term-exec | flood (after the trigger)
run_case() {
  local name=$1 scene=$2 plan=$3 action=$4; shift 4
  local d=$out/$name
  rm -rf "$d"; mkdir -p "$d"
  echo "# faults: case $name" >&2
  local dump_pid
  dump_start "$ifa" "$d/bus.log"
  "$B"/bin/canfault -a "$ifa" -b "$ifb" --stats "$d/gw.stats" --ready "$d/gw.ready" \
    --trigger-file "$d/trigger" "$@" 2>"$d/gw.log" &
  local gw_pid=$!
  wait_file "$d/gw.ready" 50 || echo "faults: $name: gateway not ready" >&2
  "$B"/bin/sim "$scene" --can "$ifb" --lockstep --rate "$rate" --report "$d/report.json" --settle 0.2 \
    --gripper-width 0.06 >"$d/sim.log" 2>&1 &
  local sim_pid=$!
  for _ in $(seq 100); do grep -q "^sim: .* pieces" "$d/sim.log" 2>/dev/null && break; sleep 0.1; done
  local lcm=(--no-lcm); [ -n "$lcm_url" ] && lcm=(--lcm "$lcm_url")
  "$B"/bin/executive --can "$ifa" "$plan" --lockstep --rate "$rate" --realtime-priority off "${lcm[@]}" \
    --feedback-timeout-ms "$fb_to" --heartbeat-timeout-ms "$hb_to" --recorder "$d/recorder.txt" \
    >"$d/exec.log" 2>&1 &
  local exec_pid=$! flood_pid=
  if [ "$action" != none ]; then
    if wait_file "$d/trigger" 1200; then
      date +%s.%N >"$d/act.t"
      case "$action" in
        kill-sim) kill -KILL "$sim_pid" ;;
        estop) "$B"/bin/exec-cmd estop --sender faults --lcm "$lcm_url" >"$d/cmd.log" 2>&1 ;;
        term-exec) kill -TERM "$exec_pid" ;;
        flood) cangen "$ifa" -I 7FF -L 8 -D i -g 1 >/dev/null 2>"$d/cangen.err" & flood_pid=$! ;;
      esac
    else
      echo "faults: $name: trigger never fired" >&2
    fi
  fi
  wait "$exec_pid"; echo $? >"$d/exec.rc"
  [ -n "$flood_pid" ] && stop_pid "$flood_pid" INT
  # The sim holds after a fault and after the executive's last SYNC (lockstep:
  # no SYNC, no physics): SIGINT makes it write its report.
  kill -INT "$sim_pid" 2>/dev/null
  wait "$sim_pid"; echo $? >"$d/sim.rc"
  stop_pid "$gw_pid" INT
  dump_stop "$ifa" "$d/bus.log"
  echo done >"$d/finished"
}

# run_bad NAME PLAN: the executive must refuse the plan without a frame.
run_bad() {
  local name=$1 plan=$2 d=$out/$1
  rm -rf "$d"; mkdir -p "$d"
  local dump_pid
  dump_start "$ifa" "$d/bus.log"
  "$B"/bin/executive --can "$ifa" "$plan" --lockstep --no-lcm --realtime-priority off >"$d/exec.log" 2>&1
  echo $? >"$d/exec.rc"
  dump_stop "$ifa" "$d/bus.log"
  echo done >"$d/finished"
}

# run_gw_seed NAME: the gateway alone, three times over the same 500 frames
# (cangen, incrementing payload) with seeds 5, 5, 6: candump of the far side
# and the gateway's counters for each run (determinism by seed).
run_gw_seed() {
  local name=$1 d=$out/$1 k=0 seed
  rm -rf "$d"; mkdir -p "$d"
  for seed in 5 5 6; do
    k=$((k + 1))
    local dump_pid
    dump_start "$ifb" "$d/b$k.log"
    "$B"/bin/canfault -a "$ifa" -b "$ifb" --seed "$seed" --drop 20 --dup 10 --bad-dlc 10 --bad-dlc-replace \
      --stats "$d/gw$k.stats" --ready "$d/gw$k.ready" 2>"$d/gw$k.log" &
    local gw_pid=$!
    wait_file "$d/gw$k.ready" 50
    sleep 0.3
    cangen "$ifa" -I 123 -L 8 -D i -n 500 -g 1 2>"$d/cangen$k.err"
    sleep 0.5
    stop_pid "$gw_pid" INT
    dump_stop "$ifb" "$d/b$k.log"
  done
  echo done >"$d/finished"
}

lift=(--after-id 0x080 --after-count "${FAULTS_TRIGGER_SYNC:-150}")
# Only the per-tick frames, so that nothing is injected once the executive has gone.
tick_ids=0x080,0x181-0x183,0x191,0x201-0x203,0x211
run_one() {
  local c=$1
  case "$c" in
    baseline)   run_case baseline "$work/base.yaml" "$work/short.wpf" none ;;
    kill_sim)   run_case kill_sim "$work/base.yaml" "$work/short.wpf" kill-sim "${lift[@]}" ;;
    stall)      run_case stall "$work/base.yaml" "$work/short.wpf" none "${lift[@]}" --stall-ms 50 ;;
    drop30)     run_case drop30 "$work/base.yaml" "$work/short.wpf" none "${lift[@]}" --dir b2a \
                  --ids 0x181-0x187,0x191 --drop 30 --seed 7 ;;
    badframes)  run_case badframes "$work/base.yaml" "$work/short.wpf" none "${lift[@]}" --ids "$tick_ids" \
                  --bad-dlc 5 --inject 2 --seed 11 ;;
    dupreorder) run_case dupreorder "$work/base.yaml" "$work/short.wpf" none "${lift[@]}" --dup 10 --reorder 10 --seed 13 ;;
    flood)      run_case flood "$work/base.yaml" "$work/short.wpf" flood "${lift[@]}" ;;
    obstacle)   run_case obstacle "$work/obstacle.yaml" "$work/short.wpf" none ;;
    obstacle_joint) run_case obstacle_joint "$work/obstacle.yaml" "$work/joint_lift.wpf" none ;;
    estop)      run_case estop "$work/base.yaml" "$work/short.wpf" estop "${lift[@]}" ;;
    term_exec)  run_case term_exec "$work/base.yaml" "$work/short.wpf" term-exec "${lift[@]}" ;;
    bad_*)      run_bad "$c" "$work/bad/${c#bad_}.wpf" ;;
    gw_seed)    run_gw_seed gw_seed ;;
    *) echo "faults: unknown case $c" >&2 ;;
  esac
}
lane() {   # LANE CASE...: the cases of one lane, in order
  local l=$1; shift
  ifa=vcan$((2 * l)) ifb=vcan$((2 * l + 1))
  lcm_url=""
  [ -n "${LCM_DEFAULT_URL:-}" ] && lcm_url="udpm://239.255.76.67:$((7667 + l))?ttl=0"
  for c in "$@"; do run_one "$c"; done
}
declare -a lane_cases
i=0
for c in "$@"; do lane_cases[i % lanes]+=" $c"; i=$((i + 1)); done
pids=()
for ((l = 0; l < lanes; l++)); do
  # shellcheck disable=SC2086
  lane "$l" ${lane_cases[l]:-} &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
exit 0

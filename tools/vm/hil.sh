#!/usr/bin/env bash
# Hardware-in-the-loop run: sim + executive on one vcan bus, inside the vcan
# harness (tools/vm/run.sh: the VM, or a private netns where the host kernel
# has vcan). Entry point of `make hil SCENE=... PLAN=...`.
#
# Tested: the orchestration with stand-in commands (tests/vm), the real
# programs by tests/hil and `make validate`.
#
# Environment (all optional except SCENE and PLAN):
#   SCENE, PLAN         scene file and plan file, anywhere: files outside the
#                       repository (the only tree the VM sees) are copied into
#                       OUT/inputs/ first. With neither set: scenes/formation1.yaml,
#                       planned with --seed 1 into build/hil/default/ (said so).
#   HIL_MODE            lockstep (default) | realtime
#   HIL_RATE            executive loop rate in Hz (--rate), default: executive's
#   HIL_OUT             output directory (default build/hil/<scene>-<plan>-<mode>)
#                       gets sim.log, executive.log, report.json, status; one
#                       outside the repository is filled through a staging
#                       folder under build/hil/ and copied out at the end
#   HIL_SIM_ARGS        extra arguments for the sim
#   HIL_EXEC_ARGS       extra arguments for the executive
#   HIL_SIM_STARTUP_S   seconds the sim gets before the executive starts (default 2)
#   HIL_SIM_CMD         replaces the whole sim command (word-split), e.g. for tests
#   HIL_EXEC_CMD        replaces the whole executive command (word-split)
#   VM_TIMEOUT, VM_MEM  passed to run.sh (defaults here: 900 s, 1024 MB)
#   VM_ICOUNT           passed to run.sh; HIL_MODE=realtime makes it 0 unless set
#                       (the guest's instruction-counted clock: a steady 1 GIPS
#                       machine whatever the host's load; VM_ICOUNT= for the
#                       host's clock). Lockstep keeps the host's clock: TCG runs
#                       faster without instruction counting.
# Recording (tools/viz, see tools/viz/README.md):
#   HIL_LCM_LOG=1|0     record every LCM channel with Debian's lcm-logger into
#                       OUT/lcm.log (default 1); the sim then gets
#                       --lcm $LCM_DEFAULT_URL (it publishes nothing without it)
#   HIL_HTML=0|1        write OUT/replay.html, the interactive replay page
#                       (tools/viz/replay_page.sh; default 1)
#   HIL_CANDUMP=0|1     record the bus with `candump -l` into OUT/candump.log
#                       (default 0: a lockstep run is ~10^4 frames/s)
#
# Commands run (lockstep):
#   build/bin/sim --can $VCAN_IFACE --scene SCENE --report OUT/report.json --lockstep
#   build/bin/executive --can $VCAN_IFACE PLAN --lockstep --realtime-priority off --verify require|auto
# realtime drops --lockstep and uses --realtime-priority try.
# Exit status: the executive's if it failed, else the sim's, else 0.
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
die() { echo "hil: error: $*" >&2; exit 2; }

if [ "${1:-}" != --inside ]; then
  # ---- host side: validate, then run ourselves inside the harness ----------
  user_dir=$(pwd -P)   # relative SCENE, PLAN and HIL_OUT are the caller's
  cd "$repo" || die "cannot cd to $repo"
  case "${HIL_MODE:=lockstep}" in lockstep|realtime) ;; *) die "HIL_MODE=$HIL_MODE: expected lockstep or realtime" ;; esac
  bin=${BUILD:-build}/bin   # the Makefile exports BUILD (build-san under SAN=1)
  abs() { case "$1" in /*) echo "$1" ;; *) echo "$user_dir/$1" ;; esac; }
  abs_in() { case "$1" in /*) echo "$1" ;; *) [ -e "$user_dir/$1" ] && echo "$user_dir/$1" || echo "$repo/$1" ;; esac; }
  if [ -z "${SCENE:-}" ] && [ -z "${PLAN:-}" ]; then
    SCENE=$repo/scenes/formation1.yaml PLAN=$repo/build/hil/default/formation1-seed1.wpf
    [ -x "$bin/planner" ] || die "$bin/planner not built (make)"
    mkdir -p "$(dirname "$PLAN")" || die "cannot create $(dirname "$PLAN")"
    echo "hil: no SCENE and PLAN given: replaying scenes/formation1.yaml, planned with --seed 1 into ${PLAN#"$repo"/}"
    "$bin/planner" "$SCENE" -o "$PLAN" --seed 1 || die "planning the default scene failed"
  fi
  [ -n "${SCENE:-}" ] || die "SCENE is not set (make hil SCENE=X PLAN=Y, or neither for formation 1)"
  [ -n "${PLAN:-}" ] || die "PLAN is not set (make hil SCENE=X PLAN=Y, or neither for formation 1)"
  SCENE=$(abs_in "$SCENE"); PLAN=$(abs_in "$PLAN")
  [ -f "$SCENE" ] || die "SCENE=$SCENE: no such file"
  [ -f "$PLAN" ] || die "PLAN=$PLAN: no such file"
  if [ -z "${HIL_SIM_CMD:-}" ]; then [ -x "$bin/sim" ] || die "$bin/sim not built (make)"; fi
  if [ -z "${HIL_EXEC_CMD:-}" ]; then [ -x "$bin/executive" ] || die "$bin/executive not built (make)"; fi
  name=$(basename "${SCENE%.*}")-$(basename "${PLAN%.*}")-$HIL_MODE
  # The VM sees the repository only (shared at its own path): an output
  # folder elsewhere is filled through a staging folder and copied out.
  final_out=$(abs "${HIL_OUT:-$repo/build/hil/$name}")
  mkdir -p "$final_out" || die "cannot create $final_out"
  final_out=$(cd "$final_out" && pwd -P)
  case "$final_out/" in "$repo"/*) out=$final_out ;; *) out=$repo/build/hil/staged-$name ;; esac
  rm -rf "$out/inputs"; mkdir -p "$out" || die "cannot create $out"
  rm -f "$out/status" "$out/report.json"
  stage_in() {   # KIND FILE: a file outside the repository is copied into OUT/inputs/
    local real; real=$(cd "$(dirname "$2")" && pwd -P)/$(basename "$2")
    case "$real" in "$repo"/*) echo "$real"; return ;; esac
    mkdir -p "$out/inputs" && cp "$2" "$out/inputs/$1-$(basename "$2")" || die "cannot copy $2 into $out/inputs"
    echo "hil: $2 is outside $repo (the tree shared with the VM): replaying a copy in $out/inputs" >&2
    echo "$out/inputs/$1-$(basename "$2")"
  }
  SCENE=$(stage_in scene "$SCENE") || exit 2; PLAN=$(stage_in plan "$PLAN") || exit 2
  export SCENE PLAN HIL_MODE HIL_OUT="$out" BUILD=${BUILD:-build}
  export VM_TIMEOUT=${VM_TIMEOUT:-900} VM_MEM=${VM_MEM:-1024}
  if [ "$HIL_MODE" = realtime ] && [ -z "${VM_ICOUNT+x}" ]; then export VM_ICOUNT=0 VM_SMP=1; fi
  VM_PASS_ENV="${VM_PASS_ENV:-} SCENE PLAN BUILD" "$here/run.sh" -- bash "$here/hil.sh" --inside
  rc=$?
  # the interactive replay page of the run, on the host (tools/viz/README.md)
  [ "${HIL_HTML:-1}" = 1 ] && bash "$repo/tools/viz/replay_page.sh" "$SCENE" "$PLAN" "$out"
  if [ "$out" != "$final_out" ]; then
    cp -a "$out"/. "$final_out"/ || die "cannot copy the results from $out to $final_out"
    rm -rf "$out"
    echo "hil: results copied to $final_out"
  fi
  exit "$rc"
fi

# ---- inside the harness: vcan0 is up, LCM has its local route ---------------
cd "$repo" || die "cannot cd to $repo"
iface=${VCAN_IFACE:?VCAN_IFACE not set: run through tools/vm/run.sh}
out=${HIL_OUT:?}
mode=${HIL_MODE:-lockstep}
bin=${BUILD:-build}/bin
if [ "$mode" = lockstep ]; then lock=(--lockstep); prio=off; else lock=(); prio=try; fi
rate=(); [ -n "${HIL_RATE:-}" ] && rate=(--rate "$HIL_RATE")
# shellcheck disable=SC2206
if [ -n "${HIL_SIM_CMD:-}" ]; then sim_cmd=($HIL_SIM_CMD); else
  sim_cmd=("$bin/sim" --can "$iface" --scene "$SCENE" --report "$out/report.json" "${lock[@]}" "${rate[@]}" ${HIL_SIM_ARGS:-})
  # recording (tools/viz): the sim publishes on LCM only when given a URL
  [ "${HIL_LCM_LOG:-1}" = 1 ] && sim_cmd+=(--lcm "${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0}"); fi
# shellcheck disable=SC2206
if [ -n "${HIL_EXEC_CMD:-}" ]; then exec_cmd=($HIL_EXEC_CMD); else
  # The sim publishes its truth on PIECE_OBSERVATIONS when it has LCM: then
  # the executive's end-of-run check must see it (exit 4 names a piece off its goal).
  verify=auto; [ "${HIL_LCM_LOG:-1}" = 1 ] && [ -z "${HIL_SIM_CMD:-}" ] && verify=require
  exec_cmd=("$bin/executive" --can "$iface" "$PLAN" "${lock[@]}" "${rate[@]}" --realtime-priority "$prio" --verify "$verify" ${HIL_EXEC_ARGS:-}); fi

echo "hil: mode=$mode iface=$iface ($VM_RUN_MODE) out=$out"
echo "hil: sim: ${sim_cmd[*]}"
echo "hil: executive: ${exec_cmd[*]}"
# ---- recorders (tools/viz): started before the sim, stopped after it -------
rec_pids=()
rm -f "$out/lcm.log" "$out/candump.log"
if [ "${HIL_LCM_LOG:-1}" = 1 ]; then
  # Debian's lcm-logger (never the pip wheel's copy in build/venv/bin)
  /usr/bin/lcm-logger -q -f --lcm-url="${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0}" "$out/lcm.log" \
    >"$out/lcm-logger.log" 2>&1 &
  rec_pids+=($!)
  echo "hil: recording LCM into $out/lcm.log"
fi
if [ "${HIL_CANDUMP:-0}" = 1 ]; then
  rm -f "$out"/candump-2*.log
  # -l writes candump-DATE.log in the working directory; renamed at the end
  (cd "$out" && exec candump -l -r 33554432 "$iface") >"$out/candump.stderr" 2>&1 &
  rec_pids+=($!)
  echo "hil: recording the bus into $out/candump.log"
fi
[ ${#rec_pids[@]} -gt 0 ] && sleep 0.5   # subscribed before the first message
"${sim_cmd[@]}" >"$out/sim.log" 2>&1 &
sim_pid=$!
sleep "${HIL_SIM_STARTUP_S:-2}"
if ! kill -0 "$sim_pid" 2>/dev/null; then
  wait "$sim_pid"; rc=$?
  echo "hil: error: the sim exited ($rc) before the executive started; $out/sim.log:"
  tail -n 20 "$out/sim.log"
  echo "sim_early_exit=$rc" >"$out/status"
  for p in "${rec_pids[@]}"; do kill -INT "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
  exit $(( rc == 0 ? 1 : rc ))
fi
"${exec_cmd[@]}" >"$out/executive.log" 2>&1
exec_rc=$?
# The sim writes its report at exit: ask politely, then insist.
kill -INT "$sim_pid" 2>/dev/null
for _ in $(seq 100); do kill -0 "$sim_pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$sim_pid" 2>/dev/null; then
  echo "hil: sim did not exit 10 s after SIGINT; killing it"
  kill -KILL "$sim_pid" 2>/dev/null
fi
wait "$sim_pid"; sim_rc=$?
for p in "${rec_pids[@]}"; do kill -INT "$p" 2>/dev/null; done
for p in "${rec_pids[@]}"; do wait "$p" 2>/dev/null; done
if [ "${HIL_CANDUMP:-0}" = 1 ]; then
  for f in "$out"/candump-2*.log; do [ -f "$f" ] && mv "$f" "$out/candump.log"; done
  [ -f "$out/candump.log" ] && echo "hil: CAN log: $out/candump.log ($(wc -l <"$out/candump.log") frames)"
fi
[ -f "$out/lcm.log" ] && echo "hil: LCM log: $out/lcm.log ($(stat -c %s "$out/lcm.log") bytes)"
printf 'executive=%d\nsim=%d\n' "$exec_rc" "$sim_rc" >"$out/status"
echo "hil: executive exit $exec_rc, sim exit $sim_rc; logs in $out"
tail -n 5 "$out/executive.log" | sed 's/^/hil: executive: /'
[ -f "$out/report.json" ] && echo "hil: report: $out/report.json"
[ "$exec_rc" -ne 0 ] && exit "$exec_rc"
# SIGINT-terminated without a handler is 130: count it as a sim failure too.
exit "$sim_rc"

#!/usr/bin/env bash
# Run a command as root with a real SocketCAN vcan interface.
#
#   tools/vm/run.sh [options] -- CMD [ARGS...]
#
# Options:
#   --share DIR      also share DIR writable at the same absolute path (repeatable;
#                    the repository itself is always shared writable)
#   --env NAME=VAL   set NAME in the command's environment (repeatable)
#   --timeout SECS   kill qemu after SECS (default $VM_TIMEOUT or 300)
#   --mem MB         guest memory (default $VM_MEM or 512)
#   --vm | --host    force a mode (default $VM_MODE or auto, see below)
#
# Inside, the command sees: the interface name in $VCAN_IFACE (vcan0, up, MTU
# 72); lo up with multicast and the route 224.0.0.0/4, $LCM_DEFAULT_URL set to
# udpm://239.255.76.67:7667?ttl=0; $VM_RUN_MODE = vm or host; the same working
# directory. The exit status is the command's (125: the harness itself failed,
# 124: timeout).
#
# Modes:
#   vm    (the default where the host kernel has no CAN) boots qemu (TCG, -M pc,
#         never KVM) with Debian's kernel from build/vm (tools/vm/setup.sh,
#         `make vm-setup`); the host root is shared read-only over 9p and
#         chrooted into, so host binaries run unchanged; the repository (and
#         every --share) is writable at its own path; /tmp, /run, /dev/shm are
#         guest tmpfs. Output comes over the serial console.
#   host  (the default where `ip link add ... type vcan` works on the host)
#         runs CMD on the host in a private network namespace (unshare -n)
#         holding its own vcan0 and lo with the same multicast route, so
#         nothing touches the host's interfaces and LCM stays inside.
#         VM_HOST_IFACE=IFACE instead runs CMD in the current namespace on
#         an existing, up interface IFACE (e.g. a real can0); LCM isolation is
#         then the caller's business.
#
# VM_SMP=N gives the guest N virtual CPUs (default 1; TCG runs them on one
# host thread unless multi-threaded TCG kicks in, and the machine is shared).
#
# VM_ICOUNT=SHIFT (0..9) gives the guest an instruction-counted clock (qemu
# -icount shift=SHIFT,sleep=off): guest time advances 2^SHIFT ns per guest
# instruction while it runs and jumps to the next timer while it idles. The
# guest is then a steady single-core machine of 1 GIPS (SHIFT 0) whatever the
# host's load, and programs paced by CLOCK_MONOTONIC inside it (real-time
# mode) see a consistent clock; without it the guest clock is the host's and
# TCG runs the guest at a speed that depends on the load. The command sees
# VM_GUEST_CLOCK=icount:SHIFT (host: the host's clock). Needs VM_SMP=1.
#
# Environment passed into the VM: PATH, LANG, LC_ALL, TERM, USER, every
# TEST_*, HIL_*, SIM_*, EXEC_* variable, the names listed in VM_PASS_ENV
# (space-separated), and --env settings. VM_DEBUG=1 shows the whole console
# (kernel messages) and the qemu command line.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
VM_DIR=${VM_DIR:-$repo/build/vm}
LCM_URL_LOCAL='udpm://239.255.76.67:7667?ttl=0'
EXIT_HARNESS=125

die() { echo "vm-run: error: $*" >&2; exit "$EXIT_HARNESS"; }

timeout_s=${VM_TIMEOUT:-300}
mem_mb=${VM_MEM:-512}
smp=${VM_SMP:-1}
icount=${VM_ICOUNT:-}
mode=${VM_MODE:-auto}
shares=()
envs=()
while [ $# -gt 0 ]; do
  case "$1" in
    --share) [ $# -ge 2 ] || die "--share needs a directory"
             [ -d "$2" ] || die "--share $2: not a directory"
             shares+=("$(cd "$2" && pwd -P)"); shift 2 ;;
    --env) [ $# -ge 2 ] && [[ "$2" == [A-Za-z_]*=* ]] || die "--env needs NAME=VALUE"
           envs+=("$2"); shift 2 ;;
    --timeout) [[ "${2:-}" =~ ^[0-9]+$ ]] || die "--timeout needs seconds"; timeout_s=$2; shift 2 ;;
    --mem) [[ "${2:-}" =~ ^[0-9]+$ ]] || die "--mem needs megabytes"; mem_mb=$2; shift 2 ;;
    --vm) mode=vm; shift ;;
    --host) mode=host; shift ;;
    --) shift; break ;;
    -h|--help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1' (usage: run.sh [--share DIR] [--env N=V] [--timeout S] [--mem MB] [--vm|--host] -- CMD...)" ;;
  esac
done
[ $# -ge 1 ] || die "no command given (usage: run.sh [options] -- CMD...)"
[[ "$timeout_s" =~ ^[0-9]+$ ]] || die "VM_TIMEOUT=$timeout_s is not a number of seconds"
[[ "$mem_mb" =~ ^[0-9]+$ ]] || die "VM_MEM=$mem_mb is not a number of megabytes"
[[ "$smp" =~ ^[1-4]$ ]] || die "VM_SMP=$smp: expected 1..4 virtual CPUs"
[ -z "$icount" ] || [[ "$icount" =~ ^[0-9]$ ]] || die "VM_ICOUNT=$icount: expected a shift 0..9 (ns per guest instruction = 2^shift)"
# qemu 7.2 with -icount hangs bringing up a second vCPU (measured).
[ -z "$icount" ] || [ "$smp" = 1 ] || die "VM_ICOUNT needs VM_SMP=1 (a second vCPU hangs at boot under -icount)"

# ---- mode selection -------------------------------------------------------
# Can this kernel make a vcan link? Probed in a throw-away network namespace
# when possible (it vanishes with the probe); otherwise in the current one,
# deleting the probe link again.
host_has_vcan() {
  command -v ip >/dev/null 2>&1 || return 1
  if command -v unshare >/dev/null 2>&1; then
    local flags=-n
    [ "$(id -u)" -eq 0 ] || flags=-rn
    if unshare $flags true 2>/dev/null; then
      unshare $flags ip link add dev vcantest0 type vcan >/dev/null 2>&1
      return
    fi
  fi
  local probe="vcantest$$"; probe=${probe:0:15}
  if ip link add dev "$probe" type vcan >/dev/null 2>&1; then
    ip link delete dev "$probe" >/dev/null 2>&1 || true
    return 0
  fi
  return 1
}
case "$mode" in
  auto) if [ -n "${VM_HOST_IFACE:-}" ] || host_has_vcan; then mode=host; else mode=vm; fi ;;
  vm|host) ;;
  *) die "VM_MODE=$mode: expected auto, vm or host" ;;
esac

# Variables handed to the command in either mode.
pass_names=(PATH LANG LC_ALL TERM USER)
while IFS='=' read -r name _; do
  case "$name" in TEST_*|HIL_*|SIM_*|EXEC_*) pass_names+=("$name") ;; esac
done < <(env)
for n in ${VM_PASS_ENV:-}; do pass_names+=("$n"); done

if [ "$mode" = host ]; then
  export LCM_DEFAULT_URL="$LCM_URL_LOCAL" VM_RUN_MODE=host
  for e in "${envs[@]}"; do export "${e?}"; done
  if [ -n "${VM_HOST_IFACE:-}" ]; then
    ip link show dev "$VM_HOST_IFACE" >/dev/null 2>&1 || die "VM_HOST_IFACE=$VM_HOST_IFACE: no such interface"
    ip link show dev "$VM_HOST_IFACE" | grep -q '[<,]UP[,>]' || die "VM_HOST_IFACE=$VM_HOST_IFACE is not up (ip link set up $VM_HOST_IFACE)"
    export VCAN_IFACE="$VM_HOST_IFACE"
    exec timeout --kill-after=5 "$timeout_s" "$@"
  fi
  command -v unshare >/dev/null 2>&1 || die "host mode needs unshare (util-linux)"
  flags=-n; [ "$(id -u)" -eq 0 ] || flags=-rn
  export VCAN_IFACE=vcan0
  # shellcheck disable=SC2016
  exec timeout --kill-after=5 "$timeout_s" unshare $flags bash -c '
    set -e
    ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo
    ip link add dev vcan0 type vcan; ip link set up vcan0
    set +e
    "$@"' vm-run "$@"
fi

# ---- vm mode ----------------------------------------------------------------
command -v qemu-system-x86_64 >/dev/null 2>&1 || die "qemu-system-x86_64 not found (make deps)"
command -v cpio >/dev/null 2>&1 || die "cpio not found (make deps)"
command -v timeout >/dev/null 2>&1 || die "timeout not found (coreutils)"
for f in vmlinux base.cpio kernel.env; do
  [ -f "$VM_DIR/$f" ] || die "$VM_DIR/$f missing: run 'make vm-setup' (tools/vm/setup.sh) first"
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/vm-run.XXXXXX")
cleanup() { rm -rf "$tmp"; }
trap cleanup EXIT
trap 'exit 130' INT TERM

# Shares: the host root (read-only, chroot), then the repo and every --share
# writable at their own path, parents before children.
mkdir -p "$tmp/cpio/vmrun"
qemu_shares=(-virtfs "local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap")
echo "hostroot / ro" >"$tmp/cpio/vmrun/mounts"
i=0
while IFS= read -r dir; do
  [ -n "$dir" ] || continue
  [ "$dir" != / ] || die "--share /: the host root is already shared read-only"
  case "$dir" in *' '*) die "share path '$dir' contains a space (not supported)" ;; esac
  qemu_shares+=(-virtfs "local,path=$dir,mount_tag=share$i,security_model=none,multidevs=remap")
  echo "share$i $dir rw" >>"$tmp/cpio/vmrun/mounts"
  i=$((i + 1))
done < <(printf '%s\n' "$(cd "$repo" && pwd -P)" "${shares[@]}" | LC_ALL=C sort -u)

# The command script, run by bash inside the chroot.
{
  echo "# generated by tools/vm/run.sh"
  for n in "${pass_names[@]}"; do
    [ -n "${!n+x}" ] && printf 'export %s=%q\n' "$n" "${!n}"
  done
  for e in "${envs[@]}"; do printf 'export %s=%q\n' "${e%%=*}" "${e#*=}"; done
  printf 'export VCAN_IFACE=vcan0 VM_RUN_MODE=vm LCM_DEFAULT_URL=%q HOME=/root VM_GUEST_CLOCK=%q\n' \
    "$LCM_URL_LOCAL" "$([ -n "$icount" ] && echo "icount:$icount" || echo host)"
  printf 'cd %q || { echo "vm-run: error: cannot cd to %q inside the VM (not on a share?)"; exit 125; }\n' "$PWD" "$PWD"
  printf '%q ' "$@"; echo
} >"$tmp/cpio/vmrun/cmd.sh"
( cd "$tmp/cpio" && find vmrun | LC_ALL=C sort | cpio -o -H newc --quiet -R 0:0 ) >"$tmp/run.cpio" \
  || die "cpio of the per-run files failed"
cat "$VM_DIR/base.cpio" "$tmp/run.cpio" >"$tmp/initrd.cpio"

append="console=ttyS0 panic=-1 quiet loglevel=1 cryptomgr.notests"
[ "${VM_DEBUG:-0}" = 1 ] && append="console=ttyS0 panic=-1 loglevel=7 cryptomgr.notests"
qemu=(qemu-system-x86_64 -accel tcg -M pc -m "$mem_mb" -smp "$smp" -nodefaults -no-user-config
      -display none -serial stdio -no-reboot
      -kernel "$VM_DIR/vmlinux" -initrd "$tmp/initrd.cpio" -append "$append"
      "${qemu_shares[@]}")
[ -z "$icount" ] || qemu+=(-icount "shift=$icount,sleep=off")
[ "${VM_DEBUG:-0}" = 1 ] && echo "vm-run: ${qemu[*]}" >&2

# Console: strip CRs, print everything but the status marker, which goes to a
# file (it may follow output that did not end in a newline).
set +e
timeout --kill-after=5 "$timeout_s" "${qemu[@]}" </dev/null \
  | awk -v stfile="$tmp/status" -v debug="${VM_DEBUG:-0}" '
      { sub(/\r+$/, ""); gsub(/\r/, "") }
      done && debug != 1 { next }   # after the marker: only "reboot: Power down"
      match($0, /@@vm-exit-status=[0-9]+@@/) {
        pre = substr($0, 1, RSTART - 1); if (pre != "") print pre
        print substr($0, RSTART + 17, RLENGTH - 19) > stfile; close(stfile); done = 1; fflush(); next }
      { print; fflush() }'
st=("${PIPESTATUS[@]}")
set -e
qemu_rc=${st[0]}
if [ -s "$tmp/status" ]; then
  exit "$(cat "$tmp/status")"
fi
if [ "$qemu_rc" -eq 124 ] || [ "$qemu_rc" -eq 137 ]; then
  echo "vm-run: error: VM timed out after ${timeout_s}s (VM_TIMEOUT / --timeout)" >&2
  exit 124
fi
die "VM ended (qemu status $qemu_rc) without reporting the command's exit status; rerun with VM_DEBUG=1 for kernel messages"

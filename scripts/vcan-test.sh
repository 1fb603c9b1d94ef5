#!/usr/bin/env bash
# SocketCAN tests on vcan inside a QEMU guest.
#
# This machine's kernel (and many CI kernels) has no AF_CAN.  This script boots a
# stock Debian kernel (linux-image-<ver>-amd64 from the package archive, cached,
# never installed here) with a busybox initramfs that loads can, can-raw, vcan and
# 9p, brings up vcan0..vcan3, mounts this machine's root read-only over 9p and
# chroots into it to run scripts/vcan/guest-tests.sh (or --script FILE): the
# built programs, their libraries, can-utils and python3 run unchanged.
#
# Usage: scripts/vcan-test.sh [--build DIR] [--accel auto|kvm|tcg] [--script FILE]
#                             [--timeout S] [--keep] [--quiet]
#   --build DIR   build folder whose bin/ is tested (default $BUILD or build)
#   --accel       auto (default): KVM when /dev/kvm boots the guest, else TCG
#   --script FILE a bash script (repository-relative or absolute) to run in the
#                 guest instead of the standard tests; its exit status is the result
#   --keep        keep the results folder (printed) with the console log and results
#   --quiet       do not echo the guest console
# Output: the guest's `PASS/FAIL/SKIP name` lines, the boot-to-result time, and a
# `vcan: ...` summary.  Exit status 0 all passed, 1 failures, 77 QEMU cannot run here
# (a `SKIP vcan: why` line says why).
set -uo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-build}
accel=${VCAN_ACCEL:-auto}
script=scripts/vcan/guest-tests.sh
timeout_s=${VCAN_TIMEOUT:-480}
keep=0 quiet=0
while (($#)); do
  case $1 in
    --build) build=$2; shift 2 ;;
    --accel) accel=$2; shift 2 ;;
    --script) script=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    --quiet) quiet=1; shift ;;
    -h|--help) sed -n '2,/^set -uo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "vcan-test: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
case $accel in auto|kvm|tcg) ;; *) echo "vcan-test: --accel must be auto, kvm or tcg" >&2; exit 2 ;; esac
[[ $timeout_s =~ ^[0-9]+$ ]] || { echo "vcan-test: --timeout wants whole seconds" >&2; exit 2; }

skip() { echo "SKIP vcan: $*"; exit 77; }
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

t_start=$(now)
cd "$repo"
[[ $build = /* ]] || build=$repo/$build
[[ $script = /* ]] || script=$repo/$script
[[ -f $script ]] || { echo "vcan-test: no such script $script" >&2; exit 2; }

qemu=${VCAN_QEMU:-$(command -v qemu-system-x86_64 || true)}
[[ -n $qemu && -x $qemu ]] || skip "qemu-system-x86_64 is not installed (Debian package qemu-system-x86)"
[[ $(uname -m) = x86_64 ]] || skip "the guest kernel is amd64 and this machine is $(uname -m)"
[[ -x /bin/busybox ]] || skip "/bin/busybox is missing (Debian package busybox-static)"

kdir=$(bash scripts/vcan/fetch-kernel.sh 2> >(sed 's/^/  /' >&2)) ||
  skip "no Debian kernel package could be fetched (see the fetch-kernel lines above)"
t_kernel=$(now)

run=$(mktemp -d /tmp/vcan-run.XXXXXX)
[[ $keep = 1 ]] || trap 'rm -rf "$run"' EXIT
mkdir -p "$run/out"
bash scripts/vcan/build-initramfs.sh "$kdir" "$run/initramfs.cpio" ||
  { echo "FAIL vcan_initramfs"; exit 1; }
{
  printf 'VCAN_REPO=%q\n' "$repo"
  printf 'VCAN_BUILD=%q\n' "$build"
  printf 'VCAN_SCRIPT=%q\n' "$script"
  printf 'VCAN_OUT=/dev/shm/vcan-out\n'
  # The python3 of this shell (a pyenv or venv one has the project's packages: cantools, python-can);
  # the guest's PATH alone would find the system one.
  printf 'VCAN_PYTHON=%q\n' "$(python3 -c 'import sys; print(sys.executable)' 2>/dev/null || echo python3)"
  printf 'export VCAN_REPO VCAN_BUILD VCAN_SCRIPT VCAN_OUT VCAN_PYTHON\n'
} > "$run/out/guest.env"
: > "$run/out/results.txt"

# A scratch tmpfs on the guest's /tmp would hide a repository or build folder
# that lives under this machine's /tmp.
tmpfs=1
for p in "$repo" "$build" "$script"; do [[ $p/ == /tmp/* ]] && tmpfs=0; done

boot() {  # boot <accel> <mode> <timeout> <console-log>: QEMU's exit status
  local acc=$1 mode=$2 tmo=$3 log=$4 smp=2 extra=()
  [[ $acc = tcg ]] && extra=(-accel tcg,thread=multi) || extra=(-accel kvm)
  timeout --kill-after=5 "$tmo" "$qemu" "${extra[@]}" -m 768 -smp "$smp" \
    -nodefaults -display none -no-user-config -serial stdio -monitor none -no-reboot \
    -kernel "$kdir/vmlinux" -initrd "$run/initramfs.cpio" \
    -append "console=ttyS0 quiet panic=-1 oops=panic mitigations=off tsc=reliable vcan.mode=$mode vcan.tmpfs=$tmpfs" \
    -device isa-debug-exit,iobase=0xf4,iosize=0x04 \
    -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap \
    -virtfs "local,path=$run/out,mount_tag=results,security_model=none" \
    < /dev/null > "$log" 2>&1 &
  local qpid=$! t=0
  # KVM on a paravirtual host can fail inside the guest with an emulation error
  # while QEMU stays up: end the probe as soon as that shows.
  if [[ $mode = probe ]]; then
    while kill -0 "$qpid" 2>/dev/null; do
      if grep -q 'KVM internal error\|emulation failure' "$log" 2>/dev/null; then
        kill "$qpid" 2>/dev/null; break
      fi
      sleep 0.1
    done
  fi
  wait "$qpid"
}

# The accelerator: KVM only when it really boots this guest (a probe boot that
# stops right after loading the modules; under working KVM it takes well under a
# second).  The verdict is remembered per host kernel in the cache folder.
verdict=${CHEETAH_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/cheetah-rpc}/kvm-verdict-$(uname -r)
if [[ $accel = auto ]]; then
  accel=tcg
  if [[ -r /dev/kvm && -w /dev/kvm ]]; then
    if [[ -f $verdict ]]; then
      accel=$(cat "$verdict")
      [[ $accel = kvm ]] || accel=tcg
      echo "vcan: accelerator $accel (remembered in $verdict; delete it to probe again)"
    else
      boot kvm probe 8 "$run/probe.log"
      if [[ $? = 1 ]]; then accel=kvm
      else echo "vcan: /dev/kvm is there but does not boot the guest; using software emulation (TCG)"; fi
      echo "$accel" > "$verdict" 2>/dev/null || true
    fi
  fi
fi
t_probe=$(now)

t_boot=$(now)
boot "$accel" full "$timeout_s" "$run/console.log"
qrc=$?
t_result=$(now)
tr -d '\r' < "$run/console.log" > "$run/console.txt"
[[ $quiet = 1 ]] || sed 's/^/  guest| /' "$run/console.txt"

# The guest's lines: prefer the results share (complete even if the console is
# noisy), fall back to the console.
if [[ -s $run/out/results.txt ]]; then
  cat "$run/out/results.txt"
else
  grep -E '^(PASS|FAIL|SKIP) ' "$run/console.txt"
fi

status=0
if (( qrc == 124 || qrc == 137 )); then
  echo "FAIL vcan_guest: no result within ${timeout_s} s (QEMU killed)"; status=1
elif (( qrc % 2 == 1 )); then
  code=$(( qrc >> 1 ))
  if (( code >= 120 )); then
    echo "FAIL vcan_guest: guest setup failed with code $code ($(grep 'vcan-guest:' "$run/console.txt" | tail -n 2 | tr '\n' ' '))"
    status=1
  elif (( code != 0 )); then
    echo "vcan: the guest script exited with status $code"
    status=1
  fi
  [[ -s $run/out/results.txt ]] || ! grep -q 'guest-tests.sh' <<<"$script" ||
    { echo "FAIL vcan_guest: the guest wrote no results"; status=1; }
else
  echo "FAIL vcan_guest: QEMU ended with status $qrc before a result code ($(tail -n 3 "$run/console.txt" | tr '\n' ' '))"
  status=1
fi

uptime=$(sed -n 's/.*vcan-guest: result [0-9]* (uptime \([0-9.]*\) s).*/\1/p' "$run/console.txt" | tail -n1)
echo "vcan: boot-to-result $(secs "$t_boot" "$t_result") s (QEMU start to result code, accel $accel${uptime:+, guest uptime $uptime s})"
echo "vcan: total $(secs "$t_start" "$(now)") s (kernel fetch/cache $(secs "$t_start" "$t_kernel") s, accelerator probe $(secs "$t_kernel" "$t_probe") s); kernel $(cat "$kdir/package")"
[[ $keep = 1 ]] && echo "vcan: results kept in $run"
exit "$status"

#!/usr/bin/env bash
# SocketCAN tests on vcan inside a QEMU guest (scripts/vcan-test.sh): the kernel
# and CAN stack of a stock Debian kernel, can-utils and Python AF_CAN as
# independent peers, and the project's leg-board emulator and host-side driver
# from $BUILD/bin.  Prints the guest's PASS/FAIL/SKIP lines; one `SKIP vcan: why`
# line only when QEMU cannot run on this machine.
set -uo pipefail
cd "$(dirname "$0")/../.."
out=$(bash scripts/vcan-test.sh --build "${BUILD:-build}" 2>&1)
rc=$?
echo "$out"
case $rc in
  0) exit 0 ;;
  77) grep -q '^SKIP vcan: ' <<<"$out" || echo "SKIP vcan: scripts/vcan-test.sh cannot run QEMU here"; exit 0 ;;
  *) grep -q '^FAIL ' <<<"$out" || echo "FAIL vcan: scripts/vcan-test.sh exited with status $rc"; exit 1 ;;
esac

#!/usr/bin/env bash
# Builds the test guest's initramfs (an uncompressed cpio archive: the guest
# spends no emulated time on decompression): busybox-static, scripts/vcan/init,
# and the kernel modules listed in <kernel-dir>/modules.order.
# Usage: build-initramfs.sh <kernel-dir from fetch-kernel.sh> <output.cpio>
set -euo pipefail
kdir=$1 out=$2
here=$(cd "$(dirname "$0")" && pwd)
busybox=${CHEETAH_BUSYBOX:-/bin/busybox}
[[ -x $busybox ]] || { echo "build-initramfs: $busybox missing (install busybox-static)" >&2; exit 1; }
# ldd succeeds only for a dynamically linked program, which the initramfs could not run.
if ldd "$busybox" >/dev/null 2>&1; then
  echo "build-initramfs: $busybox is dynamically linked (install busybox-static)" >&2; exit 1
fi
command -v cpio >/dev/null || { echo "build-initramfs: cpio missing" >&2; exit 1; }

stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
mkdir -p "$stage"/{bin,modules,proc,sys,dev,host,tmp}
cp "$busybox" "$stage/bin/busybox"
ln -s busybox "$stage/bin/sh"
cp "$here/init" "$stage/init"
chmod 0755 "$stage/init" "$stage/bin/busybox"
cp "$kdir/modules.order" "$stage/modules.order"
while IFS= read -r m; do cp "$kdir/modules/$m" "$stage/modules/$m"; done < "$kdir/modules.order"
(cd "$stage" && find . -mindepth 1 | LC_ALL=C sort | cpio -o -H newc --quiet -R 0:0) > "$out"

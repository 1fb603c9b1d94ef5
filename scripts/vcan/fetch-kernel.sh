#!/usr/bin/env bash
# Fetches a stock Debian kernel from the package archive into a cache folder and
# extracts what a SocketCAN test guest needs: an uncompressed vmlinux (for direct
# PVH boot, which skips the slow bzImage decompressor under emulation) and the
# CAN, vcan, virtio and 9p modules, decompressed, in load order.
#
# The package is downloaded with `apt-get download` and unpacked with
# `dpkg-deb -x`; it is never installed on this machine.  The cache is keyed by the
# package name (it changes with every kernel ABI update), so later runs reuse it.
#
# Usage: fetch-kernel.sh            prints the cache folder on stdout
#   env  CHEETAH_KERNEL_PKG=linux-image-X-amd64   pick the package instead of the
#        one linux-image-amd64 depends on
#        CHEETAH_CACHE=dir          cache root (default ${XDG_CACHE_HOME:-$HOME/.cache}/cheetah-rpc)
# The folder holds: vmlinux, modules/*.ko, modules.order (one file name a line,
# dependencies first), package (the package name and version).
set -euo pipefail

log() { echo "fetch-kernel: $*" >&2; }
die() { log "$*"; exit 1; }

# Modules the guest loads; their dependencies are found with modinfo.
ROOT_MODULES=(can can-raw vcan virtio_pci 9pnet_virtio 9p)

cache_root=${CHEETAH_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/cheetah-rpc}

candidate() {
  apt-cache depends linux-image-amd64 2>/dev/null |
    sed -n 's/^ *Depends: \(linux-image-[0-9].*-amd64\)$/\1/p' | grep -v -- '-cloud-' | head -n1
}

pkg=${CHEETAH_KERNEL_PKG:-}
if [[ -z $pkg ]]; then
  pkg=$(candidate || true)
  if [[ -z $pkg ]]; then
    log "linux-image-amd64 is unknown to apt; running apt-get update"
    apt-get update -qq >&2 || die "apt-get update failed"
    pkg=$(candidate || true)
  fi
  [[ -n $pkg ]] || die "apt-cache depends linux-image-amd64 names no linux-image-<ver>-amd64 package"
fi
[[ $pkg =~ ^linux-image-[0-9][A-Za-z0-9.+~-]*-amd64$ ]] || die "not a kernel package name: $pkg"

dir=$cache_root/kernel/$pkg
cached() { [[ -s $dir/vmlinux && -s $dir/modules.order && -f $dir/package ]]; }
if cached; then
  echo "$dir"
  exit 0
fi
# Two runs filling the same cache at once: the second waits for the first.
mkdir -p "$cache_root/kernel"
exec 9> "$cache_root/kernel/.lock-$pkg"
command -v flock >/dev/null && flock 9
if cached; then
  echo "$dir"
  exit 0
fi

for tool in apt-get dpkg-deb xz modinfo; do
  command -v "$tool" >/dev/null || die "$tool is missing (install apt, dpkg, xz-utils, kmod)"
done

mkdir -p "$dir"
work=$(mktemp -d "$dir/.work.XXXXXX")
trap 'rm -rf "$work"; rmdir "$dir" 2>/dev/null || true' EXIT

log "downloading $pkg (about 70 MB, once)"
if ! (cd "$work" && apt-get download "$pkg" >&2); then
  log "download failed; running apt-get update and retrying"
  apt-get update -qq >&2 || die "apt-get update failed"
  (cd "$work" && apt-get download "$pkg" >&2) || die "apt-get download $pkg failed"
fi
deb=$(ls "$work"/*.deb 2>/dev/null | head -n1)
[[ -n $deb ]] || die "apt-get download produced no .deb"
version=$(dpkg-deb -f "$deb" Version)

log "unpacking"
dpkg-deb -x "$deb" "$work/root"
rm -f "$deb"

vmlinuz=$(ls "$work"/root/boot/vmlinuz-* 2>/dev/null | head -n1)
[[ -n $vmlinuz ]] || die "$pkg has no /boot/vmlinuz-*"

# The bzImage carries the kernel as an xz stream: find its magic (FD 37 7A 58 5A 00)
# and decompress from there.  xz stops at the end of the stream and complains
# about the trailing bytes, hence the tolerated exit status; the ELF header
# check below decides.
offset=$(LC_ALL=C grep -obUaP '\xFD7zXZ\x00' "$vmlinuz" | head -n1 | cut -d: -f1 || true)
[[ -n $offset ]] || die "no xz stream in $vmlinuz (this kernel is not xz compressed)"
tail -c +"$((offset + 1))" "$vmlinuz" | xz -dc 2>/dev/null > "$work/vmlinux" || true
[[ "$(head -c 4 "$work/vmlinux" | od -An -tx1 | tr -d ' ')" == 7f454c46 ]] ||
  die "decompressed kernel from $vmlinuz is not an ELF image"

moddir=$(ls -d "$work"/root/lib/modules/* | head -n1)
mkdir -p "$work/modules"
declare -A path_of=() done_mod=()
while IFS= read -r f; do
  base=${f##*/}; name=${base%%.ko*}
  path_of[$name]=$f
  path_of[${name//-/_}]=$f
done < <(find "$moddir" -name '*.ko' -o -name '*.ko.xz' -o -name '*.ko.zst' -o -name '*.ko.gz')

order=()
add_module() {  # depth-first: dependencies first
  local name=$1 src base out dep
  [[ -n ${done_mod[$name]:-} ]] && return 0
  src=${path_of[$name]:-${path_of[${name//-/_}]:-}}
  [[ -n $src ]] || die "module $name not found in $pkg"
  base=${src##*/}; out=$work/modules/${base%%.ko*}.ko
  case $src in
    *.ko.xz)  xz -dc "$src" > "$out" ;;
    *.ko.zst) command -v zstd >/dev/null || die "zstd is needed for $base"; zstd -qdc "$src" > "$out" ;;
    *.ko.gz)  gzip -dc "$src" > "$out" ;;
    *)        cp "$src" "$out" ;;
  esac
  done_mod[$name]=1
  for dep in $(modinfo -F depends "$out" | tr ',' ' '); do add_module "$dep"; done
  order+=("${out##*/}")
}
for m in "${ROOT_MODULES[@]}"; do add_module "$m"; done

rm -rf "$dir/modules"
mv "$work/modules" "$dir/modules"
printf '%s\n' "${order[@]}" > "$dir/modules.order"
mv "$work/vmlinux" "$dir/vmlinux"
echo "$pkg $version" > "$dir/package"
log "cached $pkg $version in $dir ($(wc -l < "$dir/modules.order") modules)"
echo "$dir"
exit 0

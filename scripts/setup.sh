#!/usr/bin/env bash
# Installs what cheetah-rpc needs: Debian packages and the Python packages of requirements.txt.
# Idempotent and quick when everything is present (it only checks then).  Usage: scripts/setup.sh [--quiet]
set -euo pipefail
cd "$(dirname "$0")/.."
quiet=0; [ "${1:-}" = "--quiet" ] && quiet=1
say() { [ $quiet = 1 ] || echo "setup: $*"; }

DEB_PKGS=(g++ make pkg-config libeigen3-dev coinor-libipopt-dev libode-dev libsuitesparse-dev liblcm-dev
  liblcm-bin liblcm-java libglib2.0-dev default-jdk-headless libjchart2d-java libyaml-cpp-dev libgtest-dev nlohmann-json3-dev
  can-utils libsocketcan-dev qemu-system-x86 busybox-static cpio xz-utils iproute2 kmod chromium
  clang libclang-rt-14-dev)
# npm for the viewer's page (three.js); a Node.js that brings its own npm (nodesource) needs no Debian one.
command -v npm >/dev/null || DEB_PKGS+=(npm)

missing=()
for p in "${DEB_PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  if [ "$(id -u)" != 0 ]; then
    if command -v sudo >/dev/null && sudo -n true 2>/dev/null; then SUDO=sudo; else
      echo "setup: error: packages missing (${missing[*]}) and not root; run 'sudo scripts/setup.sh'" >&2; exit 1
    fi
  else SUDO=; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq || { echo "setup: error: apt-get update failed" >&2; exit 1; }
  if ! $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/cheetah-setup-apt.log 2>&1; then
    echo "setup: error: apt-get install failed (see /tmp/cheetah-setup-apt.log):" >&2
    tail -5 /tmp/cheetah-setup-apt.log >&2; exit 1
  fi
fi

PY=${PYTHON:-python3}
if ! "$PY" - <<'PYEOF' 2>/dev/null
import importlib, sys
mods = ["numpy", "scipy", "matplotlib", "yaml", "lcm", "casadi", "cantools", "can", "msgpack", "pytest", "dask",
        "distributed", "tqdm", "aiohttp"]
missing = [m for m in mods if importlib.util.find_spec(m) is None]
sys.exit(1 if missing else 0)
PYEOF
then
  echo "setup: installing Python packages from requirements.txt"
  if ! "$PY" -m pip install -q -r requirements.txt >/tmp/cheetah-setup-pip.log 2>&1; then
    # Debian's system Python refuses pip without this flag (PEP 668).
    "$PY" -m pip install -q --break-system-packages -r requirements.txt >>/tmp/cheetah-setup-pip.log 2>&1 || {
      echo "setup: error: pip install failed (see /tmp/cheetah-setup-pip.log)" >&2; tail -5 /tmp/cheetah-setup-pip.log >&2; exit 1; }
  fi
fi
# The viewer's page libraries (apps/viewer/package.json, versions pinned by its package-lock.json), served from
# apps/viewer/node_modules by cheetah-viewer: nothing is fetched when the page loads.
if [ ! -f apps/viewer/node_modules/three/build/three.module.js ] || [ apps/viewer/package-lock.json -nt apps/viewer/node_modules/.package-lock.json ]; then
  echo "setup: installing the viewer's npm packages (apps/viewer/package.json)"
  (cd apps/viewer && npm ci --no-audit --no-fund --loglevel=error >/tmp/cheetah-setup-npm.log 2>&1) || {
    echo "setup: error: npm ci failed (see /tmp/cheetah-setup-npm.log)" >&2; tail -5 /tmp/cheetah-setup-npm.log >&2; exit 1; }
fi
say "all dependencies present"

#!/usr/bin/env bash
# The C API controller reproduces cheetah-run tick for tick.  The library is installed into a temporary
# prefix (make install PREFIX=...), the C99 program test/capi/replay_io.c is compiled against that install
# with -std=c99 -pedantic -Werror and `pkg-config --cflags --libs cheetahrpc`, a 2.5 s trot at 1 m/s is run
# with a forced RPC latency of 10 ms recording the controller's per-tick inputs and outputs
# (cheetah-run --record-io), and the program feeds the recorded sensors and commands through
# cheetah_controller_* and compares every joint command exactly.  The same replay at a forced latency of
# 20 ms must differ (the comparison can fail).  Run from outside the source tree with the default files
# (robot and controller NULL), the installed library finds them in PREFIX/share/cheetahrpc.
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
BUILD="${BUILD:-build}"
if [[ ! -x "$BUILD/bin/cheetah-run" ]] || ! command -v pkg-config > /dev/null || ! command -v gcc > /dev/null; then
    echo "SKIP capi_replay: needs $BUILD/bin/cheetah-run, pkg-config and gcc"; exit 0
fi
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
check() { if eval "$2"; then echo "PASS $1"; else echo "FAIL $1"; echo "    condition: $2"; [[ -n "${3:-}" ]] && sed 's/^/    /' "$3" | tail -n 15; fi; }

PREFIX="$TMP/prefix"
make -s install PREFIX="$PREFIX" BUILD="$BUILD" > "$TMP/install.log" 2>&1
check capi_installed '[[ -f $PREFIX/include/cheetahrpc/controller.h && -f $PREFIX/lib/pkgconfig/cheetahrpc.pc ]]' "$TMP/install.log"

export PKG_CONFIG_PATH="$PREFIX/lib/pkgconfig"
# shellcheck disable=SC2046
gcc -std=c99 -Wall -Wextra -pedantic -Werror $(pkg-config --cflags cheetahrpc) test/capi/replay_io.c -o "$TMP/replay_io" \
    $(pkg-config --libs cheetahrpc) -lm -Wl,-rpath,"$PREFIX/lib" > "$TMP/cc.log" 2>&1
check capi_replay_compiles_c99_against_install '[[ -x $TMP/replay_io ]] && ldd $TMP/replay_io | grep -q "$PREFIX/lib/libcheetahrpc"' "$TMP/cc.log"

"$BUILD/bin/cheetah-run" --gait trot --vx 1.0 --duration 2.5 --rpc-latency-ms 10 --record-io "$TMP/run.io" --json \
    > "$TMP/run.json" 2> "$TMP/run.err"
check cheetah_run_records_io '[[ $(grep -c "^tick " $TMP/run.io) == 2500 ]]' "$TMP/run.err"

"$TMP/replay_io" "$TMP/run.io" > "$TMP/replay.out" 2>&1; rc=$?
cat "$TMP/replay.out" | tail -n 1 | sed 's/^/    /'
check capi_replay_exact '[[ $rc == 0 ]] && grep -q "2500 ticks.*: 0 ticks differ" $TMP/replay.out && ! grep -q " 0 plans" $TMP/replay.out' "$TMP/replay.out"

"$TMP/replay_io" "$TMP/run.io" --latency-s 0.02 > "$TMP/replay20.out" 2>&1; rc=$?
check capi_replay_other_latency_differs '[[ $rc == 1 ]] && grep -q "first difference" $TMP/replay20.out' "$TMP/replay20.out"

# Default files from the installed share folder (the working directory has no config/).
sed -e 's|^robot .*|robot -|' -e 's|^controller .*|controller -|' "$TMP/run.io" > "$TMP/run_default.io"
mkdir -p "$TMP/elsewhere"
( cd "$TMP/elsewhere" && "$TMP/replay_io" "$TMP/run_default.io" ) > "$TMP/replay_share.out" 2>&1; rc=$?
check capi_default_files_from_installed_share '[[ $rc == 0 ]] && grep -q ": 0 ticks differ" $TMP/replay_share.out' "$TMP/replay_share.out"

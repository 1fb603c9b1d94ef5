#!/usr/bin/env bash
# The installed layout works from any folder: `make install` into a temporary PREFIX, then from /tmp the
# installed cheetah-run with its defaults (robot, controller, RPC, heuristics and scenario found under
# PREFIX/share/cheetahrpc/config, next to the program) runs and prints JSON; pkg-config gives a C user only the
# header's include flag; a copy of a shipped config with a misspelt key is refused naming the key.
# Prints PASS name / FAIL name / SKIP name: why lines.  Build folder from $BUILD (default build); run from the
# repository root.
set -u
BUILD=${BUILD:-build}
unset MAKEFLAGS MFLAGS MAKELEVEL
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1${2:+: $2}"; }

if [ ! -x "$BUILD/bin/cheetah-run" ]; then
  echo "SKIP install_layout: $BUILD/bin/cheetah-run not built"
  exit 0
fi
PREFIX=$TMP/prefix
# `-o all`: install what is built instead of rebuilding it.
if make -s -o all install PREFIX="$PREFIX" DESTDIR= BUILD="$BUILD" >"$TMP/install.log" 2>&1; then
  pass install_into_prefix
else
  fail install_into_prefix "$(tail -3 "$TMP/install.log" | tr '\n' ' ')"
  exit 0
fi
missing=""
for f in robots/mini_cheetah.yaml controller/mini_cheetah.yaml rpc/rpc.yaml heuristics/mini_cheetah.yaml \
         scenarios/flat.yaml experiments/experiments.yaml experiments/scenarios operator/limits.yaml; do
  [ -e "$PREFIX/share/cheetahrpc/config/$f" ] || missing="$missing $f"
done
if [ -z "$missing" ]; then pass installed_configs; else fail installed_configs "missing:$missing"; fi

# The installed program from another folder, with the repository out of reach (no ./config there).
RUN=$PREFIX/bin/cheetah-run
out=$(cd /tmp && "$RUN" --gait trot --vx 0.5 --duration 1 --json 2>"$TMP/run.err")
rc=$?
if [ $rc -eq 0 ] && echo "$out" | python3 -c 'import json,sys; d=json.load(sys.stdin); assert "fell" in d' 2>/dev/null; then
  pass installed_run_from_tmp
else
  fail installed_run_from_tmp "exit $rc: $(tail -2 "$TMP/run.err" | tr '\n' ' ') $(echo "$out" | head -c 200)"
fi

# A misspelt key in a copy of the installed controller file: refused, naming file, line and key.
sed 's/^  height: 0.07/  heigth: 0.07/' "$PREFIX/share/cheetahrpc/config/controller/mini_cheetah.yaml" \
  >"$PREFIX/share/cheetahrpc/config/controller/typo.yaml"
(cd /tmp && "$RUN" --gait trot --vx 0.5 --duration 1 --json \
   --controller "$PREFIX/share/cheetahrpc/config/controller/typo.yaml") >/dev/null 2>"$TMP/typo.err"
rc=$?
if [ $rc -ne 0 ] && grep -q "typo.yaml:[0-9]*: key 'swing.heigth': unknown key" "$TMP/typo.err"; then
  pass misspelt_key_refused
else
  fail misspelt_key_refused "exit $rc: $(head -c 300 "$TMP/typo.err")"
fi

# pkg-config: only the installed include folder in Cflags (no Eigen or IPOPT paths); the private libraries
# in Libs.private.
CFLAGS_PC=$(PKG_CONFIG_PATH=$PREFIX/lib/pkgconfig pkg-config --cflags cheetahrpc 2>&1)
if [ "$(echo $CFLAGS_PC)" = "-I$PREFIX/include" ]; then
  pass pkg_config_cflags
else
  fail pkg_config_cflags "'$CFLAGS_PC'"
fi
STATIC_PC=$(PKG_CONFIG_PATH=$PREFIX/lib/pkgconfig pkg-config --libs --static cheetahrpc 2>&1)
if [[ "$STATIC_PC" == *"-lipopt"* && "$STATIC_PC" == *"-lyaml-cpp"* ]]; then
  pass pkg_config_libs_private
else
  fail pkg_config_libs_private "'$STATIC_PC'"
fi

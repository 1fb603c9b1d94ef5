#!/usr/bin/env bash
# Foundation checks on a built tree: exported symbols, install + pkg-config + a C99 user of the installed
# library, the generated LCM artefacts, and the one-line error of the example on a broken robot file.
# Prints PASS name / FAIL name lines.  Build folder from $BUILD (default build); run from the repository root.
set -u
BUILD=${BUILD:-build}
unset MAKEFLAGS MFLAGS MAKELEVEL
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1${2:+: $2}"; }

# (a) only cheetah_* is exported, and the soname is libcheetahrpc.so.0.
SO=$BUILD/lib/libcheetahrpc.so
if [ ! -e "$SO" ]; then
  fail exported_symbols "$SO missing"
else
  syms=$(nm -D --defined-only "$SO" | awk '{print $NF}')
  others=$(echo "$syms" | grep -v '^cheetah_' | grep -v '^$' || true)
  if [ -z "$others" ] && echo "$syms" | grep -q '^cheetah_model_load$'; then
    pass exported_symbols
  else
    fail exported_symbols "$(echo "$others" | head -5 | tr '\n' ' ')"
  fi
  if objdump -p "$SO" | grep -q 'SONAME *libcheetahrpc\.so\.0$'; then pass soname; else fail soname; fi
fi

# (b) install, pkg-config, and a strict C99 program against the installed library.  `-o all`: install copies
# the tree `make test` has just built instead of rebuilding it; `BINS=`: this checks the library, headers,
# pkg-config file and robot files, not the programs.
PREFIX=$TMP/prefix
if make -s -o all install PREFIX="$PREFIX" BUILD="$BUILD" BINS= >"$TMP/install.log" 2>&1; then
  pass install
else
  fail install "$(tail -3 "$TMP/install.log" | tr '\n' ' ')"
fi
PC_FLAGS=$(PKG_CONFIG_PATH=$PREFIX/lib/pkgconfig pkg-config --cflags --libs cheetahrpc 2>"$TMP/pc.err")
if [ $? -eq 0 ] && [[ "$PC_FLAGS" == *"-I$PREFIX/include"* ]] && [[ "$PC_FLAGS" == *"-L$PREFIX/lib"* ]]; then
  pass pkg_config
else
  fail pkg_config "flags '$PC_FLAGS' do not point into $PREFIX $(cat "$TMP/pc.err")"
fi
cat >"$TMP/user.c" <<'CEOF'
#include <stdio.h>
#include <string.h>
#include <cheetahrpc.h>
int main(int argc, char** argv) {
  cheetah_model* m = NULL;
  char err[256];
  double q[3], p[3];
  int n = 0;
  if (argc != 2) return 2;
  if (cheetah_model_load_ex(argv[1], &m, err, sizeof err) != CHEETAH_OK) { fprintf(stderr, "%s\n", err); return 1; }
  if (cheetah_model_num_legs(m, &n) != CHEETAH_OK || n != 4) return 1;
  if (cheetah_model_stand_angles(m, 1, q) != CHEETAH_OK) return 1;
  if (cheetah_model_foot_position_body(m, 1, q, p) != CHEETAH_OK) return 1;
  q[0] = 0.0 / 0.0;
  if (cheetah_model_foot_position_body(m, 1, q, p) != CHEETAH_ERR_NOT_FINITE) return 1;
  cheetah_model_destroy(m);
  cheetah_model_destroy(NULL);
  printf("%s %d %.4f\n", cheetah_version(), n, p[2]);
  return 0;
}
CEOF
if gcc -std=c99 -Wall -Wextra -Werror -pedantic -Wno-div-by-zero "$TMP/user.c" -o "$TMP/user" \
     $(PKG_CONFIG_PATH=$PREFIX/lib/pkgconfig pkg-config --cflags --libs cheetahrpc) >"$TMP/cc.log" 2>&1; then
  pass c99_user_builds
  out=$(LD_LIBRARY_PATH=$PREFIX/lib "$TMP/user" "$PREFIX/share/cheetahrpc/config/robots/mini_cheetah.yaml" 2>&1)
  lib_used=$(LD_LIBRARY_PATH=$PREFIX/lib ldd "$TMP/user" | awk '/libcheetahrpc/ {print $3}')
  version=$(sed -n 's/^VERSION *:= *//p' Makefile)
  if [ "$out" = "$version 4 -0.2815" ] && [[ "$lib_used" == "$PREFIX/lib/"* ]]; then
    pass c99_user_runs
  else
    fail c99_user_runs "output '$out' (expected '$version 4 -0.2815'), library $lib_used"
  fi
else
  fail c99_user_builds "$(head -3 "$TMP/cc.log" | tr '\n' ' ')"
fi

# make bench runs each benchmark whole (a command list once split 'cheetah-sim --bench' at its argument and
# ran the simulator in real time forever): the dry run shows every command with its arguments.
bench_plan="$(make -n -o all bench BUILD="$BUILD" 2>&1)"
if grep -q "; $BUILD/bin/cheetah-sim --bench;" <<<"$bench_plan" && grep -q "; $BUILD/bin/rpc-bench --closed-loop;" <<<"$bench_plan"; then
  pass bench_commands_whole
else
  fail bench_commands_whole "$(tail -c 300 <<<"$bench_plan")"
fi

# (c) the LCM artefacts: the jar (with every type) and the Python package.
if make -s lcmtypes BUILD="$BUILD" >"$TMP/lcm.log" 2>&1; then pass make_lcmtypes; else fail make_lcmtypes; fi
JAR=$BUILD/lcmtypes/cheetah_lcmtypes.jar
missing=""
for f in lcmtypes/*.lcm; do
  t=$(basename "$f" .lcm)
  unzip -l "$JAR" 2>/dev/null | grep -q "cheetah/$t.class" || missing="$missing jar:$t"
  [ -f "$BUILD/lcmtypes/python/cheetah/$t.py" ] || missing="$missing py:$t"
done
[ -f "$BUILD/lcmtypes/python/cheetah/__init__.py" ] || missing="$missing py:__init__"
if [ -z "$missing" ]; then pass lcmtypes_jar_and_python; else fail lcmtypes_jar_and_python "$missing"; fi

# (d) the example on broken robot files: exactly one line naming the key, non-zero exit.
EXAMPLE=$BUILD/bin/print_feet
if [ ! -x "$EXAMPLE" ]; then
  fail example_runs "$EXAMPLE missing"
else
  if "$EXAMPLE" config/robots/mini_cheetah.yaml | grep -q '^  BL '; then pass example_runs; else fail example_runs; fi
  check_broken() {  # name, sed expression, key
    sed "$2" config/robots/mini_cheetah.yaml >"$TMP/broken.yaml"
    out=$("$EXAMPLE" "$TMP/broken.yaml" 2>&1); rc=$?
    lines=$(printf '%s\n' "$out" | wc -l)
    if [ $rc -ne 0 ] && [ "$lines" -eq 1 ] && [[ "$out" == *"'$3'"* ]] && [[ "$out" == *"$TMP/broken.yaml"* ]]; then
      pass "example_broken_$1"
    else
      fail "example_broken_$1" "rc=$rc lines=$lines: $out"
    fi
  }
  check_broken knee_link 's/knee_link: 0.195/knee_link: [1, 2]/' leg_geometry.knee_link
  check_broken tau_max 's/tau_max: .*/tau_max: [17.0, 17.0]/' joints.tau_max
  check_broken leg_side 's/side: -1}/side: 2}/' 'legs[0].side'
  check_broken missing_mass '/^  mass: 9.0/d' lumped.mass
  out=$("$EXAMPLE" /nonexistent/robot.yaml 2>&1); rc=$?
  if [ $rc -ne 0 ] && [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] && [[ "$out" == *"/nonexistent/robot.yaml"* ]]; then
    pass example_missing_file
  else
    fail example_missing_file "rc=$rc: $out"
  fi
fi
exit 0

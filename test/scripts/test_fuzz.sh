#!/usr/bin/env bash
# The libFuzzer targets (test/fuzz/, docs/reliability.md "Fuzzing") in the normal suite: built with clang into
# ${BUILD}-fuzz (as `make fuzz`, incremental: the first build takes a few CPU-minutes), then each target runs its
# committed regression inputs and fuzzes for FUZZ_TEST_SECONDS (2) from its corpus.  One PASS/FAIL per target.
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
OUT="${BUILD:-build}-fuzz"
SECONDS_EACH="${FUZZ_TEST_SECONDS:-2}"
if ! echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' |
        clang++ -x c++ -fsanitize=fuzzer,address,undefined -o /dev/null - 2>/dev/null; then
    echo "SKIP fuzz: clang cannot link -fsanitize=fuzzer,address,undefined (scripts/setup.sh installs clang)"
    exit 0
fi
mkdir -p "$OUT"
LOG="$OUT/fuzz-build.log"
if ! env -u MAKEFLAGS -u MAKELEVEL -u MFLAGS make -s fuzz-build FUZZ_BUILD="$OUT" JOBS=2 >"$LOG" 2>&1; then
    tail -20 "$LOG"
    echo "FAIL fuzz_build: make fuzz-build failed (log in $LOG)"
    exit 1
fi
echo "PASS fuzz_build"
RESULT="$OUT/fuzz-test.out"
python3 scripts/fuzz.py --build "$OUT" --seconds "$SECONDS_EACH" >"$RESULT" 2>&1
rc=$?
# Table rows: "name corpus execs execs/s cov regr result..."; the last line is the tally.
awk 'NR > 1 && $1 ~ /^[a-z_]+$/ && NF >= 7 {
         if ($7 == "ok") print "PASS fuzz_" $1 " (" $3 " execs, " $6 " regression inputs)";
         else { $1 = "FAIL fuzz_" $1 ":"; print }
     }' "$RESULT"
if [[ $rc -ne 0 ]]; then
    sed -n '/^    /p' "$RESULT" | head -60
    exit 1
fi
exit 0
